"""Films left on the wall outside the main drop (paper sections 4.2 and 5).

Film particles are fluid particles outside the main drop
(:func:`pfsph.analysis.drop.select_drop`) lying within ``max_height`` of the
wall's top layer; higher detached fluid counts as stray.  The film thickness
of an x-y cell is its mass-equivalent thickness ``N_cell / (n A_cell)``
(the paper's films are 0.3-0.5 h); the profile averages it over y, along the
direction of motion x.
"""

import numpy as np
from MDAnalysis.analysis.base import AnalysisBase

from ..errors import ParameterError
from ..scene import FLUID, PAPER_DENSITY, WALL
from . import drop as dropmod


class FilmAnalysis(AnalysisBase):
    """Film mass fraction, thickness map and profile per frame.

    Parameters
    ----------
    universe : MDAnalysis.Universe
        From :func:`pfsph.dumpio.open_dump`.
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
    results.film_fraction : numpy.ndarray
        Film particles / fluid particles, per frame.
    results.n_film, results.n_drop, results.n_stray : numpy.ndarray
    results.mean_thickness : numpy.ndarray
        Mean equivalent thickness over the cells holding film, h.
    results.coverage : numpy.ndarray
        Fraction of the wall area holding film.
    results.thickness_map : numpy.ndarray, shape (nx, ny)
        Equivalent film thickness of the last frame, h.
    results.profile_x, results.profile : numpy.ndarray
        Cell centres in x and the y-averaged thickness of the last frame, h.
    """

    def __init__(self, universe, density=PAPER_DENSITY, cell=1.0, film_height=1.0, max_height=1.5,
                 cluster_cutoff=0.6, fluid_type=FLUID, wall_type=WALL, verbose=False):
        super().__init__(universe.trajectory, verbose=verbose)
        self._fluid = dropmod.select_type(universe, fluid_type, "fluid")
        self._wall = dropmod.select_type(universe, wall_type, "wall")
        for name, v in (("density", density), ("cell", cell), ("film_height", film_height),
                        ("max_height", max_height)):
            if not v > 0:
                raise ParameterError(f"{name} must be positive, got {v!r}")
        self._n, self._cell, self._fh, self._maxh, self._cutoff = density, cell, film_height, max_height, cluster_cutoff

    def _prepare(self):
        self._rows = []

    def _single_frame(self):
        lengths = self._ts.dimensions[:3].astype(float)
        fluid = self._fluid.positions.astype(float)
        top = dropmod.wall_top(self._wall.positions)
        in_drop = dropmod.select_drop(fluid, lengths, top, self._cutoff, self._fh)
        low = fluid[:, 2] - top <= self._maxh
        film = ~in_drop & low
        stray = ~in_drop & ~low
        _, _, counts = dropmod.column_heights(fluid[film], top, lengths, self._cell) if film.any() else \
            (None, None, np.zeros((max(1, int(round(lengths[0] / self._cell))),
                                   max(1, int(round(lengths[1] / self._cell)))), int))
        nx, ny = counts.shape
        area = lengths[0] / nx * lengths[1] / ny
        thick = counts / (self._n * area)
        has = counts > 0
        self._rows.append({
            "time": self._ts.time, "n_film": int(film.sum()), "n_drop": int(in_drop.sum()),
            "n_stray": int(stray.sum()), "film_fraction": float(film.sum() / len(fluid)),
            "mean_thickness": float(thick[has].mean()) if has.any() else 0.0,
            "coverage": float(has.mean()), "map": thick,
        })

    def _conclude(self):
        for key in ("time", "n_film", "n_drop", "n_stray", "film_fraction", "mean_thickness", "coverage"):
            self.results["times" if key == "time" else key] = np.array([r[key] for r in self._rows])
        last = self._rows[-1]["map"]
        self.results.thickness_map = last
        nx = last.shape[0]
        lx = self._trajectory.ts.dimensions[0]
        self.results.profile_x = (np.arange(nx) + 0.5) * lx / nx
        self.results.profile = last.mean(axis=1)

    def table(self):
        """Per-frame rows (list of dict) for CSV output."""
        keys = ("n_film", "n_drop", "n_stray", "film_fraction", "mean_thickness", "coverage")
        return [dict(time=float(r["time"]), **{k: r[k] for k in keys}) for r in self._rows]
