"""Walls: the reduced rough wall, bad input to the wall and scene builders, walls of their own density and
mass, the amorphous wall.

* The reduced rough wall (``rough_wall(..., depth=1)``, the default) keeps every wall particle within h of
  a place fluid can reach (checked by brute force against the full wall, ``depth=None``), and LAMMPS gives
  every fluid particle of a drop on a film on it the same force, density and pressure as on the full wall
  (``run 0``, to 1e-12): with the calibrated ``constant wall 39.2`` at depth 1, with the summed wall at
  depth 2.  Negative controls: a wall cut one h under each column's own top misses particles and changes
  the forces, and the summed wall at depth 1 changes the wall densities the fluid sees.
* Bad input (Hurst exponent, film, drop, depth) ends in a ParameterError that names the value, and on the
  command line in ``error:`` and exit status 2.
* A wall of its own number density and mass (``flat_wall(density=, mass=)``, ``--wall-refine``) keeps the
  mass in the data file and under a drop.
* The amorphous wall: its density, nearest distance, top layer and reproducibility.
* A drop slides slower on a rough wall than on the smooth wall at the same parameters (a real run of
  ``inputs/sliding_drop.lmp`` on each, the rough campaign's wall at smoke size).
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
from scipy.spatial import cKDTree

from conftest import STEP0, read_dump, run_lammps

from pfsph import cli, params, scene
from pfsph.errors import ParameterError
from pfsph.lammps_log import read_thermo
from pfsph.decks import find_deck, include_path
from pfsph.run import run_deck
from pfsph.scene.walls import AMORPHOUS_MIN_DISTANCE, WALL_DEPTH, column_grid

TOL_FORCES = 1e-12


def small_rough(depth=WALL_DEPTH, **kw):
    args = {"lx": 8.0, "ly": 8.0, "hurst": 0.5, "rms": 0.5, "seed": 5, "lz": 12.0, "thickness": 2.5}
    args.update(kw)
    return scene.rough_wall(**args, depth=depth)


#: spacing of the surface samples of the brute-force distance, h: it overestimates distances by at most
#: STEP / sqrt(2)
STEP = 0.04


def surface_samples(wall, step=STEP):
    """Points of the wall's surface (the top of where fluid can be) on a fine grid, periodic in x and y."""
    lx, ly = wall.lengths[:2]
    x, y = np.meshgrid(np.arange(0.0, lx, step), np.arange(0.0, ly, step), indexing="ij")
    z = wall.surface(x, y)
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])


def distance_to_fluid_region(wall, points, step=STEP):
    """Distance (h) of each point below the surface to the region on or above it, by brute force.

    The region {z >= s(x, y)} is closed and every wall particle lies in or under it, so the nearest point
    of the region is on the surface; the sampled surface overestimates the distance by at most
    ``step / sqrt(2)``."""
    lx, ly = wall.lengths[:2]
    samples = surface_samples(wall, step)
    zspan = 4.0 * wall.box[2, 1]
    tree = cKDTree(samples, boxsize=[lx, ly, zspan])
    dist, _ = tree.query(np.column_stack([np.mod(points[:, :2], [lx, ly]), points[:, 2]]))
    return dist


@pytest.fixture(scope="module")
def full_wall_distances():
    """The full 8 x 8 h rough wall and the distance of each of its particles to where fluid can be."""
    full = small_rough(depth=None)
    return full, distance_to_fluid_region(full, full.positions)


def as_set(points):
    return {tuple(p) for p in np.round(points, 9)}


# ----------------------------------------------------------------------------- reduced rough wall

