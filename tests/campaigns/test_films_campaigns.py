"""The campaigns of sections 5 and 6 and of Fig. 16 (prewetted walls, rough walls, the regime map).

* the dry-run jobs of each target and size match config/config.yaml, counted independently of the
  workflow; the inclined target `all` is unchanged (tests/campaigns/test_workflow.py);
* bad grids stop with an error naming the bad value (unknown wall or parameter set, a drop that does
  not fit the box, theta0 on the paper's set, unknown or rule-set scene options, ...);
* the analysis of a prewetted or rough run: the drop volume leaves the film out, the deposit (the mass
  a drop leaves on the wall, relative to its first frames) of a synthetic drop shedding a known film,
  the surface map of a rough wall, and a flat wall measured through its surface map as through its top;
* the numbers across runs (pfsph.analysis.campaign_tables): Re_max, the regime and its boundaries, the
  velocity ratios, gamma, the paper's statements;
* the smoke campaigns run end to end in a temporary folder, with a row and the cost of every run; the
  rough one, killed mid-way, resumes without repeating a finished run.
"""

from __future__ import annotations

import copy
import inspect
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from pfsph import dumpio, scene
from pfsph import workflow as wf
from pfsph.analysis import campaign_tables as ct
from pfsph.analysis import sliding, synthetic
from pfsph.analysis.drop import SurfaceMap
from pfsph.errors import ParameterError
from pfsph.params import NUMBER_DENSITY, PAPER_LITERAL, S_SF_FOR_PAPER_THETA, spacing
from snakemake_records import SNAKEFILE, jobs_in_log, job_stats, metadata, read_table, recorded, snakemake

ROOT = Path(__file__).resolve().parents[2]
CONFIG = wf.load_config(ROOT / "config" / "config.yaml")
#: a film LAMMPS can start: the lattice placement of pfsph.scene.prewet (a film at uniformly random x, y
#: holds pairs whose summed density exceeds the EOS's singularity, and fix pfsph/density stops at step 0)
RUNNABLE_FILM = "placement" in inspect.signature(scene.prewet).parameters


def as_list(x):
    return x if isinstance(x, list) else [x]


def count_runs(campaign, size):
    """Runs and scenes of a size, from the config alone: entries x walls x s_sf x R x alpha x mu."""
    sc = CONFIG[campaign]["sizes"][size]
    runs, scenes = 0, set()
    for entry in sc["grid"]:
        for wall in as_list(entry["wall"]):
            n_ssf = len(as_list(entry.get("s_sf", entry.get("theta0"))))
            radii = as_list(entry.get("radius", sc["radius"]))
            film = entry.get("prewet", sc.get("prewet", 0))
            runs += n_ssf * len(radii) * len(as_list(entry.get("alpha", sc["alpha"]))) * \
                len(as_list(entry.get("mu", sc["mu"])))
            scenes |= {(entry.get("name", wall), film, r) for r in radii}
    return runs, len(scenes)


# ----------------------------------------------------------------------------- grids


@pytest.mark.slow
@pytest.mark.parametrize("size", ["smoke", "laptop", "paper"])
@pytest.mark.parametrize("target", ["prewetted", "rough"])
def test_dry_run_has_the_grid(tmp_path, target, size):
    res = snakemake(tmp_path, target, "--dry-run", "--quiet", "rules", size=size)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    runs, scenes = count_runs(target, size)
    figures = {"prewetted": "figure_prewetted", "rough": "figure_rough"}[target]
    expected = {"scene_wall": scenes, "run_wall": runs, "analyze_wall": runs, "table_wall": 1, figures: 1, target: 1}
    expected["total"] = sum(expected.values())
    assert job_stats(res.stdout + res.stderr) == expected
    if target == "rough" and size == "paper":  # section 6: 3 zeta + smooth x 3 theta0 x 2 alpha
        assert runs == 4 * 3 * 2
    if target == "prewetted" and size == "paper":  # s_sf 0.04, 0.05 wet and dry, 0.06 wet: 9 R x 9 alpha x 3 mu
        assert runs == 5 * 81 * 3


