"""Structure and mobility of fluid at rest: is it a liquid?

Three measurements of the particle configuration, each a function on arrays and an
:class:`~pfsph.analysis.base.DropAnalysis` over a trajectory:

* the radial distribution function g(r) (:func:`rdf`, :class:`Structure`): pairs counted in
  shells of width ``dr`` around the centre particles, divided by the ideal-gas count
  ``n 4 pi r^2 dr`` at the number density ``n`` of the neighbours;
* the Steinhardt bond-orientational order (:func:`steinhardt`, :class:`Structure`)

      q_lm(i) = (1/N_b(i)) sum_j Y_lm(r_ij / |r_ij|),    q_l(i) = sqrt(4 pi/(2l+1) sum_m |q_lm(i)|^2)

  over the N_b(i) neighbours j within ``cutoff`` (the first minimum of g(r)): 0.575 (q6) and
  0.191 (q4) in a perfect fcc crystal with its 12 nearest neighbours, about 1/sqrt(N_b) for
  random neighbours;
* particle pairing (:func:`nearest_neighbour`, :class:`Pairing`): the nearest-neighbour distances
  against the lattice spacing n^(-1/3), the signature of tensile clumping;
* the mean-square displacement of unwrapped positions (:func:`msd`, :class:`RestMSD`),
  averaged over particles and time origins, the centre-of-mass drift removed; the diffusion
  coefficient D = slope/6 of a straight-line fit (:func:`diffusion`), or a plateau.

Periodic boxes are orthorhombic (tilt 0; cKDTree's periodic distances); ``box=None`` means an
open configuration (a drop).  :func:`surface_depth` gives each particle's distance from the
convex hull of the fluid, to select a drop's interior.  Lengths in h, times in model units.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, cKDTree
from scipy.special import sph_harm_y

from ..errors import ParameterError
from ..params import NUMBER_DENSITY
from .base import DropAnalysis, PerFrame
from .drop import FLUID_SELECTION, select_atoms

#: Steinhardt q4, q6 of a perfect fcc crystal with its 12 nearest neighbours.
FCC_Q4 = 0.19094
FCC_Q6 = 0.57452


def _box_lengths(box):
    """Orthorhombic periodic box edges from None, 3 lengths or an MDAnalysis 6-vector."""
    if box is None:
        return None
    box = np.asarray(box, dtype=float)
    if box.shape == (6,):
        if not np.allclose(box[3:], 90.0):
            raise ParameterError(f"periodic distances need an orthorhombic box (angles 90), got angles {box[3:]}")
        box = box[:3]
    if box.shape != (3,) or np.any(box <= 0):
        raise ParameterError(f"box must be 3 positive edge lengths, got {box!r}")
    return box


def _tree(positions, box):
    """cKDTree of positions, periodic (wrapped into [0, L)) when ``box`` is given."""
    positions = np.asarray(positions, dtype=float)
    if box is None:
        return cKDTree(positions), positions
    wrapped = np.mod(positions, box)
    wrapped[wrapped >= box] = 0.0  # mod can round up to L
    return cKDTree(wrapped, boxsize=box), wrapped


def rdf(centres, neighbours=None, box=None, r_max=1.0, dr=0.02, density=None):
    """Radial distribution function of ``neighbours`` around ``centres``.

    Parameters
    ----------
    centres : (N, 3) array
        Positions whose surroundings are counted [h].
    neighbours : (M, 3) array, optional
        Positions counted (default: the centres; a particle is never its own neighbour).
    box : None or 3 floats or MDAnalysis box
        Periodic orthorhombic box [h]; None: open configuration (then give ``density``).
    r_max, dr : float
        Largest distance and bin width [h]; ``r_max`` at most half the shortest box edge.
    density : float, optional
        Number density of the neighbours [h^-3]; default M / box volume.

    Returns
    -------
    r : (n_bins,) array
        Bin centres [h].
    g : (n_bins,) array
        g(r), 1 for an ideal gas.
    """
    box = _box_lengths(box)
    if not (r_max > 0 and 0 < dr < r_max):
        raise ParameterError(f"need 0 < dr < r_max, got dr = {dr!r}, r_max = {r_max!r}")
    if box is not None and r_max > 0.5 * box.min():
        raise ParameterError(f"r_max = {r_max} exceeds half the shortest box edge {box.min()}")
    same = neighbours is None
    neighbours = centres if same else neighbours
    if density is None:
        if box is None:
            raise ParameterError("an open configuration (box None) needs the neighbours' density")
        density = len(neighbours) / float(np.prod(box))
    tree_n, _ = _tree(neighbours, box)
    tree_c, _ = _tree(centres, box) if not same else (tree_n, None)
    edges = np.arange(0.0, r_max + 0.5 * dr, dr)
    # non-cumulative counts: element 0 holds the pairs at r <= 0 (a particle with itself), dropped
    counts = tree_c.count_neighbors(tree_n, edges, cumulative=False)[1:].astype(float)
    shell = 4.0 / 3.0 * np.pi * (edges[1:] ** 3 - edges[:-1] ** 3)
    g = counts / (len(centres) * density * shell)
    return 0.5 * (edges[1:] + edges[:-1]), g


def first_minimum(r, g, after=None):
    """Position of the first minimum of g(r) after its first (highest-before-it) peak.

    Parameters
    ----------
    r, g : arrays
        From :func:`rdf`.
    after : float, optional
        Look only at r > after [h].

    Returns
    -------
    r_peak, g_peak, r_min, g_min : float
    """
    r, g = np.asarray(r), np.asarray(g)
    start = 0 if after is None else int(np.searchsorted(r, after))
    ip = start + int(np.argmax(g[start:]))
    # first local minimum after the peak: where g starts to rise again
    rising = np.nonzero(np.diff(g[ip:]) > 0)[0]
    im = ip + (int(rising[0]) if len(rising) else len(g[ip:]) - 1)
    return float(r[ip]), float(g[ip]), float(r[im]), float(g[im])


def steinhardt(positions, box=None, cutoff=0.4, degrees=(4, 6), centres=None):
    """Steinhardt bond-orientational order q_l of each centre particle.

    Parameters
    ----------
    positions : (N, 3) array
        All particles [h].
    box : None or 3 floats or MDAnalysis box
        Periodic orthorhombic box [h]; None: open.
    cutoff : float
        Neighbour distance [h] (the first minimum of g(r)).
    degrees : tuple of int
        The l of each q_l.
    centres : array of int, optional
        Indices of the particles whose q_l is computed (default all).

    Returns
    -------
    q : (len(degrees), n_centres) array
        q_l per centre particle; NaN where a particle has no neighbour.
    n_b : (n_centres,) int array
        Neighbour count.
    """
    box = _box_lengths(box)
    tree, wrapped = _tree(positions, box)
    idx = np.arange(len(wrapped)) if centres is None else np.asarray(centres, dtype=int)
    pairs = tree.query_ball_point(wrapped[idx], cutoff)
    row = np.repeat(np.arange(len(idx)), [len(p) for p in pairs])
    col = np.concatenate([np.asarray(p, dtype=int) for p in pairs]) if len(row) else np.zeros(0, int)
    keep = col != idx[row]
    row, col = row[keep], col[keep]
    d = wrapped[col] - wrapped[idx[row]]
    if box is not None:
        d -= box * np.round(d / box)
    r = np.linalg.norm(d, axis=1)
    polar = np.arccos(np.clip(d[:, 2] / r, -1.0, 1.0))
    azimuth = np.arctan2(d[:, 1], d[:, 0])
    n_b = np.bincount(row, minlength=len(idx))
    q = np.full((len(degrees), len(idx)), np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        for k, l in enumerate(degrees):
            total = np.zeros(len(idx))
            for m in range(-l, l + 1):
                y = sph_harm_y(l, m, polar, azimuth)
                qlm = (np.bincount(row, y.real, len(idx)) + 1j * np.bincount(row, y.imag, len(idx))) / n_b
                total += np.abs(qlm) ** 2
            q[k] = np.sqrt(4.0 * np.pi / (2 * l + 1) * total)
    q[:, n_b == 0] = np.nan
    return q, n_b


def msd(unwrapped, remove_drift=True):
    """Mean-square displacement against lag, averaged over particles and time origins.

    Parameters
    ----------
    unwrapped : (n_frames, N, 3) array
        Unwrapped positions at equally spaced times [h].
    remove_drift : bool
        Subtract the centre-of-mass displacement of each frame.

    Returns
    -------
    (n_frames,) array
        MSD at lag 0, 1, ... frames [h^2].
    """
    x = np.asarray(unwrapped, dtype=float)
    if x.ndim != 3 or x.shape[2] != 3:
        raise ParameterError(f"unwrapped positions must have shape (n_frames, N, 3), got {x.shape}")
    if remove_drift:
        x = x - x.mean(axis=1, keepdims=True)
    n = len(x)
    out = np.zeros(n)
    for lag in range(1, n):
        out[lag] = np.mean(np.sum((x[lag:] - x[:-lag]) ** 2, axis=2))
    return out


def diffusion(lag_times, msd_values, fit_from=0.2):
    """Diffusion coefficient and plateau test of an MSD curve.

    Parameters
    ----------
    lag_times, msd_values : arrays
        From :func:`msd` (lag times in model units).
    fit_from : float
        Fraction of the longest lag where the straight-line fit starts (skips the ballistic
        and cage part).

    Returns
    -------
    dict
        ``D`` = slope/6 [h^2 per time unit] with its standard error ``D_err``, ``intercept``
        [h^2], ``msd_end`` (last value) [h^2] and ``plateau_ratio`` = MSD(last)/MSD(half the
        longest lag): 2 for diffusion through the origin, 1 for a plateau.
    """
    t, y = np.asarray(lag_times, float), np.asarray(msd_values, float)
    sel = t >= fit_from * t[-1]
    sel[0] = False
    if sel.sum() < 3:
        raise ParameterError(f"need at least 3 lags in the fit range, got {int(sel.sum())}")
    (slope, icpt), cov = np.polyfit(t[sel], y[sel], 1, cov=True)
    half = int(np.argmin(np.abs(t - 0.5 * t[-1])))
    return {"D": slope / 6.0, "D_err": float(np.sqrt(cov[0, 0])) / 6.0, "intercept": float(icpt),
            "msd_end": float(y[-1]), "plateau_ratio": float(y[-1] / y[half]) if y[half] > 0 else np.nan}


def nearest_neighbour(positions, box=None):
    """Distance of each particle to its nearest neighbour [h] (periodic in an orthorhombic ``box``).

    Raises
    ------
    ParameterError
        For fewer than two particles.
    """
    positions = np.asarray(positions, dtype=float)
    if positions.ndim != 2 or positions.shape[1] != 3 or len(positions) < 2:
        raise ParameterError(f"nearest neighbours need at least 2 positions of 3 coordinates, got shape "
                             f"{positions.shape}")
    tree, pos = _tree(positions, _box_lengths(box))
    d, _ = tree.query(pos, k=2)
    return d[:, 1]


def surface_depth(positions):
    """Distance of each particle from the convex hull of all of them [h] (> 0 inside).

    A sessile drop is convex, and its hull includes its base on the wall, so the depth is the
    distance from the free surface or from the base, whichever is nearer.
    """
    positions = np.asarray(positions, dtype=float)
    hull = ConvexHull(positions)
    # facet equations: n.x + b <= 0 inside, |n| = 1
    return -np.max(positions @ hull.equations[:, :3].T + hull.equations[:, 3], axis=1)


class Structure(DropAnalysis):
    """g(r) and Steinhardt q4/q6 of fluid particles, per frame and averaged.

    Parameters
    ----------
    atoms : MDAnalysis.Universe or MDAnalysis.AtomGroup
    fluid : str or MDAnalysis.AtomGroup, optional
        All fluid particles (neighbours; default ``"type 1"``).
    periodic : bool, optional
        True: the box is periodic (orthorhombic); False: open (a drop).
    depth : float or None, optional
        Only particles deeper than this below the fluid's convex hull [h] are centres (a drop's
        interior); None: every fluid particle is a centre.
    cutoff : float or None, optional
        Neighbour distance of q_l [h]; None: the first minimum of g(r) of the first frame.
    r_max, dr : float, optional
        g(r) range and bin width [h].
    density : float or None, optional
        Neighbour density for g(r) of an open configuration [h^-3] (default: the number density
        of the centres' neighbourhood, counted within r_max of the centres).

    Results
    -------
    ``q4``, ``q6``, ``n_neighbours``, ``n_centres`` per frame (means over centres);
    ``r``, ``g`` (mean over frames), ``r_peak``, ``g_peak``, ``r_min``, ``g_min``; ``cutoff``;
    ``q4_mean``, ``q6_mean`` with ``q4_sem``, ``q6_sem`` (standard error over frames).
    """

    PER_FRAME = (PerFrame("q4"), PerFrame("q6"), PerFrame("n_neighbours"), PerFrame("n_centres", int))

    def __init__(self, atoms, fluid=FLUID_SELECTION, *, periodic=True, depth=None, cutoff=None,
                 r_max=1.0, dr=0.02, density=None, verbose=False):
        super().__init__(atoms, fluid=fluid, verbose=verbose)
        self.periodic, self.depth, self.cutoff = periodic, depth, cutoff
        self.r_max, self.dr, self.density = r_max, dr, density

    def _prepare(self):
        super()._prepare()
        self._g = []

    def _single_frame(self):
        pos = self.fluid.positions.astype(float)
        box = self._ts.dimensions if self.periodic else None
        centres = np.arange(len(pos))
        if self.depth is not None:
            centres = np.nonzero(surface_depth(pos) > self.depth)[0]
            if len(centres) == 0:
                raise ParameterError(f"no fluid particle lies deeper than {self.depth} h in frame "
                                     f"{self._ts.frame}")
        density = self.density
        if not self.periodic and density is None:
            tree = cKDTree(pos)
            counts = tree.query_ball_point(pos[centres], 0.5 * self.r_max, return_length=True)
            density = (counts.mean() - 1) / (4.0 / 3.0 * np.pi * (0.5 * self.r_max) ** 3)
        neigh = None if self.depth is None else pos
        r, g = rdf(pos[centres], neigh, box, self.r_max, self.dr, density)
        self._g.append(g)
        if self.cutoff is None:
            self.cutoff = first_minimum(r, g)[2]
        self._r = r
        q, n_b = steinhardt(pos, box, self.cutoff, (4, 6), centres)
        self._store({"q4": np.nanmean(q[0]), "q6": np.nanmean(q[1]), "n_neighbours": n_b.mean(),
                     "n_centres": len(centres)})

    def _conclude(self):
        self.results.r = self._r
        self.results.g = np.mean(self._g, axis=0)
        peak, gpeak, rmin, gmin = first_minimum(self.results.r, self.results.g)
        self.results.update({"r_peak": peak, "g_peak": gpeak, "r_min": rmin, "g_min": gmin,
                             "cutoff": self.cutoff})
        for name in ("q4", "q6"):
            v = self.results[name]
            self.results[f"{name}_mean"] = float(np.mean(v))
            self.results[f"{name}_sem"] = float(np.std(v, ddof=1) / np.sqrt(len(v))) if len(v) > 1 else np.nan

    def _summary(self):
        return {k: self.results[k] for k in ("r_peak", "g_peak", "r_min", "g_min", "cutoff", "q4_mean", "q4_sem",
                                             "q6_mean", "q6_sem")}


class RestMSD(DropAnalysis):
    """Mean-square displacement of fluid particles from unwrapped dump positions.

    The dump must hold unwrapped coordinates (``xu yu zu``; MDAnalysis then reads them as the
    positions).  Frames must be equally spaced in time; ``dt_frame`` gives that spacing in
    model units (with ``fix pfsph/dt`` the dump's steps are not times: take it from the log).

    Parameters
    ----------
    atoms : MDAnalysis.Universe or MDAnalysis.AtomGroup
    fluid : str or MDAnalysis.AtomGroup, optional
    dt_frame : float or None, optional
        Time between frames; None: ``self.times`` spacing.
    fit_from : float, optional
        See :func:`diffusion`.

    Results
    -------
    ``lag``, ``msd`` (h^2) against lag time; ``D``, ``D_err``, ``msd_end``, ``plateau_ratio``.
    """

    def __init__(self, atoms, fluid=FLUID_SELECTION, *, dt_frame=None, fit_from=0.2, verbose=False):
        super().__init__(atoms, fluid=fluid, verbose=verbose)
        self.dt_frame, self.fit_from = dt_frame, fit_from

    def _prepare(self):
        super()._prepare()
        self._x = np.zeros((self.n_frames, self.fluid.n_atoms, 3))

    def _single_frame(self):
        self._x[self._frame_index] = self.fluid.positions

    def _conclude(self):
        values = msd(self._x)
        step = self.dt_frame if self.dt_frame is not None else (
            self.times[1] - self.times[0] if self.n_frames > 1 else 1.0)
        self.results.lag = np.arange(self.n_frames) * step
        self.results.msd = values
        self.results.update(diffusion(self.results.lag, values, self.fit_from))

    def _summary(self):
        return {k: self.results[k] for k in ("D", "D_err", "msd_end", "plateau_ratio")}


class Pairing(DropAnalysis):
    """Particle pairing and tensile clumping: how close fluid particles come to each other.

    SPH particles that attract each other through a negative pressure (tensile instability) or a
    kernel whose gradient vanishes at short range (pairing) collapse into pairs and clumps closer
    than the lattice spacing a = n^(-1/3).  A liquid keeps its nearest neighbours near a: at
    n = 39.2 h^-3, a = 0.294 h, and an fcc lattice has them at 0.330 h.  Per frame this records the
    smallest and the median nearest-neighbour distance and the fraction of fluid particles whose
    nearest neighbour is closer than ``fraction`` x a.

    Parameters
    ----------
    atoms : MDAnalysis.Universe or MDAnalysis.AtomGroup
    fluid : str or MDAnalysis.AtomGroup, optional
    density : float, optional
        Number density n of the fluid [h^-3] that sets a (default the model's rho0,
        :data:`pfsph.params.NUMBER_DENSITY`).
    fraction : float, optional
        A particle is paired when its nearest neighbour is closer than ``fraction`` x a
        (default 0.5).
    periodic : bool, optional
        Periodic distances in the frame's (orthorhombic) box; False (default): open (a drop).

    Results
    -------
    ``nn_min``, ``nn_median``, ``paired_fraction`` per frame; ``spacing`` (a), ``threshold``
    (fraction x a), ``nn_min_all`` (smallest over frames), ``paired_max`` (largest fraction over
    frames) and ``paired_last`` (the last frame's).
    """

    PER_FRAME = (PerFrame("nn_min"), PerFrame("nn_median"), PerFrame("paired_fraction"))

    def __init__(self, atoms, fluid=FLUID_SELECTION, *, density=NUMBER_DENSITY, fraction=0.5, periodic=False,
                 verbose=False):
        super().__init__(atoms, fluid=fluid, verbose=verbose)
        if not (np.isfinite(density) and density > 0):
            raise ParameterError(f"density must be > 0 h^-3, got {density!r}")
        if not (np.isfinite(fraction) and 0 < fraction <= 1):
            raise ParameterError(f"fraction must be in (0, 1] of the spacing, got {fraction!r}")
        self.density, self.fraction, self.periodic = float(density), float(fraction), periodic
        self.spacing = self.density ** (-1.0 / 3.0)

    def _single_frame(self):
        d = nearest_neighbour(self.fluid.positions, self._ts.dimensions if self.periodic else None)
        self._store({"nn_min": float(d.min()), "nn_median": float(np.median(d)),
                     "paired_fraction": float(np.mean(d < self.fraction * self.spacing))})

    def _conclude(self):
        r = self.results
        r.update({"spacing": self.spacing, "threshold": self.fraction * self.spacing,
                  "nn_min_all": float(np.min(r.nn_min)), "paired_max": float(np.max(r.paired_fraction)),
                  "paired_last": float(r.paired_fraction[-1])})

    def _summary(self):
        return {k: self.results[k] for k in ("spacing", "threshold", "nn_min_all", "paired_max", "paired_last")}


def select_interior(atoms, depth, fluid=FLUID_SELECTION):
    """Fluid particles of the current frame deeper than ``depth`` below the fluid's hull [h]."""
    group = select_atoms(atoms, fluid, "fluid")
    return group[surface_depth(group.positions) > depth]
