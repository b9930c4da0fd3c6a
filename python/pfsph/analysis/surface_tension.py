"""Surface tension from the virial pressure inside free drops (paper section 3.1).

The pressure inside a sphere of radius ``r_v = R - h`` about the drop centre is
the virial of eq. 25 with the lost pi restored,

    P = 1 / (2 d V_r) sum_i sum_j r_ij . f_ij,   V_r = 4/3 pi r_v^3,  d = 3,

which, with LAMMPS ``compute stress/atom NULL`` (per-atom stress times volume,
the negative of the per-atom virial), is

    P = -sum_{i in V_r} (S_xx + S_yy + S_zz)_i / (3 V_r).

With no gas phase ``Delta P = P`` and Young-Laplace (eq. 24) gives
``sigma = R Delta P / 2``; over several drops ``Delta P = 2 sigma / R`` and
sigma is half the slope of Delta P against 1/R.
"""

import numpy as np
from MDAnalysis.analysis.base import AnalysisBase
from scipy import stats

from ..dumpio import DENSITY_COLUMNS, STRESS_COLUMNS
from ..errors import DumpError, EmptyClusterError, FitError, ParameterError
from ..scene import FLUID, PAPER_DENSITY
from . import drop as dropmod


def virial_pressure(positions, stress, center, r_v):
    """Virial pressure inside a sphere (eq. 25, pi restored).

    Parameters
    ----------
    positions : numpy.ndarray, shape (N, 3)
        Particle positions (whole), h.
    stress : numpy.ndarray, shape (N, 3)
        Diagonal per-atom stress times volume (``c_stress[1..3]``), pressure * volume.
    center : array_like, shape (3,)
        Sphere centre, h.
    r_v : float
        Sphere radius, h.

    Returns
    -------
    tuple
        ``(P, n_inside)``; P in pressure units.
    """
    if r_v <= 0:
        raise ParameterError(f"virial sphere radius r_v = R - h must be positive, got {r_v:.3f} h (drop too small)")
    d = positions - np.asarray(center, dtype=float)
    inside = np.einsum("ij,ij->i", d, d) <= r_v * r_v
    n = int(inside.sum())
    if n == 0:
        raise EmptyClusterError(f"no particle within r_v = {r_v:.3f} h of the drop centre")
    vol = 4.0 / 3.0 * np.pi * r_v**3
    return float(-np.sum(stress[inside]) / (3.0 * vol)), n


def sigma_from_drops(radii, pressures):
    """Surface tension from the slope of Delta P against 1/R over several drops.

    Parameters
    ----------
    radii : array_like
        Drop radii R, h.
    pressures : array_like
        Pressure differences Delta P, pressure units.

    Returns
    -------
    dict
        ``sigma`` (half the slope, force/length), ``sigma_err``, ``intercept``,
        ``intercept_err``, ``r_squared``, ``n``.
    """
    r = np.asarray(radii, dtype=float).ravel()
    p = np.asarray(pressures, dtype=float).ravel()
    if r.size != p.size:
        raise ParameterError(f"radii and pressures need equal lengths, got {r.size} and {p.size}")
    if r.size < 3:
        raise FitError(f"the Delta P vs 1/R fit needs at least 3 drops, got {r.size}")
    if np.any(r <= 0):
        raise ParameterError(f"radii must be positive, got {r.tolist()}")
    if np.ptp(r) == 0:
        raise FitError("all drop radii are equal; the slope of Delta P vs 1/R is undefined")
    fit = stats.linregress(1.0 / r, p)
    return {"sigma": float(fit.slope / 2), "sigma_err": float(fit.stderr / 2), "intercept": float(fit.intercept),
            "intercept_err": float(fit.intercept_stderr), "r_squared": float(fit.rvalue**2), "n": int(r.size)}


