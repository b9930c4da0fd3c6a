"""Films left on the wall outside the main drop (paper sections 4.2 and 5).

Film particles are fluid particles outside the main drop
(:func:`pfsph.analysis.drop.main_drop`) lying within ``max_height`` of the
wall's top layer; higher detached fluid counts as stray, and fluid deeper than
``leak_depth`` below the top layer (inside the wall: the calibrated wall is not
tight, docs/calibration.md section 4.4) as leaked.  The film thickness of an
x-y cell is its mass-equivalent thickness ``N_cell / (n A_cell)`` (the paper's
films are 0.3-0.5 h; one full layer of particles, spacing a, is a = 0.294 h);
over the **covered** cells (those holding film) it has a mean, a median and a
largest value; the profile averages it over y, along the direction of motion x.

The **trail** is the film behind the drop: film particles (and covered cells)
upstream of the drop's rear, ``x - x_c < min(x_drop - x_c)`` with ``x_c`` the
drop's centre (minimum image, periodic x).  Drops slide along +x (the decks'
downhill, eq. 23); the rest of the film lies beside or ahead of the drop (its
rim, or a foot spreading from it).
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
    leak_depth : float, optional
        Fluid deeper than this below the wall's top layer has leaked into the wall and is not film, h
        (fix pfsph/check's default depth; fluid in the hollows of the top layer, up to 0.12 h deep, is).
    cluster_cutoff : float, optional
        Linking distance of the drop cluster, h.
    cut_cell : float, optional
        Cell size of the column heights of the film cut (:func:`~pfsph.analysis.drop.main_drop`), h.

    Attributes
    ----------
    results.n_film, results.n_drop, results.n_stray, results.n_leak : numpy.ndarray of int, shape (n_frames,)
        Particles in the film, in the main drop, detached above ``max_height``, and inside the wall.
    results.film_fraction : numpy.ndarray
        Film particles / fluid particles.
    results.mean_thickness, results.median_thickness, results.max_thickness : numpy.ndarray
        Mean, median and largest equivalent thickness over the cells holding film (covered cells), h.
    results.coverage : numpy.ndarray
        Fraction of the wall area holding film.
    results.trail_fraction : numpy.ndarray
        Film particles behind the drop's rear / fluid particles.
    results.trail_mean_thickness, results.trail_median_thickness : numpy.ndarray
        Mean and median equivalent thickness over the covered cells behind the drop's rear, h (NaN: none).
    results.trail_coverage : numpy.ndarray
        Covered cells behind the rear / all cells.
    results.thickness_map : numpy.ndarray, shape (nx, ny)
        Equivalent film thickness of the last frame, h.
    results.profile_x, results.profile : numpy.ndarray, shape (nx,)
        Cell centres in x and the y-averaged thickness of the last frame, h.
    """

    UNITS = "h"
    PER_FRAME = (PerFrame("n_film", int), PerFrame("n_drop", int), PerFrame("n_stray", int), PerFrame("n_leak", int),
                 PerFrame("film_fraction"), PerFrame("mean_thickness"), PerFrame("median_thickness"),
                 PerFrame("max_thickness"), PerFrame("coverage"), PerFrame("trail_fraction"),
                 PerFrame("trail_mean_thickness"), PerFrame("trail_median_thickness"), PerFrame("trail_coverage"))

    def __init__(self, atoms, fluid=dropmod.FLUID_SELECTION, wall=dropmod.WALL_SELECTION, *,
                 density=NUMBER_DENSITY, cell=1.0, film_height=1.0, max_height=1.5, leak_depth=0.2,
                 cluster_cutoff=0.6, cut_cell=1.0, verbose=False):
        super().__init__(atoms, fluid, wall, wall_required=True, verbose=verbose)
        for name, v in (("density", density), ("cell", cell), ("film_height", film_height),
                        ("max_height", max_height), ("leak_depth", leak_depth), ("cluster_cutoff", cluster_cutoff),
                        ("cut_cell", cut_cell)):
            if not (isinstance(v, (int, float, np.floating)) and np.isfinite(v) and v > 0):
                raise ParameterError(f"{name} must be a positive number, got {v!r}")
        self._n, self._cell, self._fh, self._maxh, self._cutoff = density, cell, film_height, max_height, cluster_cutoff
        self._leak, self._cut_cell = leak_depth, cut_cell

    def _single_frame(self):
        lengths = self._ts.dimensions[:3].astype(float)
        fluid = self.fluid.positions.astype(float)
        drop = dropmod.main_drop(fluid, lengths, wall=self.wall, cutoff=self._cutoff, film_height=self._fh,
                                 cell=self._cut_cell)
        z = fluid[:, 2] - drop.wall_top
        low = z <= self._maxh
        inside = z < -self._leak
        film = ~drop.mask & low & ~inside
        _, _, counts = dropmod.column_heights(fluid[film], drop.wall_top, lengths, self._cell)
        nx, ny = counts.shape
        thick = counts / (self._n * (lengths[0] / nx * lengths[1] / ny))
        has = counts > 0
        # behind the drop's rear (periodic x, minimum image about the drop's centre)
        lx = lengths[0]
        rear = float(np.min(drop.positions[:, 0] - drop.center[0]))
        dx = fluid[film, 0] - drop.center[0]
        dx -= lx * np.round(dx / lx)
        cx = (np.arange(nx) + 0.5) * lx / nx - drop.center[0]
        cx -= lx * np.round(cx / lx)
        behind = np.broadcast_to((cx < rear)[:, None], has.shape)
        trail = has & behind
        self._store({"n_film": film.sum(), "n_drop": drop.n_particles, "n_stray": (~drop.mask & ~low).sum(),
                     "n_leak": int(np.count_nonzero(~drop.mask & inside)),
                     "film_fraction": film.sum() / len(fluid),
                     "mean_thickness": thick[has].mean() if has.any() else 0.0,
                     "median_thickness": float(np.median(thick[has])) if has.any() else 0.0,
                     "max_thickness": float(thick.max()), "coverage": has.mean(),
                     "trail_fraction": np.count_nonzero(dx < rear) / len(fluid),
                     "trail_mean_thickness": thick[trail].mean() if trail.any() else np.nan,
                     "trail_median_thickness": float(np.median(thick[trail])) if trail.any() else np.nan,
                     "trail_coverage": trail.mean()})
        self._map, self._lx = thick, lengths[0]

    def _conclude(self):
        self.results.thickness_map = self._map
        nx = self._map.shape[0]
        self.results.profile_x = (np.arange(nx) + 0.5) * self._lx / nx
        self.results.profile = self._map.mean(axis=1)

    def _summary(self):
        r = self.results
        return {**{k: r[k][-1] for k in ("film_fraction", "mean_thickness", "median_thickness", "max_thickness",
                                         "coverage", "trail_fraction", "n_leak")},
                "profile_x": r.profile_x, "profile": r.profile}
