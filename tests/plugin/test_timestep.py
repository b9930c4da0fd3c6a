"""fix pfsph/dt: the adaptive step recomputed independently from a dump.

Every step the run dumps v, f and the density; the five limits

    velocity      cv  h / (3 vmax)
    acceleration  ca  sqrt(h / (3 amax)),          a = f / m
    viscous       cmu rho_min h^2 / (9 mu_max)
    acoustic      cs  (h/3) / (c + vmax),          c^2 = max_i dP/drho(rho_i)
    dtmax

are recomputed in Python from the dump of step n and compared with the
fix's global vector printed by thermo at step n (the step chosen at the end
of step n, used for step n+1).  Each case makes another criterion bind.  The deck:
tests/decks/drop.lmp (the paper's set, two atom types) with tests/decks/timestep.lmp.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import deck, model, read_dump_frames, run_lammps

from pfsph import params

H = 1.0
#: the vdW EOS as the deck has it: the variables of the include file (inputs/params_paper.lmp), written from
#: pfsph.params (b to 10 decimals there: the limits are compared to 1e-12)
_SET = params.PAPER_LITERAL.lammps_variables()
KT, A, B, SCALE = (float(_SET[name][0]) for name in ("kT", "avdw", "bvdw", "scale"))
NSTEPS = 15


def run_drop(tmp_path, settings, steps):
    """The drop (R = 1.6 h, box 6 h, two atom types) with ``settings`` (mu, dtargs, the velocity)."""
    variables = {**model("paper"), "types": 2, "steps": steps, "setup": deck("timestep.lmp"), **settings}
    return run_lammps(deck("drop.lmp"), tmp_path, vars=variables)


COEFFS_DEFAULT = {"cv": 0.25, "ca": 0.25, "cmu": 1.0, "cs": 0.25, "dtmax": math.inf}

# name -> (deck settings, the criterion that must bind: 1..5)
CASES = {
    "acoustic_default": (dict(mu="0.1", dtargs=""), 4),
    "viscous_huge_mu": (dict(mu="2000.0", dtargs=""), 3),
    "dtmax_tiny": (dict(mu="0.1", dtargs="dtmax 1e-4"), 5),
    "velocity_fast_drop": (dict(vset="yes", vx=20.0, vy=-10.0, vz=5.0, mu="0.1", dtargs="cv 0.1"), 1),
    "acceleration_small_ca": (dict(mu="0.1", dtargs="ca 0.002"), 2),
}


def _dpdrho(rho):
    r = rho / SCALE
    return (KT / (1.0 - B * r) ** 2 - 2.0 * A * r) / SCALE


def expected_limits(frame, coeffs, mu_max):
    v = frame.vec("vx", "vy", "vz")
    a = frame.vec("fx", "fy", "fz") / frame["mass"][:, None]
    rho = frame["f_dens[1]"]
    vmax = np.sqrt((v * v).sum(axis=1).max())
    amax = np.sqrt((a * a).sum(axis=1).max())
    c = math.sqrt(max(0.0, _dpdrho(rho).max()))
    lim = [
        coeffs["cv"] * H / (3.0 * vmax) if vmax > 0 else math.inf,
        coeffs["ca"] * math.sqrt(H / (3.0 * amax)) if amax > 0 else math.inf,
        coeffs["cmu"] * rho.min() * H * H / (9.0 * mu_max) if mu_max > 0 else math.inf,
        coeffs["cs"] * (H / 3.0) / (c + vmax),
        coeffs["dtmax"],
    ]
    return np.array(lim)


def _coeffs(dtargs):
    coeffs = dict(COEFFS_DEFAULT)
    words = dtargs.split()
    for key, value in zip(words[::2], words[1::2]):
        coeffs[key] = float(value)
    return coeffs


@pytest.mark.parametrize("case", list(CASES))
def test_dt_is_min_of_criteria(case, tmp_path):
    settings, binding = CASES[case]
    run = run_drop(tmp_path, settings, NSTEPS)
    thermo = run.thermo()
    frames = read_dump_frames(tmp_path / "dump.txt")
    assert len(frames) == NSTEPS + 1 == len(thermo["Step"])
    coeffs = _coeffs(settings["dtargs"])
    mu_max = float(settings["mu"])

    for k, frame in enumerate(frames):
        assert frame.timestep == thermo["Step"][k]
        limits = expected_limits(frame, coeffs, mu_max)
        got = np.array([thermo[f"f_dt[{n}]"][k] for n in range(3, 8)])
        finite = np.isfinite(limits)
        assert np.array_equal(np.isfinite(got), finite), (k, got, limits)
        np.testing.assert_allclose(got[finite], limits[finite], rtol=1e-12, atol=0.0)
        dt_expected = limits.min()
        for column in ("Dt", "f_dt", "f_dt[1]"):
            assert thermo[column][k] == pytest.approx(dt_expected, rel=1e-12, abs=0.0), column
        assert int(thermo["f_dt[2]"][k]) == int(np.argmin(limits)) + 1
        assert int(thermo["f_dt[2]"][k]) == binding, f"{case}: step {k} limits {limits}"

    # the chosen step is the one LAMMPS integrates with: time advances by it
    dts = thermo["Dt"]
    assert np.all(dts > 0.0)
    np.testing.assert_allclose(np.diff(thermo["Time"]), dts[:-1], rtol=1e-9)
    if binding != 5:
        assert np.ptp(dts) > 0.0, "the adaptive step never changed"


def test_unbounded_limits_are_inf(tmp_path):
    # mu = 0 and no dtmax: the viscous and dtmax limits are reported as inf
    thermo = run_drop(tmp_path, dict(mu="0.0", dtargs=""), 2).thermo()
    assert np.all(np.isinf(thermo["f_dt[5]"])) and np.all(np.isinf(thermo["f_dt[7]"]))
    assert np.all(np.isfinite(thermo["f_dt[3]"])) and np.all(np.isfinite(thermo["f_dt[6]"]))
