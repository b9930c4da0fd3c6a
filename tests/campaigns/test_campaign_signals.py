"""A campaign ends cleanly on SIGTERM, at any moment, and the next start unlocks by itself.

Slurm's ``scancel`` sends SIGTERM to every process of the job: the ``pfsph campaign`` front door,
Snakemake, the job scripts and LAMMPS.  Snakemake 9's own SIGTERM handler takes the scheduler's lock,
which the main thread holds while it finishes a job and selects the next: a signal in that moment
hung the campaign (``pfsph.workflow.make_sigterm_safe``).

* ``test_the_sigterm_handler_*``: the handler, against a scheduler whose lock is held, deterministically;
* ``test_sigterm_*_trials``: the smoke campaign, killed through its process group with SIGTERM at moments
  drawn from a seeded generator, each within 0.5 s of a job finishing; every trial must end, front door
  and children, within :data:`DEADLINE_S` seconds, with no SIGKILL in its place (a trial that needs one
  fails).  ``PFSPH_SIGTERM_TRIALS`` sets the number of trials (3 in ``make test``; ``make stress``: 20);
* ``test_a_sigkilled_campaign_unlocks_itself``: a SIGKILL leaves Snakemake's locks, the next
  ``pfsph campaign`` removes them and finishes the campaign.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from pfsph import workflow as wf

ROOT = Path(__file__).resolve().parents[2]
PFSPH = Path(sys.executable).parent / "pfsph"
#: seconds within which a SIGTERMed campaign, the front door and every child, must have ended
DEADLINE_S = 20.0
#: the seed of the kill moments
SEED = 20
TRIALS = int(os.environ.get("PFSPH_SIGTERM_TRIALS", "3"))


# ----------------------------------------------------------------------------- the handler alone

class _Scheduler:
    """What JobScheduler.exit_gracefully touches: the lock, the semaphore the main loop waits on, the flag."""

    def __init__(self):
        self._lock = threading.Lock()
        self._open_jobs = threading.Semaphore(0)
        self._user_kill = None


def test_the_sigterm_handler_returns_while_the_scheduler_holds_its_lock():
    from snakemake.scheduling.job_scheduler import JobScheduler

    assert wf.make_sigterm_safe() and wf.make_sigterm_safe()  # idempotent
    scheduler = _Scheduler()
    with scheduler._lock:  # the main thread finishing a job when the signal comes
        t0 = time.perf_counter()
        JobScheduler.exit_gracefully(scheduler, signal.SIGTERM, None)
        assert time.perf_counter() - t0 < 0.5  # returned: the main thread goes on and lets go of the lock
        assert scheduler._user_kill is None
    assert scheduler._open_jobs.acquire(timeout=5)  # then the stop is recorded and the main loop woken
    assert scheduler._user_kill == "graceful"


@pytest.mark.slow
def test_the_unpatched_handler_deadlocks_so_the_patch_is_needed():
    """Snakemake's own handler, in a fresh interpreter, against a held lock: it never returns."""
    code = ("import threading, signal\n"
            "from snakemake.scheduling.job_scheduler import JobScheduler\n"
            "class S:\n"
            "    _lock = threading.Lock(); _open_jobs = threading.Semaphore(0); _user_kill = None\n"
            "s = S()\n"
            "s._lock.acquire()\n"
            "JobScheduler.exit_gracefully(s, signal.SIGTERM, None)\n"
            "print('returned')\n")
    with pytest.raises(subprocess.TimeoutExpired):
        subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=5)


# ----------------------------------------------------------------------------- the campaign

def _start(workdir: Path, log) -> subprocess.Popen:
    """``pfsph campaign inclined smoke`` in ``workdir``, in a process group of its own (as a batch job is)."""
    return subprocess.Popen([str(PFSPH), "campaign", "inclined", "smoke", "--directory", str(workdir)],
                            stdout=log, stderr=subprocess.STDOUT, start_new_session=True)


def _records(workdir: Path) -> int:
    meta = workdir / ".snakemake" / "metadata"
    return len(list(meta.iterdir())) if meta.is_dir() else 0


def _survivors(workdir: Path) -> list:
    out = subprocess.run(["pgrep", "-af", str(workdir)], capture_output=True, text=True).stdout
    return [line for line in out.splitlines() if "pgrep" not in line]


