"""Sliding drops (paper section 4.2): plateau detection, footprint shape, trailing film, and a real run.

* synthetic front trajectories: a front that accelerates and then slides at a known velocity
  through wetting noise gives that velocity within its stated uncertainty; one still
  accelerating at the end, and one that never moves, give "no plateau" with the reason;
* synthetic footprints: a circle is round, a 3:1 ellipse elongated, a drop with a pointed
  rear cornered;
* a synthetic drop with a trail of known mass fraction gives that fraction;
* dumps and logs of a run killed and resumed join by step;
* a REAL smoke-size run of ``inputs/sliding_drop.lmp`` (R = 1.5 h on a 16 x 8 h periodic wall,
  mu = 1, g = 0.003, 26 times the paper's 0.0001139 so that a drop this small slides far enough
  in a few thousand steps): landed once, then resumed from the landing's restart file at 30, 60
  and 90 deg; each drop accelerates, reaches a plateau and runs downhill (+x), Ca rises with
  Bo sin(alpha); the 90 deg run, killed mid-way and resumed from its last restart, gives the
  same velocity within noise;
* bad input: alpha outside [0, 90] stops the deck and the analysis with a clear error.
"""

from __future__ import annotations

import json
import re
import subprocess

import numpy as np
import pytest

from conftest import VENV_BIN

from pfsph import dumpio, scene
from pfsph.analysis import sliding, synthetic
from pfsph.analysis.kinematics import velocity_plateau
from pfsph.errors import ParameterError
from pfsph.lammps_log import step_times
from pfsph.params import NUMBER_DENSITY, spacing
from pfsph.run import LammpsRunError, run_deck
from pfsph.decks import find_deck

DECK = find_deck("sliding_drop.lmp")


# ----------------------------------------------------------------------------- plateau, synthetic

def _front(t, v, t_acc, noise, seed, rho=0.5):
    """Front that accelerates uniformly to v over t_acc, then slides at v; white + correlated noise, h."""
    x = np.where(t < t_acc, 0.5 * v / t_acc * t**2, v * (t - t_acc / 2))
    rng = np.random.default_rng(seed)
    red = np.zeros(t.size)
    for i in range(1, t.size):  # AR(1): the wetting noise at a front is correlated over frames
        red[i] = rho * red[i - 1] + rng.normal(0, noise * np.sqrt(1 - rho**2))
    return x + rng.normal(0, noise, t.size) + red


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_plateau_recovers_the_velocity_within_its_uncertainty(seed):
    t = np.arange(0.0, 1000.0, 5.0)
    v = 0.02
    p = velocity_plateau(t, _front(t, v, 200.0, 0.05, seed), window=100.0)
    assert p.found and p.reason == "plateau"
    assert abs(p.velocity - v) <= 3 * p.velocity_err
    assert p.velocity_err < 0.02 * v
    assert 150.0 <= p.t_start <= 300.0 and p.t_end == t[-1]  # after the acceleration, to the end
    assert p.v_max >= p.velocity


def test_still_accelerating_reports_no_plateau():
    t = np.arange(0.0, 1000.0, 5.0)
    for seed in range(5):
        x = 0.5 * 2e-5 * t**2 + np.random.default_rng(seed).normal(0, 0.05, t.size)
        p = velocity_plateau(t, x, window=100.0)
        assert not p.found and p.reason == "still accelerating", p.detail
        assert np.isnan(p.velocity) and np.isnan(p.velocity_err)
    # the same trajectory with the end at constant velocity has a plateau
    assert velocity_plateau(t, _front(t, 0.02, 500.0, 0.05, 0), window=100.0).found


def test_a_front_at_rest_never_moves():
    t = np.arange(0.0, 1000.0, 5.0)
    p = velocity_plateau(t, 3.0 + np.random.default_rng(4).normal(0, 0.1, t.size), window=100.0)
    assert not p.found and p.reason == "never moves"
    assert "min_travel" in p.detail


