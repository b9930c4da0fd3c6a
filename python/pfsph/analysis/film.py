"""Films left on the wall outside the main drop (paper sections 4.2 and 5).

Film particles are fluid particles outside the main drop
(:func:`pfsph.analysis.drop.main_drop`) lying within ``max_height`` of the
wall's top layer; higher detached fluid counts as stray.  The film thickness
of an x-y cell is its mass-equivalent thickness ``N_cell / (n A_cell)``
(the paper's films are 0.3-0.5 h); the profile averages it over y, along the
direction of motion x.
"""

import numpy as np

from ..errors import ParameterError
from ..params import NUMBER_DENSITY
from . import drop as dropmod
from .base import DropAnalysis, PerFrame


class FilmAnalysis(DropAnalysis):
    """Film mass fraction, thickness map and profile per frame.

    Parameters
    ----------
    atoms, fluid, wall, verbose
        Trajectory, fluid, wall and progress bar, as for :class:`~pfsph.analysis.base.DropAnalysis`.
    density : float, optional
        Number density of the fluid, 1/h^3 (converts counts to thickness).
    cell : float, optional
        Cell size of the thickness map, h.
    film_height : float, optional
        Fluid columns lower than this above the wall are film, h.
    max_height : float, optional
        Film particles lie within this height above the wall's top layer, h.
    cluster_cutoff : float, optional
        Linking distance of the drop cluster, h.

    Attributes
    ----------
    results.n_film, results.n_drop, results.n_stray : numpy.ndarray of int, shape (n_frames,)
        Particles in the film, in the main drop, and detached above ``max_height``.
    results.film_fraction : numpy.ndarray
        Film particles / fluid particles.
    results.mean_thickness : numpy.ndarray
        Mean equivalent thickness over the cells holding film, h.
    results.coverage : numpy.ndarray
        Fraction of the wall area holding film.
    results.thickness_map : numpy.ndarray, shape (nx, ny)
        Equivalent film thickness of the last frame, h.
    results.profile_x, results.profile : numpy.ndarray, shape (nx,)
        Cell centres in x and the y-averaged thickness of the last frame, h.
    """

    PER_FRAME = (PerFrame("n_film", int), PerFrame("n_drop", int), PerFrame("n_stray", int),
                 PerFrame("film_fraction"), PerFrame("mean_thickness"), PerFrame("coverage"))

    def __init__(self, atoms, fluid=dropmod.FLUID_SELECTION, wall=dropmod.WALL_SELECTION, *,
                 density=NUMBER_DENSITY, cell=1.0, film_height=1.0, max_height=1.5, cluster_cutoff=0.6,
                 verbose=False):
        super().__init__(atoms, fluid, wall, wall_required=True, verbose=verbose)
        for name, v in (("density", density), ("cell", cell), ("film_height", film_height),
                        ("max_height", max_height)):
            if not v > 0:
                raise ParameterError(f"{name} must be positive, got {v!r}")
        self._n, self._cell, self._fh, self._maxh, self._cutoff = density, cell, film_height, max_height, cluster_cutoff

    def _single_frame(self):
        lengths = self._ts.dimensions[:3].astype(float)
        fluid = self.fluid.positions.astype(float)
        drop = dropmod.main_drop(fluid, lengths, wall=self.wall, cutoff=self._cutoff, film_height=self._fh)
        low = fluid[:, 2] - drop.wall_top <= self._maxh
        film = ~drop.mask & low
        _, _, counts = dropmod.column_heights(fluid[film], drop.wall_top, lengths, self._cell)
        nx, ny = counts.shape
        thick = counts / (self._n * (lengths[0] / nx * lengths[1] / ny))
        has = counts > 0
        self._store({"n_film": film.sum(), "n_drop": drop.n_particles, "n_stray": (~drop.mask & ~low).sum(),
                     "film_fraction": film.sum() / len(fluid),
                     "mean_thickness": thick[has].mean() if has.any() else 0.0, "coverage": has.mean()})
        self._map, self._lx = thick, lengths[0]

    def _conclude(self):
        self.results.thickness_map = self._map
        nx = self._map.shape[0]
        self.results.profile_x = (np.arange(nx) + 0.5) * self._lx / nx
        self.results.profile = self._map.mean(axis=1)
