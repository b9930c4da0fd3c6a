"""pair pfsph/omp and fix pfsph/density/omp against the plain styles.

The /omp styles split the pair loops over OpenMP threads (``package omp N``
sets the count).  Their results must be those of pair pfsph and fix
pfsph/density up to the order of floating-point sums: per-atom forces,
density, pressure, per-atom energy and virial (``compute pe/atom``,
``compute stress/atom``), thermo pe, the EOS energy and the pressure tensor,
after the setup force evaluation (step 0) and after 50 steps.  Error norm
as in ``test_reference_forces.py``: for each quantity max_i |omp_i -
plain_i| / max_i |plain_i| < 1e-10 (the pressure tensor normalised by its
largest component).

Scenes: a drop on a constant-density wall (fixed z boundary, fix pfsph/dt,
two atom types) and a periodic bulk box with displaced lattice sites; both
EOSs, newton on and off; and a two-type bulk box with the short-range
repulsion on two of its three type pairs.  The /omp styles are reached both ways LAMMPS
offers: ``-sf omp -pk omp 2`` on the command line with the plain deck, and
``pair_style pfsph/omp`` / ``fix pfsph/density/omp`` with ``package omp
N`` (N = 1 or 2) in the deck.  Then fix adapt (which finds the /omp style
through the suffix), a restart file written and read by the /omp style,
single() (compute pair/local), 2 MPI ranks x 2 threads, and the error
without ``package omp``.

The decks: tests/decks/omp.lmp (the calibrated set) with a scene omp_<scene>.lmp and omp_output.lmp
(or omp_adapt.lmp, omp_restart_write.lmp, omp_pair_local.lmp); omp_restart_read.lmp.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import deck, model, read_dump_frames, run_lammps

RTOL = 1e-10
STEPS = 50
EOS = ("vdw", "linear")
SCENES = ("drop", "bulk", "bulk_repulsion")

SUFFIX_2 = ("-sf", "omp", "-pk", "omp", "2")
PRESSURE = ("Pxx", "Pyy", "Pzz", "Pxy", "Pxz", "Pyz")


def omp_vars(scene, eos, newton, threads=None, steps=STEPS, **more):
    """The -var of tests/decks/omp.lmp; ``threads``: the /omp styles by name with ``package omp threads``."""
    return {**model("calibrated"), "scene": scene, "eos": eos, "newton": newton, "threads": threads or 0,
            "steps": steps, **more}


def run(folder, variables, nprocs=1, extra_args=(), setup=None):
    if setup is not None:
        variables = {**variables, "setup": deck(setup)}
    return run_lammps(deck("omp.lmp"), folder, nprocs=nprocs, vars=variables, extra_args=extra_args, timeout=300)


def max_rel(got, want):
    got, want = np.asarray(got, float), np.asarray(want, float)
    norm = np.max(np.abs(want))
    return float(np.max(np.abs(got - want)) / norm) if norm > 0 else float(np.max(np.abs(got)))


def errors(plain, other):
    """Largest relative difference of every dumped column and thermo quantity."""
    worst = {}
    frames_p, frames_o = (read_dump_frames(r.path("dump.txt")) for r in (plain, other))
    assert [f.timestep for f in frames_p] == [f.timestep for f in frames_o]
    assert len(frames_p) >= 2
    for fp, fo in zip(frames_p, frames_o):
        np.testing.assert_array_equal(fp["id"], fo["id"])
        for col in fp.columns:
            if col != "id":
                worst[col] = max(worst.get(col, 0.0), max_rel(fo[col], fp[col]))
    tp, to = plain.thermo(), other.thermo()
    np.testing.assert_array_equal(tp["Step"], to["Step"])
    for col in ("Dt", "PotEng", "f_dens", "Press"):
        worst[col] = max_rel(to[col], tp[col])
    tensor_p = np.column_stack([tp[c] for c in PRESSURE])
    tensor_o = np.column_stack([to[c] for c in PRESSURE])
    worst["pressure tensor"] = max_rel(tensor_o, tensor_p)
    return worst


def assert_used_omp(result, threads, nprocs=1):
    """The run had the /omp styles and ran on the given MPI ranks x threads."""
    log = result.log
    assert "pair pfsph/omp, perpetual" in log, (
        "pair style is not pfsph/omp (a plugin built before the /omp styles? rebuild it)")
    assert "fix pfsph/density/omp, perpetual" in log, "density fix is not pfsph/density/omp"
    assert f"with {nprocs} MPI tasks x {threads} OpenMP threads" in log


def assert_same(plain, other, label):
    worst = errors(plain, other)
    assert max(worst.values()) < RTOL, (label, worst)


CASES = [(scene, eos, newton) for scene in ("drop", "bulk") for eos in EOS for newton in ("on", "off")]
CASES += [("bulk_repulsion", "vdw", "on"), ("bulk_repulsion", "linear", "off")]


@pytest.mark.parametrize("scene,eos,newton", CASES, ids=["-".join(c) for c in CASES])
def test_omp_styles_match_plain(tmp_path, scene, eos, newton):
    plain = run(tmp_path / "plain", omp_vars(scene, eos, newton))
    # the explicit styles on 1 thread for one EOS and 2 for the other, so that
    # each scene and newton setting sees both thread counts
    threads = 1 if eos == "vdw" else 2
    runs = {
        "-sf omp -pk omp 2": (run(tmp_path / "suffix", omp_vars(scene, eos, newton), extra_args=SUFFIX_2), 2),
        f"pair_style pfsph/omp, package omp {threads}":
            (run(tmp_path / "explicit", omp_vars(scene, eos, newton, threads=threads)), threads),
    }
    for label, (result, nthreads) in runs.items():
        assert_used_omp(result, nthreads)
        assert_same(plain, result, label)
    # the comparison sees the physics: the fluid moved and felt forces
    frames = read_dump_frames(plain.path("dump.txt"))
    assert max_rel(frames[-1].vec("x", "y", "z"), frames[0].vec("x", "y", "z")) > 1e-6
    assert np.max(np.abs(frames[0].vec("fx", "fy", "fz"))) > 1e-3
    if scene == "bulk_repulsion":
        # and the repulsion is part of those forces
        without = run(tmp_path / "without", omp_vars(scene, eos, newton, repulsion="no"))
        coeff = re.compile(r"^pair_coeff.* repulsion ", re.M)
        assert coeff.search(plain.log) and not coeff.search(without.log)
        without = read_dump_frames(without.path("dump.txt"))[0]
        assert max_rel(without.vec("fx", "fy", "fz"), frames[0].vec("fx", "fy", "fz")) > 1e-2


def test_two_ranks_times_two_threads(tmp_path):
    """MPI x threads: 2 ranks of 2 threads each (ghost density sums sent home) vs 2 plain ranks.

    (create_atoms numbers the atoms by rank, so both runs use 2 ranks.)
    """
    plain = run(tmp_path / "plain", omp_vars("drop", "vdw", "on"), nprocs=2)
    hybrid = run(tmp_path / "hybrid", omp_vars("drop", "vdw", "on"), nprocs=2, extra_args=SUFFIX_2)
    assert_used_omp(hybrid, 2, nprocs=2)
    assert_same(plain, hybrid, "2 ranks x 2 threads")


#: the bulk box, vdW EOS, s ramped every step for 20 steps (tests/decks/omp_adapt.lmp)
ADAPT = omp_vars("bulk", "vdw", "on", steps=20)


def test_fix_adapt_finds_omp_style_through_suffix(tmp_path):
    """'fix adapt ... pair pfsph s' with -sf omp adapts pair pfsph/omp (s ramped every step)."""
    plain = run(tmp_path / "plain", ADAPT, setup="omp_adapt.lmp")
    omp = run(tmp_path / "omp", ADAPT, extra_args=SUFFIX_2, setup="omp_adapt.lmp")
    assert_used_omp(omp, 2)
    assert_same(plain, omp, "fix adapt")
    # the ramp changed the cohesion energy: adapt really acted
    pe = plain.thermo()["PotEng"]
    assert abs(pe[-1] - pe[0]) > 1e-3 * abs(pe[0])


# inviscid, so that the force after read_restart equals the one of the
# uninterrupted run (see test_restart_adapt.py on viscosity and restarts)
RESTART_WRITE = omp_vars("bulk", "linear", "on", mu=0.0)


def test_restart_written_and_read_by_omp_style(tmp_path):
    """A restart of pfsph/omp read with -sf omp continues the /omp run.

    LAMMPS stores the style without its suffix ("pfsph"); -sf omp makes it
    pfsph/omp again.  The forces after read_restart are those of the
    uninterrupted /omp run.
    """
    write = run(tmp_path / "write", RESTART_WRITE, extra_args=SUFFIX_2, setup="omp_restart_write.lmp")
    read = run_lammps(deck("omp_restart_read.lmp"), tmp_path / "read", extra_args=SUFFIX_2, timeout=300,
                      vars={**model("calibrated"), "restart": "../write/state.restart"})
    assert_used_omp(write, 2)
    assert_used_omp(read, 2)
    assert "restoring pair style pfsph/omp from restart" in read.log
    want = read_dump_frames(write.path("forces.txt"))[-1]
    got = read_dump_frames(read.path("forces.txt"))[-1]
    assert max_rel(got.vec("fx", "fy", "fz"), want.vec("fx", "fy", "fz")) < RTOL


#: the bulk box, vdW EOS: run 0 and compute pair/local (tests/decks/omp_pair_local.lmp)
PAIR_LOCAL = omp_vars("bulk", "vdw", "on")


def test_single_same_as_plain(tmp_path):
    """single() of pfsph/omp (through compute pair/local) is pair pfsph's."""
    plain = run(tmp_path / "plain", PAIR_LOCAL, setup="omp_pair_local.lmp")
    omp = run(tmp_path / "omp", PAIR_LOCAL, extra_args=SUFFIX_2, setup="omp_pair_local.lmp")
    assert_used_omp(omp, 2)

    def rows(result):
        lines = result.path("pairs.txt").read_text().splitlines()
        start = next(k for k, ln in enumerate(lines) if ln.startswith("ITEM: ENTRIES")) + 1
        data = np.array([[float(v) for v in ln.split()] for ln in lines[start:]])
        return data[np.lexsort(data.T[::-1])]

    a, b = rows(plain), rows(omp)
    assert a.shape == b.shape and len(a) > 1000
    assert max_rel(b, a) < RTOL


def test_omp_style_needs_package_omp(tmp_path):
    result = run_lammps(deck("omp.lmp"), tmp_path, vars=omp_vars("bulk", "vdw", "on", threads=1, package="no"),
                        check=False)
    assert result.returncode != 0
    assert "The 'package omp' command is required for /omp styles" in result.output
