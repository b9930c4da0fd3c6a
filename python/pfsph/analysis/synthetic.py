"""Synthetic particle configurations of known geometry, for validating the analyses.

A spherical cap of contact angle ``theta`` is filled with particles at number
density ``n`` -- a jittered lattice like a relaxed SPH fluid, or uniformly
random positions -- and put
on a lattice wall whose top layer lies half a particle spacing below the cap's
base plane -- the convention of :mod:`pfsph.analysis.contact_angle`.  A shear
``x -> x + k (z - z_base)`` tilts the cap like a drop on an inclined wall: for
``theta = 90`` its front (+x) angle is ``90 + atan(k)`` and its rear angle
``90 - atan(k)``.

Films of known shape and mass: :func:`film_on_wall` (one full lattice layer with holes or patches cut
out of it, for the film-stability classifier) and :func:`cap_with_film_patch` (a cap and a trailing
film patch of known particle count, for the film analysis).
"""

import numpy as np

from ..errors import ParameterError
from ..params import FLUID_TYPE, NUMBER_DENSITY, WALL_TYPE, spacing
from ..scene import fcc_ball, flat_wall


def cap_geometry(theta_deg, volume):
    """Sphere radius, base radius and height of a cap of given angle and volume.

    Parameters
    ----------
    theta_deg : float
        Contact angle, degrees (0, 180).
    volume : float
        Cap volume, h^3.

    Returns
    -------
    tuple of float
        ``(R, base_radius, height)``, h.
    """
    th = np.radians(theta_deg)
    if not (0 < th < np.pi):
        raise ParameterError(f"contact angle must lie in (0, 180) degrees, got {theta_deg!r}")
    f = (2 - 3 * np.cos(th) + np.cos(th) ** 3) / 3.0
    r = (volume / (np.pi * f)) ** (1.0 / 3.0)
    return float(r), float(r * np.sin(th)), float(r * (1 - np.cos(th)))


def spherical_cap(theta_deg, volume, density=NUMBER_DENSITY, seed=0, shear=0.0, z_base=None, box_xy=None,
                  wall_thickness=1.0, placement="jittered", jitter=0.15):
    """Random particles filling a spherical cap on a flat lattice wall.

    Parameters
    ----------
    theta_deg : float
        Contact angle of the cap, degrees.
    volume : float
        Cap volume, h^3.
    density : float, optional
        Number density of fluid and wall, 1/h^3.
    seed : int, optional
        Seed of the fluid positions.
    placement : {"jittered", "random"}
        ``"jittered"``: a randomly rotated fcc lattice at density n with
        Gaussian jitter ``jitter * n**(-1/3)`` per coordinate, like a relaxed
        SPH fluid; ``"random"``: uniform (Poisson) positions, the noisiest case.
    jitter : float, optional
        Jitter of the lattice positions in units of the spacing.
    shear : float, optional
        Shear ``k`` applied to the fluid, ``x -> x + k (z - z_base)``.
    z_base : float, optional
        Base plane, h (default: half a spacing above the wall's top layer).
    box_xy : float, optional
        Edge of the square periodic box, h (default: cap diameter + 6 h).
    wall_thickness : float, optional
        Wall thickness, h.

    Returns
    -------
    dict
        ``positions`` (N, 3), ``types`` (N,), ``box`` (3, 2), ``z_base``,
        ``center`` (x, y of the cap axis), ``radius``, ``base_radius``, ``height``.
    """
    r, rb, hc = cap_geometry(theta_deg, volume)
    diameter = 2 * (r if theta_deg > 90 else rb)
    lxy = float(box_xy) if box_xy is not None else diameter + 2 * abs(shear) * hc + 6.0
    wall = flat_wall(lxy, lxy, thickness=wall_thickness, density=density, lz=hc + 30.0)
    top = wall.metadata["wall_top"]
    zb = top + 0.5 * spacing(density) if z_base is None else float(z_base)
    c = np.array([lxy / 2, lxy / 2, zb - r * np.cos(np.radians(theta_deg))])
    if placement == "random":
        count = int(round(density * volume))
        rng = np.random.default_rng(seed)
        half = r if theta_deg > 90 else rb
        chunks, have = [], 0
        while have < count:
            trial = rng.random((2 * count, 3)) * [2 * half, 2 * half, hc] + [c[0] - half, c[1] - half, zb]
            inside = np.einsum("ij,ij->i", trial - c, trial - c) <= r * r
            chunks.append(trial[inside])
            have += int(inside.sum())
        fluid = np.vstack(chunks)[:count]
    elif placement == "jittered":
        rng = np.random.default_rng(seed)
        ball = fcc_ball(r + 1.0, density)
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        ball = ball @ q.T
        ball += rng.normal(scale=jitter * spacing(density), size=ball.shape)
        fluid = ball + c
        keep = (np.einsum("ij,ij->i", fluid - c, fluid - c) <= r * r) & (fluid[:, 2] >= zb)
        fluid = fluid[keep]
    else:
        raise ParameterError(f"placement must be 'random' or 'jittered', got {placement!r}")
    fluid[:, 0] += shear * (fluid[:, 2] - zb)
    lz = max(wall.box[2, 1], fluid[:, 2].max() + 2.0)
    pos = np.vstack([wall.positions, fluid])
    types = np.concatenate([np.full(len(wall.positions), WALL_TYPE), np.full(len(fluid), FLUID_TYPE)])
    box = np.array([[0.0, lxy], [0.0, lxy], [0.0, lz]])
    return {"positions": pos, "types": types, "box": box, "z_base": zb, "center": c[:2],
            "radius": r, "base_radius": rb, "height": hc}


