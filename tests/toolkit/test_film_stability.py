"""Films on prewetted walls (paper section 5, Fig. 12): the classifier, the deck and the map's driver.

* periodic labelling joins sets across the edges of the map;
* the classifier on synthetic lattice films of known covered fraction: a whole film is stable with covered 1,
  a film with a dry disc or split into stripes is broken at the frame the hole appears, the covered fraction
  and the hole's area within the cell discretisation; fluid inside the wall wets nothing; one broken frame is
  not a breakup unless ``confirm`` = 1;
* ``pfsph analyze film-stability`` gives the classifier's verdict and refuses bad thresholds;
* with LAMMPS, at the smoke size of ``pfsph.calibration.film_stability`` (4 x 4 h, T = 0.5 h, mu = 0.03): the film
  at s_sf = 0.01 (110 deg) breaks, the film at s_sf = 0.06 (60 deg, the lowest calibrated angle) stays (about
  2.5 core-s); the deck resumes from a restart file and refuses bad input.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import REPO

from pfsph import cli, dumpio, params, scene
from pfsph.analysis import film_stability as fs
from pfsph.analysis import synthetic
from pfsph.campaign import ResultsTable
from pfsph.errors import ParameterError

L = 8.0


def _driver():
    from pfsph.calibration import film_stability

    return film_stability


def _dump(path, films):
    """A dump with one frame per synthetic film (all on the same wall and box), steps 0, 100, ..."""
    frames = [(100 * k, synthetic.dump_table(f["positions"], f["types"])) for k, f in enumerate(films)]
    dumpio.write_dump(path, frames, films[0]["box"])
    return path


def _hole(r, cx=L / 2, cy=L / 2):
    return lambda x, y: np.hypot(x - cx, y - cy) > r


def test_periodic_label_joins_across_the_edges():
    m = np.zeros((8, 8), bool)
    m[:, 0] = m[:, 7] = True  # one stripe across the y edge
    labels, sizes = fs.periodic_label(m)
    assert sizes.tolist() == [16] and set(np.unique(labels)) == {0, 1}
    m[:, 3] = True  # a second, separate stripe
    assert fs.periodic_label(m)[1].tolist() == [16, 8]
    c = np.zeros((6, 6), bool)
    c[0, 0] = c[5, 5] = c[0, 5] = c[5, 0] = True  # four corners: one set on a torus (4-connected across edges)
    assert fs.periodic_label(c)[1].tolist() == [4]
    assert fs.periodic_label(np.zeros((3, 3), bool))[1].size == 0
    with pytest.raises(ParameterError, match="2-D"):
        fs.periodic_label(np.zeros(4, bool))


def test_uniform_film_is_stable_and_covered(tmp_path):
    whole = synthetic.film_on_wall(L, L, lift=2.0)
    assert whole["n_film"] == whole["n_sites"]
    run = fs.FilmStability(dumpio.open_dump(_dump(tmp_path / "f.dump", [whole] * 3))).run()
    r = run.results
    assert r.verdict == fs.STABLE and r.breakup_time is None
    np.testing.assert_array_equal(r.covered, 1.0)
    assert r.n_patches.tolist() == [1, 1, 1] and r.n_holes.tolist() == [0, 0, 0]
    assert r.summary["thickness"] == pytest.approx(scene.spacing(), rel=0.03)  # one full layer: a = 0.294 h
    assert r.summary["leak_max"] == 0 and r.wet_map.shape == (16, 16)


def test_film_with_a_dry_hole_breaks_when_the_hole_opens(tmp_path):
    whole = synthetic.film_on_wall(L, L, lift=2.0)
    holed = synthetic.film_on_wall(L, L, lift=2.0, keep=_hole(2.0))
    run = fs.FilmStability(dumpio.open_dump(_dump(tmp_path / "f.dump", [whole, whole, holed, holed]))).run()
    r = run.results
    area = np.pi * 2.0 ** 2
    assert r.covered[0] == 1.0
    assert r.covered[2] == pytest.approx(1 - area / L ** 2, abs=0.03)  # 0.804; cells of 0.5 h
    assert r.n_holes[2] == 1 and r.n_patches[2] == 1
    # the fluid of the hole gathered 2 h above the wall: piled up
    assert r.high_fraction[0] == 0 and r.high_fraction[2] == pytest.approx(1 - holed["n_film"] / holed["n_sites"])
    assert r.largest_hole[2] == pytest.approx(area, rel=0.15)
    assert r.verdict == fs.BROKEN and r.breakup_frame == 2 and r.breakup_time == 200.0
    assert r.summary["breakup_after"] == 200.0 and r.summary["breakup_frame"] == 2
    # a hole too small to take a tenth of the wall leaves the film stable
    small = synthetic.film_on_wall(L, L, lift=2.0, keep=_hole(1.0))
    r = fs.FilmStability(dumpio.open_dump(_dump(tmp_path / "s.dump", [small] * 3))).run().results
    assert r.n_holes[0] == 1 and r.covered[0] > 0.9 and r.verdict == fs.STABLE


def test_film_split_into_patches_breaks(tmp_path):
    stripes = synthetic.film_on_wall(L, L, lift=2.0, keep=lambda x, y: (y < 2.5) | ((y >= 4.0) & (y < 6.5)))
    wrapped = synthetic.film_on_wall(L, L, lift=2.0, keep=lambda x, y: (y < 1.5) | (y >= 6.5))
    r = fs.FilmStability(dumpio.open_dump(_dump(tmp_path / "p.dump", [stripes, stripes, wrapped, wrapped]))).run().results
    assert r.n_patches[0] == 2 and r.covered[0] == pytest.approx(5 / 8, abs=0.04)
    # the stripe across the periodic boundary is one patch; it leaves 5/8 of the wall dry: broken by coverage
    assert r.n_patches[2] == 1 and r.covered[2] == pytest.approx(3 / 8, abs=0.04)
    assert r.broken.all() and r.verdict == fs.BROKEN and r.breakup_frame == 0


def test_fluid_inside_the_wall_wets_nothing_and_counts_as_leak(tmp_path):
    f = synthetic.film_on_wall(L, L, lift=2.0, keep=_hole(2.0))
    inside = np.array([[L / 2, L / 2, f["wall_top"] - 0.5], [L / 2 + 0.5, L / 2, f["wall_top"] - 0.05]])
    f["positions"] = np.vstack([f["positions"], inside])
    f["types"] = np.concatenate([f["types"], [1, 1]])
    r = fs.FilmStability(dumpio.open_dump(_dump(tmp_path / "l.dump", [f] * 2))).run().results
    assert r.n_leak[0] == 1 and r.n_below[0] == 2  # 0.5 h deep: leaked; 0.05 h: in a hollow of the top layer
    # the particle in the hollow wets its cell, the leaked one does not
    ref = fs.FilmStability(dumpio.open_dump(_dump(tmp_path / "h.dump", [synthetic.film_on_wall(L, L, lift=2.0, keep=_hole(2.0))] * 2)))
    assert r.covered[0] == pytest.approx(ref.run().results.covered[0] + 1 / 256)


def test_one_broken_frame_is_no_breakup_unless_confirm_is_one(tmp_path):
    whole = synthetic.film_on_wall(L, L, lift=2.0)
    holed = synthetic.film_on_wall(L, L, lift=2.0, keep=_hole(2.0))
    dump = _dump(tmp_path / "f.dump", [whole, holed, whole, whole])
    assert fs.FilmStability(dumpio.open_dump(dump)).run().results.verdict == fs.STABLE
    r = fs.FilmStability(dumpio.open_dump(dump), confirm=1).run().results
    assert r.verdict == fs.BROKEN and r.breakup_frame == 1
    assert fs.breakup([False, True, True], [0.0, 1.0, 2.0]) == (1, 1.0)
    assert fs.breakup([True, False, True], [0.0, 1.0, 2.0]) == (None, None)


@pytest.mark.parametrize("kwargs, match", [({"cell": 0}, "cell"), ({"covered_threshold": 1.5}, "covered_threshold"),
                                           ({"confirm": 0}, "confirm"), ({"min_patch": -1}, "min_patch"),
                                           ({"times": [0.0]}, "times has 1 entries")])
def test_bad_parameters_are_refused(tmp_path, kwargs, match):
    dump = _dump(tmp_path / "f.dump", [synthetic.film_on_wall(4.0, 4.0, lift=2.0)] * 2)
    with pytest.raises(ParameterError, match=match):
        fs.FilmStability(dumpio.open_dump(dump), **kwargs).run()


def test_cli_film_stability(tmp_path, capsys):
    whole = synthetic.film_on_wall(L, L, lift=2.0)
    holed = synthetic.film_on_wall(L, L, lift=2.0, keep=_hole(2.0))
    dump = _dump(tmp_path / "f.dump", [whole, holed, holed])
    out = tmp_path / "s.json"
    assert cli.main(["analyze", "film-stability", str(dump), "--quiet", "--json", str(out),
                     "--csv", str(tmp_path / "f.csv")]) == 0
    s = json.loads(out.read_text())
    assert s["verdict"] == "broken" and s["breakup_frame"] == 1 and s["time_source"].startswith("dump steps")
    assert (tmp_path / "f.csv").read_text().count("\n") == 4
    assert cli.main(["analyze", "film-stability", str(dump), "--quiet", "--covered-threshold", "0.7",
                     "--json", str(out)]) == 0
    assert json.loads(out.read_text())["verdict"] == "stable"  # 0.80 covered is above 0.7
    assert cli.main(["analyze", "film-stability", str(dump), "--quiet", "--covered-threshold", "2"]) == 2
    assert "covered_threshold must lie in (0, 1]" in capsys.readouterr().err


def test_map_grid_and_the_paper_statement():
    d = _driver()
    grid = d.points("laptop")
    # the calibrated s_sf of the paper's 110, 80 and 60 deg, where the paper's films broke, and two stronger walls
    s_sf_paper = sorted(params.S_SF_FOR_PAPER_THETA.values())
    assert {(p["s_sf"], p["thickness"]) for p in grid} == {(s, t) for s in (*s_sf_paper, 0.08, 0.1)
                                                           for t in (0.3, 0.4, 0.5)}
    assert {p["s_sf"]: p["paper"] for p in grid} == {**{s: "broken" for s in s_sf_paper}, 0.08: "-", 0.1: "-"}
    assert d.GRIDS["laptop"]["vars"]["tmax"] == 400 and d.MU == 0.03  # the paper's Fig. 12: mu = 0.03, t = 340


def test_smoke_film_breaks_at_110_and_stays_at_60_degrees(tmp_path):
    """The smoke map: s_sf = 0.01 breaks within a few time units of the free start, s_sf = 0.06 stays covered."""
    d = _driver()
    table = ResultsTable(tmp_path / "smoke.csv")
    frames = tmp_path / "frames.csv"
    rows = {p["s_sf"]: d.run_one("smoke", p, table, tmp_path / "runs" / p["name"], frames=frames)
            for p in d.points("smoke")}
    dry, wet = rows[0.01], rows[0.06]
    assert dry["status"] == wet["status"] == "ok"
    assert dry["verdict"] == "broken", dry
    assert 0 <= dry["breakup_after"] < 15 and dry["covered_last"] < 0.75  # measured: 2-9 and 0.31-0.63 (6 seeds)
    assert wet["verdict"] == "stable", wet
    assert wet["covered_min"] >= 0.93 and wet["leak_max"] == 0  # measured: 0.953-0.980 (6 seeds, 4 and 5 h)
    assert wet["steps_run"] == dry["steps_run"] == 1200 and wet["core_s"] > 0
    assert len(d.read_frames(frames)) == dry["frames"] + wet["frames"]
    assert [r["name"] for r in table.rows()] == ["ssf0.01_T0.5", "ssf0.06_T0.5"]


def test_deck_resumes_from_a_restart_and_refuses_bad_input(tmp_path):
    from pfsph.analysis.film_stability import analyze_run
    from pfsph.run import LammpsRunError, run_deck

    wet = scene.prewet(scene.flat_wall(4.0, 4.0, lz=6.0), 0.3, seed=3)
    data, _ = wet.write(tmp_path / "film.data")
    deck = REPO / "inputs" / "film_stability.lmp"
    common = {"data": data.name, "s_sf": 0.06, "relax": 100, "steps": 300, "every": 50, "restart_every": 200}
    first = run_deck(deck, tmp_path, variables={**common, "steps": 100})  # killed after step 200, say
    assert "FREE from step 100" in first.output and (tmp_path / "film.200.restart").is_file()
    resumed = run_deck(deck, tmp_path, variables={**common, "restart": "film.200.restart"}, log_name="log.resume")
    assert "DUMP film.from200.dump from step 200" in resumed.output and "FILM DONE at step 400" in resumed.output
    run = analyze_run([tmp_path / "film.dump", tmp_path / "film.from200.dump"],
                      [tmp_path / "log.lammps", tmp_path / "log.resume"])
    steps = [ts.data["step"] for ts in run._trajectory]
    assert steps[0] == 100 and steps[-1] == 400 and np.all(np.diff(run.times) > 0)
    for bad, message in (({"s_sf": -0.1}, "s_sf = -0.1"), ({"restart": "nofile"}, "restart = nofile"),
                         ({"damp": 0}, "damp = 0")):
        with pytest.raises(LammpsRunError):
            run_deck(deck, tmp_path / "bad", variables={**common, **bad}, log_name="log.bad")
        assert message in (tmp_path / "bad" / "log.bad").read_text()


def test_step_times_read_past_the_leak_warnings(tmp_path):
    """fix pfsph/check prints its leak warnings between thermo lines; the frame times go on after them."""
    from pfsph.lammps_log import step_times

    log = tmp_path / "log.lammps"
    log.write_text("   Step          Time            Dt     \n"
                   "         0   0              0.05\n"
                   "       100   5.0            0.05\n"
                   "WARNING: Fix pfsph/check: atom 7 of group fluid is 0.3 below the top of wall group wall at step 150\n"
                   "       200   10.0           0.05\n"
                   "       300   15.0           0.05\n"
                   "Loop time of 1.0 on 1 procs for 300 steps with 10 atoms\n")
    np.testing.assert_allclose(step_times(log, [0, 100, 200, 300]), [0.0, 5.0, 10.0, 15.0])