@pytest.mark.slow
def test_regime_dry_run_needs_the_campaigns_tables(tmp_path):
    res = snakemake(tmp_path, "regime", "--dry-run", "--quiet", "rules")
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    stats = job_stats(res.stdout + res.stderr)
    prewetted, _ = count_runs("prewetted", "smoke")
    assert stats["table_regime"] == stats["figure_regime"] == 1
    assert stats["run_wall"] == prewetted  # the prewetted campaign's runs (the rough table is optional)
    assert stats["run_sliding"] == len(wf.grid(CONFIG, "smoke", "sliding"))  # the inclined sliding table
    assert "run_critical" not in stats


def test_grid_keys_walls_parameter_sets_and_s_sf():
    runs = wf.wall_grid(CONFIG, "prewetted", "paper")
    assert {(r.entry, r.params, r.s_sf, r.prewet) for r in runs} == {
        ("paper", "paper", 0.04, 0.3), ("paper", "paper", 0.05, 0.3), ("paper-dry", "paper", 0.04, 0.0),
        ("paper-dry", "paper", 0.05, 0.0), ("calibrated", "calibrated", 0.06, 0.3)}
    r = next(r for r in runs if r.entry == "paper" and r.s_sf == 0.05)
    assert r.theta0 == 32.0 and r.model.wall == "summed" and r.model.sigma == pytest.approx(PAPER_LITERAL.sigma)
    assert r.key.startswith("paper/T0.3_R1.77_ssf0.05_a10_mu0.01") and r.scene_key == "paper_T0.3_R1.77"
    rough = wf.wall_grid(CONFIG, "rough", "paper")
    assert {(r.wall, r.hurst) for r in rough} == {("smooth", None), ("zeta0.25", 0.25), ("zeta0.5", 0.5),
                                                  ("zeta0.75", 0.75)}
    assert {(r.theta0, r.s_sf) for r in rough} == set(S_SF_FOR_PAPER_THETA.items())
    z = next(r for r in rough if r.wall == "zeta0.75")
    assert wf.scene_arguments(z.scene) == ["--wall", "rough", "--hurst", "0.75", "--rms", "0.5", "--lambda-max",
                                           "12", "--wall-seed", "6"]
    assert dict(z.vars) == {"leakzwall": "local 0.3"}
    assert wf.scene_arguments([("full_wall", True), ("x", False), ("box", [1, 2])]) == ["--full-wall", "--box", "1", "2"]


def _bad(campaign, change):
    config = copy.deepcopy(CONFIG)
    change(config[campaign])
    return config


@pytest.mark.parametrize("campaign, change, message", [
    ("prewetted", lambda c: c["sizes"]["smoke"]["grid"].append({"wall": "granite", "s_sf": [0.05]}),
     "unknown wall 'granite': choose one of calibrated, paper"),
    ("prewetted", lambda c: c["walls"]["paper"].update(params="literal"), "unknown parameter set 'literal'"),
    ("prewetted", lambda c: c["sizes"]["smoke"].update(radius=[3.0]),
     r"R = 3 h at theta0 = 60 deg rests on a footprint 9.6 h wide.*8 x 8 h box"),
    ("prewetted", lambda c: c["sizes"]["smoke"]["grid"].append({"wall": "paper", "theta0": [40]}),
     "theta0 maps to s_sf for the calibrated set only"),
    ("prewetted", lambda c: c["sizes"]["smoke"].update(prewet=0.7), "prewet T = 0.7 h reaches the film cut"),
    ("prewetted", lambda c: c["sizes"]["smoke"].update(prewet=-0.1), "prewet .* must be >= 0"),
    ("prewetted", lambda c: c["sizes"]["smoke"]["grid"].append({"wall": "paper", "s_sf": [0.05]}),
     "run paper/T0.4_R1.5_ssf0.05_a90_mu0.1 is also in grid entry 2"),
    ("prewetted", lambda c: c["sizes"]["smoke"]["grid"].append({"wall": "paper", "name": "a_b", "s_sf": [0.05]}),
     "name 'a_b' must be letters, digits, dots and dashes"),
    ("prewetted", lambda c: c["sizes"]["smoke"]["grid"].append({"wall": "paper", "s_sf": [0]}), "s_sf must be > 0"),
    ("prewetted", lambda c: c["sizes"]["smoke"].update(alpha=[95]), r"alpha must lie in \[0, 90\]"),
    ("prewetted", lambda c: c["sizes"]["smoke"].update(mu=[0]), "viscosity mu must be > 0"),
    ("rough", lambda c: c["walls"]["zeta0.5"]["scene"].update(roughness=2), "roughness is no option of pfsph scene"),
    ("rough", lambda c: c["walls"]["zeta0.5"]["scene"].update(box=[4, 4]), "scene option 'box' is set by the size"),
    ("rough", lambda c: c["walls"]["zeta0.5"]["vars"].update(data="x.data"), "deck variable 'data' is set by the"),
    ("rough", lambda c: c["sizes"]["smoke"]["grid"].append({"wall": "zeta0.5", "theta0": [40]}),
     "no calibrated s_sf for theta0 = 40"),
    ("rough", lambda c: c["sizes"]["smoke"].update(grid=[]), "grid must list entries"),
])
def test_bad_grid_is_an_error(campaign, change, message):
    with pytest.raises(ParameterError, match=message):
        wf.wall_grid(_bad(campaign, change), campaign, "smoke")


