"""Drops of fluid: spheres placed at random or on a lattice, and spheres cut out of relaxed bulk fluid.

* :func:`droplet`: a sphere of radius R at number density n, random or fcc;
* :func:`carve_droplet`: the paper's drop start, a sphere cut out of periodic
  fluid relaxed with :func:`pfsph.scene.relaxation_deck`;
* :func:`fcc_ball`: fcc lattice points inside a sphere.

A drop is fluid only; :func:`pfsph.scene.place_droplet` puts it on a wall.
"""

import math

import numpy as np

from ..dumpio import read_data
from ..errors import check_positive, EmptyClusterError, ParameterError
from ..params import H, NUMBER_DENSITY
from .core import FLUID, Scene


def droplet(radius=None, n_particles=None, density=NUMBER_DENSITY, placement="lattice", seed=0,
            center=(0.0, 0.0, 0.0)):
    """A spherical drop of fluid particles.

    Parameters
    ----------
    radius : float, optional
        Drop radius R, h.  Give exactly one of ``radius`` and ``n_particles``.
    n_particles : int, optional
        Particle count; the radius follows as ``(3 N / (4 pi n))**(1/3)``.
    density : float, optional
        Number density n, 1/h^3 (default :data:`pfsph.params.NUMBER_DENSITY`, 39.2).
    placement : {"lattice", "random"}
        An fcc lattice of density n cut to the sphere (default: ready to run), or
        uniform random positions, the paper's start, whose local densities exceed
        the van der Waals singularity until relaxed (:func:`relaxation_deck`).
    seed : int, optional
        Seed of the random placement.
    center : sequence of 3 floats, optional
        Drop centre, h.

    Returns
    -------
    Scene
        Fluid particles only; the box is a cube of edge ``2R + 2h`` around the drop.
    """
    n = check_positive("density", density)
    if (radius is None) == (n_particles is None):
        raise ParameterError("give exactly one of radius and n_particles")
    if radius is not None:
        r = check_positive("radius", radius)
        count = int(round(n * 4.0 / 3.0 * math.pi * r**3))
    else:
        if int(n_particles) != n_particles or n_particles < 1:
            raise ParameterError(f"n_particles must be a positive integer, got {n_particles!r}")
        count = int(n_particles)
        r = (3.0 * count / (4.0 * math.pi * n)) ** (1.0 / 3.0)
    c = np.asarray(center, dtype=float).reshape(3)
    if placement == "random":
        rng = np.random.default_rng(seed)
        direction = rng.normal(size=(count, 3))
        direction /= np.linalg.norm(direction, axis=1)[:, None]
        pos = direction * (r * rng.random(count) ** (1.0 / 3.0))[:, None]
    elif placement == "lattice":
        pos = fcc_ball(r, n)
    else:
        raise ParameterError(f"placement must be 'random' or 'lattice', got {placement!r}")
    if len(pos) == 0:
        raise EmptyClusterError(f"a drop of radius {r:.3f} h at n = {n} holds no particle")
    pos = pos + c
    half = r + H
    box = np.column_stack([c - half, c + half])
    meta = {
        "kind": "droplet",
        "parameters": {"radius": r, "n_particles": int(len(pos)), "density": n,
                       "placement": placement, "center": c},
        "seed": seed if placement == "random" else None,
    }
    return Scene(pos, np.full(len(pos), FLUID), box, metadata=meta, density=n)


def fcc_ball(radius, density):
    """Points of an fcc lattice of number density ``density`` (1/h^3) within ``radius`` (h) of the origin.

    Returns
    -------
    numpy.ndarray, shape (N, 3)
        Positions, h; the lattice has a point at the origin and cube edge ``(4 / density)**(1/3)``.
    """
    a = (4.0 / density) ** (1.0 / 3.0)
    k = int(math.ceil(radius / a)) + 1
    g = np.arange(-k, k + 1) * a
    base = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) * a
    pts = (base[:, None, :] + basis[None, :, :]).reshape(-1, 3)
    return pts[np.einsum("ij,ij->i", pts, pts) <= radius * radius]


def carve_droplet(source, radius, center=None):
    """Cut a spherical drop out of relaxed bulk fluid (the paper's drop start).

    Parameters
    ----------
    source : Scene or str or Path
        Relaxed periodic fluid, or the path of its data file (read with
        :func:`pfsph.dumpio.read_data`), e.g. the output of the deck of
        :func:`pfsph.scene.relaxation_deck`.
    radius : float
        Drop radius, h; must be below half the smallest box edge.
    center : sequence of 3 floats, optional
        Centre of the cut, h (default: box centre).

    Returns
    -------
    Scene
        Fluid drop re-centred at the origin of its own cube box of edge ``2R + 2h``.
    """
    scene = source if isinstance(source, Scene) else read_data(source)
    r = check_positive("radius", radius)
    lengths = scene.lengths
    if 2 * r >= lengths.min():
        raise ParameterError(f"radius {r} h does not fit the box (smallest edge {lengths.min():.2f} h)")
    c = scene.box.mean(axis=1) if center is None else np.asarray(center, float)
    d = scene.positions - c
    d -= lengths * np.round(d / lengths)
    fluid = scene.types == FLUID
    sel = fluid & (np.einsum("ij,ij->i", d, d) <= r * r)
    if not np.any(sel):
        raise EmptyClusterError(f"no fluid particle within radius {r} h of {c.tolist()}")
    pos = d[sel]
    half = r + H
    box = np.array([[-half, half]] * 3)
    meta = {"kind": "droplet", "parameters": {"radius": r, "n_particles": int(sel.sum()),
                                               "carved_from": scene.record()}, "seed": None}
    return Scene(pos, np.full(int(sel.sum()), FLUID), box, metadata=meta, density=scene.density)
