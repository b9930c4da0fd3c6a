#!/usr/bin/env python3
"""Run one LAMMPS deck of a campaign in its run folder, resuming from its last restart file.

    python workflow/scripts/run_deck.py --deck inputs/sliding_drop.lmp --workdir RUN_DIR --json RUN_DIR/run.json \
        --data scene.data --var s_sf 0.06 --var alpha 30 ... [--ranks 2] [--restart-glob 'restart.*'] \
        [--meta R=2 --meta theta0=60 ...]

The command line of :func:`pfsph.run.run_resumable`, the package's deck runner for a run that resumes; what it
adds to ``lmp -in DECK -var ...`` (which stays the way to run one experiment by hand):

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
* **Reruns.** Each attempt records its setup (:func:`pfsph.run.setup_id`: a hash of the deck and its include files,
  the params and data files and the -var values).  A run folder whose last attempt ran another setup (the
  workflow reruns a job after its deck or parameters changed) is not resumed from that setup's restart
  files: everything its attempts left is moved into ``stale.<k>/`` (kept, not deleted) and the run starts
  from scratch.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from pfsph.run import LammpsRunError, count_atoms, run_resumable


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


def _value(text):
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return text


def main(argv=None):
    args = parse_args(argv)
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
    try:
        run = run_resumable(deck, args.workdir, variables, ranks=args.ranks, restart_glob=args.restart_glob,
                            total_steps=args.total_steps, log_name=args.log_name, keep={"run.log", args.json.name})
    except LammpsRunError as exc:
        sys.exit(f"error: {exc}")
    counts = count_atoms(args.data) if args.data else {}
    record = {k: _value(v) for k, v in (item.split("=", 1) for item in args.meta)}
    record.update({"particles": counts.get("total"), "fluid_particles": counts.get("fluid"),
                   "wall_particles": counts.get("wall"), **run})
    tmp = args.json.with_suffix(".tmp")
    tmp.write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
    os.replace(tmp, args.json)
    print(f"run_deck: finished in {run['wall_s_last_attempt']:.1f} s, {run['steps']} steps; wrote {args.json}",
          flush=True)


if __name__ == "__main__":
    main()
