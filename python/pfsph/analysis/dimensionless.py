"""Dimensionless numbers and scaling fits of Kordilla et al. (2013), section 3-5.

All inputs are in consistent units (model units or SI); nothing here converts.

* :func:`bond_number` -- eq. 26, ``Bo = rho g V^(2/3) / sigma``
* :func:`bond_number_prime` -- eq. 27, ``Bo' = rho g (2R)^2 sin(alpha) / sigma``
* :func:`capillary_number` -- eq. 30, ``Ca = mu v / sigma``
* :func:`reynolds_number` -- eq. 33, ``Re = rho v V^(1/3) / mu``
* :func:`capillary_length` -- eq. 32, ``lambda_c = sqrt(sigma / (rho g))``
* :func:`elsherbini_jacobi_ratio` -- eq. 28, ``theta_min/theta_max(Bo')``
* :func:`compare_elsherbini_jacobi` -- simulated ratios against eq. 28
* :func:`fit_podgorski` -- eq. 31, ``Ca = gamma Bo sin(alpha) - Delta_theta``
* :func:`linear_fit` -- the straight-line fit over drops that eq. 31 and Young-Laplace (eq. 24) use
"""

import numpy as np
from scipy import stats

from ..errors import FitError, ParameterError


def _positive(name, value):
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ParameterError(f"{name} must be positive and finite, got {value!r}")
    return arr


