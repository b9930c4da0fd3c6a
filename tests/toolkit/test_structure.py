"""pfsph.analysis.structure on configurations of known answer: fcc crystal, ideal gas, random walk."""

import numpy as np
import pytest

from pfsph import dumpio
from pfsph.analysis import structure as st
from pfsph.errors import ParameterError
from pfsph.params import NUMBER_DENSITY

RHO = NUMBER_DENSITY


def fcc(cells, density=RHO):
    """Perfect fcc crystal of cells^3 cubic cells at number density ``density``; positions and box."""
    a = (4.0 / density) ** (1.0 / 3.0)
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    grid = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), axis=-1).reshape(-1, 1, 3)
    return ((grid + basis).reshape(-1, 3) * a), np.full(3, cells * a)


def test_fcc_has_the_textbook_steinhardt_order():
    pos, box = fcc(5)
    a = box[0] / 5
    q, n_b = st.steinhardt(pos, box, cutoff=0.85 * a)  # between a/sqrt(2) and a
    assert np.all(n_b == 12)
    assert q[0] == pytest.approx(st.FCC_Q4, abs=1e-4)
    assert q[1] == pytest.approx(st.FCC_Q6, abs=1e-4)


def test_fcc_rdf_peaks_at_the_nearest_neighbour_distance_and_has_twelve_there():
    pos, box = fcc(6)
    a = box[0] / 6
    r, g = st.rdf(pos, box=box, r_max=1.2, dr=0.01)
    peak, _, rmin, _ = st.first_minimum(r, g)
    assert peak == pytest.approx(a / np.sqrt(2), abs=0.01)
    assert a / np.sqrt(2) < rmin <= a
    # coordination number: integral of n g 4 pi r^2 dr up to the first minimum
    shell = 4.0 / 3.0 * np.pi * ((r + 0.005) ** 3 - (r - 0.005) ** 3)
    assert np.sum((RHO * g * shell)[r < rmin]) == pytest.approx(12, abs=1e-6)


def test_ideal_gas_has_flat_rdf_and_low_order():
    rng = np.random.default_rng(1)
    box = np.full(3, 4.0)
    pos = rng.uniform(0, 4.0, (int(RHO * 64), 3))
    r, g = st.rdf(pos, box=box, r_max=1.5, dr=0.1)
    assert np.abs(g[r > 0.3] - 1).max() < 0.1
    q, n_b = st.steinhardt(pos, box, cutoff=0.4)
    # random neighbours: q_l ~ 1/sqrt(N_b), far below fcc
    assert np.nanmean(q[1]) < 0.35 and np.nanmean(q[1]) == pytest.approx(np.nanmean(1 / np.sqrt(n_b)), rel=0.25)


def test_jittered_fcc_loses_order_gradually():
    pos, box = fcc(5)
    a = box[0] / 5
    rng = np.random.default_rng(2)
    q_small = st.steinhardt(pos + rng.normal(0, 0.02 * a, pos.shape), box, 0.85 * a)[0][1].mean()
    q_large = st.steinhardt(pos + rng.normal(0, 0.12 * a, pos.shape), box, 0.85 * a)[0][1].mean()
    assert st.FCC_Q6 > q_small > q_large > 0.3


def test_random_walk_msd_is_linear_with_the_right_diffusion_coefficient():
    rng = np.random.default_rng(3)
    d_true, dt, n_frames = 0.05, 2.0, 30
    steps = rng.normal(0, np.sqrt(2 * d_true * dt), (n_frames - 1, 2000, 3))
    x = np.concatenate([np.zeros((1, 2000, 3)), np.cumsum(steps, axis=0)]) + rng.uniform(0, 5, (1, 2000, 3))
    values = st.msd(x)
    lags = np.arange(n_frames) * dt
    fit = st.diffusion(lags, values)
    assert fit["D"] == pytest.approx(d_true, rel=0.05)
    assert fit["plateau_ratio"] == pytest.approx(2.0, rel=0.1)


def test_caged_particles_show_a_plateau():
    rng = np.random.default_rng(4)
    x = rng.uniform(0, 5, (1, 1000, 3)) + rng.normal(0, 0.05, (25, 1000, 3))
    fit = st.diffusion(np.arange(25.0), st.msd(x))
    assert fit["plateau_ratio"] == pytest.approx(1.0, abs=0.05)
    assert abs(fit["D"]) < 1e-4


def test_surface_depth_of_a_ball_is_radius_minus_distance():
    rng = np.random.default_rng(6)
    pts = rng.uniform(-1.5, 1.5, (40000, 3))
    ball = pts[np.linalg.norm(pts, axis=1) < 1.5]
    depth = st.surface_depth(ball)
    r = np.linalg.norm(ball, axis=1)
    assert np.abs(depth - (1.5 - r)).max() < 0.05
    assert depth.min() == pytest.approx(0, abs=1e-9)


def test_bad_inputs_are_refused():
    pos, box = fcc(2)
    with pytest.raises(ParameterError, match="half the shortest box edge"):
        st.rdf(pos, box=box, r_max=box[0])
    with pytest.raises(ParameterError, match="orthorhombic"):
        st.rdf(pos, box=[*box, 90, 90, 80])
    with pytest.raises(ParameterError, match="density"):
        st.rdf(pos, r_max=0.5)
    with pytest.raises(ParameterError, match="shape"):
        st.msd(pos)


