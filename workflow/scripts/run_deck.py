#!/usr/bin/env python3
"""Run one LAMMPS deck of a campaign in its run folder, resuming from its last restart file.

    python workflow/scripts/run_deck.py --deck inputs/sliding_drop.lmp --workdir RUN_DIR --json RUN_DIR/run.json \
        --data scene.data --var s_sf 0.06 --var alpha 30 ... [--ranks 2] [--restart-glob 'restart.*'] \
        [--meta R=2 --meta theta0=60 ...]

What it adds to ``lmp -in DECK -var ...`` (which stays the way to run one experiment by hand):

* **Include files.** LAMMPS runs in the run folder; ``-var inputs`` names the deck's own folder, where its
  include files lie (``inputs/pfsph_model.lmp``, ``inputs/start_or_resume.lmp``).
* **Resume.** If the run folder holds restart files from an attempt that was killed (``--restart-glob``,
  written by the deck every ``restart_every`` steps), the newest readable one is passed as
  ``-var restart FILE`` and LAMMPS goes on from there; a killed run loses at most one interval.
* **Progress.** LAMMPS's screen output goes to this script's stdout line by line (the rule's log),
  with a ``progress:`` line each time another tenth of ``--total-steps`` is done, and to the run's
  LAMMPS log (``log.lammps``; ``log.from<step>.lammps`` for an attempt resumed at ``<step>``), flushed
  line by line so that a killed run keeps every thermo line it printed.
* **Cost.** ``--json`` is written last, atomically, and only after LAMMPS finished: particles, steps,
  wall time, cores and the physical parameters (``--meta``).  Its presence means the run is complete.
  ``wall_s`` and ``steps_run`` add up every attempt of the run (a killed attempt: from its start to the
  last line of its log), the last one alone is ``wall_s_last_attempt``.
* **Signals.** SIGTERM/SIGINT stop LAMMPS too (it would otherwise run on as an orphan), exit status 143/130.
* **Reruns.** Each attempt records its setup (:func:`setup_id`: a hash of the deck and its include files,
  the params and data files and the -var values).  A run folder whose last attempt ran another setup (the
  workflow reruns a job after its deck or parameters changed) is not resumed from that setup's restart
  files: everything its attempts left is moved into ``stale.<k>/`` (kept, not deleted) and the run starts
  from scratch.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from pfsph.plugin import lammps_environment
from pfsph.lammps_log import THERMO_STEP, scan_log_text, total_wall_seconds
from pfsph.run import lmp_command


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--deck", required=True, type=Path, help="the LAMMPS input deck")
    p.add_argument("--workdir", required=True, type=Path, help="run folder (LAMMPS runs in it)")
    p.add_argument("--json", required=True, type=Path, help="run record to write when LAMMPS has finished")
    p.add_argument("--data", type=Path, help="scene data file, passed as -var data (absolute)")
    p.add_argument("--params", type=Path, help="model include file, passed as -var params (absolute)")
    p.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                   help="a -var NAME VALUE of the deck (repeatable)")
    p.add_argument("--meta", action="append", default=[], metavar="KEY=VALUE",
                   help="a field of the run record (the run's physical parameters)")
    p.add_argument("--ranks", type=int, default=1, help="MPI ranks (default 1)")
    p.add_argument("--restart-glob", default=None,
                   help="restart files the deck writes in the run folder; the newest one resumes the run")
    p.add_argument("--total-steps", type=int, default=None, help="steps in all, for the progress lines")
    p.add_argument("--log-name", default="log.lammps", help="LAMMPS log file in the run folder")
    return p.parse_args(argv)


def restarts(workdir: Path, pattern: str | None) -> list:
    """The non-empty restart files of ``pattern`` in ``workdir``, newest (highest step) first."""
    if not pattern:
        return []
    files = [p for p in workdir.glob(pattern) if p.is_file() and p.stat().st_size > 0]

    def step(path):
        numbers = re.findall(r"\d+", path.name)
        return (int(numbers[-1]) if numbers else -1, path.stat().st_mtime)

    return sorted(files, key=step, reverse=True)


def read_attempts(workdir: Path) -> list:
    """The entries of ``workdir/attempts.jsonl``, one per attempt (unreadable lines skipped)."""
    path = workdir / "attempts.jsonl"
    if not path.is_file():
        return []
    out = []
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            entry = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(entry, dict):
            out.append(entry)
    return out


#: the deck's include files of inputs/ (pfsph_model.lmp, start_or_resume.lmp): ``include ${inputs}/NAME``
INCLUDE_RE = re.compile(r"^\s*include\s+\$\{inputs\}/(\S+)", re.M)


def setup_id(deck: Path, variables: dict) -> str:
    """What an attempt ran: a hash of the deck, the -var values and the files that ``params`` and ``data``
    name, and the include files the deck takes from the folder ``inputs`` names.  Attempts with the same id
    can resume each other's restart files."""
    text = Path(deck).read_bytes()
    h = hashlib.sha256(text)
    for name in sorted(variables):
        value = str(variables[name])
        h.update(f"\0{name}={value}".encode())
        if name in ("params", "data") and Path(value).is_file():
            h.update(Path(value).read_bytes())
    if "inputs" in variables:
        for include in INCLUDE_RE.findall(text.decode(errors="replace")):
            path = Path(str(variables["inputs"])) / include
            if path.is_file():
                h.update(f"\0{include}\0".encode() + path.read_bytes())
    return h.hexdigest()[:16]


