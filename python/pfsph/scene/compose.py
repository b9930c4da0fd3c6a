"""Composing scenes: a fluid film on a wall, a drop put on a wall, and the gravity of an inclined wall.

* :func:`prewet`: a film of given thickness that follows any wall's surface;
* :func:`place_droplet`: a drop resting on (or a gap above) a wall, film or not;
* :func:`gravity_vector`: the body force of eq. 23.  Inclined walls are never
  rotated: the paper tilts gravity instead.
"""

import math

import numpy as np

from ..errors import check_positive, EmptyClusterError, ParameterError
from ..params import H, NUMBER_DENSITY, spacing
from .core import FLUID, Scene


def prewet(wall, thickness, density=NUMBER_DENSITY, seed=0):
    """Add a fluid film of given thickness on top of any wall.

    The film carries ``density * thickness`` particles per unit wall area, in
    ``max(1, round(thickness / a))`` layers that follow the wall's surface at
    heights ``(k + 1/2) * thickness / layers`` above it, at random x, y.

    Parameters
    ----------
    wall : Scene
        A scene with a wall (from :func:`~pfsph.scene.flat_wall` or :func:`~pfsph.scene.rough_wall`).
    thickness : float
        Film thickness, h (paper: 0.3-0.5 h).
    density : float, optional
        Number density of the film, 1/h^3.
    seed : int, optional
        Seed of the film positions.

    Returns
    -------
    Scene
        The wall plus the film (fluid); ``film`` records it.  The wall's surface,
        height map and density are kept.
    """
    if wall.surface is None:
        raise ParameterError("prewet needs a scene with a wall surface (flat_wall or rough_wall)")
    t = check_positive("film thickness", thickness)
    n = check_positive("density", density)
    lx, ly = wall.lengths[:2]
    layers = max(1, int(round(t / spacing(n))))
    per_layer = int(round(n * t * lx * ly / layers))
    rng = np.random.default_rng(seed)
    chunks = []
    for k in range(layers):
        xy = rng.random((per_layer, 2)) * [lx, ly] + wall.box[:2, 0]
        zk = wall.surface(xy[:, 0], xy[:, 1]) + (k + 0.5) * t / layers
        chunks.append(np.column_stack([xy, zk]))
    film = np.vstack(chunks)
    if film[:, 2].max() >= wall.box[2, 1]:
        raise ParameterError("the film does not fit below the top of the box")
    meta = dict(wall.metadata)
    meta["kind"] = f"prewetted-{wall.metadata.get('kind', 'wall')}"
    return Scene(np.vstack([wall.positions, film]),
                 np.concatenate([wall.types, np.full(len(film), FLUID)]),
                 wall.box.copy(), dict(wall.masses), meta, wall.surface,
                 height_map=wall.height_map, density=wall.density,
                 film={"thickness": t, "density": n, "layers": layers, "n_particles": int(len(film)),
                       "seed": seed})


