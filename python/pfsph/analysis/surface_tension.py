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

from ..dumpio import DENSITY_COLUMNS, STRESS_COLUMNS
from ..errors import DumpError, EmptyClusterError, ParameterError
from ..params import H, NUMBER_DENSITY
from . import drop as dropmod
from .base import DropAnalysis, PerFrame
from .dimensionless import linear_fit


def inside_sphere(positions, center, r_v):
    """Which particles lie within ``r_v`` (h) of ``center`` (h): boolean mask, shape (N,)."""
    d = positions - np.asarray(center, dtype=float)
    return np.einsum("ij,ij->i", d, d) <= r_v * r_v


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
    inside = inside_sphere(positions, center, r_v)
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
    if np.any(r <= 0):
        raise ParameterError(f"radii must be positive, got {r.tolist()}")
    fit = linear_fit(1.0 / r, pressures, "Delta P vs 1/R", "1/R", "pressures")
    return {"sigma": float(fit.slope / 2), "sigma_err": float(fit.stderr / 2), "intercept": float(fit.intercept),
            "intercept_err": float(fit.intercept_stderr), "r_squared": float(fit.rvalue**2), "n": int(r.size)}


class SurfaceTension(DropAnalysis):
    """Virial pressure and Young-Laplace surface tension of a free drop, per frame.

    Parameters
    ----------
    atoms, fluid, verbose
        Trajectory (opened with ``columns=STRESS_COLUMNS``), fluid and progress bar, as for
        :class:`~pfsph.analysis.base.DropAnalysis`.
    radius : float, optional
        Drop radius R, h.  Default: from the drop's volume, ``sum(m / rho)``
        with the dumped density ``f_dens[1]`` if present, else ``N / density``.
    density : float, optional
        Number density used when no density column is dumped, 1/h^3.
    h : float, optional
        Kernel support, h; ``r_v = R - h``.
    mass : float, optional
        Particle mass, m.
    cluster_cutoff : float, optional
        Linking distance of the drop cluster, h.

    Attributes
    ----------
    results.pressure : numpy.ndarray, shape (n_frames,)
        Virial pressure inside r_v (eq. 25), pressure units.
    results.radius, results.r_v : numpy.ndarray
        Drop radius R and virial sphere radius r_v = R - h, h.
    results.n_inside : numpy.ndarray of int
        Particles inside r_v.
    results.sigma : numpy.ndarray
        ``R P / 2``, force per length.
    results.eos_pressure : numpy.ndarray
        Mean ``f_dens[2]`` inside r_v (NaN without that column), a cross-check, pressure units.
    results.sigma_mean, results.sigma_std, results.pressure_mean : float
        Mean and standard deviation of sigma over frames, mean pressure.
    """

    PER_FRAME = (PerFrame("pressure"), PerFrame("radius"), PerFrame("r_v"), PerFrame("n_inside", int),
                 PerFrame("sigma"), PerFrame("eos_pressure"))

    def __init__(self, atoms, fluid=dropmod.FLUID_SELECTION, *, radius=None, density=NUMBER_DENSITY, h=H,
                 mass=1.0, cluster_cutoff=0.6, verbose=False):
        super().__init__(atoms, fluid, verbose=verbose)
        missing = [c for c in STRESS_COLUMNS if c not in self._trajectory.ts.data]
        if missing:
            raise DumpError(
                f"surface tension needs the dump columns {', '.join(STRESS_COLUMNS)} "
                f"(compute stress/atom NULL); missing: {', '.join(missing)}"
            )
        self._radius, self._density, self._h, self._mass, self._cutoff = radius, density, h, mass, cluster_cutoff

    def _column(self, name, drop):
        """A dumped per-atom column over the drop particles."""
        return np.asarray(self._ts.data[name])[self.fluid.indices][drop.mask]

    def _single_frame(self):
        drop = dropmod.main_drop(self.fluid, self._ts.dimensions[:3], cutoff=self._cutoff)
        center = drop.com
        dens_col = DENSITY_COLUMNS[0]
        if self._radius is not None:
            radius = float(self._radius)
        elif dens_col in self._ts.data:
            rho = self._column(dens_col, drop)
            if np.any(rho <= 0):
                raise DumpError(f"non-positive density in column {dens_col}")
            radius = (3.0 * np.sum(self._mass / rho) / (4 * np.pi)) ** (1 / 3)
        else:
            radius = (3.0 * drop.n_particles / (4 * np.pi * self._density)) ** (1 / 3)
        r_v = radius - self._h
        stress = np.column_stack([self._column(c, drop) for c in STRESS_COLUMNS])
        p, n_in = virial_pressure(drop.positions, stress, center, r_v)
        eos = np.nan
        if DENSITY_COLUMNS[1] in self._ts.data:
            eos = np.mean(self._column(DENSITY_COLUMNS[1], drop)[inside_sphere(drop.positions, center, r_v)])
        self._store({"pressure": p, "radius": radius, "r_v": r_v, "n_inside": n_in, "sigma": radius * p / 2.0,
                     "eos_pressure": eos})

    def _conclude(self):
        self.results.sigma_mean = float(np.mean(self.results.sigma))
        self.results.sigma_std = float(np.std(self.results.sigma))
        self.results.pressure_mean = float(np.mean(self.results.pressure))

    def _summary(self):
        r = self.results
        return {"sigma_mean": r.sigma_mean, "sigma_std": r.sigma_std, "pressure_mean": r.pressure_mean,
                "radius": r.radius[-1], "r_v": r.r_v[-1]}
