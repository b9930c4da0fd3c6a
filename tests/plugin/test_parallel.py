"""Parallel consistency of the pfsph styles.

A drop (type 1) moving towards a wall slab (type 2, not integrated) in a box
periodic in x and y.  The same data file is run with ``newton on`` and
``newton off`` and on 1 and 2 MPI ranks; forces after ``run 0`` and the
trajectory after 100 steps must agree to round-off.  On 2 ranks the box is
split in z through the drop, so ghost atoms carry density, pressure and
velocity across the processor boundary, and some drop atoms migrate.  The decks:
tests/decks/drop_wall_data.lmp (the scene), tests/decks/parallel.lmp (the paper's set).
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from conftest import deck, model, read_dump_frames, run_lammps

NSTEPS = 100


@pytest.fixture(scope="module")
def initial_data(tmp_path_factory):
    folder = tmp_path_factory.mktemp("prep")
    run_lammps(deck("drop_wall_data.lmp"), folder, vars=model("paper"))
    return folder / "init.data"


def _run(initial_data, folder, newton, nprocs, steps, adaptive=False):
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(initial_data, folder / "init.data")
    variables = {**model("paper"), "newton": newton, "adaptive": "yes" if adaptive else "no",
                 "every": max(steps, 1), "steps": steps}
    run = run_lammps(deck("parallel.lmp"), folder, nprocs=nprocs, vars=variables)
    frames = read_dump_frames(folder / "dump.txt")
    return run, frames


def _vec(frame, *names):
    return frame.vec(*names)


def _assert_forces_equal(a, b, rtol):
    fa, fb = _vec(a, "fx", "fy", "fz"), _vec(b, "fx", "fy", "fz")
    assert np.array_equal(a["id"], b["id"])
    scale = np.abs(fa).max()
    assert scale > 0.0
    err = np.abs(fa - fb).max() / scale
    assert err < rtol, f"forces differ by {err:.3e} (relative to max |f| = {scale:.3e})"
    rho_a, rho_b = a["f_dens[1]"], b["f_dens[1]"]
    assert np.abs(rho_a - rho_b).max() / np.abs(rho_a).max() < rtol


def _assert_trajectories_equal(start, a, b, rtol):
    assert np.array_equal(a["id"], b["id"])
    xa, xb = _vec(a, "xu", "yu", "zu"), _vec(b, "xu", "yu", "zu")
    va, vb = _vec(a, "vx", "vy", "vz"), _vec(b, "vx", "vy", "vz")
    disp = np.abs(xa - _vec(start, "xu", "yu", "zu")).max()
    vmax = np.abs(va).max()
    assert disp > 0.05 and vmax > 0.1, "the drop did not move: the comparison would be empty"
    ex = np.abs(xa - xb).max() / disp
    ev = np.abs(va - vb).max() / vmax
    assert ex < rtol, f"positions differ by {ex:.3e} of the largest displacement {disp:.3e}"
    assert ev < rtol, f"velocities differ by {ev:.3e} of max |v| = {vmax:.3e}"


def test_newton_on_off_forces_run0(initial_data, tmp_path):
    _, on = _run(initial_data, tmp_path / "on", "on", 1, 0)
    _, off = _run(initial_data, tmp_path / "off", "off", 1, 0)
    _assert_forces_equal(on[0], off[0], 1e-12)
    # the wall (type 2) feels the drop: ghost and wall terms are present
    assert np.abs(_vec(on[0], "fx", "fy", "fz")).max() > 0.0


def test_newton_on_off_trajectory(initial_data, tmp_path):
    _, on = _run(initial_data, tmp_path / "on", "on", 1, NSTEPS)
    _, off = _run(initial_data, tmp_path / "off", "off", 1, NSTEPS)
    _assert_forces_equal(on[0], off[0], 1e-12)
    _assert_trajectories_equal(on[0], on[-1], off[-1], 1e-10)


@pytest.mark.parametrize("newton", ["on", "off"])
def test_one_vs_two_ranks_fixed_dt(initial_data, tmp_path, newton):
    _, serial = _run(initial_data, tmp_path / "np1", newton, 1, NSTEPS)
    _, para = _run(initial_data, tmp_path / "np2", newton, 2, NSTEPS)
    # both ranks own drop atoms, and some drop atoms change rank during the run
    start, end = para[0], para[-1]
    fluid = start["type"] == 1
    assert set(np.unique(start["proc"])) == {0, 1}
    assert np.any(start["proc"][fluid] != end["proc"][fluid]), "no atom crossed a processor boundary"
    _assert_forces_equal(serial[0], para[0], 1e-12)
    _assert_trajectories_equal(serial[0], serial[-1], para[-1], 1e-10)


def test_one_vs_two_ranks_adaptive_dt(initial_data, tmp_path):
    run1, serial = _run(initial_data, tmp_path / "np1", "on", 1, NSTEPS, adaptive=True)
    run2, para = _run(initial_data, tmp_path / "np2", "on", 2, NSTEPS, adaptive=True)
    t1, t2 = run1.thermo(), run2.thermo()
    assert len(t1["Dt"]) == NSTEPS + 1 == len(t2["Dt"])
    # the adaptive step is really in use (it is not the 0.005 of the deck)
    assert np.all(t1["Dt"] != 0.005)
    np.testing.assert_allclose(t2["Dt"], t1["Dt"], rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(t2["PotEng"], t1["PotEng"], rtol=1e-10)
    _assert_trajectories_equal(serial[0], serial[-1], para[-1], 1e-10)
