"""Figures and summary numbers of docs/calibration.md from the CSV tables in results/calibration/.

    .venv/bin/python calibration/report.py

Reads ``sigma.csv``, ``sigma_profiles.csv`` and ``contact_angle.csv``; writes
``results/calibration/figures/calibration_*.png``, ``results/calibration/sigma_fit.csv`` and prints
the tables quoted in docs/calibration.md.
"""

from __future__ import annotations

import csv
import sys
from collections import defaultdict

import numpy as np

from pfsph.campaign import CampaignPaths, ResultsTable
from pfsph.params import NUMBER_DENSITY, PAPER, SLAB_SIGMA

#: the s_ff the committed rows of the calibrated set ran at (their case names carry it): a record of the runs,
#: which stays what it was if pfsph.params.CALIBRATED is recalibrated
S_FF_RUN = 0.078  # literal: the value the committed rows ran at

PATHS = CampaignPaths.beside(__file__)

TABLES = {name: ResultsTable(PATHS.results / f"{name}.csv") for name in ("sigma", "sigma_fit", "contact_angle")}


def f(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


def sigma_section(plt):
    from pfsph.analysis.surface_tension import sigma_from_drops

    rows = [r for r in TABLES["sigma"].rows() if r.get("status") == "ok"]
    print("\n## sigma per drop")
    print("| case | particles | steps | mu | R | dP (R-h) | sigma (R-h) | sigma (R-1.5h) | n interior | n shell peak (r) | wall s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['name']} | {r.get('particles')} | {r['steps']} | {r.get('mu') or 1} | {f(r['radius']):.3f} | "
              f"{f(r['dP']):.3f} ± {f(r['dP_std']):.3f} | {f(r['sigma']):.3f} ± {f(r['sigma_std']):.3f} | "
              f"{f(r['sigma_rv15']):.3f} ± {f(r['sigma_std_rv15']):.3f} | {f(r['n_interior']):.1f} | "
              f"{f(r['n_shell_peak']):.1f} ({f(r['r_shell_peak']):.2f}) | {f(r['wall_s']):.0f} |")
    # slope fits of dP against 1/R per series of drops: (series suffix, label, smallest radius used)
    series = (("-shared-lattice-mu3", "mu3 s_ff=0.05", 0.0),
              ("-shared-lattice-eq30-s0.05", "eq30 s_ff=0.05", 0.0),
              ("-shared-lattice-eq30-s0.05", "eq30 s_ff=0.05 R>=3", 3.0),
              (f"-shared-lattice-eq30-s{S_FF_RUN:g}", f"eq30 s_ff={S_FF_RUN:g}", 0.0),
              (f"-shared-lattice-eq30-s{S_FF_RUN:g}", f"eq30 s_ff={S_FF_RUN:g} R>=3", 3.0))
    fits = {}
    (PATHS.results / "sigma_fit.csv").unlink(missing_ok=True)  # redrawn from sigma.csv on every report
    for suffix, name, rmin in series:
        sel = [r for r in rows if r["name"].endswith(suffix) and f(r["R_set"]) >= rmin]
        for label, key in (("R-h", ""), ("R-1.5h", "_rv15")):
            if len(sel) < 3:
                continue
            radii = [f(r["radius" + key]) for r in sel]
            dps = [f(r["dP" + key]) for r in sel]
            fit = sigma_from_drops(radii, dps)
            fits[(name, label)] = (radii, dps, fit)
            print(f"\nslope fit ({name}, r_v = {label}, {len(sel)} drops, R = {min(radii):.1f}-{max(radii):.1f}): "
                  f"sigma = {fit['sigma']:.3f} ± {fit['sigma_err']:.3f}, "
                  f"intercept = {fit['intercept']:.3f} ± {fit['intercept_err']:.3f}, r^2 = {fit['r_squared']:.3f}")
            # the first series keeps its historical row names
            row_name = f"slope-{label}" if suffix == "-shared-lattice-mu3" else f"slope-{name.replace(' ', '-')}-{label}"
            fit_row = {"name": row_name, "series": name, "r_v": label, "n_drops": fit["n"], **fit}
            TABLES["sigma_fit"].append(fit_row)
    panels = [n for n in (f"eq30 s_ff={S_FF_RUN:g}", "eq30 s_ff=0.05", "mu3 s_ff=0.05") if (n, "R-h") in fits]
    if panels:
        fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 4), squeeze=False)
        for ax, name in zip(axes[0], panels):
            for label in ("R-h", "R-1.5h"):
                radii, dps, fit = fits[(name, label)]
                x = 1 / np.asarray(radii)
                ax.plot(x, dps, "o", label=f"r_v = {label}")
                xx = np.linspace(0, x.max() * 1.1, 10)
                ax.plot(xx, fit["intercept"] + 2 * fit["sigma"] * xx, "-",
                        label=f"sigma = {fit['sigma']:.3f}, intercept {fit['intercept']:.3f}")
            xx = np.linspace(0, ax.get_xlim()[1], 10)
            ax.plot(xx, 2 * PAPER.sigma * xx, "k--", label="2 x 0.25 / R (paper)")
            ax.set_title(name, fontsize=9)
            ax.set_xlabel("1/R (1/h)")
            ax.set_ylabel("Delta P (virial, eq. 25)")
            ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(PATHS.figures / "calibration_laplace.png", dpi=120)
    prof = defaultdict(list)
    path = PATHS.results / "sigma_profiles.csv"
    if path.is_file():
        with open(path, newline="") as fh:
            for row in csv.DictReader(fh):
                prof[row["name"]].append((float(row["r"]), float(row["n"])))
        radius = {r["name"]: f(r["radius"]) for r in rows}
        print("\n| drop | n(r < R - 1.5h) | n(R - 1.5h ... R - 0.6h) | skin peak n (at r) |")
        print("|---|---|---|---|")
        for name, vals in prof.items():
            if name not in radius:
                continue
            a = np.array(vals)
            r_, n_ = a[:, 0], a[:, 1]
            vol = 4.0 / 3.0 * np.pi * ((r_ + 0.05) ** 3 - (r_ - 0.05) ** 3)
            R = radius[name]

            def avg(lo, hi):
                m = (r_ >= lo) & (r_ < hi)
                return float((n_[m] * vol[m]).sum() / vol[m].sum())

            k = int(np.argmax(n_ * (r_ > R - 1.0)))
            print(f"| {name} | {avg(0, R - 1.5):.1f} | {avg(R - 1.5, R - 0.6):.1f} | {n_[k]:.0f} (R - {R - r_[k]:.2f}) |")
        fig, ax = plt.subplots(figsize=(6, 4))
        for name in ("R2.5-shared-lattice-mu3", "R2.5-shared-random-mu3", "R4.0-shared-lattice-mu3",
                     "R2.5-each-lattice-mu3"):
            if name in prof:
                a = np.array(prof[name][-len(prof[name]):])
                ax.plot(a[:, 0], a[:, 1], label=name)
        ax.axhline(NUMBER_DENSITY, color="0.5", lw=0.8, ls="--")
        ax.set_xlabel("r from drop centre (h)")
        ax.set_ylabel("number density n(r) (1/h^3)")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(PATHS.figures / "calibration_density_profile.png", dpi=120)


