"""Contact angles of sessile and sliding drops, two independent methods.

(a) **Spherical cap** (:func:`cap_fit`): the outermost drop particles above the
    wall (one per equal-area solid-angle bin about the current centre) are
    fitted by a sphere of centre ``c`` and radius ``R``; the angle follows from
    ``cos(theta) = (z_base - c_z) / R``.
(b) **Cross-sections** (:func:`section_angles`), the paper's method (section
    3.2): slabs through the drop centre along directions ``psi``; in each the
    particle hull (outermost particle per angular bin about the base centre) is
    fitted near the wall by a third-order polynomial, in a frame aligned with the
    local hull direction, and the angle of its tangent at the contact line
    (where the polynomial meets the surface plane) is measured through the
    liquid.  Each side collects the particles of a sector about the drop axis
    (default: the four quadrants about +x, -x, +y, -y) to average particle
    noise.  Two orthogonal sections give the paper's four values and their
    mean; more sections sample the perimeter for ``theta_max`` / ``theta_min``.

The surface plane lies ``base_offset`` above the top wall layer (default half
the particle spacing, ``0.5 n**(-1/3)``).  Gravity of an inclined wall points
along +x (eq. 23): the +x side is the advancing (downhill) front, -x the
receding rear.  Angles are in degrees.
"""

import numpy as np
from numpy.polynomial import Polynomial
from scipy.optimize import least_squares
from scipy.spatial import ConvexHull

from ..errors import DropNotOnWallError, FitError, ParameterError
from ..params import FLUID_TYPE, NUMBER_DENSITY, spacing
from . import drop as dropmod
from .base import DropAnalysis, PerFrame


#: Aspect ratio height / contact radius above which profiles are fitted as radius(height):
#: that of a 65 deg cap, tan(65 deg / 2).
STEEP_ASPECT = float(np.tan(np.radians(32.5)))


def _sphere_algebraic(p):
    a = np.column_stack([2 * p, np.ones(len(p))])
    b = np.einsum("ij,ij->i", p, p)
    sol, *_ = np.linalg.lstsq(a, b, rcond=None)
    c = sol[:3]
    r2 = sol[3] + c @ c
    if r2 <= 0:
        raise FitError("the sphere fit of the drop surface failed (negative radius squared)")
    return c, np.sqrt(r2)


