#!/usr/bin/env python3
"""Figures of the campaigns of sections 5 and 6 and of Fig. 16, drawn from their tables (never from runs).

    python workflow/scripts/films_figures.py prewetted TABLE CA_PNG GAMMA_PNG SUMMARY_JSON [--dry INCLINED_CSV]
    python workflow/scripts/films_figures.py rough     TABLE VELOCITY_PNG SUMMARY_JSON [--walls JSON]
    python workflow/scripts/films_figures.py regime    REGIME_CSV REGIME_PNG

* prewetted, Fig. 14 analogue: Ca against Bo sin(alpha) per wall, s_sf and viscosity, prewetted (filled)
  and dry (open), eq. 31 fitted where 3 or more drops reached a plateau, the inclined campaign's dry
  lines (calibrated set) dashed; Fig. 15 analogue: gamma against mu, dry and prewetted, and the
  velocity of each prewetted drop over the same drop on the dry wall, with the paper's statements;
* rough, Figs. 17-18 analogue: velocity relative to the smooth wall against zeta, per theta0 and roughness
  amplitude (rms, from --walls: the config's walls), one panel per inclination, with the paper's numbers;
* regime, Fig. 16 analogue: Re_max against s_sf, dry (open) and prewetted (filled) walls, coloured by
  regime, with the regions the runs span and the paper's statements.

The numbers drawn (fits, ratios) are written to SUMMARY_JSON (pfsph.analysis.campaign_tables).
"""

import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pfsph.analysis.campaign_tables import (gamma_fits, number, read_table, regime_boundaries,  # noqa: E402
                                            surface_of, velocity_ratios)
from pfsph.params import S_SF_FOR_PAPER_THETA  # noqa: E402

MARKERS = {"calibrated": "o", "paper": "s"}
REGIME_COLORS = {"no trailing film": "tab:blue", "trailing film": "tab:red", "not moving": "0.5",
                 "spread into a film": "tab:brown", "unknown": "0.7"}
#: the paper's numbers of section 6 at zeta = 0.75 (velocity decrease against the smooth wall)
PAPER_ROUGH = {(110.0, 90.0): (0.63, 0.67), (110.0, 45.0): (0.63, 0.67), (80.0, 90.0): (0.63, 0.67),
               (80.0, 45.0): (0.63, 0.67), (60.0, 90.0): (0.20, 0.20), (60.0, 45.0): (0.02, 0.02)}
PAPER_PREWETTED = ("paper (section 5): gamma rises on prewetted walls;\n"
                   "velocities nearly tripled at mu = 0.1, less at mu = 0.01, 0.03")
PAPER_ROUGH_TEXT = ("paper (section 6): at zeta = 0.75 -33 to -37 % (110, 80 deg, either alpha),\n"
                    "-80 % (60 deg, 90 deg), -98 % (60 deg, 45 deg); lower zeta: 60 deg barely moves,\n"
                    "110 and 80 deg about linear in zeta")
PAPER_REGIME = ("paper (Fig. 16, dry walls): no trailing films at 110 deg for every mu;\n"
                "60-80 deg: only mu = 0.1 film-free; below 80 deg with mu <= 0.03 all leave films")


def label(row):
    theta = row.get("theta0") or ""
    return (f"{row.get('params') or 'calibrated'} s_sf={row.get('s_sf')}" + (f" ({theta} deg)" if theta else "")
            + f" mu={row.get('mu')}")


def _finish(fig, png, note, bottom=0.07, top=1.0):
    """The paper's caption in small print at the bottom, the layout above it, the PNG written, the figure closed."""
    fig.text(0.01, 0.01, note, fontsize=6.5, va="bottom", ha="left", color="0.25")
    fig.tight_layout(rect=(0, bottom, 1, top))
    Path(png).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=120)
    plt.close(fig)


# ----------------------------------------------------------------------------- section 5

