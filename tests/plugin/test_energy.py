"""Energy conservation of the inviscid pfsph model.

With mu = 0 the pressure force is the gradient of sum_i m_i u(rho_i)
(du/drho = P/rho^2) and the cohesion force the gradient of the pair
potential, so KE + cohesion pe + EOS energy is conserved up to the
velocity-Verlet error.  ``fix_modify dens energy yes`` adds the EOS energy
to pe; without it etotal visibly drifts (the negative control).

Measured (1301 atoms, dt = 0.002, 1000 steps): relative drift of etotal
with the EOS energy 6e-8 (1.2e-8 absolute); without it etotal changes by
6.3e-3 absolute, half of its initial value -0.0129.

The short-range repulsion (``pair_coeff ... repulsion F0 rc``) adds its
potential F0 rc/3 (1 - r/rc)^3 to the pair energy: a variant of the drop
with it on conserves etotal too, and on a random two-type configuration
the force on the atoms that feel the repulsion most is minus the central
finite difference of pe (pair + EOS energy) to 1e-7.

The decks: tests/decks/drop.lmp (the paper's set, mu = 0) with energy.lmp; energy_gradient.lmp.
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import deck, model, run_lammps

from pfsph import params

H = 1.0
DT = 0.002
#: the drop of R = 2 h in a box of 8 h, inviscid, 1000 steps
DROP = {"box": 8, "radius": 2.0, "mu": 0.0, "steps": 1000, "setup": deck("energy.lmp")}


def run_drop(folder, eos_energy="yes", **variables):
    return run_lammps(deck("drop.lmp"), folder,
                      vars={**model("paper"), **DROP, "eos_energy": eos_energy, "dt": DT, **variables}).thermo()


def test_timestep_is_far_below_acoustic_limit(runs):
    # c^2 = dP/drho = (1/S) [kT/(1 - b rho/S)^2 - 2 a rho/S] at the largest
    # density of the run (~43.6): c ~ 4 there (~1 at the mean density 39),
    # so the acoustic limit h/(3c) ~ 0.08 is still 40 x the step used here
    kT, a, b, S = params.PAPER.eos_kT, params.PAPER.eos_a, params.PAPER.eos_b, params.VDW_SCALE
    rho = runs["yes"]["c_rhomax"].max() / S
    c = np.sqrt((kT / (1.0 - b * rho) ** 2 - 2.0 * a * rho) / S)
    assert 0.3 < c < 10.0
    assert DT < 0.05 * H / (3.0 * c)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    return {flag: run_drop(tmp_path_factory.mktemp(f"energy_{flag}"), flag) for flag in ("yes", "no")}


def test_total_energy_conserved(runs):
    t = runs["yes"]
    assert len(t["Step"]) == 21 and t["Step"][-1] == 1000
    etot = t["TotEng"]
    # lj units normalise thermo energies per atom; f_dens (extensive) too
    np.testing.assert_allclose(etot, t["KinEng"] + t["PotEng"], rtol=1e-12, atol=1e-15)
    drift = np.abs(etot - etot[0]).max() / abs(etot[0])
    assert drift < 1e-4, f"etotal drifted by {drift:.3e} (relative)"
    # the dynamics is not trivial: kinetic and EOS energy both change
    # by much more than etotal does
    assert np.ptp(t["KinEng"]) > 100 * np.ptp(etot)
    assert np.ptp(t["f_dens"]) > 100 * np.ptp(etot)


def test_eos_energy_is_part_of_pe(runs):
    with_eos, without = runs["yes"], runs["no"]
    # identical trajectories: fix_modify changes only the bookkeeping
    np.testing.assert_allclose(with_eos["KinEng"], without["KinEng"], rtol=1e-12)
    np.testing.assert_allclose(with_eos["f_dens"], without["f_dens"], rtol=1e-12)
    # pe = cohesion pair energy + EOS energy only with fix_modify energy yes
    np.testing.assert_allclose(
        with_eos["PotEng"], without["PotEng"] + without["f_dens"], rtol=1e-12, atol=1e-14
    )
    assert np.all(without["f_dens"] < 0.0) and np.all(without["PotEng"] < 0.0)


def test_negative_control_without_eos_energy(runs):
    good, bad = runs["yes"]["TotEng"], runs["no"]["TotEng"]
    drift_good = np.abs(good - good[0]).max()
    drift_bad = np.abs(bad - bad[0]).max()
    # etotal without the EOS energy is not conserved: at least 100x the drift
    # of the full energy and above the 1e-4 relative tolerance by far
    assert drift_bad > 100 * drift_good
    assert drift_bad / abs(bad[0]) > 1e-2


@pytest.mark.parametrize(
    "change",
    [
        # separate kernel normalisations for W1, W2 and non-default A, h1
        {"cohesion": "each", "pairkw": "A 2.5 h1 0.7"},
        # linear EOS with background pressure: u = c^2 ln rho + (c^2 rho0 - p0)/rho
        {"eos": "linear", "c": 1.0, "p0": 0.1},
        # short-range repulsion reaching the nearest neighbours (fcc at 39.2: 0.33 h)
        {"coeffkw": "repulsion 1.0 0.4"},
    ],
    ids=["cohesion_each", "eos_linear", "repulsion"],
)
def test_total_energy_conserved_variants(change, tmp_path):
    text = deck("drop.lmp").read_text()
    for name in change:
        assert f"variable        {name} index " in text or name == "cohesion", name
    t = run_drop(tmp_path, steps=500, **change)
    assert t["Step"][-1] == 500
    etot = t["TotEng"]
    drift = np.abs(etot - etot[0]).max() / abs(etot[0])
    assert drift < 1e-5, f"etotal drifted by {drift:.3e} (relative)"
    assert np.ptp(t["KinEng"]) > 100 * np.ptp(etot)


def test_force_is_minus_energy_gradient_with_repulsion(tmp_path):
    """f_i = -d(pe)/dx_i by central differences; pe = pair energy with repulsion + EOS energy, mu = 0."""
    import reference_model as ref
    from conftest import read_dump, write_data
    from test_reference_forces import MASSES, REP_F0, REP_RC, S, VDW, make_config, model_vars

    x, v, types, box = make_config(26, H)
    model = ref.Model(h=H, eos=VDW, s=S, mu=np.zeros_like(S), masses=MASSES, rep_f0=REP_F0, rep_rc=REP_RC)
    # the four atoms with the largest repulsion (summed over their pairs)
    p = ref.find_pairs(x, H, box)
    f_rep = np.bincount(p.i, weights=model.repulsion_force(p.r, types[p.i], types[p.j]), minlength=len(x))
    atoms = np.argsort(f_rep)[-4:]
    assert f_rep[atoms].min() > 0.5
    delta = 1e-5
    # each of the atoms (IDs) moved by +delta and -delta along x, y, z in turn, a run 0 at each
    write_data(tmp_path / "config.data", x, types, MASSES[1:], box, velocities=v)
    variables = {**model_vars(model), "cohesion": "shared", "moved": [int(a) + 1 for a in atoms], "delta": delta}
    run = run_lammps(deck("energy_gradient.lmp"), tmp_path, vars=variables)
    f = read_dump(tmp_path / "dump.txt").vec("fx", "fy", "fz")
    pe = [run.thermo(k)["PotEng"][0] for k in range(1 + 2 * 3 * len(atoms))]
    fd = -(np.array(pe[1::2]) - np.array(pe[2::2])) / (2.0 * delta)
    want = f[atoms].ravel()
    scale = np.abs(want).max()
    assert np.abs(fd - want).max() < 1e-7 * scale, (fd, want)
    # the repulsion is a visible part of these forces, so a wrong repulsion energy would show
    assert f_rep[atoms].min() > 1e-2 * scale
