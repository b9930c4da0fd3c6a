"""Walls: flat slabs and self-affine rough walls built from columns of particles, and their top surfaces.

Every wall is made of vertical columns of particles on a grid of spacing about
``a = n**(-1/3)`` that tiles the periodic x-y box exactly (:func:`column_grid`).
A flat wall's columns all end at one height; a rough wall's columns end on a
self-affine height field (:mod:`pfsph.roughness`).  Every wall reaches at least
h below its lowest point, so that a fluid particle sees a full kernel support of
wall.  The bottom of a wall is at z = 0.

A rough wall is built, by default, only as deep as the fluid can feel it
(:func:`reduced_floor`): a wall particle is kept where it lies within ``depth``
kernel supports of a place fluid can reach; ``depth=None`` gives the full wall,
filled ``thickness`` below its lowest point.  A flat wall can also be an
amorphous, relaxed slab (``placement="amorphous"``, :func:`amorphous_slab`), and
any wall can have a number density and particle mass of its own.

``Scene.surface`` of a wall is its top height as a function of x and y:
:class:`FlatSurface` or :class:`GridSurface`.
"""

import math

import numpy as np

from .. import roughness
from ..errors import check_positive, ParameterError
from ..params import H, NUMBER_DENSITY, spacing
from .core import FLUID, WALL, Scene

#: Default kept depth of a rough wall, in kernel supports h: right for a wall whose density is held
#: constant (``fix pfsph/density ... constant wall``, the calibrated set), where a fluid particle feels
#: the wall within h only.  A wall whose density is summed needs 2 (the wall atoms' own supports).
WALL_DEPTH = 1.0
#: Nearest distance of two particles of an amorphous wall, in particle spacings ``a`` (its default).
AMORPHOUS_MIN_DISTANCE = 0.85
#: Iterations the relaxation of an amorphous wall may take before it gives up.
AMORPHOUS_MAX_ITERATIONS = 3000


def column_grid(lx, ly, density):
    """The column grid of a wall of number density ``density`` (1/h^3) tiling an ``lx`` x ``ly`` box (h).

    Returns
    -------
    tuple
        ``(nx, ny, ax, ay, az)``: columns in x and y, their spacing in x and y (h),
        and the spacing of particles along a column (h) that gives the density.
    """
    a = spacing(density)
    nx = max(1, int(round(lx / a)))
    ny = max(1, int(round(ly / a)))
    ax, ay = lx / nx, ly / ny
    az = 1.0 / (density * ax * ay)
    return nx, ny, ax, ay, az


def fill_columns(height, ax, ay, az, z_bottom):
    """Columns of particles, ``az`` apart, from each ``height[i, j]`` down to at least ``z_bottom``.

    Parameters
    ----------
    height : numpy.ndarray, shape (nx, ny)
        Top particle of each column, h.
    ax, ay, az : float
        Column spacing in x and y and particle spacing along a column, h.
    z_bottom : float or numpy.ndarray, shape (nx, ny)
        Every column reaches down to this height (one for all, or one per column) or
        below, by less than ``az``, h.

    Returns
    -------
    numpy.ndarray, shape (N, 3)
        Positions, h; column (i, j) stands at ``((i + 1/2) ax, (j + 1/2) ay)`` and holds
        the particles ``height[i, j] - k az``, k = 0, 1, ...: a column filled to a higher
        ``z_bottom`` is the top part of the same column filled deeper.
    """
    nx, ny = height.shape
    nk = np.floor((height - z_bottom) / az).astype(int) + 1
    total = int(nk.sum())
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    rep_i = np.repeat(ii.ravel(), nk.ravel())
    rep_j = np.repeat(jj.ravel(), nk.ravel())
    start = np.repeat(np.cumsum(nk.ravel()) - nk.ravel(), nk.ravel())
    k = np.arange(total) - start
    z = height.ravel()[np.ravel_multi_index((rep_i, rep_j), height.shape)] - k * az
    return np.column_stack([(rep_i + 0.5) * ax, (rep_j + 0.5) * ay, z])