def prewetted(table, ca_png, gamma_png, summary_json, dry=None, min_radius=None):
    """``min_radius``: fit gamma on larger drops only (the paper: R > 4.31 h, the smaller ones being stuck below
    the critical Bond number); None fits every drop that reached a plateau."""
    rows = read_table(table)
    dry_rows = read_table(dry) if dry else []
    keys = ("params", "entry", "s_sf", "theta0", "mu", "prewet")
    fits = gamma_fits(rows, keys, min_radius=min_radius)
    dry_fits = gamma_fits(dry_rows, ("theta0", "s_sf", "mu"), min_radius=min_radius) if dry_rows else []
    ratios = velocity_ratios(rows, lambda r: surface_of(r) == "dry", match=("params", "R", "s_sf", "alpha", "mu"))

    fig, ax = plt.subplots(figsize=(6.5, 4.6))
    shown = 0
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r.get(k, "") for k in keys), []).append(r)
    for key, members in groups.items():
        pts = [(number(r, "bo_sin_alpha"), number(r, "ca"), number(r, "ca_err")) for r in members
               if r.get("plateau_reason") == "plateau"]
        pts = [p for p in pts if math.isfinite(p[0]) and math.isfinite(p[1])]
        wet = surface_of(members[0]) == "prewetted"
        name = label(members[0]) + (f", film {members[0].get('prewet')} h" if wet else ", dry")
        marker = MARKERS.get(members[0].get("params"), "o")
        if not pts:
            ax.plot([], [], marker, mfc="none" if not wet else None, color="0.6",
                    label=f"{name}: {len(members)} runs, no plateau")
            continue
        shown += len(pts)
        x, y, e = map(np.array, zip(*pts))
        line = ax.errorbar(x, y, yerr=np.nan_to_num(e), fmt=marker, mfc=None if wet else "none", label=name)
        fit = next(f for f in fits if tuple(f[k] for k in keys) == key)
        if "gamma" in fit:
            xs = np.linspace(0.0, x.max() * 1.05, 50)
            ax.plot(xs, fit["gamma"] * xs - fit["delta_theta"], "-" if wet else ":", color=line[0].get_color(),
                    label=f"  eq. 31: gamma = {fit['gamma']:.3g} +- {fit['gamma_err']:.2g}")
    for f in dry_fits:
        if "gamma" in f:
            xs = np.linspace(0.0, 1.2 * max(number(r, "bo_sin_alpha") for r in rows) if rows else 1.0, 50)
            ax.plot(xs, f["gamma"] * xs - f["delta_theta"], "--", color="0.5", lw=1,
                    label=f"dry, inclined campaign: theta0 {f['theta0']} deg, gamma = {f['gamma']:.3g}")
    ax.set_xlabel("Bo sin(alpha)")
    ax.set_ylabel("Ca = mu v / sigma")
    ax.set_ylim(bottom=0)
    ax.set_title(f"{Path(table).stem.replace('_', ' ')}: {shown} of {len(rows)} runs at a plateau", fontsize=9)
    ax.legend(fontsize=6)
    _finish(fig, ca_png, PAPER_PREWETTED)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 4))
    for f in fits:
        if "gamma" not in f:
            continue
        wet = number(f, "prewet") > 0
        ax1.errorbar([number(f, "mu")], [f["gamma"]], yerr=[f["gamma_err"]], fmt=MARKERS.get(f["params"], "o"),
                     mfc=None if wet else "none",
                     label=f"{f['params']} s_sf={f['s_sf']} {'prewetted' if wet else 'dry'}")
    for f in dry_fits:
        if "gamma" in f:
            ax1.errorbar([number(f, "mu")], [f["gamma"]], yerr=[f["gamma_err"]], fmt="D", mfc="none", color="0.4",
                         label=f"dry, inclined campaign ({f['theta0']} deg)")
    ax1.set_xscale("log")
    ax1.set_xlabel("mu_sph")
    ax1.set_ylabel("gamma (eq. 31)")
    ax1.set_title("gamma per viscosity (Fig. 15)", fontsize=9)
    if ax1.get_legend_handles_labels()[0]:
        ax1.legend(fontsize=6)
    for rr in ratios:
        if math.isfinite(rr["ratio"]):
            ax2.plot([number(rr, "mu")], [rr["ratio"]], "o" if rr["kind"] == "plateau" else "^",
                     color="tab:green" if rr["kind"] == "plateau" else "tab:orange")
    ax2.axhline(3.0, color="k", ls="--", lw=1, label="paper: nearly x3 at mu = 0.1")
    ax2.axhline(1.0, color="0.6", lw=0.8)
    ax2.plot([], [], "o", color="tab:green", label="both at a plateau")
    ax2.plot([], [], "^", color="tab:orange", label="largest velocities (no plateau)")
    ax2.set_xscale("log")
    ax2.set_xlabel("mu_sph")
    ax2.set_ylabel("v prewetted / v dry (same drop)")
    ax2.set_ylim(bottom=0)
    ax2.set_title(f"{len([r for r in ratios if math.isfinite(r['ratio'])])} pairs of drops", fontsize=9)
    ax2.legend(fontsize=6)
    _finish(fig, gamma_png, PAPER_PREWETTED)
    Path(summary_json).write_text(json.dumps({"table": str(table), "dry_table": dry, "gamma_min_radius": min_radius,
                                              "gamma": fits,
                                              "dry_gamma": dry_fits, "velocity_ratios": ratios}, indent=2,
                                             default=str) + "\n", encoding="utf-8")
    return shown, len(rows)


