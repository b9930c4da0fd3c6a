"""The one home of the model's numbers (pfsph.params, pfsph.eos) agrees with its users and its sources.

* the deck include files in inputs/ are exactly what pfsph.params writes;
* no deck repeats a number of the model set (s_ff, vdW scale, density) as a literal;
* the calibration numbers in pfsph.params agree with the rows of results/calibration/*.csv;
* the vdW scale is the liquid zero-pressure root; pfsph.eos agrees with the independent reference model
  (tests/reference_model.py, which is checked against LAMMPS) and its energy has du/drho = P/rho^2.
"""

import csv
import re
from pathlib import Path

import numpy as np
import pytest

from pfsph import eos, params
from pfsph.errors import ParameterError

REPO = Path(__file__).resolve().parents[2]
RESULTS = REPO / "results" / "calibration"


@pytest.mark.parametrize("name", sorted(params.MODEL_SETS))
def test_include_files_are_written_from_params(name):
    path = REPO / "inputs" / f"params_{name}.lmp"
    assert path.read_text() == params.lammps_include(params.model_set(name)), (
        f"{path} is out of date: run `python -m pfsph.params --write`")


def _code_lines(path):
    for line in path.read_text().splitlines():
        code = line.split("#", 1)[0]
        if code.strip():
            yield code


@pytest.mark.parametrize("deck", sorted(str(p.relative_to(REPO)) for p in [*(REPO / "inputs").glob("*.lmp"),
                                                                         *(REPO / "tests" / "decks").rglob("*.lmp")]
                                        if not p.name.startswith("params_")))
def test_decks_take_the_model_set_from_the_include_file(deck):
    literals = {f"{params.CALIBRATED.s_ff:g}", f"{params.VDW_SCALE:g}", f"{params.NUMBER_DENSITY:g}"}
    for code in _code_lines(REPO / deck):
        for token in re.findall(r"(?<![\w.])\d+\.\d+(?![\w.])", code):
            assert token not in literals, f"{deck}: '{code.strip()}' repeats {token} of pfsph.params"


def test_vdw_scale_is_the_liquid_zero_pressure_root():
    model = params.CALIBRATED.eos
    assert params.VDW_SCALE == pytest.approx(16.9975, abs=5e-5)  # literal: the value docs/model.md quotes
    assert abs(float(model.pressure(params.NUMBER_DENSITY))) < 1e-4
    assert float(model.sound_speed_sq(params.NUMBER_DENSITY)) > 0, "rho0 must lie on the stable (liquid) branch"
    assert params.PAPER.eos_b * params.PAPER.number_density > 1, "the unscaled paper EOS is singular at rho0"
    paper = params.PAPER
    assert bool(eos.VanDerWaals(paper.eos_kT, paper.eos_a, paper.eos_b).singular(params.NUMBER_DENSITY))


def test_eos_agrees_with_the_reference_model():
    from reference_model import LinearEOS, VdwEOS

    rho = np.linspace(20.0, 50.0, 31)
    ours, ref = params.CALIBRATED.eos, VdwEOS(params.PAPER.eos_kT, params.PAPER.eos_a, params.PAPER.eos_b, params.VDW_SCALE)
    np.testing.assert_allclose(ours.pressure(rho), ref.pressure(rho), rtol=1e-13)
    np.testing.assert_allclose(ours.internal_energy(rho), ref.energy(rho), rtol=1e-13)
    lin, lref = eos.Linear(1.3, params.NUMBER_DENSITY, 0.7), LinearEOS(1.3, params.NUMBER_DENSITY, 0.7)
    np.testing.assert_allclose(lin.pressure(rho), lref.pressure(rho), rtol=1e-13)
    np.testing.assert_allclose(lin.internal_energy(rho), lref.energy(rho), rtol=1e-13)


@pytest.mark.parametrize("model", [params.CALIBRATED.eos, eos.Linear(1.3, params.NUMBER_DENSITY, 0.7)])
def test_eos_energy_and_sound_speed_are_derivatives(model):
    rho, d = np.linspace(25.0, 48.0, 12), 1e-5
    du = (model.internal_energy(rho + d) - model.internal_energy(rho - d)) / (2 * d)
    np.testing.assert_allclose(du, model.pressure(rho) / rho**2, rtol=1e-6, atol=1e-9)
    dp = (model.pressure(rho + d) - model.pressure(rho - d)) / (2 * d)
    np.testing.assert_allclose(dp, model.sound_speed_sq(rho), rtol=1e-6)


def _rows(table):
    with open(RESULTS / f"{table}.csv", newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_slab_sigma_matches_the_calibration_table():
    # the calibration's setup (slab-shared-s<s_ff>); the rows that vary the setup measure the method's spread
    measured = {float(r["s_ff"]): float(r["sigma"]) for r in _rows("sigma_slab")
                if r["name"] == f"slab-shared-s{float(r['s_ff']):g}"}
    assert set(params.SLAB_SIGMA) <= set(measured)
    for s_ff, sigma in params.SLAB_SIGMA.items():
        assert sigma == pytest.approx(measured[s_ff], abs=0.005), f"SLAB_SIGMA[{s_ff}]"
    assert params.slab_sigma(params.CALIBRATED.s_ff) == params.CALIBRATED.sigma
    assert params.slab_sigma(params.PAPER_LITERAL.s_ff) == params.PAPER_LITERAL.sigma


def test_calibrated_theta_matches_the_held_stages():
    rows = _rows("contact_angle")
    branch = {case: {float(r["s_sf"]): float(r["theta_cap"]) for r in rows if r["case"] == case}
              for case in ("R2-const-t1-up-st2-sff0.078", "R2-const-t1-down-st2-sff0.078")}
    for s_sf, (advancing, receding) in params.CALIBRATED_THETA.items():
        assert advancing == pytest.approx(branch["R2-const-t1-up-st2-sff0.078"][s_sf], abs=0.06)
        assert receding == pytest.approx(branch["R2-const-t1-down-st2-sff0.078"][s_sf], abs=0.06)
    for theta, s_sf in params.S_SF_FOR_PAPER_THETA.items():
        lo, hi = sorted(np.interp(s_sf, sorted(params.CALIBRATED_THETA),
                                  [params.CALIBRATED_THETA[k][i] for k in sorted(params.CALIBRATED_THETA)])
                        for i in (0, 1))
        assert lo - 5.0 <= theta <= hi + 5.0, f"{theta} deg is not near the window at s_sf = {s_sf}"


def test_s_sf_table_lookups():
    assert params.s_sf_for_theta(110) == 0.01
    assert params.theta_for_s_sf(0.06) == 60.0
    assert params.theta_for_s_sf(0.02) is None
    for theta in (40, 25, 95):
        with pytest.raises(ParameterError, match=f"theta0 = {theta}"):
            params.s_sf_for_theta(theta)
    with pytest.raises(ParameterError, match="unknown parameter set 'papr'"):
        params.model_set("papr")
