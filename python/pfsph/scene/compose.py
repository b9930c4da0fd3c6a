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
from .walls import column_grid


#: Height of the first lattice film layer above the wall's top particles, in particle spacings a (0.147 h
#: at n = 39.2): a full layer there starts at a mean summed density of 38.3 (rho0 = 39.2, largest 43.7,
#: below the van der Waals singularity scale/b = 51); at 0.1 h the largest is 47.3, and random x, y at
#: 0.15 h reach 51.9, where fix pfsph/density stops at step 0 (docs/films_roughness.md, "Films").
FILM_BASE = 0.5


def _lattice_film(wall, count, n, seed):
    """``count`` film particles on the wall's column grid, layer by layer from the bottom (see :func:`prewet`)."""
    meta = wall.metadata.get("parameters", {})
    lx, ly = wall.lengths[:2]
    if "grid" in meta:
        nx, ny = (int(v) for v in meta["grid"])
        ax, ay = lx / nx, ly / ny
    else:
        nx, ny, ax, ay, _ = column_grid(lx, ly, wall.density or n)
    a = spacing(n)
    x0, y0 = wall.box[0, 0], wall.box[1, 0]
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    # column tops, and the highest top of the 3 x 3 columns around each column (periodic)
    tops = np.asarray(wall.surface(x0 + (ii + 0.5) * ax, y0 + (jj + 0.5) * ay), dtype=float).reshape(nx, ny)
    around = np.max([np.roll(np.roll(tops, di, 0), dj, 1) for di in (-1, 0, 1) for dj in (-1, 0, 1)], axis=0)
    # hollow sites (i ax, j ay): the highest of the four columns around them
    hollow = np.max([np.roll(np.roll(tops, di, 0), dj, 1) for di in (0, 1) for dj in (0, 1)], axis=0)
    rng = np.random.default_rng(seed)
    chunks, left, k = [], int(count), 0
    while left > 0:
        off, base = (0.0, hollow) if k % 2 == 0 else (0.5, around)
        xy = np.column_stack([x0 + (ii.ravel() + off) * ax, y0 + (jj.ravel() + off) * ay])
        z = base.ravel() + (FILM_BASE + k) * a
        take = min(left, len(xy))
        pick = np.sort(rng.choice(len(xy), take, replace=False)) if take < len(xy) else np.arange(take)
        chunks.append(np.column_stack([xy[pick], z[pick]]))
        left -= take
        k += 1
    return np.vstack(chunks), k


