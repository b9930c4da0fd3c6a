"""The sliding deck's load balance over MPI ranks (``-var balance none|static|dynamic``).

A lattice drop of R = 1.5 h sits near one end of a 24 x 12 h wall, so that the default split of the box
into equal volumes gives one of 2 ranks almost all the fluid.  On 2 ranks:

* ``static`` (one ``balance`` at the start, fluid weighing 1 and wall 0.05) and ``dynamic``
  (``fix balance`` every 50 steps, by the measured time) move the cut: the imbalance factor before and
  after (LAMMPS's ``balance`` lines; the deck's ``BALANCE dynamic`` line for the last ``fix balance``)
  falls;
* the fluid does not notice: the final positions and velocities (the restart file of the last step, at
  full precision) agree with those of ``none`` to 1e-10, the wall store included (the default);
* an unknown value stops the deck with an ERROR line naming it.
"""

from __future__ import annotations

import re

import pytest

from conftest import compare_fluid, deck, read_dump, run_lammps

from pfsph import scene
from pfsph.decks import find_deck, include_path

TOL = 1e-10
STEPS = 300
DECK = find_deck("sliding_drop.lmp")
READ_RESTART = deck("read_restart.lmp")
SLIDE = {"alpha": 90, "g": 0.02, "mu": 0.03, "eq": 10, "land": 50, "settle": 40, "hold": 0, "tilt": 50,
         "steps": 150, "every": 50, "restart_every": STEPS, "balance_every": 50}
BOX = (24.0, 12.0)
#: LAMMPS's lines of a balance: "  initial/final maximal load/proc = ..." and "  initial/final imbalance factor = ..."
IMBALANCE_RE = re.compile(r"initial/final imbalance factor\s*=\s*(\S+)\s+(\S+)")
#: the deck's line for fix balance, which prints none of its own
DYNAMIC_RE = re.compile(r"^BALANCE dynamic: imbalance factor (\S+) before the last rebalance, (\S+) after", re.M)


@pytest.fixture(scope="module")
def drop_data(tmp_path_factory):
    path = tmp_path_factory.mktemp("scene") / "slide.data"
    scene.place_droplet(scene.flat_wall(*BOX), scene.droplet(radius=1.5), x=4.0).write(path)
    return path


def run_slide(folder, data, balance, nprocs=2, check=True):
    variables = {**SLIDE, "data": data, "balance": balance, "params": include_path("calibrated"),
                 "inputs": DECK.parent}
    return run_lammps(DECK.read_text(), folder, nprocs=nprocs, vars=variables, name="slide.lmp", timeout=300,
                      check=check)


def final_state(folder):
    restart = folder / f"slide.{STEPS}.restart"
    assert restart.is_file(), "no restart file at the last step"
    run_lammps(READ_RESTART, folder, vars={"restart": restart.name, "out": "final.txt"})
    return read_dump(folder / "final.txt")


@pytest.fixture(scope="module")
def runs(drop_data, tmp_path_factory):
    base = tmp_path_factory.mktemp("balance")
    out = {}
    for balance in ("none", "static", "dynamic"):
        run = run_slide(base / balance, drop_data, balance)
        out[balance] = (run.log, final_state(base / balance))
    return out


@pytest.mark.parametrize("balance", ["static", "dynamic"])
def test_a_balance_moves_the_cut_and_the_fluid_does_not_notice(runs, balance):
    log, last = runs[balance]
    factors = [(float(a), float(b)) for a, b in (IMBALANCE_RE if balance == "static" else DYNAMIC_RE).findall(log)]
    assert factors, f"{balance}: LAMMPS reported no balance"
    before, after = factors[0]
    assert after < before, (balance, factors)
    pos, vel = compare_fluid(last, runs["none"][1])
    assert pos < TOL and vel < TOL, (balance, pos, vel)


def test_without_a_balance_the_box_is_not_rebalanced(runs):
    assert not IMBALANCE_RE.search(runs["none"][0]) and not DYNAMIC_RE.search(runs["none"][0])


def test_an_unknown_balance_is_refused(drop_data, tmp_path):
    run = run_slide(tmp_path, drop_data, "sometimes", nprocs=1, check=False)
    assert "ERROR: balance = sometimes: use none, static or dynamic" in run.log


def test_a_dynamic_balance_on_one_rank_runs_as_none(drop_data, tmp_path):
    run_slide(tmp_path / "dynamic", drop_data, "dynamic", nprocs=1)
    run_slide(tmp_path / "none", drop_data, "none", nprocs=1)
    pos, vel = compare_fluid(final_state(tmp_path / "dynamic"), final_state(tmp_path / "none"))
    assert pos < TOL and vel < TOL, (pos, vel)
