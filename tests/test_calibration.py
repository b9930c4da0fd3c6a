"""Fast regression of the calibrated physics (docs/calibration.md).

Small drops and short runs of the shipped decks, one core:

* a free drop of R = 2 h (inputs/surface_tension.lmp, s_ff = 0.05, cohesion
  shared): the Young-Laplace surface tension sigma = R dP / 2 stays in its
  calibrated band;
* a sessile drop of R = 2 h on a 1 h wall with constant wall density
  (inputs/sessile_drop.lmp, Bo = 1) taken through s_sf = 0.001, 0.01, 0.03, 0.05
  in increasing order (each angle approached from above, as the drop spreads;
  the first, weak stage lets the drop land without overshooting): the
  contact angle decreases with s_sf, is above 90 deg at s_sf = 0.01 and below
  90 deg at s_sf = 0.03.  These are the paper's statements (110 deg at 0.01,
  60 deg at 0.03); the model's full mapping, its hysteresis window and why
  only these statements are tested are in docs/calibration.md.

The long calibration runs are scripts (calibration/), not tests.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
INPUTS = REPO / "inputs"

#: calibrated band of sigma for this short R = 2 h run (docs/calibration.md: 0.35 +- 0.01 at mu = 1, 3000 steps;
#: per-drop sigma between R = 2 and 4 h scatters by about 20 %)
SIGMA_BAND = (0.28, 0.45)


@pytest.fixture(scope="module")
def sessile(tmp_path_factory):
    from pfsph import scene
    from pfsph.analysis.contact_angle import ContactAngle
    from pfsph.dumpio import open_dump
    from pfsph.run import run_deck

    work = tmp_path_factory.mktemp("sessile")
    wall = scene.flat_wall(12.0, 12.0, thickness=1.0, lz=10.0)
    drop = scene.droplet(radius=2.0, placement="lattice")
    scene.place_droplet(wall, drop, gap=0.5).write(work / "sessile.data")
    stages = ("0.001", "0.01", "0.03", "0.05")
    run_deck(INPUTS / "sessile_drop.lmp", work, timeout=300,
             variables={"data": "sessile.data", "slist": " ".join(stages), "wall": "constant", "eq": 100,
                        "ramp": 1000, "settle": 1000, "hold": 600, "every": 100, "sigma": 0.35})
    angles = {}
    for s in stages[1:]:
        u = open_dump(work / f"sessile.s{s}.dump")
        n = u.trajectory.n_frames
        res = ContactAngle(u).run(start=n // 2).results
        angles[float(s)] = (float(np.mean(res.theta_cap)), float(np.mean(res.theta_mean)))
        top = u.select_atoms("type 2").positions[:, 2].max()
        assert np.count_nonzero(u.select_atoms("type 1").positions[:, 2] < top) <= 10, f"fluid leaked at s_sf={s}"
    return angles


def test_sigma_in_calibrated_band(tmp_path):
    from pfsph.analysis.surface_tension import SurfaceTension
    from pfsph.dumpio import STRESS_COLUMNS, open_dump
    from pfsph.run import run_deck

    run_deck(INPUTS / "surface_tension.lmp", tmp_path, timeout=200,
             variables={"R": 2.0, "steps": 2000, "every": 100, "mu": 3.0, "dump": "drop.dump"})
    u = open_dump(tmp_path / "drop.dump", columns=STRESS_COLUMNS)
    res = SurfaceTension(u).run(start=u.trajectory.n_frames // 2).results
    sigma = float(np.mean(res.sigma))
    assert SIGMA_BAND[0] <= sigma <= SIGMA_BAND[1], f"sigma = {sigma:.3f} left the calibrated band {SIGMA_BAND}"
    assert float(np.mean(res.pressure)) > 0, "the Laplace pressure of a free drop must be positive"


def test_contact_angle_decreases_with_s_sf(sessile):
    for method in (0, 1):
        th = [sessile[s][method] for s in sorted(sessile)]
        assert th[0] > th[1] > th[2], f"theta0 does not decrease with s_sf: {sessile}"


def test_contact_angle_hydrophobic_at_001_hydrophilic_at_003(sessile):
    """On the cap fit (within 1 deg on synthetic caps); single sections scatter by 5-10 deg."""
    cap_001, sec_001 = sessile[0.01]
    cap_003, sec_003 = sessile[0.03]
    assert cap_001 > 90.0, f"theta0(0.01) = {cap_001:.1f} deg (cap fit; sections {sec_001:.1f}), not above 90"
    assert cap_003 < 90.0, f"theta0(0.03) = {cap_003:.1f} deg (cap fit; sections {sec_003:.1f}), not below 90"