def test_unknown_size_and_sources_are_errors(tmp_path):
    with pytest.raises(ParameterError, match="unknown campaign size 'huge' for rough: choose one of smoke, laptop"):
        wf.wall_grid(CONFIG, "rough", "huge")
    config = copy.deepcopy(CONFIG)
    config["regime"]["sizes"]["smoke"] = {"sources": [{"surface": "dry"}]}
    with pytest.raises(ParameterError, match="regime/smoke source 1: needs a table"):
        wf.regime_sources(config, "smoke")
    with pytest.raises(Exception, match="does not exist"):
        ct.regime_rows([{"table": "results/none.csv"}], root=tmp_path)
    assert ct.regime_rows([{"table": "results/none.csv", "optional": True}], root=tmp_path) == []
    for name in ("prewetted", "rough", "regime"):
        cli = subprocess.run([sys.executable, "-m", "pfsph.cli", "campaign", name, "huge", "-n"],
                             capture_output=True, text=True, cwd=ROOT, check=False)
        assert cli.returncode == 2 and cli.stderr.startswith(f"error: unknown campaign size 'huge' for {name}"), \
            cli.stderr


def test_estimate_covers_the_new_campaigns():
    for size, campaign in [("laptop", "prewetted"), ("laptop", "rough")]:
        est = wf.wall_estimate(CONFIG, campaign, size)
        assert est["runs"] == count_runs(campaign, size)[0]
        # about 45 min on 2 cores (rough: 48 min, with its second amplitude)
        assert 0 < est["core_hours"] <= 1.6  # literal: a budget in core hours, not the EOS's kT
    paper = wf.wall_estimate(CONFIG, "prewetted", "paper")
    # the film is fluid: a 0.4 h film on the 128 x 64 h wall is 128,451 particles, 4 drops of R = 5.85 h
    assert wf.film_particles(0.4, (128, 64)) == 128451 and paper["core_hours"] > 1000
    cli = subprocess.run([sys.executable, "-m", "pfsph.cli", "campaign", "estimate", "--size", "paper"],
                         capture_output=True, text=True, cwd=ROOT, check=False)
    assert cli.returncode == 0, cli.stderr
    for name in ("critical", "sliding", "prewetted", "rough"):
        assert re.search(rf"paper {name} +\d+ runs x +\d+ steps at most: +[0-9.]+ core-hours", cli.stdout), cli.stdout
    total = float(re.search(r"paper in all: ([0-9.]+) core-hours", cli.stdout).group(1))
    assert total == pytest.approx(wf.estimate(CONFIG, "paper")["core_hours"] + paper["core_hours"]
                                  + wf.wall_estimate(CONFIG, "rough", "paper")["core_hours"], rel=1e-3)


# ----------------------------------------------------------------------------- analysis, synthetic


