"""Plot helpers (matplotlib) for pfsph scenes and measurements; computing lives elsewhere.

Every function draws into given axes (or new ones) and returns the figure, so
campaign scripts can compose panels.  Lengths are in h.
"""

import numpy as np

from .analysis.dimensionless import elsherbini_jacobi_ratio
from .params import FLUID_TYPE, WALL_TYPE

TYPE_COLORS = {FLUID_TYPE: "tab:blue", WALL_TYPE: "0.55"}
TYPE_LABELS = {FLUID_TYPE: "fluid", WALL_TYPE: "wall"}


def _axes(ax, ncols=1, figsize=(6, 4)):
    import matplotlib.pyplot as plt

    if ax is not None:
        return (ax.figure if ncols == 1 else ax[0].figure), ax
    fig, axes = plt.subplots(1, ncols, figsize=figsize, constrained_layout=True)
    return fig, axes


def plot_drop_views(positions, types, axes=None, size=2.0, max_wall=20000, seed=0):
    """Side (x-z) and top (x-y) views coloured by particle type.

    Parameters
    ----------
    positions : numpy.ndarray, shape (N, 3)
        Positions, h.
    types : numpy.ndarray, shape (N,)
        Atom types (:data:`pfsph.params.FLUID_TYPE`, :data:`~pfsph.params.WALL_TYPE`).
    axes : pair of matplotlib Axes, optional
    size : float, optional
        Marker size, points^2.
    max_wall : int, optional
        At most this many wall particles are drawn (random subset).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (side, top) = _axes(axes, 2, (10, 4))
    types = np.asarray(types).astype(int)
    rng = np.random.default_rng(seed)
    for t in sorted(set(types.tolist())):
        idx = np.flatnonzero(types == t)
        if t == WALL_TYPE and idx.size > max_wall:
            idx = rng.choice(idx, max_wall, replace=False)
        p = positions[idx]
        kw = dict(s=size, c=TYPE_COLORS.get(t, "k"), label=TYPE_LABELS.get(t, f"type {t}"), lw=0)
        side.scatter(p[:, 0], p[:, 2], **kw)
        if t != WALL_TYPE:
            top.scatter(p[:, 0], p[:, 1], **kw)
    for ax, ylab, title in ((side, "z (h)", "side view"), (top, "y (h)", "top view (fluid)")):
        ax.set_xlabel("x (h)")
        ax.set_ylabel(ylab)
        ax.set_aspect("equal")
        ax.set_title(title)
    side.legend(loc="upper right", markerscale=4)
    return fig


def plot_contact_angle_fit(drop, base, result, ax=None):
    """x-z view of a drop with the fitted cap circle and the section tangents.

    Parameters
    ----------
    drop : numpy.ndarray, shape (N, 3)
        Whole drop positions, h.
    base : float
        Surface plane, h.
    result : dict
        From :func:`pfsph.analysis.contact_angle.measure_contact_angle`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _axes(ax)
    cap = result["cap"]
    cx, cy, cz = cap["center"]
    sel = np.abs(drop[:, 1] - cy) < 0.5
    ax.scatter(drop[sel, 0], drop[sel, 2], s=3, c=TYPE_COLORS[FLUID_TYPE], lw=0, label="drop (|y - y_c| < 0.5 h)")
    phi = np.linspace(0, 2 * np.pi, 400)
    x = cx + cap["radius"] * np.cos(phi)
    z = cz + cap["radius"] * np.sin(phi)
    keep = z >= base
    ax.plot(np.where(keep, x, np.nan), np.where(keep, z, np.nan), "k-", lw=1,
            label=f"cap fit {result['theta_cap']:.1f} deg")
    ax.axhline(base, color="0.4", lw=1)
    sec = result["sections"]
    for d, th, rc in zip(sec["directions"], sec["theta"], sec["contact_radius"]):
        if d % 180 != 0:
            continue
        side = 1 if d == 0 else -1
        x0 = cx + side * rc
        t = np.radians(th)
        length = 1.5
        ax.plot([x0, x0 - side * length * np.cos(t)], [base, base + length * np.sin(t)], "r-", lw=1.5)
        ax.annotate(f"{th:.1f}", (x0, base), xytext=(x0 + side * 0.5, base + 0.3), color="r")
    ax.set_xlabel("x (h)")
    ax.set_ylabel("z (h)")
    ax.set_aspect("equal")
    ax.legend(loc="upper right")
    return fig


def plot_series(x, ys, labels, xlabel, ylabel, ax=None):
    """Several curves over a common x (e.g. front/rear/com against time)."""
    fig, ax = _axes(ax)
    for y, lab in zip(ys, labels):
        ax.plot(x, y, label=lab)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend()
    return fig


