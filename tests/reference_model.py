"""Independent pure-numpy reference of the pfsph model (for tests only).

It mirrors docs/model.md, not the C++ code: pairs are found by brute force
over periodic images (no neighbour lists, no ghosts, no Newton's third law
shortcuts), every pair sum is written out directly.  Only the kernel shape
comes from the one Python kernel module (``python/pfsph/kernel.py``), whose
formulas are tested on their own in test_kernel.py.

Model (h = cutoff, r_ij = x_i - x_j, e = r_ij / r)::

    rho_i = sum_j m_j W(r_ij, h)          (self term j = i included)
    P_i   = EOS(rho_i)
    F_ij  = -m_i m_j (P_i/rho_i^2 + P_j/rho_j^2) W'(r) e              pressure
            + 2 mu_ij m_i m_j (v_i - v_j) W'(r) / (rho_i rho_j r)     viscosity
            + s_ij [A W1(r) + B W2(r)] e                               cohesion
            + F0_ij (1 - r/rc_ij)^2 e   (r < rc_ij only)                 repulsion
    W_k(r) = alpha_k w(3 r / h_k),  h_k = f_k h,
    alpha_k = alpha(h_k) ("each") or alpha(h) ("shared")
    U_ij  = s_ij [A alpha_1 (h_1/3) tail(3r/h_1) + B alpha_2 (h_2/3) tail(3r/h_2)]
            + F0_ij rc_ij / 3 (1 - r/rc_ij)^3   (r < rc_ij only)
"""

from __future__ import annotations

import importlib.util
import itertools
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

_KERNEL_PY = Path(__file__).resolve().parents[1] / "python" / "pfsph" / "kernel.py"


def _load_kernel():
    name = "pfsph_kernel_src"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, _KERNEL_PY)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


K = _load_kernel()


# ---------------------------------------------------------------------------
# equations of state


@dataclass(frozen=True)
class VdwEOS:
    """P = kT rh / (1 - b rh) - a rh^2 with rh = rho / scale."""

    kT: float
    a: float
    b: float
    scale: float = 1.0

    def pressure(self, rho):
        rh = np.asarray(rho, dtype=float) / self.scale
        return self.kT * rh / (1.0 - self.b * rh) - self.a * rh * rh

    def energy(self, rho):
        """Internal energy per unit mass u(rho)."""
        rh = np.asarray(rho, dtype=float) / self.scale
        return (self.kT * np.log(rh / (1.0 - self.b * rh)) - self.a * rh) / self.scale

    def fix_args(self) -> str:
        return f"eos vdw {self.kT!r} {self.a!r} {self.b!r} scale {self.scale!r}"


@dataclass(frozen=True)
class LinearEOS:
    """P = c^2 (rho - rho0) + p0."""

    c: float
    rho0: float
    p0: float = 0.0

    def pressure(self, rho):
        rho = np.asarray(rho, dtype=float)
        return self.c**2 * (rho - self.rho0) + self.p0

    def energy(self, rho):
        rho = np.asarray(rho, dtype=float)
        return self.c**2 * np.log(rho) + (self.c**2 * self.rho0 - self.p0) / rho

    def fix_args(self) -> str:
        return f"eos linear {self.c!r} {self.rho0!r} {self.p0!r}"


# ---------------------------------------------------------------------------
# pairs


@dataclass
class Pairs:
    """Every ordered pair (i, j) with 0 < r < h (and r = 0 pairs in ``zero``).

    ``d`` is r_ij = x_i - (x_j + image shift), ``r`` its length.  Each
    unordered pair appears twice, once as (i, j) and once as (j, i).
    """

    i: np.ndarray
    j: np.ndarray
    d: np.ndarray
    r: np.ndarray
    zero_i: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    zero_j: np.ndarray = field(default_factory=lambda: np.zeros(0, int))