# ----------------------------------------------------------------------------- section 6

def rough(table, png, summary_json, walls=None):
    """``walls``: {wall: its pfsph scene droplet options} (the config's), for each wall's rms."""
    rows = read_table(table)
    ratios = velocity_ratios(rows, lambda r: not r.get("hurst"), match=("R", "s_sf", "theta0", "alpha", "mu"))
    by_name = {r["name"]: r for r in rows}
    walls = walls or {}
    for rr in ratios:
        row = by_name[rr["name"]]
        rr["hurst"] = number(row, "hurst")
        rr["wall"] = row.get("wall")
        rr["rms"] = (walls.get(row.get("wall")) or {}).get("rms")
    alphas = sorted({number(r, "alpha") for r in rows}, reverse=True)
    fig, axes = plt.subplots(1, max(1, len(alphas)), figsize=(4.6 * max(1, len(alphas)), 4.2), squeeze=False)
    shown = 0
    for ax, alpha in zip(axes[0], alphas):
        thetas = sorted({number(r, "theta0") for r in rows}, reverse=True)
        for theta in thetas:
            colour = None
            amplitudes = sorted({rr["rms"] for rr in ratios if rr["rms"] is not None}, reverse=True) or [None]
            for rms in amplitudes:
                pts = sorted((rr["hurst"], rr["ratio"], rr["kind"]) for rr in ratios
                             if number(rr, "alpha") == alpha and number(rr, "theta0") == theta and rr["rms"] == rms
                             and math.isfinite(rr["ratio"]))
                if not pts:
                    continue
                shown += len(pts)
                x, y, kinds = zip(*pts)
                line, = ax.plot(x, y, "-" if rms == amplitudes[0] else "--", color=colour,
                                label=f"theta0 = {theta:g} deg" + (f", rms {rms:g} h" if rms is not None else ""))
                colour = line.get_color()
                for xi, yi, k in pts:
                    ax.plot([xi], [yi], "o" if k == "plateau" else ("^" if k == "largest" else "x"), color=colour)
            lo, hi = PAPER_ROUGH.get((theta, alpha), (None, None))
            if lo is not None and colour is not None:
                ax.errorbar([0.75], [(lo + hi) / 2], yerr=[(hi - lo) / 2 or 0.01], fmt="*", ms=10, mfc="none",
                            color=colour)
        ax.axhline(1.0, color="0.5", lw=0.8)
        ax.plot([], [], "*", mfc="none", color="k", ms=10, label="paper, zeta = 0.75")
        ax.plot([], [], "o", color="k", label="both at a plateau")
        ax.plot([], [], "^", color="k", label="largest velocities")
        ax.plot([], [], "x", color="k", label="not moving (0)")
        ax.set_xlim(0.0, 1.0)
        ax.set_ylim(bottom=0)
        ax.set_xlabel("Hurst exponent zeta")
        ax.set_ylabel("v / v smooth (same drop)")
        ax.set_title(f"alpha = {alpha:g} deg", fontsize=9)
        ax.legend(fontsize=6)
    fig.suptitle(f"{Path(table).stem.replace('_', ' ')}: {shown} ratios of {len(rows)} runs", fontsize=9)
    _finish(fig, png, PAPER_ROUGH_TEXT, bottom=0.1, top=0.95)
    Path(summary_json).write_text(json.dumps({"table": str(table), "velocity_ratios": ratios}, indent=2,
                                             default=str) + "\n", encoding="utf-8")
    return shown, len(rows)


# ----------------------------------------------------------------------------- Fig. 16