def _points_and_curve(ax, x, y, curve, xlabel, ylabel, label="drops", yerr=None):
    """Measured points (with optional error bars) and a model curve ``(xs, ys, label)`` or None."""
    fig, ax = _axes(ax)
    ax.errorbar(x, y, yerr=yerr, fmt="o", label=label)
    if curve is not None:
        xs, ys, curve_label = curve
        ax.plot(xs, ys, "k-", label=curve_label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend()
    return fig


def plot_podgorski(bo_sin_alpha, ca, fit=None, ax=None):
    """Ca against Bo sin(alpha) with the eq. 31 fit line (Fig. 9 of the paper).

    ``fit`` is the result of :func:`pfsph.analysis.dimensionless.fit_podgorski`.
    """
    curve = None
    if fit is not None:
        xs = np.linspace(0, np.max(bo_sin_alpha) * 1.05, 50)
        curve = (xs, fit["gamma"] * xs - fit["delta_theta"], f"gamma = {fit['gamma']:.3g} +- {fit['gamma_err']:.2g}")
    return _points_and_curve(ax, bo_sin_alpha, ca, curve, "Bo sin(alpha)", "Ca")


def plot_elsherbini(bo_prime, ratio, ratio_err=None, ax=None):
    """theta_min/theta_max against Bo' with the ElSherbini-Jacobi curve, eq. 28 (Fig. 7)."""
    xs = np.linspace(0, 3, 100)
    return _points_and_curve(ax, bo_prime, ratio, (xs, elsherbini_jacobi_ratio(xs), "eq. 28"), "Bo'",
                             "theta_min / theta_max", label="simulation", yerr=ratio_err)


def plot_surface_tension(radii, pressures, fit=None, ax=None):
    """Delta P against 1/R with the Young-Laplace slope (Fig. 2); R in h, Delta P in pressure units.

    ``fit`` is the result of :func:`pfsph.analysis.surface_tension.sigma_from_drops`.
    """
    inv = 1.0 / np.asarray(radii, dtype=float)
    curve = None
    if fit is not None:
        xs = np.linspace(0, inv.max() * 1.05, 50)
        curve = (xs, 2 * fit["sigma"] * xs + fit["intercept"], f"sigma = {fit['sigma']:.3g}")
    return _points_and_curve(ax, inv, pressures, curve, "1/R (1/h)", "Delta P")


def plot_error_cost(cost, error, labels=None, front=None, default=None, label=None, estimated=(), color=None,
                    ax=None):
    """Error against cost of one sequence of runs, log-log, with its Pareto front.

    Parameters
    ----------
    cost, error : array_like
        Cost (core-seconds) and error bound of each run, in the order of the knob; NaN errors are not drawn.
    labels : sequence of str, optional
        The setting of each run ("R = 2 h"), written beside its point.
    front : sequence of int, optional
        Indices of the Pareto front (:func:`pfsph.convergence.pareto_front`), drawn as a solid line.
    default : int, optional
        Index of the default setting, marked with a star.
    label : str, optional
        Legend entry of the sequence.
    estimated : sequence of int, optional
        Runs whose error is an estimate, not a difference (the finest run of a sequence without an
        asymptotic order): open markers.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _axes(ax)
    cost = np.asarray(cost, dtype=float)
    error = np.asarray(error, dtype=float)
    line, = ax.plot(cost, error, ":", color=color, lw=0.8)
    color = line.get_color()
    filled = [k for k in range(len(cost)) if k not in set(estimated)]
    ax.plot(cost[filled], error[filled], "o", color=color, ms=5, label=label)
    if len(estimated):
        ax.plot(cost[list(estimated)], error[list(estimated)], "o", mfc="none", color=color, ms=6)
    if front:
        ax.plot(cost[list(front)], error[list(front)], "-", color=color, lw=1.5, alpha=0.6)
    if default is not None and np.isfinite(error[default]):
        ax.plot([cost[default]], [error[default]], "*", color=color, mec="k", ms=13, zorder=5)
    for k, text in enumerate(labels or []):
        if np.isfinite(error[k]) and np.isfinite(cost[k]):
            ax.annotate(text, (cost[k], error[k]), xytext=(3, 3), textcoords="offset points", fontsize=5,
                        color=color)
    ax.set_xscale("log")
    ax.set_yscale("log")
    return fig


#: colour of each class of the stability map (pfsph.stability)
STABILITY_COLORS = {"stable": "tab:green", "inaccurate": "tab:orange", "failed": "tab:red"}


def plot_stability_map(x, y, status, xlabel, ylabel, ax=None, logx=False, logy=False):
    """The stability map: one point per run in a plane of two knobs, one colour per class.

    Parameters
    ----------
    x, y : array_like
        The two knobs of each run.
    status : sequence of str
        ``stable``, ``inaccurate`` or ``failed`` (:func:`pfsph.stability.classify_run`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _axes(ax)
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    status = np.asarray(status, dtype=object)
    unknown = sorted(set(status.tolist()) - set(STABILITY_COLORS))
    if unknown:
        raise ValueError(f"unknown stability classes {unknown}: use {', '.join(STABILITY_COLORS)}")
    for cls, colour in STABILITY_COLORS.items():
        sel = status == cls
        if sel.any():
            ax.scatter(x[sel], y[sel], c=colour, s=40, marker={"failed": "X"}.get(cls, "o"),
                       label=f"{cls} ({int(sel.sum())})", edgecolors="k", linewidths=0.4)
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    return fig


def plot_film_stability(rows, frames=(), title=None, threshold=None):
    """The film-stability map (Fig. 12 as a map) and the covered fraction of every film against time.

    Parameters
    ----------
    rows : sequence of dict
        Rows of a film-stability table (:mod:`pfsph.calibration.film_stability`): ``name``, ``s_sf``,
        ``thickness``, ``verdict`` (``stable`` or ``broken``), ``breakup_after``, ``covered_min``,
        ``leak_max``, ``high_fraction_last`` (fluid piled up above the second layer), ``theta0`` (the paper's
        angle, or empty), ``paper`` (its statement, ``broken`` or ``-``).
    frames : sequence of dict, optional
        Frame rows (``run``, ``t_free``, ``covered``) for the right panel.
    title : str, optional
    threshold : float, optional
        Covered fraction below which a frame is broken (default the classifier's).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    from .analysis.film_stability import COVERED_THRESHOLD

    threshold = COVERED_THRESHOLD if threshold is None else threshold
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13.5, 4.8), constrained_layout=True)
    ssf = sorted({float(r["s_sf"]) for r in rows})
    ts = sorted({float(r["thickness"]) for r in rows})
    col = {s: i for i, s in enumerate(ssf)}
    theta = {float(r["s_sf"]): r.get("theta0") for r in rows}
    paper = [col[s] for s in ssf if any(r.get("paper") == "broken" and float(r["s_sf"]) == s for r in rows)]
    if paper:
        ax.axvspan(min(paper) - 0.5, max(paper) + 0.5, color="tab:red", alpha=0.08, lw=0)
        ax.text(np.mean(paper), max(ts) + 0.075, "paper: films break up (θ0 ≥ 60°, Fig. 12)", ha="center",
                fontsize=8, color="tab:red")
    rest = [col[s] for s in ssf if col[s] not in paper]
    if rest:
        ax.text(np.mean(rest), max(ts) + 0.075, "no calibrated angle (< 60°, leaky wall);\n"
                "paper: films stay at 25-40°", ha="center", fontsize=7, color="0.3")
    for r in rows:
        x, y = col[float(r["s_sf"])], float(r["thickness"])
        broken = r.get("verdict") == "broken"
        ax.scatter([x], [y], s=110, marker="X" if broken else "o", c="tab:red" if broken else "tab:green",
                   edgecolors="k", linewidths=0.5, zorder=3)
        if broken and r.get("breakup_after") not in ("", None):
            note = f"t_b = {float(r['breakup_after']):.3g}"
        else:
            note = f"covered ≥ {float(r['covered_min']):.2f}" if r.get("covered_min") not in ("", None) else ""
        high = float(r.get("high_fraction_last") or 0)
        if not broken and high > 0.02:  # the wall stays wet, but fluid has piled up on it
            note += f"\npiled up {100 * high:.0f} %"
        leak = int(float(r.get("leak_max") or 0))
        if leak:
            note += f"\nleak {leak}"
        ax.annotate(note, (x, y), xytext=(9, -3), textcoords="offset points", fontsize=7, va="top")
    ax.set_xticks(range(len(ssf)))
    ax.set_xticklabels([f"{s:g}\n" + (f"θ0 = {float(theta[s]):g}°" if theta[s] not in ("", None) else "θ0: –")
                        for s in ssf])
    ax.set_xlim(-0.5, len(ssf) - 0.5)
    ax.set_yticks(ts)
    ax.set_ylim(min(ts) - 0.08, max(ts) + 0.16)
    ax.set_xlabel("s_sf (calibrated θ0)")
    ax.set_ylabel("film thickness T / h (mass-equivalent)")
    ax.scatter([], [], marker="o", c="tab:green", edgecolors="k", label="stable")
    ax.scatter([], [], marker="X", c="tab:red", edgecolors="k", label="broken (t_b: breakup after the free start)")
    ax.legend(fontsize=7, loc="lower left")
    styles = {t: ls for t, ls in zip(ts, ("-", "--", ":", "-."))}
    cmap = plt.get_cmap("viridis")
    runs = {r["name"]: r for r in rows}
    for name, r in runs.items():
        pts = [(float(f["t_free"]), float(f["covered"])) for f in frames if f.get("run") == name]
        if not pts:
            continue
        t, c = np.array(pts).T
        k = col[float(r["s_sf"])]
        bx.plot(t, c, ls=styles[float(r["thickness"])], color=cmap(k / max(1, len(ssf) - 1)), lw=1.2,
                label=f"s_sf {float(r['s_sf']):g}, T {float(r['thickness']):g}")
    bx.axhline(threshold, color="0.4", ls="--", lw=0.8)
    bx.text(0.0, threshold, f" threshold {threshold:g}", va="bottom", fontsize=7, color="0.3")
    bx.set_xlabel("time since the free start (model units)")
    bx.set_ylabel("covered fraction of the wall")
    bx.set_ylim(-0.02, 1.05)
    if bx.lines:
        bx.legend(fontsize=6, ncol=1, loc="center left", bbox_to_anchor=(1.01, 0.5))
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
