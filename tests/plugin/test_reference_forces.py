"""LAMMPS pfsph forces, densities, pressures and energies vs reference_model.py.

A seeded random configuration of two atom types ("fluid" type 1, mass 1;
"wall" type 2, mass 1.5, with its own s/mu for 1-2 and 2-2 pairs) with
random velocities fills a periodic box of 3.3 h per side, so that ghost
atoms and periodic self images matter.  After ``run 0`` the per-atom
acceleration f/m, density rho and pressure P from a full-precision dump are
compared with the brute-force numpy reference.  The error norm: for each
quantity, max_i |lammps_i - ref_i| / max_i |ref_i| (the max |component| over
all atoms for f/m) must be below 1e-10.  Thermo ``pe`` (with ``fix_modify
energy no``: the cohesion energy only) and the fix scalar ``f_dens``
(sum m u(rho)) are compared with the reference sums to 1e-10 relative, and
with ``fix_modify energy yes`` pe must be their sum.

The short-range repulsion (``pair_coeff I J s mu repulsion F0 rc``) is
checked the same way, on for two of the three type pairs (so that the loop
with the term also evaluates a pair without it), and an explicit F0 = 0
must give the forces of a deck without the keyword bit for bit.

The deck is tests/decks/reference_forces.lmp; the model's parameters reach it as -var (two_types.lmp).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import reference_model as ref
from conftest import deck, read_dump, run_lammps, write_data

from pfsph import params

RTOL = 1e-10
MASSES = np.array([0.0, 1.0, 1.5])
# symmetric per-type-pair s and mu, all three pairs different
S = np.array([[0, 0, 0], [0, 0.05, 0.08], [0, 0.08, 0.03]], dtype=float)
MU = np.array([[0, 0, 0], [0, 0.10, 0.25], [0, 0.25, 0.05]], dtype=float)
# short-range repulsion: amplitude F0 and cutoff rc (a distance) per type pair;
# 1-1 and 1-2 on with different values, 2-2 off
REP_F0 = np.array([[0, 0, 0], [0, 0.8, 3.0], [0, 3.0, 0.0]], dtype=float)
REP_RC = np.array([[0, 0, 0], [0, 0.25, 0.3], [0, 0.3, 0.0]], dtype=float)

# the paper's vdW EOS at another scale (40: the densities of this random configuration stay far below scale/b)
VDW = ref.VdwEOS(kT=params.PAPER.eos_kT, a=params.PAPER.eos_a, b=params.PAPER.eos_b, scale=40.0)
LINEAR = ref.LinearEOS(c=2.0, rho0=10.0, p0=0.7)


def make_config(seed, h, natoms=400, wall_fraction=0.25, box_over_h=3.3):
    """Random positions/velocities/types in a periodic cube of side box_over_h*h."""
    rng = np.random.default_rng(seed)
    length = box_over_h * h
    x = rng.uniform(0.0, length, size=(natoms, 3))
    v = rng.normal(0.0, 0.3, size=(natoms, 3))
    types = np.where(rng.uniform(size=natoms) < wall_fraction, 2, 1)
    box = np.array([[0.0, length]] * 3)
    return x, v, types, box


def model_vars(model: ref.Model, keywords=False, zero_repulsion=False) -> dict:
    """The -var of tests/decks/two_types.lmp for ``model``: pair style, pair_coeff of the three type pairs
    (the repulsion where the model has one; with ``zero_repulsion`` an explicit F0 = 0 on the others), EOS."""
    out = {"h": model.h, "cohesion": model.cohesion, "eos": model.eos.fix_args(),
           "keywords": "yes" if keywords else "no", "A": model.A, "B": model.B, "h1": model.f1, "h2": model.f2,
           "zero": "yes" if zero_repulsion else "no"}
    for a, b in ((1, 1), (1, 2), (2, 2)):
        f0 = float(model.rep_f0[a, b]) if model.rep_f0 is not None else 0.0
        rc = float(model.rep_rc[a, b]) if f0 > 0.0 else 0.3
        out.update({f"s{a}{b}": float(model.s[a, b]), f"mu{a}{b}": float(model.mu[a, b]), f"f{a}{b}": f0,
                    f"rc{a}{b}": rc})
    return out


def run_reference(folder, model, keywords=False, constant_rho=None, newton="on", rmass=False, zero_repulsion=False,
                  nprocs=1):
    """tests/decks/reference_forces.lmp on folder/config.data."""
    variables = {**model_vars(model, keywords, zero_repulsion), "newton": newton, "rmass": "yes" if rmass else "no",
                 "rhoc": constant_rho if constant_rho is not None else 0}
    return run_lammps(deck("reference_forces.lmp"), folder, nprocs=nprocs, vars=variables)


def max_rel_error(got, want):
    got, want = np.asarray(got, float), np.asarray(want, float)
    norm = np.max(np.abs(want))
    assert norm > 0.0, "reference quantity is identically zero: test would be vacuous"
    return float(np.max(np.abs(got - want)) / norm)


def rmass_of(ids):
    """Per-atom masses set by the rmass deck lines."""
    return 1.0 + 0.5 * np.sin(np.asarray(ids, dtype=float)) ** 2


def check_case(tmp_path, model, seed, keywords=False, constant_rho=None, nprocs=1, newton="on",
               rmass=False, natoms=400, box_over_h=3.3, coincide=None):
    x, v, types, box = make_config(seed, model.h, natoms=natoms, box_over_h=box_over_h)
    if coincide is not None:
        x[coincide[1]] = x[coincide[0]]
    write_data(tmp_path / "config.data", x, types, MASSES[1:], box, velocities=v)
    run = run_reference(tmp_path, model, keywords, constant_rho, newton, rmass, nprocs=nprocs)
    dump = read_dump(tmp_path / "dump.txt")
    assert dump.natoms == len(x)
    np.testing.assert_array_equal(dump["type"], types)
    np.testing.assert_array_equal(dump.vec("x", "y", "z"), x)

    mask = types == 2 if constant_rho is not None else None
    m = rmass_of(np.arange(1, len(x) + 1)) if rmass else MASSES[types]
    np.testing.assert_allclose(dump["mass"], m, rtol=1e-15)
    want = ref.evaluate(model, x, v, types, box, constant_mask=mask, constant_rho=constant_rho,
                        atom_masses=m if rmass else None)
    assert want.pairs.i.size > 20 * len(x), "too few pairs for a meaningful comparison"
    # the configuration must really use periodic images (pairs across the boundary)
    crossing = np.any(np.abs(x[want.pairs.i] - x[want.pairs.j] - want.pairs.d) > 1e-12, axis=1)
    assert crossing.sum() > len(x) // 4

    errors = {
        "rho": max_rel_error(dump["f_dens[1]"], want.rho),
        "P": max_rel_error(dump["f_dens[2]"], want.P),
        "f/m": max_rel_error(dump.vec("fx", "fy", "fz") / m[:, None], want.accel),
    }
    assert max(errors.values()) < RTOL, errors

    plain, with_eos = run.thermo(0), run.thermo(1)
    pe, eos_energy = plain["PotEng"][0], plain["f_dens"][0]
    assert pe == pytest.approx(want.pair_energy, rel=RTOL, abs=0.0)
    assert eos_energy == pytest.approx(want.eos_energy, rel=RTOL, abs=0.0)
    assert with_eos["PotEng"][0] == pytest.approx(want.pair_energy + want.eos_energy, rel=RTOL)
    return want


def model_for(eos, cohesion="shared", h=1.0, repulsion=False, **kw):
    if repulsion:
        kw.update(rep_f0=REP_F0, rep_rc=REP_RC)
    return ref.Model(h=h, eos=eos, s=S, mu=MU, masses=MASSES, cohesion=cohesion, **kw)


@pytest.mark.parametrize("cohesion", ["each", "shared"])
def test_vdw(tmp_path, cohesion):
    want = check_case(tmp_path, model_for(VDW, cohesion), seed=11)
    # nothing near the van der Waals singularity b rho / S = 1
    assert np.max(VDW.b * want.rho / VDW.scale) < 0.6


def test_linear_eos_with_p0(tmp_path):
    check_case(tmp_path, model_for(LINEAR, "shared"), seed=12)


def test_nondefault_cohesion_and_cutoff(tmp_path):
    model = model_for(VDW, "each", h=1.3, A=3.0, B=-1.5, f1=0.6, f2=0.9)
    check_case(tmp_path, model, seed=13, keywords=True)


def test_constant_wall_density(tmp_path):
    want = check_case(tmp_path, model_for(VDW, "shared"), seed=14, constant_rho=11.5)
    assert np.count_nonzero(want.rho == 11.5) > 50


def test_two_ranks_newton_off(tmp_path):
    check_case(tmp_path, model_for(LINEAR, "each", h=1.3), seed=15, nprocs=2, newton="off")


def test_two_ranks_newton_on(tmp_path):
    check_case(tmp_path, model_for(VDW, "shared"), seed=17, nprocs=2, newton="on")


def test_per_atom_masses(tmp_path):
    """rmass (fix property/atom rmass) instead of per-type masses."""
    check_case(tmp_path, model_for(VDW, "each"), seed=18, rmass=True)


def test_small_box_multiple_images(tmp_path):
    """Box of 1.5 h: an atom interacts with two periodic images of the same neighbour."""
    want = check_case(tmp_path, model_for(VDW, "each"), seed=19, natoms=60, box_over_h=1.5)
    keys = want.pairs.i * 1000 + want.pairs.j
    assert np.unique(keys).size < keys.size - 100


def test_coincident_atoms(tmp_path):
    """Two atoms at the same point: both W(0) density terms count, the r = 0 pair force is skipped."""
    want = check_case(tmp_path, model_for(LINEAR, "each"), seed=20, natoms=200, coincide=(0, 1))
    assert want.pairs.zero_i.size == 2


def test_reference_detects_wrong_cohesion_mode(tmp_path):
    """The comparison is sensitive: 'each' vs 'shared' amplitudes differ visibly."""
    x, v, types, box = make_config(16, 1.0)
    each = ref.evaluate(model_for(VDW, "each"), x, v, types, box)
    shared = ref.evaluate(model_for(VDW, "shared"), x, v, types, box)
    assert max_rel_error(each.accel, shared.accel) > 1e-3


@pytest.mark.parametrize("newton,nprocs", [("on", 1), ("off", 2)])
def test_repulsion(tmp_path, newton, nprocs):
    """The short-range repulsion on the 1-1 and 1-2 pairs (2-2 without)."""
    model = model_for(VDW, "shared", repulsion=True)
    want = check_case(tmp_path, model, seed=24, newton=newton, nprocs=nprocs)
    x, v, types, box = make_config(24, model.h)
    # the term is exercised: pairs inside rc for both pair types, and it changes the forces
    p = want.pairs
    ti, tj = np.sort([types[p.i], types[p.j]], axis=0)
    for a, b in ((1, 1), (1, 2)):
        assert np.count_nonzero((ti == a) & (tj == b) & (p.r < REP_RC[a, b])) > 40
    without = ref.evaluate(model_for(VDW, "shared"), x, v, types, box)
    assert max_rel_error(without.accel, want.accel) > 1e-2
    assert abs(want.pair_energy - without.pair_energy) > 1e-2 * abs(without.pair_energy)


def test_zero_repulsion_is_off(tmp_path):
    """'repulsion 0.0 rc' on every pair gives the forces and energy of a deck without it, bit for bit."""
    model = model_for(VDW, "each")
    x, v, types, box = make_config(25, model.h)
    out = {}
    for label, zero in (("plain", False), ("zero", True)):
        folder = tmp_path / label
        folder.mkdir()
        write_data(folder / "config.data", x, types, MASSES[1:], box, velocities=v)
        run = run_reference(folder, model, zero_repulsion=zero)
        assert bool(re.search(r"^pair_coeff 1 1 \S+ \S+ repulsion 0.0 0.3$", run.log, re.M)) == zero
        out[label] = (read_dump(folder / "dump.txt"), run.thermo(0)["PotEng"][0])
    (plain, pe_plain), (zero, pe_zero) = out["plain"], out["zero"]
    for col in ("fx", "fy", "fz", "f_dens[1]", "f_dens[2]"):
        np.testing.assert_array_equal(zero[col], plain[col])
    assert pe_zero == pe_plain