def _shedding_drop(path, n_frames=12, shift=0.3, shed=True, film=None):
    """A cap (80 deg) moving +x by ``shift`` per frame; with ``shed`` it leaves a one-layer film (one particle
    per a x a) behind its start, as wide as its base, and loses as many particles from its top."""
    cap = synthetic.spherical_cap(80.0, 30.0, seed=3, box_xy=16.0)
    pos, types = cap["positions"], cap["types"]
    top = pos[types == 2, 2].max()
    a = spacing()
    cx, cy = cap["center"]
    r = cap["base_radius"]
    drop = pos[types == 1]
    order = np.argsort(-drop[:, 2])  # highest first: what the drop gives up
    wall = pos[types == 2]
    frames, shed_counts = [], []
    for k in range(n_frames):
        xs = np.arange(cx - r - k * shift, cx - r, a)
        ys = np.arange(cy - r, cy + r, a)
        trail = np.array([[x, y, top + 0.25] for x in xs for y in ys]).reshape(-1, 3) if shed else np.zeros((0, 3))
        keep = np.sort(order[len(trail):])
        moved = drop[keep].copy()
        moved[:, 0] += k * shift
        fluid = [moved, trail] + ([film] if film is not None else [])
        # the same number of fluid atoms in every frame: what the drop lost is the trail
        p = np.vstack([wall, *fluid])
        t = np.concatenate([np.full(len(wall), 2), np.ones(len(p) - len(wall), int)])
        frames.append((100 * k, synthetic.dump_table(p, t)))
        shed_counts.append(len(trail))
    dumpio.write_dump(path, frames, cap["box"])
    return len(drop), shed_counts, 2 * r


def test_deposit_of_a_drop_that_sheds_a_film(tmp_path):
    times = np.arange(12) * 10.0
    n_drop, shed, width = _shedding_drop(tmp_path / "shed.dump")
    run = sliding.SlidingDrop(dumpio.open_dump(tmp_path / "shed.dump"), alpha=90, mu=0.1, times=times,
                              window=30.0).run()
    s = run.results.summary
    expected = shed[-1] / n_drop
    assert 0.05 < expected < 0.3
    assert s["deposit_fraction"] == pytest.approx(expected, abs=0.01)
    assert s["travel"] == pytest.approx(11 * 0.3, abs=0.1)
    # one particle per a x a over the swept area is a mass-equivalent thickness 1 / (n a^2) = a (0.294 h),
    # spread over the footprint's particle-centre width, a little less than the base's
    assert s["deposit_thickness"] == pytest.approx(1 / (NUMBER_DENSITY * spacing() ** 2) * width / s["footprint_last"]
                                                   ["width"], rel=0.15)
    _shedding_drop(tmp_path / "bare.dump", shed=False)
    bare = sliding.SlidingDrop(dumpio.open_dump(tmp_path / "bare.dump"), alpha=90, mu=0.1, times=times,
                               window=30.0).run()
    assert abs(bare.results.summary["deposit_fraction"]) < 0.01  # the rim the film cut takes cancels


def test_prewetted_run_leaves_the_film_out_of_the_drop(tmp_path):
    times = np.arange(12) * 10.0
    cap = synthetic.spherical_cap(80.0, 30.0, seed=3, box_xy=16.0)
    top = cap["positions"][cap["types"] == 2, 2].max()
    a = spacing()
    g = np.arange(0.0, 16.0, a)
    film = np.array([[x, y, top + 0.25] for x in g for y in g])
    film = film[np.hypot(film[:, 0] - cap["center"][0], film[:, 1] - cap["center"][1]) > cap["base_radius"] + 6]
    n_drop, _, _ = _shedding_drop(tmp_path / "wet.dump", shed=False, film=film)
    u = dumpio.open_dump(tmp_path / "wet.dump")
    run = sliding.SlidingDrop(u, alpha=90, mu=0.1, times=times, window=30.0, film_particles=len(film)).run()
    s = run.results.summary
    assert s["film_particles"] == len(film) and s["n_fluid"] == n_drop + len(film)
    assert s["volume"] == pytest.approx(n_drop / NUMBER_DENSITY)  # the drop's, not the film's
    assert s["trail_fraction_start"] == pytest.approx(len(film) / (n_drop + len(film)), abs=0.01)
    assert abs(s["deposit_fraction"]) < 0.01  # relative to the film present at the start: none deposited
    dry = sliding.SlidingDrop(u, alpha=90, mu=0.1, times=times, window=30.0).run().results.summary
    assert dry["bo"] > s["bo"]  # counting the film as drop inflates V and Bo
    for bad in (-1, n_drop + len(film), 2.5, "many", True):
        with pytest.raises(ParameterError, match="film_particles must be a whole number"):
            sliding.SlidingDrop(u, alpha=90, mu=0.1, film_particles=bad)


