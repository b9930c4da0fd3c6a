"""Scenes: drops, walls, films, placement, data files and JSON metadata."""

import json
import re
from pathlib import Path

import numpy as np
import pytest

from pfsph import decks, params, roughness, scene
from pfsph.dumpio import read_data
from pfsph.errors import DumpError, ParameterError


def test_droplet_radius_and_density():
    d = scene.droplet(radius=3.0, seed=1, placement="random")
    assert d.n_fluid == round(params.NUMBER_DENSITY * 4 / 3 * np.pi * 27)
    r = np.linalg.norm(d.positions, axis=1)
    assert r.max() <= 3.0
    # uniform ball: half of the particles inside r = R / 2^(1/3)
    assert np.mean(r < 3.0 / 2 ** (1 / 3)) == pytest.approx(0.5, abs=0.02)


def test_droplet_from_count_and_lattice():
    d = scene.droplet(n_particles=902, placement="random")
    assert d.metadata["parameters"]["radius"] == pytest.approx(1.77, abs=0.01)  # paper: 902 <-> 1.77 h
    lat = scene.droplet(radius=3.0, placement="lattice")
    assert lat.n_fluid == pytest.approx(params.NUMBER_DENSITY * 4 / 3 * np.pi * 27, rel=0.05)
    nn = np.sort(np.linalg.norm(lat.positions[:50, None] - lat.positions[None], axis=-1), axis=1)[:, 1]
    assert nn.min() == pytest.approx((4 / params.NUMBER_DENSITY) ** (1 / 3) / np.sqrt(2), rel=1e-6)


def test_flat_wall_density_and_thickness():
    w = scene.flat_wall(8.0, 6.0, thickness=1.0)
    z = w.positions[:, 2]
    assert z.max() - z.min() >= 1.0
    layers = np.unique(np.round(z, 6)).size
    volume = 8.0 * 6.0 * layers * w.metadata["parameters"]["layer_spacing"]
    assert w.n_wall / volume == pytest.approx(params.NUMBER_DENSITY, rel=1e-9)
    # tiles the periodic box: x spacing divides the box
    xs = np.unique(np.round(w.positions[:, 0], 6))
    assert np.allclose(np.diff(xs), 8.0 / xs.size)


def _top_heights(wall):
    nx, ny = wall.metadata["parameters"]["grid"]
    lx, ly = wall.lengths[:2]
    i = np.floor(wall.positions[:, 0] / (lx / nx)).astype(int)
    j = np.floor(wall.positions[:, 1] / (ly / ny)).astype(int)
    top = np.full((nx, ny), -np.inf)
    np.maximum.at(top, (i, j), wall.positions[:, 2])
    return top, lx / nx, ly / ny


@pytest.mark.parametrize("zeta", [0.25, 0.5, 0.75])
def test_rough_wall_hurst_and_rms(zeta):
    w = scene.rough_wall(16.0, 16.0, zeta, rms=0.4, seed=7)
    top, dx, dy = _top_heights(w)
    p = w.metadata["parameters"]
    measured = roughness.measure_hurst(top, dx, dy, p["lambda_min"], p["lambda_max"], "psd")
    assert measured == pytest.approx(zeta, abs=0.05)
    assert w.metadata["measured"]["hurst_psd"] == pytest.approx(zeta, abs=0.05)
    assert top.std() == pytest.approx(0.4, rel=1e-6)
    # filled below the surface for at least h
    assert top.min() - w.positions[:, 2].min() >= 1.0


def test_rough_wall_hhc_orders_with_zeta():
    hhc = [scene.rough_wall(16.0, 16.0, z, 0.4, seed=2).metadata["measured"]["hurst_hhc"]
           for z in (0.25, 0.5, 0.75)]
    assert hhc[0] < hhc[1] < hhc[2]
    assert hhc[1] == pytest.approx(0.5, abs=0.08)


def test_rough_wall_seed_reproducible():
    a = scene.rough_wall(8.0, 8.0, 0.5, 0.3, seed=11)
    b = scene.rough_wall(8.0, 8.0, 0.5, 0.3, seed=11)
    c = scene.rough_wall(8.0, 8.0, 0.5, 0.3, seed=12)
    np.testing.assert_array_equal(a.positions, b.positions)
    assert not np.array_equal(a.height_map, c.height_map)


def test_rough_wall_bad_parameters():
    for bad in (0.0, 1.0, -0.2, 1.5):
        with pytest.raises(ParameterError, match=r"Hurst exponent.*\(0, 1\)"):
            scene.rough_wall(8.0, 8.0, bad, 0.3)
    with pytest.raises(ParameterError, match="lambda_min"):
        scene.rough_wall(8.0, 8.0, 0.5, 0.3, lambda_min=0.1)
    with pytest.raises(ParameterError, match="thickness"):
        scene.flat_wall(8.0, 8.0, thickness=0.5)


