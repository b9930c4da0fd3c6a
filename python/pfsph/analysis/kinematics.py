"""Kinematics of the main drop: centre of mass, front, rear, velocity (paper section 4.2).

The main drop is the largest connected fluid cluster with any joined film cut
away (:func:`pfsph.analysis.drop.main_drop`).  Positions are made whole
across the periodic x-y boundaries and the centre is unwrapped over frames, so
a drop that runs through the boundary several times keeps a continuous path.
Velocities are slopes of linear fits over a sliding time window, long enough to
average the front's wetting fluctuations; the drop runs along ``downhill_deg``
(0 = +x, eq. 23).  :func:`velocity_plateau` finds the maximum velocity a drop
reaches, the paper's drop velocity, or says why there is none.
"""

from dataclasses import dataclass

import numpy as np
from scipy import stats

from ..errors import ParameterError
from . import drop as dropmod
from .base import DropAnalysis, PerFrame


def window_velocity(times, positions, window):
    """Velocity from linear fits of position over a sliding time window.

    Parameters
    ----------
    times : array_like, shape (T,)
        Times, model units.
    positions : array_like, shape (T,)
        Unwrapped positions along the motion, h.
    window : float
        Window length, time units; each fit uses frames within +-window/2.

    Returns
    -------
    numpy.ndarray, shape (T,)
        Velocity, h per time unit (NaN where fewer than 3 frames fit the window).
    """
    t = np.asarray(times, dtype=float)
    x = np.asarray(positions, dtype=float)
    if window <= 0:
        raise ParameterError(f"velocity window must be positive, got {window}")
    v = np.full(t.size, np.nan)
    for i, ti in enumerate(t):
        sel = np.abs(t - ti) <= window / 2 + 1e-12
        if np.count_nonzero(sel) >= 3 and np.ptp(t[sel]) > 0:
            v[i] = stats.linregress(t[sel], x[sel]).slope
    return v


class DropKinematics(DropAnalysis):
    """Centre of mass, front and rear of the main drop over a trajectory.

    Parameters
    ----------
    atoms, fluid, wall, verbose
        Trajectory, fluid, wall and progress bar, as for :class:`~pfsph.analysis.base.DropAnalysis`;
        without wall particles no film is cut.
    window : float, optional
        Velocity window, time units (default: a fifth of the analyzed span).
    times : array_like, optional
        Time of each analyzed frame, model units (e.g. :func:`pfsph.lammps_log.step_times`
        from the LAMMPS log, needed when ``fix pfsph/dt`` varies the time step, since a
        dump's ``ts.time`` is then step times a fixed dt).  At the end of the run these
        times replace ``self.times``, the one place every result and the table take
        times from; default: ``ts.time``.
    downhill_deg : float, optional
        Direction of motion in the x-y plane, degrees (0 = +x).
    cluster_cutoff : float, optional
        Linking distance of the drop cluster, h.
    film_height : float or None, optional
        Fluid columns lower than this above the wall are film, not drop, h.

    Attributes
    ----------
    results.com : numpy.ndarray, shape (n_frames, 3)
        Centre of mass (equal masses), x and y unwrapped over frames, h.
    results.front, results.rear : numpy.ndarray, shape (n_frames,)
        Unwrapped positions of the most downhill and most uphill drop particle
        along the direction of motion, h.
    results.n_drop : numpy.ndarray of int
        Particles in the main drop.
    results.velocity_com, results.velocity_front, results.velocity_rear : numpy.ndarray
        Windowed velocities, h per time unit (NaN where the window holds fewer than 3 frames).
    results.window : float
        Velocity window used, time units.
    results.v_max, results.t_v_max : float
        Maximum windowed front velocity (h per time unit) and its time.
    results.mean_velocity, results.mean_velocity_err : float
        Slope (and its standard error) of a fit of the front over all frames, h per time unit.
    results.mean_velocity_com : float
        Slope of a fit of the centre of mass along the motion over all frames, h per time unit.
    """

    UNITS = "h, model time"
    PER_FRAME = (PerFrame("com", float, ("com_x", "com_y", "com_z")), PerFrame("front"), PerFrame("rear"),
                 PerFrame("n_drop", int), PerFrame("velocity_front"), PerFrame("velocity_com"),
                 PerFrame("velocity_rear"))

    def __init__(self, atoms, fluid=dropmod.FLUID_SELECTION, wall=dropmod.WALL_SELECTION, *, window=None,
                 times=None, downhill_deg=0.0, cluster_cutoff=0.6, film_height=1.0, verbose=False):
        super().__init__(atoms, fluid, wall, verbose=verbose)
        self._window = window
        self._times = None if times is None else np.asarray(times, dtype=float)
        self._dir = np.array([np.cos(np.radians(downhill_deg)), np.sin(np.radians(downhill_deg))])
        self._cutoff = cluster_cutoff
        self._film = film_height if self.wall is not None else None

    def _prepare(self):
        super()._prepare()
        prepare_track(self)

    def _single_frame(self):
        lengths = self._ts.dimensions[:3].astype(float)
        if self._frame_index == 0:
            self._lengths = lengths  # the period of the unwrapping
        drop = dropmod.main_drop(self.fluid, lengths, wall=self.wall, cutoff=self._cutoff, film_height=self._film)
        com = drop.com
        along = (drop.positions[:, :2] - com[:2]) @ self._dir
        self._store({"com": com, "n_drop": drop.n_particles})
        self._ahead[self._frame_index], self._behind[self._frame_index] = along.max(), along.min()

    def _conclude(self):
        if self._times is not None:
            self.times = self._times.copy()
        t = self.times
        r = self.results
        for k in range(2):
            r.com[:, k] = np.unwrap(r.com[:, k], period=self._lengths[k])
        s = r.com[:, :2] @ self._dir
        r.front = s + self._ahead
        r.rear = s + self._behind
        span = np.ptp(t) if t.size > 1 else 0.0
        r.window = float(self._window if self._window is not None else max(span / 5.0, 1e-12))
        r.v_max = r.t_v_max = float("nan")
        r.mean_velocity = r.mean_velocity_err = r.mean_velocity_com = float("nan")
        if t.size < 3:
            return
        r.velocity_com = window_velocity(t, s, r.window)
        r.velocity_front = window_velocity(t, r.front, r.window)
        r.velocity_rear = window_velocity(t, r.rear, r.window)
        ok = np.isfinite(r.velocity_front)
        if ok.any():
            i = int(np.flatnonzero(ok)[np.argmax(r.velocity_front[ok])])
            r.v_max, r.t_v_max = float(r.velocity_front[i]), float(t[i])
        fit = stats.linregress(t, r.front)
        r.mean_velocity, r.mean_velocity_err = float(fit.slope), float(fit.stderr)
        r.mean_velocity_com = float(stats.linregress(t, s).slope)

    def _summary(self):
        r = self.results
        return {k: r[k] for k in ("window", "v_max", "t_v_max", "mean_velocity", "mean_velocity_err",
                                  "mean_velocity_com")}