def test_a_drop_spread_into_a_film_is_an_outcome_not_an_error(tmp_path):
    """A run whose fluid is a one-layer film in every frame (the paper set's dry drop at s_sf 0.05 after its
    landing, measured) gives the outcome 'spread into a film' with V and Bo and no velocity, and the regime
    map files it so; a drop that keeps its shape is an ordinary 'drop'."""
    film = synthetic.film_on_wall(8.0, 8.0)
    frames = []
    for k in range(6):
        p = film["positions"].copy()
        p[film["types"] == 1, 0] += 0.05 * k  # the film creeps: still no column above film_height
        frames.append((100 * k, synthetic.dump_table(p, film["types"])))
    dumpio.write_dump(tmp_path / "film.dump", frames, film["box"])
    run = sliding.SlidingDrop(dumpio.open_dump(tmp_path / "film.dump"), alpha=90, mu=0.1,
                              times=np.arange(6) * 10.0).run()
    s = run.results.summary
    assert s["outcome"] == sliding.SPREAD and s["plateau"]["reason"] == sliding.SPREAD
    assert s["frames_without_drop"] == 6 and s["spread_from_time"] == 0.0
    assert s["v"] is None and s["re"] is None and s["deposit_fraction"] is None
    assert s["volume"] == pytest.approx(film["n_film"] / NUMBER_DENSITY) and s["bo"] > 0
    assert s["film_fraction_last"] == 1.0
    row = {"plateau_reason": s["plateau"]["reason"]}
    assert ct.classify(row) == sliding.SPREAD == ct.SPREAD and sliding.SPREAD in ct.REGIMES
    assert math.isnan(ct.re_max(row)[0]) and ct.re_max(row)[1] == sliding.SPREAD
    # a drop that moved and then spread: no drop at the end, so not a trailing film but a film
    gone = _row(plateau_reason="peak too short", deposit_fraction=1.0, drop_particles_end=0, frames_without_drop=50)
    assert ct.classify(gone) == sliding.SPREAD and ct.classify(_row(deposit_fraction=1.0)) == "trailing film"
    wet = _row(name="wet", prewet=0.3, v=0.05)
    (pair,) = ct.velocity_ratios([wet, dict(gone, name="dry")], lambda r: ct.surface_of(r) == "dry")
    assert pair["kind"] == "reference spread into a film" and math.isnan(pair["ratio"])
    _shedding_drop(tmp_path / "drop.dump", shed=False)
    drop = sliding.SlidingDrop(dumpio.open_dump(tmp_path / "drop.dump"), alpha=90, mu=0.1,
                               times=np.arange(12) * 10.0, window=30.0).run().results.summary
    assert drop["outcome"] == "drop" and drop["frames_without_drop"] == 0 and drop["spread_from_time"] is None


def test_surface_map_of_a_rough_wall(tmp_path):
    wall = scene.rough_wall(12.0, 8.0, 0.5, 0.5, seed=2, lz=10.0)
    pts = wall.positions
    surface = SurfaceMap(pts, wall.lengths)
    assert surface.top == pytest.approx(wall.height_map.max())
    nx, ny = wall.height_map.shape
    ax, ay = 12.0 / nx, 8.0 / ny
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    x, y = (i.ravel() + 0.5) * ax, (j.ravel() + 0.5) * ay
    level = surface(x, y)
    # never below the column under the point, never above the highest column within two cells
    assert np.all(level >= wall.height_map.ravel() - 1e-9)
    assert np.all(level <= np.max([np.roll(np.roll(wall.height_map, di, 0), dj, 1)
                                   for di in (-2, -1, 0, 1, 2) for dj in (-2, -1, 0, 1, 2)], axis=0).ravel() + 1e-9)
    np.testing.assert_allclose(surface(x + 12.0, y - 8.0), level)  # periodic
    wall.write(tmp_path / "rough.data")
    np.testing.assert_allclose(SurfaceMap.from_data(tmp_path / "rough.data")(x, y), level)
    scene.droplet(radius=1.0).write(tmp_path / "drop.data")
    with pytest.raises(Exception, match="holds no wall particles"):
        SurfaceMap.from_data(tmp_path / "drop.data")


