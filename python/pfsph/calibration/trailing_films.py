"""The film the dry sliding drops leave on the wall: how thick, for the prewetted walls of section 5.

    pfsph campaign trailing-films SIZE        # the rule trailing_film of every dry sliding run, and the table

The paper takes the initial film of its prewetted walls "by probing the film left behind in the
simulations with initially dry conditions" (section 5; 0.3-0.5 h, Fig. 13).  The inclined campaign's rule
``trailing_film`` (workflow/rules/sliding.smk) measures that film on the dump of each dry sliding run
(``runs/inclined/<size>/sliding/<key>/``: its dumps, the last attempt's for the last frames, and its ``run.json``) with
:class:`pfsph.analysis.film.FilmAnalysis` (``python -m pfsph.calibration.trailing_films RUN_DIR --json
RECORD``), and ``trailing_films_table`` writes ``results/films/trailing_films_<size>.csv``:

* the **film** is the fluid outside the main drop (the film cut of the sliding analysis: fluid
  columns lower than ``film_height`` = 0.6 h, two fluid layers, are not drop) within 1.5 h of the
  wall and not inside it (deeper than 0.2 h below its top layer: leaked);
* its **thickness** is the mass-equivalent thickness ``N_cell / (n A_cell)`` of each x-y cell
  (``cell`` = 0.5 h) that holds film (a covered cell): mean, median and largest over the covered cells,
  in h and in um (:data:`pfsph.units.PAPER_UNITS`, h = 0.357 mm); the **covered fraction** is
  covered cells / all cells.  Cells of 0.5 h read one full layer of particles (thickness a = 0.294 h)
  as 0.287 h; larger cells hold the film's edge in cells it covers only in part, and read less
  (0.227 h at 1 h, 0.16 h at 2 h, for a 3.5 x 8 h patch: ``tests/toolkit/test_film.py``);
* the **trail** is the film behind the drop's rear (upstream, -x); the rest lies beside or ahead
  of the drop (its rim or its spreading foot);
* the numbers are those of the last frame and, ``*_late``, means over the last quarter of the
  frames; ``*_start`` is the first dumped frame (the drop at rest before the tilt: the baseline of
  the method, what the film cut takes from a resting drop's rim);
* the **sensitivity**: the last frame's mean covered thickness and covered fraction for cells of 0.5,
  1 and 2 h and film cuts of 0.4, 0.6 and 1.0 h (columns ``mean_thickness_c<cell>_fh<cut>``) and
  their ranges.

One row per run, keyed by the run's physical parameters (its folder name), with the dry run's cost
(``run_wall_s``, ``run_core_s``, from its ``run.json``) and the analysis's own ``wall_s``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np

from pfsph.campaign import Timer, cores
from pfsph.errors import MissingFileError, report_errors
from pfsph.units import PAPER_UNITS

#: the measure: the sliding analysis's film cut and the film analysis's cell (h)
CELL, FILM_HEIGHT, MAX_HEIGHT, LEAK_DEPTH = 0.5, 0.6, 1.5, 0.2
#: the sensitivity grid: cell sizes and film cuts (h)
CELLS, FILM_HEIGHTS = (0.5, 1.0, 2.0), (0.4, 0.6, 1.0)
LATE = 0.25  # the last quarter of the frames
UM = PAPER_UNITS.to_si(1.0, "length") * 1e6  # um per h


def measure(dump: Path, cell: float, film_height: float, frames=None):
    """FilmAnalysis of ``dump`` over ``frames`` (a list of frame indices; None: all)."""
    from pfsph.analysis.film import FilmAnalysis
    from pfsph.dumpio import open_dump

    u = open_dump(dump)
    run = FilmAnalysis(u, cell=cell, film_height=film_height, max_height=MAX_HEIGHT, leak_depth=LEAK_DEPTH)
    if frames is None:
        return run.run()
    return run.run(frames=frames)


def dumps_of(folder: Path) -> list[Path]:
    """The run's dumps in the order they were written: ``sliding.dump``, then each resumed attempt's
    ``sliding.from<step>.dump`` (a run killed before its dump started has only those)."""
    import re

    resumed = sorted(Path(folder).glob("sliding.from*.dump"),
                     key=lambda p: int(re.search(r"from(\d+)", p.name).group(1)))
    first = [Path(folder) / "sliding.dump"] if (Path(folder) / "sliding.dump").is_file() else []
    return first + resumed


def analyze(folder: Path) -> dict:
    """The row of one dry run: its parameters, the film at the last frame and late (the last attempt's dump)
    and at the start (the first dump)."""
    meta = json.loads((folder / "run.json").read_text()) if (folder / "run.json").is_file() else {}
    dumps = dumps_of(folder)
    dump = dumps[-1]
    from pfsph.dumpio import open_dump

    n_frames = len(open_dump(dump).trajectory)
    late = list(range(max(0, int(n_frames * (1 - LATE))), n_frames))
    with Timer() as t:
        main = measure(dump, CELL, FILM_HEIGHT).results
        row = {"name": folder.name, "dump": f"{folder.name}/{dump.name}", "frames": n_frames,
               **{k: meta.get(k) for k in ("R", "theta0", "s_sf", "alpha", "mu", "fluid_particles")},
               "cell": CELL, "film_height": FILM_HEIGHT, "max_height": MAX_HEIGHT, "leak_depth": LEAK_DEPTH}
        keys = ("film_fraction", "coverage", "mean_thickness", "median_thickness", "max_thickness", "trail_fraction",
                "trail_mean_thickness", "trail_coverage")
        for k in keys:
            row[k] = float(main[k][-1])
            row[f"{k}_late"] = float(np.nanmean(main[k][late])) if np.isfinite(main[k][late]).any() else float("nan")
        start = main if dump == dumps[0] else measure(dumps[0], CELL, FILM_HEIGHT, frames=[0]).results
        row["film_fraction_start"] = float(start.film_fraction[0])
        row["mean_thickness_start"] = float(start.mean_thickness[0])
        row["n_film"] = int(main.n_film[-1])
        row["n_leak"] = int(main.n_leak[-1])
        row["n_leak_max"] = int(main.n_leak.max())
        for k in ("mean_thickness", "median_thickness", "max_thickness"):
            row[f"{k}_um"] = row[k] * UM
        row["mean_thickness_late_um"] = row["mean_thickness_late"] * UM
        grid_mean, grid_median, grid_ff = [], [], []
        for c in CELLS:
            for fh in FILM_HEIGHTS:
                r = measure(dump, c, fh, frames=[n_frames - 1]).results
                row[f"mean_thickness_c{c:g}_fh{fh:g}"] = float(r.mean_thickness[0])
                row[f"coverage_c{c:g}_fh{fh:g}"] = float(r.coverage[0])
                grid_mean.append(float(r.mean_thickness[0]))
                grid_median.append(float(r.median_thickness[0]))
                grid_ff.append(float(r.film_fraction[0]))
        row.update(mean_thickness_min=min(grid_mean), mean_thickness_max=max(grid_mean),
                   median_thickness_min=min(grid_median), median_thickness_max=max(grid_median),
                   film_fraction_min=min(grid_ff), film_fraction_max=max(grid_ff))
    run_core_s = meta["wall_s"] * meta.get("cores", 1) if meta.get("wall_s") is not None else None
    row.update(wall_s=t.seconds, cores=cores(), run_wall_s=meta.get("wall_s"), run_core_s=run_core_s,
               run_steps=meta.get("steps_run"), particles=meta.get("particles"))
    return row


def record(folder: Path, out: Path) -> dict:
    """Measure the run in ``folder`` and write its record ``out`` (JSON, the shape of
    :func:`pfsph.calibration.run`'s: ``rows`` and no extra tables), atomically."""
    folder = Path(folder)
    if not dumps_of(folder):
        raise MissingFileError(f"no sliding.dump nor sliding.from<step>.dump in {folder}: the dry sliding run "
                               "has not written its dump")
    row = analyze(folder)
    rec = {"case": folder.name, "rows": [row], "extra": {}}
    out = Path(out)
    tmp = out.with_suffix(".tmp")
    tmp.write_text(json.dumps(rec, indent=1, default=float) + "\n", encoding="utf-8")
    os.replace(tmp, out)
    return rec


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m pfsph.calibration.trailing_films", description=__doc__.split("\n\n")[0])
    p.add_argument("run", type=Path, help="the dry sliding run's folder (sliding.dump, run.json)")
    p.add_argument("--json", type=Path, required=True, help="the record to write")
    p.add_argument("--size", help="the campaign size (a column of the row)")
    args = p.parse_args(argv)

    def go():
        rec = record(args.run, args.json)
        row = rec["rows"][0]
        if args.size:
            row["size"] = args.size
            args.json.write_text(json.dumps(rec, indent=1, default=float) + "\n", encoding="utf-8")
        print(args.run.name, {k: round(row[k], 4) if isinstance(row[k], float) else row[k]
                              for k in ("film_fraction", "coverage", "mean_thickness", "median_thickness",
                                        "max_thickness", "trail_fraction", "mean_thickness_min",
                                        "mean_thickness_max", "n_leak")}, flush=True)

    return report_errors(go)


if __name__ == "__main__":
    sys.exit(main())
