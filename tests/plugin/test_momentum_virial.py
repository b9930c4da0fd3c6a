"""Momentum conservation, virial bookkeeping and Pair::single() of pair pfsph.

(a) An isolated cluster (``boundary f f f``, no walls, no external force)
    with random velocities: the total force vanishes,
    |sum_i f_i| < 1e-10 sum_i |f_i|, for newton on/off and 1/2 ranks.
(b) The per-atom virial summed over atoms equals minus the global virial:
    sum_i stress/atom_i[k] = -p_virial[k] V for all six components
    (xx yy zz xy xz yz), to 1e-10 relative to max_k |p_virial[k] V|, with
    newton on (global virial from fdotr) and off (from ev_tally), and both
    equal the reference sum over pairs of r_ij,a F_ij,b.  The velocities are
    random, so the viscous forces are not central and xy != yx matters.
(c) ``compute pair/local dist eng force`` (Pair::single: the central
    pressure + cohesion part, and the cohesion energy) against the reference
    per pair.
Each also with the short-range repulsion on the 1-1 and 1-2 pairs
(``pair_coeff ... repulsion F0 rc``, test_reference_forces.REP_F0/REP_RC).
The decks: tests/decks/cluster_forces.lmp, virial.lmp and pair_local.lmp, each on two_types.lmp.
"""

from __future__ import annotations

import numpy as np
import pytest

import reference_model as ref
from conftest import deck, read_dump, run_lammps, write_data
from test_reference_forces import MASSES, MU, REP_RC, VDW, make_config, model_for, model_vars

def run_model(name, folder, boundary="p p p", newton="on", h=1.0, repulsion=False, nprocs=1):
    """The deck tests/decks/<name> on folder/config.data with the model of cohesion each (two_types.lmp)."""
    variables = {**model_vars(model_for(VDW, "each", h=h, repulsion=repulsion)), "boundary": boundary, "newton": newton}
    return run_lammps(deck(name), folder, nprocs=nprocs, vars=variables)


def assert_repulsion_acts(pairs, types):
    """Enough 1-1 and 1-2 pairs inside their repulsion cutoff for the term to matter."""
    ti, tj = np.sort([types[pairs.i], types[pairs.j]], axis=0)
    for a, b in ((1, 1), (1, 2)):
        assert np.count_nonzero((ti == a) & (tj == b) & (pairs.r < REP_RC[a, b])) > 20


def cluster(seed, natoms=300, radius=1.4, centre=5.0):
    rng = np.random.default_rng(seed)
    pts = []
    while len(pts) < natoms:
        p = rng.uniform(-radius, radius, size=3)
        if p @ p < radius * radius:
            pts.append(p)
    x = np.array(pts) + centre
    v = rng.normal(0.0, 0.5, size=(natoms, 3))
    types = np.where(rng.uniform(size=natoms) < 0.3, 2, 1)
    return x, v, types


@pytest.mark.parametrize(
    "newton,nprocs,repulsion",
    [("on", 1, False), ("off", 1, False), ("on", 2, False), ("off", 2, False), ("on", 1, True), ("off", 2, True)],
)
def test_isolated_cluster_total_force_is_zero(tmp_path, newton, nprocs, repulsion):
    x, v, types = cluster(21)
    box = np.array([[0.0, 10.0]] * 3)
    write_data(tmp_path / "config.data", x, types, MASSES[1:], box, velocities=v)
    run_model("cluster_forces.lmp", tmp_path, "f f f", newton, repulsion=repulsion, nprocs=nprocs)
    f = read_dump(tmp_path / "dump.txt").vec("fx", "fy", "fz")
    total = np.abs(f.sum(axis=0))
    scale = np.abs(f).sum()
    assert scale > 1.0, "forces too small for a meaningful check"
    assert np.all(total < 1e-10 * scale), (total, scale)
    # and the forces themselves are right (not e.g. all zero by symmetry)
    model = model_for(VDW, "each", repulsion=repulsion)
    want = ref.evaluate(model, x, v, types, box=None)
    assert np.max(np.abs(f - want.force)) < 1e-10 * np.max(np.abs(want.force))
    if repulsion:
        assert_repulsion_acts(want.pairs, types)


