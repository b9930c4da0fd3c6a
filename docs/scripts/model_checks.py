#!/usr/bin/env python
"""Numerical checks quoted in docs/model.md.

Run from the repository root:
    .venv/bin/python docs/scripts/model_checks.py

Kernel, EOS and parameters come from the package (``pfsph.kernel``, ``pfsph.eos``,
``pfsph.params``: one implementation of each); numpy/scipy do the integrals and
matplotlib (Agg) draws results/model/cohesion_force.png.
Model units: m = 1, h = 1 unless stated (the paper's choice).
"""
import os

import numpy as np
from scipy import integrate, optimize

from pfsph.eos import Linear, VanDerWaals
from pfsph.kernel import alpha, kernel, w
from pfsph.params import PAPER

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def quad(f, a, b, **kw):
    return integrate.quad(f, a, b, limit=200, epsabs=1e-13, epsrel=1e-12, **kw)[0]


def section(title):
    print()
    print("=" * 72)
    print(title)
    print("=" * 72)


# parameters of the paper (pfsph.params.PAPER)
KT, A_VDW, B_VDW = PAPER.eos_kT, PAPER.eos_a, PAPER.eos_b
RHO0 = PAPER.number_density  # paper's average density, m = h = 1 -> number density 39.2 / h^3
N0 = RHO0            # number density (m = 1)
S_FF = PAPER.s_ff    # fluid-fluid interaction strength
A_COH, B_COH, F1, F2 = PAPER.cohesion_A, PAPER.cohesion_B, PAPER.cohesion_h1, PAPER.cohesion_h2
SIGMA_PAPER = PAPER.sigma
H = 1.0

# --------------------------------------------------------------------------
section("1. Kernel normalisation (eq. 3, eq. 5)")
print("kernel source: python/pfsph/kernel.py")

I_w = quad(lambda r: float(w(3.0 * r / H)) * 4.0 * np.pi * r * r, 0.0, H, points=[1 / 3, 2 / 3])
alpha_exact = 1.0 / I_w
alpha_paper = PAPER.kernel_constant
alpha_pkg = float(alpha(H))
print(f"int_0^h w(3r/h) 4 pi r^2 dr          = {I_w:.10f}  (h = 1)")
print(f"alpha that normalises W  = 1/that    = {alpha_exact:.10f}")
print(f"9/(40 pi)                            = {9 / (40 * np.pi):.10f}")
print(f"package alpha(1)                     = {alpha_pkg:.10f}")
print(f"paper   81/(359 pi)                  = {alpha_paper:.10f}")
print(f"int W dV with paper alpha            = {alpha_paper * I_w:.6f}  "
      f"(error {100 * (alpha_paper * I_w - 1):+.3f} %)")
print(f"ratio paper/exact = 3240/3231        = {alpha_paper / alpha_exact:.6f}")
print(f"w(0) = {float(w(0.0)):.1f}, W(0,h=1) = {float(kernel(0.0, H)):.6f}")
# continuity at the branch points (the printed ranges have a typo in branch 3)
for qb in (1.0, 2.0, 3.0):
    print(f"w({qb:.0f}-) = {float(w(qb - 1e-9)):.3e}, w({qb:.0f}+) = {float(w(qb + 1e-9)):.3e}")
# second moment (for reference)
m2 = quad(lambda r: float(kernel(r, H)) * 4 * np.pi * r ** 4, 0, H, points=[1 / 3, 2 / 3])
print(f"second moment int r^2 W dV           = {m2:.6f} h^2")

# --------------------------------------------------------------------------
section("2. van der Waals EOS (eq. 17): P = kT r/(1 - b r) - a r^2, r = rho/S")


def p_vdw(rho, S=1.0):
    return VanDerWaals(KT, A_VDW, B_VDW, S).pressure(rho)


def dp_vdw(rho, S=1.0):
    return VanDerWaals(KT, A_VDW, B_VDW, S).sound_speed_sq(rho)


def u_vdw(rho, S=1.0):
    return VanDerWaals(KT, A_VDW, B_VDW, S).internal_energy(rho)