class SurfaceTension(AnalysisBase):
    """Virial pressure and Young-Laplace surface tension of a free drop, per frame.

    Parameters
    ----------
    universe : MDAnalysis.Universe
        From :func:`pfsph.dumpio.open_dump` with ``columns=STRESS_COLUMNS``.
    radius : float, optional
        Drop radius R, h.  Default: from the drop's volume, ``sum(m / rho)``
        with the dumped density ``f_dens[1]`` if present, else ``N / density``.
    density : float, optional
        Number density used when no density column is dumped, 1/h^3.
    h : float, optional
        Kernel support; ``r_v = R - h``.
    mass : float, optional
        Particle mass, m.
    cluster_cutoff : float, optional
        Linking distance of the drop cluster, h.

    Attributes
    ----------
    results.pressure, results.radius, results.r_v, results.sigma, results.n_inside : numpy.ndarray
        Per frame; pressure in pressure units, sigma in force/length.
    results.eos_pressure : numpy.ndarray
        Mean ``f_dens[2]`` inside r_v (NaN without that column), a cross-check.
    results.sigma_mean, results.sigma_std, results.pressure_mean : float
    """

    def __init__(self, universe, radius=None, density=PAPER_DENSITY, h=1.0, mass=1.0, cluster_cutoff=0.6,
                 fluid_type=FLUID, verbose=False):
        super().__init__(universe.trajectory, verbose=verbose)
        self._fluid = dropmod.select_type(universe, fluid_type, "fluid")
        missing = [c for c in STRESS_COLUMNS if c not in universe.trajectory.ts.data]
        if missing:
            raise DumpError(
                f"surface tension needs the dump columns {', '.join(STRESS_COLUMNS)} "
                f"(compute stress/atom NULL); missing: {', '.join(missing)}"
            )
        self._radius, self._density, self._h, self._mass, self._cutoff = radius, density, h, mass, cluster_cutoff

    def _prepare(self):
        self._rows = []

    def _single_frame(self):
        lengths = self._ts.dimensions[:3].astype(float)
        idx = self._fluid.indices
        pos = self._fluid.positions.astype(float)
        stress = np.column_stack([self._ts.data[c][idx] for c in STRESS_COLUMNS])
        mask = dropmod.clusters(pos, lengths, self._cutoff) == 0
        pts = pos[mask]
        c = dropmod.periodic_center(pts, lengths)
        whole = dropmod.make_whole(pts, lengths, c)
        center = whole.mean(axis=0)
        dens_col = DENSITY_COLUMNS[0]
        if self._radius is not None:
            radius = float(self._radius)
        elif dens_col in self._ts.data:
            rho = self._ts.data[dens_col][idx][mask]
            if np.any(rho <= 0):
                raise DumpError(f"non-positive density in column {dens_col}")
            radius = (3.0 * np.sum(self._mass / rho) / (4 * np.pi)) ** (1 / 3)
        else:
            radius = (3.0 * len(pts) / (4 * np.pi * self._density)) ** (1 / 3)
        r_v = radius - self._h
        p, n_in = virial_pressure(whole, stress[mask], center, r_v)
        eos = np.nan
        if DENSITY_COLUMNS[1] in self._ts.data:
            d = whole - center
            inside = np.einsum("ij,ij->i", d, d) <= r_v * r_v
            eos = float(np.mean(self._ts.data[DENSITY_COLUMNS[1]][idx][mask][inside]))
        self._rows.append((self._ts.time, p, radius, r_v, n_in, eos))

    def _conclude(self):
        rows = np.array(self._rows, dtype=float)
        self.results.times = rows[:, 0]
        self.results.pressure = rows[:, 1]
        self.results.radius = rows[:, 2]
        self.results.r_v = rows[:, 3]
        self.results.n_inside = rows[:, 4].astype(int)
        self.results.eos_pressure = rows[:, 5]
        self.results.sigma = self.results.radius * self.results.pressure / 2.0
        self.results.sigma_mean = float(np.mean(self.results.sigma))
        self.results.sigma_std = float(np.std(self.results.sigma))
        self.results.pressure_mean = float(np.mean(self.results.pressure))

    def table(self):
        """Per-frame rows (list of dict) for CSV output."""
        r = self.results
        return [{"time": float(r.times[i]), "pressure": float(r.pressure[i]), "radius": float(r.radius[i]),
                 "r_v": float(r.r_v[i]), "n_inside": int(r.n_inside[i]), "sigma": float(r.sigma[i]),
                 "eos_pressure": float(r.eos_pressure[i])} for i in range(len(r.times))]