def test_reduced_wall_is_the_top_of_the_full_wall():
    full = small_rough(depth=None)
    reduced = small_rough()
    assert reduced.n_wall < 0.6 * full.n_wall
    assert full.metadata["measured"]["full_wall"] == full.n_wall == reduced.metadata["measured"]["full_wall"]
    assert as_set(reduced.positions) <= as_set(full.positions)
    np.testing.assert_array_equal(reduced.height_map, full.height_map)
    assert reduced.metadata["wall_top"] == full.metadata["wall_top"]
    assert reduced.metadata["parameters"]["depth"] == WALL_DEPTH and full.metadata["parameters"]["depth"] is None
    # the full wall keeps its meaning: thickness below the lowest column top
    assert full.height_map.min() - full.positions[:, 2].min() >= 2.5
    assert scene.rough_wall(8.0, 8.0, 0.5, 0.5, seed=5, lz=12.0, thickness=2.5).n_wall == reduced.n_wall  # default


@pytest.mark.parametrize("depth", [1.0, 2.0])
def test_reduced_wall_keeps_every_particle_within_reach(full_wall_distances, depth):
    full, dist = full_wall_distances
    reduced = small_rough(depth=depth)
    reachable = full.positions[dist <= depth + STEP]
    assert len(reachable) > 0.3 * full.n_wall
    missing = as_set(reachable) - as_set(reduced.positions)
    assert not missing, f"{len(missing)} wall particles within {depth} h of the fluid region left out"
    # and it does leave out the deep wall
    assert np.count_nonzero(dist > depth + 1.0) > 0.1 * full.n_wall


def test_a_wall_cut_under_each_column_alone_misses_particles(full_wall_distances):
    """Negative control of the brute-force check: keeping h under each column's own top is not enough."""
    full, dist = full_wall_distances
    naive = naive_cut(full)
    missing = as_set(full.positions[dist <= 1.0]) - as_set(naive.positions)
    assert len(missing) > 10


def naive_cut(full, depth=1.0):
    """The full wall cut ``depth`` under each column's own top."""
    nx, ny = full.metadata["parameters"]["grid"]
    lx, ly = full.lengths[:2]
    i = np.floor(full.positions[:, 0] / (lx / nx)).astype(int)
    j = np.floor(full.positions[:, 1] / (ly / ny)).astype(int)
    keep = full.positions[:, 2] >= full.height_map[i, j] - depth
    return scene.Scene(full.positions[keep], full.types[keep], full.box, dict(full.masses), dict(full.metadata),
                       full.surface, height_map=full.height_map, density=full.density)


#: the fluid-wall strength of the step-0 comparisons (tests/decks/step0.lmp)
SSF = 0.05


def wetted(wall, drop):
    """``wall`` under two layers of fluid that continue its columns upwards (a film at the fluid's density that
    follows every valley), with ``drop`` one spacing above the film."""
    nx, ny = wall.metadata["parameters"]["grid"]
    lx, ly = wall.lengths[:2]
    az = wall.metadata["parameters"]["layer_spacing"]
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    film = [np.column_stack([((i + 0.5) * lx / nx).ravel(), ((j + 0.5) * ly / ny).ravel(),
                             (wall.height_map + k * az).ravel()]) for k in (1, 2)]
    filmed = scene.Scene(np.vstack([wall.positions, *film]),
                         np.concatenate([wall.types, np.full(2 * nx * ny, scene.FLUID)]), wall.box,
                         dict(wall.masses), dict(wall.metadata), wall.surface, height_map=wall.height_map,
                         density=wall.density)
    return scene.place_droplet(filmed, drop, gap=2 * az)


@pytest.fixture(scope="module")
def wet_rough_walls():
    """A drop of R = 1.5 h on a two-layer film on the 8 x 8 h rough wall: on the full, reduced, summed-depth
    and naively cut walls (the same fluid on each)."""
    drop = scene.droplet(radius=1.5)
    walls = {"full": small_rough(depth=None), "reduced": small_rough(), "reduced2": small_rough(depth=2.0)}
    walls["naive"] = naive_cut(walls["full"])
    return {name: wetted(w, drop) for name, w in walls.items()}


def step0(folder, placed, model):
    data = folder / "wall.data"
    placed.write(data)
    run_lammps(STEP0, folder, vars={"data": data, "params": include_path(model), "ssf": SSF}, timeout=120)
    frame = read_dump(folder / "forces.txt")
    return frame