def test_analyses_on_a_dump(tmp_path):
    """Structure and RestMSD read a dump: fcc order, and the MSD of a uniform drift removed."""
    pos, box = fcc(5)
    rng = np.random.default_rng(5)
    frames = []
    for k in range(6):
        x = pos + rng.normal(0, 0.01, pos.shape) + 0.3 * k  # drift: removed by the MSD
        frames.append((10 * k, np.column_stack([np.arange(1, len(pos) + 1), np.ones(len(pos)), x])))
    path = tmp_path / "fcc.dump"
    dumpio.write_dump(path, frames, [(0, box[0]), (0, box[1]), (0, box[2])], columns=("id", "type", "xu", "yu", "zu"))
    u = dumpio.open_dump(path, check_complete=False)
    s = st.Structure(u, r_max=1.0, dr=0.01).run()
    assert s.results.q6_mean == pytest.approx(st.FCC_Q6, abs=0.02)
    assert s.results.r_peak == pytest.approx(box[0] / 5 / np.sqrt(2), abs=0.015)
    m = st.RestMSD(u, dt_frame=1.0).run()
    assert m.results.msd[-1] == pytest.approx(2 * 3 * 0.01 ** 2, rel=0.15)


@pytest.mark.parametrize("start", ["fcc", "random"])
def test_bulk_deck_strains_the_box_and_dumps_what_the_analyses_read(lmp, tmp_path, start):
    """inputs/bulk_structure.lmp at smoke size: a negative pxy jump of G_inf*gamma after the strain
    (G_inf of order 0.1-1, docs/model.md section 11), and a dump the analyses read."""
    from conftest import REPO

    deck = (REPO / "inputs" / "bulk_structure.lmp").read_text()
    lmp(deck, vars={"params": REPO / "inputs" / "params_calibrated.lmp", "start": start, "cells": 4,
                    "relax": 200, "eq": 200, "rest": 100, "every": 50, "hold": 50, "gamma": 0.05,
                    "prefix": "bulk"}, timeout=300)
    rows = np.loadtxt(tmp_path / "bulk.pxy.txt")
    strain_step = 200 + 100 + (200 if start == "random" else 0)
    before = rows[rows[:, 0] <= strain_step, 2]
    after = rows[rows[:, 0] > strain_step, 2]
    g_inf = -(after[0] - before[-1]) / 0.05
    assert 0.1 < g_inf < 1.0
    u = dumpio.open_dump(tmp_path / "bulk.dump")
    assert u.trajectory.n_frames == 3
    s = st.Structure(u, r_max=0.9, dr=0.02).run()
    assert 0.25 < s.results.q6_mean < 0.6


def test_pairing_of_a_crystal_and_of_collapsed_pairs(tmp_path):
    """Pairing: an fcc crystal has no particle closer than a/sqrt(2); moving half of its particles onto
    partners 0.05 h away pairs exactly that half, in that frame only."""
    pos, box = fcc(4)
    nn = st.nearest_neighbour(pos, box)
    assert nn == pytest.approx(np.full(len(pos), box[0] / 4 / np.sqrt(2)))
    paired = pos.copy()
    n = len(pos) // 4
    paired[1:2 * n:2] = paired[0:2 * n:2] + [0.05, 0.0, 0.0]  # every second of the first 2n onto its predecessor
    frames = [(0, np.column_stack([np.arange(1, len(pos) + 1), np.ones(len(pos)), p])) for p in (pos, paired)]
    frames[1] = (10, frames[1][1])
    path = tmp_path / "pairs.dump"
    dumpio.write_dump(path, frames, [(0, box[0]), (0, box[1]), (0, box[2])], columns=("id", "type", "x", "y", "z"))
    r = st.Pairing(dumpio.open_dump(path, check_complete=False), periodic=True).run().results
    assert r.spacing == pytest.approx(RHO ** (-1 / 3))
    assert r.paired_fraction[0] == 0.0 and r.nn_min[0] == pytest.approx(box[0] / 4 / np.sqrt(2))
    assert r.paired_fraction[1] == pytest.approx(2 * n / len(pos))
    assert r.nn_min_all == pytest.approx(0.05) and r.paired_max == r.paired_last == pytest.approx(2 * n / len(pos))
    with pytest.raises(ParameterError, match="fraction"):
        st.Pairing(dumpio.open_dump(path, check_complete=False), fraction=2.0)
    with pytest.raises(ParameterError, match="at least 2 positions"):
        st.nearest_neighbour(pos[:1])


def test_sessile_deck_noise_remedy_is_off_by_default_and_on_when_asked(tmp_path):
    """inputs/sessile_drop.lmp -var noise T adds fix langevin on the fluid (docs/model.md section 11); without it
    the deck has no thermostat and two runs are identical, with it the trajectory changes."""
    from conftest import REPO

    from pfsph import scene
    from pfsph.run import run_deck

    out = {}
    for tag, extra in (("off", {}), ("off2", {}), ("on", {"noise": 0.003})):
        work = tmp_path / tag
        work.mkdir()
        wall = scene.flat_wall(6.0, 6.0, thickness=1.0, lz=8.0)
        scene.place_droplet(wall, scene.droplet(radius=1.2, placement="lattice"), gap=0.5).write(work / "s.data")
        res = run_deck(REPO / "inputs" / "sessile_drop.lmp", work, timeout=300,
                       variables={"data": "s.data", "slist": "0.03", "eq": 20, "ramp": 40, "settle": 20, "hold": 40,
                                  "maxchunks": 1, "every": 20, **extra})
        log = (work / "log.lammps").read_text()
        out[tag] = (log, dumpio.open_dump(work / "sessile.s0.03.dump").atoms.positions.copy())
        assert res.output is not None
    assert "fix             noise fluid langevin 0.003 0.003 10.0 4928 zero yes" in out["on"][0]
    assert "langevin 0" not in out["off"][0] and "\nfix             noise" not in out["off"][0]
    assert np.array_equal(out["off"][1], out["off2"][1])
    assert not np.allclose(out["off"][1], out["on"][1], atol=1e-6)