#: Default band of the plateau: windowed velocities within this fraction of the plateau velocity.
PLATEAU_FRACTION = 0.1


def prepare_track(analysis):
    """Shared ``_prepare`` of the drop trackers (:class:`DropKinematics`, ``sliding.SlidingDrop``): check the
    times given from a log against the frames, and allocate the drop's extent ahead of and behind its centre
    of mass (h)."""
    if analysis._times is not None and analysis._times.size != analysis.n_frames:
        raise ParameterError(f"{analysis._times.size} times given for {analysis.n_frames} analyzed frames")
    analysis._ahead = np.full(analysis.n_frames, np.nan)
    analysis._behind = np.full(analysis.n_frames, np.nan)


@dataclass(frozen=True)
class Plateau:
    """The velocity plateau of a trajectory (the maximum velocity reached), or why there is none.

    Attributes
    ----------
    found : bool
        True when a plateau was found; then ``velocity`` is a number, else NaN.
    reason : str
        ``"plateau"``, ``"never moves"``, ``"still accelerating"`` or ``"peak too short"``, with
        a sentence saying why in ``detail``.
    detail : str
    velocity, velocity_err : float
        ``Delta x / Delta t`` over the plateau (slope of a straight-line fit) and its standard
        uncertainty (the fit's, corrected for noise correlated in time), h per time unit.
    v_max, t_v_max : float
        Maximum windowed velocity and its time.
    start, stop : int
        Frames of the plateau, ``start <= i < stop`` (0, 0 without one).
    t_start, t_end : float
        Its first and last time (NaN without one).
    travel : float
        Net advance over the whole trajectory, h.
    fraction, window, min_duration, min_travel : float
        The criteria used (see :func:`velocity_plateau`).
    """

    found: bool
    reason: str
    detail: str
    velocity: float
    velocity_err: float
    v_max: float
    t_v_max: float
    start: int
    stop: int
    t_start: float
    t_end: float
    travel: float
    fraction: float
    window: float
    min_duration: float
    min_travel: float

    @property
    def duration(self):
        """Length of the plateau, time units (0 without one)."""
        return self.t_end - self.t_start if self.found else 0.0

    def as_dict(self):
        """Every field plus ``duration``, JSON-ready."""
        out = {k: getattr(self, k) for k in self.__dataclass_fields__}
        out["duration"] = self.duration
        return out


