"""Critical drops (section 4.1): onset detection, the files of inputs/critical_drop.lmp, and one smoke run.

* :func:`detect_onset` finds the step where a noisy synthetic front starts moving, reports None (not a
  number) for a front that never moves, and ignores a single noise spike (which ``confirm=1`` does take:
  the negative control);
* the track and onsets readers keep the last segment of files a resumed run appended to, and say what
  is wrong with missing or unfinished runs;
* a smoke-size run of the deck (R = 2 h, 10 x 10 h wall, 10 deg per block, g raised to 0.0008 so that
  both contact lines move before 90 deg) reaches both onsets, its ONSET lines agree with the track, the
  onset dumps start at the onsets, ``pfsph analyze critical`` gives finite theta_max > theta_min and the
  Bo' of eq. 27; resumed from a restart of its tilt stage it finds the same onsets (at this tilt rate
  the receding line sets on first; the opt-in PFSPH_SLOW_CRITICAL=1 test checks that at the paper's
  rate the advancing one does);
* bad -var values and a restart without its state file end with a LAMMPS ERROR line.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess

import numpy as np
import pytest

from conftest import VENV_BIN

from pfsph import scene
from pfsph.params import NUMBER_DENSITY, PAPER
from pfsph.analysis import critical
from pfsph.analysis.critical import detect_onset, keep_last_segment, read_onsets, read_track
from pfsph.errors import LogError, MissingFileError, ParameterError
from pfsph.run import LammpsRunError, run_deck
from pfsph.decks import find_deck

BLOCK = 150


def _steps(n, start=3000):
    return start + BLOCK * np.arange(1, n + 1)


# ----------------------------------------------------------------------------- detect_onset, synthetic

def test_onset_of_a_noisy_front_is_the_step_it_starts_moving():
    rng = np.random.default_rng(11)
    steps = _steps(90)
    k0 = 37
    disp = rng.normal(0.0, 0.03, steps.size)                         # noise, 8 x below the threshold
    disp[k0:] += 0.3 * np.arange(1, steps.size - k0 + 1)             # moving 0.3 h per block from block k0
    onset = detect_onset(steps, disp, threshold=0.25, confirm=2)
    assert onset is not None
    assert onset.step == steps[k0] and onset.index == k0
    assert onset.confirmed == steps[k0 + 1]
    assert onset.displacement == pytest.approx(disp[k0])


def test_a_front_that_never_moves_has_no_onset():
    rng = np.random.default_rng(12)
    steps = _steps(90)
    disp = rng.normal(0.0, 0.05, steps.size)
    assert detect_onset(steps, disp, 0.25) is None
    # blocks without contact-band particles (NaN) are never over the threshold
    assert detect_onset(steps, np.full(steps.size, np.nan), 0.25, confirm=1) is None


def test_a_single_noise_spike_is_no_onset():
    rng = np.random.default_rng(13)
    steps = _steps(60)
    disp = rng.normal(0.0, 0.02, steps.size)
    disp[20] = 1.0
    assert detect_onset(steps, disp, 0.25, confirm=2) is None
    spiked = detect_onset(steps, disp, 0.25, confirm=1)              # the negative control
    assert spiked is not None and spiked.index == 20
    disp[45:] += 0.5                                                 # then a real onset
    assert detect_onset(steps, disp, 0.25, confirm=2).index == 45


@pytest.mark.parametrize("kwargs, match", [
    ({"threshold": 0.0}, "threshold"),
    ({"threshold": float("nan")}, "threshold"),
    ({"confirm": 0}, "confirm"),
    ({"confirm": 1.5}, "confirm"),
])
def test_detect_onset_rejects_bad_settings(kwargs, match):
    args = {"threshold": 0.25, "confirm": 2, **kwargs}
    with pytest.raises(ParameterError, match=match):
        detect_onset(_steps(5), np.zeros(5), **args)


def test_detect_onset_rejects_unequal_or_unordered_input():
    with pytest.raises(ParameterError, match="equal"):
        detect_onset(_steps(5), np.zeros(4), 0.25)
    with pytest.raises(ParameterError, match="increase"):
        detect_onset(_steps(5)[::-1], np.zeros(5), 0.25)


# ----------------------------------------------------------------------------- files, synthetic

def test_keep_last_segment():
    assert keep_last_segment([1, 2, 3, 4, 2, 3, 5]) == [0, 4, 5, 6]
    assert keep_last_segment([1, 2, 3]) == [0, 1, 2]
    assert keep_last_segment([]) == []


def _row(step, alpha, front, rear, stage, nband=100):
    return f"{step} {alpha} {front} {rear} 5.0 1.0 {nband} {stage}\n"


def test_read_track_keeps_the_resumed_segment(tmp_path):
    path = tmp_path / "run.track"
    text = "# Time-averaged data for fix blk\n# TimeStep v_alpha ...\n"
    text += _row(150, 0, 6.0, 4.0, 0) + _row(300, 0, 6.0, 4.0, 1) + _row(450, 1, 6.1, 4.0, 2)
    text += _row(600, 2, 9.9, 9.9, 2) + _row(750, 3, 9.9, 9.9, 2)          # the killed run, after its restart
    text += "# Time-averaged data for fix blk\n" + _row(600, 2, 6.2, 4.1, 2, nband=0)  # the resumed run
    path.write_text(text)
    track = read_track(path)
    assert track.step.tolist() == [150, 300, 450, 600]
    assert track.stage.tolist() == [0, 1, 2, 2]
    assert np.isnan(track.front[-1]) and np.isnan(track.rear[-1])        # nband = 0: no contact line
    ref = track.reference()
    assert ref["front0"] == 6.0 and ref["blocks"] == 1


def test_read_track_errors(tmp_path):
    with pytest.raises(MissingFileError, match="does not exist"):
        read_track(tmp_path / "none.track")
    (tmp_path / "bad.track").write_text("150 0 6.0 4.0\n")
    with pytest.raises(LogError, match="expected 8 numbers"):
        read_track(tmp_path / "bad.track")
    (tmp_path / "empty.track").write_text("# header only\n")
    with pytest.raises(LogError, match="no rows"):
        read_track(tmp_path / "empty.track")
    (tmp_path / "hold.track").write_text(_row(150, 0, 6.0, 4.0, 0))
    with pytest.raises(LogError, match="no reference blocks"):
        read_track(tmp_path / "hold.track").reference()


#: the model's numbers in a SETUP line of critical_drop.lmp's onsets file
SETUP = f"rho0 {NUMBER_DENSITY:g} sigma 0.25 g {PAPER.g_critical:g}"


def test_read_onsets_drops_what_a_resume_superseded(tmp_path):
    path = tmp_path / "run.onsets"
    path.write_text(
        "# critical_drop.lmp: onsets of run\n"
        f"SETUP step 0 N 1289 R_eq 1.99 {SETUP} onset 0.25 confirm 2\n"
        "ONSET advancing step 9000 alpha 5 front 8.5 disp 0.3 confirmed 9150\n"
        "ONSET receding step 9600 alpha 9 rear 4.1 disp 0.3 confirmed 9750\n"
        "WARNING step 4000: z_cm still moved 0.01 > 0.002 h after 12 chunks; tilting anyway\n"
        "WARNING step 9700: a warning of the killed run after its restart\n"
        "END step 9900 alpha 11 advancing 5 receding 9\n"
        "RESUME step 9600 from run.9600.restart\n"
        f"SETUP step 9600 N 1289 R_eq 1.99 {SETUP} onset 0.25 confirm 2\n")
    got = read_onsets(path)
    assert got["advancing"] == {"step": 9000, "alpha": 5.0, "position": 8.5, "displacement": 0.3,
                                "confirmed": 9150}
    assert got["receding"] is None and got["end"] is None                # confirmed after the restart
    assert got["resumed"] == [9600] and got["setup"]["N"] == 1289
    assert [step for step, _ in got["warnings"]] == [4000]
    with pytest.raises(MissingFileError):
        read_onsets(tmp_path / "none.onsets")
    (tmp_path / "other.log").write_text("LAMMPS (22 Jul 2025)\nTotal wall time: 0:00:01\n")
    with pytest.raises(LogError, match="no SETUP/ONSET/END"):
        read_onsets(tmp_path / "other.log")


def test_critical_drop_needs_a_tilt_stage(tmp_path):
    (tmp_path / "run.track").write_text(_row(150, 0, 6.0, 4.0, 0) + _row(300, 0, 6.0, 4.0, 1)
                                        + _row(450, 0, 6.0, 4.0, 1))
    (tmp_path / "run.onsets").write_text(f"SETUP step 0 N 1289 {SETUP} onset 0.25\n")
    with pytest.raises(LogError, match="no tilt blocks"):
        critical.critical_drop(tmp_path / "run")
    with pytest.raises(MissingFileError, match="track file"):
        critical.critical_drop(tmp_path / "missing")


# ----------------------------------------------------------------------------- the deck, smoke size

#: the smoke protocol: short stages, 10 deg per block, g such that Bo' reaches 2 at 90 deg
SMOKE = {"g": 0.0008, "eq": 200, "ramp": 1000, "settle": 600, "hold": 300, "maxchunks": 6, "refblocks": 2,
         "dalpha": 10, "hold_max": 3, "onset_steps": 150, "every": 600, "restart_every": 900, "prefix": "smoke"}


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    work = tmp_path_factory.mktemp("critical")
    drop = scene.droplet(radius=2.0)
    scene.place_droplet(scene.flat_wall(10.0, 10.0, lz=8.0), drop, gap=0.2).write(work / "drop.data")
    run = run_deck(find_deck("critical_drop.lmp"), work, variables={"data": "drop.data", **SMOKE},
                   timeout=300)
    return work, run


@pytest.mark.slow
def test_smoke_run_reaches_both_onsets(smoke):
    work, run = smoke
    deck = read_onsets(work / "smoke.onsets")
    assert deck["advancing"] is not None and deck["receding"] is not None, run.output[-3000:]
    result = critical.critical_drop(work / "smoke")
    disagree = [w for w in result.warnings if not w.startswith("deck, step")]
    assert disagree == []                                            # track, ONSET lines and dumps agree
    for kind in ("advancing", "receding"):
        line = getattr(result, kind)
        assert line["step"] == deck[kind]["step"] and line["alpha"] == deck[kind]["alpha"]
        assert 0 < line["alpha"] <= 90 and line["alpha"] % SMOKE["dalpha"] == 0
        assert line["displacement"] > result.threshold
        assert line["angles"]["steps"][0] == line["step"]            # the dump starts at the onset
    assert result.noise["front_std"] < result.threshold / 3 and result.noise["rear_std"] < result.threshold / 3
    crit = result.critical
    later = max(("advancing", "receding"), key=lambda k: getattr(result, k)["alpha"])
    assert crit["alpha"] == getattr(result, later)["alpha"]
    radius = (3 * result.n_fluid / (4 * math.pi * NUMBER_DENSITY)) ** (1 / 3)
    assert result.radius == pytest.approx(radius) and result.n_fluid == 1289
    assert crit["bo_prime"] == pytest.approx(NUMBER_DENSITY * 0.0008 * (2 * radius) ** 2 / 0.25
                                             * math.sin(math.radians(crit["alpha"])))
    assert crit["ratio_eq28"] == pytest.approx(0.01 * crit["bo_prime"] ** 2 - 0.155 * crit["bo_prime"] + 0.97)


@pytest.mark.slow
def test_cli_gives_finite_theta_max_above_theta_min(smoke, tmp_path):
    work, _ = smoke
    out = tmp_path / "critical.json"
    proc = subprocess.run([str(VENV_BIN / "pfsph"), "analyze", "critical", str(work / "smoke"), "--json",
                           str(out)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(out.read_text())
    crit = summary["critical"]
    tmax, tmin = crit["theta_max"]["mean"], crit["theta_min"]["mean"]
    assert math.isfinite(tmax) and math.isfinite(tmin) and tmax > tmin > 0
    assert math.isfinite(crit["bo_prime"]) and crit["bo_prime"] > 0
    assert crit["ratio"] == pytest.approx(tmin / tmax)
    # a prefix without files is a clear error, exit status 2
    proc = subprocess.run([str(VENV_BIN / "pfsph"), "analyze", "critical", str(tmp_path / "nothing")],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "error: track file" in proc.stderr


def _tilt_restart(work, before_step):
    """The latest restart of the tilt stage before ``before_step`` (with its state file)."""
    best = None
    for state in work.glob("smoke.*.state"):
        step = int(state.name.split(".")[1])
        if "variable stage string tilt" in state.read_text() and step < before_step:
            best = max(best or 0, step)
    return best


@pytest.mark.slow
def test_resumed_run_finds_the_same_onsets(smoke, tmp_path):
    work, _ = smoke
    whole = read_onsets(work / "smoke.onsets")
    first = min(whole["advancing"]["step"], whole["receding"]["step"])
    step = _tilt_restart(work, first)
    assert step is not None, "no restart of the tilt stage before the first onset: lower restart_every"
    copy = tmp_path / "resumed"
    shutil.copytree(work, copy)
    for dump in copy.glob("smoke.onset_*.dump"):
        dump.unlink()
    run_deck(find_deck("critical_drop.lmp"), copy, timeout=300, log_name="log.resumed",
             variables={"data": "drop.data", **SMOKE, "restart": f"smoke.{step}.restart"})
    resumed = read_onsets(copy / "smoke.onsets")
    assert resumed["resumed"] == [step]
    for kind in ("advancing", "receding"):
        assert (resumed[kind]["step"], resumed[kind]["alpha"]) == (whole[kind]["step"], whole[kind]["alpha"])
    a, b = read_track(work / "smoke.track"), read_track(copy / "smoke.track")
    assert b.step.tolist() == a.step.tolist()
    np.testing.assert_allclose(b.front, a.front, atol=0.05)
    assert critical.critical_drop(copy / "smoke").critical is not None


@pytest.mark.slow
@pytest.mark.skipif(not os.environ.get("PFSPH_SLOW_CRITICAL"), reason="PFSPH_SLOW_CRITICAL not set (90 s run)")
def test_at_the_paper_tilt_rate_the_advancing_line_sets_on_first(tmp_path):
    """1 deg per 150 steps, held until stationary: the front moves first (R = 2 h, g = 0.0005: 30 and 34 deg).

    Opt-in: at the smoke test's 10 deg per block the receding line crosses the threshold first (the
    footprint still contracts as the normal part of gravity falls), so the order needs the paper's rate.
    """
    drop = scene.droplet(radius=2.0)
    scene.place_droplet(scene.flat_wall(12.0, 12.0, lz=10.0), drop, gap=0.5).write(tmp_path / "drop.data")
    run_deck(find_deck("critical_drop.lmp"), tmp_path, timeout=900,
             variables={"data": "drop.data", "g": 0.0005, "refblocks": 10, "hold_max": 20, "prefix": "paper"})
    result = critical.critical_drop(tmp_path / "paper")
    assert result.advancing is not None and result.receding is not None
    assert result.advancing["step"] <= result.receding["step"]
    assert result.critical["line"] == "receding"


# ----------------------------------------------------------------------------- bad input

@pytest.mark.parametrize("bad, message", [
    ({"dalpha": -1}, "ERROR: dalpha = -1 deg"),
    ({"alpha_max": 95}, "ERROR: alpha_max = 95 deg"),
    ({"alpha_max": 0}, "ERROR: alpha_max = 0 deg"),
    ({"dalpha": 20, "alpha_max": 10}, "is below one inclination step"),
    ({"sample": 7}, "sample must be a positive divisor of block"),
    ({"onset": -0.1}, "both must be positive lengths"),
    ({"g": 0}, "gravity must be positive"),
    ({"refblocks": 1}, "refblocks = 1 (>= 2)"),
    ({"data": "missing.data"}, "Cannot open file missing.data"),
])
def test_bad_deck_settings_stop_with_an_error(tmp_path, bad, message):
    with pytest.raises(LammpsRunError, match="failed") as info:
        run_deck(find_deck("critical_drop.lmp"), tmp_path, variables={"data": "missing.data", **bad}, timeout=60)
    assert message in str(info.value)


def test_a_missing_restart_file_is_an_error(tmp_path):
    # inputs/start_or_resume.lmp, shared with sliding_drop.lmp and film_stability.lmp
    with pytest.raises(LammpsRunError, match="restart = nothere.restart: no such restart file"):
        run_deck(find_deck("critical_drop.lmp"), tmp_path, variables={"restart": "nothere.restart"}, timeout=60)


@pytest.mark.slow
def test_restart_without_its_state_file_is_an_error(smoke, tmp_path):
    work, _ = smoke
    state = sorted(work.glob("smoke.*.state"), key=lambda p: int(p.name.split(".")[1]))[0]
    step = state.name.split(".")[1]
    shutil.copy(work / f"smoke.{step}.restart", tmp_path)
    with pytest.raises(LammpsRunError, match="state file smoke.*.state is missing"):
        run_deck(find_deck("critical_drop.lmp"), tmp_path, timeout=60,
                 variables={**SMOKE, "restart": f"smoke.{step}.restart"})