def find_pairs(x, h, box=None, periodic=(True, True, True)) -> Pairs:
    """Brute-force pair search over the 27 (or fewer) nearest periodic images.

    ``box`` is a (3, 2) lo/hi array; each periodic box length must be >= h
    so that one image shell suffices.  Self images (i, i, shift != 0) are
    included as ordinary pairs.
    """
    x = np.asarray(x, dtype=float)
    n = len(x)
    if box is None:
        periodic = (False, False, False)
        lengths = np.zeros(3)
    else:
        b = np.asarray(box, dtype=float)
        lengths = b[:, 1] - b[:, 0]
    ranges = [(-1, 0, 1) if p else (0,) for p in periodic]
    for d, p in enumerate(periodic):
        if p and lengths[d] < h:
            raise ValueError("periodic box length below the cutoff: one image shell is not enough")
    ii, jj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    ii, jj = ii.ravel(), jj.ravel()
    out_i, out_j, out_d = [], [], []
    zi, zj = [], []
    hsq = h * h
    for shift in itertools.product(*ranges):
        s = np.array(shift, dtype=float) * lengths
        d = x[ii] - (x[jj] + s)
        rsq = np.einsum("ij,ij->i", d, d)
        self_pair = (ii == jj) & (not any(shift))
        keep = (rsq < hsq) & ~self_pair
        zero = keep & (rsq == 0.0)
        keep &= rsq > 0.0
        out_i.append(ii[keep])
        out_j.append(jj[keep])
        out_d.append(d[keep])
        zi.append(ii[zero])
        zj.append(jj[zero])
    i = np.concatenate(out_i)
    j = np.concatenate(out_j)
    d = np.concatenate(out_d)
    return Pairs(i, j, d, np.sqrt(np.einsum("ij,ij->i", d, d)), np.concatenate(zi), np.concatenate(zj))


# ---------------------------------------------------------------------------
# the model


@dataclass
class Model:
    """pfsph parameters.

    ``s`` and ``mu`` are symmetric (ntypes+1, ntypes+1) arrays indexed by
    LAMMPS types (row/column 0 unused); ``masses`` per type likewise
    (index 0 unused).  ``rep_f0`` and ``rep_rc`` (same layout, optional) are
    the amplitude and cutoff of the short-range repulsion; a pair with
    amplitude 0 has none.  ``constant`` = (type mask function or boolean array,
    rho) fixes the density of some atoms.
    """

    h: float
    eos: object
    s: np.ndarray
    mu: np.ndarray
    masses: np.ndarray
    A: float = 2.0
    B: float = -1.0
    f1: float = 0.8
    f2: float = 1.0
    cohesion: str = "shared"
    rep_f0: np.ndarray | None = None
    rep_rc: np.ndarray | None = None

    def cohesion_kernels(self):
        """(h1, alpha1, h2, alpha2)."""
        h1, h2 = self.f1 * self.h, self.f2 * self.h
        if self.cohesion == "each":
            return h1, K.alpha(h1), h2, K.alpha(h2)
        if self.cohesion == "shared":
            a = K.alpha(self.h)
            return h1, a, h2, a
        raise ValueError(self.cohesion)

    def cohesion_force(self, r, ti, tj):
        """Scalar cohesion force along e for pairs at distance r."""
        h1, a1, h2, a2 = self.cohesion_kernels()
        s = self.s[ti, tj]
        return s * (self.A * a1 * K.w(3.0 * r / h1) + self.B * a2 * K.w(3.0 * r / h2))

    def cohesion_energy(self, r, ti, tj):
        """U(r) = integral of the cohesion force from r to h."""
        h1, a1, h2, a2 = self.cohesion_kernels()
        s = self.s[ti, tj]
        return s * (
            self.A * a1 * (h1 / 3.0) * K.tail(3.0 * r / h1)
            + self.B * a2 * (h2 / 3.0) * K.tail(3.0 * r / h2)
        )

    def _repulsion(self, r, ti, tj):
        """(F0, rc, 1 - r/rc where r < rc else 0) per pair; zeros without repulsion."""
        r = np.asarray(r, dtype=float)
        if self.rep_f0 is None:
            zero = np.zeros_like(r)
            return zero, zero, zero
        amp = np.asarray(self.rep_f0, float)[ti, tj]
        rc = np.asarray(self.rep_rc, float)[ti, tj]
        inside = (amp > 0.0) & (r < rc)
        t = np.where(inside, 1.0 - r / np.where(inside, rc, 1.0), 0.0)
        return amp, rc, t

    def repulsion_force(self, r, ti, tj):
        """Scalar short-range repulsion along e: F0 (1 - r/rc)^2 for r < rc."""
        amp, _, t = self._repulsion(r, ti, tj)
        return amp * t**2

    def repulsion_energy(self, r, ti, tj):
        """Its potential, the integral of the force from r to rc: F0 rc/3 (1 - r/rc)^3."""
        amp, rc, t = self._repulsion(r, ti, tj)
        return amp * rc * t**3 / 3.0

    def pair_energy(self, r, ti, tj):
        """The tallied pair energy: cohesion plus repulsion potential."""
        return self.cohesion_energy(r, ti, tj) + self.repulsion_energy(r, ti, tj)


