"""Bad input decks: each stops with an ERROR that names the problem.

Every case edits one line of a small working deck (or adds/removes one),
and must end with exit status != 0, an ``ERROR`` line with the expected
message, and no crash or hang (60 s timeout).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import read_dump, run_lammps

BASE = {
    "units": "units lj",
    "style": "atom_style atomic",
    "comm": "comm_modify vel yes",
    "lattice": "lattice fcc 39.2",
    "region": "region box block 0 4 0 4 0 4 units box",
    "box": "create_box 2 box",
    "drop": "region drop sphere 2 2 2 1.0 units box",
    "atoms": "create_atoms 1 region drop",
    "mass": "mass * 1.0",
    "pair": "pair_style pfsph 1.0",
    "coeff": "pair_coeff * * 0.05 0.1",
    "dens": "fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scale 16.9975",
    "nve": "fix nve all nve",
    "dt": "fix dt all pfsph/dt",
    "run": "run 2",
}


def deck(**changes):
    """The base deck with lines replaced (a string), removed (None) or a
    ``(before_key, extra_line)`` insertion under the key ``insert``."""
    lines = dict(BASE)
    inserts = changes.pop("insert", [])
    for key, value in changes.items():
        assert key in lines, key
        lines[key] = value
    out = []
    for key, value in lines.items():
        for before, extra in inserts:
            if before == key:
                out.append(extra)
        if value is not None:
            out.append(value)
    return "\n".join(out) + "\n"


# id -> (deck changes, regular expressions the ERROR message must match)
CASES = {
    "missing_pair_coeff_1_2": (
        dict(coeff="pair_coeff 1 1 0.05 0.1\npair_coeff 2 2 0.05 0.1"),
        [r"coefficients for types 1 2 are not set", r"does not mix"],
    ),
    "pair_coeff_too_few": (
        dict(coeff="pair_coeff * * 0.05"),
        [r"needs 'I J s mu \[repulsion F0 rc\]' \(3 arguments"],
    ),
    "pair_coeff_too_many": (
        dict(coeff="pair_coeff * * 0.05 0.1 7"),
        [r"Unknown pair_coeff pfsph keyword '7' \(expected 'repulsion F0 rc'\)"],
    ),
    # the short-range repulsion: pair_coeff I J s mu repulsion F0 rc
    "repulsion_unknown_keyword": (
        dict(coeff="pair_coeff * * 0.05 0.1 repulsoin 5.0 0.25"),
        [r"Unknown pair_coeff pfsph keyword 'repulsoin'"],
    ),
    "repulsion_without_values": (
        dict(coeff="pair_coeff * * 0.05 0.1 repulsion"),
        [r"keyword 'repulsion' needs two values, F0 and rc \(0 given\)"],
    ),
    "repulsion_missing_cutoff": (
        dict(coeff="pair_coeff * * 0.05 0.1 repulsion 5.0"),
        [r"keyword 'repulsion' needs two values, F0 and rc \(1 given\)"],
    ),
    "repulsion_extra_value": (
        dict(coeff="pair_coeff * * 0.05 0.1 repulsion 5.0 0.25 0.3"),
        [r"Unknown pair_coeff pfsph keyword '0.3'"],
    ),
    "repulsion_twice": (
        dict(coeff="pair_coeff * * 0.05 0.1 repulsion 5.0 0.25 repulsion 6.0 0.25"),
        [r"keyword 'repulsion' is given twice"],
    ),
    "repulsion_negative_amplitude": (
        dict(coeff="pair_coeff * * 0.05 0.1 repulsion -5.0 0.25"),
        [r"repulsion amplitude F0 must be >= 0, not -5"],
    ),
    "repulsion_non_numeric_amplitude": (
        dict(coeff="pair_coeff * * 0.05 0.1 repulsion big 0.25"),
        [r"Expected floating point parameter instead of 'big'"],
    ),
    "repulsion_cutoff_zero": (
        dict(coeff="pair_coeff * * 0.05 0.1 repulsion 5.0 0"),
        [r"repulsion cutoff rc must be in \(0, h\] = \(0, 1\] \(a distance\), not 0"],
    ),
    "repulsion_cutoff_negative": (
        dict(coeff="pair_coeff * * 0.05 0.1 repulsion 5.0 -0.25"),
        [r"repulsion cutoff rc must be in \(0, h\]", r"not -0.25"],
    ),
    "repulsion_cutoff_beyond_h": (
        dict(coeff="pair_coeff * * 0.05 0.1 repulsion 5.0 1.5"),
        [r"repulsion cutoff rc must be in \(0, h\] = \(0, 1\]", r"not 1.5"],
    ),
    # pair_style re-issued with a smaller h after the coefficients: caught at init
    "repulsion_cutoff_beyond_new_h": (
        dict(
            coeff="pair_coeff * * 0.05 0.1 repulsion 5.0 0.9",
            insert=[("dens", "pair_style pfsph 0.8")],
        ),
        [r"repulsion cutoff rc = 0.9 for types 1 1 exceeds h = 0.8"],
    ),
    "negative_s": (dict(coeff="pair_coeff * * -0.05 0.1"), [r"strength s must be >= 0, not -0.05"]),
    "negative_mu": (dict(coeff="pair_coeff * * 0.05 -1"), [r"viscosity mu must be >= 0, not -1"]),
    "unknown_pair_keyword": (
        dict(pair="pair_style pfsph 1.0 C 2.0"),
        [r"Unknown pair style pfsph keyword 'C'"],
    ),
    "pair_keyword_without_value": (
        dict(pair="pair_style pfsph 1.0 cohesion"),
        [r"keyword 'cohesion' needs a value"],
    ),
    "cohesion_typo": (
        dict(pair="pair_style pfsph 1.0 cohesion sahred"),
        [r"cohesion must be 'each' or 'shared', not 'sahred'"],
    ),
    "cutoff_zero": (dict(pair="pair_style pfsph 0.0"), [r"cutoff must be > 0, not 0"]),
    "cutoff_negative": (dict(pair="pair_style pfsph -1.0"), [r"cutoff must be > 0, not -1"]),
    "h1_exceeds_h2": (
        dict(pair="pair_style pfsph 1.0 h1 0.9 h2 0.7"),
        [r"h1 = 0.9 exceeds h2 = 0.7"],
    ),
    "h1_outside_unit_interval": (
        dict(pair="pair_style pfsph 1.0 h1 1.5"),
        [r"h1 must be in \(0,1\]", r"not 1.5"],
    ),
    "missing_density_fix": (dict(dens=None, dt=None), [r"requires fix pfsph/density"]),
    "no_ghost_velocities": (dict(comm=None), [r"comm_modify vel yes"]),
    "unknown_eos": (
        dict(dens="fix dens all pfsph/density eos ideal 1.0"),
        [r"Unknown fix pfsph/density equation of state 'ideal'"],
    ),
    "missing_eos_keyword": (
        dict(dens="fix dens all pfsph/density vdw 1.6 3.0 0.33 1.0"),
        [r"expects 'eos vdw \.\.\.' or 'eos linear \.\.\.', not 'vdw'"],
    ),
    "vdw_too_few_values": (
        dict(dens="fix dens all pfsph/density eos vdw 1.6 3.0"),
        [r"eos vdw needs kT a b"],
    ),
    "vdw_kT_zero": (
        dict(dens="fix dens all pfsph/density eos vdw 0.0 3.0 0.3333333333"),
        [r"kT must be > 0, not 0"],
    ),
    "vdw_kT_negative": (
        dict(dens="fix dens all pfsph/density eos vdw -1.6 3.0 0.3333333333"),
        [r"kT must be > 0, not -1.6"],
    ),
    "vdw_b_negative": (
        dict(dens="fix dens all pfsph/density eos vdw 1.6 3.0 -0.3"),
        [r"b must be >= 0, not -0.3"],
    ),
    "vdw_scale_zero": (
        dict(dens="fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scale 0"),
        [r"scale must be > 0, not 0"],
    ),
    "linear_c_zero": (
        dict(dens="fix dens all pfsph/density eos linear 0.0 39.2"),
        [r"eos linear c must be > 0, not 0"],
    ),
    "density_unknown_keyword": (
        dict(dens="fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scale 17 smooth 2"),
        [r"Unknown fix pfsph/density keyword 'smooth'"],
    ),
    # a mistyped keyword is named as a keyword, not read as a number (p0)
    "linear_mistyped_keyword": (
        dict(dens="fix dens all pfsph/density eos linear 1.0 39.2 constnt all 39.2"),
        [r"Unknown fix pfsph/density keyword 'constnt' \(expected p0 or constant\)"],
    ),
    "linear_mistyped_keyword_after_p0": (
        dict(dens="fix dens all pfsph/density eos linear 1.0 39.2 p0 0.5 constnt all 39.2"),
        [r"Unknown fix pfsph/density keyword 'constnt'"],
    ),
    "linear_mistyped_keyword_after_bare_p0": (
        dict(dens="fix dens all pfsph/density eos linear 1.0 39.2 0.5 constnt all 39.2"),
        [r"Unknown fix pfsph/density keyword 'constnt'"],
    ),
    "linear_mistyped_p0": (
        dict(dens="fix dens all pfsph/density eos linear 1.0 39.2 po 0.5"),
        [r"Unknown fix pfsph/density keyword 'po'"],
    ),
    "vdw_mistyped_keyword": (
        dict(dens="fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scael 16.9975"),
        [r"Unknown fix pfsph/density keyword 'scael' \(expected scale or constant\)"],
    ),
    "vdw_scale_without_keyword": (
        dict(dens="fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 16.9975"),
        [r"Unknown fix pfsph/density keyword '16.9975'"],
    ),
    "linear_extra_number": (
        dict(dens="fix dens all pfsph/density eos linear 1.0 39.2 0.5 0.7"),
        [r"Unknown fix pfsph/density keyword '0.7'"],
    ),
    "linear_p0_without_value": (
        dict(dens="fix dens all pfsph/density eos linear 1.0 39.2 p0"),
        [r"keyword p0 needs a value"],
    ),
    "linear_p0_non_numeric": (
        dict(dens="fix dens all pfsph/density eos linear 1.0 39.2 p0 abc"),
        [r"Expected floating point parameter instead of 'abc'"],
    ),
    "linear_p0_twice": (
        dict(dens="fix dens all pfsph/density eos linear 1.0 39.2 0.5 p0 0.5"),
        [r"p0 is given twice"],
    ),
    "vdw_p0": (
        dict(dens="fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scale 17 p0 0.5"),
        [r"keyword p0 belongs to eos linear, not eos vdw"],
    ),
    "linear_scale": (
        dict(dens="fix dens all pfsph/density eos linear 1.0 39.2 scale 17"),
        [r"keyword scale belongs to eos vdw, not eos linear"],
    ),
    "vdw_scale_without_value": (
        dict(dens="fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scale"),
        [r"keyword scale needs a value"],
    ),
    "constant_without_values": (
        dict(dens="fix dens all pfsph/density eos linear 1.0 39.2 constant all"),
        [r"keyword constant needs GROUP RHO"],
    ),
    # keywords come in any order: the limit is checked with the final scale
    "constant_density_singular_scale_after": (
        dict(dens="fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 constant all 39.2 scale 1"),
        [r"constant density 39.2 is beyond the van der Waals limit scale/b = 3"],
    ),
    "constant_group_missing": (
        dict(dens="fix dens all pfsph/density eos vdw 1.6 3.0 0.3333 scale 17 constant nowhere 39.2"),
        [r"constant: group 'nowhere' does not exist"],
    ),
    "constant_density_singular": (
        dict(dens="fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 constant all 39.2"),
        [r"constant density 39.2 is beyond the van der Waals limit scale/b = 3"],
    ),
    "density_fix_not_on_all": (
        dict(
            dens="fix dens inner pfsph/density eos vdw 1.6 3.0 0.3333333333 scale 16.9975",
            insert=[("dens", "region core sphere 2 2 2 0.5 units box\ngroup inner region core")],
        ),
        [r"atoms are outside group inner", r"use group all"],
    ),
    "two_density_fixes": (
        dict(insert=[("nve", "fix dens2 all pfsph/density eos linear 1.0 39.2")]),
        [r"Only one fix pfsph/density"],
    ),
    "density_fix_without_pair": (
        dict(pair="pair_style zero 1.0", coeff="pair_coeff * *", dt=None),
        [r"Fix pfsph/density requires pair_style pfsph"],
    ),
    "dt_negative_cv": (dict(dt="fix dt all pfsph/dt cv -0.1"), [r"pfsph/dt cv must be a finite number > 0, not -0.1"]),
    "dt_unknown_keyword": (dict(dt="fix dt all pfsph/dt cfl 0.1"), [r"Unknown fix pfsph/dt keyword 'cfl'"]),
    "dt_dtmax_zero": (dict(dt="fix dt all pfsph/dt dtmax 0"), [r"pfsph/dt dtmax must be a finite number > 0, not 0"]),
    "dt_keyword_without_value": (dict(dt="fix dt all pfsph/dt cs"), [r"pfsph/dt keyword 'cs' needs a value"]),
    "non_numeric_s": (
        dict(coeff="pair_coeff * * abc 0.1"),
        [r"Expected floating point parameter instead of 'abc'"],
    ),
    "non_numeric_dt_value": (
        dict(dt="fix dt all pfsph/dt cv abc"),
        [r"Expected floating point parameter instead of 'abc'"],
    ),
    "pair_write_unsupported": (
        dict(run="run 0\npair_write 1 1 5 r 0.1 0.9 table.txt PF"),
        [r"single\(\) needs two atoms at the given distance", r"pair_write is not supported"],
    ),
    "respa_unsupported": (
        dict(dt=None, run="run_style respa 2 2\nrun 2"),
        [r"pfsph/density does not support run_style respa"],
    ),
    "non_numeric_cutoff": (
        dict(pair="pair_style pfsph abc"),
        [r"Expected floating point parameter instead of 'abc'"],
    ),
}


def _error_line(output: str) -> str:
    lines = [ln for ln in output.splitlines() if ln.startswith("ERROR")]
    return lines[0] if lines else ""


def _run_bad(text, tmp_path, nprocs=1):
    run = run_lammps(text, tmp_path, nprocs=nprocs, check=False, timeout=60)
    assert run.returncode != 0, "LAMMPS accepted a bad deck"
    message = _error_line(run.output)
    assert message, f"no ERROR line in the output:\n{run.output[-2000:]}"
    # an orderly stop, not a crash
    assert "Segmentation" not in run.output and "signal" not in run.stderr.lower()
    return message


def test_base_deck_runs(tmp_path):
    run = run_lammps(deck(), tmp_path, timeout=60)
    assert "ERROR" not in run.output


@pytest.mark.parametrize("case", list(CASES))
def test_bad_input(case, tmp_path):
    changes, patterns = CASES[case]
    message = _run_bad(deck(**dict(changes)), tmp_path)
    for pattern in patterns:
        assert re.search(pattern, message), f"{pattern!r} not in {message!r}"


def _density_and_pressure(dens, tmp_path):
    """run 0 with fix line ``dens``: (the run, dumped density and pressure)."""
    text = deck(
        dens=dens,
        insert=[
            ("run", "dump d all custom 1 p.txt id f_dens[1] f_dens[2]\ndump_modify d format float %.17g")
        ],
        run="run 0",
    )
    run = run_lammps(text, tmp_path, timeout=60)
    frame = read_dump(tmp_path / "p.txt")
    return run, frame["f_dens[1]"], frame["f_dens[2]"]


def test_linear_p0_keyword_and_deprecated_bare_number(tmp_path):
    # 'p0 P0' is the syntax; a bare number after rho0 still means p0 (the
    # reference tests write it so) but warns.  Both give P = c^2 (rho - rho0) + p0.
    fix = "fix dens all pfsph/density eos linear 1.0 39.2"
    kw_run, rho, p_kw = _density_and_pressure(f"{fix} p0 0.5", tmp_path / "keyword")
    bare_run, rho_bare, p_bare = _density_and_pressure(f"{fix} 0.5", tmp_path / "bare")
    np.testing.assert_array_equal(rho_bare, rho)
    np.testing.assert_array_equal(p_bare, p_kw)
    np.testing.assert_allclose(p_kw, 1.0 * (rho - 39.2) + 0.5, rtol=0, atol=1e-12)
    assert "deprecated" not in kw_run.output
    warning = r"WARNING: .*bare p0 after rho0 is deprecated; write 'eos linear 1.0 39.2 p0 0.5'"
    assert re.search(warning, bare_run.output), bare_run.output[-2000:]


def test_density_keywords_in_any_order(tmp_path):
    # scale may follow constant; same densities and pressures either way
    eos = "fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333"
    _, rho_a, p_a = _density_and_pressure(f"{eos} scale 16.9975 constant all 39.2", tmp_path / "a")
    _, rho_b, p_b = _density_and_pressure(f"{eos} constant all 39.2 scale 16.9975", tmp_path / "b")
    np.testing.assert_array_equal(rho_a, np.full_like(rho_a, 39.2))
    np.testing.assert_array_equal(rho_b, rho_a)
    np.testing.assert_array_equal(p_b, p_a)


SINGULAR_RE = re.compile(
    r"singular for atom (\d+) at step (\d+): density (\S+) reaches the limit scale/b = (\S+)"
)


def test_singular_vdw_paper_parameters(tmp_path):
    # the paper's a = 3, b = 1/3, kT = 1.6 without rescaling: the limit
    # scale/b = 3 lies far below the fluid density ~39; every atom crosses it,
    # so the lowest atom ID (1) is named
    text = deck(dens="fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scale 1")
    message = _run_bad(text, tmp_path)
    m = SINGULAR_RE.search(message)
    assert m, message
    atom, step, rho, limit = int(m[1]), int(m[2]), float(m[3]), float(m[4])
    assert (atom, step) == (1, 0)
    assert limit == pytest.approx(3.0, rel=1e-9)
    assert rho > 3.0


@pytest.mark.parametrize("nprocs", [1, 2])
def test_singular_vdw_names_lowest_crossing_atom(tmp_path, nprocs):
    # with scale 10 the limit is 30: only atoms inside the drop cross it.
    # The message must name the lowest such ID, its density and the step.
    # the density does not depend on the EOS: take it from a run with a safe scale
    safe = deck(
        insert=[("run", "dump d all custom 1 rho.txt id f_dens[1]\ndump_modify d format float %.17g")],
        run="run 0",
    )
    run_lammps(safe, tmp_path / "ref", timeout=60)
    frame = read_dump(tmp_path / "ref" / "rho.txt")
    rho = frame["f_dens[1]"]
    limit = 10.0 / 0.3333333333
    crossing = frame["id"][rho >= limit]
    assert 0 < len(crossing) < len(rho), "scale 10 must leave some atoms below the limit"
    expected = int(crossing.min())
    assert expected > 1

    text = deck(
        dens="fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scale 10.0",
        insert=[("nve", "reset_timestep 1234")],
    )
    message = _run_bad(text, tmp_path / "bad", nprocs=nprocs)
    m = SINGULAR_RE.search(message)
    assert m, message
    assert int(m[1]) == expected
    assert int(m[2]) == 1234
    assert float(m[3]) == pytest.approx(rho[frame["id"] == expected][0], rel=1e-12)
    assert float(m[4]) == pytest.approx(limit, rel=1e-9)