def reduced_floor(height, ax, ay, az, depth=WALL_DEPTH):
    """The height (h) down to which each column of a rough wall is kept, so that the fluid feels all of it.

    Fluid can be on or above the wall's surface s(x, y) (:class:`GridSurface`, the
    bilinear interpolation of the column tops) and in the hollows of its top layer, up
    to one particle spacing ``az`` of a column below s.  A wall particle within
    ``depth`` of such a point q lies within horizontal distance ``depth`` of q, and
    s(q) is a weighted mean of the four column tops around q, each within one cell
    diagonal ``sqrt(ax**2 + ay**2)`` of q.  So every wall particle the fluid can feel
    lies above

        floor(i, j) = min(column tops within depth + diagonal of column (i, j)) - az - depth,

    which this returns; a column kept down to it holds every such particle.  The
    margin (one diagonal sideways, one spacing down) is what makes the floor safe; it
    follows from the grid, so it needs no tuning.

    Parameters
    ----------
    height : numpy.ndarray, shape (nx, ny)
        Column tops on the periodic column grid, h.
    ax, ay, az : float
        Column spacing in x and y, particle spacing along a column, h.
    depth : float, optional
        The distance within which the fluid feels the wall, h (default :data:`WALL_DEPTH`).

    Returns
    -------
    numpy.ndarray, shape (nx, ny)
        Lowest height each column must reach, h (it may lie below the full wall's bottom).
    """
    height = np.asarray(height, dtype=float)
    reach = depth + math.hypot(ax, ay)
    ni, nj = int(reach // ax), int(reach // ay)
    low = height.copy()
    for di in range(-ni, ni + 1):
        for dj in range(-nj, nj + 1):
            if (di * ax) ** 2 + (dj * ay) ** 2 <= reach * reach and (di or dj):
                np.minimum(low, np.roll(height, (di, dj), axis=(0, 1)), out=low)
    return low - az - depth


def amorphous_slab(lx, ly, n_top, n_bulk, top, min_distance, seed=0, max_iterations=AMORPHOUS_MAX_ITERATIONS):
    """Random positions in a periodic slab, relaxed until no two particles are closer than ``min_distance``.

    The slab spans ``0 <= z <= top``.  Its top layer, ``n_top`` particles, lies in the plane
    z = ``top`` and moves only in x and y; the ``n_bulk`` particles below start uniformly
    at random in the slab.  Each iteration finds the pairs closer than 1.05
    ``min_distance`` (periodic in x and y) and moves both particles of each pair apart
    along their separation by half the shortfall; positions are wrapped into the box in
    x and y and held inside the slab in z (a bulk particle pushed to a bound stays on
    it: on ``top`` it joins the top layer).  It stops once the closest pair is at least
    ``min_distance`` apart.

    Parameters
    ----------
    lx, ly : float
        Box lengths, h.
    n_top, n_bulk : int
        Particles of the top layer and below it.
    top : float
        Height of the slab's top plane, h (its bottom is z = 0).
    min_distance : float
        Nearest distance the relaxed slab must keep, h.
    seed : int, optional
        Seed of the random start; the relaxation itself is deterministic.
    max_iterations : int, optional
        Iterations before giving up.

    Returns
    -------
    tuple
        ``(positions, iterations, nearest)``: positions (N, 3), the top layer first (h),
        the iterations taken and the nearest distance reached (h).

    Raises
    ------
    ParameterError
        If the slab does not relax to ``min_distance`` within ``max_iterations``
        (``min_distance`` too large for the density).
    """
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(seed)
    pos = rng.random((n_top + n_bulk, 3)) * [lx, ly, top]
    pos[:n_top, 2] = top
    in_plane = np.zeros(len(pos), bool)
    in_plane[:n_top] = True
    lengths = np.array([lx, ly])
    box = [lx, ly, 2.0 * top + 4.0 * min_distance]  # z is not periodic: no pair across its period
    target = 1.05 * min_distance
    nearest = 0.0
    for iteration in range(max_iterations + 1):
        pos[:, :2] = np.mod(pos[:, :2], lengths)
        pos[:, :2][pos[:, :2] >= lengths] = 0.0
        pairs = cKDTree(pos, boxsize=box).query_pairs(target, output_type="ndarray")
        if len(pairs) == 0:
            return pos, iteration, float(target)
        sep = pos[pairs[:, 1]] - pos[pairs[:, 0]]
        sep[:, :2] -= lengths * np.round(sep[:, :2] / lengths)
        r = np.linalg.norm(sep, axis=1)
        nearest = float(r.min())
        if nearest >= min_distance:
            return pos, iteration, nearest
        if iteration == max_iterations:
            break
        push = (0.5 * (target - r) / np.maximum(r, 1e-12 * min_distance))[:, None] * sep
        move = np.zeros_like(pos)
        np.add.at(move, pairs[:, 0], -push)
        np.add.at(move, pairs[:, 1], push)
        move[in_plane, 2] = 0.0
        pos += move
        np.clip(pos[:, 2], 0.0, top, out=pos[:, 2])
    raise ParameterError(
        f"the amorphous wall did not relax to a nearest distance of {min_distance:.4g} h in "
        f"{max_iterations} iterations (closest pair {nearest:.4g} h); choose a smaller min_distance"
    )


class GridSurface:
    """Periodic bilinear interpolation of the wall's top heights on the column grid.

    Parameters
    ----------
    height : numpy.ndarray, shape (nx, ny)
        Column tops, h.
    ax, ay : float
        Column spacing, h.
    """

    def __init__(self, height, ax, ay):
        self.height = np.asarray(height, dtype=float)
        self.ax, self.ay = ax, ay

    def __call__(self, x, y):
        """Top height (h) at ``x``, ``y`` (h, scalars or arrays)."""
        from scipy.ndimage import map_coordinates

        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        coords = np.vstack([np.ravel(x / self.ax - 0.5), np.ravel(y / self.ay - 0.5)])
        z = map_coordinates(self.height, coords, order=1, mode="grid-wrap")
        return z.reshape(np.shape(x)) if np.ndim(x) else float(z[0])


class FlatSurface:
    """The top of a flat wall: height ``z`` (h) everywhere."""

    def __init__(self, z):
        self.z = float(z)

    def __call__(self, x, y):
        """Top height (h) at ``x``, ``y`` (h, scalars or arrays)."""
        return np.full(np.broadcast(np.asarray(x), np.asarray(y)).shape, self.z) if np.ndim(x) else self.z


def _check_box(lx, ly, density, thickness, lz):
    """The common arguments of the wall builders, checked: ``(lx, ly, n, thickness, lz)``."""
    lx = check_positive("lx", lx)
    ly = check_positive("ly", ly)
    n = check_positive("density", density)
    t = check_positive("thickness", thickness)
    if t < H:
        raise ParameterError(
            f"wall thickness {t} h is below the kernel support h = {H}; "
            "the fluid must see a full kernel support of wall"
        )
    return lx, ly, n, t, check_positive("lz", lz)


def _check_depth(depth):
    """The kept depth of a rough wall, checked: None (the full wall) or a float of at least h."""
    if depth is None:
        return None
    d = check_positive("depth", depth)
    if d < H:
        raise ParameterError(
            f"wall depth {d} h is below the kernel support h = {H}; the fluid would see "
            "an incomplete wall (1 for a constant-density wall, 2 for a summed one; None: the full wall)"
        )
    return d


def _check_hurst(hurst):
    """The Hurst exponent zeta as a float, or a ParameterError naming it if it is not in (0, 1)."""
    try:
        zeta = float(hurst)
    except (TypeError, ValueError):
        raise ParameterError(f"Hurst exponent must be a number in (0, 1), got {hurst!r}") from None
    if not (0.0 < zeta < 1.0):
        raise ParameterError(f"Hurst exponent must lie in (0, 1), got {hurst!r}")
    return zeta


def _masses(mass):
    """The masses of a wall scene: fluid 1, wall ``mass`` (checked)."""
    return {FLUID: 1.0, WALL: check_positive("wall mass", mass)}


def flat_wall(lx, ly, thickness=1.0, density=NUMBER_DENSITY, lz=16.0, placement="lattice", seed=0,
              mass=1.0, min_distance=None):
    """A flat wall slab tiling a periodic ``lx`` x ``ly`` box.

    Parameters
    ----------
    lx, ly : float
        Box lengths in x and y, h (the paper: 32 x 32 or 128 x 64).
    thickness : float, optional
        Depth of wall below its top particle layer, h; at least h (default 1).
    density : float, optional
        Number density of the wall, 1/h^3 (default 39.2, the fluid's).  With ``mass``
        it sets the wall's mass density: 78.4 with mass 0.5 is a lattice of spacing
        0.233 h of the fluid's mass density.
    lz : float, optional
        Box height, h (paper: 16).
    placement : {"lattice", "random", "amorphous"}
        ``"lattice"``: simple columns on an ``a``-spaced grid that tiles the box;
        ``"random"``: uniform random positions in the slab (not relaxed: particles
        may overlap); ``"amorphous"``: random positions relaxed until no two are
        closer than ``min_distance`` (:func:`amorphous_slab`), with a top layer in
        the plane z = ``wall_top``.  All three hold as many particles as the lattice
        (``nx * ny`` per layer) between z = 0 and the lattice's top layer.
    seed : int, optional
        Seed of the random and amorphous placements.
    mass : float, optional
        Mass of a wall particle, m (default 1, the fluid's); the data file's
        ``Masses`` give it to the wall type.
    min_distance : float, optional
        Nearest distance of two particles of the amorphous wall, h (default
        :data:`AMORPHOUS_MIN_DISTANCE` = 0.85 spacings ``a``).

    Returns
    -------
    Scene
        Wall particles with the bottom of the slab at z = 0; ``scene.surface``
        gives the top height, ``metadata["wall_top"]`` too: the plane of the top
        layer, i.e. the highest wall particle (the decks' ``bound(wall,zmax)``), below
        which fluid counts as leaked into the wall.

    Notes
    -----
    The amorphous wall's top layer: ``nx * ny`` particles (a lattice layer's worth)
    start in the plane z = ``wall_top`` and stay in it, at random x, y relaxed like
    the rest; bulk particles pushed up to that plane join it
    (``metadata["measured"]["top_layer"]`` counts them all).  The other particles lie
    at 0 <= z < ``wall_top``.  The top is therefore flat at the scale of the wall,
    with random hollows between its particles instead of the lattice's square ones,
    and fluid below ``wall_top`` is inside the wall, as for the lattice.
    """
    lx, ly, n, t, lz = _check_box(lx, ly, density, thickness, lz)
    masses = _masses(mass)
    nx, ny, ax, ay, az = column_grid(lx, ly, n)
    nlayers = int(math.ceil(t / az - 1e-9)) + 1
    top = (nlayers - 1) * az
    if top >= lz:
        raise ParameterError(f"box height lz = {lz} h does not hold the wall (top at {top:.3f} h)")
    if min_distance is not None and placement != "amorphous":
        raise ParameterError(f"min_distance = {min_distance!r} is only for placement='amorphous', "
                             f"not {placement!r}")
    parameters = {"lx": lx, "ly": ly, "thickness": t, "density": n, "mass": masses[WALL], "lz": lz,
                  "placement": placement, "grid": [nx, ny], "layer_spacing": az}
    measured = None
    if placement == "lattice":
        pos = fill_columns(np.full((nx, ny), top), ax, ay, az, 0.0)
    elif placement == "random":
        rng = np.random.default_rng(seed)
        count = nx * ny * nlayers
        pos = rng.random((count, 3)) * [lx, ly, top]
    elif placement == "amorphous":
        dmin = AMORPHOUS_MIN_DISTANCE * spacing(n) if min_distance is None else \
            check_positive("min_distance", min_distance)
        pos, iterations, nearest = amorphous_slab(lx, ly, nx * ny, nx * ny * (nlayers - 1), top, dmin, seed)
        parameters["min_distance"] = dmin
        measured = {"nearest": nearest, "relaxation_iterations": iterations,
                    "top_layer": int(np.count_nonzero(pos[:, 2] >= top))}
    else:
        raise ParameterError(f"placement must be 'lattice', 'random' or 'amorphous', got {placement!r}")
    meta = {
        "kind": "flat-wall",
        "parameters": parameters,
        "seed": seed if placement in ("random", "amorphous") else None,
        "wall_top": top,
    }
    if measured is not None:
        meta["measured"] = measured
    box = np.array([[0.0, lx], [0.0, ly], [0.0, lz]])
    return Scene(pos, np.full(len(pos), WALL), box, masses=masses, metadata=meta, surface=FlatSurface(top),
                 density=n)


def rough_wall(lx, ly, hurst, rms, lambda_min=None, lambda_max=None, thickness=1.0,
               density=NUMBER_DENSITY, lz=16.0, seed=0, depth=WALL_DEPTH, mass=1.0):
    """A self-affine rough wall tiling a periodic ``lx`` x ``ly`` box, as deep as the fluid can feel it.

    The height field comes from :func:`pfsph.roughness.self_affine_surface` on the
    wall's column grid (spacing ``a``); each column of particles ends exactly on
    the height field.  The full wall reaches down to ``thickness`` below the lowest
    point; by default only its part within ``depth`` kernel supports of where fluid
    can be is kept (:func:`reduced_floor`): the same particles at the same places,
    the deep rest left out.

    Parameters
    ----------
    lx, ly : float
        Box lengths, h.
    hurst : float
        Hurst exponent zeta in (0, 1) (paper: 0.25, 0.5, 0.75).
    rms : float
        Root-mean-square height of the surface, h.
    lambda_min : float, optional
        Short cut-off wavelength, h (default ``4 a``, about 1.2 h).
    lambda_max : float, optional
        Long cut-off wavelength, h (default ``min(lx, ly)``).
    thickness : float, optional
        Depth of the full wall below the lowest surface point, h; at least h.  It
        places the wall (the lowest column top is ``thickness`` plus one spacing
        above z = 0) whether or not the wall is reduced.
    density : float, optional
        Number density of the wall, 1/h^3.
    lz : float, optional
        Box height, h.
    seed : int, optional
        Seed of the spectral synthesis; the same seed gives the same wall.
    depth : float or None, optional
        Keep the wall particles within this distance (h) of the places fluid can
        reach, at least h; None: the full wall.  The default, 1 (one kernel support,
        :data:`WALL_DEPTH`), is right for a wall whose density is held constant
        (``fix pfsph/density ... constant wall 39.2``, the calibrated set): a fluid
        particle feels the wall atoms within h, and nothing of theirs.  A wall whose
        density is summed (``fix pfsph/density`` without ``constant wall``, the
        paper's set) gives each wall atom the density of its own neighbours within
        h, so it needs depth 2.
    mass : float, optional
        Mass of a wall particle, m (default 1).

    Returns
    -------
    Scene
        Wall particles, bottom at z = 0 (full wall) or above it (reduced), with
        ``height_map`` (the column tops).  ``metadata["measured"]`` holds the rms
        and the Hurst exponent measured on the column tops by the power spectrum
        and the height-height correlation (:func:`pfsph.roughness.measure_hurst`),
        and ``full_wall``, the particle count of the full wall.
    """
    zeta = _check_hurst(hurst)
    lx, ly, n, t, lz = _check_box(lx, ly, density, thickness, lz)
    d = _check_depth(depth)
    masses = _masses(mass)
    a = spacing(n)
    lmin = 4.0 * a if lambda_min is None else lambda_min
    lmax = min(lx, ly) if lambda_max is None else lambda_max
    nx, ny, ax, ay, az = column_grid(lx, ly, n)
    z = roughness.self_affine_surface(nx, ny, ax, ay, zeta, rms, lmin, lmax, seed=seed)
    # lowest column top at t + az: every column then reaches at least t below it
    top = z - z.min() + t + az
    if top.max() >= lz:
        raise ParameterError(f"box height lz = {lz} h does not hold the wall (top at {top.max():.3f} h)")
    bottom = 0.0 if d is None else np.maximum(reduced_floor(top, ax, ay, az, d), 0.0)
    pos = fill_columns(top, ax, ay, az, bottom)
    measured = {
        "rms": float(top.std()),
        "hurst_psd": roughness.measure_hurst(top, ax, ay, lmin, lmax, "psd"),
        "hurst_hhc": roughness.measure_hurst(top, ax, ay, lmin, lmax, "hhc"),
        "mean_top": float(top.mean()),
        "max_top": float(top.max()),
        "full_wall": int((np.floor(top / az).astype(int) + 1).sum()),
    }
    meta = {
        "kind": "rough-wall",
        "parameters": {"lx": lx, "ly": ly, "hurst": zeta, "rms": float(rms), "lambda_min": float(lmin),
                       "lambda_max": float(lmax), "thickness": t, "density": n, "mass": masses[WALL], "lz": lz,
                       "grid": [nx, ny], "layer_spacing": az, "depth": d},
        "seed": seed,
        "measured": measured,
        "wall_top": float(top.max()),
    }
    box = np.array([[0.0, lx], [0.0, ly], [0.0, lz]])
    return Scene(pos, np.full(len(pos), WALL), box, masses=masses, metadata=meta,
                 surface=GridSurface(top, ax, ay), height_map=top, density=n)