#: advancing and receding runs of one parameter set, held to the tight stationarity test
WINDOW_PAIRS = (("R2-const-t1-up-st2-sff0.078", "R2-const-t1-down-st2-sff0.078"),
                ("R2.5-const-t1-up-st2-sff0.078", "R2.5-const-t1-down-st2-sff0.078"),
                ("R2-const-t1-up-st2-bo1", "R2-const-t1-down-st2-bo1"),
                ("R2-const41-t1-up-st2-sff0.078", "R2-const41-t1-down-st2-sff0.078"),
                ("R2-const-t1-up-st2-high-sff0.078", "R2-const-t1-down-st2-high-sff0.078"),
                ("R3-const-t1-up-st2-sff0.078", "R3-const-t1-down-st2-sff0.078"))


def window(rows, up, down):
    """[(s_sf, adv cap, adv sections, rec cap, rec sections, leaks)] where both branches have the s_sf."""
    ok = {(r["case"], round(f(r["s_sf"]), 4)): r for r in rows if r.get("status") == "ok"}
    out = []
    for (case, s_sf), a in sorted(ok.items(), key=lambda kv: kv[0][1]):
        if case != up or (down, s_sf) not in ok:
            continue
        d = ok[(down, s_sf)]
        out.append((s_sf, f(a["theta_cap"]), f(a["theta_sec"]), f(d["theta_cap"]), f(d["theta_sec"]),
                    max(int(f(a["leak_max"])), int(f(d["leak_max"]))),
                    (f(a["theta_cap_std"]), f(a["theta_sec_std"]), f(d["theta_cap_std"]), f(d["theta_sec_std"]))))
    return out