def test_prewet_film_mass_per_area():
    w = scene.flat_wall(8.0, 8.0)
    wet = scene.prewet(w, 0.4, seed=3, placement="random")
    film = wet.positions[wet.types == 1]
    assert len(film) == pytest.approx(params.NUMBER_DENSITY * 0.4 * 64, abs=1)
    above = film[:, 2] - w.metadata["wall_top"]
    assert above.min() > 0 and above.max() <= 0.4


def test_prewet_rough_follows_surface():
    w = scene.rough_wall(8.0, 8.0, 0.5, 0.3, seed=1)
    wet = scene.prewet(w, 0.3, seed=1, placement="random")
    film = wet.positions[wet.types == 1]
    np.testing.assert_allclose(film[:, 2] - w.surface(film[:, 0], film[:, 1]), 0.15, atol=1e-9)


def test_place_droplet_resting_and_gap(tmp_path):
    w = scene.flat_wall(12.0, 12.0)
    d = scene.droplet(radius=2.0, seed=4, placement="random")
    rest = scene.place_droplet(w, d)
    lifted = scene.place_droplet(w, d, gap=0.5)
    a = scene.spacing()
    fluid_rest = rest.positions[rest.types == 1]
    fluid_lift = lifted.positions[lifted.types == 1]
    assert fluid_rest[:, 2].min() == pytest.approx(w.metadata["wall_top"] + a)
    assert fluid_lift[:, 2].min() == pytest.approx(w.metadata["wall_top"] + a + 0.5)
    assert fluid_rest[:, :2].mean(axis=0) == pytest.approx([6.0, 6.0], abs=0.1)
    data, meta = rest.write(tmp_path / "drop.data")
    doc = json.loads(meta.read_text())
    assert doc["counts"] == {"fluid": d.n_fluid, "wall": w.n_wall, "total": d.n_fluid + w.n_wall}
    assert doc["drop"]["seed"] == 4 and doc["pfsph_version"]
    text = data.read_text()
    assert "Masses" in text and "Atoms # atomic" in text and "2 atom types" in text
    back = read_data(data)
    assert back.counts() == rest.counts()
    np.testing.assert_allclose(back.box, rest.box)


def test_place_on_prewetted_removes_overlap():
    w = scene.prewet(scene.flat_wall(10.0, 10.0), 0.4, seed=0)
    d = scene.droplet(radius=2.0, seed=0, placement="random")
    s = scene.place_droplet(w, d)
    fluid = s.positions[s.types == 1]
    assert fluid[-d.n_fluid:, 2].min() > w.metadata["wall_top"] + 0.4


