"""Bad input decks: each stops with an ERROR that names the problem.

Every case changes one piece of a small working deck, ``tests/decks/bad_input.lmp``, through
``-var`` (a line's words, a line left out or added), and must end with exit status != 0, an
``ERROR`` line with the expected message, and no crash or hang (60 s timeout).  The deck runs the
calibrated model set; a case that needs the model's numbers names the deck's variables
(``${kT}``, ``${rho0}`` ...), which the params include defines.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import deck, model, read_dump, run_lammps

from pfsph import params

DECK = deck("bad_input.lmp")
RHO0 = f"{params.NUMBER_DENSITY:g}"
#: the vdW EOS of the model set, as the deck writes it (the default of -var eos)
VDW = "eos vdw ${kT} ${avdw} ${bvdw}"

# id -> (deck variables, regular expressions the ERROR message must match)
CASES = {
    "missing_pair_coeff_1_2": (dict(coeffs="diagonal"), [r"coefficients for types 1 2 are not set", r"does not mix"]),
    "pair_coeff_too_few": (dict(mu=""), [r"needs 'I J s mu \[repulsion F0 rc\]' \(3 arguments"]),
    "pair_coeff_too_many": (
        dict(coeffkw="7"), [r"Unknown pair_coeff pfsph keyword '7' \(expected 'repulsion F0 rc'\)"]),
    # the short-range repulsion: pair_coeff I J s mu repulsion F0 rc
    "repulsion_unknown_keyword": (
        dict(coeffkw="repulsoin 5.0 0.25"), [r"Unknown pair_coeff pfsph keyword 'repulsoin'"]),
    "repulsion_without_values": (
        dict(coeffkw="repulsion"), [r"keyword 'repulsion' needs two values, F0 and rc \(0 given\)"]),
    "repulsion_missing_cutoff": (
        dict(coeffkw="repulsion 5.0"), [r"keyword 'repulsion' needs two values, F0 and rc \(1 given\)"]),
    "repulsion_extra_value": (dict(coeffkw="repulsion 5.0 0.25 0.3"), [r"Unknown pair_coeff pfsph keyword '0.3'"]),
    "repulsion_twice": (
        dict(coeffkw="repulsion 5.0 0.25 repulsion 6.0 0.25"), [r"keyword 'repulsion' is given twice"]),
    "repulsion_negative_amplitude": (
        dict(coeffkw="repulsion -5.0 0.25"), [r"repulsion amplitude F0 must be >= 0, not -5"]),
    "repulsion_non_numeric_amplitude": (
        dict(coeffkw="repulsion big 0.25"), [r"Expected floating point parameter instead of 'big'"]),
    "repulsion_cutoff_zero": (
        dict(coeffkw="repulsion 5.0 0"), [r"repulsion cutoff rc must be in \(0, h\] = \(0, 1\] \(a distance\), not 0"]),
    "repulsion_cutoff_negative": (
        dict(coeffkw="repulsion 5.0 -0.25"), [r"repulsion cutoff rc must be in \(0, h\]", r"not -0.25"]),
    "repulsion_cutoff_beyond_h": (
        dict(coeffkw="repulsion 5.0 1.5"), [r"repulsion cutoff rc must be in \(0, h\] = \(0, 1\]", r"not 1.5"]),
    # pair_style re-issued with a smaller h after the coefficients: caught at init
    "repulsion_cutoff_beyond_new_h": (
        dict(coeffkw="repulsion 5.0 0.9", recut=0.8), [r"repulsion cutoff rc = 0.9 for types 1 1 exceeds h = 0.8"]),
    "negative_s": (dict(s=-0.05), [r"strength s must be >= 0, not -0.05"]),
    "negative_mu": (dict(mu=-1), [r"viscosity mu must be >= 0, not -1"]),
    "unknown_pair_keyword": (dict(pairkw="C 2.0"), [r"Unknown pair style pfsph keyword 'C'"]),
    "pair_keyword_without_value": (dict(pairkw="cohesion"), [r"keyword 'cohesion' needs a value"]),
    "cohesion_typo": (dict(pairkw="cohesion sahred"), [r"cohesion must be 'each' or 'shared', not 'sahred'"]),
    "cutoff_zero": (dict(cutoff="0.0"), [r"cutoff must be > 0, not 0"]),
    "cutoff_negative": (dict(cutoff="-1.0"), [r"cutoff must be > 0, not -1"]),
    "h1_exceeds_h2": (dict(pairkw="h1 0.9 h2 0.7"), [r"h1 = 0.9 exceeds h2 = 0.7"]),
    "h1_outside_unit_interval": (dict(pairkw="h1 1.5"), [r"h1 must be in \(0,1\]", r"not 1.5"]),
    "missing_density_fix": (dict(density="no"), [r"requires fix pfsph/density"]),
    "no_ghost_velocities": (dict(comm="no"), [r"comm_modify vel yes"]),
    "unknown_eos": (dict(eos="eos ideal 1.0"), [r"Unknown fix pfsph/density equation of state 'ideal'"]),
    "missing_eos_keyword": (
        dict(eos="vdw ${kT} ${avdw} 0.33 1.0"), [r"expects 'eos vdw \.\.\.' or 'eos linear \.\.\.', not 'vdw'"]),
    "vdw_too_few_values": (dict(eos="eos vdw ${kT} ${avdw}"), [r"eos vdw needs kT a b"]),
    "vdw_kT_zero": (dict(eos="eos vdw 0.0 ${avdw} ${bvdw}"), [r"kT must be > 0, not 0"]),
    "vdw_kT_negative": (
        dict(eos="eos vdw -${kT} ${avdw} ${bvdw}"), [rf"kT must be > 0, not -{params.CALIBRATED.eos_kT:g}"]),
    "vdw_b_negative": (dict(eos="eos vdw ${kT} ${avdw} -0.3"), [r"b must be >= 0, not -0.3"]),
    "vdw_scale_zero": (dict(eos=f"{VDW} scale 0"), [r"scale must be > 0, not 0"]),
    "linear_c_zero": (dict(eos="eos linear 0.0 ${rho0}"), [r"eos linear c must be > 0, not 0"]),
    "density_unknown_keyword": (dict(eos=f"{VDW} scale 17 smooth 2"), [r"Unknown fix pfsph/density keyword 'smooth'"]),
    # a mistyped keyword is named as a keyword, not read as a number (p0)
    "linear_mistyped_keyword": (
        dict(eos="eos linear 1.0 ${rho0} constnt all ${rho0}"),
        [r"Unknown fix pfsph/density keyword 'constnt' \(expected p0 or constant\)"]),
    "linear_mistyped_keyword_after_p0": (
        dict(eos="eos linear 1.0 ${rho0} p0 0.5 constnt all ${rho0}"),
        [r"Unknown fix pfsph/density keyword 'constnt'"]),
    "linear_mistyped_keyword_after_bare_p0": (
        dict(eos="eos linear 1.0 ${rho0} 0.5 constnt all ${rho0}"), [r"Unknown fix pfsph/density keyword 'constnt'"]),
    "linear_mistyped_p0": (dict(eos="eos linear 1.0 ${rho0} po 0.5"), [r"Unknown fix pfsph/density keyword 'po'"]),
    "vdw_mistyped_keyword": (
        dict(eos=f"{VDW} scael ${{scale}}"),
        [r"Unknown fix pfsph/density keyword 'scael' \(expected scale or constant\)"]),
    "vdw_scale_without_keyword": (
        dict(eos=f"{VDW} ${{scale}}"), [rf"Unknown fix pfsph/density keyword '{params.VDW_SCALE:g}'"]),
    "linear_extra_number": (dict(eos="eos linear 1.0 ${rho0} 0.5 0.7"), [r"Unknown fix pfsph/density keyword '0.7'"]),
    "linear_p0_without_value": (dict(eos="eos linear 1.0 ${rho0} p0"), [r"keyword p0 needs a value"]),
    "linear_p0_non_numeric": (
        dict(eos="eos linear 1.0 ${rho0} p0 abc"), [r"Expected floating point parameter instead of 'abc'"]),
    "linear_p0_twice": (dict(eos="eos linear 1.0 ${rho0} 0.5 p0 0.5"), [r"p0 is given twice"]),
    "vdw_p0": (dict(eos=f"{VDW} scale 17 p0 0.5"), [r"keyword p0 belongs to eos linear, not eos vdw"]),
    "linear_scale": (
        dict(eos="eos linear 1.0 ${rho0} scale 17"), [r"keyword scale belongs to eos vdw, not eos linear"]),
    "vdw_scale_without_value": (dict(eos=f"{VDW} scale"), [r"keyword scale needs a value"]),
    "constant_without_values": (dict(eos="eos linear 1.0 ${rho0} constant all"), [r"keyword constant needs GROUP RHO"]),
    # keywords come in any order: the limit is checked with the final scale (the paper's EOS, unscaled,
    # is singular at the model's density)
    "constant_density_singular_scale_after": (
        dict(eos=f"{VDW} constant all ${{rho0}} scale 1"),
        [rf"constant density {RHO0} is beyond the van der Waals limit scale/b = 3"]),
    "constant_group_missing": (
        dict(eos=f"{VDW} scale 17 constant nowhere ${{rho0}}"), [r"constant: group 'nowhere' does not exist"]),
    "constant_density_singular": (
        dict(eos=f"{VDW} constant all ${{rho0}}"),
        [rf"constant density {RHO0} is beyond the van der Waals limit scale/b = 3"]),
    "density_fix_not_on_all": (dict(dgroup="inner"), [r"atoms are outside group inner", r"use group all"]),
    "two_density_fixes": (dict(dens2="yes"), [r"Only one fix pfsph/density"]),
    "density_fix_without_pair": (
        dict(pair="zero", s="", mu="", dt="no"), [r"Fix pfsph/density requires pair_style pfsph"]),
    "dt_negative_cv": (dict(dtkw="cv -0.1"), [r"pfsph/dt cv must be a finite number > 0, not -0.1"]),
    "dt_unknown_keyword": (dict(dtkw="cfl 0.1"), [r"Unknown fix pfsph/dt keyword 'cfl'"]),
    "dt_dtmax_zero": (dict(dtkw="dtmax 0"), [r"pfsph/dt dtmax must be a finite number > 0, not 0"]),
    "dt_keyword_without_value": (dict(dtkw="cs"), [r"pfsph/dt keyword 'cs' needs a value"]),
    "non_numeric_s": (dict(s="abc"), [r"Expected floating point parameter instead of 'abc'"]),
    "non_numeric_dt_value": (dict(dtkw="cv abc"), [r"Expected floating point parameter instead of 'abc'"]),
    "pair_write_unsupported": (
        dict(steps=0, pairwrite="yes"),
        [r"single\(\) needs two atoms at the given distance", r"pair_write is not supported"]),
    "respa_unsupported": (dict(dt="no", respa="yes"), [r"pfsph/density does not support run_style respa"]),
    "non_numeric_cutoff": (dict(cutoff="abc"), [r"Expected floating point parameter instead of 'abc'"]),
}


def run_deck(tmp_path, nprocs=1, check=True, **variables):
    """The deck with the calibrated model set and ``variables`` (-var NAME VALUE)."""
    return run_lammps(DECK, tmp_path, nprocs=nprocs, vars={**model("calibrated"), **variables}, check=check,
                      timeout=60)


def _error_line(output: str) -> str:
    lines = [ln for ln in output.splitlines() if ln.startswith("ERROR")]
    return lines[0] if lines else ""


def _run_bad(tmp_path, nprocs=1, **variables):
    run = run_deck(tmp_path, nprocs=nprocs, check=False, **variables)
    assert run.returncode != 0, "LAMMPS accepted a bad deck"
    message = _error_line(run.output)
    assert message, f"no ERROR line in the output:\n{run.output[-2000:]}"
    # an orderly stop, not a crash
    assert "Segmentation" not in run.output and "signal" not in run.stderr.lower()
    return message


def test_base_deck_runs(tmp_path):
    run = run_deck(tmp_path)
    assert _error_line(run.output) == ""
    assert run.thermo()["Step"][-1] == 2


def test_every_case_changes_a_variable_of_the_deck():
    text = DECK.read_text()
    for case, (changes, _) in CASES.items():
        for name in changes:
            assert re.search(rf"^variable +{name} index ", text, re.M) or name == "s", (case, name)


@pytest.mark.parametrize("case", list(CASES))
def test_bad_input(case, tmp_path):
    changes, patterns = CASES[case]
    message = _run_bad(tmp_path, **changes)
    for pattern in patterns:
        assert re.search(pattern, message), f"{pattern!r} not in {message!r}"


def _density_and_pressure(eos, tmp_path):
    """run 0 with fix pfsph/density ``eos``: (the run, dumped density and pressure)."""
    run = run_deck(tmp_path, eos=eos, dump="yes", steps=0)
    frame = read_dump(tmp_path / "rho.txt")
    return run, frame["f_dens[1]"], frame["f_dens[2]"]


def test_linear_p0_keyword_and_deprecated_bare_number(tmp_path):
    # 'p0 P0' is the syntax; a bare number after rho0 still means p0 (the
    # reference tests write it so) but warns.  Both give P = c^2 (rho - rho0) + p0.
    eos = "eos linear 1.0 ${rho0}"
    kw_run, rho, p_kw = _density_and_pressure(f"{eos} p0 0.5", tmp_path / "keyword")
    bare_run, rho_bare, p_bare = _density_and_pressure(f"{eos} 0.5", tmp_path / "bare")
    np.testing.assert_array_equal(rho_bare, rho)
    np.testing.assert_array_equal(p_bare, p_kw)
    np.testing.assert_allclose(p_kw, 1.0 * (rho - params.NUMBER_DENSITY) + 0.5, rtol=0, atol=1e-12)
    assert "deprecated" not in kw_run.output
    warning = rf"WARNING: .*bare p0 after rho0 is deprecated; write 'eos linear 1.0 {RHO0} p0 0.5'"
    assert re.search(warning, bare_run.output), bare_run.output[-2000:]


def test_density_keywords_in_any_order(tmp_path):
    # scale may follow constant; same densities and pressures either way
    _, rho_a, p_a = _density_and_pressure(f"{VDW} scale ${{scale}} constant all ${{rho0}}", tmp_path / "a")
    _, rho_b, p_b = _density_and_pressure(f"{VDW} constant all ${{rho0}} scale ${{scale}}", tmp_path / "b")
    np.testing.assert_array_equal(rho_a, np.full_like(rho_a, params.NUMBER_DENSITY))
    np.testing.assert_array_equal(rho_b, rho_a)
    np.testing.assert_array_equal(p_b, p_a)


SINGULAR_RE = re.compile(
    r"singular for atom (\d+) at step (\d+): density (\S+) reaches the limit scale/b = (\S+)"
)


def test_singular_vdw_paper_parameters(tmp_path):
    # the paper's a = 3, b = 1/3, kT = 1.6 without rescaling: the limit
    # scale/b = 3 lies far below the fluid density ~39; every atom crosses it,
    # so the lowest atom ID (1) is named
    message = _run_bad(tmp_path, eos=f"{VDW} scale 1")
    m = SINGULAR_RE.search(message)
    assert m, message
    atom, step, rho, limit = int(m[1]), int(m[2]), float(m[3]), float(m[4])
    assert (atom, step) == (1, 0)
    assert limit == pytest.approx(1.0 / params.CALIBRATED.eos_b, rel=1e-9)
    assert rho > limit


@pytest.mark.parametrize("nprocs", [1, 2])
def test_singular_vdw_names_lowest_crossing_atom(tmp_path, nprocs):
    # with scale 10 the limit is 30: only atoms inside the drop cross it.
    # The message must name the lowest such ID, its density and the step.
    # the density does not depend on the EOS: take it from a run with a safe scale
    _, rho, _ = _density_and_pressure(f"{VDW} scale ${{scale}}", tmp_path / "ref")
    frame = read_dump(tmp_path / "ref" / "rho.txt")
    limit = 10.0 / params.CALIBRATED.eos_b
    crossing = frame["id"][rho >= limit]
    assert 0 < len(crossing) < len(rho), "scale 10 must leave some atoms below the limit"
    expected = int(crossing.min())
    assert expected > 1

    message = _run_bad(tmp_path / "bad", nprocs=nprocs, eos=f"{VDW} scale 10.0", first=1234)
    m = SINGULAR_RE.search(message)
    assert m, message
    assert int(m[1]) == expected
    assert int(m[2]) == 1234
    assert float(m[3]) == pytest.approx(rho[frame["id"] == expected][0], rel=1e-12)
    assert float(m[4]) == pytest.approx(limit, rel=1e-9)