def fluid_rows(frame):
    fluid = frame["type"] == 1
    return {k: frame[k][fluid] for k in ("x", "y", "z", "fx", "fy", "fz", "f_dens[1]", "f_dens[2]")}


def largest_difference(a, b):
    """Largest |difference| of the fluid's forces (absolute and over the largest force), density, pressure."""
    for k in "xyz":
        assert np.array_equal(a[k], b[k]), "the fluid particles differ"
    force = max(np.abs(a[k] - b[k]).max() for k in ("fx", "fy", "fz"))
    scale = max(np.abs(a[k]).max() for k in ("fx", "fy", "fz"))
    rho = np.abs(a["f_dens[1]"] - b["f_dens[1]"]).max()
    pressure = np.abs(a["f_dens[2]"] - b["f_dens[2]"]).max()
    return force, force / scale, rho, pressure


def near_wall_density_difference(full, other, box=(8.0, 8.0)):
    """Largest |difference| of the density of the wall atoms within h of the fluid (matched by position)."""
    pos = full.vec("x", "y", "z")
    fluid, wall = full["type"] == 1, full["type"] == 2
    wrap = np.column_stack([np.mod(pos[:, :2], box), pos[:, 2]])
    dist, _ = cKDTree(wrap[fluid], boxsize=[*box, 1e3]).query(wrap)
    near = wall & (dist < 1.0)
    index = {p: k for k, p in enumerate(map(tuple, other.vec("x", "y", "z")))}
    rows = np.array([index[p] for p in map(tuple, pos[near])])
    assert np.array_equal(other["type"][rows], full["type"][near])
    return np.abs(other["f_dens[1]"][rows] - full["f_dens[1]"][near]).max(), int(near.sum())


@pytest.mark.parametrize("model, reduced", [("calibrated", "reduced"), ("paper", "reduced2")])
def test_reduced_wall_gives_the_full_walls_forces(tmp_path, wet_rough_walls, model, reduced):
    """run 0 on the full and the reduced wall: every fluid particle's force, density, pressure agree, and so
    do the densities of the wall atoms the fluid sees."""
    full = step0(tmp_path / "full", wet_rough_walls["full"], model)
    cut = step0(tmp_path / "cut", wet_rough_walls[reduced], model)
    assert np.count_nonzero(full["type"] == 1) == wet_rough_walls["full"].n_fluid > 1000
    assert wet_rough_walls[reduced].n_wall < 0.85 * wet_rough_walls["full"].n_wall
    force, relative, rho, pressure = largest_difference(fluid_rows(full), fluid_rows(cut))
    assert force < TOL_FORCES and relative < TOL_FORCES and rho < TOL_FORCES and pressure < TOL_FORCES, \
        (force, relative, rho, pressure)
    wall_rho, near = near_wall_density_difference(full, cut)
    assert near > 1000 and wall_rho < TOL_FORCES


def test_a_wall_cut_under_each_column_changes_the_forces(tmp_path, wet_rough_walls):
    """Negative control: the wall cut h under each column's own top misses wall the fluid feels."""
    full = fluid_rows(step0(tmp_path / "full", wet_rough_walls["full"], "calibrated"))
    cut = fluid_rows(step0(tmp_path / "cut", wet_rough_walls["naive"], "calibrated"))
    force, relative, rho, _ = largest_difference(full, cut)
    assert relative > 1e-6 and rho > 1e-6, (force, relative, rho)


def test_a_summed_wall_needs_depth_2(tmp_path, wet_rough_walls):
    """Negative control, and why a summed wall needs depth 2: kept to depth 1, the wall atoms next to the
    fluid miss part of their own supports, so their summed densities, and through them the fluid's forces,
    change (the fluid's own densities do not: they sum over h only)."""
    full = step0(tmp_path / "full", wet_rough_walls["full"], "paper")
    cut = step0(tmp_path / "cut", wet_rough_walls["reduced"], "paper")
    force, relative, rho, _ = largest_difference(fluid_rows(full), fluid_rows(cut))
    wall_rho, _ = near_wall_density_difference(full, cut)
    assert wall_rho > 1e-3 and relative > 1e-9, (wall_rho, relative)
    assert rho < TOL_FORCES