def _outermost_by_solid_angle(p, c, bin_area):
    d = p - c
    r = np.linalg.norm(d, axis=1)
    cos_pol = d[:, 2] / np.maximum(r, 1e-12)
    azi = np.arctan2(d[:, 1], d[:, 0])
    rmax = np.percentile(r, 95)
    lo, hi = cos_pol.min(), cos_pol.max()
    n_total = max(8, int(2 * np.pi * rmax**2 * (hi - lo) / bin_area))
    n_pol = max(2, int(np.sqrt(n_total / (2 * np.pi) * max(hi - lo, 1e-3))))
    n_azi = max(4, n_total // n_pol)
    ip = np.minimum(((cos_pol - lo) / max(hi - lo, 1e-12) * n_pol).astype(int), n_pol - 1)
    ia = np.minimum(((azi + np.pi) / (2 * np.pi) * n_azi).astype(int), n_azi - 1)
    key = ip * n_azi + ia
    order = np.lexsort((-r, key))
    first = np.ones(len(order), bool)
    first[1:] = key[order][1:] != key[order][:-1]
    return p[order[first]]


def cap_fit(drop, base, min_height=0.5, bin_area=0.5, iterations=3):
    """Contact angle from a spherical-cap fit of the free-surface particles.

    Parameters
    ----------
    drop : numpy.ndarray, shape (N, 3)
        Drop particle positions, whole (not split by periodic boundaries), h.
    base : float
        Height of the solid surface plane, h.
    min_height : float, optional
        Ignore particles lower than this above the base (the wall disturbs the
        wedge), h; reduced to 30 % of the drop height for flat drops.
    bin_area : float, optional
        Surface area per outermost-particle bin, h^2.
    iterations : int, optional
        Rounds of (select outermost particles, refit).

    Returns
    -------
    dict
        ``theta`` and ``theta_err`` (deg, error from the fit covariance),
        ``center`` (h), ``radius`` (h), ``base_radius`` (h), ``n_points``,
        ``rms_residual`` (h).
    """
    drop = np.asarray(drop, dtype=float)
    height = drop[:, 2].max() - base
    cut = base + min(min_height, 0.3 * height)
    upper = drop[drop[:, 2] >= cut]
    if len(upper) < 10:
        raise FitError(f"only {len(upper)} drop particles above {cut:.3f} h: too few for a cap fit")
    hull = ConvexHull(upper)
    pts = upper[hull.vertices]
    c, r = _sphere_algebraic(pts)
    res = None
    for _ in range(iterations):
        # directions whose rays leave the drop through the cut plane, not the free surface, are skipped
        d = upper - c
        rim = (cut - c[2]) / r
        on_cap = d[:, 2] / np.maximum(np.linalg.norm(d, axis=1), 1e-12) >= min(rim + 0.05, 0.95)
        pts = _outermost_by_solid_angle(upper[on_cap], c, bin_area)
        if len(pts) < 6:
            raise FitError(f"only {len(pts)} surface points for the cap fit")
        res = least_squares(lambda q: np.linalg.norm(pts - q[:3], axis=1) - q[3], np.r_[c, r])
        c, r = res.x[:3], abs(res.x[3])
    u = (base - c[2]) / r
    if abs(u) >= 1:
        raise DropNotOnWallError(
            f"the fitted sphere (centre z = {c[2]:.3f} h, R = {r:.3f} h) does not cut the wall plane z = {base:.3f} h"
        )
    theta = np.degrees(np.arccos(u))
    dof = max(1, len(pts) - 4)
    s2 = float(np.sum(res.fun**2) / dof)
    jac = res.jac
    try:
        cov = np.linalg.inv(jac.T @ jac) * s2
    except np.linalg.LinAlgError:
        cov = np.full((4, 4), np.nan)
    g = np.zeros(4)
    denom = r * np.sqrt(1 - u * u)
    g[2] = 1.0 / denom
    g[3] = u / denom
    theta_err = float(np.degrees(np.sqrt(max(g @ cov @ g, 0.0))))
    return {
        "theta": float(theta),
        "theta_err": theta_err,
        "center": c.tolist(),
        "radius": float(r),
        "base_radius": float(r * np.sqrt(1 - u * u)),
        "n_points": int(len(pts)),
        "rms_residual": float(np.sqrt(np.mean(res.fun**2))),
    }


def _profile(coord, value, lo, hi, resolution, top_k):
    """Outermost ``value`` per ``coord`` bin (mean of the ``top_k`` largest).

    Bins have equal width close to ``resolution`` and tile ``[lo, hi]``
    exactly, so no partial bin biases the ends; bins with fewer than
    ``top_k`` particles are skipped.
    """
    nb = max(1, int(round((hi - lo) / resolution)))
    width = (hi - lo) / nb
    inside = (coord >= lo) & (coord <= hi)
    coord, value = coord[inside], value[inside]
    ib = np.minimum(((coord - lo) / width).astype(int), nb - 1)
    order = np.lexsort((-value, ib))
    ibs = ib[order]
    start = np.r_[0, np.flatnonzero(np.diff(ibs)) + 1] if ibs.size else np.empty(0, int)
    stop = np.r_[start[1:], len(order)]
    c_out, v_out = [], []
    for a, b in zip(start, stop):
        if b - a < top_k:
            continue
        c_out.append(coord[order[a:a + top_k]].mean())
        v_out.append(value[order[a:a + top_k]].mean())
    return np.asarray(c_out), np.asarray(v_out)


def _side_angle(rho, w, steep, fit_height, fit_length, resolution, top_k):
    """Tangent angle at the contact line of one side of a section, and the contact radius.

    ``steep``: fit the hull as rho(w) (outermost radius per height bin), good
    from ~60 deg up; otherwise as w(rho) (top surface height per radial bin).
    """
    if steep:
        wc, rc = _profile(w, rho, 0.0, fit_height, resolution, top_k)
        if wc.size < 5:
            raise FitError(f"only {wc.size} hull points within {fit_height:.2f} h of the wall in a section")
        poly = Polynomial.fit(wc, rc, 3).convert()
        slope = poly.deriv()(0.0)
        return float(90.0 + np.degrees(np.arctan(slope))), float(poly(0.0))
    rmax = rho.max()
    rc, wc = _profile(rho, w, rmax - fit_length, rmax, resolution, top_k)
    if rc.size < 5:
        raise FitError(f"only {rc.size} hull points within {fit_length:.2f} h of the contact line in a section")
    poly = Polynomial.fit(rc, wc, 3).convert()
    roots = poly.roots()
    roots = roots[np.abs(roots.imag) < 1e-9].real
    if roots.size == 0:
        raise FitError("the hull polynomial does not reach the wall plane")
    r_star = roots[np.argmin(np.abs(roots - rmax))]
    slope = poly.deriv()(r_star)
    return float(np.degrees(np.arctan(-slope)) % 180.0), float(r_star)


def section_angles(drop, base, directions_deg=(0.0, 90.0), half_width_deg=45.0, fit_height=None,
                   fit_length=None, resolution=0.2, top_k=3, steep=None, center=None):
    """Contact angles from cross-sections through the drop (the paper's method).

    Each section ``psi`` gives two profiles, on its ``psi`` and ``psi + 180``
    sides.  A side's profile collects the particles within ``half_width_deg``
    of its direction about the drop axis and uses their horizontal distance
    ``rho`` from the axis, so that the profile is the drop's meridian without
    the shrinkage an off-axis slab would bring.

    Parameters
    ----------
    drop : numpy.ndarray, shape (N, 3)
        Drop particle positions, whole, h.
    base : float
        Height of the solid surface plane, h.
    directions_deg : sequence of float, optional
        Section directions psi in the x-y plane, degrees.  Default: the paper's
        two orthogonal sections (x and y).
    half_width_deg : float, optional
        Half opening of each side's sector, degrees.
    fit_height : float, optional
        For steep profiles, hull points up to this height above the base enter
        the cubic fit, h (default: ``min(2.5, 0.6 * drop height)``).
    fit_length : float, optional
        For flat profiles, hull points within this distance of the outermost
        particle enter the cubic fit, h (default: ``min(3.0, 0.6 * rho_max)``).
    resolution : float, optional
        Bin width of the hull profile, h.
    top_k : int, optional
        The hull point of a bin is the mean of its ``top_k`` outermost particles.
    steep : bool, optional
        Fit the hull as radius of height (True, for angles above ~60 deg) or as
        height of radius (False); default: decided from the drop's aspect ratio
        ``height / contact radius`` (steep when above ``tan(32.5 deg)``, i.e.
        for caps above 65 deg).
    center : array_like, optional
        x, y of the section axis (default: centroid of the lowest particle layer).

    Returns
    -------
    dict
        ``directions`` (deg, per side: psi, psi + 180, ...), ``theta`` (deg, per
        side), ``contact_radius`` (h, contact point from the axis), ``mean``,
        ``std`` (deg), ``steep``.
    """
    drop = np.asarray(drop, dtype=float)
    w_all = drop[:, 2] - base
    if center is None:
        low = w_all <= np.percentile(w_all, 10)
        c = drop[low, :2].mean(axis=0)
    else:
        c = np.asarray(center, float)[:2]
    height = w_all.max()
    fh = min(2.5, 0.6 * height) if fit_height is None else float(fit_height)
    rel = drop[:, :2] - c
    azi = np.degrees(np.arctan2(rel[:, 1], rel[:, 0]))
    rho_all = np.hypot(rel[:, 0], rel[:, 1])
    base_radius = np.percentile(rho_all[w_all <= 0.5], 98) if np.any(w_all <= 0.5) else rho_all.max()
    is_steep = (height / max(base_radius, 1e-9) > STEEP_ASPECT) if steep is None else bool(steep)
    dirs, thetas, radii = [], [], []
    for psi in directions_deg:
        for ang in (psi, psi + 180.0):
            dphi = (azi - ang + 180.0) % 360.0 - 180.0
            sel = (np.abs(dphi) <= half_width_deg) & (w_all >= 0)
            if np.count_nonzero(sel) < 20:
                raise FitError(f"only {np.count_nonzero(sel)} particles in the section side at {ang:g} deg")
            rs, ws = rho_all[sel], w_all[sel]
            fl = min(3.0, 0.6 * rs.max()) if fit_length is None else float(fit_length)
            th, cr = _side_angle(rs, ws, is_steep, fh, fl, resolution, top_k)
            dirs.append(float(np.mod(ang, 360.0)))
            thetas.append(th)
            radii.append(cr)
    thetas = np.asarray(thetas)
    return {
        "directions": dirs,
        "theta": thetas.tolist(),
        "contact_radius": radii,
        "mean": float(thetas.mean()),
        "std": float(thetas.std(ddof=1)) if thetas.size > 1 else 0.0,
        "steep": bool(is_steep),
    }


def measure_contact_angle(fluid, wall, lengths, density=NUMBER_DENSITY, base_offset=None, cluster_cutoff=0.6,
                          film_height=None, contact_tolerance=1.0, perimeter_sections=4, downhill_deg=0.0,
                          cap_options=None, section_options=None):
    """Both contact-angle methods on one configuration.

    Parameters
    ----------
    fluid, wall : numpy.ndarray, shape (N, 3), or MDAnalysis.AtomGroup
        Fluid and wall particle positions (box from the origin; an AtomGroup gives
        those of the current frame), h.
    lengths : array_like
        Box lengths, h (x, y periodic).
    density : float, optional
        Number density, 1/h^3, for the default ``base_offset``.
    base_offset : float, optional
        Solid surface plane above the top wall layer, h (default ``0.5 n**(-1/3)``).
    cluster_cutoff : float, optional
        Linking distance of the main-drop cluster, h.
    film_height : float, optional
        Remove film joined to the drop, h (see :func:`pfsph.analysis.drop.select_drop`).
    contact_tolerance : float, optional
        Largest gap between drop and surface before :class:`DropNotOnWallError`, h.
    perimeter_sections : int, optional
        Sections around the perimeter (each gives 2 angles) for theta_max/theta_min.
    downhill_deg : float, optional
        Direction of the gravity's wall-parallel component in the x-y plane,
        degrees (0 = +x, the convention of eq. 23).
    cap_options, section_options : dict, optional
        Passed to :func:`cap_fit` and :func:`section_angles`.

    Returns
    -------
    dict
        ``theta_cap``, ``theta_cap_err``, ``theta_sections`` (the four values of
        the x and y sections, order +x, -x, +y, -y), ``theta_mean``,
        ``theta_std``, ``theta_advancing`` (downhill side), ``theta_receding``
        (uphill side), ``theta_max``, ``theta_min`` (over the perimeter),
        ``base``, ``n_drop``, plus the raw ``cap`` and ``sections`` results.
    """
    if len(fluid) == 0:
        raise ParameterError(f"the frame has no fluid particles (type {FLUID_TYPE})")
    drop = dropmod.main_drop(fluid, lengths, wall=wall, cutoff=cluster_cutoff, film_height=film_height)
    offset = 0.5 * spacing(density) if base_offset is None else float(base_offset)
    base = drop.wall_top + offset
    pts = drop.positions
    dropmod.check_on_wall(pts, base, contact_tolerance)
    cap = cap_fit(pts, base, **(cap_options or {}))
    sec = section_angles(pts, base, (downhill_deg, downhill_deg + 90.0), **(section_options or {}))
    k = max(2, int(perimeter_sections))
    per_opts = dict(section_options or {})
    per_opts.setdefault("half_width_deg", 90.0 / k)
    per = section_angles(pts, base, downhill_deg + np.arange(k) * 180.0 / k, **per_opts)
    th = np.asarray(sec["theta"])
    return {
        "theta_cap": cap["theta"],
        "theta_cap_err": cap["theta_err"],
        "theta_sections": th.tolist(),
        "theta_mean": float(th.mean()),
        "theta_std": float(th.std(ddof=1)),
        "theta_advancing": float(th[0]),
        "theta_receding": float(th[1]),
        "theta_max": float(max(per["theta"])),
        "theta_min": float(min(per["theta"])),
        "base": float(base),
        "n_drop": int(len(pts)),
        "cap": cap,
        "sections": sec,
        "perimeter": per,
    }


#: the per-frame angles (degrees) that :class:`ContactAngle` sums up over frames (mean, std)
SUMMARY_ANGLES = ("theta_cap", "theta_mean", "theta_advancing", "theta_receding", "theta_max", "theta_min")


class ContactAngle(DropAnalysis):
    """Contact angles of the main drop in every frame of a dump trajectory.

    Parameters
    ----------
    atoms, fluid, wall, verbose
        The trajectory (Universe or AtomGroup), fluid and wall (AtomGroups or selection
        strings, default ``"type 1"``, ``"type 2"``) and the progress bar, as for
        :class:`~pfsph.analysis.base.DropAnalysis`.
    **options
        Keyword arguments of :func:`measure_contact_angle` (``density`` in 1/h^3,
        ``base_offset``, ``cluster_cutoff``, ``film_height`` in h, ``downhill_deg``, ...).

    Attributes
    ----------
    results.theta_cap, results.theta_cap_err, results.theta_mean, results.theta_std : numpy.ndarray, shape (n_frames,)
        Cap-fit angle and its fit error, mean and standard deviation of the four
        section angles, degrees.
    results.theta_advancing, results.theta_receding, results.theta_max, results.theta_min : numpy.ndarray
        Downhill and uphill section angles, largest and smallest over the perimeter, degrees.
    results.base : numpy.ndarray
        Height of the surface plane, h.
    results.n_drop : numpy.ndarray of int
        Particles in the main drop.
    results.theta_sections : numpy.ndarray, shape (n_frames, 4)
        The four section angles, order +x, -x, +y, -y about ``downhill_deg``, degrees.
    results.summary : dict
        ``{name: {"mean": ..., "std": ...}}`` over frames of each angle of :data:`SUMMARY_ANGLES`, the
        ``last`` frame's angles and its ``last_sections``, degrees (and ``frames``, ``units``).

    Frame indices and times are ``self.frames`` and ``self.times``.
    """

    UNITS = "degrees"
    PER_FRAME = tuple(PerFrame(name) for name in (
        "theta_cap", "theta_cap_err", "theta_mean", "theta_std", "theta_advancing", "theta_receding",
        "theta_max", "theta_min", "base")) + (
        PerFrame("n_drop", int), PerFrame("theta_sections", float, tuple(f"theta_section_{j}" for j in range(4))))

    def __init__(self, atoms, fluid=dropmod.FLUID_SELECTION, wall=dropmod.WALL_SELECTION, *, verbose=False,
                 **options):
        super().__init__(atoms, fluid, wall, wall_required=True, verbose=verbose)
        self._options = options

    def _single_frame(self):
        self._store(measure_contact_angle(self.fluid, self.wall, self._ts.dimensions[:3], **self._options))

    def _summary(self):
        r = self.results
        return {**{key: {"mean": float(np.mean(r[key])), "std": float(np.std(r[key]))} for key in SUMMARY_ANGLES},
                "last": {k: r[k][-1] for k in ("theta_cap", "theta_cap_err", "theta_mean", "theta_std",
                                               "theta_advancing", "theta_receding", "theta_max", "theta_min")},
                "last_sections": r.theta_sections[-1]}