def window_tables(rows):
    for up, down in WINDOW_PAIRS:
        w = window(rows, up, down)
        if not w:
            continue
        print(f"\n### window: {up} / {down}")
        print("| s_sf | advancing, cap / sections | receding, cap / sections | window (cap) | centre (cap) | leaks |")
        print("|---|---|---|---|---|---|")
        for s_sf, ac, asec, rc, rsec, leak, (acs, ass, rcs, rss) in w:
            print(f"| {s_sf:g} | {ac:.1f} ± {acs:.1f} / {asec:.1f} ± {ass:.1f} | {rc:.1f} ± {rcs:.1f} / {rsec:.1f} ± {rss:.1f} | "
                  f"{abs(ac - rc):.1f} | {0.5 * (ac + rc):.1f} | {leak} |")
        s_sf = np.array([x[0] for x in w])
        centre = np.array([0.5 * (x[1] + x[3]) for x in w])
        for target in sorted(PAPER.theta.values(), reverse=True):
            k = np.nonzero((centre[:-1] - target) * (centre[1:] - target) <= 0)[0]
            if len(k):
                i = k[0]
                x = s_sf[i] + (target - centre[i]) * (s_sf[i + 1] - s_sf[i]) / (centre[i + 1] - centre[i])
                print(f"  paper's {target:.0f} deg -> s_sf = {x:.3f} (window centre, interpolated)")
            else:
                print(f"  paper's {target:.0f} deg -> not reached (centre {centre.min():.0f}-{centre.max():.0f} deg)")


def angle_section(plt):
    rows = [r for r in TABLES["contact_angle"].rows()]
    print("\n## contact angles")
    print("| case | s_sf | theta cap | theta sections | drift (cap) | leaks max | status |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['case']} | {r['s_sf']} | {f(r.get('theta_cap')):.1f} ± {f(r.get('theta_cap_std')):.1f} | "
              f"{f(r.get('theta_sec')):.1f} ± {f(r.get('theta_sec_std')):.1f} | {f(r.get('drift_cap')):+.1f} | "
              f"{r.get('leak_max')} | {r.get('status')} |")
    window_tables(rows)
    panels = [
        ("s_ff = 0.05 (R = 2 and 2.5 h; g for sigma = 0.32)", ["R2-const-t1-up-st", "R2-const-t1-down-st", "R2-summed-t1-down",
                                  "R2-summed-t2-down", "R2.5-const-t1-up-st", "R2.5-const-t1-down-st"]),
        (f"s_ff = {S_FF_RUN:g} and 0.095 (sigma = 0.25 and 0.33), R = 2 h",
         ["R2-const-t1-up-st-sff0.078", "R2-const-t1-down-st-sff0.078", "R2-const-t1-up-st-sff0.095"]),
    ]
    panels.append((f"calibrated: s_ff = {S_FF_RUN:g}, Bo = 1, held to the tight test (band: window)",
                   [c for pair in WINDOW_PAIRS[:2] for c in pair]))
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.5), sharey=True)
    ks = sorted(PAPER.theta)
    for ax, (title, cases) in zip(axes, panels):
        for case in cases:
            sel = [r for r in rows if r["case"] == case and r.get("status") == "ok"]
            if not sel:
                continue
            s = np.array([f(r["s_sf"]) for r in sel])
            th = np.array([f(r["theta_cap"]) for r in sel])
            ts = np.array([f(r["theta_sec"]) for r in sel])
            o = np.argsort(s)
            line, = ax.plot(s[o], th[o], "o-", label=f"{case} (cap)")
            ax.plot(s[o], ts[o], "x:", color=line.get_color(), label="  sections")
        if cases is panels[-1][1]:  # shade the window between the advancing and receding branches
            for up, down in WINDOW_PAIRS[:2]:
                w = window(rows, up, down)
                if w:
                    ax.fill_between([x[0] for x in w], [x[1] for x in w], [x[3] for x in w], alpha=0.15)
        ax.errorbar(ks, [PAPER.theta[k] for k in ks], yerr=5, fmt="ks", label="paper (Fig. 5, s_ff = 0.05)")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("s_sf")
        ax.legend(fontsize=6)
    axes[0].set_ylabel("static contact angle (deg)")
    fig.tight_layout()
    fig.savefig(PATHS.figures / "calibration_contact_angle.png", dpi=120)


