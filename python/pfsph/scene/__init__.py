"""Initial scenes for pfsph runs: drops, flat/rough/prewetted walls, LAMMPS data files.

The package, by what each module holds:

* :mod:`~pfsph.scene.core`: :class:`Scene` (particles, box, provenance) and its
  writer, :func:`jsonable`, the atom types :data:`FLUID` and :data:`WALL`;
* :mod:`~pfsph.scene.drops`: :func:`droplet`, :func:`carve_droplet`, :func:`fcc_ball`;
* :mod:`~pfsph.scene.walls`: :func:`flat_wall` (lattice, random or amorphous),
  :func:`rough_wall` (reduced to the depth the fluid feels, or full), the column
  grid, :func:`reduced_floor`, :func:`amorphous_slab` and the wall surfaces;
* :mod:`~pfsph.scene.compose`: :func:`prewet`, :func:`place_droplet`, :func:`gravity_vector`;
* :mod:`~pfsph.scene.relaxation`: :func:`random_box` and :func:`relaxation_deck`,
  the paper's pre-relaxation.

Height fields and their Hurst exponent are :mod:`pfsph.roughness`; a data file
is read back with :func:`pfsph.dumpio.read_data`; the model's numbers are
:mod:`pfsph.params`.

Conventions (model units, h = m = 1):

* particle type 1 is fluid, type 2 is wall (:data:`pfsph.params.FLUID_TYPE`,
  :data:`pfsph.params.WALL_TYPE`); every particle has mass 1 unless told (a wall
  can have a mass and number density of its own: ``flat_wall(density=78.4, mass=0.5)``);
* the box starts at the origin, is periodic in x and y, and the wall lies at the
  bottom in z (the LAMMPS deck chooses the z boundary);
* the default number density is the paper's ``n = 39.2`` per h^3
  (:data:`pfsph.params.NUMBER_DENSITY`), i.e. a mean particle spacing
  ``a = n**(-1/3) = 0.294 h`` (:func:`spacing`);
* walls are built from vertical columns of particles on an ``a``-spaced grid that
  tiles the periodic box exactly (an amorphous flat wall relaxes random positions
  instead); a rough wall's columns end on the height field, and every wall is at
  least ``h`` thick below its lowest point so that a fluid particle sees a full
  kernel support of wall.  A rough wall keeps, by default, only the particles
  within ``depth`` = 1 h (plus a margin) of where fluid can be; ``depth=None``
  gives the full wall.

Inclined walls are never rotated: the paper tilts gravity instead (eq. 23), see
:func:`gravity_vector`.

Every :meth:`Scene.write` writes the LAMMPS data file and, beside it, a JSON
file with the parameters, seed, particle counts, measured properties and version.
"""

from ..params import spacing
from .compose import gravity_vector, place_droplet, prewet
from .core import FLUID, WALL, Scene, jsonable
from .drops import carve_droplet, droplet, fcc_ball
from .relaxation import random_box, relaxation_deck
from .walls import FlatSurface, GridSurface, amorphous_slab, column_grid, flat_wall, reduced_floor, rough_wall

__all__ = [
    "FLUID", "WALL", "Scene", "jsonable", "spacing",
    "droplet", "carve_droplet", "fcc_ball",
    "flat_wall", "rough_wall", "column_grid", "reduced_floor", "amorphous_slab", "FlatSurface", "GridSurface",
    "prewet", "place_droplet", "gravity_vector",
    "random_box", "relaxation_deck",
]
