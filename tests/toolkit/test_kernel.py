"""The quintic kernel: python/pfsph/kernel.py and the plugin's self density.

Known answers: the volume integral of W(r, h) is 1 for any h; w(0) = 66;
w, w' are continuous at the spline knots q = 1, 2, 3 and vanish at q = 3;
tail' = -w; tail(0) = integral of w over [0, 3] = 3^6/6 - 2^6 + 2.5 = 61.5.
On the LAMMPS side the density of an isolated atom is its self term
m W(0, h) = 66 m alpha(h).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from conftest import deck, load_kernel, read_dump, run_lammps

K = load_kernel()


@pytest.mark.parametrize("h", [1.0, 1.7, 0.35])
def test_normalisation(h):
    def integrand(r):
        return K.kernel(r, h) * 4.0 * math.pi * r * r

    total = sum(
        quad(integrand, a * h / 3.0, b * h / 3.0, epsabs=0.0, epsrel=1e-13)[0]
        for a, b in ((0, 1), (1, 2), (2, 3))
    )
    assert total == pytest.approx(1.0, abs=1e-8)


def test_alpha_and_w0():
    assert K.alpha(1.0) == pytest.approx(9.0 / (40.0 * math.pi), rel=1e-15)
    assert K.alpha(2.0) == pytest.approx(K.alpha(1.0) / 8.0, rel=1e-15)
    assert K.w(0.0) == 66.0
    assert K.W0_SHAPE == 66.0
    assert K.kernel(0.0, 1.0) == pytest.approx(66.0 * 9.0 / (40.0 * math.pi), rel=1e-15)


def test_piecewise_values():
    # hand-evaluated: w(0.5) = 2.5^5 - 6*1.5^5 + 15*0.5^5; w(1.5) = 1.5^5 - 6*0.5^5; w(2.5) = 0.5^5
    q = np.array([0.5, 1.5, 2.5, 3.0, 3.5])
    want = [2.5**5 - 6 * 1.5**5 + 15 * 0.5**5, 1.5**5 - 6 * 0.5**5, 0.5**5, 0.0, 0.0]
    np.testing.assert_allclose(K.w(q), want, rtol=1e-15, atol=0.0)
    np.testing.assert_array_equal(K.dw_dq(np.array([3.0, 4.0])), [0.0, 0.0])
    assert K.tail(0.0) == pytest.approx(3**6 / 6 - 2**6 + 2.5, rel=1e-15)
    assert K.tail(3.0) == 0.0 and K.tail(5.0) == 0.0


def test_vectorised_shapes():
    r = np.linspace(0.0, 1.2, 13)
    for f in (K.kernel, K.kernel_dr):
        out = f(r, 1.0)
        assert isinstance(out, np.ndarray) and out.shape == r.shape
        assert isinstance(f(0.3, 1.0), float)
    for f in (K.w, K.dw_dq, K.tail):
        assert f(r.reshape(13, 1)).shape == (13, 1)
    np.testing.assert_array_equal(K.kernel(r[r >= 1.0], 1.0), 0.0)


@pytest.mark.parametrize("h", [1.0, 1.3])
def test_derivative_matches_finite_differences(h):
    # stay off the knots (where w''' jumps, central differences are still fine
    # but keep the error estimate clean) and inside (0, h)
    r = np.linspace(0.013, 0.99, 211) * h
    eps = 1e-6 * h
    fd = (K.kernel(r + eps, h) - K.kernel(r - eps, h)) / (2.0 * eps)
    scale = np.max(np.abs(K.kernel_dr(r, h)))
    assert np.max(np.abs(fd - K.kernel_dr(r, h))) < 1e-7 * scale
    q = np.linspace(0.01, 2.99, 299)
    fd_q = (K.w(q + 1e-6) - K.w(q - 1e-6)) / 2e-6
    np.testing.assert_allclose(fd_q, K.dw_dq(q), rtol=0.0, atol=1e-6 * np.max(np.abs(fd_q)))


def test_tail_derivative_is_minus_w():
    q = np.linspace(0.005, 2.995, 300)
    d = 1e-6
    fd = (K.tail(q + d) - K.tail(q - d)) / (2.0 * d)
    np.testing.assert_allclose(fd, -K.w(q), rtol=0.0, atol=1e-6 * 66.0)
    # and the tail is the integral of w
    for q0 in (0.0, 0.4, 1.0, 1.7, 2.0, 2.6):
        integral = sum(quad(K.w, a, b, epsrel=1e-13)[0] for a, b in ((q0, max(q0, 1)), (max(q0, 1), max(q0, 2)), (max(q0, 2), 3)) if b > a)
        assert K.tail(q0) == pytest.approx(integral, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("knot", [1.0, 2.0, 3.0])
def test_continuity_at_knots(knot):
    eps = 1e-9
    for f, tol in ((K.w, 1e-6), (K.dw_dq, 1e-6), (K.tail, 1e-6)):
        left, right = f(knot - eps), f(knot + eps)
        assert abs(left - right) < tol, (f.__name__, knot, left, right)
    # the kernel and its slope vanish at the support edge
    assert abs(K.w(3.0 - 1e-9)) < 1e-12 and abs(K.dw_dq(3.0 - 1e-9)) < 1e-12


def test_knot_values():
    """Left and right limits meet the hand-computed knot values.

    w(1) = 2^5 - 6 = 26, w(2) = 1, w'(1) = -5*2^4 + 30 = -50, w'(2) = -5,
    tail(1) = 2^6/6 - 1 = 29/3, tail(2) = 1/6.
    """
    eps = 1e-10
    for q, w, dw, t in ((1.0, 26.0, -50.0, 29.0 / 3.0), (2.0, 1.0, -5.0, 1.0 / 6.0)):
        for side in (q - eps, q, q + eps):
            assert K.w(side) == pytest.approx(w, abs=1e-7)
            assert K.dw_dq(side) == pytest.approx(dw, abs=1e-7)
            assert K.tail(side) == pytest.approx(t, abs=1e-7)


@pytest.mark.parametrize("h", [1.0, 1.7])
def test_lammps_self_density(tmp_path, h):
    """Isolated atoms (further apart than h, no periodic image within h) have rho = 66 m alpha(h)."""
    mass = 1.3
    length = 4.0 * h
    run_lammps(deck("self_density.lmp"), tmp_path,
               vars={"length": length, "h": h, "mass": mass, "x1": 0.5 * h, "x2": 2.5 * h})
    dump = read_dump(tmp_path / "dump.txt")
    want = mass * 66.0 * 9.0 / (40.0 * math.pi * h**3)
    np.testing.assert_allclose(dump["f_dens[1]"], want, rtol=1e-14)
    np.testing.assert_allclose(dump["f_dens[1]"], mass * K.kernel(0.0, h), rtol=1e-14)
    np.testing.assert_allclose(dump["f_dens[2]"], want - 1.0, rtol=1e-13)
    np.testing.assert_array_equal(dump.vec("fx", "fy", "fz"), 0.0)
