"""The pfsph smoothing kernel (quintic spline, Kordilla et al. 2013, eq. 5).

This is the one Python implementation of the kernel used by pfsph; the C++
plugin (``lammps-package/pfsph_kernel.h``) implements the same formulas.
All functions are vectorised over numpy arrays (scalars in, scalars out).

With the support ``h`` (= the pair cutoff) and ``q = 3 r / h``::

    w(q) = (3-q)^5 - 6 (2-q)^5 [q<2] + 15 (1-q)^5 [q<1],   w = 0 for q >= 3
    W(r, h) = alpha(h) w(3 r / h),   alpha(h) = 9 / (40 pi h^3)
    dW/dr   = alpha(h) (3 / h) w'(q)

so that the volume integral of W over the ball of radius h is 1.
``tail(q)`` is the integral of w from q to 3 (used by the cohesion potential).

Can be imported as ``pfsph.kernel`` or loaded by path (it needs only numpy).
"""

from __future__ import annotations

import numpy as np

__all__ = ["alpha", "w", "dw_dq", "kernel", "kernel_dr", "tail", "W0_SHAPE"]

#: w(0) = 3^5 - 6 * 2^5 + 15 = 66
W0_SHAPE = 66.0


def _pos(x):
    """max(x, 0), elementwise."""
    return np.maximum(x, 0.0)


def _out(value, like):
    """Return a Python float for scalar input, else the array."""
    return float(value) if np.ndim(like) == 0 else value


def alpha(h):
    """Normalisation alpha(h) = 9 / (40 pi h^3) of W(r, h) = alpha w(3 r / h)."""
    h = np.asarray(h, dtype=float)
    return _out(9.0 / (40.0 * np.pi * h**3), h)


def w(q):
    """Kernel shape w(q) on q = 3 r / h (zero for q >= 3)."""
    q = np.asarray(q, dtype=float)
    val = _pos(3.0 - q) ** 5 - 6.0 * _pos(2.0 - q) ** 5 + 15.0 * _pos(1.0 - q) ** 5
    return _out(val, q)


def dw_dq(q):
    """Derivative w'(q) (zero for q >= 3)."""
    q = np.asarray(q, dtype=float)
    val = -5.0 * _pos(3.0 - q) ** 4 + 30.0 * _pos(2.0 - q) ** 4 - 75.0 * _pos(1.0 - q) ** 4
    return _out(val, q)


def tail(q):
    """Integral of w(s) ds from s = q to 3 (zero for q >= 3)."""
    q = np.asarray(q, dtype=float)
    val = _pos(3.0 - q) ** 6 / 6.0 - _pos(2.0 - q) ** 6 + 2.5 * _pos(1.0 - q) ** 6
    return _out(val, q)


def kernel(r, h):
    """W(r, h) = alpha(h) w(3 r / h)."""
    r = np.asarray(r, dtype=float)
    h = np.asarray(h, dtype=float)
    val = alpha(h) * np.asarray(w(3.0 * r / h))
    return _out(val, np.broadcast_to(r, np.broadcast(r, h).shape) if r.ndim or h.ndim else r)


def kernel_dr(r, h):
    """dW/dr(r, h) = alpha(h) (3 / h) w'(3 r / h)."""
    r = np.asarray(r, dtype=float)
    h = np.asarray(h, dtype=float)
    val = alpha(h) * (3.0 / h) * np.asarray(dw_dq(3.0 * r / h))
    return _out(val, np.broadcast_to(r, np.broadcast(r, h).shape) if r.ndim or h.ndim else r)
