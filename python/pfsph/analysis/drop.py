"""Finding the drop among fluid particles: selections, clusters, films, periodic images, wall level.

Shared by the contact-angle, kinematics, film and surface-tension analyses: :func:`main_drop`
does the sequence every one of them needs (main drop = largest cluster, film cut, made whole
across the periodic x-y boundary, centred).  Boxes are MDAnalysis-style, starting at the
origin; x and y are periodic, z is not.  Lengths are in h.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from MDAnalysis.core.groups import AtomGroup
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from ..errors import DropNotOnWallError, EmptyClusterError, FilmOnlyError, ParameterError
from ..params import FLUID_TYPE, WALL_TYPE

#: Default selections of fluid and wall (the atom types of every pfsph scene and deck).
FLUID_SELECTION = f"type {FLUID_TYPE}"
WALL_SELECTION = f"type {WALL_TYPE}"


def select_atoms(atoms, selection, role, required=True):
    """The atoms of one role ("fluid", "wall"), from an AtomGroup or a selection string.

    Parameters
    ----------
    atoms : MDAnalysis.Universe or MDAnalysis.AtomGroup
        Where a selection string selects from.
    selection : str or MDAnalysis.AtomGroup
        A selection string (e.g. ``"type 1"``), or the AtomGroup itself.
    role : str
        Name used in error messages.
    required : bool, optional
        Raise :class:`~pfsph.errors.ParameterError` when no atom is selected.

    Returns
    -------
    MDAnalysis.AtomGroup
    """
    if isinstance(selection, AtomGroup):
        group = selection
    elif isinstance(selection, str):
        group = atoms.select_atoms(selection)
    else:
        raise ParameterError(f"{role} must be an AtomGroup or a selection string such as "
                             f"'type {FLUID_TYPE}', got {selection!r}")
    if required and group.n_atoms == 0:
        what = f"selected by {selection!r}" if isinstance(selection, str) else "in the given AtomGroup"
        raise ParameterError(f"no {role} atoms {what} in the trajectory")
    return group


def _positions(points):
    """Positions of an AtomGroup (current frame) or an array, as float64 of shape (N, 3)."""
    return np.asarray(points.positions if isinstance(points, AtomGroup) else points, dtype=float)


def _tree(points, lengths):
    """KD-tree periodic in x, y only (z padded so nothing wraps)."""
    pts = np.array(points, dtype=float)
    pts[:, :2] = np.mod(pts[:, :2], lengths[:2])
    zmin = pts[:, 2].min()
    pts[:, 2] -= zmin
    lz = pts[:, 2].max() * 2.0 + 10.0
    return cKDTree(pts, boxsize=[lengths[0], lengths[1], lz]), zmin


def clusters(points, lengths, cutoff):
    """Label connected clusters of particles closer than ``cutoff``.

    Parameters
    ----------
    points : numpy.ndarray, shape (N, 3)
        Positions, h.
    lengths : array_like
        Box lengths (x, y periodic), h.
    cutoff : float
        Linking distance, h.

    Returns
    -------
    numpy.ndarray of int
        Cluster label per particle, 0 for the largest cluster.
    """
    lengths = np.asarray(lengths, dtype=float)[:3]
    if len(points) == 0:
        raise EmptyClusterError("no fluid particles to cluster")
    tree, _ = _tree(points, lengths)
    pairs = tree.query_pairs(cutoff, output_type="ndarray")
    n = len(points)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    sizes = np.bincount(labels)
    rank = np.empty_like(sizes)
    rank[np.argsort(-sizes, kind="stable")] = np.arange(sizes.size)
    return rank[labels]


def periodic_center(points, lengths):
    """Centre of a cluster in a periodic x-y box (circular mean), h.

    Parameters
    ----------
    points : numpy.ndarray, shape (N, 3)
        Positions of one cluster, h.
    lengths : array_like
        Box lengths, h.

    Returns
    -------
    numpy.ndarray, shape (3,)
        x, y in ``[0, L)``; z is the plain mean.
    """
    lengths = np.asarray(lengths, dtype=float)
    c = np.empty(3)
    for k in range(2):
        ang = 2 * np.pi * points[:, k] / lengths[k]
        c[k] = np.mod(np.arctan2(np.sin(ang).mean(), np.cos(ang).mean()) * lengths[k] / (2 * np.pi),
                      lengths[k])
    c[2] = points[:, 2].mean()
    # refine with the minimum-image mean about the circular estimate
    d = points[:, :2] - c[:2]
    d -= lengths[:2] * np.round(d / lengths[:2])
    c[:2] = np.mod(c[:2] + d.mean(axis=0), lengths[:2])
    return c


def make_whole(points, lengths, center):
    """Positions as one piece around ``center`` (minimum image in x and y).

    Parameters
    ----------
    points : numpy.ndarray, shape (N, 3)
        Positions, possibly split by the periodic boundaries, h.
    lengths : array_like
        Box lengths, h.
    center : array_like, shape (3,)
        The point the pieces gather around, h.

    Returns
    -------
    numpy.ndarray, shape (N, 3)
    """
    lengths = np.asarray(lengths, dtype=float)
    out = np.array(points, dtype=float)
    d = out[:, :2] - center[:2]
    out[:, :2] = center[:2] + d - lengths[:2] * np.round(d / lengths[:2])
    return out


def wall_top(wall_points):
    """Height of the top layer of a flat wall, h (highest wall particle)."""
    if len(wall_points) == 0:
        raise EmptyClusterError(f"the frame has no wall particles; is the wall selection right "
                                f"(default {WALL_SELECTION!r})?")
    return float(np.max(wall_points[:, 2]))


def column_heights(points, wall_level, lengths, cell):
    """Highest particle above the wall per x-y cell.

    Returns
    -------
    heights : numpy.ndarray, shape (nx, ny)
        Height of the highest particle above ``wall_level`` (NaN for empty cells), h.
    index : tuple of numpy.ndarray
        Cell index (i, j) of every particle.
    counts : numpy.ndarray, shape (nx, ny)
        Particles per cell.
    """
    lengths = np.asarray(lengths, dtype=float)
    nx = max(1, int(round(lengths[0] / cell)))
    ny = max(1, int(round(lengths[1] / cell)))
    i = np.floor(np.mod(points[:, 0], lengths[0]) / lengths[0] * nx).astype(int) % nx
    j = np.floor(np.mod(points[:, 1], lengths[1]) / lengths[1] * ny).astype(int) % ny
    heights = np.full((nx, ny), -np.inf)
    np.maximum.at(heights, (i, j), points[:, 2] - wall_level)
    counts = np.zeros((nx, ny), dtype=int)
    np.add.at(counts, (i, j), 1)
    heights[counts == 0] = np.nan
    return heights, (i, j), counts


def select_drop(fluid, lengths, wall_level=None, cutoff=0.6, film_height=None, cell=1.0):
    """Particles of the main drop.

    The main drop is the largest connected cluster (linking distance ``cutoff``);
    with ``film_height`` set, cluster particles standing in x-y cells whose fluid
    column is lower than ``film_height`` above the wall (a film joined to the
    drop) are dropped, and the largest remaining cluster is kept.

    Parameters
    ----------
    fluid : numpy.ndarray, shape (N, 3)
        Fluid positions, h.
    lengths : array_like
        Box lengths, h.
    wall_level : float or numpy.ndarray of shape (N,), optional
        Top of the wall, h, or the wall's height under each fluid particle (a rough wall,
        :class:`SurfaceMap`); needed with ``film_height``.
    cutoff : float, optional
        Cluster linking distance, h.
    film_height : float, optional
        Column height below which fluid counts as film, h (e.g. 1.0 for the
        paper's 0.3-0.5 h films).
    cell : float, optional
        Cell size of the column-height map, h.

    Returns
    -------
    numpy.ndarray of bool, shape (N,)
    """
    fluid = np.asarray(fluid, dtype=float)
    labels = clusters(fluid, lengths, cutoff)
    mask = labels == 0
    if film_height is not None:
        if wall_level is None:
            raise ParameterError("select_drop needs wall_level when film_height is given")
        level = np.asarray(wall_level, dtype=float)
        heights, (i, j), _ = column_heights(fluid[mask], level[mask] if level.ndim else level, lengths, cell)
        tall = np.nan_to_num(heights, nan=-np.inf) >= film_height
        keep = tall[i, j]
        if not np.any(keep):
            raise FilmOnlyError(
                f"no fluid column reaches film_height = {film_height} h above the wall: only film is left"
            )
        idx = np.flatnonzero(mask)
        mask = np.zeros(len(fluid), bool)
        sub = idx[keep]
        sub_labels = clusters(fluid[sub], lengths, cutoff)
        mask[sub[sub_labels == 0]] = True
    return mask


def check_on_wall(drop, base, tolerance):
    """Raise :class:`DropNotOnWallError` unless the drop reaches the wall.

    Parameters
    ----------
    drop : numpy.ndarray, shape (N, 3)
        Whole drop positions, h.
    base : float
        Height of the solid surface, h.
    tolerance : float
        Largest admissible gap between the lowest drop particle and ``base``, h.
    """
    gap = float(drop[:, 2].min() - base)
    if gap > tolerance:
        raise DropNotOnWallError(
            f"the drop does not touch the wall: its lowest particle is {gap:.3f} h above the "
            f"surface (tolerance {tolerance} h)"
        )
    return gap


@dataclass(frozen=True)
class MainDrop:
    """The main drop of one frame, made whole across the periodic x-y boundary.

    Attributes
    ----------
    positions : numpy.ndarray, shape (n, 3)
        Drop particle positions, whole (one piece about ``center``), h.
    mask : numpy.ndarray of bool, shape (N,)
        Which of the ``N`` fluid particles given to :func:`main_drop` belong to the drop.
    center : numpy.ndarray, shape (3,)
        Periodic centre (:func:`periodic_center`): x, y in ``[0, L)``, z the mean, h.
    wall_top : float or None
        Height of the wall's top layer (:func:`wall_top`), h; None without a wall.
    """

    positions: np.ndarray
    mask: np.ndarray
    center: np.ndarray
    wall_top: float | None = None

    @property
    def indices(self):
        """Indices of the drop particles among the fluid particles given, shape (n,)."""
        return np.flatnonzero(self.mask)

    @property
    def n_particles(self):
        """Number of drop particles."""
        return int(len(self.positions))

    @property
    def com(self):
        """Centre of mass of the whole drop (equal masses), h; x, y may lie outside ``[0, L)``."""
        return self.positions.mean(axis=0)


def main_drop(fluid, lengths, wall=None, cutoff=0.6, film_height=None, cell=1.0, surface=None):
    """The main drop of one frame: largest cluster, film cut, made whole, centred.

    Parameters
    ----------
    fluid : numpy.ndarray, shape (N, 3), or MDAnalysis.AtomGroup
        Fluid particle positions (an AtomGroup gives those of the current frame), h.
    lengths : array_like
        Box lengths (x, y periodic; the first three entries of ``ts.dimensions``), h.
    wall : numpy.ndarray, shape (M, 3), or MDAnalysis.AtomGroup, optional
        Wall particle positions; the top layer becomes :attr:`MainDrop.wall_top`.
        Needed with ``film_height``.
    cutoff : float, optional
        Cluster linking distance, h.
    film_height : float, optional
        Fluid columns lower than this above the wall are film, not drop, h
        (see :func:`select_drop`).
    cell : float, optional
        Cell size of the column-height map of the film cut, h.
    surface : SurfaceMap, optional
        The wall's height under any point (a rough wall): the film cut measures columns above it,
        and :attr:`MainDrop.wall_top` is its highest point; ``wall`` is then not needed.

    Returns
    -------
    MainDrop

    Raises
    ------
    EmptyClusterError
        No fluid particles, an empty wall, or only film left.
    """
    fluid = _positions(fluid)
    lengths = np.asarray(lengths, dtype=float)[:3]
    if surface is not None:
        top, level = surface.top, surface(fluid[:, 0], fluid[:, 1])
    else:
        top = level = None if wall is None else wall_top(_positions(wall))
    mask = select_drop(fluid, lengths, level, cutoff, film_height, cell)
    pts = fluid[mask]
    center = periodic_center(pts, lengths)
    return MainDrop(make_whole(pts, lengths, center), mask, center, top)


class SurfaceMap:
    """The height of a wall's top under any x-y point: for walls that are not flat (rough walls).

    The wall particles are binned into x-y cells of about ``cell``; a cell's height is its highest
    wall particle (a cell without one takes the highest of its neighbours).  The height under a
    point is the highest of the 3 x 3 cells around the point's cell: a fluid particle rests on the
    highest wall particle within about one cell, not only on the one below it.  x and y are periodic.

    Parameters
    ----------
    wall_points : numpy.ndarray, shape (M, 3)
        Wall particle positions, h (a scene's data file: :meth:`from_data`).
    lengths : array_like
        Box lengths (x, y periodic), h; the box starts at ``origin``.
    cell : float, optional
        Cell edge, h (default 0.3: about the particle spacing of a wall of density 39.2, so that each
        cell holds a particle column).
    origin : array_like, optional
        Lower box corner in x, y, h.
    """

    def __init__(self, wall_points, lengths, cell=0.3, origin=(0.0, 0.0)):
        pts = _positions(wall_points)
        if len(pts) == 0:
            raise EmptyClusterError("a surface map needs wall particles; none given")
        if not (np.isfinite(cell) and cell > 0):
            raise ParameterError(f"surface map cell must be a positive number of h, got {cell!r}")
        self.lengths = np.asarray(lengths, dtype=float)[:2]
        self.origin = np.asarray(origin, dtype=float)[:2]
        self.shape = tuple(max(1, int(self.lengths[k] // cell)) for k in range(2))
        i, j = self._cells(pts[:, 0], pts[:, 1])
        tops = np.full(self.shape, -np.inf)
        np.maximum.at(tops, (i, j), pts[:, 2])
        for _ in range(max(self.shape)):  # cells without a wall particle: their neighbours' height
            empty = ~np.isfinite(tops)
            if not empty.any():
                break
            tops[empty] = self._around(tops)[empty]
        self.cell_tops = tops
        self.tops = self._around(tops)
        self.top = float(tops.max())

    @staticmethod
    def _around(tops):
        return np.max([np.roll(np.roll(tops, di, 0), dj, 1) for di in (-1, 0, 1) for dj in (-1, 0, 1)], axis=0)

    def _cells(self, x, y):
        cells = []
        for k, v in enumerate((x, y)):
            frac = np.mod(np.asarray(v, dtype=float) - self.origin[k], self.lengths[k]) / self.lengths[k]
            cells.append(np.minimum((frac * self.shape[k]).astype(int), self.shape[k] - 1))
        return cells

    def __call__(self, x, y):
        """The wall's height under the points (x, y), h (periodic: any x, y)."""
        i, j = self._cells(x, y)
        return self.tops[i, j]

    @classmethod
    def from_data(cls, path, cell=0.3, wall_type=WALL_TYPE):
        """The surface of the wall of a LAMMPS data file (a scene of :mod:`pfsph.scene`)."""
        from ..dumpio import read_data

        scene = read_data(path)
        wall = scene.positions[scene.types == wall_type]
        if len(wall) == 0:
            raise EmptyClusterError(f"data file {str(path)!r} holds no wall particles (type {wall_type})")
        return cls(wall, scene.lengths, cell=cell, origin=scene.box[:2, 0])
