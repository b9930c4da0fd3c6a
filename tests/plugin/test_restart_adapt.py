"""fix adapt on pair pfsph, restart files and data files.

* ``fix adapt ... pair pfsph s`` goes through ``Pair::extract`` and
  ``reinit``: forces and the cohesion energy follow the adapted s, and a
  pair's short-range repulsion stays as pair_coeff set it;
  ``fix adapt ... pair pfsph repulsion`` adapts the repulsion amplitude.
* ``write_restart`` / ``read_restart`` (a new lmp process; pair style,
  settings and coefficients come from the restart file, fixes are given
  again) continues the trajectory exactly.
* ``write_data ... pair ij`` / ``read_data`` restores every coefficient.
  The 1-2 pair of these scenes has the short-range repulsion on, the others
  not, so that both layouts of a pair's restart record are read.

Note on viscosity and restarts: velocity Verlet evaluates the force of
step n with the half-step velocity v(n-1/2), but the setup of a new run
uses the full-step v(n).  The viscous force depends on velocity, so with
mu > 0 ``run 100; run 100`` differs from ``run 200`` (by ~1e-7 in x after
100 more steps here), as for any velocity-dependent pair style.  Hence
the restart is compared with an uninterrupted run at mu = 0, and with the
same split run (restart at the split) at mu > 0.

The decks: tests/decks/drop.lmp (the paper's set) with adapt.lmp or adapt_mu.lmp; drop_wall_data.lmp
(the scene of the restarts), restart_first.lmp, restart_second.lmp, restart_back.lmp, data_write.lmp,
data_read.lmp.
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from conftest import deck, model, read_dump, read_dump_frames, run_lammps

#: the drop of R = 1.3 h in a box of 6 h (tests/decks/drop.lmp)
DROP = {"radius": 1.3, "mu": 0.1}


# ---------------------------------------------------------------------------
# fix adapt


def _adapt_run(folder, s, adapt_to=None, steps=0, integrate=False, repulsion="", param="s", check=True):
    """The drop with pair_coeff * * s 0.1 ``repulsion``, ``param`` adapted to ``adapt_to`` (None: not adapted)."""
    variables = {**model("paper"), **DROP, "s": s, "coeffkw": repulsion, "steps": steps,
                 "integrate": "yes" if integrate else "no", "setup": deck("adapt.lmp")}
    if adapt_to is not None:
        variables.update(param=param, adapt_to=adapt_to)
    run = run_lammps(deck("drop.lmp"), folder, vars=variables, check=check, timeout=60)
    if not check:
        return run
    return run.thermo(), read_dump_frames(folder / "forces.txt")


def test_adapt_s_matches_direct_coefficient(tmp_path):
    t_adapt, f_adapt = _adapt_run(tmp_path / "adapt", 0.05, adapt_to="0.1")
    t_01, f_01 = _adapt_run(tmp_path / "s01", 0.1)
    t_005, f_005 = _adapt_run(tmp_path / "s005", 0.05)

    # pe (= cohesion energy) is linear in s at fixed positions
    pe_adapt, pe_01, pe_005 = t_adapt["PotEng"][0], t_01["PotEng"][0], t_005["PotEng"][0]
    assert pe_005 < 0.0
    assert pe_01 == pytest.approx(2.0 * pe_005, rel=1e-12)
    assert pe_adapt == pytest.approx(pe_01, rel=1e-12)

    f_a, f_1, f_5 = (fr[0].vec("fx", "fy", "fz") for fr in (f_adapt, f_01, f_005))
    scale = np.abs(f_1).max()
    assert np.abs(f_a - f_1).max() / scale < 1e-12
    assert np.abs(f_5 - f_1).max() / scale > 1e-3    # s really matters for the force


def test_adapt_s_ramp_every_step(tmp_path):
    # atoms held fixed (no integrator): pe_n = s_n / s_0 * pe_0 for the ramp
    # s_n = 0.05 (1 + n/10), so the amplitudes are re-derived every step
    steps = 10
    t, frames = _adapt_run(tmp_path, 0.05, adapt_to="0.05*(1+step/10)", steps=steps)
    n = t["Step"]
    assert len(n) == steps + 1
    np.testing.assert_allclose(t["PotEng"], t["PotEng"][0] * (1.0 + n / 10.0), rtol=1e-12)
    # the force on each atom is affine in s: f(s) = f_pressure + s f_cohesion/s0
    f = np.array([fr.vec("fx", "fy", "fz") for fr in frames])
    second_difference = f[2:] - 2.0 * f[1:-1] + f[:-2]
    assert np.abs(second_difference).max() < 1e-12 * np.abs(f).max()
    assert np.abs(f[-1] - f[0]).max() > 1e-3 * np.abs(f).max()


# reaches the nearest neighbours of the fcc drop (0.33 h)
REPULSION = "repulsion 1.0 0.4"


def test_adapt_s_keeps_repulsion(tmp_path):
    """Adapting s leaves the pair's repulsion in place: same as pair_coeff with the new s."""
    t_adapt, f_adapt = _adapt_run(tmp_path / "adapt", 0.05, adapt_to="0.1", repulsion=REPULSION)
    t_direct, f_direct = _adapt_run(tmp_path / "direct", 0.1, repulsion=REPULSION)
    t_plain, f_plain = _adapt_run(tmp_path / "plain", 0.1)
    f_a, f_d, f_p = (fr[0].vec("fx", "fy", "fz") for fr in (f_adapt, f_direct, f_plain))
    scale = np.abs(f_d).max()
    assert np.abs(f_a - f_d).max() / scale < 1e-12
    assert t_adapt["PotEng"][0] == pytest.approx(t_direct["PotEng"][0], rel=1e-12)
    # the repulsion matters here: without it forces and energy differ
    assert np.abs(f_p - f_d).max() / scale > 1e-3
    assert abs(t_plain["PotEng"][0] - t_direct["PotEng"][0]) > 1e-3 * abs(t_plain["PotEng"][0])