def test_flat_wall_through_its_surface_map_measures_as_through_its_top(tmp_path):
    """The rough-wall path of the analysis (heights above the wall under each particle, no wall atoms in the
    dump) gives on a flat wall what the flat path gives."""
    times = np.arange(12) * 10.0
    _shedding_drop(tmp_path / "flat.dump")
    u = dumpio.open_dump(tmp_path / "flat.dump")
    flat = sliding.SlidingDrop(u, alpha=90, mu=0.1, times=times, window=30.0).run()
    wall = u.select_atoms("type 2").positions.copy()
    mapped = sliding.SlidingDrop(u, wall=None, alpha=90, mu=0.1, times=times, window=30.0,
                                 surface=SurfaceMap(wall, u.dimensions[:3])).run()
    for key in ("front", "rear", "n_drop", "n_contact", "trail_fraction", "film_fraction"):
        np.testing.assert_allclose(mapped.results[key], flat.results[key], err_msg=key)
    assert mapped.results.summary["surface"].startswith("local")
    with pytest.raises(ParameterError, match="needs wall particles"):
        sliding.SlidingDrop(u, wall=None, alpha=90, mu=0.1)


# ----------------------------------------------------------------------------- numbers across runs


def _row(**kw):
    base = {"name": "x", "plateau_reason": "plateau", "re": "50", "v": "0.05", "plateau_v_max": "0.06",
            "density": f"{NUMBER_DENSITY:g}", "volume": "32.9", "mu": "0.1", "deposit_fraction": "0.001", "prewet": "0",
            "theta0": "80", "s_sf": f"{S_SF_FOR_PAPER_THETA[80.0]:g}", "R": "2", "alpha": "90", "params": "calibrated"}
    base.update({k: str(v) for k, v in kw.items()})
    return base


def test_re_max_and_regime_of_a_run():
    assert ct.re_max(_row()) == (50.0, "plateau")
    value, kind = ct.re_max(_row(plateau_reason="still accelerating", re=""))
    assert kind == "lower bound" and value == pytest.approx(NUMBER_DENSITY * 0.06 * 32.9 ** (1 / 3) / 0.1)
    assert ct.re_max(_row(plateau_reason="never moves", re="")) [1] == "not moving"
    assert ct.classify(_row()) == "no trailing film"
    assert ct.classify(_row(deposit_fraction=0.05)) == "trailing film"
    assert ct.classify(_row(deposit_fraction=0.05), threshold=0.1) == "no trailing film"
    assert ct.classify(_row(plateau_reason="never moves")) == "not moving"
    # a table without deposit_fraction: on a dry wall the trail fraction's rise
    old = _row(deposit_fraction="", trail_fraction_start=0.01, trail_fraction_last=0.05)
    assert ct.deposit_of(old) == (pytest.approx(0.04), "trail_fraction") and ct.classify(old) == "trailing film"
    assert ct.deposit_of(_row(deposit_fraction="", prewet=0.4, trail_fraction_start=0.4,
                              trail_fraction_last=0.5))[1] == ""
    with pytest.raises(ParameterError, match="film threshold"):
        ct.classify(_row(), threshold=0)


