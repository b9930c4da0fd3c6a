"""Is the pfsph fluid at rest a liquid?  Structure, MSD and shear relaxation of measured runs.

    PYTHONPATH=python .venv/bin/python calibration/structure.py RUNS_DIR NAME [NAME ...]

Each NAME is a run of ``inputs/bulk_structure.lmp`` with ``-var prefix RUNS_DIR/NAME`` and
``-log RUNS_DIR/NAME.log``, stdout in ``RUNS_DIR/NAME.out`` and ``/usr/bin/time -f "%U %S %e"``
in ``RUNS_DIR/NAME.time`` -- or, for a NAME starting with ``drop``, a free drop of
``inputs/surface_tension.lmp`` (dump ``RUNS_DIR/NAME.dump``), whose interior (deeper than 1 h
below the convex hull) is analysed.  The commands of docs/model.md ("Is the fluid at rest a
liquid?") make them.  Writes to ``results/structure/``:

* ``summary.csv``: per run: g(r) first peak and minimum, q4/q6 mean (standard error over frames),
  neighbours, MSD fit (D, plateau ratio), shear stress before and after the strain (baseline = mean
  pxy over the second half of the rest and its standard deviation, jump = first value after the
  strain minus baseline, G_inf = -jump/gamma, end = mean of the last tenth of the hold, ratio
  end/jump, 1/e decay time or none), mean pressure and kinetic temperature at rest, core-seconds
  of the run (user + system, the whole deck);
* ``gr.csv``: g(r) per run; ``msd.csv``: MSD against lag per run; ``shear.csv``: pxy minus the
  rest baseline against time since the strain, per run.
"""

from __future__ import annotations

import argparse
import csv
import re
import sys
from pathlib import Path

import numpy as np

from pfsph import dumpio
from pfsph.analysis import structure as st

OUT = Path(__file__).resolve().parents[1] / "results" / "structure"
DEPTH = 1.0  # drop interior: deeper than this below the surface [h]


def _file(run: Path, suffix: str) -> Path:
    """RUNS_DIR/NAME + suffix (a NAME may contain dots, e.g. a noise value)."""
    return run.parent / (run.name + suffix)


def core_seconds(run: Path) -> float:
    """user + system seconds of the run, from its /usr/bin/time file."""
    user, system, _ = (float(v) for v in _file(run, ".time").read_text().split()[:3])
    return user + system


def shear(run: Path):
    """pxy relaxation after the strain: (time since strain, pxy - baseline) and its summary."""
    text = _file(run, ".out").read_text()
    m = re.search(r"SHEAR gamma (\S+) at step (\d+)", text)
    gamma, step0 = float(m.group(1)), int(m.group(2))
    rows = np.loadtxt(_file(run, ".pxy.txt"))
    step, time, pxy = rows[:, 0], rows[:, 1], rows[:, 2]
    before = (step <= step0) & (step >= step0 - 0.5 * (step0 - step[0]))
    base, noise = float(np.mean(pxy[before])), float(np.std(pxy[before]))
    after = step > step0
    t, dp = time[after] - time[after][0], pxy[after] - base
    jump = dp[0]
    end = float(np.mean(dp[-max(1, len(dp) // 10):]))
    below = np.nonzero(np.abs(dp) < np.abs(jump) / np.e)[0]
    return t, dp, {"strain_step": step0, "gamma": gamma, "pxy_baseline": base, "pxy_noise": noise, "pxy_jump": float(jump),
                   "G_inf": float(-jump / gamma), "pxy_end": end, "end_over_jump": end / float(jump),
                   "hold_time": float(t[-1]),
                   "decay_time_1e": float(t[below[0]]) if len(below) else float("nan")}


def frame_times(run: Path, dump_steps):
    """Times of the dump steps, from the pxy file (steps and times every pevery steps)."""
    rows = np.loadtxt(_file(run, ".pxy.txt"))
    step, idx = np.unique(rows[:, 0], return_index=True)
    return np.interp(dump_steps, step, rows[idx, 1])


def analyse(run: Path):
    drop = run.name.startswith("drop")
    u = dumpio.open_dump(_file(run, ".dump"))
    s = st.Structure(u, periodic=not drop, depth=DEPTH if drop else None, r_max=1.0, dr=0.01).run()
    row = {"run": run.name, "n_atoms": u.atoms.n_atoms, "n_frames": u.trajectory.n_frames,
           "n_centres": int(np.mean(s.results.n_centres))}
    for k in ("r_peak", "g_peak", "r_min", "g_min", "cutoff", "q4_mean", "q4_sem", "q6_mean", "q6_sem"):
        row[k] = float(s.results[k])
    row["n_neighbours"] = float(np.mean(s.results.n_neighbours))
    extra = {"gr": (s.results.r, s.results.g)}
    if not drop:
        steps = np.array([ts.data["step"] for ts in u.trajectory])  # dump steps (open_dump: dt = 1)
        times = frame_times(run, steps)
        m = st.RestMSD(u, dt_frame=float(np.mean(np.diff(times)))).run()
        row.update({"rest_time": float(times[-1] - times[0]), "D": float(m.results.D),
                    "D_err": float(m.results.D_err), "msd_end": float(m.results.msd_end),
                    "plateau_ratio": float(m.results.plateau_ratio)})
        extra["msd"] = (m.results.lag, m.results.msd)
        t, dp, summary = shear(run)
        row.update(summary)
        extra["shear"] = (t, dp)
        rows = np.loadtxt(_file(run, ".pxy.txt"))
        rest = rows[rows[:, 0] <= summary["strain_step"]]
        # columns: step, time, pxy, pxz, pyz, pxx, pyy, pzz[, temperature]
        row["press_rest"] = float(np.mean(rest[:, 5:8]))
        if rows.shape[1] > 8:
            row["temp_rest"] = float(np.mean(rest[:, 8]))
    row["core_seconds"] = core_seconds(run)
    return row, extra


def write(path: Path, rows):
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, keys, restval="")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs_dir", type=Path, help="the folder of the runs to measure")
    parser.add_argument("names", nargs="+", help="the runs (RUNS_DIR/NAME.log, .dump, ...) whose rows the tables get")
    args = parser.parse_args(argv)
    runs_dir, names = args.runs_dir, args.names
    missing = [n for n in names if not any((runs_dir / f"{n}{ext}").is_file() for ext in (".log", ".dump"))]
    if missing:  # the tables are rewritten whole from the runs named
        parser.error(f"no run {', '.join(missing)} in {runs_dir}; the tables in {OUT} are left as they are")
    OUT.mkdir(parents=True, exist_ok=True)
    summary, curves = [], {"gr": [], "msd": [], "shear": []}
    for name in names:
        row, extra = analyse(runs_dir / name)
        summary.append(row)
        print(", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()))
        for kind, (x, y) in extra.items():
            cols = {"gr": ("r", "g"), "msd": ("lag", "msd"), "shear": ("t_since_strain", "dpxy")}[kind]
            curves[kind] += [{"run": name, cols[0]: float(a), cols[1]: float(b)} for a, b in zip(x, y)]
    write(OUT / "summary.csv", summary)
    for kind, rows in curves.items():
        if rows:
            write(OUT / f"{kind}.csv", rows)


if __name__ == "__main__":
    main(sys.argv[1:])
