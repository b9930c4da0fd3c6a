"""Kinematics of the main drop: centre of mass, front, rear, velocity (paper section 4.2).

The main drop is the largest connected fluid cluster with any joined film cut
away (:func:`pfsph.analysis.drop.main_drop`).  Positions are made whole
across the periodic x-y boundaries and the centre is unwrapped over frames, so
a drop that runs through the boundary several times keeps a continuous path.
Velocities are slopes of linear fits over a sliding time window, long enough to
average the front's wetting fluctuations; the drop runs along ``downhill_deg``
(0 = +x, eq. 23).
"""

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
        Time of each analyzed frame, model units (e.g. :func:`pfsph.dumpio.step_times`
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
        if self._times is not None and self._times.size != self.n_frames:
            raise ParameterError(f"{self._times.size} times given for {self.n_frames} analyzed frames")
        # extent of the drop ahead of and behind its centre of mass, h
        self._ahead = np.full(self.n_frames, np.nan)
        self._behind = np.full(self.n_frames, np.nan)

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