def dump_table(positions, types, velocities=None, extra=None):
    """Rows ``id type x y z [vx vy vz] [extra...]`` for :func:`pfsph.dumpio.write_dump`."""
    n = len(types)
    cols = [np.arange(1, n + 1), np.asarray(types), np.asarray(positions)]
    if velocities is not None:
        cols.append(np.asarray(velocities))
    if extra is not None:
        cols.append(np.asarray(extra).reshape(n, -1))
    return np.column_stack(cols)


def _monolayer_sites(wall, density):
    """Hollow sites of a flat wall's top layer (the first layer of a lattice film) and their height."""
    from ..scene.compose import FILM_BASE

    nx, ny = wall.metadata["parameters"]["grid"]
    lx, ly = wall.lengths[:2]
    ii, jj = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    xy = np.column_stack([ii.ravel() * lx / nx, jj.ravel() * ly / ny])
    return xy, wall.metadata["wall_top"] + FILM_BASE * spacing(density)


def film_on_wall(lx, ly, keep=None, lift=None, density=NUMBER_DENSITY, wall_thickness=1.0, lz=6.0):
    """One full lattice layer of film on a flat wall, kept only where ``keep(x, y)`` is True.

    The film is the first layer of :func:`pfsph.scene.prewet`'s lattice (one particle per hollow
    of the wall's top layer, a mass-equivalent thickness of one spacing ``a``); ``keep`` cuts holes
    or patches of known shape out of it.  With ``lift`` the particles cut out are not removed but
    lifted by ``lift`` above their sites (fluid gathered off the wall), so that films of different
    shapes have the same particles, in the same order, and make the frames of one dump.

    Parameters
    ----------
    lx, ly : float
        Box lengths, h.
    keep : callable, optional
        ``keep(x, y) -> bool array``: which sites hold a particle (default all).
    lift : float, optional
        Height by which the particles of the other sites are lifted, h (default: they are removed).
    density : float, optional
        Number density of wall and film, 1/h^3.
    wall_thickness, lz : float, optional
        Wall thickness and box height, h.

    Returns
    -------
    dict
        ``positions``, ``types``, ``box`` (as :func:`spherical_cap`), ``n_film`` (particles on the
        wall), ``n_sites`` (sites of a full layer) and ``wall_top``.
    """
    wall = flat_wall(lx, ly, thickness=wall_thickness, density=density, lz=lz)
    xy, z = _monolayer_sites(wall, density)
    mask = np.ones(len(xy), bool) if keep is None else np.asarray(keep(xy[:, 0], xy[:, 1]), dtype=bool)
    if lift is None:
        film = np.column_stack([xy[mask], np.full(int(mask.sum()), z)])
    else:
        film = np.column_stack([xy, np.where(mask, z, z + float(lift))])
    pos = np.vstack([wall.positions, film])
    types = np.concatenate([np.full(len(wall.positions), WALL_TYPE), np.full(len(film), FLUID_TYPE)])
    return {"positions": pos, "types": types, "box": wall.box.copy(), "n_film": int(mask.sum()),
            "n_sites": int(len(xy)), "wall_top": wall.metadata["wall_top"]}


def cap_with_film_patch(theta_deg, volume, patch, box_xy, density=NUMBER_DENSITY, seed=0):
    """A spherical cap (:func:`spherical_cap`, jittered lattice) and a film patch of known particle count.

    The patch is one full lattice layer (:func:`film_on_wall`) on the rectangle ``patch`` of the wall,
    a trailing film of known mass left behind a drop.

    Parameters
    ----------
    theta_deg, volume : float
        Contact angle (degrees) and volume (h^3) of the cap, centred in the box.
    patch : tuple of float
        ``(x0, x1, y0, y1)``: the film's rectangle on the wall, h (it must not reach under the cap).
    box_xy : float
        Edge of the square periodic box, h.
    density : float, optional
        Number density, 1/h^3.
    seed : int, optional
        Seed of the cap's lattice.

    Returns
    -------
    dict
        As :func:`spherical_cap`, plus ``n_cap`` and ``n_patch`` (particles of the cap and of the film).
    """
    cap = spherical_cap(theta_deg, volume, density=density, seed=seed, box_xy=box_xy)
    x0, x1, y0, y1 = patch
    wall = flat_wall(box_xy, box_xy, density=density, lz=cap["box"][2, 1])
    xy, z = _monolayer_sites(wall, density)
    inside = (xy[:, 0] >= x0) & (xy[:, 0] < x1) & (xy[:, 1] >= y0) & (xy[:, 1] < y1)
    film = np.column_stack([xy[inside], np.full(int(inside.sum()), z)])
    d = np.hypot(film[:, 0] - cap["center"][0], film[:, 1] - cap["center"][1])
    reach = cap["radius"] if theta_deg > 90 else cap["base_radius"]
    if np.any(d < reach + 0.5):
        raise ParameterError(f"the film patch {patch} reaches under the cap (base radius {reach:.2f} h)")
    n_cap = int(np.count_nonzero(cap["types"] == FLUID_TYPE))
    out = dict(cap)
    out["positions"] = np.vstack([cap["positions"], film])
    out["types"] = np.concatenate([cap["types"], np.full(len(film), FLUID_TYPE)])
    out.update(n_cap=n_cap, n_patch=int(len(film)))
    return out