def test_gravity_vector_eq23():
    np.testing.assert_allclose(scene.gravity_vector(1.0, 90.0), [1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(scene.gravity_vector(2.0, 0.0), [0.0, 0.0, -2.0], atol=1e-15)
    g = scene.gravity_vector(1.0, 30.0)
    assert g[0] == pytest.approx(0.5) and g[2] == pytest.approx(-np.sqrt(3) / 2)
    with pytest.raises(ParameterError, match="120"):
        scene.gravity_vector(1.0, 120.0)


def _deck_variables(text):
    return dict(re.findall(r"^variable\s+(\w+)\s+index\s+(\S+)", text, flags=re.M))


def test_relaxation_deck_sets_the_variables_of_the_inputs_deck(tmp_path):
    deck = scene.relaxation_deck("bulk.data", "relaxed.data", viscosity=0.5, v_stop=2e-4, max_steps=300,
                                 check_every=50, dt0=2e-3, mass=1.5, density=30.0)
    assert _deck_variables(deck) == {
        "data_in": "bulk.data", "data_out": "relaxed.data", "mu": "0.5", "v_stop": "0.0002",
        "max_steps": "300", "check_every": "50", "dt0": "0.002", "mass": "1.5", "rho0": "30",
        "params": str(decks.include_path("calibrated").resolve())}
    include = re.search(r"^include\s+(\S+)$", deck, flags=re.M)
    included = Path(include.group(1))
    assert included.is_absolute() and included.name == "relax_random_fluid.lmp"
    text = included.read_text()
    # every variable the wrapper sets is one the deck (or its model-set include) defines; the deck uses its own
    own = _deck_variables(text)
    model_set = _deck_variables(decks.include_path("calibrated").read_text())
    assert set(_deck_variables(deck)) <= set(own) | set(model_set)
    for name in set(own) | {"rho0", "cohesion"}:
        assert "${" + name + "}" in text
    for line in ("pair_coeff      * * 0.0 ${mu}", "fix             dens all pfsph/density eos linear ${c} ${rho0}",
                 "boundary        p p p", "comm_modify     vel yes", "fix             dt all pfsph/dt",
                 "fix             stop all halt ${check_every} v_vmax < ${v_stop} error continue"):
        assert line in text
    # the defaults are the library's
    assert _deck_variables(scene.relaxation_deck("a", "b"))["rho0"] == f"{params.NUMBER_DENSITY:g}"
    with pytest.raises(ParameterError, match="viscosity"):
        scene.relaxation_deck("a", "b", viscosity=0.0)


def test_carving(tmp_path):
    box = scene.random_box(6.0, seed=5)
    data, _ = box.write(tmp_path / "bulk.data")
    drop = scene.carve_droplet(data, 2.0)
    assert drop.n_fluid == pytest.approx(params.NUMBER_DENSITY * 4 / 3 * np.pi * 8, rel=0.1)
    assert np.linalg.norm(drop.positions, axis=1).max() <= 2.0
    with pytest.raises(ParameterError, match="does not fit"):
        scene.carve_droplet(box, 3.5)


def test_carve_droplet_from_missing_file(tmp_path):
    with pytest.raises(DumpError, match="does not exist"):
        scene.carve_droplet(tmp_path / "missing.data", 1.0)


def test_declared_fields_are_set_and_carried():
    flat = scene.flat_wall(8.0, 8.0, density=30.0)
    rough = scene.rough_wall(8.0, 8.0, 0.5, 0.3, seed=1)
    assert flat.height_map is None and flat.density == 30.0 and flat.film is None
    assert rough.height_map.shape == tuple(rough.metadata["parameters"]["grid"])
    np.testing.assert_allclose(rough.height_map.max(), rough.metadata["wall_top"])
    wet = scene.prewet(rough, 0.3, density=35.0, seed=1)
    assert wet.height_map is rough.height_map and wet.density == rough.density
    film = {k: v for k, v in wet.film.items() if k != "height"}
    assert film == {"thickness": 0.3, "density": 35.0, "layers": 1, "n_particles": wet.n_fluid, "seed": 1,
                    "placement": "lattice"}
    assert 0 < wet.film["height"] < 0.3 + rough.metadata["parameters"]["rms"] * 6
    on = scene.place_droplet(wet, scene.droplet(radius=1.5, seed=2))
    assert on.film == wet.film and on.height_map is rough.height_map and on.density == rough.density
    # the drop rests one spacing of the wall's density above the film
    lowest = on.metadata["placement"]["lowest_drop_z"]
    assert on.metadata["placement"]["clearance"] == pytest.approx(params.spacing(rough.density))
    assert lowest > rough.height_map.min() + 0.3
    # the JSON records the film at the top and in the wall's record
    info = on.info()
    assert info["film"] == wet.film and info["wall"]["film"] == wet.film
    assert scene.droplet(radius=1.0, density=20.0).density == 20.0
    assert scene.random_box(3.0, density=25.0).density == 25.0


def test_the_model_numbers_come_from_params():
    assert (scene.FLUID, scene.WALL) == (params.FLUID_TYPE, params.WALL_TYPE)
    assert scene.spacing is params.spacing
    assert not hasattr(scene, "PAPER_DENSITY")
    d = scene.droplet(radius=2.0)
    assert d.metadata["parameters"]["density"] == params.NUMBER_DENSITY == d.density


def test_prewet_lattice_layers_fill_from_the_bottom():
    w = scene.flat_wall(8.0, 8.0)
    nx, ny = w.metadata["parameters"]["grid"]
    a, top = scene.spacing(), w.metadata["wall_top"]
    for t, layers in ((0.2, 1), (0.3, 2), (0.5, 2), (0.9, 4)):
        wet = scene.prewet(w, t, seed=4)
        film = wet.positions[wet.types == 1]
        assert len(film) == round(params.NUMBER_DENSITY * t * 64) and wet.film["layers"] == layers
        levels, counts = np.unique(np.round(film[:, 2] - top, 6), return_counts=True)
        np.testing.assert_allclose(levels, (0.5 + np.arange(layers)) * a, atol=1e-6)
        assert all(c == nx * ny for c in counts[:-1]) and counts[-1] <= nx * ny  # full layers, then the rest
        # layer 0 in the hollows of the wall's top layer: no film particle right above a wall column
        first = film[np.isclose(film[:, 2] - top, 0.5 * a)]
        col = np.mod(first[:, :2] / [8.0 / nx, 8.0 / ny], 1.0)
        np.testing.assert_allclose(np.minimum(col, 1 - col), 0.0, atol=1e-9)
    # the seed chooses the sites of the partly filled layer only
    one, two = scene.prewet(w, 0.5, seed=1), scene.prewet(w, 0.5, seed=2)
    assert not np.array_equal(one.positions, two.positions)
    np.testing.assert_array_equal(scene.prewet(w, 0.5, seed=1).positions, one.positions)
    with pytest.raises(ParameterError, match="placement"):
        scene.prewet(w, 0.3, placement="grid")


def test_drop_on_a_lattice_film_clears_its_top_layer():
    w = scene.prewet(scene.flat_wall(10.0, 10.0), 0.3, seed=0)  # 2 % of the film in a second layer at 0.44 h
    d = scene.droplet(radius=2.0, seed=0, placement="random")
    s = scene.place_droplet(w, d)
    assert s.positions[-d.n_fluid:, 2].min() > w.metadata["wall_top"] + w.film["height"]