# ----------------------------------------------------------------------------- bad input

@pytest.mark.parametrize("zeta", [0.0, 1.0, -0.3, 1.2, float("nan"), "half"])
def test_hurst_outside_0_1_is_refused_naming_it(zeta):
    with pytest.raises(ParameterError, match=r"Hurst exponent.*\(0, 1\).*" + re.escape(repr(zeta))):
        scene.rough_wall(8.0, 8.0, zeta, 0.3)


def test_roughness_refuses_the_hurst_exponent_too():
    from pfsph import roughness

    with pytest.raises(ParameterError, match=r"\(0, 1\), got 1.5"):
        roughness.self_affine_surface(16, 16, 0.5, 0.5, 1.5, 0.3, 2.0, 8.0)


def test_depth_below_h_is_refused():
    with pytest.raises(ParameterError, match=r"wall depth 0.5 h is below the kernel support"):
        small_rough(depth=0.5)
    with pytest.raises(ParameterError, match="depth must be positive"):
        small_rough(depth=-1.0)


def test_film_thicker_than_the_box_is_refused_naming_it():
    wall = scene.flat_wall(6.0, 6.0, lz=4.0)
    with pytest.raises(ParameterError, match=r"film of thickness 3.5 h on a wall whose top is at 1.\d\d\d h "
                                             r"does not fit .*lz = 4.000 h"):
        scene.prewet(wall, 3.5)
    rough = small_rough()
    with pytest.raises(ParameterError, match=r"film of thickness 12.0 h"):
        scene.prewet(rough, 12.0)
    with pytest.raises(ParameterError, match=r"film thickness must be positive.*-0.2"):
        scene.prewet(wall, -0.2)


def test_prewet_needs_a_wall_surface():
    drop = scene.droplet(radius=1.0)
    with pytest.raises(ParameterError, match=r"prewet needs a scene with a wall surface.*'droplet' scene has none"):
        scene.prewet(drop, 0.3)
    with pytest.raises(ParameterError, match=r"place_droplet needs a scene with a wall surface.*'droplet'"):
        scene.place_droplet(drop, drop)


def test_drop_that_does_not_fit_is_refused_naming_it():
    wall = scene.flat_wall(6.0, 6.0)
    with pytest.raises(ParameterError, match=r"the drop \(5.\d\d x 5.\d\d h\) does not fit the periodic box "
                                             r"\(6.00 x 6.00 h\)"):
        scene.place_droplet(wall, scene.droplet(radius=2.8))
    scene.place_droplet(wall, scene.droplet(radius=2.0))  # 4 h wide + h fits
    with pytest.raises(ParameterError, match=r"lz = 4.0 h is too low for the drop: its top is at \d.\d\d h"):
        scene.place_droplet(wall, scene.droplet(radius=1.5), lz=4.0)