def test_velocity_ratios_gamma_and_boundaries():
    rows = [_row(name="dry", v=0.02), _row(name="wet", prewet=0.4, v=0.05),
            _row(name="wet-fast", prewet=0.4, plateau_reason="still accelerating", plateau_v_max=0.08, alpha=60),
            _row(name="dry60", alpha=60, v=0.01)]
    ratios = {r["name"]: r for r in ct.velocity_ratios(rows, lambda r: ct.surface_of(r) == "dry")}
    assert ratios["wet"]["ratio"] == pytest.approx(2.5) and ratios["wet"]["kind"] == "plateau"
    assert ratios["wet-fast"]["ratio"] == pytest.approx(8.0) and ratios["wet-fast"]["kind"] == "largest"
    line = [_row(name=f"g{k}", bo_sin_alpha=b, ca=0.05 * b - 0.01) for k, b in enumerate((0.3, 0.5, 0.7))]
    (fit,) = ct.gamma_fits(line, keys=("s_sf",))
    assert fit["gamma"] == pytest.approx(0.05) and fit["delta_theta"] == pytest.approx(0.01) and fit["n"] == 3
    (short,) = ct.gamma_fits(line[:2], keys=("s_sf",))
    assert "gamma" not in short and "at least 3 drops" in short["reason"]
    # the paper's cut, R > 4.31 h: stuck small drops that would pull the line down are left out
    big = [_row(name=f"b{k}", R=5, bo_sin_alpha=b, ca=0.05 * b - 0.01) for k, b in enumerate((0.3, 0.5, 0.7))]
    stuck = [_row(name=f"s{k}", R=2, bo_sin_alpha=b, ca=0.001) for k, b in enumerate((0.6, 0.65))]
    (cut,) = ct.gamma_fits(big + stuck, keys=("s_sf",), min_radius=4.31)
    assert cut["n"] == 3 and cut["gamma"] == pytest.approx(0.05)
    (uncut,) = ct.gamma_fits(big + stuck, keys=("s_sf",))
    assert uncut["n"] == 5 and uncut["gamma"] < 0.05 * 0.8
    table = [{"params": "calibrated", "surface": "dry", "s_sf": f"{S_SF_FOR_PAPER_THETA[80.0]:g}", "re_max": re_,
              "regime": reg, "name": n}
             for n, re_, reg in (("a", 10, "no trailing film"), ("b", 40, "trailing film"), ("c", 90, "trailing film"))]
    (b,) = ct.regime_boundaries(table)
    assert b["boundary"] == pytest.approx(20.0) and (b["re_low"], b["re_high"]) == (10, 90)
    table[2]["re_max"] = 5
    assert ct.regime_boundaries(table)[0]["boundary"] == "mixed"


def test_paper_regime_statements_are_checked_on_dry_runs():
    rows = [{"name": "a", "surface": "dry", "theta0": "110", "mu": "0.01", "regime": "no trailing film"},
            {"name": "b", "surface": "dry", "theta0": "80", "mu": "0.1", "regime": "trailing film"},
            {"name": "c", "surface": "prewetted", "theta0": "110", "mu": "0.1", "regime": "trailing film"}]
    checks = {c["statement"]: c for c in ct.paper_regime_checks(rows)}
    assert checks["no trailing films at 110 deg for every viscosity"]["verdict"] == "agrees"
    mu01 = checks["at 60-80 deg the drops of mu = 0.1 are free of trailing films"]
    assert mu01["disagree"] == ["b"] and mu01["verdict"] == "1 of 1 disagree"
    assert checks["below 80 deg with mu <= 0.03 all drops leave trailing films"]["verdict"] == "no run"


# ----------------------------------------------------------------------------- smoke campaigns


