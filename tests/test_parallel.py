"""Parallel consistency of the pfsph styles.

A drop (type 1) moving towards a wall slab (type 2, not integrated) in a box
periodic in x and y.  The same data file is run with ``newton on`` and
``newton off`` and on 1 and 2 MPI ranks; forces after ``run 0`` and the
trajectory after 100 steps must agree to round-off.  On 2 ranks the box is
split in z through the drop, so ghost atoms carry density, pressure and
velocity across the processor boundary, and some drop atoms migrate.
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from conftest import read_dump_frames, run_lammps

PREP = """
units lj
atom_style atomic
boundary p p f
lattice fcc 39.2
region box block 0 8 0 8 0 11
create_box 2 box
region wall block INF INF INF INF 0 2.1
region drop sphere 1.87 1.87 2.3 1.2 units box
create_atoms 2 region wall
create_atoms 1 region drop
group fluid type 1
mass * 1.0
velocity fluid create 0.01 4928 loop geom
velocity fluid set 0.5 0.2 -0.3 sum yes
write_data init.data nocoeff
"""

RUN = """
units lj
atom_style atomic
boundary p p f
newton ${newton}
comm_modify vel yes
read_data init.data
group fluid type 1
pair_style pfsph 1.0 cohesion shared
pair_coeff 1 1 0.05 0.1
pair_coeff 1 2 0.04 0.1
pair_coeff 2 2 0.05 0.1
fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scale 16.9975
fix nve fluid nve
timestep 0.005
%(dtfix)s
thermo_style custom step dt pe ke
thermo_modify format float %%.17g
thermo 1
dump d all custom %(every)d dump.txt id type proc xu yu zu vx vy vz fx fy fz f_dens[1] f_dens[2]
dump_modify d sort id format float %%.17g
run %(steps)d
"""

NSTEPS = 100


@pytest.fixture(scope="module")
def initial_data(tmp_path_factory):
    folder = tmp_path_factory.mktemp("prep")
    run_lammps(PREP, folder)
    return folder / "init.data"


def _run(initial_data, folder, newton, nprocs, steps, adaptive=False):
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(initial_data, folder / "init.data")
    deck = RUN % {
        "dtfix": "fix dt all pfsph/dt" if adaptive else "",
        "every": max(steps, 1),
        "steps": steps,
    }
    run = run_lammps(deck, folder, nprocs=nprocs, vars={"newton": newton})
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