def retire_stale(workdir: Path, setup: str, keep=()) -> Path | None:
    """If the last attempt recorded in ``workdir`` ran another setup, move every file of the folder (but
    ``keep`` and earlier ``stale.*``) into a new ``stale.<k>/`` and return it; else None.  Attempts recorded
    without a setup (before setups were recorded) count as this one."""
    attempts = read_attempts(workdir)
    if not attempts or attempts[-1].get("setup") in (None, setup):
        return None
    k = 1
    while (workdir / f"stale.{k}").exists():
        k += 1
    dest = workdir / f"stale.{k}"
    dest.mkdir()
    for p in sorted(workdir.iterdir()):
        if p.name in keep or p.name.startswith("stale."):
            continue
        os.replace(p, dest / p.name)
    return dest


def run_lammps(args, deck, workdir, variables, restart, attempt):
    """One LAMMPS process; returns (exit status, first and last thermo step, ERROR lines, wall s, log)."""
    variables = dict(variables)
    log_name = args.log_name
    if restart is not None:
        variables["restart"] = restart.name  # LAMMPS runs in the run folder
        step = re.findall(r"\d+", restart.name)
        log_name = f"log.from{step[-1]}.lammps" if step else f"log.{attempt}.lammps"
    with open(workdir / "attempts.jsonl", "a", encoding="utf-8") as fh:
        fh.write(json.dumps({"attempt": attempt, "start": time.time(), "host": os.uname().nodename,
                             "restart": restart.name if restart else None, "log": log_name,
                             "setup": args.setup}) + "\n")
    # the log is written here, line by line as LAMMPS prints it, not by LAMMPS: LAMMPS buffers its log
    # file, and a run killed by SIGKILL would lose the thermo lines of its last minutes (the analyses
    # need the times of every dumped step)
    cmd = lmp_command(args.ranks) + ["-in", str(deck), "-log", "none", "-nocite"]
    for name, value in variables.items():
        cmd += ["-var", name, str(value)]
    stdbuf = shutil.which("stdbuf")
    if stdbuf:  # line-buffered LAMMPS screen output: progress reaches the log as it happens
        cmd = [stdbuf, "-oL", "-eL"] + cmd
    print(f"run_deck: attempt {attempt} in {workdir}" + (f", resuming from {restart.name}" if restart else ""))
    print("run_deck: " + " ".join(cmd), flush=True)

    t0 = time.perf_counter()
    env = lammps_environment()
    if args.ranks > 1:  # the ranks of one run share its node (its Slurm job: cpus-per-task = ranks)
        env.setdefault("HYDRA_LAUNCHER", "fork")
    proc = subprocess.Popen(cmd, cwd=workdir, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, bufsize=1)

    def stop(signum, _frame):
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
        print(f"run_deck: stopped by signal {signum} (restart files kept for the next attempt)", flush=True)
        sys.exit(128 + signum)

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    first = last = None
    tenth = 0
    errors = []
    log = open(workdir / log_name, "w", encoding="utf-8")
    for line in proc.stdout:
        sys.stdout.write(line)
        log.write(line)
        log.flush()
        if line.startswith("ERROR"):
            errors.append(line.strip())
        m = THERMO_STEP.match(line)
        if m:
            step = int(m.group(1))
            first = step if first is None else first
            last = step if last is None else max(last, step)
            if args.total_steps and step * 10 // args.total_steps > tenth:
                tenth = step * 10 // args.total_steps
                print(f"progress: step {step} of {args.total_steps} ({100 * step // args.total_steps}%), "
                      f"{time.perf_counter() - t0:.0f} s", flush=True)
    proc.wait()
    log.close()
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    return proc.returncode, first, last, errors, time.perf_counter() - t0, log_name


