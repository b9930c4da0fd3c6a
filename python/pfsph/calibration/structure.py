"""Is the pfsph fluid at rest a liquid?  Structure, MSD and shear relaxation: the campaign ``structure``.

    pfsph campaign structure smoke|laptop

Each case is a run of ``inputs/bulk_structure.lmp`` (a periodic bulk: a start, equilibration, a dumped
rest, an affine shear strain and the stress held after it; its -var are the case's setup) or, for a case
named ``drop*``, a free drop of ``inputs/surface_tension.lmp`` whose interior (deeper than 1 h below the
convex hull) is analysed (docs/model.md, "Is the fluid at rest a liquid?").  Rows go to the size's table
(laptop: ``results/structure/summary.csv``): per run, g(r) first peak and minimum, q4/q6 mean (standard
error over frames), neighbours, MSD fit (D, plateau ratio), shear stress before and after the strain
(baseline = mean pxy over the second half of the rest and its standard deviation, jump = first value after
the strain minus baseline, G_inf = -jump/gamma, end = mean of the last tenth of the hold, ratio end/jump,
1/e decay time or none), mean pressure and kinetic temperature at rest, and the cost (``core_seconds``: the
CPU time of the run, ``wall_s``).  The curves are the extra tables ``gr`` (g(r)), ``msd`` (MSD against lag)
and ``shear`` (pxy minus the rest baseline against time since the strain), one block per run.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from pfsph import dumpio
from pfsph.analysis import structure as st
from pfsph.calibration import copy_deck, inputs_var
from pfsph.campaign import ResultsTable, Timer, cores, children_cpu_seconds

DEPTH = 1.0  # drop interior: deeper than this below the surface [h]
SIZES = ("smoke", "laptop")
DECKS = ("bulk_structure.lmp", "surface_tension.lmp")
EXTRA = ("gr", "msd", "shear")
#: the runs of docs/model.md section 11: the two starts, each with the Langevin remedy, the noise probes
#: on a 6^3-cell bulk, and the interior of a free drop of R = 4 h; and of section 12: the two starts with
#: the pair style's thermal noise at four temperatures
PROBE = {"cells": 6, "eq": 1000, "rest": 1000, "hold": 1000}
CASES = {
    "fcc": {"start": "fcc"},
    "random": {"start": "random"},
    "fcc_noise0.003": {"start": "fcc", "noise": 0.003, "gamma": 0.05},
    "random_noise0.003": {"start": "random", "noise": 0.003, "gamma": 0.05},
    **{f"probe_fcc_n{n:g}": {"start": "fcc", "noise": n, **PROBE} for n in (0.001, 0.003, 0.01, 0.03)},
    "drop_R4": {"R": 4, "equil": 1000, "steps": 2000, "every": 200},
    # fluctuating pfsph (docs/model.md §12): the pair style's own noise, both starts, four temperatures
    **{f"{start}_T{T:g}": {"start": start, "temperature": T, "gamma": 0.05}
       for T in (1e-4, 2e-4, 3e-4, 1e-3) for start in ("fcc", "random")},
}
#: CI: a 5^3-cell bulk, briefly, and a small drop (the chain, not the physics)
SMOKE = {
    "fcc_cells5_smoke": {"start": "fcc", "cells": 5, "eq": 200, "rest": 400, "hold": 300},
    "drop_R2_smoke": {"R": 2, "equil": 200, "steps": 400, "every": 100},
}


def cases(size: str) -> dict:
    return dict(SMOKE if size == "smoke" else CASES)



def run_case(size: str, name: str, work: Path, table: ResultsTable) -> None:
    """Run the case in ``work`` (outputs ``run.*``), analyse it, append its row and write its curves."""
    from pfsph.calibration import write_csv
    from pfsph.run import run_deck

    setup = cases(size)[name]
    drop = name.startswith("drop")
    deck = copy_deck("surface_tension.lmp" if drop else "bulk_structure.lmp", work)
    variables = {**setup, **inputs_var(deck.name), **({"dump": "run.dump"} if drop else {"prefix": "run"})}
    cpu0 = children_cpu_seconds()
    with Timer() as t:
        output = run_deck(deck, work, variables=variables, timeout=7200).output
    (work / "run.out").write_text(output, encoding="utf-8")
    row, extra = analyse(work / "run", drop=drop)
    row.update(run=name, name=name, core_seconds=children_cpu_seconds() - cpu0, wall_s=t.seconds, cores=cores(), **setup)
    table.append(row)
    for kind, (x, y) in extra.items():
        cols = {"gr": ("r", "g"), "msd": ("lag", "msd"), "shear": ("t_since_strain", "dpxy")}[kind]
        write_csv(work / f"{kind}.csv", [{"run": name, cols[0]: f"{a:.6g}", cols[1]: f"{b:.6g}"} for a, b in zip(x, y)])
    print(", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()), flush=True)


def _file(run: Path, suffix: str) -> Path:
    """RUNS_DIR/NAME + suffix (a NAME may contain dots, e.g. a noise value)."""
    return run.parent / (run.name + suffix)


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


def analyse(run: Path, drop: bool):
    """The summary row and the curves of the run whose files are ``run`` + ``.dump``, ``.out``, ``.pxy.txt``."""
    u = dumpio.open_dump(_file(run, ".dump"))
    s = st.Structure(u, periodic=not drop, depth=DEPTH if drop else None, r_max=1.0, dr=0.01).run()
    row = {"n_atoms": u.atoms.n_atoms, "n_frames": u.trajectory.n_frames,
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
    return row, extra
