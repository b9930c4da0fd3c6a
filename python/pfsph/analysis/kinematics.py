"""Kinematics of the main drop: centre of mass, front, rear, velocity (paper section 4.2).

The main drop is the largest connected fluid cluster with any joined film cut
away (:func:`pfsph.analysis.drop.select_drop`).  Positions are made whole
across the periodic x-y boundaries and the centre is unwrapped over frames, so
a drop that runs through the boundary several times keeps a continuous path.
Velocities are slopes of linear fits over a sliding time window, long enough to
average the front's wetting fluctuations; the drop runs along ``downhill_deg``
(0 = +x, eq. 23).
"""

import numpy as np
from MDAnalysis.analysis.base import AnalysisBase
from scipy import stats

from ..errors import ParameterError
from ..scene import FLUID, WALL
from . import drop as dropmod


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


class DropKinematics(AnalysisBase):
    """Centre of mass, front and rear of the main drop over a trajectory.

    Parameters
    ----------
    universe : MDAnalysis.Universe
        From :func:`pfsph.dumpio.open_dump`.
    window : float, optional
        Velocity window, time units (default: a fifth of the analysed span).
    times : array_like, optional
        Time of each analysed frame (e.g. :func:`pfsph.dumpio.step_times`);
        default ``ts.time``.
    downhill_deg : float, optional
        Direction of motion in the x-y plane, degrees (0 = +x).
    cluster_cutoff : float, optional
        Linking distance of the drop cluster, h.
    film_height : float or None, optional
        Fluid columns lower than this above the wall are film, not drop, h.
    fluid_type, wall_type : int, optional
        LAMMPS atom types.

    Attributes
    ----------
    results.times : numpy.ndarray
    results.com : numpy.ndarray, shape (T, 3)
        Unwrapped centre of mass (equal masses), h.
    results.front, results.rear : numpy.ndarray
        Unwrapped positions of the most downhill and most uphill drop particle
        along the direction of motion, h.
    results.n_drop : numpy.ndarray
    results.velocity_com, results.velocity_front : numpy.ndarray
        Windowed velocities, h per time unit.
    results.v_max, results.t_v_max : float
        Maximum windowed front velocity and its time.
    results.mean_velocity : float
        Slope of a fit of the front over all frames.
    """

    def __init__(self, universe, window=None, times=None, downhill_deg=0.0, cluster_cutoff=0.6, film_height=1.0,
                 fluid_type=FLUID, wall_type=WALL, verbose=False):
        super().__init__(universe.trajectory, verbose=verbose)
        self._fluid = dropmod.select_type(universe, fluid_type, "fluid")
        self._wall = universe.select_atoms(f"type {wall_type}")
        self._window = window
        self._times_in = times
        self._dir = np.array([np.cos(np.radians(downhill_deg)), np.sin(np.radians(downhill_deg))])
        self._cutoff = cluster_cutoff
        self._film = film_height if self._wall.n_atoms else None

    def _prepare(self):
        self._rows = []

    def _single_frame(self):
        lengths = self._ts.dimensions[:3].astype(float)
        fluid = self._fluid.positions.astype(float)
        top = dropmod.wall_top(self._wall.positions) if self._wall.n_atoms else None
        mask = dropmod.select_drop(fluid, lengths, top, self._cutoff, self._film)
        pts = fluid[mask]
        c = dropmod.periodic_center(pts, lengths)
        whole = dropmod.make_whole(pts, lengths, c)
        com = whole.mean(axis=0)
        along = (whole[:, :2] - com[:2]) @ self._dir
        self._rows.append((self._ts.time, com, along.max(), along.min(), len(pts), lengths))

    def _conclude(self):
        t = np.array([r[0] for r in self._rows], dtype=float)
        if self._times_in is not None:
            t = np.asarray(self._times_in, dtype=float)
            if t.size != len(self._rows):
                raise ParameterError(f"{t.size} times given for {len(self._rows)} analysed frames")
        com = np.array([r[1] for r in self._rows])
        lengths = self._rows[0][5]
        for k in range(2):
            com[:, k] = np.unwrap(com[:, k], period=lengths[k])
        s = com[:, :2] @ self._dir
        front = s + np.array([r[2] for r in self._rows])
        rear = s + np.array([r[3] for r in self._rows])
        self.results.times = t
        self.results.com = com
        self.results.front = front
        self.results.rear = rear
        self.results.n_drop = np.array([r[4] for r in self._rows])
        span = np.ptp(t) if t.size > 1 else 0.0
        window = self._window if self._window is not None else max(span / 5.0, 1e-12)
        self.results.window = float(window)
        if t.size >= 3:
            self.results.velocity_com = window_velocity(t, s, window)
            self.results.velocity_front = window_velocity(t, front, window)
            self.results.velocity_rear = window_velocity(t, rear, window)
            vf = self.results.velocity_front
            ok = np.isfinite(vf)
            i = int(np.flatnonzero(ok)[np.argmax(vf[ok])]) if ok.any() else 0
            self.results.v_max = float(vf[i]) if ok.any() else float("nan")
            self.results.t_v_max = float(t[i])
            fit = stats.linregress(t, front)
            self.results.mean_velocity = float(fit.slope)
            self.results.mean_velocity_err = float(fit.stderr)
            self.results.mean_velocity_com = float(stats.linregress(t, s).slope)
        else:
            nan = np.full(t.size, np.nan)
            self.results.velocity_com = self.results.velocity_front = self.results.velocity_rear = nan
            self.results.v_max = self.results.t_v_max = float("nan")
            self.results.mean_velocity = self.results.mean_velocity_err = float("nan")
            self.results.mean_velocity_com = float("nan")

    def table(self):
        """Per-frame rows (list of dict) for CSV output."""
        r = self.results
        return [{"time": float(r.times[i]), "com_x": float(r.com[i, 0]), "com_y": float(r.com[i, 1]),
                 "com_z": float(r.com[i, 2]), "front": float(r.front[i]), "rear": float(r.rear[i]),
                 "n_drop": int(r.n_drop[i]), "velocity_front": float(r.velocity_front[i]),
                 "velocity_com": float(r.velocity_com[i])} for i in range(len(r.times))]
