"""Energy conservation of the inviscid pfsph model.

With mu = 0 the pressure force is the gradient of sum_i m_i u(rho_i)
(du/drho = P/rho^2) and the cohesion force the gradient of the pair
potential, so KE + cohesion pe + EOS energy is conserved up to the
velocity-Verlet error.  ``fix_modify dens energy yes`` adds the EOS energy
to pe; without it etotal visibly drifts (the negative control).

Measured (1301 atoms, dt = 0.002, 1000 steps): relative drift of etotal
with the EOS energy 6e-8 (1.2e-8 absolute); without it etotal changes by
6.3e-3 absolute, half of its initial value -0.0129.
"""

from __future__ import annotations

import numpy as np
import pytest

DECK = """
units lj
atom_style atomic
comm_modify vel yes
lattice fcc 39.2
region box block 0 8 0 8 0 8 units box
create_box 1 box
region drop sphere 4 4 4 2.0 units box
create_atoms 1 region drop
mass * 1.0
velocity all create 0.01 4928 loop geom
pair_style pfsph 1.0 cohesion shared
pair_coeff * * 0.05 0.0
fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scale 16.9975
fix_modify dens energy ${eos_energy}
fix nve all nve
timestep ${dt}
compute rhomax all reduce max f_dens[1]
thermo_style custom step ke pe f_dens etotal c_rhomax
thermo_modify format float %.17g
thermo 50
run 1000
"""

H = 1.0
DT = 0.002


def test_timestep_is_far_below_acoustic_limit(runs):
    # c^2 = dP/drho = (1/S) [kT/(1 - b rho/S)^2 - 2 a rho/S] at the largest
    # density of the run (~43.6): c ~ 4 there (~1 at the mean density 39),
    # so the acoustic limit h/(3c) ~ 0.08 is still 40 x the step used here
    kT, a, b, S = 1.6, 3.0, 0.3333333333, 16.9975
    rho = runs["yes"]["c_rhomax"].max() / S
    c = np.sqrt((kT / (1.0 - b * rho) ** 2 - 2.0 * a * rho) / S)
    assert 0.3 < c < 10.0
    assert DT < 0.05 * H / (3.0 * c)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    from conftest import run_lammps

    out = {}
    for flag in ("yes", "no"):
        folder = tmp_path_factory.mktemp(f"energy_{flag}")
        out[flag] = run_lammps(DECK, folder, vars={"eos_energy": flag, "dt": DT}).thermo()
    return out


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
        ("pair_style pfsph 1.0 cohesion shared", "pair_style pfsph 1.0 cohesion each A 2.5 h1 0.7"),
        # linear EOS with background pressure: u = c^2 ln rho + (c^2 rho0 - p0)/rho
        (
            "eos vdw 1.6 3.0 0.3333333333 scale 16.9975",
            "eos linear 1.0 39.2 p0 0.1",
        ),
    ],
    ids=["cohesion_each", "eos_linear"],
)
def test_total_energy_conserved_variants(change, tmp_path):
    from conftest import run_lammps

    old, new = change
    assert old in DECK
    text = DECK.replace(old, new).replace("run 1000", "run 500")
    t = run_lammps(text, tmp_path, vars={"eos_energy": "yes", "dt": DT}).thermo()
    assert t["Step"][-1] == 500
    etot = t["TotEng"]
    drift = np.abs(etot - etot[0]).max() / abs(etot[0])
    assert drift < 1e-5, f"etotal drifted by {drift:.3e} (relative)"
    assert np.ptp(t["KinEng"]) > 100 * np.ptp(etot)