print(f"kT = {KT}, a = {A_VDW}, b = {B_VDW:.6f}; singular at rho_hat = 1/b = {1 / B_VDW:.4f}")
print(f"paper's rho = {RHO0}: b*rho = {B_VDW * RHO0:.4f}  (>1: beyond the singularity)")
print(f"   P(39.2, S=1) = {float(p_vdw(RHO0)):.4f}   (negative, meaningless branch)")
# zero-pressure roots: a b x^2 - a x + kT = 0
disc = A_VDW ** 2 - 4 * A_VDW * B_VDW * KT
roots = np.sort([(A_VDW - np.sqrt(disc)) / (2 * A_VDW * B_VDW), (A_VDW + np.sqrt(disc)) / (2 * A_VDW * B_VDW)])
for x in roots:
    print(f"P = 0 root rho_hat = {x:.6f}: dP/drho_hat = {float(dp_vdw(x)):+.5f} "
          f"({'stable: liquid branch' if dp_vdw(x) > 0 else 'unstable: inside spinodal'})")
x_liq = roots[1]
# spinodal: kT/(1-bx)^2 = 2 a x
sp = [optimize.brentq(lambda x: float(dp_vdw(x)), lo, hi) for lo, hi in ((1e-6, 1.0), (1.0, 3.0 - 1e-9))]
print(f"spinodal rho_hat = {sp[0]:.6f} (local max of P = {float(p_vdw(sp[0])):+.5f}), "
      f"{sp[1]:.6f} (local min of P = {float(p_vdw(sp[1])):+.5f})")
rho_c, kT_c = 1.0 / (3.0 * B_VDW), 8.0 * A_VDW / (27.0 * B_VDW)
P_c = A_VDW / (27.0 * B_VDW ** 2)
print(f"critical point: rho_hat_c = 1/(3b) = {rho_c:.4f}, kT_c = 8a/(27b) = {kT_c:.4f}, "
      f"P_c = a/(27 b^2) = {P_c:.4f};  kT/kT_c = {KT / kT_c:.4f} (subcritical)")
S = RHO0 / x_liq
c0 = np.sqrt(float(dp_vdw(RHO0, S)))
print(f"scale S = 39.2 / {x_liq:.6f} = {S:.6f}")
print(f"with this S: P(39.2) = {float(p_vdw(RHO0, S)):.2e}, c^2 = dP/drho = {c0 ** 2:.6f}, c = {c0:.6f}")
print(f"acoustic time h/(3c) = {H / (3 * c0):.6f};  0.25 h/(3c) = {0.25 * H / (3 * c0):.6f}")
print(f"in rho (scaled): liquid branch is mechanically stable for {sp[1] * S:.3f} < rho < {3 * S:.3f}; "
      f"P < 0 for {roots[0] * S:.3f} < rho < {roots[1] * S:.3f}")
# internal energy check du/drho = P/rho^2
rg = np.linspace(0.5 * RHO0, 1.3 * RHO0, 9)
eps = 1e-5
num = (u_vdw(rg + eps, S) - u_vdw(rg - eps, S)) / (2 * eps)
err_v = np.max(np.abs(num - p_vdw(rg, S) / rg ** 2) / np.max(np.abs(p_vdw(rg, S) / rg ** 2)))
print(f"vdW   u(rho): max rel |du/drho - P/rho^2| on [19.6, 51] = {err_v:.2e}")


def p_lin(rho, c, rho0, p0=0.0):
    return Linear(c, rho0, p0).pressure(rho)


def u_lin(rho, c, rho0, p0=0.0):
    return Linear(c, rho0, p0).internal_energy(rho)


cl, p0l = 1.3, 0.7
num = (u_lin(rg + eps, cl, RHO0, p0l) - u_lin(rg - eps, cl, RHO0, p0l)) / (2 * eps)
ref = p_lin(rg, cl, RHO0, p0l) / rg ** 2
err_l = np.max(np.abs(num - ref)) / np.max(np.abs(ref))
print(f"linear u(rho) (c={cl}, p0={p0l}): max rel |du/drho - P/rho^2| = {err_l:.2e}")

# --------------------------------------------------------------------------
section("3. Cohesion force (eq. 15), s = 0.05, A = 2, B = -1, h1 = 0.8h, h2 = h")


def amplitudes(mode, h=H):
    h1, h2 = F1 * h, F2 * h
    if mode == "each":
        return alpha(h1), alpha(h2), h1, h2
    return alpha(h), alpha(h), h1, h2


def force(r, mode, s=S_FF, h=H):
    """Scalar F(r) along r_hat_ij; positive = repulsive."""
    a1, a2, h1, h2 = amplitudes(mode, h)
    r = np.asarray(r, float)
    f = s * (A_COH * a1 * w(3 * r / h1) + B_COH * a2 * w(3 * r / h2))
    return np.where(r <= h, f, 0.0)