def test_plateau_input_errors():
    t = np.arange(10.0)
    with pytest.raises(ParameterError, match="fraction"):
        velocity_plateau(t, t, 3.0, fraction=1.5)
    with pytest.raises(ParameterError, match="increase"):
        velocity_plateau(t[::-1], t, 3.0)
    for window in (100.0, 1.5):  # longer than the trajectory; shorter than 3 frames
        with pytest.raises(ParameterError, match="fewer than 3 frames"):
            velocity_plateau(t, t, window)


# ----------------------------------------------------------------------------- footprint, synthetic

def _filled(inside, half, seed=0):
    """Jittered square lattice at the particle spacing, cut to a shape: contact-line particles, h."""
    a = spacing()
    g = np.arange(-half, half + a, a)
    xy = np.array(np.meshgrid(g, g)).reshape(2, -1).T
    xy += np.random.default_rng(seed).normal(0, 0.1 * a, xy.shape)
    return xy[inside(xy[:, 0], xy[:, 1])]


def test_footprint_shapes():
    circle = sliding.footprint(_filled(lambda x, y: x**2 + y**2 <= 2.0**2, 3))
    ellipse = sliding.footprint(_filled(lambda x, y: (x / 3.0) ** 2 + (y / 1.0) ** 2 <= 1, 4))
    # round front (radius 1.5) and a straight-sided rear corner 2.5 h long: a Podgorski drop
    tear = sliding.footprint(_filled(lambda x, y: np.where(x >= 0, x**2 + y**2 <= 1.5**2,
                                                           np.abs(y) <= 1.5 * (1 + x / 2.5)), 4))
    assert circle["aspect"] == pytest.approx(1.0, abs=0.08)
    assert 0.8 < circle["rear_ratio"] < 1.0  # sqrt(3)/2 for a true circle; particle rows flatten the hull's ends
    assert ellipse["aspect"] == pytest.approx(3.0, rel=0.1)
    assert tear["rear_ratio"] < 0.6 and tear["front_ratio"] > 0.8
    shapes = [sliding.classify_footprint(f["aspect"], f["rear_ratio"]) for f in (circle, ellipse, tear)]
    assert shapes == ["round", "elongated", "cornered"]
    assert sliding.classify_footprint(float("nan"), 0.9) is None
    assert np.isnan(sliding.footprint(np.zeros((2, 2)))["aspect"])


# ----------------------------------------------------------------------------- trail fraction, synthetic

def _drop_with_trail(path, trail=True, n_frames=12, shift=0.3):
    """A cap (theta = 80 deg) with a one-layer film trail joined to its rear, moved +x frame by frame."""
    cap = synthetic.spherical_cap(80.0, 30.0, seed=3, box_xy=16.0)
    pos, types = cap["positions"], cap["types"]
    top = pos[types == 2, 2].max()
    a = spacing()
    cx, cy = cap["center"]
    if trail:
        gx = np.arange(cx - cap["base_radius"] - 6.0, cx - cap["base_radius"] + 0.1, a)
        gy = np.arange(cy - 1.0, cy + 1.0, a)
        film = np.array([[x, y, top + 0.25] for x in gx for y in gy])
        pos = np.vstack([pos, film])
        types = np.concatenate([types, np.full(len(film), 1)])
    n_fluid = int(np.sum(types == 1))
    n_trail = n_fluid - int(np.sum(cap["types"] == 1))
    frames = []
    for k in range(n_frames):
        p = pos.copy()
        p[types == 1, 0] = np.mod(p[types == 1, 0] + k * shift, cap["box"][0, 1])
        frames.append((100 * k, synthetic.dump_table(p, types)))
    dumpio.write_dump(path, frames, cap["box"])
    return n_trail / n_fluid