def test_adapt_repulsion_amplitude_ramp(tmp_path):
    """fix adapt ... repulsion ramps F0 from 0 (the loop without the term) upwards.

    Atoms held fixed: pe and every force are affine in F0, across the switch
    from the loop without the term (step 0, F0 = 0) to the one with it, and
    the last step equals pair_coeff with that F0.
    """
    steps = 6
    t, frames = _adapt_run(tmp_path / "ramp", 0.05, adapt_to="0.5*step", steps=steps,
                           repulsion="repulsion 0.0 0.4", param="repulsion")
    t_direct, f_direct = _adapt_run(tmp_path / "direct", 0.05, repulsion=f"repulsion {0.5 * steps} 0.4")
    pe = t["PotEng"]
    assert len(pe) == steps + 1
    np.testing.assert_allclose(np.diff(pe, 2), 0.0, atol=1e-12 * np.abs(pe).max())
    assert pe[1] - pe[0] > 1e-4 * abs(pe[0])    # a repulsion raises the energy
    f = np.array([fr.vec("fx", "fy", "fz") for fr in frames])
    assert np.abs(f[2:] - 2.0 * f[1:-1] + f[:-2]).max() < 1e-12 * np.abs(f).max()
    assert np.abs(f[-1] - f[0]).max() > 1e-3 * np.abs(f).max()
    f_d = f_direct[0].vec("fx", "fy", "fz")
    assert np.abs(f[-1] - f_d).max() < 1e-12 * np.abs(f_d).max()
    assert pe[-1] == pytest.approx(t_direct["PotEng"][0], rel=1e-12)


@pytest.mark.parametrize(
    "repulsion,value,message",
    [
        ("", "1.0", "Pair pfsph repulsion amplitude 1 for types 1 1 has no cutoff"),
        ("repulsion 1.0 0.4", "-1.0", "repulsion amplitude F0 for types 1 1 must be >= 0, not -1"),
    ],
    ids=["no_cutoff", "negative"],
)
def test_adapt_repulsion_bad_amplitude(tmp_path, repulsion, value, message):
    run = _adapt_run(tmp_path, 0.05, adapt_to=value, repulsion=repulsion, param="repulsion", check=False)
    assert run.returncode != 0
    assert message in run.output


def test_adapt_unknown_parameter_is_rejected(tmp_path):
    run = _adapt_run(tmp_path, 0.05, adapt_to="0.1", param="sigma", check=False)
    assert run.returncode != 0
    assert "ERROR" in run.output and "sigma" in run.output


def test_adapt_mu_reaches_viscous_limit(tmp_path):
    variables = {**model("paper"), **DROP, "s": 0.05, "steps": 3, "setup": deck("adapt_mu.lmp")}
    t = run_lammps(deck("drop.lmp"), tmp_path, vars=variables).thermo()
    mu = 0.1 + 100.0 * t["Step"]
    expected = t["c_rmin"] / (9.0 * mu)
    np.testing.assert_allclose(t["f_dt[5]"], expected, rtol=1e-12)


# ---------------------------------------------------------------------------
# restart


@pytest.fixture(scope="module")
def restart_data(tmp_path_factory):
    folder = tmp_path_factory.mktemp("restart_prep")
    run_lammps(deck("drop_wall_data.lmp"), folder, vars={**model("paper"), "moving": "all", "vx": 0.3, "vy": 0.1,
                                                          "vz": -0.3})
    return folder / "init.data"


def _restart_case(restart_data, folder, mu):
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(restart_data, folder / "init.data")
    common = {**model("paper"), "mu": mu}
    run_lammps(deck("restart_first.lmp"), folder, vars=dict(common, n1=200, n2=0, out="whole.txt"), name="whole.in")
    run_lammps(deck("restart_first.lmp"), folder, vars=dict(common, n1=100, n2=100, out="split.txt"), name="split.in")
    run_lammps(deck("restart_second.lmp"), folder, vars=dict(common, n2=100, out="restart.txt"), name="restart.in")
    return {k: read_dump_frames(folder / f"{k}.txt") for k in ("whole", "split", "restart")}