def speed_section(plt):
    sig = [r for r in TABLES["sigma"].rows() if r.get("status") == "ok" and r["cohesion"] == "shared"
           and r.get("eos", "vdw") in ("", "vdw")]
    ang = [r for r in TABLES["contact_angle"].rows() if r.get("status") == "ok"]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    ax = axes[0]
    slab = {0.05: SLAB_SIGMA[0.05], S_FF_RUN: 0.253}  # planar slabs (sigma_slab.csv; at S_FF_RUN the unrounded 0.253)
    for s_ff, colour in ((0.05, "C0"), (S_FF_RUN, "C3")):
        sel = [r for r in sig if f(r["s_ff"]) == s_ff]
        ref = slab[s_ff]
        for key, marker, lab in (("sigma", "o", "r_v = R - h"), ("sigma_rv15", "s", "r_v = R - 1.5h")):
            x = [f(r["wall_s"]) for r in sel]
            y = [abs(f(r[key]) - ref) / ref * 100 for r in sel]
            ax.plot(x, y, marker, color=colour, mfc="none" if key == "sigma" else colour,
                    label=f"s_ff = {s_ff}, {lab}")
            for r, xx, yy in zip(sel, x, y):
                tag = "eq" if f(r.get("equil")) > 0 else f"mu{r.get('mu') or 1}"
                ax.annotate(f"R={f(r['R_set']):g},{tag}", (xx, yy), fontsize=5)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time per run (s, 1 loaded core)")
    ax.set_ylabel("|sigma_drop - sigma_slab| / sigma_slab (%)")
    ax.legend(fontsize=7)
    ax = axes[1]
    # contact angles: the advancing-receding window is the uncertainty of theta0; its mean over the s_sf
    # that both branches ran, against the cost of both branches
    pairs = ((f"R2-const-t1-up-st-sff{S_FF_RUN:g}", f"R2-const-t1-down-st-sff{S_FF_RUN:g}", f"s_ff {S_FF_RUN:g}, R 2, short holds"),
             (f"R2-const-t1-up-st2-sff{S_FF_RUN:g}", f"R2-const-t1-down-st2-sff{S_FF_RUN:g}", f"s_ff {S_FF_RUN:g}, R 2, held"),
             (f"R2.5-const-t1-up-st2-sff{S_FF_RUN:g}", f"R2.5-const-t1-down-st2-sff{S_FF_RUN:g}", f"s_ff {S_FF_RUN:g}, R 2.5, held"),
             ("R2-const-t1-up-st", "R2-const-t1-down-st", "s_ff 0.05, R 2, short holds"),
             ("R2.5-const-t1-up-st", "R2.5-const-t1-down-st", "s_ff 0.05, R 2.5, short holds"),
             ("R2-const-t1-up-st2-bo1", "R2-const-t1-down-st2-bo1", "s_ff 0.05, R 2, held"))
    cost = {r["case"]: f(r["wall_s_case"]) for r in ang}
    for up, down, label in pairs:
        w = window(ang, up, down)
        if not w or up not in cost or down not in cost:
            continue
        x = cost[up] + cost[down]
        y = float(np.mean([abs(v[1] - v[3]) for v in w]))
        ax.plot(x, y, "o", color="C3" if f"{S_FF_RUN:g}" in label else "C0", mfc=None if "held" in label else "none")
        ax.annotate(label, (x, y), fontsize=6)
    ax.set_xscale("log")
    ax.set_xlabel("wall time, both branches (s, 1 core)")
    ax.set_ylabel("mean advancing - receding window (deg)")
    fig.tight_layout()
    fig.savefig(PATHS.figures / "calibration_speed_accuracy.png", dpi=120)


def main(argv=None) -> int:
    import argparse

    argparse.ArgumentParser(description=__doc__.split("\n\n")[0]).parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    PATHS.figures.mkdir(parents=True, exist_ok=True)
    sigma_section(plt)
    angle_section(plt)
    speed_section(plt)
    return 0


if __name__ == "__main__":
    sys.exit(main())
