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
        ax.plot(cost[list(front)], error[list(front)], "-", color=color, lw=1.6, alpha=0.6)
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
