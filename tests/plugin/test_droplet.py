"""A free droplet holds together.

R = 3 h at n = 39.2 (4442 atoms), the paper's set (s = 0.05, shared cohesion, vdW EOS
with scale 16.9975), mu = 0.5, adaptive step (fix pfsph/dt), 2000 steps:
tests/decks/drop.lmp with tests/decks/droplet.lmp.
Every dumped frame keeps all atoms within R + 1.5 h of the centre of mass,
no atom is lost, and the radius of gyration stays within 10 % of its start.

Measured: ~33 s on one core (15 ms/step); 2 ranks were slower on the shared
test machine, so the test runs serially.  Rg goes 2.325 -> 2.28..2.31
(within 2 %), dt settles at ~0.056 (acoustic limit).
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import deck, model, read_dump_frames, run_lammps

H = 1.0
RADIUS = 3.0 * H
NSTEPS = 2000
DROP = {"box": 10, "radius": RADIUS, "mu": 0.5, "steps": NSTEPS, "setup": deck("droplet.lmp")}


@pytest.mark.slow
def test_free_droplet_holds_together(tmp_path):
    run = run_lammps(deck("drop.lmp"), tmp_path, vars={**model("paper"), **DROP}, timeout=300)
    t = run.thermo()
    assert t["Step"][-1] == NSTEPS
    natoms = t["Atoms"][0]
    assert 4000 < natoms < 5000
    assert np.all(t["Atoms"] == natoms), "atoms were lost"

    rg0 = t["c_rg"][0]
    # a uniform sphere has Rg = sqrt(3/5) R
    assert abs(rg0 - np.sqrt(0.6) * RADIUS) < 0.1 * RADIUS
    rel = np.abs(t["c_rg"] / rg0 - 1.0)
    assert rel.max() < 0.10, f"Rg changed by {rel.max():.3f}"

    # the droplet relaxes: kinetic energy decays (viscosity), dt stays finite
    assert t["KinEng"][-1] < t["KinEng"][0]
    assert np.all(np.isfinite(t["Dt"])) and np.all(t["Dt"] > 0.0)

    frames = read_dump_frames(tmp_path / "drop.txt")
    assert len(frames) == NSTEPS // 250 + 1
    ids0 = frames[0]["id"]
    for frame in frames:
        assert np.array_equal(frame["id"], ids0)
        x = frame.vec("xu", "yu", "zu")
        com = x.mean(axis=0)
        dist = np.linalg.norm(x - com, axis=1)
        assert dist.max() < RADIUS + 1.5 * H, (
            f"step {frame.timestep}: atom {frame['id'][dist.argmax()]} "
            f"is {dist.max():.3f} from the centre of mass"
        )
