"""Sliding drops on an inclined dry wall: velocity plateau, Ca, Bo sin(alpha), Re, footprint, trail
(paper section 4.2, eqs. 26, 29-33, Figs. 8-11).

A dump of ``inputs/sliding_drop.lmp`` (stages *tilt* and *slide*; gravity tilted by eq. 23, so
the wall is horizontal and downhill is +x) is measured frame by frame:

* the **main drop** (:func:`pfsph.analysis.drop.main_drop`: largest cluster, thin film cut
  away, made whole across the periodic boundary), its centre of mass unwrapped over frames;
* its **contact line**: the drop particles of the first fluid layer, within ``contact_height``
  of the wall's top layer (that layer sits 0.25 h above it; the second one starts at 0.4 h);
  the **front** is the mean x of the ``n_edge`` most downhill of them, the **rear** that of the
  ``n_edge`` most uphill ones (a mean of a few, so that one particle wetting ahead does not
  make the front jump), unwrapped through the centre of mass;
* the **footprint**: the convex hull of the contact-line particles, its length (along x),
  width (along y), aspect ratio and the widths a quarter length from its rear and front;
* the **trail**: the fluid mass not in the main drop (film and trailing droplets), and the part
  of it lying on the wall (within ``max_height``, as :class:`pfsph.analysis.film.FilmAnalysis`).

Then (``_conclude``): the **plateau**, the span where the drop moves at the maximum velocity
it reaches (:func:`pfsph.analysis.kinematics.velocity_plateau`: windowed Delta x / Delta t, or
"no plateau" with the reason), and over it the drop velocity **v = Delta x / Delta t of the
front**, the paper's measure (:func:`~pfsph.analysis.kinematics.fit_velocity`, with its
uncertainty), beside that of the centre of mass.  The plateau is found on the centre of mass by
default (``detect="com"``): the contact line advances in jumps of a particle row (~0.3 h;
R = 1.5 h at alpha = 30 deg: windowed front velocities scatter by +-30 % over 25 time units,
those of the centre of mass, an average over all drop particles, by +-5 %), and both move at
one velocity once the drop slides steadily; ``detect="front"`` finds it on the front, which
needs windows of many row jumps (the paper's runs are 1800 time units long).  At the plateau:

* ``Ca = mu v / sigma`` (eq. 30), ``Bo = rho g V^(2/3) / sigma`` (eq. 26) with ``V = N m / rho``
  (N all fluid particles, m = 1), ``Bo sin(alpha)`` (eqs. 29, 31), ``Re = rho v V^(1/3) / mu``
  (eq. 33: the paper's length is ``V^(1/3)``, its viscosity the dynamic one, ``mu_sph``), v in
  mm/s (:data:`pfsph.units.PAPER_UNITS`);
* the footprint shape (Fig. 10), from the medians over the plateau's frames: **elongated** if
  length / width >= ``ELONGATED_ASPECT`` (1.5); else **cornered** if the width a quarter length
  from the rear is below ``CORNER_RATIO`` (0.7) of the largest width (a round rear gives
  sqrt(3)/2 = 0.87, 0.85-0.95 for the hull of particle rows, whose ends are flattened; a
  straight-sided corner that widens to the middle 0.5); else **round**;
* the trail fraction (Fig. 11): mean over the plateau, at the last frame, and at the first
  frame (the drop at rest, before it slides: the baseline of the method, the rim cells that
  the film cut takes from the drop itself).

On a **prewetted** wall (section 5) the film is fluid from the start: give its particle count
(``film_particles``, the scene's fluid less its drop) and V, Bo and Re are the drop's, ``V = (N -
N_film) m / rho``.  The trail and film fractions then count the initial film too; the measures
relative to it are the **deposit**: the drop's mass lost between the first frames (the drop at
rest, before the tilt) and the last ones, over its mass at the start (``deposit_fraction``;
negative where the drop took up more film than it left), and that mass spread over the area it
swept, footprint width times front travel, as a mass-equivalent thickness (``deposit_thickness``).
They are differences from the first frames on a dry wall too, so the rim that the film cut takes
from a resting drop cancels, and dry and prewetted runs compare directly.  On a **rough** wall
(section 6) give the wall's :class:`~pfsph.analysis.drop.SurfaceMap` (``surface``, from the scene's
data file): heights (contact line, film cut, film) are measured above the wall under each particle,
not above the highest wall particle.

Times: with ``fix pfsph/dt`` the time step varies; give the times of the dump's frames
(:func:`~pfsph.lammps_log.step_times` reads them from the run's logs).  A run resumed from a restart writes a second
dump: :func:`join_dumps` joins the dumps of one run by step.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from ..dumpio import _HEADER, open_dump
from ..errors import DumpError, FilmOnlyError, ParameterError, check_inclination
from ..lammps_log import step_times
from ..params import CALIBRATED, PAPER
from ..units import PAPER_UNITS
from . import dimensionless
from . import drop as dropmod
from .base import DropAnalysis, PerFrame
from .kinematics import PLATEAU_FRACTION, fit_velocity, prepare_track, velocity_plateau, window_velocity

#: footprint length / width from which a drop is elongated (Fig. 10)
ELONGATED_ASPECT = 1.5
#: width a quarter length from the rear / largest width below which the rear is cornered (Fig. 10)
CORNER_RATIO = 0.7
#: the shapes :func:`classify_footprint` knows
SHAPES = ("round", "cornered", "elongated")


# ----------------------------------------------------------------------------- footprint

def _chord(hull_xy, x0):
    """Width in y of a convex polygon (vertices in order) at x = x0 (0 outside it)."""
    p, q = hull_xy, np.roll(hull_xy, -1, axis=0)
    ys = []
    for (x1, y1), (x2, y2) in zip(p, q):
        if (x1 - x0) * (x2 - x0) <= 0 and x1 != x2:
            ys.append(y1 + (x0 - x1) * (y2 - y1) / (x2 - x1))
        elif x1 == x2 == x0:
            ys += [y1, y2]
    return float(np.ptp(ys)) if len(ys) >= 2 else 0.0


def footprint(points):
    """Size and shape of a drop's footprint from its contact-line points.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        x, y of the contact-line particles (whole, not split by a periodic boundary), h;
        the drop runs along +x.

    Returns
    -------
    dict
        ``length`` (extent along x), ``width`` (largest chord along y), ``aspect``
        (length / width), ``rear_ratio`` and ``front_ratio`` (chord a quarter length from the
        rear / front over the largest chord), ``area`` (of the hull), lengths in h, of the
        particle centres; NaN where fewer than 3 points span an area.
    """
    xy = np.asarray(points, dtype=float).reshape(-1, 2)
    nan = dict(length=float("nan"), width=float("nan"), aspect=float("nan"), rear_ratio=float("nan"),
               front_ratio=float("nan"), area=float("nan"))
    if len(xy) < 3:
        return nan
    try:
        hull = ConvexHull(xy)
    except QhullError:
        return nan
    poly = xy[hull.vertices]
    x0, x1 = poly[:, 0].min(), poly[:, 0].max()
    length = float(x1 - x0)
    grid = np.linspace(x0, x1, 41)[1:-1]
    width = max(_chord(poly, x) for x in grid)
    if not width > 0:
        return nan
    return dict(length=length, width=float(width), aspect=length / width,
                rear_ratio=_chord(poly, x0 + length / 4) / width, front_ratio=_chord(poly, x1 - length / 4) / width,
                area=float(hull.volume))


def classify_footprint(aspect, rear_ratio, elongated=ELONGATED_ASPECT, corner=CORNER_RATIO):
    """Shape of a footprint (Fig. 10): ``"elongated"``, ``"cornered"`` or ``"round"``; None for NaN input.

    Parameters
    ----------
    aspect : float
        Length / width.
    rear_ratio : float
        Width a quarter length from the rear over the largest width.
    elongated, corner : float, optional
        Thresholds: elongated if ``aspect >= elongated``; else cornered if ``rear_ratio < corner``.
    """
    if not (np.isfinite(aspect) and np.isfinite(rear_ratio)):
        return None
    if aspect >= elongated:
        return "elongated"
    if rear_ratio < corner:
        return "cornered"
    return "round"


# ----------------------------------------------------------------------------- dumps and logs of one run

def _frames(path):
    """Yield ``(step, lines, complete)`` for each frame of a text dump; the last may be cut off."""
    with open(path, encoding="utf-8", errors="replace") as fh:
        while True:
            header = [fh.readline() for _ in range(len(_HEADER))]
            if not header[0]:
                return
            if not header[0].startswith(_HEADER[0]):
                raise DumpError(f"dump {str(path)!r}: a frame should start with {_HEADER[0]!r} but reads "
                                f"{header[0].strip()[:60]!r}")
            if not header[-1] or not header[3].strip().isdigit():
                yield None, header, False
                return
            step, n = int(header[1]), int(header[3])
            n_cols = len(header[8].split()) - 2
            atoms = []
            for _ in range(n):
                line = fh.readline()
                if not line.endswith("\n") or len(line.split()) != n_cols:
                    yield step, header + atoms, False
                    return
                atoms.append(line)
            yield step, header + atoms, True


def join_dumps(paths, out):
    """Join the dumps of one run (killed and resumed from restarts) into one dump, by step.

    Each dump covers the steps from its first frame on; where dumps overlap, the later one (in
    first-step order) wins, since it was written after the restart the run resumed from.  A cut
    last frame (a run killed while writing it) is dropped.

    Parameters
    ----------
    paths : sequence of str or Path
        Dumps of one run, in any order.
    out : str or Path
        Joined dump to write.

    Returns
    -------
    dict
        ``out``, ``frames`` (written), ``dropped`` (cut frames left out), ``sources``
        (per dump: path, first step, frames used).
    """
    paths = [Path(p) for p in paths]
    if not paths:
        raise ParameterError("join_dumps needs at least one dump")
    firsts = []
    for p in paths:
        if not p.is_file():
            raise DumpError(f"dump file {str(p)!r} does not exist")
        first = next(iter(_frames(p)), None)
        if first is None or first[0] is None:
            raise DumpError(f"dump {str(p)!r} holds no whole frame")
        firsts.append(first[0])
    order = sorted(range(len(paths)), key=lambda i: firsts[i])
    frames = dropped = 0
    sources = []
    last_step = -1
    with open(out, "w", encoding="utf-8") as dest:
        for rank, i in enumerate(order):
            until = firsts[order[rank + 1]] if rank + 1 < len(order) else math.inf
            used = 0
            for step, lines, complete in _frames(paths[i]):
                if not complete:
                    dropped += 1
                    break
                if step >= until:
                    break
                if step <= last_step:
                    continue
                dest.writelines(lines)
                last_step, used = step, used + 1
            frames += used
            sources.append({"path": str(paths[i]), "first_step": firsts[i], "frames": used})
    return {"out": str(out), "frames": frames, "dropped": dropped, "sources": sources}


def open_run(dumps, workdir=None):
    """A Universe of the dump(s) of one sliding run: one dump opened as it is, several joined first.

    Parameters
    ----------
    dumps : str or Path, or a sequence of them
    workdir : str or Path, optional
        Folder of the joined dump (default: beside the first dump, ``<name>.joined.dump``).

    Returns
    -------
    (MDAnalysis.Universe, dict or None)
        The universe and the :func:`join_dumps` report (None for one dump).
    """
    if isinstance(dumps, (str, Path)):
        dumps = [dumps]
    dumps = [Path(d) for d in dumps]
    if len(dumps) == 1:
        return open_dump(dumps[0]), None
    folder = Path(workdir) if workdir is not None else dumps[0].parent  # beside the dumps: the run's folder
    report = join_dumps(dumps, folder / f"{dumps[0].stem}.joined.dump")
    return open_dump(report["out"]), report


# ----------------------------------------------------------------------------- the analysis

#: the plateau reason of a run whose drop has spread into a film in (nearly) every frame: no fluid column
#: stands taller than ``film_height``, so there is no drop to follow (the table's and the regime map's outcome)
SPREAD = "spread into a film"


class SlidingDrop(DropAnalysis):
    """Front, plateau velocity, Ca, Bo sin(alpha), Re, footprint shape and trail of a sliding drop.

    Parameters
    ----------
    atoms, fluid, wall, verbose
        Trajectory, fluid, wall (needed: the wall level) and progress bar, as for
        :class:`~pfsph.analysis.base.DropAnalysis`.
    alpha : float
        Inclination of the wall, degrees in [0, 90] (the deck's ``alpha``).
    mu : float
        Viscosity mu_sph of the run (the deck's ``mu``).
    g : float, optional
        Magnitude of gravity (default the paper's, :data:`pfsph.params.PAPER` ``.g_sliding``).
    sigma : float, optional
        Surface tension (default the calibrated set's, :data:`pfsph.params.CALIBRATED` ``.sigma``).
    density : float, optional
        Mass density rho = number density (m = 1), 1/h^3.
    times : array_like, optional
        Time of each analyzed frame (:func:`~pfsph.lammps_log.step_times`); they replace ``self.times`` at the end.
        Default: ``ts.time``, which for a dump is the step number.
    window : float, optional
        Velocity window, time units (default an eighth of the analyzed span).
    fraction, min_duration, min_travel : float, optional
        Plateau criteria of :func:`~pfsph.analysis.kinematics.velocity_plateau`.
    detect : {"com", "front"}, optional
        Trajectory the plateau is found on (v is the front's either way).
    contact_height : float, optional
        Contact-line particles lie within this height of the wall's top layer, h.
    n_edge : int, optional
        Front and rear are means over this many contact-line particles.
    cluster_cutoff : float, optional
        Linking distance of the drop cluster, h.
    film_height : float, optional
        Fluid columns lower than this are film, not drop, h (0.6: two fluid layers; 1.0 would cut
        2-5 % of a resting R = 1.5 h drop's own rim).
    cell : float, optional
        Cell of the column heights of the film cut, h.  Which rim particles the cut takes depends on
        where the rim lies in the cell grid, so the front of a rigidly translated drop moves by its
        step +- 0.1 h from frame to frame; smaller cells take more of the rim (0.5 h: 2.4 % of a
        resting cap instead of 0.9 %), not less.
    max_height : float, optional
        Trail fluid within this height of the wall is film (:class:`~pfsph.analysis.film.FilmAnalysis`), h.
    film_particles : int, optional
        Fluid particles of a prewetted wall's film at the start (the scene's fluid less its drop): left
        out of the drop volume V (default 0: a dry wall).
    surface : SurfaceMap, optional
        The wall's height under any point (:class:`~pfsph.analysis.drop.SurfaceMap`), for a wall that
        is not flat; the trajectory then needs no wall particles.

    Attributes
    ----------
    results.com : numpy.ndarray, shape (n_frames, 3)
        Centre of mass of the main drop, x and y unwrapped, h.
    results.front, results.rear : numpy.ndarray
        Unwrapped x of the contact line's front and rear, h.
    results.velocity_front, results.velocity_com : numpy.ndarray
        Windowed velocities of the front and the centre of mass along x, h per time unit.
    results.n_drop, results.n_contact : numpy.ndarray of int
        Particles in the main drop and on its contact line.
    results.trail_fraction, results.film_fraction : numpy.ndarray
        Fluid mass not in the main drop, and the part of it on the wall, over all fluid.
    results.length, results.width, results.aspect, results.rear_ratio, results.front_ratio : numpy.ndarray
        Footprint (:func:`footprint`); ``results.area`` its hull's area, h^2.
    results.plateau : Plateau
        The velocity plateau (of the ``detect`` trajectory) or why there is none.
    results.v_front, results.v_front_err, results.v_com, results.v_com_err : float
        Delta x / Delta t of the front (the drop velocity v) and of the centre of mass over the
        plateau, with uncertainties, h per time unit (NaN without a plateau).
    results.summary : dict
        The numbers of a run (see :meth:`summary_dict`), JSON-ready.
    """

    PER_FRAME = (PerFrame("com", float, ("com_x", "com_y", "com_z")), PerFrame("front"), PerFrame("rear"),
                 PerFrame("velocity_front"), PerFrame("velocity_com"), PerFrame("n_drop", int),
                 PerFrame("n_contact", int),
                 PerFrame("trail_fraction"), PerFrame("film_fraction"), PerFrame("length"), PerFrame("width"),
                 PerFrame("aspect"), PerFrame("rear_ratio"), PerFrame("front_ratio"), PerFrame("area"))

    def __init__(self, atoms, fluid=dropmod.FLUID_SELECTION, wall=dropmod.WALL_SELECTION, *, alpha, mu,
                 g=PAPER.g_sliding, sigma=CALIBRATED.sigma, density=CALIBRATED.number_density, times=None,
                 window=None, fraction=PLATEAU_FRACTION, min_duration=None, min_travel=1.0, detect="com",
                 contact_height=0.35,
                 n_edge=5, cluster_cutoff=0.6, film_height=0.6, cell=1.0, max_height=1.5, film_particles=0,
                 surface=None, verbose=False):
        super().__init__(atoms, fluid, wall, wall_required=surface is None, verbose=verbose)
        self.alpha = check_inclination(alpha)
        for name, value in (("mu", mu), ("g", g), ("sigma", sigma), ("density", density),
                            ("contact_height", contact_height), ("film_height", film_height),
                            ("max_height", max_height), ("cluster_cutoff", cluster_cutoff), ("cell", cell)):
            if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value) and value > 0):
                raise ParameterError(f"{name} must be a positive number, got {value!r}")
        if window is not None and not window > 0:
            raise ParameterError(f"velocity window must be positive, got {window!r}")
        if detect not in ("com", "front"):
            raise ParameterError(f"detect must be 'com' or 'front', got {detect!r}")
        self._detect = detect
        if int(n_edge) < 1:
            raise ParameterError(f"n_edge must be >= 1, got {n_edge!r}")
        self.mu, self.g, self.sigma, self.density = float(mu), float(g), float(sigma), float(density)
        self._times = None if times is None else np.asarray(times, dtype=float)
        self._window, self._fraction, self._min_duration, self._min_travel = window, fraction, min_duration, min_travel
        self._contact, self._n_edge, self._cutoff = float(contact_height), int(n_edge), float(cluster_cutoff)
        self._film, self._maxh, self._cell = float(film_height), float(max_height), float(cell)
        n_film = film_particles
        if isinstance(n_film, float) and n_film.is_integer():
            n_film = int(n_film)
        if not isinstance(n_film, (int, np.integer)) or isinstance(n_film, bool) or not 0 <= n_film < self.fluid.n_atoms:
            raise ParameterError(f"film_particles must be a whole number from 0 to the {self.fluid.n_atoms} fluid "
                                 f"particles less the drop, got {film_particles!r}")
        self._n_film = int(n_film)
        if surface is not None and not callable(surface):
            raise ParameterError(f"surface must be a SurfaceMap (the wall's height under x, y), got {surface!r}")
        self._surface = surface

    def _prepare(self):
        super()._prepare()
        prepare_track(self)
        self._no_drop = np.zeros(self.n_frames, bool)
        self._spread = False  # set in _conclude when the drop spread into a film

    def _single_frame(self):
        lengths = self._ts.dimensions[:3].astype(float)
        if self._frame_index == 0:
            self._lengths = lengths
        fluid = self.fluid.positions.astype(float)
        try:
            drop = dropmod.main_drop(fluid, lengths, wall=self.wall, cutoff=self._cutoff, film_height=self._film,
                                     cell=self._cell, surface=self._surface)
        except FilmOnlyError:  # every column is film: the drop has spread, and this frame has no drop
            self._no_drop[self._frame_index] = True
            top = (dropmod.wall_top(self.wall.positions.astype(float)) if self._surface is None
                   else self._surface(fluid[:, 0], fluid[:, 1]))
            self._store({"com": np.full(3, np.nan), "n_drop": 0, "n_contact": 0, "trail_fraction": 1.0,
                         "film_fraction": float(np.mean(fluid[:, 2] - top <= self._maxh))})
            return
        # height above the wall: its top layer (flat), or the wall under each particle (surface map)
        above = fluid[:, 2] - (drop.wall_top if self._surface is None else self._surface(fluid[:, 0], fluid[:, 1]))
        pos, com = drop.positions, drop.com
        contact = pos[above[drop.mask] <= self._contact]
        values = {"com": com, "n_drop": drop.n_particles, "n_contact": len(contact)}
        rest = ~drop.mask
        values["trail_fraction"] = rest.sum() / len(fluid)
        values["film_fraction"] = (rest & (above <= self._maxh)).sum() / len(fluid)
        if len(contact):
            along = np.sort(contact[:, 0] - com[0])
            k = min(self._n_edge, along.size)
            self._ahead[self._frame_index] = along[-k:].mean()
            self._behind[self._frame_index] = along[:k].mean()
            values.update(footprint(contact[:, :2]))
        self._store(values)

    def _conclude(self):
        if self._times is not None:
            self.times = self._times.copy()
        r, t = self.results, self.times
        for k in range(2):
            held = np.isfinite(r.com[:, k])  # frames without a drop hold NaN, which np.unwrap would carry on
            r.com[held, k] = np.unwrap(r.com[held, k], period=self._lengths[k])
        r.front = r.com[:, 0] + self._ahead
        r.rear = r.com[:, 0] + self._behind
        span = float(np.ptp(t)) if t.size > 1 else 0.0
        r.window = float(self._window) if self._window is not None else span / 8.0
        ok = np.isfinite(r.front)
        if t.size >= 3 and ok.sum() < 3 and self._no_drop.any():
            r.plateau = None
            r.v_front = r.v_front_err = r.v_com = r.v_com_err = float("nan")
            self._plateau_frames = np.array([], int)
            self._spread = True
            return
        if t.size < 3 or ok.sum() < 3 or not r.window > 0:
            raise ParameterError(f"a sliding drop needs at least 3 frames with a contact line over a time span; "
                                 f"got {int(ok.sum())} of {t.size} frames over {span:g} time units")
        if np.any(np.diff(t) <= 0):
            raise ParameterError("frame times must increase strictly; give the times from the log "
                                 "(pfsph.lammps_log.step_times), not a constant")
        r.velocity_front[ok] = window_velocity(t[ok], r.front[ok], r.window)
        r.velocity_com[ok] = window_velocity(t[ok], r.com[ok, 0], r.window)
        track = r.com[ok, 0] if self._detect == "com" else r.front[ok]
        r.plateau = velocity_plateau(t[ok], track, r.window, fraction=self._fraction,
                                     min_duration=self._min_duration, min_travel=self._min_travel)
        # plateau frames as indices into all frames
        frames_ok = np.flatnonzero(ok)
        self._plateau_frames = frames_ok[r.plateau.start:r.plateau.stop] if r.plateau.found else np.array([], int)
        idx = self._plateau_frames
        r.v_front = r.v_front_err = r.v_com = r.v_com_err = float("nan")
        if r.plateau.found:
            r.v_front, r.v_front_err = fit_velocity(t[idx], r.front[idx])
            r.v_com, r.v_com_err = fit_velocity(t[idx], r.com[idx, 0])

    def _summary(self):
        return self.spread_summary() if self._spread else self.summary_dict()

    # ------------------------------------------------------------------------- numbers of the run

    def summary_dict(self):
        """The numbers of the run, JSON-ready.

        Returns
        -------
        dict
            ``plateau`` (found, reason, detail, velocity, velocity_err, v_max, t_start, t_end, ...,
            of the ``detect`` trajectory), ``v``, ``v_err`` (front, h per time unit; None without a
            plateau), ``v_com``, ``v_com_err`` (centre of mass, same span), ``v_mm_s``, ``v_mm_s_err``,
            ``ca``, ``ca_err`` (eq. 30), ``bo`` (eq. 26), ``bo_sin_alpha``, ``re``, ``re_err``
            (eq. 33), ``volume`` (h^3), ``n_fluid``, ``shape`` (at the plateau, None without one),
            ``shape_last``, ``footprint`` (medians over the plateau: length, width, aspect,
            rear_ratio, front_ratio, area), ``footprint_last``, ``trail_fraction`` (mean over the
            plateau), ``trail_fraction_last``, ``trail_fraction_start``, ``film_fraction``
            (likewise, on the wall only), ``film_fraction_last``, ``window``, ``alpha``, ``mu``,
            ``g``, ``sigma``, ``density``, ``thresholds``, ``units``; ``film_particles`` (left out of
            ``volume``), ``surface`` (flat or local), and the deposit (:meth:`deposit`).
        """
        r = self.results
        out = self._run_summary()
        volume = out["volume"]
        p = r.plateau
        idx = self._plateau_frames
        out.update({"plateau": p.as_dict(),
                    "thresholds": {"elongated_aspect": ELONGATED_ASPECT, "corner_ratio": CORNER_RATIO,
                                   "plateau_fraction": p.fraction, "min_duration": p.min_duration,
                                   "min_travel": p.min_travel, "contact_height": self._contact,
                                   "film_height": self._film},
                    "units": "model units (h = m = 1, time of the log); v_mm_s in mm/s (pfsph.units.PAPER_UNITS)"})
        shape_keys = ("length", "width", "aspect", "rear_ratio", "front_ratio", "area")
        last = {k: float(r[k][-1]) for k in shape_keys}
        out["footprint_last"] = last
        out["shape_last"] = classify_footprint(last["aspect"], last["rear_ratio"])
        # frames in which the drop had spread into a film (no column above film_height): left out of the track
        out["outcome"] = "drop"
        out["frames_without_drop"] = int(self._no_drop.sum())
        out["spread_from_time"] = float(self.times[np.argmax(self._no_drop)]) if self._no_drop.any() else None
        out.update(self.deposit())
        if not p.found:
            out.update(v=None, v_err=None, v_com=None, v_com_err=None, v_mm_s=None, v_mm_s_err=None, ca=None,
                       ca_err=None, re=None, re_err=None,
                       shape=None, footprint=None, trail_fraction=None, film_fraction=None)
            return out
        v, dv = r.v_front, r.v_front_err
        mm_s = PAPER_UNITS.to_si(1.0, "velocity") * 1e3
        re = dimensionless.reynolds_number(self.density, v, volume, self.mu)
        fp = {k: float(np.nanmedian(r[k][idx])) for k in shape_keys}
        out.update(v=v, v_err=dv, v_com=r.v_com, v_com_err=r.v_com_err, v_mm_s=v * mm_s, v_mm_s_err=dv * mm_s,
                   ca=dimensionless.capillary_number(self.mu, v, self.sigma),
                   ca_err=dimensionless.capillary_number(self.mu, dv, self.sigma),
                   re=re, re_err=abs(re) * dv / abs(v) if v else float("nan"),
                   footprint=fp, shape=classify_footprint(fp["aspect"], fp["rear_ratio"]),
                   trail_fraction=float(np.mean(r.trail_fraction[idx])),
                   film_fraction=float(np.mean(r.film_fraction[idx])))
        return out

    def _run_summary(self):
        """What :meth:`summary_dict` and :meth:`spread_summary` share: the run's parameters, V and Bo
        (eq. 26; the film left out of V), the frames, the trailing-film and film fractions at the ends,
        the tracked trajectory and the surface."""
        r, t = self.results, self.times
        n_fluid = int(self.fluid.n_atoms)
        volume = (n_fluid - self._n_film) / self.density
        bo = dimensionless.bond_number(self.density, self.g, volume, self.sigma)
        return {"alpha": self.alpha, "mu": self.mu, "g": self.g, "sigma": self.sigma, "density": self.density,
                "n_fluid": n_fluid, "volume": volume, "bo": bo, "bo_sin_alpha": bo * math.sin(math.radians(self.alpha)),
                "window": r.window, "frames": int(self.n_frames), "t_first": float(t[0]), "t_last": float(t[-1]),
                "trail_fraction_start": float(r.trail_fraction[0]), "trail_fraction_last": float(r.trail_fraction[-1]),
                "film_fraction_last": float(r.film_fraction[-1]), "detect": self._detect,
                "film_particles": self._n_film,
                "surface": "flat (the wall's top layer)" if self._surface is None else "local (surface map)"}

    def spread_summary(self):
        """The numbers of a run whose drop spread into a film: :meth:`summary_dict`'s keys where they have a
        value (the run's parameters, V, Bo, the film fractions), ``plateau`` with the reason :data:`SPREAD`,
        and no velocity, Ca, Re or footprint."""
        r, t = self.results, self.times
        first = int(np.argmax(self._no_drop))
        detail = (f"no fluid column reaches film_height = {self._film:g} h above the wall in "
                  f"{int(self._no_drop.sum())} of {t.size} frames (the first at t = {float(t[first]):g}): the "
                  "drop has spread into a film")
        plateau = {"found": False, "reason": SPREAD, "detail": detail, "velocity": None, "velocity_err": None,
                   "v_max": None}
        out = self._run_summary()
        out.update({"plateau": plateau, "outcome": SPREAD, "frames_without_drop": int(self._no_drop.sum()),
                    "spread_from_time": float(t[first]),
                    "thresholds": {"film_height": self._film, "contact_height": self._contact},
                    "units": "model units (h = m = 1, time of the log)",
                    "drop_particles_start": float(r.n_drop[0]), "drop_particles_end": 0.0, "deposit_fraction": None,
                    "travel": None, "deposit_thickness": None})
        out.update({k: None for k in ("v", "v_err", "v_com", "v_com_err", "v_mm_s", "v_mm_s_err", "ca", "ca_err",
                                      "re", "re_err", "shape", "shape_last", "footprint", "footprint_last",
                                      "trail_fraction", "film_fraction")})
        return out

    def deposit(self, frames=5):
        """Fluid the drop left on the wall: its mass lost between the first and the last frames.

        Medians over the first and the last ``k = min(frames, max(1, n_frames // 10))`` frames.

        Returns
        -------
        dict
            ``drop_particles_start``, ``drop_particles_end``; ``deposit_fraction``: (start - end) /
            start, negative where the drop took up film; ``travel`` (front, h); ``deposit_thickness``:
            the lost mass over the swept area (median footprint width of the last frames times the
            travel) as a mass-equivalent thickness, h (None below 1 h of travel).
        """
        r = self.results
        k = min(int(frames), max(1, self.n_frames // 10))
        n0, n1 = float(np.median(r.n_drop[:k])), float(np.median(r.n_drop[-k:]))
        front = r.front[np.isfinite(r.front)]
        travel = float(np.median(front[-k:]) - np.median(front[:k])) if front.size else float("nan")
        width = float(np.nanmedian(r.width[-k:])) if np.isfinite(r.width[-k:]).any() else float("nan")
        thickness = None
        if np.isfinite(travel) and travel >= 1.0 and np.isfinite(width) and width > 0:
            thickness = (n0 - n1) / (self.density * width * travel)
        return {"drop_particles_start": n0, "drop_particles_end": n1,
                "deposit_fraction": (n0 - n1) / n0 if n0 > 0 else None,
                "travel": travel if np.isfinite(travel) else None, "deposit_thickness": thickness}


def analyze_run(dumps, logs=None, *, alpha, mu, start=None, stop=None, step=None, verbose=False, **kwargs):
    """Measure a sliding run from its dump(s) and log(s): the one call behind ``pfsph analyze sliding``.

    Parameters
    ----------
    dumps : str or Path, or a sequence of them
        The run's dump(s) (several after a resume: joined by :func:`join_dumps`).
    logs : str or Path, or a sequence of them, optional
        The run's log(s), for the frame times (:func:`~pfsph.lammps_log.step_times`).  Without one the times are the
        dump's step numbers, so velocities are per step: give the logs for Ca and Re.
    alpha, mu : float
        Inclination (degrees) and viscosity of the run.
    start, stop, step : int, optional
        Frames to analyze.
    **kwargs
        Further parameters of :class:`SlidingDrop` (g, sigma, window, fraction, ...).

    Returns
    -------
    SlidingDrop
        After ``run()``; ``results.summary`` holds the numbers, plus ``joined`` (the
        :func:`join_dumps` report or None) and ``time_source``.
    """
    check_inclination(alpha)
    u, joined = open_run(dumps)
    times = None
    if logs:
        steps = [ts.data["step"] for ts in u.trajectory[slice(start, stop, step)]]
        times = step_times(logs, steps)
    run = SlidingDrop(u, alpha=alpha, mu=mu, times=times, verbose=verbose, **kwargs).run(start=start, stop=stop,
                                                                                         step=step)
    run.results.summary["joined"] = joined
    run.results.summary["time_source"] = "log" if logs else "dump steps (no log: velocities per step)"
    return run