@pytest.mark.parametrize("argv, message", [
    (["droplet", "--radius", "2", "--box", "8", "8", "--wall", "rough", "--hurst", "1.2", "--rms", "0.3"],
     "Hurst exponent must lie in (0, 1), got 1.2"),
    (["rough-wall", "--box", "8", "8", "--hurst", "0", "--rms", "0.3"], "got 0.0"),
    (["flat-wall", "--box", "6", "6", "--lz", "4", "--prewet", "3.5"], "film of thickness 3.5 h"),
    (["droplet", "--radius", "3", "--box", "6", "6"], "does not fit the periodic box"),
    (["droplet", "--radius", "1.5", "--box", "6", "6", "--lz", "3"], "lz = 3.0 h is too low for the drop"),
    (["rough-wall", "--box", "8", "8", "--hurst", "0.5", "--rms", "0.3", "--wall-depth", "0.5"],
     "wall depth 0.5 h is below the kernel support"),
    (["rough-wall", "--box", "8", "8", "--hurst", "0.5", "--rms", "0.3", "--wall-depth", "2", "--full-wall"],
     "--wall-depth: not with --full-wall"),
    (["flat-wall", "--box", "6", "6", "--wall-refine", "2", "--wall-mass", "0.5"], "not with --wall-refine"),
    (["flat-wall", "--box", "6", "6", "--wall-refine", "0"], "--wall-refine must be positive"),
    (["flat-wall", "--box", "6", "6", "--wall-seed", "3"], "--wall-seed: only for a rough wall or"),
    (["droplet", "--radius", "1.5", "--box", "8", "8", "--full-wall"], "--full-wall: only for a rough wall"),
    (["droplet", "--radius", "1.5", "--box", "8", "8", "--wall", "rough", "--hurst", "0.5", "--rms", "0.2",
      "--wall-placement", "amorphous"], "--wall-placement: only for a flat wall"),
    (["flat-wall", "--box", "6", "6", "--wall-min-distance", "0.2"], "only for placement='amorphous'"),
])
def test_cli_bad_wall_input_ends_in_an_error_line(tmp_path, capsys, argv, message):
    code = cli.main(["scene", *argv, "--out", str(tmp_path / "s.data")])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("error: ") and message in err, err
    assert "Traceback" not in err and not (tmp_path / "s.data").exists()


# ----------------------------------------------------------------------------- a wall of its own density and mass

def data_masses(path):
    text = path.read_text()
    block = re.search(r"^Masses\s*\n\s*\n((?:\d+ \S+\n)+)", text, re.M).group(1)
    return {int(t): float(m) for t, m in (line.split() for line in block.splitlines())}


def test_fine_wall_of_equal_mass_density(tmp_path):
    coarse = scene.flat_wall(12.0, 12.0)
    fine = scene.flat_wall(12.0, 12.0, density=78.4, mass=0.5)
    assert fine.masses == {1: 1.0, 2: 0.5} and fine.density == 78.4
    _, _, ax, ay, az = column_grid(12.0, 12.0, 78.4)
    assert ax == pytest.approx(78.4 ** (-1 / 3), rel=0.03)
    layers = np.unique(np.round(fine.positions[:, 2], 9)).size
    mass_density = 0.5 * fine.n_wall / (12.0 * 12.0 * layers * az)
    assert mass_density == pytest.approx(params.NUMBER_DENSITY, rel=1e-9)
    assert fine.metadata["parameters"]["mass"] == 0.5
    drop = scene.droplet(radius=2.0)
    placed = scene.place_droplet(fine, drop, gap=0.5)
    assert placed.masses == {1: 1.0, 2: 0.5} and placed.n_fluid == drop.n_fluid
    assert placed.n_fluid == scene.place_droplet(coarse, drop, gap=0.5).n_fluid
    data, meta = placed.write(tmp_path / "fine.data")
    assert data_masses(data) == {1: 1.0, 2: 0.5}
    assert json.loads(meta.read_text())["masses"] == {"1": 1.0, "2": 0.5}
    wet = scene.prewet(fine, 0.3)
    assert wet.masses == fine.masses and wet.n_fluid == pytest.approx(params.NUMBER_DENSITY * 0.3 * 144, abs=1)
    with pytest.raises(ParameterError, match="wall mass must be positive"):
        scene.flat_wall(6.0, 6.0, mass=0.0)


def test_a_drop_of_another_mass_than_the_film_is_refused():
    wet = scene.prewet(scene.flat_wall(8.0, 8.0), 0.3)
    drop = scene.droplet(radius=1.5)
    drop.masses = {1: 2.0, 2: 1.0}
    with pytest.raises(ParameterError, match="fluid mass 2 differs from the film's 1"):
        scene.place_droplet(wet, drop)
    dry = scene.place_droplet(scene.flat_wall(8.0, 8.0, mass=3.0), drop)
    assert dry.masses == {1: 2.0, 2: 3.0}


