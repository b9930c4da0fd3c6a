"""The pfsph equations of state (Kordilla et al. 2013, eq. 17), the twin of :mod:`pfsph.kernel`.

This is the one Python implementation of the EOS; the C++ plugin
(``PfsphEquationOfState`` in ``lammps-package/fix_pfsph_density.cpp``) implements
the same formulas and ``tests/reference_model.py`` checks both independently.
All functions are vectorised over numpy arrays.

van der Waals, ``fix pfsph/density ... eos vdw kT a b [scale S]``::

    x = rho / S,   P = kT x / (1 - b x) - a x^2,   singular at b rho >= S

linear, ``fix pfsph/density ... eos linear c rho0 [p0 P0]``::

    P = c^2 (rho - rho0) + P0

``internal_energy(rho)`` is the energy per unit mass with ``du/drho = P / rho^2``
(what ``fix_modify dens energy yes`` adds to the potential energy).

The paper prints kT = 1.6, a = 3, b = 1/3 with rho = 39.2 and no scale: then
``b rho = 13 > 1``, beyond the singularity.  The scale that puts rho0 on the
liquid zero-pressure root, :func:`vdw_zero_pressure_scale`, is 16.9975
(docs/model.md section 3).

Can be imported as ``pfsph.eos`` or loaded by path (it needs only numpy).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["VanDerWaals", "Linear", "vdw_zero_pressure_scale"]


@dataclass(frozen=True)
class VanDerWaals:
    """van der Waals EOS of eq. 17 with the density scale ``scale`` (S = 1: the paper as printed).

    Parameters
    ----------
    kT, a, b : float
        Temperature, attraction and excluded volume of eq. 17 (paper: 1.6, 3, 1/3).
    scale : float, optional
        Density scale S, m/h^3: P is evaluated at ``rho / S``.
    """

    kT: float
    a: float
    b: float
    scale: float = 1.0

    def pressure(self, rho):
        """P(rho); non-finite where ``b rho >= S`` (see :meth:`singular`)."""
        x = np.asarray(rho, dtype=float) / self.scale
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.kT * x / (1.0 - self.b * x) - self.a * x * x

    def sound_speed_sq(self, rho):
        """dP/drho, (h / time)^2."""
        x = np.asarray(rho, dtype=float) / self.scale
        return (self.kT / (1.0 - self.b * x) ** 2 - 2.0 * self.a * x) / self.scale

    def internal_energy(self, rho):
        """u(rho) per unit mass, du/drho = P / rho^2."""
        x = np.asarray(rho, dtype=float) / self.scale
        return (self.kT * np.log(x / (1.0 - self.b * x)) - self.a * x) / self.scale

    def singular(self, rho):
        """True where the density reaches the excluded-volume singularity ``b rho >= S``."""
        return self.b * np.asarray(rho, dtype=float) >= self.scale

    def zero_pressure_roots(self):
        """The two roots of P(x) = 0 in the reduced density x = rho / S: (unstable, liquid)."""
        disc = self.a * self.a - 4.0 * self.a * self.b * self.kT
        if disc < 0:
            raise ValueError(f"vdW EOS kT = {self.kT}, a = {self.a}, b = {self.b} has no zero-pressure root "
                             "(supercritical)")
        s = math.sqrt(disc)
        return ((self.a - s) / (2.0 * self.a * self.b), (self.a + s) / (2.0 * self.a * self.b))


@dataclass(frozen=True)
class Linear:
    """Linear EOS ``P = c^2 (rho - rho0) + p0``."""

    c: float
    rho0: float
    p0: float = 0.0

    def pressure(self, rho):
        return self.c * self.c * (np.asarray(rho, dtype=float) - self.rho0) + self.p0

    def sound_speed_sq(self, rho):
        return np.full(np.shape(rho), self.c * self.c) if np.ndim(rho) else self.c * self.c

    def internal_energy(self, rho):
        rho = np.asarray(rho, dtype=float)
        return self.c * self.c * np.log(rho) + (self.c * self.c * self.rho0 - self.p0) / rho

    def singular(self, rho):
        return np.zeros(np.shape(rho), bool) if np.ndim(rho) else False


def vdw_zero_pressure_scale(kT, a, b, rho0):
    """The scale S that puts ``rho0`` on the liquid zero-pressure root of the vdW EOS, m/h^3.

    Examples
    --------
    >>> round(vdw_zero_pressure_scale(1.6, 3.0, 1.0 / 3.0, 39.2), 4)
    16.9975
    """
    x_liquid = VanDerWaals(kT, a, b).zero_pressure_roots()[1]
    return float(rho0) / x_liquid