def place_droplet(wall, drop, x=None, y=None, gap=0.0, clearance=None, lz=None):
    """Put a drop on (or a small gap above) a wall scene.

    Parameters
    ----------
    wall : Scene
        Wall, possibly prewetted (:func:`prewet`).
    drop : Scene
        Drop from :func:`~pfsph.scene.droplet` or :func:`~pfsph.scene.carve_droplet` (fluid only).
    x, y : float, optional
        Horizontal position of the drop's centre, h (default: box centre).
    gap : float, optional
        Extra height between the resting position and the drop, h.  The paper
        "slowly brings" drops into contact: a gap of ~0.5 h lets gravity do it.
    clearance : float, optional
        Distance of the drop's lowest particle above the highest wall (or film)
        point under its footprint, h (default: the spacing ``a`` of the wall,
        ``wall.density**(-1/3)``).
    lz : float, optional
        New box height, h (default: the wall's, enlarged to hold the drop plus h).

    Returns
    -------
    Scene
        Wall + drop; film particles closer than ``a/2`` to a drop particle are removed.
        The wall's surface, height map, density and film are kept; ``metadata``
        records the wall, the drop and the placement.  Inclination is set in the
        deck through gravity (:func:`gravity_vector`).
    """
    if wall.surface is None:
        raise ParameterError("place_droplet needs a scene with a wall surface")
    if drop.n_fluid == 0:
        raise EmptyClusterError("the drop holds no fluid particles")
    gap = float(gap)
    if gap < 0:
        raise ParameterError(f"gap must be >= 0, got {gap}")
    a = spacing(wall.density)
    clearance = a if clearance is None else float(clearance)
    lx, ly = wall.lengths[:2]
    cx = wall.box[0, 0] + lx / 2 if x is None else float(x)
    cy = wall.box[1, 0] + ly / 2 if y is None else float(y)
    dpos = drop.positions - drop.positions.mean(axis=0)
    extent = np.ptp(dpos[:, :2], axis=0)
    if extent[0] >= lx or extent[1] >= ly:
        raise ParameterError(
            f"the drop ({extent[0]:.2f} x {extent[1]:.2f} h) does not fit the box ({lx:.2f} x {ly:.2f} h)"
        )
    xs = dpos[:, 0] + cx
    ys = dpos[:, 1] + cy
    base = wall.surface(xs, ys)
    if wall.film:
        base = base + wall.film["thickness"]
    shift = np.max(base - dpos[:, 2]) + clearance + gap
    placed = np.column_stack([xs, ys, dpos[:, 2] + shift])
    positions, types = wall.positions, wall.types
    if wall.film:
        from scipy.spatial import cKDTree

        tree = cKDTree(np.column_stack([np.mod(placed[:, :2], [lx, ly]), placed[:, 2]]), boxsize=None)
        fl = types == FLUID
        wrapped = np.column_stack([np.mod(positions[:, :2], [lx, ly]), positions[:, 2]])
        dist, _ = tree.query(wrapped[fl], distance_upper_bound=a / 2)
        keep = np.ones(len(types), bool)
        keep[np.flatnonzero(fl)[np.isfinite(dist)]] = False
        positions, types = positions[keep], types[keep]
    top_needed = placed[:, 2].max() + H
    box = wall.box.copy()
    box[2, 1] = max(box[2, 1], top_needed) if lz is None else float(lz)
    if box[2, 1] < top_needed:
        raise ParameterError(f"lz = {lz} h is too low for the drop (needs {top_needed:.2f} h)")
    meta = dict(wall.metadata)
    meta["kind"] = f"droplet-on-{wall.metadata.get('kind', 'wall')}"
    meta["wall"] = wall.record()
    meta["drop"] = drop.record()
    meta["placement"] = {"x": cx, "y": cy, "gap": gap, "clearance": clearance,
                         "lowest_drop_z": float(placed[:, 2].min())}
    return Scene(np.vstack([positions, placed]),
                 np.concatenate([types, np.full(len(placed), FLUID)]),
                 box, dict(wall.masses), meta, wall.surface,
                 height_map=wall.height_map, density=wall.density, film=wall.film)


def gravity_vector(g, alpha_deg):
    """Body force of an inclined wall, eq. 23 (the wall stays horizontal).

    Parameters
    ----------
    g : float
        Magnitude of the gravitational acceleration, h per time unit squared
        (the paper's sliding drops: 0.0001139, :data:`pfsph.params.PAPER` ``.g_sliding``).
    alpha_deg : float
        Inclination of the wall from the horizontal, degrees (0-90).

    Returns
    -------
    numpy.ndarray, shape (3,)
        ``g (cos(90 deg - alpha), 0, -sin(90 deg - alpha))``; the drop runs downhill in +x.
    """
    g = float(g)
    if g < 0 or not math.isfinite(g):
        raise ParameterError(f"g must be non-negative and finite, got {g}")
    alpha = float(alpha_deg)
    if not (0.0 <= alpha <= 90.0):
        raise ParameterError(f"inclination alpha must lie in [0, 90] degrees, got {alpha_deg!r}")
    beta = math.radians(90.0 - alpha)
    return np.array([g * math.cos(beta), 0.0, -g * math.sin(beta)])