def potential(r, mode, s=S_FF, h=H):
    """U(r) = int_r^h F dr', so F = -dU/dr."""
    return quad(lambda x: float(force(x, mode, s, h)), r, h, points=[F1 * h / 3, F1 * h * 2 / 3, F1 * h, 1 / 3, 2 / 3])


PTS = [F1 / 3, 2 * F1 / 3, F1, 1 / 3, 2 / 3]
results = {}
for mode in ("each", "shared"):
    a1, a2, _, _ = amplitudes(mode)
    f0 = float(force(0.0, mode))
    r0 = optimize.brentq(lambda r: float(force(r, mode)), 1e-6, F1 - 1e-9)
    rmin = optimize.minimize_scalar(lambda r: float(force(r, mode)), bounds=(r0, 1.0), method="bounded").x
    fmin = float(force(rmin, mode))
    M3 = quad(lambda r: float(force(r, mode)) * r ** 3, 0, H, points=PTS)
    M4 = quad(lambda r: float(force(r, mode)) * r ** 4, 0, H, points=PTS)
    sigma = -np.pi * N0 ** 2 / 8.0 * M4                  # Kirkwood-Buff, U' = -F
    sigma_u = -np.pi * N0 ** 2 / 2.0 * quad(lambda r: potential(r, mode) * r ** 3, 0, H, points=PTS)
    pcoh = 2.0 * np.pi / 3.0 * N0 ** 2 * M3             # virial, F > 0 repulsive
    U0 = potential(0.0, mode)
    results[mode] = dict(sigma=sigma, pcoh=pcoh, r0=r0, f0=f0)
    print(f"-- cohesion {mode}: alpha_1 = {float(a1):.6f}, alpha_2 = {float(a2):.6f} "
          f"(A alpha_1 / |B alpha_2| = {A_COH * float(a1) / abs(B_COH * float(a2)):.4f})")
    print(f"   F(0) = {f0:+.6f} (repulsive), zero crossing r0 = {r0:.6f} h, "
          f"most attractive F = {fmin:+.6f} at r = {rmin:.4f} h")
    print(f"   U(0) = {U0:+.6f}, int_0^h r^3 F dr = {M3:+.4e}, int_0^h r^4 F dr = {M4:+.4e}")
    print(f"   sigma_MF = -(pi n^2/8) int r^4 F dr = {sigma:+.6f}  "
          f"[energy route -(pi n^2/2) int r^3 U dr = {sigma_u:+.6f}]  sigma_MF/0.25 = {sigma / SIGMA_PAPER:+.4f}")
    print(f"   P_coh = (2 pi/3) n^2 int r^3 F dr  = {pcoh:+.6f}  (n = {N0})")

# analytic moment ratios: int_0^hk r^p alpha_k w(3r/hk) dr = alpha_k (hk/3)^(p+1) J_p
print("moment factors A f1^k + B f2^k (sign of the integral, per unit alpha(h)):")
print(f"   each   (alpha_k ~ h_k^-3): r^4 -> A f1^2 + B = {A_COH * F1 ** 2 + B_COH:+.4f}, "
      f"r^3 -> A f1 + B = {A_COH * F1 + B_COH:+.4f}, r^0 (F(0)) -> A/f1^3 + B = {A_COH / F1 ** 3 + B_COH:+.4f}")
print(f"   shared (alpha_k = alpha(h)): r^4 -> A f1^5 + B = {A_COH * F1 ** 5 + B_COH:+.4f}, "
      f"r^3 -> A f1^4 + B = {A_COH * F1 ** 4 + B_COH:+.4f}, r^0 -> A + B = {A_COH + B_COH:+.4f}")

# s needed for sigma = 0.25 in the shared mode (sigma is linear in s)
s_req = S_FF * SIGMA_PAPER / results["shared"]["sigma"]
print(f"shared: s giving sigma_MF = 0.25 at n = 39.2: s = {s_req:.5f}")

# shift of the bulk zero-pressure density by the cohesion virial (P_coh ~ n^2)
print("bulk zero of P_EOS(rho; S) + P_coh(rho), P_coh scaled with (rho/39.2)^2:")
for mode in ("each", "shared"):
    pc = results[mode]["pcoh"]
    g = lambda rho: float(p_vdw(rho, S)) + pc * (rho / RHO0) ** 2
    rho_star = optimize.brentq(g, sp[1] * S + 1e-6, 3.0 * S - 1e-6)
    print(f"   {mode:6s}: P_coh(39.2) = {pc:+.5f} -> rho* = {rho_star:.4f} "
          f"({100 * (rho_star / RHO0 - 1):+.2f} % vs 39.2)")