def prewet(wall, thickness, density=NUMBER_DENSITY, seed=0, placement="lattice"):
    """Add a fluid film of given thickness on top of any wall.

    The film carries ``round(density * thickness * area)`` particles, a mass-equivalent thickness
    ``thickness``.  Two placements:

    * ``"lattice"`` (runnable as it is): layers on the wall's column grid, filled from the bottom.
      Layer 0 holds one particle per hollow of the wall's top layer (the corner of four columns,
      ``(i a_x, j a_y)``), ``FILM_BASE * a`` above the highest of those columns; layer 1 sits above the
      columns, stacked into the hollows of layer 0, one spacing ``a`` higher, and so on.  A full layer
      is a mass-equivalent thickness of ``1 / (n a_x a_y) = a`` (0.294 h at n = 39.2): a 0.3 h film is
      one full layer plus 2 % in the next, a 0.5 h film a full layer and 72 % of the next.  The sites of
      the top, partly filled layer are drawn at random (``seed``).
    * ``"random"``: ``max(1, round(thickness / a))`` layers that follow the wall's surface at heights
      ``(k + 1/2) * thickness / layers`` above it, at random x, y.  Pairs closer than ``a`` give summed
      densities beyond the singularity of the van der Waals EOS (51 at the calibrated scale): LAMMPS
      refuses such a film at step 0.  For analyses of synthetic films only.

    Parameters
    ----------
    wall : Scene
        A scene with a wall (from :func:`~pfsph.scene.flat_wall` or :func:`~pfsph.scene.rough_wall`).
    thickness : float
        Film thickness (mass-equivalent), h (paper: 0.3-0.5 h).
    density : float, optional
        Number density of the film, 1/h^3.
    seed : int, optional
        Seed of the film positions (of the sites of the partly filled layer, for ``"lattice"``).
    placement : {"lattice", "random"}, optional
        See above.

    Returns
    -------
    Scene
        The wall plus the film (fluid); ``film`` records it.  The wall's surface,
        height map, density and masses are kept.

    Raises
    ------
    ParameterError
        If ``wall`` has no surface (a bare drop, a fluid box), or the film does not
        fit between the top of the wall and the top of the box.
    """
    if wall.surface is None:
        raise ParameterError(f"prewet needs a scene with a wall surface (flat_wall or rough_wall); the "
                             f"{wall.metadata.get('kind', 'scene')!r} scene has none")
    t = check_positive("film thickness", thickness)
    n = check_positive("density", density)
    lx, ly = wall.lengths[:2]
    high = _wall_high(wall)
    if high + t > wall.box[2, 1]:
        raise ParameterError(
            f"a film of thickness {t} h on a wall whose top is at {high:.3f} h does not fit below the "
            f"top of the box (lz = {wall.box[2, 1]:.3f} h)"
        )
    if placement == "lattice":
        count = int(round(n * t * lx * ly))
        if count < 1:
            raise ParameterError(f"a film of thickness {t} h on {lx:g} x {ly:g} h holds no particle")
        film, layers = _lattice_film(wall, count, n, seed)
    elif placement == "random":
        layers = max(1, int(round(t / spacing(n))))
        per_layer = int(round(n * t * lx * ly / layers))
        rng = np.random.default_rng(seed)
        chunks = []
        for k in range(layers):
            xy = rng.random((per_layer, 2)) * [lx, ly] + wall.box[:2, 0]
            zk = wall.surface(xy[:, 0], xy[:, 1]) + (k + 0.5) * t / layers
            chunks.append(np.column_stack([xy, zk]))
        film = np.vstack(chunks)
    else:
        raise ParameterError(f"film placement must be 'lattice' or 'random', got {placement!r}")
    if film[:, 2].max() >= wall.box[2, 1]:
        raise ParameterError("the film does not fit below the top of the box")
    meta = dict(wall.metadata)
    meta["kind"] = f"prewetted-{wall.metadata.get('kind', 'wall')}"
    return Scene(np.vstack([wall.positions, film]),
                 np.concatenate([wall.types, np.full(len(film), FLUID)]),
                 wall.box.copy(), dict(wall.masses), meta, wall.surface,
                 height_map=wall.height_map, density=wall.density,
                 film={"thickness": t, "density": n, "layers": layers, "n_particles": int(len(film)),
                       "seed": seed, "placement": placement,
                       "height": float(np.max(film[:, 2] - wall.surface(film[:, 0], film[:, 1])))})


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
        The wall's surface, height map, density, film and wall mass are kept, the
        fluid mass is the drop's; ``metadata``
        records the wall, the drop and the placement.  Inclination is set in the
        deck through gravity (:func:`gravity_vector`).

    Raises
    ------
    ParameterError
        If ``wall`` has no surface, the drop comes within h of its periodic image
        (its width plus h exceeds the box), a given ``lz`` leaves less than h above
        the drop, ``gap`` is negative, or the drop's fluid mass differs from the film's.
    """
    if wall.surface is None:
        raise ParameterError(f"place_droplet needs a scene with a wall surface; the "
                             f"{wall.metadata.get('kind', 'scene')!r} scene has none")
    if drop.n_fluid == 0:
        raise EmptyClusterError("the drop holds no fluid particles")
    masses = dict(wall.masses)
    masses[FLUID] = float(drop.masses.get(FLUID, 1.0))
    if wall.n_fluid and float(wall.masses.get(FLUID, 1.0)) != masses[FLUID]:
        raise ParameterError(f"the drop's fluid mass {masses[FLUID]:g} differs from the film's "
                             f"{float(wall.masses.get(FLUID, 1.0)):g}: one atom type has one mass")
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
    if extent[0] + H > lx or extent[1] + H > ly:
        raise ParameterError(
            f"the drop ({extent[0]:.2f} x {extent[1]:.2f} h) does not fit the periodic box "
            f"({lx:.2f} x {ly:.2f} h): it must stay one kernel support h = {H:g} from its periodic image"
        )
    xs = dpos[:, 0] + cx
    ys = dpos[:, 1] + cy
    base = wall.surface(xs, ys)
    if wall.film:  # above the film's highest particle (a lattice film's top layer may exceed its thickness)
        base = base + max(wall.film["thickness"], wall.film.get("height", 0.0))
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
        raise ParameterError(f"lz = {lz} h is too low for the drop: its top is at {placed[:, 2].max():.2f} h, "
                             f"so the box needs lz >= {top_needed:.2f} h")
    meta = dict(wall.metadata)
    meta["kind"] = f"droplet-on-{wall.metadata.get('kind', 'wall')}"
    meta["wall"] = wall.record()
    meta["drop"] = drop.record()
    meta["placement"] = {"x": cx, "y": cy, "gap": gap, "clearance": clearance,
                         "lowest_drop_z": float(placed[:, 2].min())}
    return Scene(np.vstack([positions, placed]),
                 np.concatenate([types, np.full(len(placed), FLUID)]),
                 box, masses, meta, wall.surface,
                 height_map=wall.height_map, density=wall.density, film=wall.film)


def _wall_high(wall):
    """The highest point of a wall scene's top, h: ``metadata["wall_top"]``, else its highest wall particle."""
    high = wall.metadata.get("wall_top")
    if high is None:
        walls = wall.positions[wall.types != FLUID, 2]
        high = walls.max() if len(walls) else wall.box[2, 0]
    return float(high)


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
