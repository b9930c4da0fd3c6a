"""Plot helpers (matplotlib) for pfsph scenes and measurements; computing lives elsewhere.

Every function draws into given axes (or new ones) and returns the figure, so
campaign scripts can compose panels.  Lengths are in h.
"""

import numpy as np

from .analysis.dimensionless import elsherbini_jacobi_ratio

TYPE_COLORS = {1: "tab:blue", 2: "0.55"}
TYPE_LABELS = {1: "fluid", 2: "wall"}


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
        Atom types (1 fluid, 2 wall).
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
        if t == 2 and idx.size > max_wall:
            idx = rng.choice(idx, max_wall, replace=False)
        p = positions[idx]
        kw = dict(s=size, c=TYPE_COLORS.get(t, "k"), label=TYPE_LABELS.get(t, f"type {t}"), lw=0)
        side.scatter(p[:, 0], p[:, 2], **kw)
        if t != 2:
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
    ax.scatter(drop[sel, 0], drop[sel, 2], s=3, c=TYPE_COLORS[1], lw=0, label="drop (|y - y_c| < 0.5 h)")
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


def plot_podgorski(bo_sin_alpha, ca, fit=None, ax=None):
    """Ca against Bo sin(alpha) with the eq. 31 fit line (Fig. 9 of the paper)."""
    fig, ax = _axes(ax)
    ax.plot(bo_sin_alpha, ca, "o", label="drops")
    if fit is not None:
        xs = np.linspace(0, np.max(bo_sin_alpha) * 1.05, 50)
        ax.plot(xs, fit["gamma"] * xs - fit["delta_theta"], "k-",
                label=f"gamma = {fit['gamma']:.3g} +- {fit['gamma_err']:.2g}")
    ax.set_xlabel("Bo sin(alpha)")
    ax.set_ylabel("Ca")
    ax.legend()
    return fig


def plot_elsherbini(bo_prime, ratio, ratio_err=None, ax=None):
    """theta_min/theta_max against Bo' with the ElSherbini-Jacobi curve, eq. 28 (Fig. 7)."""
    fig, ax = _axes(ax)
    ax.errorbar(bo_prime, ratio, yerr=ratio_err, fmt="o", label="simulation")
    xs = np.linspace(0, 3, 100)
    ax.plot(xs, elsherbini_jacobi_ratio(xs), "k-", label="eq. 28")
    ax.set_xlabel("Bo'")
    ax.set_ylabel("theta_min / theta_max")
    ax.legend()
    return fig


def plot_surface_tension(radii, pressures, fit=None, ax=None):
    """Delta P against 1/R with the Young-Laplace slope (Fig. 2)."""
    fig, ax = _axes(ax)
    inv = 1.0 / np.asarray(radii, dtype=float)
    ax.plot(inv, pressures, "o", label="drops")
    if fit is not None:
        xs = np.linspace(0, inv.max() * 1.05, 50)
        ax.plot(xs, 2 * fit["sigma"] * xs + fit["intercept"], "k-", label=f"sigma = {fit['sigma']:.3g}")
    ax.set_xlabel("1/R (1/h)")
    ax.set_ylabel("Delta P")
    ax.legend()
    return fig
