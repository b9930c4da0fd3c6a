"""Films on the wall outside the drop."""

import numpy as np
import pytest

from pfsph import dumpio, scene
from pfsph.analysis import film, synthetic
from pfsph.errors import ParameterError


def test_prewetted_film_fraction_and_thickness(tmp_path):
    wet = scene.prewet(scene.flat_wall(16.0, 12.0), 0.4, seed=2, placement="random")
    s = scene.place_droplet(wet, scene.droplet(radius=2.2, seed=3, placement="random"))
    n_fluid = s.n_fluid
    n_drop = scene.droplet(radius=2.2, seed=3, placement="random").n_fluid
    n_film = n_fluid - n_drop
    dumpio.write_dump(tmp_path / "f.dump", [(0, synthetic.dump_table(s.positions, s.types))], s.box)
    res = film.FilmAnalysis(dumpio.open_dump(tmp_path / "f.dump")).run().results
    # the drop's footprint cells are excluded from the film, nothing else
    assert res.n_film[0] == pytest.approx(n_film, rel=0.12)
    assert res.film_fraction[0] == pytest.approx(n_film / n_fluid, rel=0.12)
    assert res.mean_thickness[0] == pytest.approx(0.4, rel=0.15)
    assert res.coverage[0] > 0.8
    assert res.thickness_map.shape == (16, 12)


def test_dry_wall_has_no_film(tmp_path):
    s = scene.place_droplet(scene.flat_wall(10.0, 10.0), scene.droplet(radius=2.0, seed=1, placement="random"))
    dumpio.write_dump(tmp_path / "f.dump", [(0, synthetic.dump_table(s.positions, s.types))], s.box)
    res = film.FilmAnalysis(dumpio.open_dump(tmp_path / "f.dump")).run().results
    assert res.n_film[0] == 0 and res.film_fraction[0] == 0.0
    assert np.all(res.profile == 0)


def test_trailing_film_of_known_mass_behind_a_cap(tmp_path):
    """A cap (90 deg) and a film patch of known particle count behind it: the film fraction is the patch's share,
    all of it in the trail, and 0.5 h cells read the patch's one full layer as about a = 0.294 h thick."""
    s = synthetic.cap_with_film_patch(90.0, 60.0, (0.5, 4.0, 4.0, 12.0), 16.0, seed=5)
    dumpio.write_dump(tmp_path / "t.dump", [(0, synthetic.dump_table(s["positions"], s["types"]))], s["box"])
    truth = s["n_patch"] / (s["n_cap"] + s["n_patch"])
    for film_height in (0.4, 0.6, 1.0):
        res = film.FilmAnalysis(dumpio.open_dump(tmp_path / "t.dump"), cell=0.5, film_height=film_height).run().results
        # the cap's rim adds a few particles (at most 1 % of the fluid here)
        assert res.film_fraction[0] == pytest.approx(truth, abs=0.01)
        assert res.film_fraction[0] >= truth - 1e-12
        assert res.trail_fraction[0] == pytest.approx(truth, abs=0.01)
        assert res.mean_thickness[0] == pytest.approx(scene.spacing(), rel=0.05)
        assert res.trail_mean_thickness[0] == pytest.approx(scene.spacing(), rel=0.05)
        assert res.coverage[0] == pytest.approx(3.5 * 8.0 / 16.0 ** 2, abs=0.01)
        assert res.n_leak[0] == 0
    coarse = film.FilmAnalysis(dumpio.open_dump(tmp_path / "t.dump"), cell=2.0, film_height=0.6).run().results
    assert coarse.film_fraction[0] == pytest.approx(truth, abs=0.01)  # the mass does not depend on the cell
    # the thickness does: 2 h cells at the patch's edges are covered in part, the covered area is overestimated
    assert coarse.coverage[0] > 3.5 * 8.0 / 16.0 ** 2 + 0.03
    assert coarse.mean_thickness[0] < 0.85 * res.mean_thickness[0]


def test_film_inside_the_wall_is_a_leak_not_film(tmp_path):
    s = synthetic.cap_with_film_patch(90.0, 60.0, (0.5, 4.0, 4.0, 12.0), 16.0, seed=5)
    top = s["positions"][s["types"] == 2, 2].max()
    deep = np.array([[2.0, 2.0, top - 0.5], [2.3, 2.0, top - 0.6]])
    pos, types = np.vstack([s["positions"], deep]), np.concatenate([s["types"], [1, 1]])
    dumpio.write_dump(tmp_path / "t.dump", [(0, synthetic.dump_table(pos, types))], s["box"])
    res = film.FilmAnalysis(dumpio.open_dump(tmp_path / "t.dump"), cell=0.5, film_height=0.6).run().results
    assert res.n_leak[0] == 2 and res.n_film[0] == pytest.approx(s["n_patch"], abs=0.01 * len(types))
    with pytest.raises(ParameterError, match="leak_depth"):
        film.FilmAnalysis(dumpio.open_dump(tmp_path / "t.dump"), leak_depth=0)