def _inefficiency(residuals):
    """Statistical inefficiency of fit residuals: how many frames make one independent sample (>= 1).

    ``1 + 2 sum_k rho_k``, the autocorrelation summed until it first turns negative (Geyer's
    initial positive sequence), so that noise correlated over several frames (the wetting
    noise at a front) widens the error as it should.
    """
    r = np.asarray(residuals, dtype=float) - np.mean(residuals)
    n = r.size
    var = float(r @ r)
    if n < 4 or var <= 0:
        return 1.0
    acf = np.correlate(r, r, mode="full")[n - 1:] / var
    total = 1.0
    for k in range(1, n // 2):
        if acf[k] <= 0:
            break
        total += 2.0 * acf[k] * (1.0 - k / n)
    return float(total)


def fit_velocity(times, positions):
    """``Delta x / Delta t``: the slope of a straight-line fit of ``x(t)`` and its standard uncertainty.

    The fit's standard error is multiplied by the square root of the statistical inefficiency of
    its residuals (:func:`_inefficiency`), since the wetting noise at a front is correlated in time.

    Parameters
    ----------
    times, positions : array_like, shape (T,), T >= 3
        Times (model units) and unwrapped positions (h).

    Returns
    -------
    (float, float)
        Velocity and its uncertainty, h per time unit.
    """
    t = np.asarray(times, dtype=float)
    x = np.asarray(positions, dtype=float)
    if t.size < 3 or t.shape != x.shape:
        raise ParameterError(f"a velocity fit needs at least 3 times and as many positions, got {t.size} and {x.size}")
    fit = stats.linregress(t, x)
    res = x - (fit.intercept + fit.slope * t)
    return float(fit.slope), float(fit.stderr * np.sqrt(_inefficiency(res)))


def _gain(t, x):
    """Velocity gained over ``t`` by a quadratic fit of ``x(t)``, and its standard error (correlated noise)."""
    tc = t - t.mean()
    coef, cov = np.polyfit(tc, x, 2, cov="unscaled")
    res = x - np.polyval(coef, tc)
    dof = max(1, t.size - 3)
    var = float(res @ res) / dof * _inefficiency(res)
    span = float(np.ptp(t))
    return 2.0 * coef[0] * span, 2.0 * np.sqrt(cov[0, 0] * var) * span


def _span_around(t, band, i, gap):
    """First and one-past-last index of the run of ``band`` frames holding ``i``; gaps shorter than ``gap`` bridge."""
    band = np.array(band, bool)
    band[i] = True
    idx = np.flatnonzero(band)
    k = int(np.searchsorted(idx, i))
    lo = hi = k
    while lo > 0 and t[idx[lo]] - t[idx[lo - 1]] <= gap:
        lo -= 1
    while hi < idx.size - 1 and t[idx[hi + 1]] - t[idx[hi]] <= gap:
        hi += 1
    return int(idx[lo]), int(idx[hi]) + 1


def velocity_plateau(times, positions, window, fraction=PLATEAU_FRACTION, min_duration=None, min_travel=1.0):
    """Find the velocity plateau of a front trajectory, the maximum velocity it reaches (paper section 4.2).

    The windowed velocity ``v_w`` (:func:`window_velocity`, fits over +-window/2, taken only
    where the whole window lies inside the trajectory) smooths the wetting noise at the front,
    as the paper's "Delta t long enough" does.  Then:

    1. **never moves**: the net advance ``x[-1] - x[0]`` is below ``min_travel`` (or ``v_w``
       never exceeds 0);
    2. the **plateau** is the span of frames around the maximum ``v_max`` of ``v_w`` where
       ``v_w`` stays within ``fraction`` of the plateau velocity ``v``: ``v_w >= (1 - fraction) v``
       (dips shorter than one window bridged), ``v`` being ``Delta x / Delta t`` over the span,
       found by iteration from the 80th percentile of ``v_w`` (the band is set by the plateau's
       own level, not by the maximum, which the noise biases upwards); a span that reaches the last (first) full
       window runs on to the last (first) frame;
    3. **still accelerating**: the span reaches the last frame and either lasts less than
       ``min_duration`` (the velocity enters its band only at the end) or the front still gains
       speed over the span's second half, by more than ``fraction / 3`` of ``v`` and by more
       than three times the gain's standard error (a quadratic fit of ``x(t)`` there).  A drop
       gaining speed at a constant rate gains ``fraction / 2`` there, one at its velocity 0;
    4. **peak too short**: a span that ends before the last frame lasts less than
       ``min_duration`` (a velocity peak, not a plateau);
    5. otherwise ``v`` over the span, with its uncertainty: the standard error of the
       straight-line fit, times the square root of the statistical inefficiency of its
       residuals (their summed autocorrelation), since the wetting noise at a front is
       correlated in time.

    Parameters
    ----------
    times : array_like, shape (T,)
        Increasing times, model units.
    positions : array_like, shape (T,)
        Unwrapped front positions along the motion, h.
    window : float
        Velocity window, time units.
    fraction : float, optional
        Band of the plateau, a fraction of its velocity, in (0, 1).
    min_duration : float, optional
        Shortest plateau, time units (default three windows).
    min_travel : float, optional
        Net advance below which the front "never moves", h (default 1 h, about three particle
        spacings: the wetting noise of a front at rest is a fraction of a spacing).

    Returns
    -------
    Plateau
    """
    t = np.asarray(times, dtype=float)
    x = np.asarray(positions, dtype=float)
    if t.ndim != 1 or t.shape != x.shape:
        raise ParameterError(f"times and positions need equal 1-D shapes, got {t.shape} and {x.shape}")
    if t.size < 3:
        raise ParameterError(f"a velocity plateau needs at least 3 frames, got {t.size}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(x))):
        raise ParameterError("times and positions must be finite")
    if np.any(np.diff(t) <= 0):
        raise ParameterError("times must increase strictly")
    if not 0 < fraction < 1:
        raise ParameterError(f"plateau fraction must lie in (0, 1), got {fraction!r}")
    if not min_travel >= 0:
        raise ParameterError(f"min_travel must be >= 0, got {min_travel!r}")
    window = float(window)
    min_duration = 3.0 * window if min_duration is None else float(min_duration)
    v = window_velocity(t, x, window)
    tol = 1e-9 * max(np.ptp(t), 1.0)
    full = np.isfinite(v) & (t - t[0] >= window / 2 - tol) & (t[-1] - t >= window / 2 - tol)
    if np.count_nonzero(full) < 3:
        raise ParameterError(f"velocity window {window:.4g}: fewer than 3 frames have their whole window inside "
                             f"the trajectory ({t.size} frames over {np.ptp(t):.4g} time units) with at least 3 "
                             "frames in it; the window must span 3 frames and fit the trajectory with room to spare")
    travel = float(x[-1] - x[0])
    i_max = int(np.flatnonzero(full)[np.argmax(v[full])])
    v_max = float(v[i_max])
    common = dict(v_max=v_max, t_v_max=float(t[i_max]), travel=travel, fraction=float(fraction), window=window,
                  min_duration=min_duration, min_travel=float(min_travel))

    def none(reason, detail):
        return Plateau(False, reason, detail, float("nan"), float("nan"), start=0, stop=0, t_start=float("nan"),
                       t_end=float("nan"), **common)

    if travel < min_travel or not v_max > 0:
        return none("never moves", f"the front advanced {travel:.3g} h in {np.ptp(t):.4g} time units "
                                   f"(less than min_travel = {min_travel:g} h)")
    first, last = np.flatnonzero(full)[[0, -1]]
    # start from the 80th percentile, not the maximum: a noise spike cannot hold the band to itself
    level, span = float(np.percentile(v[full], 80.0)), None
    for _ in range(50):
        start, stop = _span_around(t, full & (v >= (1.0 - fraction) * level), i_max, window)
        start = 0 if start == first else start
        stop = t.size if stop == last + 1 else stop
        if (start, stop) == span:
            break
        span = (start, stop)
        level = stats.linregress(t[start:stop], x[start:stop]).slope if stop - start >= 3 else level
    duration = float(t[stop - 1] - t[start])
    if stop == t.size:
        if duration < min_duration:
            return none("still accelerating",
                        f"the velocity reaches its band (within {fraction:.0%} of {level:.4g}) only in the last "
                        f"{duration:.4g} time units, less than min_duration = {min_duration:.4g}")
        half = np.arange((start + stop) // 2, stop)
        if half.size >= 6:
            gain, gain_err = _gain(t[half], x[half])
            if gain > fraction / 3.0 * level and gain > 3.0 * gain_err:
                return none("still accelerating",
                            f"the front still gains speed at the end: {gain:.3g} +- {gain_err:.2g} "
                            f"({gain / level:.1%} of v = {level:.4g}) over the last {np.ptp(t[half]):.4g} time "
                            f"units, more than fraction/3 = {fraction / 3:.1%} and than 3 times its error")
    if duration < min_duration:
        return none("peak too short", f"the velocity stays within {fraction:.0%} of its plateau level "
                                      f"{level:.4g} for {duration:.4g} time units only "
                                      f"(min_duration = {min_duration:.4g})")
    ts, xs = t[start:stop], x[start:stop]
    vel, err = fit_velocity(ts, xs)
    return Plateau(True, "plateau", f"v_w within {fraction:.0%} of v for {duration:.4g} time units",
                   vel, err, start=int(start), stop=int(stop), t_start=float(ts[0]),
                   t_end=float(ts[-1]), **common)
