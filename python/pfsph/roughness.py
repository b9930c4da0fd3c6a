"""Self-affine rough surfaces: synthesis of periodic height fields and measurement of their Hurst exponent.

The paper's rough walls (Kordilla et al. 2013) are self-affine, with Hurst
exponents zeta = 0.25, 0.5 and 0.75.  This module makes
such height fields by Fourier (spectral) synthesis, :func:`self_affine_surface`,
and measures zeta back from any periodic height field, :func:`measure_hurst`.
It works on height arrays only and never on particles: :func:`pfsph.scene.rough_wall`
turns a height field into a wall.

Lengths are in h (the kernel support); heights and wavelengths likewise.
"""

import numpy as np

from .errors import check_positive, ParameterError


def self_affine_surface(nx, ny, dx, dy, hurst, rms, lambda_min, lambda_max, seed=0):
    """Periodic self-affine height field by Fourier (spectral) synthesis.

    The power spectrum is ``C(q) ~ q**(-2 (1 + hurst))`` for wavevectors
    ``2 pi / lambda_max <= |q| <= 2 pi / lambda_min`` and zero elsewhere; each
    Fourier mode has the amplitude of that spectrum and a uniformly random phase,
    taken from the Fourier transform of real Gaussian white noise drawn from
    ``seed`` (so the phases are Hermitian and the field is real).

    Parameters
    ----------
    nx, ny : int
        Grid points in x and y.
    dx, dy : float
        Grid spacing, h.
    hurst : float
        Hurst exponent zeta, 0 < zeta < 1.
    rms : float
        Root-mean-square height, h.
    lambda_min, lambda_max : float
        Short and long cut-off wavelengths, h.
    seed : int, optional
        Seed of the random amplitudes and phases.

    Returns
    -------
    numpy.ndarray, shape (nx, ny)
        Heights with zero mean and the requested rms, h.

    Raises
    ------
    ParameterError
        For zeta outside (0, 1), a non-positive rms or wavelength, a band that the
        grid cannot resolve or that holds fewer than two Fourier modes.
    """
    zeta = float(hurst)
    if not (0.0 < zeta < 1.0):
        raise ParameterError(f"Hurst exponent must lie in (0, 1), got {hurst!r}")
    rms = check_positive("rms", rms)
    lmin = check_positive("lambda_min", lambda_min)
    lmax = check_positive("lambda_max", lambda_max)
    if lmin >= lmax:
        raise ParameterError(f"lambda_min ({lmin}) must be smaller than lambda_max ({lmax})")
    if lmin < 2.0 * max(dx, dy):
        raise ParameterError(
            f"lambda_min = {lmin} h is below twice the grid spacing ({2 * max(dx, dy):.3f} h)"
        )
    if lmax > max(nx * dx, ny * dy) * (1 + 1e-9):
        raise ParameterError(
            f"lambda_max = {lmax} h exceeds the box ({nx * dx:.3f} x {ny * dy:.3f} h)"
        )
    q = _wavenumbers(nx, ny, dx, dy)
    band = (q >= 2 * np.pi / lmax * (1 - 1e-9)) & (q <= 2 * np.pi / lmin * (1 + 1e-9))
    if np.count_nonzero(band) < 2:
        raise ParameterError(
            f"no Fourier modes between lambda_min = {lmin} and lambda_max = {lmax} on this grid"
        )
    amp = np.zeros_like(q)
    amp[band] = q[band] ** (-(1.0 + zeta))
    rng = np.random.default_rng(seed)
    white = np.fft.fft2(rng.normal(size=q.shape))
    phase = white / np.maximum(np.abs(white), np.finfo(float).tiny)
    z = np.fft.ifft2(amp * phase).real
    z -= z.mean()
    return z * (rms / z.std())


def measure_hurst(height, dx, dy, lambda_min, lambda_max, method="psd"):
    """Hurst exponent of a periodic height field.

    Parameters
    ----------
    height : numpy.ndarray, shape (nx, ny)
        Heights on a regular periodic grid, h.
    dx, dy : float
        Grid spacing, h.
    lambda_min, lambda_max : float
        Wavelength band of the self-affine regime, h.
    method : {"psd", "hhc"}
        ``"psd"``: slope of the power spectrum, ``C(q) ~ q**(-2 - 2 zeta)``,
        fitted to log-power averaged in log-spaced bins of |q| inside the band.
        ``"hhc"``: slope of the height-height correlation
        ``sqrt(<(z(x + r) - z(x))**2>) ~ r**zeta`` for ``lambda_min <= r <= lambda_max / 4``.
        For band-limited surfaces this estimator is biased towards 0.5 (it
        reads about 0.31 / 0.47 / 0.61 for zeta = 0.25 / 0.5 / 0.75 with the
        default band on a 24 h box); it is reported as a cross-check.

    Returns
    -------
    float
        Measured Hurst exponent zeta (dimensionless).

    Raises
    ------
    ParameterError
        For an unknown ``method``, or fewer than three occupied bins in the band.
    """
    z = np.asarray(height, dtype=float)
    z = z - z.mean()
    nx, ny = z.shape
    spec = np.abs(np.fft.fft2(z)) ** 2
    if method == "psd":
        q = _wavenumbers(nx, ny, dx, dy).ravel()
        edges = np.geomspace(2 * np.pi / lambda_max, 2 * np.pi / lambda_min, 16)
        logq, logc = [], []
        for sel in _log_bins(q, edges):
            logq.append(np.log(q[sel]).mean())
            logc.append(np.log(spec.ravel()[sel]).mean())
        if len(logq) < 3:
            raise ParameterError("too few Fourier modes in the band to measure the Hurst exponent")
        slope = np.polyfit(logq, logc, 1)[0]
        return float(-slope / 2.0 - 1.0)
    if method == "hhc":
        corr = np.fft.ifft2(spec).real / z.size
        structure = 2.0 * (corr.flat[0] - corr)
        rx = np.fft.fftfreq(nx, 1.0 / nx) * dx
        ry = np.fft.fftfreq(ny, 1.0 / ny) * dy
        r = np.hypot(rx[:, None], ry[None, :]).ravel()
        logr, logs = [], []
        for sel in _log_bins(r, np.geomspace(lambda_min, lambda_max / 4.0, 12)):
            logr.append(np.log(r[sel]).mean())
            logs.append(0.5 * np.log(structure.ravel()[sel].mean()))
        if len(logr) < 3:
            raise ParameterError("too few separations in the band to measure the Hurst exponent")
        return float(np.polyfit(logr, logs, 1)[0])
    raise ParameterError(f"method must be 'psd' or 'hhc', got {method!r}")


def _wavenumbers(nx, ny, dx, dy):
    """|q| of the discrete Fourier modes of an (nx, ny) grid of spacing (dx, dy), 1/h."""
    qx = 2 * np.pi * np.fft.fftfreq(nx, dx)
    qy = 2 * np.pi * np.fft.fftfreq(ny, dy)
    return np.hypot(qx[:, None], qy[None, :])


def _log_bins(values, edges):
    """Boolean masks of ``values`` in each bin between consecutive ``edges``; empty bins are skipped."""
    idx = np.digitize(values, edges)
    for b in range(1, len(edges)):
        sel = idx == b
        if np.any(sel):
            yield sel