# --------------------------------------------------------------------------
section("4. Walls: summed density at a flat half-space surface (continuum, n = 39.2)")


def slab_fraction(z, thick=np.inf):
    """int of W over the slab -thick < z' < 0, seen from height z above its top face."""
    def integrand(r):
        # fraction of the sphere shell of radius r inside the slab: solid-angle weight
        lo, hi = -thick - z, -z                     # z' - z range (relative coordinates)
        c_lo, c_hi = np.clip(lo / r, -1, 1), np.clip(hi / r, -1, 1)
        return float(kernel(r, H)) * 2 * np.pi * r * r * (c_hi - c_lo)
    return quad(integrand, 1e-12, H, points=[1 / 3, 2 / 3])


for z, thick in ((0.0, np.inf), (0.0, 1.0), (0.0, 0.5), (-0.25, np.inf), (-0.5, np.inf), (-1.0, np.inf),
                 (0.25, np.inf), (0.5, np.inf)):
    fr = slab_fraction(z, thick)
    rho = RHO0 * fr
    tag = "inf" if np.isinf(thick) else f"{thick:.2f}h"
    print(f"   z = {z:+.2f}h (z<0: inside the wall), wall thickness {tag:>5s}: rho_sum/rho_bulk = {fr:.5f}, "
          f"rho = {rho:7.4f}, P_vdW(S) = {float(p_vdw(rho, S)):+.5f}")
rho_half = 0.5 * RHO0
print(f"surface wall atom (half space): rho = {rho_half:.2f}, P_vdW(S={S:.4f}) = {float(p_vdw(rho_half, S)):+.5f}, "
      f"most negative liquid-branch P = {float(p_vdw(sp[1] * S, S)):+.5f} at rho = {sp[1] * S:.3f}")
print(f"constant wall density 39.2: P_vdW(S) = {float(p_vdw(RHO0, S)):+.2e}")

# --------------------------------------------------------------------------
section("5. Time step (eqs. 20-22 + acoustic limit), rho = 39.2, h = 1")
for mu in (0.01, 0.03, 0.1, 1.0):
    print(f"   mu = {mu:5.2f}: viscous limit rho h^2/(9 mu) = {RHO0 * H * H / (9 * mu):9.4f}")
print(f"   acoustic 0.25 (h/3)/c at v = 0 : {0.25 * H / 3 / c0:.5f} (c = {c0:.5f})")
print(f"   velocity 0.25 h/(3|v|) equals the acoustic limit at |v| = c")

# --------------------------------------------------------------------------
section("6. Eq. 25 prefactor")
Vr = 4.0 / 3.0 * np.pi
print(f"1/(2 d V_r) with d = 3, V_r = 4 pi r_v^3/3: = {1 / (2 * 3 * Vr):.6f} / r_v^3 = 1/(8 pi r_v^3) "
      f"(1/(8 pi) = {1 / (8 * np.pi):.6f});  printed 1/(8 r_v^3) = 0.125 / r_v^3 -> factor pi = {np.pi:.6f}")

# --------------------------------------------------------------------------
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r = np.linspace(0.0, 1.05, 1051)
    fig, axes = plt.subplots(1, 2, figsize=(9.5, 3.8))
    for ax, ylim in zip(axes, (None, (-0.016, 0.006))):
        for mode, ls in (("each", "-"), ("shared", "--")):
            r0 = results[mode]["r0"]
            ax.plot(r, force(r, mode), ls, label=f"cohesion {mode} ($r_0$ = {r0:.3f}h)")
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xlabel(r"$r/h$")
        if ylim:
            ax.set_ylim(*ylim)
            ax.set_title("zoom on the attractive part")
        else:
            ax.set_title("Eq. 15: A=2, B=-1, $h_1$=0.8h, $h_2$=h, s=0.05")
            ax.set_ylabel(r"$F(r)$  ($>0$ repulsive; $h$ = 1)")
        ax.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(ROOT, "results", "model", "cohesion_force.png")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    fig.savefig(out, dpi=120)
    print(f"\nwrote {os.path.relpath(out, ROOT)}")
except ImportError:
    print("\nmatplotlib not available: figure skipped")
