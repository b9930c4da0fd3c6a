#!/usr/bin/env python3
"""Figures of the section-4 campaigns, drawn from their results tables (never from the runs).

    python workflow/scripts/figures.py critical   results/inclined/critical_laptop.csv  OUT.png
    python workflow/scripts/figures.py sliding    results/inclined/sliding_laptop.csv   OUT.png
    python workflow/scripts/figures.py throughput results/inclined/*_laptop.csv          OUT.png

* critical: Fig. 7 analogue, theta_min/theta_max at the critical state against Bo' (eq. 27), one
  marker per theta0, ElSherbini & Jacobi's eq. 28 overlaid (pfsph.analysis.dimensionless);
* sliding: Fig. 9 analogue, Ca against Bo sin(alpha) per theta0, eq. 31 fitted per theta0
  (pfsph.analysis.dimensionless.fit_podgorski) where three or more drops reached a plateau;
  elongated footprints open markers;
* throughput: fluid particle-steps per second per core of every run against its fluid particles.

Runs without the measurement (no critical state, no plateau) are counted in the title, not drawn.
"""

import csv
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pfsph.analysis.dimensionless import elsherbini_jacobi_ratio, fit_podgorski  # noqa: E402

MARKERS = {"60": "o", "80": "s", "110": "^"}


def rows(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def num(row, key):
    try:
        value = float(row.get(key, ""))
    except (TypeError, ValueError):
        return math.nan
    return value


def by_theta(table):
    groups = {}
    for r in table:
        groups.setdefault(r.get("theta0", "?"), []).append(r)
    return dict(sorted(groups.items(), key=lambda kv: num({"t": kv[0]}, "t")))


def critical(table, ax):
    shown = 0
    for theta, group in by_theta(table).items():
        pts = [(num(r, "critical_bo_prime"), num(r, "critical_ratio"), num(r, "critical_ratio_err")) for r in group]
        pts = [p for p in pts if math.isfinite(p[0]) and math.isfinite(p[1])]
        shown += len(pts)
        if pts:
            x, y, e = map(np.array, zip(*pts))
            ax.errorbar(x, y, yerr=np.nan_to_num(e), fmt=MARKERS.get(theta, "o"), label=f"theta0 = {theta} deg")
    bo = np.linspace(0.0, 4.0, 100)
    ax.plot(bo, elsherbini_jacobi_ratio(bo), "k-", label="ElSherbini & Jacobi, eq. 28")
    ax.set_xlabel("Bo' = rho g (2R)^2 sin(alpha) / sigma")
    ax.set_ylabel("theta_min / theta_max")
    return shown


def sliding(table, ax):
    shown = 0
    for theta, group in by_theta(table).items():
        pts = [(num(r, "bo_sin_alpha"), num(r, "ca"), num(r, "ca_err"), r.get("shape") == "elongated") for r in group]
        pts = [p for p in pts if math.isfinite(p[0]) and math.isfinite(p[1])]
        shown += len(pts)
        if not pts:
            continue
        x, y, e, elongated = map(np.array, zip(*pts))
        marker = MARKERS.get(theta, "o")
        line = ax.errorbar(x[~elongated], y[~elongated], yerr=np.nan_to_num(e[~elongated]), fmt=marker,
                           label=f"theta0 = {theta} deg")
        color = line[0].get_color()
        if elongated.any():
            ax.errorbar(x[elongated], y[elongated], yerr=np.nan_to_num(e[elongated]), fmt=marker, mfc="none",
                        color=color, label=f"theta0 = {theta} deg, elongated")
        if len(x) >= 3 and np.ptp(x) > 0:
            fit = fit_podgorski(y, x)
            xs = np.linspace(0.0, x.max(), 50)
            ax.plot(xs, fit["gamma"] * xs - fit["delta_theta"], "-", color=color,
                    label=f"eq. 31: gamma = {fit['gamma']:.3g} +- {fit['gamma_err']:.2g}")
    ax.set_xlabel("Bo sin(alpha)")
    ax.set_ylabel("Ca = mu v / sigma")
    return shown


def throughput(tables, ax):
    shown = 0
    for table in tables:
        rs = rows(table)
        x = [num(r, "fluid_particles") for r in rs]
        y = [num(r, "fluid_particles") * num(r, "steps_run") / (num(r, "wall_s") * (num(r, "cores") or 1)) / 1e3
             for r in rs]
        ax.plot(x, y, "o", label=Path(table).stem)
        shown += len(rs)
    ax.set_xlabel("fluid particles")
    ax.set_ylabel("k fluid particle-steps / s / core")
    ax.set_ylim(bottom=0)
    return shown


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    kind, *tables, out = argv
    fig, ax = plt.subplots(figsize=(5.5, 4))
    if kind == "throughput":
        shown = throughput(tables, ax)
        total = sum(len(rows(t)) for t in tables)
    else:
        table = rows(tables[0])
        shown = {"critical": critical, "sliding": sliding}[kind](table, ax)
        total = len(table)
    ax.set_title(f"{Path(tables[0]).stem.replace('_', ' ')}: {shown} of {total} runs shown", fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    fig.tight_layout()
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    print(f"figure: {out} ({shown} of {total} runs shown)")


if __name__ == "__main__":
    main()