def regime(table, png):
    rows = read_table(table)
    fig, ax = plt.subplots(figsize=(7, 4.8))
    finite = [number(r, "re_max") for r in rows if math.isfinite(number(r, "re_max")) and number(r, "re_max") > 0]
    floor = min(finite) / 3 if finite else 0.1
    for b in regime_boundaries(rows):
        x = float(b["s_sf"]) + (0.0012 if b["params"] == "paper" else -0.0012) + (0.0006 if b["surface"] ==
                                                                                  "prewetted" else -0.0006)
        lo, hi = b["re_low"] / 1.3, b["re_high"] * 1.3
        if b["boundary"] == "none":
            regime_name = "no trailing film" if b["regimes"]["no trailing film"] else "trailing film"
            ax.fill_between([x - 0.0005, x + 0.0005], lo, hi, color=REGIME_COLORS[regime_name], alpha=0.15, lw=0)
        elif b["boundary"] == "mixed":
            ax.fill_between([x - 0.0005, x + 0.0005], lo, hi, color="tab:purple", alpha=0.15, lw=0)
        else:
            ax.fill_between([x - 0.0005, x + 0.0005], lo, b["boundary"], color=REGIME_COLORS["no trailing film"],
                            alpha=0.15, lw=0)
            ax.fill_between([x - 0.0005, x + 0.0005], b["boundary"], hi, color=REGIME_COLORS["trailing film"],
                            alpha=0.15, lw=0)
    shown = 0
    for r in rows:
        x = number(r, "s_sf") + (0.0012 if r["params"] == "paper" else -0.0012) + (0.0006 if r["surface"] ==
                                                                                  "prewetted" else -0.0006)
        value = number(r, "re_max")
        wet = r["surface"] == "prewetted"
        marker = MARKERS.get(r["params"], "o")
        color = REGIME_COLORS.get(r["regime"], "k")
        if not math.isfinite(value):
            ax.plot([x], [floor], "x", color=color)
            continue
        shown += 1
        ax.plot([x], [value], marker, color=color, mfc=color if wet else "none")
        if r["re_max_kind"] == "lower bound":
            ax.annotate("", xy=(x, value * 1.5), xytext=(x, value), arrowprops=dict(arrowstyle="->", color=color))
    for name, color in REGIME_COLORS.items():
        ax.plot([], [], "s", color=color, alpha=0.6, label=name)
    ax.plot([], [], "o", color="k", mfc="none", label="dry (calibrated o, paper set s)")
    ax.plot([], [], "o", color="k", label="prewetted")
    ax.plot([], [], "x", color="0.5", label="no Re (drawn at the bottom)")
    ax.plot([], [], "^", color="k", label="arrow: lower bound (still accelerating)")
    ax.set_yscale("log")
    mapped = ", ".join(f"{S_SF_FOR_PAPER_THETA[t]:g}" for t in sorted(S_SF_FOR_PAPER_THETA, reverse=True))
    ax.set_xlabel(f"s_sf (calibrated set: {mapped} = 110, 80, 60 deg; paper set 0.05 = 30 deg)")
    ax.set_ylabel("Re_max = rho v V^(1/3) / mu")
    ax.set_title(f"{Path(table).stem.replace('_', ' ')}: {shown} of {len(rows)} runs with an Re", fontsize=9)
    ax.legend(fontsize=6, loc="best")
    _finish(fig, png, PAPER_REGIME)
    return shown, len(rows)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    kind, *rest = argv
    dry = walls = None
    if "--dry" in rest:
        i = rest.index("--dry")
        dry = rest[i + 1]
        rest = rest[:i] + rest[i + 2:]
    min_radius = None
    if "--min-radius" in rest:
        i = rest.index("--min-radius")
        min_radius = float(rest[i + 1])
        rest = rest[:i] + rest[i + 2:]
    if "--walls" in rest:
        i = rest.index("--walls")
        walls = json.loads(rest[i + 1])
        rest = rest[:i] + rest[i + 2:]
    if kind == "prewetted":
        shown, total = prewetted(*rest, dry=dry, min_radius=min_radius)
    elif kind == "rough":
        shown, total = rough(*rest, walls=walls)
    elif kind == "regime":
        shown, total = regime(*rest)
    else:
        raise SystemExit(f"error: unknown figure {kind!r}: prewetted, rough or regime")
    print(f"figure {kind}: {shown} of {total} runs shown")


if __name__ == "__main__":
    main()