def _max_rel(a, b, cols):
    va, vb = a.vec(*cols), b.vec(*cols)
    return np.abs(va - vb).max() / np.abs(va).max()


def _assert_same(a, b, rtol):
    assert a.timestep == b.timestep
    assert np.array_equal(a["id"], b["id"])
    for cols in (("xu", "yu", "zu"), ("vx", "vy", "vz"), ("fx", "fy", "fz")):
        err = _max_rel(a, b, cols)
        assert err < rtol, f"{cols} differ by {err:.3e} at step {a.timestep}"


def test_restart_continues_uninterrupted_run_inviscid(restart_data, tmp_path):
    d = _restart_case(restart_data, tmp_path, mu=0.0)
    whole, restart = d["whole"][-1], d["restart"][-1]
    assert whole.timestep == 200
    assert d["restart"][0].timestep == 100
    # the drop moved: a restart that lost velocities or settings would show
    moved = np.abs(whole.vec("xu", "yu", "zu") - d["restart"][0].vec("xu", "yu", "zu")).max()
    assert moved > 0.05
    _assert_same(whole, restart, 1e-12)
    # first step after read_restart: same forces as the uninterrupted run had
    _assert_same(d["split"][0], d["restart"][0], 1e-12)


def test_restart_with_viscosity_matches_split_run(restart_data, tmp_path):
    d = _restart_case(restart_data, tmp_path, mu=0.2)
    assert len(d["split"]) == len(d["restart"]) == 101
    for a, b in zip(d["split"], d["restart"]):
        _assert_same(a, b, 1e-12)
    # and a restart is no exact continuation of one run with mu > 0
    # (setup uses full-step velocities), but stays close to it
    diff = _max_rel(d["whole"][-1], d["restart"][-1], ("xu", "yu", "zu"))
    assert diff < 1e-4


def test_restart_keeps_every_coefficient(restart_data, tmp_path):
    """read_restart restores s, mu and the repulsion of the 1-2 pair (and none for the others)."""
    shutil.copy(restart_data, tmp_path / "init.data")
    run_lammps(deck("restart_first.lmp"), tmp_path, vars=dict(model("paper"), mu=0.2, n1=0, n2=0, out="first.txt"),
               name="first.in")
    run_lammps(deck("restart_back.lmp"), tmp_path, vars=model("paper"), name="back.in")
    text = (tmp_path / "back.data").read_text()
    block = text.split("PairIJ Coeffs")[1].split("Atoms")[0].split()    # "# pfsph" first
    assert " ".join(block[2:]) == (
        "1 1 0.050000000000000003 0.20000000000000001 "
        "1 2 0.029999999999999999 0.20000000000000001 repulsion 2 0.29999999999999999 "
        "2 2 0.070000000000000007 0.20000000000000001"
    ), block


# ---------------------------------------------------------------------------
# write_data / read_data


def test_write_data_pair_ij_restores_coefficients(restart_data, tmp_path):
    shutil.copy(restart_data, tmp_path / "init.data")
    run_lammps(deck("data_write.lmp"), tmp_path, vars={**model("paper"), "mu": 0.2, "pairmode": "ij"}, name="write.in")
    text = (tmp_path / "state.data").read_text()
    assert "PairIJ Coeffs" in text
    assert "\n1 2 0.029999999999999999 0.20000000000000001 repulsion 2 0.29999999999999999\n" in text
    assert "\n1 1 0.050000000000000003 0.20000000000000001\n" in text
    run_lammps(deck("data_read.lmp"), tmp_path, vars=model("paper"), name="read.in")
    ref, back = read_dump(tmp_path / "ref.txt"), read_dump(tmp_path / "back.txt")
    assert np.array_equal(ref["id"], back["id"])
    assert np.array_equal(ref.vec("x", "y", "z"), back.vec("x", "y", "z"))
    assert _max_rel(ref, back, ("fx", "fy", "fz")) < 1e-12


def test_write_data_pair_ii_lacks_cross_coefficient(restart_data, tmp_path):
    # the default 'pair ii' writes only I I: pfsph does not mix, so the
    # 1 2 coefficients are missing after read_data and init stops
    shutil.copy(restart_data, tmp_path / "init.data")
    run_lammps(deck("data_write.lmp"), tmp_path, vars={**model("paper"), "mu": 0.2, "pairmode": "ii"}, name="write.in")
    assert "Pair Coeffs" in (tmp_path / "state.data").read_text()
    run = run_lammps(deck("data_read.lmp"), tmp_path, vars=model("paper"), name="read.in", check=False, timeout=60)
    assert run.returncode != 0
    assert "coefficients for types 1 2 are not set" in run.output
