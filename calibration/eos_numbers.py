"""EOS numbers quoted in docs/calibration.md section 1 (no simulation).

    .venv/bin/python calibration/eos_numbers.py
"""

import argparse

from scipy.optimize import brentq

from pfsph.params import CALIBRATED

argparse.ArgumentParser(description=__doc__.split("\n\n")[0]).parse_args()

EOS = CALIBRATED.eos
S, RHO0 = EOS.scale, CALIBRATED.number_density
p_vdw = EOS.pressure

c2 = float(EOS.sound_speed_sq(RHO0))
print(f"vdW (S = {S}): c^2 = dP/drho({RHO0:g}) = {c2:.4f}, c = {c2 ** 0.5:.4f}, "
      f"compressibility 1/(rho c^2) = {1 / (RHO0 * c2):.4f}")
for label, dp in (("Laplace 2 sigma/R, sigma = 0.35, R = 2 h", 0.35), ("Laplace, sigma = 0.35, R = 4 h", 0.175)):
    print(f"{label}: dP = {dp:.3f} -> drho/rho = {dp / c2 / RHO0 * 100:.2f} %")
for sigma in (0.25, 0.35):
    V = 4.0 / 3.0 * 3.14159265 * 8.0
    g = sigma / (RHO0 * V ** (2.0 / 3.0))
    h = 3.0
    print(f"Bo = 1, R = 2 h drop, sigma = {sigma}: g = {g:.3g}; hydrostatic rho g H over H = {h} h: "
          f"{RHO0 * g * h:.4f} -> drho/rho = {RHO0 * g * h / c2 / RHO0 * 100:.2f} %")
for p in (1.29, 1.45, 1.69, -1.82):
    print(f"P_EOS = {p:+.2f} <-> rho = {brentq(lambda r: p_vdw(r) - p, 31.8, 50.9):.2f}")
print(f"linear EOS with the same c at rho0 = {RHO0:g}: P = c^2 (rho - {RHO0:g}); c^2 =", f"{c2:.4f}",
      f"(no liquid-gas loop: P < 0 for all rho < {RHO0:g}, minimum -c^2 {RHO0:g} =", f"{-c2 * RHO0:.1f})")
