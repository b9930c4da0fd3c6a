"""Dimensionless numbers (eqs. 26-33) and the paper's scaling fits."""

import numpy as np
import pytest

from pfsph.analysis import dimensionless as dl
from pfsph.params import NUMBER_DENSITY, PAPER
from pfsph.errors import FitError, ParameterError


def test_bond_number_paper_case():
    # Section 3.2: V^(2/3) = 60.44 h^2, rho = 39.2, sigma = 0.25, g = 0.0001139 -> Bo = 1.0
    v = 60.44**1.5
    assert dl.bond_number(NUMBER_DENSITY, PAPER.g_sliding, v, PAPER.sigma) == pytest.approx(1.08, abs=0.01)


def test_bond_prime_and_capillary_length():
    # Bo' = rho g (2R)^2 sin(alpha)/sigma = 4 R^2 sin(alpha) / lambda_c^2
    sigma, rho, g = PAPER.sigma, NUMBER_DENSITY, PAPER.g_critical
    lam = dl.capillary_length(sigma, rho, g)
    assert lam == pytest.approx(np.sqrt(sigma / (rho * g)))
    bo = dl.bond_number_prime(rho, g, 4.82, sigma, 30.0)
    assert bo == pytest.approx(4 * 4.82**2 * 0.5 / lam**2)


def test_capillary_length_water_paper():
    # water at 10 C: sigma = 0.0742 N/m, rho = 1000, g = 9.81 -> 2.75 mm (section 4.2)
    assert dl.capillary_length(0.0742, 1000.0, 9.81) == pytest.approx(2.75e-3, abs=0.01e-3)


def test_ca_re():
    assert dl.capillary_number(0.03, 0.01, 0.25) == pytest.approx(1.2e-3)
    re = dl.reynolds_number(NUMBER_DENSITY, 0.01, 8.0, 0.03)
    assert re == pytest.approx(NUMBER_DENSITY * 0.01 * 2.0 / 0.03)


def test_elsherbini_jacobi():
    assert dl.elsherbini_jacobi_ratio(0.0) == pytest.approx(0.97)
    assert dl.elsherbini_jacobi_ratio(2.0) == pytest.approx(0.04 - 0.31 + 0.97)
    cmp = dl.compare_elsherbini_jacobi([80.0, 60.0], [100.0, 100.0], [1.0, 2.0])
    np.testing.assert_allclose(cmp["residual"], [0.8 - 0.825, 0.6 - 0.70])
    assert 0 <= cmp["within_error"] <= 1


def test_podgorski_fit_recovers_gamma_and_delta():
    rng = np.random.default_rng(3)
    x = np.linspace(0.2, 1.5, 20)
    y = 0.004 * x - 0.001 + rng.normal(0, 1e-5, x.size)
    fit = dl.fit_podgorski(y, x)
    assert fit["gamma"] == pytest.approx(0.004, rel=0.02)
    assert fit["delta_theta"] == pytest.approx(0.001, rel=0.05)
    assert 0 < fit["gamma_err"] < 1e-4
    assert fit["bo_sin_alpha_onset"] == pytest.approx(0.25, abs=0.01)


def test_errors():
    with pytest.raises(ParameterError, match="sigma"):
        dl.bond_number(NUMBER_DENSITY, 1e-4, 10.0, 0.0)
    with pytest.raises(FitError, match="at least 3"):
        dl.fit_podgorski([1, 2], [1, 2])
    with pytest.raises(FitError, match="equal"):
        dl.fit_podgorski([1, 2, 3], [1, 1, 1])
    with pytest.raises(ParameterError, match="Bo'"):
        dl.elsherbini_jacobi_ratio(-1.0)