def test_trail_fraction_of_a_synthetic_drop(tmp_path):
    times = np.arange(12) * 10.0
    known = _drop_with_trail(tmp_path / "trail.dump")
    run = sliding.SlidingDrop(dumpio.open_dump(tmp_path / "trail.dump"), alpha=90, mu=0.1, times=times,
                              window=30.0).run()
    assert 0.1 < known < 0.3
    np.testing.assert_allclose(run.results.trail_fraction, known, atol=0.01)
    np.testing.assert_allclose(run.results.film_fraction, run.results.trail_fraction)  # all on the wall
    bare = _drop_with_trail(tmp_path / "bare.dump", trail=False)
    assert bare == 0
    run = sliding.SlidingDrop(dumpio.open_dump(tmp_path / "bare.dump"), alpha=90, mu=0.1, times=times,
                              window=30.0).run()
    assert np.all(run.results.trail_fraction < 0.01)  # the rim the film cut takes from the drop itself
    steps = np.diff(run.results.front)  # moved 0.3 h per frame; the film cut's take of the rim varies
    assert np.mean(steps) == pytest.approx(0.3, abs=0.02) and np.all(np.abs(steps - 0.3) < 0.15)
    assert run.results.summary["shape_last"] == "round"


def test_sliding_input_errors(tmp_path):
    _drop_with_trail(tmp_path / "d.dump", trail=False)
    u = dumpio.open_dump(tmp_path / "d.dump")
    for alpha in (-1.0, 90.5, "steep"):
        with pytest.raises(ParameterError, match="alpha must"):
            sliding.SlidingDrop(u, alpha=alpha, mu=0.1)
    with pytest.raises(ParameterError, match="mu must be a positive"):
        sliding.SlidingDrop(u, alpha=45, mu=0.0)
    with pytest.raises(ParameterError, match="3 times given for 12"):
        sliding.SlidingDrop(u, alpha=45, mu=0.1, times=[0, 1, 2]).run()
    with pytest.raises(ParameterError, match="alpha must"):
        sliding.analyze_run(tmp_path / "d.dump", alpha=91, mu=0.1)
    out = subprocess.run([str(VENV_BIN / "pfsph"), "analyze", "sliding", str(tmp_path / "d.dump"), "--alpha",
                          "120", "--mu", "0.1"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2 and "error: inclination alpha must lie in [0, 90]" in out.stderr


# ----------------------------------------------------------------------------- joining a resumed run

def test_join_dumps_and_logs_of_a_resumed_run(tmp_path):
    box = np.array([[0, 4.0], [0, 4.0], [0, 4.0]])
    table = lambda s: synthetic.dump_table(np.full((3, 3), s / 1000.0), [1, 1, 2])  # noqa: E731
    dumpio.write_dump(tmp_path / "a.dump", [(s, table(s)) for s in range(0, 700, 100)], box)
    text = (tmp_path / "a.dump").read_text()
    (tmp_path / "a.dump").write_text(text[: len(text) - 30])  # killed while writing step 600
    dumpio.write_dump(tmp_path / "b.dump", [(s, table(s) + 1) for s in range(400, 1000, 100)], box)
    text = (tmp_path / "b.dump").read_text()
    (tmp_path / "b.dump").write_text(text[: len(text) - 10])  # and the resumed run too, writing step 900
    report = sliding.join_dumps([tmp_path / "b.dump", tmp_path / "a.dump"], tmp_path / "j.dump")
    assert report["frames"] == 9 and report["dropped"] == 1
    assert [src["frames"] for src in report["sources"]] == [4, 5]  # a.dump up to the restart at 400
    u = dumpio.open_dump(tmp_path / "j.dump")
    steps = [ts.data["step"] for ts in u.trajectory]
    assert steps == list(range(0, 900, 100))
    u.trajectory[5]  # step 500 comes from the resumed dump
    assert u.atoms.positions[0, 0] == pytest.approx(1.5)
    log_a = "Step Time\n0 0.0\n100 4.0\n200 8.5\n300 13.0\n40"
    log_b = "Step Time\n200 8.5\n300 13.0\n400 17.0\n"
    for name, body in (("log.a", log_a), ("log.b", log_b)):
        (tmp_path / name).write_text(f"LAMMPS (22 Jul 2025)\n{body}Loop time of 1 on 1 procs for 1 steps\n")
    np.testing.assert_allclose(step_times([tmp_path / "log.a", tmp_path / "log.b"], [0, 150, 400]),
                               [0.0, 6.25, 17.0])


# ----------------------------------------------------------------------------- a real run

SMOKE = {"mu": 1.0, "g": 0.003, "gland": 1, "eq": 200, "land": 1000, "settle": 800, "every": 100,
         "restart_every": 2000}
SLIDE = {"hold": 500, "tilt": 500, "steps": 4000}
ANGLES = (30, 60, 90)


@pytest.fixture(scope="module")
def smoke_runs(tmp_path_factory):
    """Land one drop, then slide it at three inclinations from the landing's restart file (stages 1-3 have no
    tangential gravity, so the landing does not depend on alpha)."""
    work = tmp_path_factory.mktemp("sliding")
    wall = scene.flat_wall(16.0, 8.0, lz=10.0)
    scene.place_droplet(wall, scene.droplet(radius=1.5), gap=0.5).write(work / "smoke.data")
    common = {"data": "smoke.data", **SMOKE}
    run_deck(DECK, work, {**common, "hold": 0, "tilt": 0, "steps": 0, "prefix": "land"}, log_name="log.land",
             timeout=300)
    runs = {}
    for alpha in ANGLES:
        run_deck(DECK, work, {**common, **SLIDE, "alpha": alpha, "prefix": f"a{alpha}",
                              "restart": "land.2000.restart"}, log_name=f"log.a{alpha}", timeout=300)
        runs[alpha] = sliding.analyze_run(work / f"a{alpha}.from2500.dump", work / f"log.a{alpha}", alpha=alpha,
                                          mu=SMOKE["mu"], g=SMOKE["g"])
    return work, runs


@pytest.mark.slow
def test_smoke_drop_accelerates_reaches_a_plateau_and_runs_downhill(smoke_runs):
    _, runs = smoke_runs
    run = runs[90]
    r, s = run.results, run.results.summary
    assert s["plateau"]["found"], s["plateau"]["detail"]
    assert s["v"] > 0 and abs(s["v"] - s["v_com"]) < 3 * np.hypot(s["v_err"], s["v_com_err"]) + 0.03 * s["v"]
    assert r.front[-1] - r.front[0] > 3.0 and r.com[-1, 0] - r.com[0, 0] > 3.0  # downhill is +x
    assert abs(r.com[-1, 1] - r.com[0, 1]) < 0.5  # and not sideways
    early = np.nanmean(r.velocity_com[:5])  # the tilt stage: gravity still ramping up
    assert early < 0.3 * s["v"]
    assert s["plateau"]["t_start"] > run.times[0]
    assert s["shape"] in sliding.SHAPES and s["trail_fraction"] < 0.05
    assert s["re"] == pytest.approx(NUMBER_DENSITY * s["v"] * s["volume"] ** (1 / 3) / SMOKE["mu"])
    assert s["v_mm_s"] > 0 and s["time_source"] == "log"


@pytest.mark.slow
def test_smoke_ca_rises_with_bo_sin_alpha(smoke_runs):
    _, runs = smoke_runs
    rows = [runs[a].results.summary for a in ANGLES]
    assert all(row["plateau"]["found"] for row in rows), [row["plateau"]["detail"] for row in rows]
    bo_sin = [row["bo_sin_alpha"] for row in rows]
    ca = [row["ca"] for row in rows]
    assert bo_sin == sorted(bo_sin) and ca == sorted(ca)
    assert all(c2 - c1 > 3 * np.hypot(e1, e2) for c1, c2, e1, e2 in
               zip(ca, ca[1:], [row["ca_err"] for row in rows], [row["ca_err"] for row in rows[1:]]))


@pytest.mark.slow
def test_smoke_run_killed_and_resumed_keeps_its_velocity(smoke_runs, tmp_path):
    """A run killed between restarts resumes from its last one: the joined dumps and logs give the velocity
    of the uninterrupted run within noise (serial runs here continue all but bit for bit, v equal to 1e-9;
    the test allows the noise of two paths that part, as they may under MPI or another build)."""
    work, runs = smoke_runs
    whole = runs[90].results.summary
    dump = (work / "a90.from2500.dump").read_text()
    cut = dump.index("ITEM: TIMESTEP\n4700\n")
    (tmp_path / "killed.dump").write_text(dump[:cut + 5000])  # killed writing step 4700, after restart 4000
    log = (work / "log.a90").read_text().splitlines(keepends=True)
    at = next(i for i, line in enumerate(log) if line.split()[:1] == ["4700"])
    (tmp_path / "log.killed").write_text("".join(log[:at]) + log[at][:20])
    resumed = {"data": "smoke.data", **SMOKE, **SLIDE, "alpha": 90, "prefix": "a90",
               "restart": str(work / "a90.4000.restart")}
    run_deck(DECK, tmp_path, resumed, log_name="log.resumed", timeout=300)
    assert (tmp_path / "a90.from4000.dump").is_file()
    run = sliding.analyze_run([tmp_path / "killed.dump", tmp_path / "a90.from4000.dump"],
                              [tmp_path / "log.killed", tmp_path / "log.resumed"], alpha=90, mu=SMOKE["mu"],
                              g=SMOKE["g"])
    s = run.results.summary
    # the killed dump serves the frames before the restart (15: steps 2500-3900), the resumed one 4000-7000;
    # the killed run's cut frame (4700) is not read
    assert [src["frames"] for src in s["joined"]["sources"]] == [15, 31] and run.n_frames == runs[90].n_frames
    np.testing.assert_allclose(run.times, runs[90].times, rtol=0, atol=0.5)  # the same dt history, to 0.5 of 300
    assert s["plateau"]["found"]
    assert abs(s["v"] - whole["v"]) < 3 * np.hypot(s["v_err"], whole["v_err"]) + 0.02 * whole["v"]


@pytest.mark.slow
def test_cli_gives_the_api_numbers(smoke_runs, tmp_path):
    work, runs = smoke_runs
    out = tmp_path / "s.json"
    subprocess.run([str(VENV_BIN / "pfsph"), "analyze", "sliding", str(work / "a60.from2500.dump"), "--log",
                    str(work / "log.a60"), "--alpha", "60", "--mu", "1", "--g", str(SMOKE["g"]), "--quiet",
                    "--json", str(out), "--csv", str(tmp_path / "s.csv")], check=True, capture_output=True,
                   text=True, timeout=120)
    cli = json.loads(out.read_text())
    api = runs[60].results.summary
    for key in ("v", "v_err", "ca", "bo_sin_alpha", "re", "shape", "trail_fraction"):
        assert cli[key] == pytest.approx(api[key]) if isinstance(api[key], float) else cli[key] == api[key]
    assert (tmp_path / "s.csv").read_text().splitlines()[0].startswith("frame,time,com_x")


@pytest.mark.parametrize("variables, message", [
    ({"alpha": 95}, "ERROR: alpha = 95 deg: the inclination must lie in [0, 90]"),
    ({"alpha": -10}, "ERROR: alpha = -10 deg"),
    ({"restart": "no_such.restart"}, "ERROR: restart = no_such.restart: no such restart file"),
])
def test_deck_refuses_bad_input(tmp_path, variables, message):
    with pytest.raises(LammpsRunError, match=re.escape(message)):
        run_deck(DECK, tmp_path, variables, timeout=60)