@dataclass
class Result:
    """Reference per-atom and global quantities."""

    rho: np.ndarray
    P: np.ndarray
    force: np.ndarray
    accel: np.ndarray
    pair_energy: float
    eos_energy: float
    virial: np.ndarray  # xx yy zz xy xz yz: sum over unordered pairs of d_a F_b
    pairs: Pairs
    central: np.ndarray  # per ordered pair: scalar central force (pressure + cohesion + repulsion) along e


def density(model: Model, types, pairs: Pairs, constant_mask=None, constant_rho=None,
            atom_masses=None):
    """rho_i = m_i W(0) + sum over ordered pairs (i, j) of m_j W(r_ij)."""
    types = np.asarray(types, dtype=int)
    m = model.masses[types] if atom_masses is None else np.asarray(atom_masses, dtype=float)
    rho = m * K.kernel(0.0, model.h)
    rho = rho + np.bincount(pairs.i, weights=m[pairs.j] * K.kernel(pairs.r, model.h), minlength=len(types))
    if len(pairs.zero_i):
        rho += np.bincount(pairs.zero_i, weights=m[pairs.zero_j] * K.kernel(0.0, model.h), minlength=len(types))
    if constant_mask is not None:
        rho = np.where(constant_mask, constant_rho, rho)
    return rho


def evaluate(model: Model, x, v, types, box=None, periodic=(True, True, True),
             constant_mask=None, constant_rho=None, atom_masses=None) -> Result:
    """Density, pressure, forces, energies and virial of a configuration.

    ``atom_masses`` (per atom) replaces the per-type masses (LAMMPS rmass).
    """
    x = np.asarray(x, dtype=float)
    v = np.asarray(v, dtype=float)
    types = np.asarray(types, dtype=int)
    n = len(x)
    pairs = find_pairs(x, model.h, box, periodic)
    rho = density(model, types, pairs, constant_mask, constant_rho, atom_masses)
    P = model.eos.pressure(rho)
    m = model.masses[types] if atom_masses is None else np.asarray(atom_masses, dtype=float)

    i, j, r, d = pairs.i, pairs.j, pairs.r, pairs.d
    ti, tj = types[i], types[j]
    e = d / r[:, None]
    dwdr = K.kernel_dr(r, model.h)
    f_press = -m[i] * m[j] * (P[i] / rho[i] ** 2 + P[j] / rho[j] ** 2) * dwdr
    f_coh = model.cohesion_force(r, ti, tj) + model.repulsion_force(r, ti, tj)
    central = f_press + f_coh
    visc = (2.0 * model.mu[ti, tj] * m[i] * m[j] * dwdr / (rho[i] * rho[j] * r))[:, None] * (v[i] - v[j])
    fpair = central[:, None] * e + visc

    force = np.zeros((n, 3))
    for k in range(3):
        force[:, k] = np.bincount(i, weights=fpair[:, k], minlength=n)
    # each unordered pair appears twice: halve pair sums
    pair_energy = 0.5 * float(np.sum(model.pair_energy(r, ti, tj)))
    comps = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
    virial = np.array([0.5 * np.sum(d[:, a] * fpair[:, b]) for a, b in comps])
    eos_energy = float(np.sum(m * model.eos.energy(rho)))
    return Result(rho, P, force, force / m[:, None], pair_energy, eos_energy, virial, pairs, central)
