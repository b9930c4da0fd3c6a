"""Does a film on a prewetted wall stay or break up? (paper section 5, Fig. 12)

A dump of ``inputs/film_stability.lmp`` (a film on a flat periodic wall, no drop) is measured
frame by frame on a grid of x-y cells of edge ``cell``:

* a cell is **wet** when it holds at least one fluid particle within ``contact_height`` of the
  wall's top layer (the first fluid layer: it sits 0.15-0.2 h above the top, the second one
  0.3 h higher), **dry** otherwise; fluid higher up (drops, a second layer) does not wet a cell,
  nor does fluid that leaked into the wall, deeper than ``leak_depth`` below its top (fix
  pfsph/check's default depth; resting fluid sits up to 0.12 h deep in the hollows of the top
  layer and counts);
* the **covered fraction** is the share of wet cells;
* **wet patches** and **dry holes** are the connected sets of wet and of dry cells (4-connected,
  :func:`scipy.ndimage.label`, joined across the periodic boundaries by :func:`periodic_label`);
  patches smaller than ``min_patch`` (h^2) are not counted (a stray particle on a dry wall);
  the **largest hole** is the area of the largest dry set, h^2;
* the share of the fluid higher than ``pile_height`` above the wall's top layer (above the second fluid
  layer, at 0.44 h: a film of up to two layers has none; fluid that beads up on a wet wall has some), the
  mean and the largest height of the fluid above the wall (a film that dewets piles up), the
  fluid below the wall's top layer and the part of it deeper than ``leak_depth`` (a leak: the
  calibrated constant-density wall is not tight, docs/calibration.md section 4.4).

A frame is **broken** when the covered fraction is below ``covered_threshold`` or the film has
split into two or more patches; the film is **broken** when ``confirm`` frames in a row are (the
**breakup time** is the first of them), **stable** otherwise.  The defaults and why:

* ``cell`` = 0.5 h: 1.7 particle spacings, 2.9 particles of a full first layer per cell.  An
  intact film stays at covered fraction 1 with it (lowest single frame of the stable films of
  the smoke test and the map: see docs/films_roughness.md); cells of one spacing (0.3 h) go dry
  between the particles of an intact layer, and cells of 1 h miss holes narrower than 1.4 h.
* ``covered_threshold`` = 0.9: a tenth of the wall dry.  Intact films dip to 0.97 for a frame (a
  cell or two of 0.25 h^2 momentarily empty); a dewetting film falls through 0.9 within a few
  dump intervals and keeps falling (0.85, 0.70, 0.57, 0.52 ... in the smoke runs at s_sf = 0.01).
* ``min_patch`` = 1 h^2: four cells, about one footprint of a particle row; a smaller wet set is
  a lone particle, not a piece of film.
* ``confirm`` = 2 frames: one frame below the threshold is not yet a breakup.

Times: with ``fix pfsph/dt`` the time step varies; give the frame times from the run's log
(:func:`pfsph.lammps_log.step_times`), else the times are the dump's step numbers.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from ..errors import ParameterError
from . import drop as dropmod
from .base import DropAnalysis, PerFrame

#: the defaults of :class:`FilmStability` (justified in the module docstring), written once
CELL = 0.5
CONTACT_HEIGHT = 0.35
LEAK_DEPTH = 0.2
PILE_HEIGHT = 0.75
COVERED_THRESHOLD = 0.9
MIN_PATCH = 1.0
CONFIRM = 2
#: the verdicts of :class:`FilmStability`
STABLE, BROKEN = "stable", "broken"


def periodic_label(mask):
    """Connected components of a 2-D boolean map that is periodic in both directions.

    Parameters
    ----------
    mask : numpy.ndarray of bool, shape (nx, ny)
        Cells of one kind (True).

    Returns
    -------
    labels : numpy.ndarray of int, shape (nx, ny)
        0 for False cells, 1..n for the components (4-connected, joined across the edges of the map),
        numbered by size, largest first.
    sizes : numpy.ndarray of int, shape (n,)
        Cells per component, ``sizes[k - 1]`` that of label ``k``.
    """
    mask = np.asarray(mask, dtype=bool)
    if mask.ndim != 2:
        raise ParameterError(f"periodic_label needs a 2-D map, got shape {mask.shape}")
    labels, n = ndimage.label(mask)
    if n == 0:
        return labels, np.zeros(0, dtype=int)
    parent = np.arange(n + 1)

    def find(k):
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    # cells on opposite edges of the map are neighbours
    for a, b in ((labels[0, :], labels[-1, :]), (labels[:, 0], labels[:, -1])):
        for i, j in zip(a, b):
            if i and j:
                ri, rj = find(i), find(j)
                if ri != rj:
                    parent[max(ri, rj)] = min(ri, rj)
    roots = np.array([find(k) for k in range(n + 1)])
    merged = roots[labels]
    merged[~mask] = 0
    ids, counts = np.unique(merged[mask], return_counts=True)
    order = np.argsort(-counts, kind="stable")
    relabel = np.zeros(roots.max() + 1, dtype=int)
    relabel[ids[order]] = np.arange(1, len(ids) + 1)
    return relabel[merged], counts[order]


def wet_map(fluid, wall_top, lengths, cell=CELL, contact_height=CONTACT_HEIGHT, leak_depth=LEAK_DEPTH):
    """Wet cells of the wall: a fluid particle from ``leak_depth`` below to ``contact_height`` above its top.

    Parameters
    ----------
    fluid : numpy.ndarray, shape (N, 3)
        Fluid positions, h.
    wall_top : float
        Height of the wall's top layer, h.
    lengths : array_like
        Box lengths (x, y periodic), h.
    cell, contact_height, leak_depth : float, optional
        Cell edge, contact height and leak depth, h.

    Returns
    -------
    numpy.ndarray of bool, shape (nx, ny)
        The grid of :func:`pfsph.analysis.drop.column_heights` (``round(L / cell)`` cells a side).
    """
    lengths = np.asarray(lengths, dtype=float)[:3]
    fluid = np.asarray(fluid, dtype=float).reshape(-1, 3)
    z = fluid[:, 2] - wall_top
    low = fluid[(z <= contact_height) & (z >= -leak_depth)]
    nx = max(1, int(round(lengths[0] / cell)))
    ny = max(1, int(round(lengths[1] / cell)))
    if len(low) == 0:
        return np.zeros((nx, ny), dtype=bool)
    _, _, counts = dropmod.column_heights(low, wall_top, lengths, cell)
    return counts > 0


def frame_state(wet, cell_area, min_patch=MIN_PATCH):
    """Covered fraction, wet patches and dry holes of one wet map.

    Parameters
    ----------
    wet : numpy.ndarray of bool, shape (nx, ny)
        Wet cells (:func:`wet_map`).
    cell_area : float
        Area of one cell, h^2.
    min_patch : float, optional
        Wet sets smaller than this area are not patches, h^2.

    Returns
    -------
    dict
        ``covered`` (fraction of wet cells), ``n_patches`` (wet sets of at least ``min_patch``),
        ``n_holes`` (dry sets, any size), ``largest_hole`` and ``largest_patch`` (areas, h^2).
    """
    wet = np.asarray(wet, dtype=bool)
    _, patches = periodic_label(wet)
    _, holes = periodic_label(~wet)
    return {"covered": float(wet.mean()),
            "n_patches": int(np.count_nonzero(patches * cell_area >= min_patch - 1e-12)),
            "n_holes": int(len(holes)),
            "largest_hole": float(holes[0] * cell_area) if len(holes) else 0.0,
            "largest_patch": float(patches[0] * cell_area) if len(patches) else 0.0}


def breakup(broken, times, confirm=CONFIRM):
    """First frame of the first run of ``confirm`` broken frames in a row, and its time.

    Parameters
    ----------
    broken : array_like of bool
        Per frame: is the film broken in it.
    times : array_like
        Frame times.
    confirm : int, optional
        Frames in a row that make a breakup.

    Returns
    -------
    (int or None, float or None)
        Frame index and time of the breakup; ``(None, None)`` for a film that stayed.
    """
    broken = np.asarray(broken, dtype=bool)
    run = 0
    for i, b in enumerate(broken):
        run = run + 1 if b else 0
        if run >= confirm:
            first = i - confirm + 1
            return first, float(np.asarray(times, dtype=float)[first])
    return None, None


class FilmStability(DropAnalysis):
    """Covered fraction, dry holes and wet patches of a film per frame, and its verdict.

    Parameters
    ----------
    atoms, fluid, wall, verbose
        Trajectory, fluid, wall (needed: the wall level) and progress bar, as for
        :class:`~pfsph.analysis.base.DropAnalysis`.
    cell : float, optional
        Edge of the cells of the wet map, h.
    contact_height : float, optional
        Fluid within this height of the wall's top layer wets its cell, h.
    covered_threshold : float, optional
        A frame with a smaller covered fraction is broken.
    min_patch : float, optional
        Smallest wet set counted as a patch, h^2; two patches make a frame broken.
    confirm : int, optional
        Broken frames in a row that make a breakup.
    times : array_like, optional
        Time of each analyzed frame (:func:`pfsph.lammps_log.step_times`); they replace
        ``self.times`` at the end.  Default: ``ts.time`` (for a dump, the step number).

    Attributes
    ----------
    results.covered : numpy.ndarray, shape (n_frames,)
        Fraction of wet cells.
    results.n_patches, results.n_holes : numpy.ndarray of int
        Wet patches (of at least ``min_patch``) and dry holes.
    results.largest_hole, results.largest_patch : numpy.ndarray
        Areas, h^2.
    results.high_fraction : numpy.ndarray
        Fluid higher than ``pile_height`` above the wall's top layer / all fluid.
    results.mean_height, results.max_height : numpy.ndarray
        Mean and largest height of the fluid above the wall's top layer, h.
    results.n_below, results.n_leak : numpy.ndarray of int
        Fluid particles below the wall's top layer (in its hollows, or deeper), and those deeper
        than ``leak_depth`` (inside the wall).
    results.broken : numpy.ndarray of bool
        Per frame: covered fraction below the threshold, or two or more patches.
    results.verdict : str
        ``"stable"`` or ``"broken"``.
    results.breakup_frame, results.breakup_time : int or None, float or None
        First frame of the breakup and its time (None for a stable film).
    results.wet_map : numpy.ndarray of bool, shape (nx, ny)
        Wet cells of the last frame.
    results.summary : dict
        The numbers of the run, JSON-ready (:meth:`_summary`).
    """

    PER_FRAME = (PerFrame("covered"), PerFrame("n_patches", int), PerFrame("n_holes", int),
                 PerFrame("largest_hole"), PerFrame("largest_patch"), PerFrame("high_fraction"),
                 PerFrame("mean_height"),
                 PerFrame("max_height"), PerFrame("n_below", int), PerFrame("n_leak", int))

    def __init__(self, atoms, fluid=dropmod.FLUID_SELECTION, wall=dropmod.WALL_SELECTION, *, cell=CELL,
                 contact_height=CONTACT_HEIGHT, leak_depth=LEAK_DEPTH, pile_height=PILE_HEIGHT,
                 covered_threshold=COVERED_THRESHOLD, min_patch=MIN_PATCH, confirm=CONFIRM, times=None, verbose=False):
        super().__init__(atoms, fluid, wall, wall_required=True, verbose=verbose)
        for name, value in (("cell", cell), ("contact_height", contact_height), ("leak_depth", leak_depth),
                            ("pile_height", pile_height), ("min_patch", min_patch)):
            if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value) and value > 0):
                raise ParameterError(f"{name} must be a positive number, got {value!r}")
        if not (isinstance(covered_threshold, (int, float, np.floating)) and 0 < covered_threshold <= 1):
            raise ParameterError(f"covered_threshold must lie in (0, 1], got {covered_threshold!r}")
        if isinstance(confirm, bool) or not isinstance(confirm, (int, np.integer)) or confirm < 1:
            raise ParameterError(f"confirm must be a whole number of frames >= 1, got {confirm!r}")
        self._cell, self._contact, self._threshold = float(cell), float(contact_height), float(covered_threshold)
        self._leak, self._pile = float(leak_depth), float(pile_height)
        self._min_patch, self._confirm = float(min_patch), int(confirm)
        self._times = None if times is None else np.asarray(times, dtype=float)

    def _single_frame(self):
        lengths = self._ts.dimensions[:3].astype(float)
        fluid = self.fluid.positions.astype(float)
        top = dropmod.wall_top(self.wall.positions.astype(float))
        wet = wet_map(fluid, top, lengths, self._cell, self._contact, self._leak)
        nx, ny = wet.shape
        state = frame_state(wet, lengths[0] / nx * lengths[1] / ny, self._min_patch)
        z = fluid[:, 2] - top
        self._store({**state, "high_fraction": float(np.count_nonzero(z > self._pile) / len(z)),
                     "mean_height": float(z.mean()), "max_height": float(z.max()),
                     "n_below": int(np.count_nonzero(z < 0)), "n_leak": int(np.count_nonzero(z < -self._leak))})
        self._wet = wet

    def _conclude(self):
        if self._times is not None:
            if len(self._times) != self.n_frames:
                raise ParameterError(f"times has {len(self._times)} entries for {self.n_frames} analyzed frames")
            self.times = self._times.copy()
        r = self.results
        r.broken = (r.covered < self._threshold) | (r.n_patches >= 2)
        r.breakup_frame, r.breakup_time = breakup(r.broken, self.times, self._confirm)
        r.verdict = STABLE if r.breakup_frame is None else BROKEN
        r.wet_map = self._wet

    def _summary(self):
        """The numbers of the run, JSON-ready.

        Returns
        -------
        dict
            ``verdict``, ``breakup_time``, ``breakup_after`` (since the first analyzed frame: the start of
            the deck's free stage), ``breakup_frame`` (its frame number), ``frames``, ``t_first``, ``t_last``,
            ``covered_first``, ``covered_last``, ``covered_min`` (and the time of the minimum),
            ``n_patches_last``, ``n_holes_last``, ``largest_hole_last``, ``largest_hole_max`` (h^2),
            ``max_height_last``, ``mean_height_last`` (h), ``high_fraction_last``, ``high_fraction_max``,
            ``below_max`` and ``leak_max`` (most fluid
            below the wall's top layer, and deeper than ``leak_depth``, in a frame), ``leak_last``,
            ``n_fluid``, ``area`` (h^2), ``thickness`` (mass-equivalent, ``n_fluid / (n area)`` with the
            calibrated number density), ``thresholds``.
        """
        from ..params import NUMBER_DENSITY

        r, t = self.results, self.times
        lengths = self._ts.dimensions[:2].astype(float)
        area = float(lengths[0] * lengths[1])
        k = int(np.argmin(r.covered))
        return {
            "verdict": r.verdict, "breakup_time": r.breakup_time,
            "breakup_after": None if r.breakup_time is None else r.breakup_time - float(t[0]),
            "breakup_frame": None if r.breakup_frame is None else int(self.frames[r.breakup_frame]),
            "frames": int(self.n_frames), "t_first": float(t[0]), "t_last": float(t[-1]),
            "covered_first": float(r.covered[0]), "covered_last": float(r.covered[-1]),
            "covered_min": float(r.covered[k]), "t_covered_min": float(t[k]),
            "n_patches_last": int(r.n_patches[-1]), "n_patches_max": int(r.n_patches.max()),
            "n_holes_last": int(r.n_holes[-1]), "largest_hole_last": float(r.largest_hole[-1]),
            "largest_hole_max": float(r.largest_hole.max()), "max_height_last": float(r.max_height[-1]),
            "high_fraction_last": float(r.high_fraction[-1]), "high_fraction_max": float(r.high_fraction.max()),
            "mean_height_last": float(r.mean_height[-1]), "below_max": int(r.n_below.max()),
            "leak_max": int(r.n_leak.max()), "leak_last": int(r.n_leak[-1]),
            "n_fluid": int(self.fluid.n_atoms), "area": area,
            "thickness": float(self.fluid.n_atoms / (NUMBER_DENSITY * area)),
            "thresholds": {"cell": self._cell, "contact_height": self._contact, "leak_depth": self._leak,
                           "pile_height": self._pile,
                           "covered_threshold": self._threshold, "min_patch": self._min_patch,
                           "confirm": self._confirm},
            "units": "h, h^2, model time (of the log; the dump's steps without one)",
        }


def analyze_run(dumps, logs=None, *, start=None, stop=None, step=None, verbose=False, **kwargs):
    """Classify a film-stability run from its dump(s) and log(s): the call behind ``pfsph analyze film-stability``.

    Parameters
    ----------
    dumps : str or Path, or a sequence of them
        The run's dump(s) (several after a resume: joined by step,
        :func:`pfsph.analysis.sliding.join_dumps`).
    logs : str or Path, or a sequence of them, optional
        The run's log(s), for the frame times; without, the times are the dump's step numbers.
    start, stop, step : int, optional
        Frames to analyze.
    **kwargs
        Further parameters of :class:`FilmStability` (cell, covered_threshold, ...).

    Returns
    -------
    FilmStability
        After ``run()``; ``results.summary`` holds the numbers, plus ``joined`` and ``time_source``.
    """
    from ..lammps_log import step_times
    from .sliding import open_run

    u, joined = open_run(dumps)
    times = None
    if logs:
        steps = [ts.data["step"] for ts in u.trajectory[slice(start, stop, step)]]
        times = step_times(logs, steps)
    run = FilmStability(u, times=times, verbose=verbose, **kwargs).run(start=start, stop=stop, step=step)
    run.results.summary["joined"] = joined
    run.results.summary["time_source"] = "log" if logs else "dump steps (no log)"
    return run
