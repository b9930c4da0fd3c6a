"""Walls: flat slabs and self-affine rough walls built from columns of particles, and their top surfaces.

Every wall is made of vertical columns of particles on a grid of spacing about
``a = n**(-1/3)`` that tiles the periodic x-y box exactly (:func:`column_grid`).
A flat wall's columns all end at one height; a rough wall's columns end on a
self-affine height field (:mod:`pfsph.roughness`).  Every wall reaches at least
h below its lowest point, so that a fluid particle sees a full kernel support of
wall.  The bottom of a wall is at z = 0.

``Scene.surface`` of a wall is its top height as a function of x and y:
:class:`FlatSurface` or :class:`GridSurface`.
"""

import math

import numpy as np

from .. import roughness
from ..errors import check_positive, ParameterError
from ..params import H, NUMBER_DENSITY, spacing
from .core import WALL, Scene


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
    z_bottom : float
        Every column reaches down to this height or below, h.

    Returns
    -------
    numpy.ndarray, shape (N, 3)
        Positions, h; column (i, j) stands at ``((i + 1/2) ax, (j + 1/2) ay)``.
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


def flat_wall(lx, ly, thickness=1.0, density=NUMBER_DENSITY, lz=16.0, placement="lattice", seed=0):
    """A flat wall slab tiling a periodic ``lx`` x ``ly`` box.

    Parameters
    ----------
    lx, ly : float
        Box lengths in x and y, h (the paper: 32 x 32 or 128 x 64).
    thickness : float, optional
        Depth of wall below its top particle layer, h; at least h (default 1).
    density : float, optional
        Number density of the wall, 1/h^3 (default 39.2).
    lz : float, optional
        Box height, h (paper: 16).
    placement : {"lattice", "random"}
        Simple columns on an ``a``-spaced grid that tiles the box, or uniform
        random positions in the slab.
    seed : int, optional
        Seed of the random placement.

    Returns
    -------
    Scene
        Wall particles with the bottom of the slab at z = 0; ``scene.surface``
        gives the top height, ``metadata["wall_top"]`` too.
    """
    lx, ly, n, t, lz = _check_box(lx, ly, density, thickness, lz)
    nx, ny, ax, ay, az = column_grid(lx, ly, n)
    nlayers = int(math.ceil(t / az - 1e-9)) + 1
    top = (nlayers - 1) * az
    if placement == "lattice":
        pos = fill_columns(np.full((nx, ny), top), ax, ay, az, 0.0)
    elif placement == "random":
        rng = np.random.default_rng(seed)
        count = nx * ny * nlayers
        pos = rng.random((count, 3)) * [lx, ly, top]
    else:
        raise ParameterError(f"placement must be 'lattice' or 'random', got {placement!r}")
    if top >= lz:
        raise ParameterError(f"box height lz = {lz} h does not hold the wall (top at {top:.3f} h)")
    meta = {
        "kind": "flat-wall",
        "parameters": {"lx": lx, "ly": ly, "thickness": t, "density": n, "lz": lz,
                       "placement": placement, "grid": [nx, ny], "layer_spacing": az},
        "seed": seed if placement == "random" else None,
        "wall_top": top,
    }
    box = np.array([[0.0, lx], [0.0, ly], [0.0, lz]])
    return Scene(pos, np.full(len(pos), WALL), box, metadata=meta, surface=FlatSurface(top), density=n)


def rough_wall(lx, ly, hurst, rms, lambda_min=None, lambda_max=None, thickness=1.0,
               density=NUMBER_DENSITY, lz=16.0, seed=0):
    """A self-affine rough wall tiling a periodic ``lx`` x ``ly`` box.

    The height field comes from :func:`pfsph.roughness.self_affine_surface` on the
    wall's column grid (spacing ``a``); each column of particles ends exactly on
    the height field and reaches down to ``thickness`` below the lowest point.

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
        Wall depth below the lowest surface point, h; at least h.
    density : float, optional
        Number density of the wall, 1/h^3.
    lz : float, optional
        Box height, h.
    seed : int, optional
        Seed of the spectral synthesis; the same seed gives the same wall.

    Returns
    -------
    Scene
        Wall particles, bottom at z = 0, with ``height_map`` (the column tops).
        ``metadata["measured"]`` holds the rms and the Hurst exponent measured on
        the column tops by the power spectrum and the height-height correlation
        (:func:`pfsph.roughness.measure_hurst`).
    """
    lx, ly, n, t, lz = _check_box(lx, ly, density, thickness, lz)
    zeta = float(hurst)
    a = spacing(n)
    lmin = 4.0 * a if lambda_min is None else lambda_min
    lmax = min(lx, ly) if lambda_max is None else lambda_max
    nx, ny, ax, ay, az = column_grid(lx, ly, n)
    z = roughness.self_affine_surface(nx, ny, ax, ay, zeta, rms, lmin, lmax, seed=seed)
    # lowest column top at t + az: every column then reaches at least t below it
    top = z - z.min() + t + az
    if top.max() >= lz:
        raise ParameterError(f"box height lz = {lz} h does not hold the wall (top at {top.max():.3f} h)")
    pos = fill_columns(top, ax, ay, az, 0.0)
    measured = {
        "rms": float(top.std()),
        "hurst_psd": roughness.measure_hurst(top, ax, ay, lmin, lmax, "psd"),
        "hurst_hhc": roughness.measure_hurst(top, ax, ay, lmin, lmax, "hhc"),
        "mean_top": float(top.mean()),
        "max_top": float(top.max()),
    }
    meta = {
        "kind": "rough-wall",
        "parameters": {"lx": lx, "ly": ly, "hurst": zeta, "rms": float(rms), "lambda_min": float(lmin),
                       "lambda_max": float(lmax), "thickness": t, "density": n, "lz": lz,
                       "grid": [nx, ny], "layer_spacing": az},
        "seed": seed,
        "measured": measured,
        "wall_top": float(top.max()),
    }
    box = np.array([[0.0, lx], [0.0, ly], [0.0, lz]])
    return Scene(pos, np.full(len(pos), WALL), box, metadata=meta, surface=GridSurface(top, ax, ay),
                 height_map=top, density=n)
