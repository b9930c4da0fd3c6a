"""Films on the wall outside the drop."""

import numpy as np
import pytest

from pfsph import dumpio, scene
from pfsph.analysis import film, synthetic


def test_prewetted_film_fraction_and_thickness(tmp_path):
    wet = scene.prewet(scene.flat_wall(16.0, 12.0), 0.4, seed=2)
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