@pytest.mark.parametrize("refine, density, mass", [(2, 78.4, 0.5), (8, 313.6, 0.125)])
def test_cli_wall_refine_is_the_density_and_mass(tmp_path, capsys, refine, density, mass):
    base = ["scene", "droplet", "--radius", "2", "--box", "12", "12", "--lz", "10", "--gap", "0.5"]
    assert cli.main([*base, "--wall-refine", str(refine), "--out", str(tmp_path / "r.data")]) == 0
    assert cli.main([*base, "--wall-density", str(density), "--wall-mass", str(mass),
                     "--out", str(tmp_path / "d.data")]) == 0
    capsys.readouterr()
    assert (tmp_path / "r.data").read_text().split("\n", 1)[1] == (tmp_path / "d.data").read_text().split("\n", 1)[1]
    assert data_masses(tmp_path / "r.data") == {1: 1.0, 2: mass}
    meta = json.loads((tmp_path / "r.json").read_text())
    assert meta["wall"]["parameters"]["density"] == pytest.approx(density)
    assert meta["drop"]["parameters"]["density"] == params.NUMBER_DENSITY
    assert meta["counts"]["fluid"] == scene.droplet(radius=2.0).n_fluid


# ----------------------------------------------------------------------------- the amorphous wall

@pytest.fixture(scope="module")
def amorphous():
    return scene.flat_wall(8.0, 8.0, thickness=1.0, placement="amorphous", seed=3)


def test_amorphous_wall_density_and_nearest_distance(amorphous):
    lattice = scene.flat_wall(8.0, 8.0, thickness=1.0)
    assert amorphous.n_wall == lattice.n_wall
    top = amorphous.metadata["wall_top"]
    assert top == lattice.metadata["wall_top"]
    z = amorphous.positions[:, 2]
    assert z.min() >= 0.0 and z.max() == top
    # number density away from the bounding planes
    inner = (z > 0.3 * top) & (z < 0.7 * top)
    assert np.count_nonzero(inner) / (64.0 * 0.4 * top) == pytest.approx(params.NUMBER_DENSITY, rel=0.1)
    # nearest distance, periodic in x and y, by brute force over all pairs
    a = params.spacing()
    pos = amorphous.positions
    nearest = np.inf
    for k in range(len(pos) - 1):
        d = pos[k + 1:] - pos[k]
        d[:, :2] -= 8.0 * np.round(d[:, :2] / 8.0)
        nearest = min(nearest, float(np.sqrt((d ** 2).sum(axis=1)).min()))
    assert nearest >= AMORPHOUS_MIN_DISTANCE * a * (1 - 1e-12)
    assert amorphous.metadata["measured"]["nearest"] == pytest.approx(nearest, rel=1e-9)
    # not a lattice: the x positions are not on a grid
    assert np.unique(np.round(pos[:, 0], 6)).size > 0.9 * len(pos)


def test_amorphous_wall_top_layer_and_surface(amorphous):
    nx, ny = amorphous.metadata["parameters"]["grid"]
    top = amorphous.metadata["wall_top"]
    in_plane = amorphous.positions[:, 2] == top
    assert np.count_nonzero(in_plane) == amorphous.metadata["measured"]["top_layer"] >= nx * ny
    assert np.count_nonzero(amorphous.positions[:, 2] > top - 0.5 * params.spacing()) < 2 * nx * ny
    assert amorphous.surface(3.0, 4.0) == top
    placed = scene.place_droplet(amorphous, scene.droplet(radius=1.5), gap=0.5)
    fluid = placed.positions[placed.types == 1]
    assert fluid[:, 2].min() == pytest.approx(top + params.spacing() + 0.5)
    # the decks' leak monitor, fluid below bound(wall,zmax), starts at zero
    assert np.count_nonzero(fluid[:, 2] < placed.positions[placed.types == 2, 2].max()) == 0


def test_amorphous_wall_is_reproducible(amorphous):
    again = scene.flat_wall(8.0, 8.0, thickness=1.0, placement="amorphous", seed=3)
    other = scene.flat_wall(8.0, 8.0, thickness=1.0, placement="amorphous", seed=4)
    np.testing.assert_array_equal(again.positions, amorphous.positions)
    assert not np.allclose(other.positions, amorphous.positions)
    assert amorphous.metadata["seed"] == 3 and amorphous.metadata["parameters"]["placement"] == "amorphous"