def _kill_after_a_job(workdir: Path, proc, rng) -> dict:
    """Wait for the k-th finished job (k drawn in 1..4), wait a delay drawn in [0, 0.5] s (half of them
    under 0.05 s), then SIGTERM the process group; the seconds until every process has ended."""
    k = rng.randint(1, 4)
    delay = rng.uniform(0.0, 0.05) if rng.random() < 0.5 else rng.uniform(0.05, 0.5)
    deadline = time.time() + 180
    while _records(workdir) < k and proc.poll() is None and time.time() < deadline:
        time.sleep(0.005)
    assert proc.poll() is None, "the campaign ended before it could be killed"
    time.sleep(delay)
    t0 = time.perf_counter()
    os.killpg(proc.pid, signal.SIGTERM)
    trial = {"job": k, "delay_s": round(delay, 3)}
    try:
        proc.wait(timeout=DEADLINE_S)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)  # to clean up; the trial has failed
        proc.wait(timeout=30)
        trial["failed"] = f"still running {DEADLINE_S} s after SIGTERM"
        return trial
    while _survivors(workdir) and time.perf_counter() - t0 < DEADLINE_S:
        time.sleep(0.05)
    trial["ended_s"] = round(time.perf_counter() - t0, 2)
    if _survivors(workdir):
        trial["failed"] = f"children still run {DEADLINE_S} s after SIGTERM: {_survivors(workdir)}"
    return trial


@pytest.mark.slow
def test_sigterm_at_a_job_s_end_stops_the_campaign_cleanly_in_every_trial(tmp_path):
    rng = random.Random(SEED)
    trials = []
    for n in range(TRIALS):
        workdir = tmp_path / f"trial{n}"
        workdir.mkdir()
        with open(workdir / "front-door.log", "w") as log:
            trials.append(_kill_after_a_job(workdir, _start(workdir, log), rng))
        locks = list((workdir / ".snakemake" / "locks").glob("*.lock"))
        if locks and "failed" not in trials[-1]:
            trials[-1]["failed"] = f"a SIGTERMed Snakemake left its locks: {locks}"
    failed = [t for t in trials if "failed" in t]
    print("\nSIGTERM trials:", trials)
    assert not failed, f"{len(failed)} of {TRIALS} trials did not end cleanly: {failed}"

    # the last trial's campaign goes on from where it stopped, to the end
    workdir = tmp_path / f"trial{TRIALS - 1}"
    res = subprocess.run([str(PFSPH), "campaign", "inclined", "smoke", "--directory", str(workdir)],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    config = wf.load_config(ROOT / "config" / "config.yaml")
    for campaign in wf.CAMPAIGNS:
        assert (workdir / config["results"] / "inclined" / f"{campaign}_smoke.csv").is_file()


@pytest.mark.slow
def test_a_sigkilled_campaign_unlocks_itself(tmp_path):
    with open(tmp_path / "front-door.log", "w") as log:
        proc = _start(tmp_path, log)
        deadline = time.time() + 180
        while _records(tmp_path) < 2 and proc.poll() is None and time.time() < deadline:
            time.sleep(0.01)
        assert proc.poll() is None
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    time.sleep(0.5)
    assert list((tmp_path / ".snakemake" / "locks").glob("*.lock")), "SIGKILL leaves Snakemake's locks"
    assert wf.stale_locks(tmp_path)
    res = subprocess.run([str(PFSPH), "campaign", "inclined", "smoke", "--directory", str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    assert "removing the locks a killed campaign left" in res.stdout


@pytest.mark.slow
def test_a_second_front_door_on_the_same_folder_is_refused(tmp_path):
    with open(tmp_path / "front-door.log", "w") as log:
        proc = _start(tmp_path, log)
        try:
            deadline = time.time() + 60
            while not wf.running_snakemakes(tmp_path) and time.time() < deadline:
                time.sleep(0.01)
            res = subprocess.run([str(PFSPH), "campaign", "inclined", "smoke", "--directory", str(tmp_path)],
                                 capture_output=True, text=True, timeout=60)
            assert res.returncode == 2 and "another pfsph campaign runs in" in res.stderr, res.stderr
        finally:
            os.killpg(proc.pid, signal.SIGTERM)
            proc.wait(timeout=DEADLINE_S)
