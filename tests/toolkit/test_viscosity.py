"""pfsph.analysis.viscosity: the Maxwell fit of a decaying shear wave, on waves whose answer is known."""

from __future__ import annotations

import numpy as np
import pytest

from pfsph.analysis import viscosity as visc
from pfsph.errors import FitError, LogError
from pfsph.params import NUMBER_DENSITY

K = 2 * np.pi / 8.0
RHO = NUMBER_DENSITY  # unit mass: the mass density
T = np.arange(200) * 0.7


def noisy(a, seed, scale=1e-4):
    return a + np.random.default_rng(seed).normal(0.0, scale, len(a))


@pytest.mark.parametrize("mu, G, tau", [(1.0, 0.3, 5.0), (1.7, 0.07, 30.0), (0.5, 0.5, 2.0)])
def test_a_maxwell_wave_gives_back_its_parameters(mu, G, tau):
    a = noisy(visc.maxwell_amplitude(T, 0.02, mu, G, tau, K, RHO), seed=1)
    fit = visc.fit_shear_wave(T, a, K, RHO)
    assert fit["regime"] == "maxwell" and fit["eta0"] == pytest.approx(mu + G * tau, rel=0.03)
    assert fit["mu_inst"] == pytest.approx(mu, rel=0.15) and fit["tau"] == pytest.approx(tau, rel=0.15)


def test_a_newtonian_wave_gives_its_viscosity_both_ways():
    a = noisy(0.02 * np.exp(-1.0 * K * K / RHO * T), seed=2)
    fit = visc.fit_shear_wave(T, a, K, RHO)
    assert fit["eta0"] == pytest.approx(1.0, rel=0.03) and fit["eta_exp"] == pytest.approx(1.0, rel=0.03)


def test_an_elastic_wave_oscillates_and_is_read_as_one():
    """A solid (tau much longer than the record) rings at c_t k: the fit finds G = rho c_t^2."""
    a = noisy(visc.maxwell_amplitude(T, 0.02, 0.5, 0.3, 1e4, K, RHO), seed=3)
    assert np.any(a < -0.005)  # the wave swings through zero
    fit = visc.fit_shear_wave(T, a, K, RHO)
    assert fit["G"] == pytest.approx(0.3, rel=0.05) and fit["tau"] > 10 * T[-1]
    # no zero-frequency viscosity can be read from it
    assert fit["regime"] == "elastic within the record" and np.isnan(fit["eta0"])


def test_files_that_are_not_the_decks_are_refused(tmp_path):
    bad = tmp_path / "wave.amp.txt"
    bad.write_text("# Time-averaged data\n1 2\n")
    with pytest.raises(LogError, match="expected at least 5 rows"):
        visc.read_amplitude(bad)
    with pytest.raises(LogError, match="no 'SHEAR WAVE' line"):
        visc.read_setup("Loop time of 1 on 1 procs\n")
    with pytest.raises(FitError, match="not positive"):
        visc.fit_exponential(T, -np.ones_like(T), K, RHO)
