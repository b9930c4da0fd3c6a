"""Finding the drop among fluid particles: clusters, films, periodic images, wall level.

Shared by the contact-angle, kinematics, film and surface-tension analyses.
Boxes are MDAnalysis-style, starting at the origin; x and y are periodic, z is not.
"""

import numpy as np
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from ..errors import DropNotOnWallError, EmptyClusterError, ParameterError


def select_type(universe, atom_type, role):
    """Atoms of one type, or ParameterError naming the role ("fluid", "wall") if there are none."""
    atoms = universe.select_atoms(f"type {atom_type}")
    if atoms.n_atoms == 0:
        raise ParameterError(f"no atoms of {role} type {atom_type} in the trajectory")
    return atoms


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
    from scipy.sparse import coo_matrix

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
    lengths : array_like
        Box lengths, h.
    center : array_like, shape (3,)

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
        raise EmptyClusterError("the frame has no wall particles (type 2); is the wall type right?")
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
    wall_level : float, optional
        Top of the wall, h; needed with ``film_height``.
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
            raise ValueError("select_drop needs wall_level when film_height is given")
        heights, (i, j), _ = column_heights(fluid[mask], wall_level, lengths, cell)
        tall = np.nan_to_num(heights, nan=-np.inf) >= film_height
        keep = tall[i, j]
        if not np.any(keep):
            raise EmptyClusterError(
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