def earlier_attempts(workdir: Path, attempt: int) -> list:
    """The cost of the attempts before ``attempt`` (killed, or resumed from): per attempt its ``wall_s``, from
    its start (attempts.jsonl) to the last line of its log (flushed line by line, so that is about when it
    stopped), and ``steps_run``, between its first and last thermo steps; None where its log is gone."""
    out = []
    for entry in read_attempts(workdir):
        if entry.get("attempt", attempt) >= attempt:
            continue
        # its log: kept as killed.<attempt>.<log> where a later attempt started from scratch (same name)
        log = next((p for p in (workdir / f"killed.{entry.get('attempt')}.{entry.get('log')}",
                                workdir / str(entry.get("log")), workdir / f"failed.{entry.get('log')}")
                    if p.is_file()), None)
        cost = {"attempt": entry.get("attempt"), "log": entry.get("log"), "wall_s": None, "steps_run": None}
        if log is not None:
            if isinstance(entry.get("start"), (int, float)):
                cost["wall_s"] = round(max(0.0, log.stat().st_mtime - entry["start"]), 3)
            scan = scan_log_text(log.read_text(errors="replace"))
            cost["steps_run"] = scan.last_step - scan.first_step if scan.last_step is not None else 0
        out.append(cost)
    return out


def count_atoms(data: Path):
    """Particles of a scene: the JSON beside the data file (fluid/wall), else the data file's header."""
    meta = data.with_suffix(".json")
    if meta.is_file():
        counts = json.loads(meta.read_text()).get("counts", {})
        if "total" in counts:
            return counts
    with open(data, encoding="utf-8") as fh:
        for _, line in zip(range(20), fh):
            m = re.match(r"\s*(\d+)\s+atoms", line)
            if m:
                return {"total": int(m.group(1))}
    return {}


def _value(text):
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return text