@pytest.fixture(scope="module")
def rough_smoke(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("rough-smoke")
    res = snakemake(workdir, "rough")
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    return workdir


def check_rows(table, runs):
    assert set(table) == {r.name for r in runs}
    for row in table.values():
        for cost in ("particles", "steps", "wall_s", "cores", "core_hours"):
            assert float(row[cost]) > 0, (row["name"], cost)
        assert row["deposit_fraction"] != "" and row["volume"] != ""


@pytest.mark.slow
def test_rough_smoke_campaign_runs(rough_smoke):
    runs = wf.wall_grid(CONFIG, "rough", "smoke")
    table = read_table(rough_smoke / "results" / "rough" / "sliding_rough_smoke.csv")
    check_rows(table, runs)
    for run in runs:
        row = table[run.name]
        assert row["wall"] == run.wall and row["hurst"] == ("" if run.hurst is None else wf.fmt(run.hurst))
        assert row["surface"].startswith("local" if run.hurst else "flat")
        assert float(row["film_particles"]) == 0
    assert (rough_smoke / "results" / "rough" / "figures" / "velocity_smoke.png").stat().st_size > 0
    summary = json.loads((rough_smoke / "results" / "rough" / "summary_smoke.json").read_text())
    assert [r["reference"] for r in summary["velocity_ratios"]] == ["rough/smooth/T0_R1.5_ssf0.035_a90_mu0.1"]
    again = snakemake(rough_smoke, "rough")
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr


@pytest.mark.slow
def test_killed_rough_campaign_resumes_without_repeating_runs(tmp_path, rough_smoke):
    """SIGKILL to the whole campaign (one core: one run at a time) once Snakemake has recorded a finished run;
    started again, it runs the others and not that one, and the table is the uninterrupted campaign's."""

    def finished():
        return [p for p in tmp_path.glob("runs/rough/smoke/*/*/run.json") if recorded(tmp_path, p.relative_to(tmp_path))]

    with open(tmp_path / "first.out", "w") as out:
        proc = snakemake(tmp_path, "rough", "--cores", "1", stdout=out, start_new_session=True)
        deadline = time.time() + 300
        while proc.poll() is None and time.time() < deadline and not finished():
            time.sleep(0.1)
        assert proc.poll() is None, "the campaign ended before it could be killed mid-way"
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    (done,) = finished()
    before = (done.stat().st_mtime_ns, metadata(tmp_path, done.relative_to(tmp_path)))
    subprocess.run([sys.executable, "-m", "snakemake", "--snakefile", str(SNAKEFILE), "--directory", str(tmp_path),
                    "--unlock", "--config", "size=smoke"], capture_output=True, check=True)
    logs_before = set((tmp_path / ".snakemake" / "log").glob("*.log"))
    res = snakemake(tmp_path, "rough", "--cores", "1")
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    (resumed_log,) = set((tmp_path / ".snakemake" / "log").glob("*.log")) - logs_before
    ran = jobs_in_log(resumed_log.read_text())
    assert str(done.relative_to(tmp_path)) not in ran and any(o.endswith("run.json") for o in ran)
    assert (done.stat().st_mtime_ns, metadata(tmp_path, done.relative_to(tmp_path))) == before
    a = read_table(rough_smoke / "results" / "rough" / "sliding_rough_smoke.csv")
    b = read_table(tmp_path / "results" / "rough" / "sliding_rough_smoke.csv")
    assert set(a) == set(b)
    for name in a:  # the same numbers, the cost aside (a run resumed from a restart: to 5 %)
        tol = 0.05 if b[name].get("resumed_from_step") else 1e-9
        for key in ("deposit_fraction", "drop_particles_start", "volume", "plateau_v_max"):
            assert math.isclose(float(a[name][key]), float(b[name][key]), rel_tol=tol, abs_tol=tol), (name, key)


@pytest.mark.skipif(not RUNNABLE_FILM, reason="pfsph.scene.prewet places its film at uniformly random x, y, "
                                              "which LAMMPS refuses at step 0 (summed density beyond the EOS "
                                              "singularity): the prewetted runs need its lattice placement")
@pytest.mark.slow
def test_prewetted_and_regime_smoke_campaigns_run(tmp_path):
    res = snakemake(tmp_path, "prewetted", "regime")  # regime also needs the inclined sliding table
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    runs = wf.wall_grid(CONFIG, "prewetted", "smoke")
    table = read_table(tmp_path / "results" / "prewetted" / "sliding_prewetted_smoke.csv")
    check_rows(table, runs)
    for run in runs:
        row = table[run.name]
        assert float(row["film_particles"]) > 0 if run.prewet else float(row["film_particles"]) == 0
        assert float(row["sigma"]) == pytest.approx(run.model.sigma)  # Ca and Bo with the set's own sigma
        assert float(row["volume"]) == pytest.approx((float(row["n_fluid"]) - float(row["film_particles"]))
                                                     / NUMBER_DENSITY, rel=1e-6)
    for name in ("ca_bo_smoke.png", "gamma_mu_smoke.png"):
        assert (tmp_path / "results" / "prewetted" / "figures" / name).stat().st_size > 0
    regime = read_table(tmp_path / "results" / "regime" / "regime_smoke.csv")
    assert set(regime) == set(table) | {r.name for r in wf.grid(CONFIG, "smoke", "sliding")}
    assert all(r["regime"] in ct.REGIMES for r in regime.values())
    assert (tmp_path / "results" / "regime" / "figures" / "regime_smoke.png").stat().st_size > 0
    summary = json.loads((tmp_path / "results" / "regime" / "regime_smoke.json").read_text())
    assert [c["statement"] for c in summary["paper"]] == [s[0] for s in ct.PAPER_REGIME_STATEMENTS]
