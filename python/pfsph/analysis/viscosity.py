"""The shear viscosity of the fluid from a decaying transverse shear wave (``inputs/shear_wave.lmp``).

The deck imposes v_x = A sin(k z) on a periodic bulk and records the mode's amplitude a(t).  A Newtonian
liquid of viscosity eta and mass density rho gives a(t) = A exp(-eta k^2 t / rho).  A fluid with an elastic
part gives more: the pfsph fluid at rest is a solid (docs/model.md §11), and with thermal noise a liquid whose
structure still carries stress for a while.  :func:`fit_shear_wave` therefore fits a Maxwell fluid,

    rho du/dt = -mu k^2 u + k S,        dS/dt = -S / tau - G k u,        u(0) = a(0), S(0) = 0,

a viscous part ``mu`` (the instantaneous, Morris viscosity) in parallel with an elastic element of modulus
``G`` that relaxes in ``tau``.  Its zero-frequency (hydrodynamic) viscosity is eta0 = mu + G tau; a solid has
tau -> infinity (the wave oscillates at c_t k, c_t = sqrt(G/rho)); a fit whose tau exceeds the record is reported
as ``regime`` "elastic within the record", with eta0 NaN.  :func:`fit_exponential` is the
Newtonian reading of the early decay, for comparison.  Lengths in h, times in model units.

    python -m pfsph.analysis.viscosity wave.amp.txt --log log.lammps [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np
from scipy.linalg import expm
from scipy.optimize import least_squares

from pfsph.errors import FitError, LogError, report_errors

_WAVE = re.compile(r"^SHEAR WAVE natoms (\d+) lz (\S+) rho (\S+) mu (\S+) T (\S+) A (\S+)", re.M)


def read_amplitude(path) -> tuple[np.ndarray, np.ndarray]:
    """Times (from the wave's start) and amplitudes of a ``fix ave/time`` file of the deck."""
    path = Path(path)
    try:
        data = np.loadtxt(path, comments="#", ndmin=2)
    except (OSError, ValueError) as exc:
        raise LogError(f"{path}: not an amplitude file of inputs/shear_wave.lmp ({exc})") from None
    if data.shape[1] != 3 or len(data) < 5:
        raise LogError(f"{path}: expected at least 5 rows of 'step time amplitude', got shape "
                                 f"{data.shape}")
    return data[:, 1] - data[0, 1], data[:, 2]


def read_setup(log_text: str) -> dict:
    """The deck's ``SHEAR WAVE`` line: natoms, lz, rho, mu, T, A."""
    found = _WAVE.search(log_text)
    if found is None:
        raise LogError("the log has no 'SHEAR WAVE' line of inputs/shear_wave.lmp (did the run end?)")
    natoms, lz, rho, mu, T, A = found.groups()
    return {"natoms": int(natoms), "lz": float(lz), "rho": float(rho), "mu": float(mu), "T": float(T),
            "A": float(A)}


def maxwell_amplitude(t, u0, mu, G, tau, k, rho) -> np.ndarray:
    """u(t) of the Maxwell fluid above, S(0) = 0."""
    M = np.array([[-mu * k * k / rho, k / rho], [-G * k, -1.0 / tau]])
    step = t[1] - t[0] if len(t) > 1 else 0.0
    if len(t) > 2 and np.allclose(np.diff(t), step, rtol=1e-6, atol=0.0):
        # evenly spaced: one matrix exponential, applied repeatedly
        E = expm(M * step)
        out = np.empty(len(t))
        x = expm(M * t[0]) @ np.array([u0, 0.0])
        for i in range(len(t)):
            out[i] = x[0]
            x = E @ x
        return out
    return np.array([(expm(M * ti) @ np.array([u0, 0.0]))[0] for ti in t])


def fit_exponential(t, a, k, rho, down_to=1.0 / np.e) -> dict:
    """Newtonian reading: eta from a straight-line fit of ln a over the decay to ``down_to`` of a(0)."""
    if not a[0] > 0:
        raise FitError(f"the wave's amplitude at its start is {a[0]}, not positive")
    below = np.nonzero(a < down_to * a[0])[0]
    end = below[0] if len(below) else len(a)
    if end < 3:
        raise FitError(f"the amplitude fell below {down_to:.3g} of its start within {end} samples")
    slope, _ = np.polyfit(t[:end], np.log(a[:end]), 1)
    return {"eta_exp": float(-slope * rho / (k * k)), "t_fit": float(t[end - 1])}


def fit_shear_wave(t, a, k, rho) -> dict:
    """Maxwell fit of a(t): mu (``mu_inst``), G, tau and eta0 = mu + G tau, each with its standard error from the fit's
    covariance (the residuals' autocorrelation is not taken into account: repeat the run with other seeds
    for an error of the method), and the Newtonian ``eta_exp`` of :func:`fit_exponential`."""
    t = np.asarray(t, dtype=float)
    a = np.asarray(a, dtype=float)
    exp = fit_exponential(t, a, k, rho)
    eta_guess = max(exp["eta_exp"], 1e-6)
    # parameters in logs: mu, G, tau > 0
    start = np.log([eta_guess / 2, rho * (eta_guess / rho * k) ** 2 + 1e-6, 1.0 / (eta_guess / rho * k * k)])

    def residual(p):
        mu, G, tau = np.exp(p)
        return maxwell_amplitude(t, a[0], mu, G, tau, k, rho) - a

    fit = least_squares(residual, start, method="lm", max_nfev=4000)
    if not fit.success:
        raise FitError(f"the Maxwell fit did not converge: {fit.message}")
    mu, G, tau = np.exp(fit.x)
    dof = max(len(a) - 3, 1)
    s2 = float(fit.fun @ fit.fun) / dof
    try:
        cov_log = np.linalg.inv(fit.jac.T @ fit.jac) * s2
    except np.linalg.LinAlgError:
        cov_log = np.full((3, 3), np.nan)
    values = np.array([mu, G, tau])
    cov = cov_log * np.outer(values, values)  # d(exp p) = exp(p) dp
    grad = np.array([1.0, tau, G])  # eta0 = mu + G tau
    # a relaxation time beyond the record is an elastic solid within it: its zero-frequency viscosity is not
    # measured (mu + G tau would extrapolate a fit of noise to infinite times)
    relaxed = tau < t[-1]
    eta0 = mu + G * tau if relaxed else float("nan")
    return {"mu_inst": float(mu), "mu_inst_err": float(np.sqrt(cov[0, 0])), "G": float(G),
            "G_err": float(np.sqrt(cov[1, 1])), "tau": float(tau), "tau_err": float(np.sqrt(cov[2, 2])),
            "eta0": float(eta0), "eta0_err": float(np.sqrt(grad @ cov @ grad)) if relaxed else float("nan"),
            "regime": "maxwell" if relaxed else "elastic within the record", "rms_residual": float(np.sqrt(s2)),
            "amplitude0": float(a[0]), **exp}


def analyse(amp_path, log_path) -> dict:
    """The fit of one run of the deck, with its setup and eta0/mu."""
    setup = read_setup(Path(log_path).read_text(errors="replace"))
    t, a = read_amplitude(amp_path)
    result = fit_shear_wave(t, a, 2 * np.pi / setup["lz"], setup["rho"])
    return {**setup, **result, "eta0_over_mu": result["eta0"] / setup["mu"],
            "eta_exp_over_mu": result["eta_exp"] / setup["mu"]}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pfsph.analysis.viscosity", description=__doc__.splitlines()[0])
    parser.add_argument("amplitude", type=Path, help="PREFIX.amp.txt of inputs/shear_wave.lmp")
    parser.add_argument("--log", type=Path, required=True, help="the run's log (its SHEAR WAVE line)")
    parser.add_argument("--json", type=Path, help="write the result here")
    args = parser.parse_args(argv)
    result = analyse(args.amplitude, args.log)
    print(", ".join(f"{k}={v:.5g}" if isinstance(v, float) else f"{k}={v}" for k, v in result.items()))
    if args.json:
        args.json.write_text(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(report_errors(main))