def test_amorphous_wall_refuses_a_distance_it_cannot_reach():
    with pytest.raises(ParameterError, match=r"did not relax to a nearest distance of 0.4 h"):
        scene.flat_wall(1.2, 1.2, placement="amorphous", min_distance=0.4)
    with pytest.raises(ParameterError, match="placement must be 'lattice', 'random' or 'amorphous'"):
        scene.flat_wall(3.0, 3.0, placement="glass")


def test_random_placement_is_unchanged():
    w = scene.flat_wall(6.0, 6.0, placement="random", seed=2)
    nx, ny, ax, ay, az = column_grid(6.0, 6.0, params.NUMBER_DENSITY)
    nlayers = math.ceil(1.0 / az - 1e-9) + 1
    expected = np.random.default_rng(2).random((nx * ny * nlayers, 3)) * [6.0, 6.0, (nlayers - 1) * az]
    np.testing.assert_array_equal(w.positions, expected)


def test_cli_amorphous_wall(tmp_path, capsys):
    code = cli.main(["scene", "flat-wall", "--box", "6", "6", "--wall-placement", "amorphous", "--wall-seed", "3",
                     "--out", str(tmp_path / "a.data")])
    assert code == 0, capsys.readouterr().err
    meta = json.loads((tmp_path / "a.json").read_text())
    assert meta["parameters"]["placement"] == "amorphous" and meta["seed"] == 3
    np.testing.assert_allclose(scene.flat_wall(6.0, 6.0, placement="amorphous", seed=3).metadata["measured"]["nearest"],
                               meta["measured"]["nearest"])


# ----------------------------------------------------------------------------- a drop on a rough wall


#: stages of inputs/sliding_drop.lmp for an R = 1.5 h drop at 80 deg (s_sf 0.035): g ten times the paper's so
#: that it reaches about 0.05 h per time unit on the smooth wall within 1500 steps of slide
ROUGH_SLIDE = {"s_sf": params.S_SF_FOR_PAPER_THETA[80.0], "alpha": 90, "mu": 0.1, "g": 0.001, "eq": 100, "land": 300,
               "settle": 200, "hold": 100, "tilt": 200, "steps": 1500, "every": 100, "restart_every": 5000}


def slide_velocity(folder, wall, extra=()):
    """Mean downhill centre-of-mass velocity over the second half of the slide stage, h per time unit."""
    scene.place_droplet(wall, scene.droplet(radius=1.5), gap=0.0).write(folder / "drop.data")
    run = run_deck(find_deck("sliding_drop.lmp"), folder, {"data": "drop.data", **ROUGH_SLIDE, **dict(extra)},
                   timeout=300)
    slide = read_thermo(run.log)[-1]
    assert slide["Step"][-1] == sum(ROUGH_SLIDE[k] for k in ("eq", "land", "settle", "hold", "tilt", "steps"))
    return float(np.mean(slide["v_vxc"][len(slide["v_vxc"]) // 2:]))


@pytest.mark.slow
def test_a_drop_on_a_rough_wall_moves_slower_than_on_the_smooth_wall(tmp_path):
    """The same drop, numerics and gravity on the flat wall and on the rough campaign's wall (zeta 0.5, rms
    0.5 h, seed 6): on the flat wall it slides downhill (measured 0.04-0.05 h per time unit), on the rough
    wall it moves at under half that (measured: pinned, < 0.01)."""
    smooth = slide_velocity(tmp_path / "smooth", scene.flat_wall(8.0, 8.0, lz=8.0))
    rough = slide_velocity(tmp_path / "rough", scene.rough_wall(8.0, 8.0, hurst=0.5, rms=0.5, lambda_max=8.0,
                                                                 seed=6, lz=8.0), {"leakzwall": "local 0.3"})
    assert smooth > 0.02, smooth
    assert rough < 0.5 * smooth, (rough, smooth)