@pytest.mark.parametrize(
    "newton,nprocs,repulsion",
    [("on", 1, False), ("off", 1, False), ("off", 2, False), ("on", 1, True), ("off", 2, True)],
)
def test_per_atom_virial_sums_to_global(tmp_path, newton, nprocs, repulsion):
    x, v, types, box = make_config(22, 1.0, natoms=350)
    write_data(tmp_path / "config.data", x, types, MASSES[1:], box, velocities=v)
    run = run_model("virial.lmp", tmp_path, "p p p", newton, repulsion=repulsion, nprocs=nprocs)
    t = run.thermo()
    volume = t["Volume"][0]
    assert volume == pytest.approx(3.3**3, rel=1e-14)
    per_atom = np.array([t[f"c_ssum[{k}]"][0] for k in range(1, 7)])
    global_virial = np.array([t[f"c_pv[{k}]"][0] for k in range(1, 7)]) * volume
    scale = np.max(np.abs(global_virial))
    np.testing.assert_allclose(per_atom, -global_virial, rtol=0.0, atol=1e-10 * scale)

    result = ref.evaluate(model_for(VDW, "each", repulsion=repulsion), x, v, types, box)
    want = result.virial
    np.testing.assert_allclose(global_virial, want, rtol=0.0, atol=1e-10 * np.max(np.abs(want)))
    # viscous forces are not central: the virial tensor is measurably asymmetric
    # (sum r_y F_x differs from the xy component sum r_x F_y)
    yx = 0.5 * np.sum(result.pairs.d[:, 1] * _pair_forces(result, v, types)[:, 0])
    assert abs(yx - want[3]) > 1e-6 * scale
    if repulsion:
        assert_repulsion_acts(result.pairs, types)
        without = ref.evaluate(model_for(VDW, "each"), x, v, types, box).virial
        assert np.max(np.abs(without - want)) > 1e-3 * scale


def _pair_forces(result, v, types):
    """Per ordered pair force vectors of the reference (pressure + cohesion + repulsion + viscosity)."""
    model = model_for(VDW, "each")
    p = result.pairs
    m = MASSES[types]
    e = p.d / p.r[:, None]
    dwdr = ref.K.kernel_dr(p.r, model.h)
    visc = (2.0 * MU[types[p.i], types[p.j]] * m[p.i] * m[p.j] * dwdr
            / (result.rho[p.i] * result.rho[p.j] * p.r))[:, None] * (v[p.i] - v[p.j])
    return result.central[:, None] * e + visc


@pytest.mark.parametrize("repulsion", [False, True])
def test_pair_local_single(tmp_path, repulsion):
    x, v, types, box = make_config(23, 1.0, natoms=120)
    write_data(tmp_path / "config.data", x, types, MASSES[1:], box, velocities=v)
    run_model("pair_local.lmp", tmp_path, "p p p", "on", repulsion=repulsion)
    rows = _read_local(tmp_path / "pairs.txt")
    model = model_for(VDW, "each", repulsion=repulsion)
    want = ref.evaluate(model, x, v, types, box)
    p = want.pairs
    lookup = {}
    for k in range(p.i.size):
        lookup[(p.i[k] + 1, p.j[k] + 1)] = k
    assert len(rows) == p.i.size // 2, "pair/local must list each pair within the cutoff once"
    force_scale = np.max(np.abs(want.central))
    energies = model.pair_energy(p.r, types[p.i], types[p.j])
    if repulsion:
        inside = model.repulsion_energy(p.r, types[p.i], types[p.j]) > 0.0
        assert np.count_nonzero(inside) > 20
    energy_scale = np.max(np.abs(energies))
    for i, j, dist, eng, force in rows:
        k = lookup[(int(i), int(j))]
        assert dist == pytest.approx(p.r[k], rel=1e-13)
        assert abs(force - want.central[k]) < 1e-10 * force_scale
        assert abs(eng - energies[k]) < 1e-10 * energy_scale


def _read_local(path):
    lines = path.read_text().splitlines()
    start = next(k for k, ln in enumerate(lines) if ln.startswith("ITEM: ENTRIES")) + 1
    n = int(lines[next(k for k, ln in enumerate(lines) if ln.startswith("ITEM: NUMBER OF ENTRIES")) + 1])
    return [tuple(float(w) for w in ln.split()) for ln in lines[start : start + n]]