def main(argv=None):
    args = parse_args(argv)
    workdir = args.workdir.resolve()
    workdir.mkdir(parents=True, exist_ok=True)
    deck = args.deck.resolve()
    if not deck.is_file():
        sys.exit(f"error: input deck {deck} does not exist")
    variables = {}
    if args.params:
        variables["params"] = str(args.params.resolve())
    if args.data:
        if not args.data.is_file():
            sys.exit(f"error: scene data file {args.data} does not exist")
        variables["data"] = str(args.data.resolve())
    variables.update(dict(args.var))
    # the folder of the deck's include files (inputs/pfsph_model.lmp, inputs/start_or_resume.lmp): LAMMPS
    # runs in the run folder, where the deck's default (inputs, relative) does not lead to them
    if "inputs" not in variables and (deck.parent / "pfsph_model.lmp").is_file():
        variables["inputs"] = str(deck.parent)

    # a rerun with another deck, params, scene or -var: the old attempts' files go to stale.<k>/
    args.setup = setup_id(deck, variables)
    keep = {"run.log", args.json.name} | {Path(variables[k]).name for k in ("data", "params")
                                          if k in variables and Path(variables[k]).parent == workdir}
    stale = retire_stale(workdir, args.setup, keep)
    if stale is not None:
        print(f"run_deck: WARNING: the last attempt in {workdir} ran another setup (deck, params, scene or -var "
              f"changed since); its files are kept in {stale.name}/ and this run starts from scratch", flush=True)

    attempts_file = workdir / "attempts.jsonl"
    attempt = sum(1 for _ in open(attempts_file)) + 1 if attempts_file.is_file() else 1
    # newest restart first; one that LAMMPS cannot even start from (cut short by the kill) is skipped
    candidates = restarts(workdir, args.restart_glob) + [None]
    for restart in candidates:
        if restart is None and (workdir / args.log_name).is_file():
            # an earlier attempt from scratch, killed: keep its log (its cost) before this one overwrites it
            owners = [e.get("attempt") for e in read_attempts(workdir)
                      if e.get("log") == args.log_name and e.get("attempt", attempt) < attempt]
            if owners:
                os.replace(workdir / args.log_name, workdir / f"killed.{max(owners)}.{args.log_name}")
        returncode, first, last, errors, wall, log_name = run_lammps(args, deck, workdir, variables, restart, attempt)
        if returncode == 0 or restart is None or first is not None:
            break
        print(f"run_deck: WARNING: LAMMPS could not resume from {restart.name} ({errors[0] if errors else 'no ERROR line'}); "
              "trying the one before", flush=True)
        # the failed attempt's log is not one of the run's logs (the analyses read log.lammps, log.from*.lammps)
        os.replace(workdir / log_name, workdir / f"failed.{log_name}")
    if returncode != 0:
        sys.exit(f"error: LAMMPS failed (exit {returncode}): {errors[0] if errors else 'see the log above'}")

    # the attempts before this one cost core time too: wall_s and steps_run are the run's, over all attempts
    before = earlier_attempts(workdir, attempt)
    wall_before = sum(c["wall_s"] or 0.0 for c in before)
    steps_before = sum(c["steps_run"] or 0 for c in before)
    log_text = (workdir / log_name).read_text(errors="replace") if (workdir / log_name).is_file() else ""
    lammps_wall = total_wall_seconds(log_text)
    counts = count_atoms(args.data) if args.data else {}
    record = {k: _value(v) for k, v in (item.split("=", 1) for item in args.meta)}
    record.update({
        "particles": counts.get("total"),
        "fluid_particles": counts.get("fluid"),
        "wall_particles": counts.get("wall"),
        "steps": last,
        "steps_run": (last - first + steps_before) if last is not None else None,
        "resumed_from_step": first if restart else None,
        "log": log_name,
        "attempts": attempt,
        "wall_s": round(wall + wall_before, 3),
        "wall_s_last_attempt": round(wall, 3),
        "earlier_attempts": before,
        "lammps_wall_s": int(lammps_wall) if lammps_wall is not None else None,
        "cores": args.ranks,
        "deck": deck.name,
        "host": os.uname().nodename,
        "slurm_job_id": os.environ.get("SLURM_JOB_ID"),
    })
    tmp = args.json.with_suffix(".tmp")
    tmp.write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
    os.replace(tmp, args.json)
    print(f"run_deck: finished in {wall:.1f} s, {last} steps; wrote {args.json}", flush=True)


if __name__ == "__main__":
    main()