def linear_fit(x, y, what, x_name, y_name):
    """Least-squares line ``y = slope x + intercept`` through one value per drop, with the checks it needs.

    Parameters
    ----------
    x, y : array_like
        One value per drop, any consistent units.
    what : str
        Name of the fit in error messages (e.g. ``"Podgorski"``).
    x_name, y_name : str
        Names of ``x`` and ``y`` in error messages.

    Returns
    -------
    scipy.stats._stats_py.LinregressResult
        ``slope``, ``intercept``, ``rvalue``, ``stderr``, ``intercept_stderr``.

    Raises
    ------
    ParameterError
        Unequal lengths or values that are not finite.
    FitError
        Fewer than 3 drops, or all ``x`` equal (slope undefined).
    """
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    if x.shape != y.shape:
        raise ParameterError(f"{y_name} and {x_name} need equal lengths, got {y.size} and {x.size}")
    if x.size < 3:
        raise FitError(f"the {what} fit needs at least 3 drops, got {x.size}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ParameterError(f"{y_name} and {x_name} must be finite")
    if np.ptp(x) == 0:
        raise FitError(f"all {x_name} values are equal ({x[0]:g}); the slope of the {what} fit is undefined")
    return stats.linregress(x, y)


def _out(x):
    x = np.asarray(x, dtype=float)
    return float(x) if x.ndim == 0 else x


def bond_number(density, gravity, volume, sigma):
    """Bond number of a drop, eq. 26.

    Parameters
    ----------
    density : float or array_like
        Mass density rho (model: 39.2 m/h^3).
    gravity : float or array_like
        Magnitude of the gravitational acceleration g.
    volume : float or array_like
        Drop volume V.
    sigma : float or array_like
        Surface tension.

    Returns
    -------
    float or numpy.ndarray
        ``rho g V^(2/3) / sigma`` (dimensionless).
    """
    rho = _positive("density", density)
    g = _positive("gravity", gravity)
    v = _positive("volume", volume)
    s = _positive("sigma", sigma)
    return _out(rho * g * v ** (2.0 / 3.0) / s)


def bond_number_prime(density, gravity, radius, sigma, alpha_deg):
    """Bond number of ElSherbini & Jacobi, eq. 27.

    Parameters
    ----------
    density, gravity, sigma : float or array_like
        As in :func:`bond_number`.
    radius : float or array_like
        Drop radius R (length).
    alpha_deg : float or array_like
        Inclination of the wall from the horizontal, degrees.

    Returns
    -------
    float or numpy.ndarray
        ``rho g (2R)^2 sin(alpha) / sigma``.
    """
    rho = _positive("density", density)
    g = _positive("gravity", gravity)
    r = _positive("radius", radius)
    s = _positive("sigma", sigma)
    alpha = np.radians(np.asarray(alpha_deg, dtype=float))
    return _out(rho * g * (2.0 * r) ** 2 / s * np.sin(alpha))


def capillary_number(viscosity, velocity, sigma):
    """Capillary number, eq. 30: ``Ca = mu v / sigma``.

    Parameters
    ----------
    viscosity : float or array_like
        Dynamic viscosity mu (model: mu_sph).
    velocity : float or array_like
        Drop velocity v (length/time).
    sigma : float or array_like
        Surface tension.

    Returns
    -------
    float or numpy.ndarray
    """
    mu = _positive("viscosity", viscosity)
    s = _positive("sigma", sigma)
    return _out(mu * np.asarray(velocity, dtype=float) / s)


def reynolds_number(density, velocity, volume, viscosity):
    """Reynolds number of a drop, eq. 33: ``Re = rho v V^(1/3) / mu``.

    Parameters
    ----------
    density : float or array_like
        Mass density rho.
    velocity : float or array_like
        Drop velocity v.
    volume : float or array_like
        Drop volume V.
    viscosity : float or array_like
        Dynamic viscosity mu.

    Returns
    -------
    float or numpy.ndarray
    """
    rho = _positive("density", density)
    v = _positive("volume", volume)
    mu = _positive("viscosity", viscosity)
    return _out(rho * np.asarray(velocity, dtype=float) * v ** (1.0 / 3.0) / mu)


def capillary_length(sigma, density, gravity):
    """Capillary length, eq. 32: ``lambda_c = sqrt(sigma / (rho g))``.

    Parameters
    ----------
    sigma, density, gravity : float or array_like
        Surface tension, mass density, gravitational acceleration.

    Returns
    -------
    float or numpy.ndarray
        Length.
    """
    s = _positive("sigma", sigma)
    rho = _positive("density", density)
    g = _positive("gravity", gravity)
    return _out(np.sqrt(s / (rho * g)))


#: Coefficients (a, b, c) of eq. 28: ratio = a Bo'^2 + b Bo' + c.
ELSHERBINI_JACOBI_COEFFS = (0.01, -0.155, 0.97)


def elsherbini_jacobi_ratio(bo_prime):
    """theta_min/theta_max at the critical state, ElSherbini & Jacobi, eq. 28.

    Parameters
    ----------
    bo_prime : float or array_like
        Bond number Bo' of eq. 27 (the correlation was measured for 0-3).

    Returns
    -------
    float or numpy.ndarray
        ``0.01 Bo'^2 - 0.155 Bo' + 0.97``.
    """
    b = np.asarray(bo_prime, dtype=float)
    if not np.all(np.isfinite(b)) or np.any(b < 0):
        raise ParameterError(f"Bo' must be non-negative and finite, got {bo_prime!r}")
    a2, a1, a0 = ELSHERBINI_JACOBI_COEFFS
    return _out(a2 * b**2 + a1 * b + a0)


def compare_elsherbini_jacobi(theta_min, theta_max, bo_prime, measurement_error_deg=5.0):
    """Compare simulated critical-state angle ratios with eq. 28.

    Parameters
    ----------
    theta_min, theta_max : array_like
        Receding (minimum) and advancing (maximum) contact angles, degrees.
    bo_prime : array_like
        Bond number Bo' of each drop (eq. 27).
    measurement_error_deg : float, optional
        Uncertainty of one angle, degrees (paper: +-5 deg); propagated to the ratio.

    Returns
    -------
    dict
        ``ratio`` (simulated), ``ratio_err``, ``ratio_eq28``, ``residual``
        (simulated - eq. 28), ``rms_residual``, ``within_error`` (fraction of
        drops whose residual is within ``ratio_err``).
    """
    tmin = np.atleast_1d(np.asarray(theta_min, dtype=float))
    tmax = np.atleast_1d(np.asarray(theta_max, dtype=float))
    bo = np.atleast_1d(np.asarray(bo_prime, dtype=float))
    if not (tmin.shape == tmax.shape == bo.shape):
        raise ParameterError(
            f"theta_min, theta_max and bo_prime need equal lengths, got {tmin.size}, {tmax.size}, {bo.size}"
        )
    if np.any(tmax <= 0):
        raise ParameterError(f"theta_max must be positive, got {tmax.tolist()}")
    ratio = tmin / tmax
    err = ratio * np.hypot(measurement_error_deg / tmin, measurement_error_deg / tmax)
    ref = np.atleast_1d(elsherbini_jacobi_ratio(bo))
    res = ratio - ref
    return {
        "ratio": ratio,
        "ratio_err": err,
        "ratio_eq28": ref,
        "residual": res,
        "rms_residual": float(np.sqrt(np.mean(res**2))),
        "within_error": float(np.mean(np.abs(res) <= err)),
    }


def fit_podgorski(ca, bo_sin_alpha):
    """Fit the Podgorski/Ghezzehei scaling, eq. 31: ``Ca = gamma Bo sin(alpha) - Delta_theta``.

    Parameters
    ----------
    ca : array_like
        Capillary numbers of the drops (eq. 30).
    bo_sin_alpha : array_like
        ``Bo sin(alpha)`` of the same drops (eq. 26 times sine of inclination).

    Returns
    -------
    dict
        ``gamma``, ``gamma_err`` (standard error), ``delta_theta``,
        ``delta_theta_err``, ``r_squared``, ``n``, and ``bo_sin_alpha_onset``
        (``Delta_theta / gamma``, where Ca reaches zero).
    """
    fit = linear_fit(bo_sin_alpha, ca, "Podgorski", "bo_sin_alpha", "ca")
    return {
        "gamma": float(fit.slope),
        "gamma_err": float(fit.stderr),
        "delta_theta": float(-fit.intercept),
        "delta_theta_err": float(fit.intercept_stderr),
        "r_squared": float(fit.rvalue**2),
        "n": int(np.size(ca)),
        "bo_sin_alpha_onset": float(-fit.intercept / fit.slope) if fit.slope != 0 else float("nan"),
    }
