"""Fast regression of the calibrated physics (docs/calibration.md).

Small drops and short runs of the shipped decks, one core:

* a thin planar slab (inputs/surface_tension_slab.lmp, 1470 particles, cohesion shared):
  the surface tension from the pressure tensor, sigma = (Lz/2)(P_zz - (P_xx + P_yy)/2),
  stays in its calibrated band at the calibrated s_ff = 0.078 (0.25 +- 10 %) and at the
  paper's s_ff = 0.05 (0.131 in the calibration; this thinner, shorter slab reads 0.130);
* a free drop of R = 2.5 h at s_ff = 0.078 (inputs/surface_tension.lmp, equilibrated at
  mu = 30): sigma = R dP / 2 from the virial inside r_v = R - 1.5 h stays within 15 % of
  0.25 (the calibration reads 0.236 for this drop, 0.27-0.28 for R = 3-6 h);
* a sessile drop of R = 2 h on a 12 x 12 h, 1 h thick wall with constant wall density
  (inputs/sessile_drop.lmp), s_sf increasing from stage to stage (each angle approached from
  above, as the drop spreads):
  - at the paper's s_ff = 0.05, s_sf = 0.001, 0.01, 0.03, 0.05 (the first, weak stage lets
    the drop land without overshooting): the contact angle decreases with s_sf, is above
    90 deg at s_sf = 0.01 and below 90 deg at s_sf = 0.03 -- the paper's statements
    (110 deg at 0.01, 60 deg at 0.03);
  - at the calibrated s_ff = 0.078, Bo = 1, s_sf = 0.01, 0.03, 0.06: the angle decreases,
    is above 90 deg at 0.01 and below at 0.06 -- the s_sf that the calibration maps onto
    the paper's 110 and 60 deg.
  The model's full mapping, its hysteresis window and why only these statements are
  tested are in docs/calibration.md.

The long calibration runs are scripts (calibration/), not tests.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pfsph import params

#: calibration runs at the size of the calibration table: minutes on 2 cores
pytestmark = pytest.mark.slow

REPO = Path(__file__).resolve().parents[2]
INPUTS = REPO / "inputs"

#: calibrated bands of the slab sigma (docs/calibration.md section 3): the calibrated s_ff = 0.078 gives
#: 0.253 +- 0.003 (5566 particles; this thinner, shorter slab reads 0.255), the target is the paper's
#: 0.25 +- 10 %; the paper's s_ff = 0.05 gives 0.131 +- 0.003 (mean field of the cohesion force 0.129;
#: this slab reads 0.130).  s_ff = 0.035 gives 0.008 and s_ff = 0.095 gives 0.325.
SIGMA_BANDS = {params.CALIBRATED.s_ff: (0.225, 0.275), params.PAPER_LITERAL.s_ff: (0.10, 0.17)}


def _sessile_angles(work, s_ff, sigma_for_g, stages, hold):
    """Run inputs/sessile_drop.lmp through ``stages`` (increasing s_sf) and return {s_sf: (cap, sections)}."""
    from pfsph import scene
    from pfsph.analysis.contact_angle import ContactAngle
    from pfsph.dumpio import open_dump
    from pfsph.run import run_deck

    wall = scene.flat_wall(12.0, 12.0, thickness=1.0, lz=10.0)
    drop = scene.droplet(radius=2.0, placement="lattice")
    scene.place_droplet(wall, drop, gap=0.5).write(work / "sessile.data")
    run_deck(INPUTS / "sessile_drop.lmp", work, timeout=300,
             variables={"data": "sessile.data", "slist": " ".join(stages), "wall": "constant", "eq": 100,
                        "ramp": 1000, "settle": 1000, "hold": hold, "maxchunks": 1, "every": 100, "s": s_ff, "sigma": sigma_for_g})
    angles = {}
    for s in stages:
        u = open_dump(work / f"sessile.s{s}.dump")
        n = u.trajectory.n_frames
        res = ContactAngle(u).run(start=n // 2).results
        angles[float(s)] = (float(np.mean(res.theta_cap)), float(np.mean(res.theta_mean)))
        top = u.select_atoms("type 2").positions[:, 2].max()
        assert np.count_nonzero(u.select_atoms("type 1").positions[:, 2] < top) <= 10, f"fluid leaked at s_sf={s}"
    return angles


@pytest.fixture(scope="module")
def sessile(tmp_path_factory):
    """The paper's s_ff = 0.05; the weak first stage lands the drop without overshooting.

    g is chosen for sigma = 0.35 (Bo = 2.7 with the slab sigma 0.131): a stronger pull lands the drop within
    the ramp; with Bo = 1 it is still spreading at the end of these short stages.
    """
    angles = _sessile_angles(tmp_path_factory.mktemp("sessile"), params.PAPER.s_ff, 0.35,
                             ("0.001", "0.01", "0.03", "0.05"), 600)
    angles.pop(0.001)
    return angles


@pytest.fixture(scope="module")
def sessile_calibrated(tmp_path_factory):
    """The calibrated set: s_ff = 0.078 (sigma = 0.25), Bo = 1, s_sf = 0.01, 0.03, 0.06 held 1000 steps each.

    docs/calibration.md section 4 maps the paper's 110 deg onto s_sf = 0.01 and its 60 deg onto 0.06 (held until
    stationary: 114 and 66 deg advancing); these short stages read about 102, 97 and 77 deg (cap fit).
    """
    return _sessile_angles(tmp_path_factory.mktemp("sessile_cal"), params.CALIBRATED.s_ff, params.CALIBRATED.sigma,
                           ("0.01", "0.03", "0.06"), 1000)


@pytest.mark.parametrize("s_ff", sorted(SIGMA_BANDS))
def test_sigma_in_calibrated_band(tmp_path, s_ff):
    from pfsph.lammps_log import read_thermo
    from pfsph.run import run_deck

    run_deck(INPUTS / "surface_tension_slab.lmp", tmp_path, timeout=200,
             variables={"cells": 7, "steps": 3000, "every": 100, "s": s_ff})
    thermo = read_thermo(tmp_path / "log.lammps")[-1]
    sigma = float(np.mean(thermo["v_sigma"][-11:]))  # last 1000 steps
    lo, hi = SIGMA_BANDS[s_ff]
    assert lo <= sigma <= hi, f"slab sigma = {sigma:.3f} at s_ff = {s_ff} left its calibrated band ({lo}, {hi})"


def test_free_drop_sigma_near_calibrated_value(tmp_path):
    from pfsph.analysis.surface_tension import SurfaceTension
    from pfsph.dumpio import STRESS_COLUMNS, open_dump
    from pfsph.run import run_deck

    run_deck(INPUTS / "surface_tension.lmp", tmp_path, timeout=200,
             variables={"R": 2.5, "s": params.CALIBRATED.s_ff, "equil": 1000, "mueq": 30.0, "steps": 2000, "every": 100,
                        "mu": 3.0, "dump": "drop.dump"})
    u = open_dump(tmp_path / "drop.dump", columns=STRESS_COLUMNS)
    res = SurfaceTension(u, h=1.5).run(start=u.trajectory.n_frames // 2).results
    assert float(np.mean(res.pressure)) > 0, "the Laplace pressure of a free drop must be positive"
    sigma = float(np.mean(res.sigma))
    assert 0.85 * 0.25 <= sigma <= 1.15 * 0.25, f"free-drop sigma (r_v = R - 1.5 h) = {sigma:.3f}, not 0.25 +- 15 %"


def test_contact_angle_decreases_with_s_sf(sessile):
    for method in (0, 1):
        th = [sessile[s][method] for s in sorted(sessile)]
        assert th[0] > th[1] > th[2], f"theta0 does not decrease with s_sf: {sessile}"


@pytest.mark.parametrize("drops, s_wet", [("sessile", 0.03), ("sessile_calibrated", 0.06)])
def test_contact_angle_above_90_at_001_below_90_at_wetting_s_sf(request, drops, s_wet):
    """theta0 on either side of 90 deg: the paper's 110 deg at s_sf = 0.01 and 60 deg at 0.03 (s_ff = 0.05);
    in the calibrated set the s_sf for 110 and 60 deg are 0.01 and 0.06.  On the cap fit (within 1 deg on
    synthetic caps); single sections scatter by 5-10 deg."""
    angles = request.getfixturevalue(drops)
    cap_001, sec_001 = angles[0.01]
    cap_wet, sec_wet = angles[s_wet]
    assert cap_001 > 90.0, f"theta0(0.01) = {cap_001:.1f} deg (cap fit; sections {sec_001:.1f}), not above 90"
    assert cap_wet < 90.0, f"theta0({s_wet}) = {cap_wet:.1f} deg (cap fit; sections {sec_wet:.1f}), not below 90"


def test_calibrated_contact_angle_decreases_with_s_sf(sessile_calibrated):
    th = [sessile_calibrated[s][0] for s in sorted(sessile_calibrated)]
    assert th[0] > th[1] > th[2], f"theta0 (cap fit) does not decrease with s_sf: {sessile_calibrated}"
