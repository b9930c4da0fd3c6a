"""The wall economy in the sessile and critical decks (``inputs/wall_economy.lmp``, their default).

As the sliding deck is tested (``test_wall_economy.py``), the fluid must not notice the economy:

* the sessile deck (a drop of R = 1.5 h landing on a 16 x 8 h wall, two s_sf stages, 420 steps): the
  final fluid positions and velocities (``-var final 1``: every atom at full precision) with the economy
  and the wall store, with the economy alone, and without it agree to 1e-10; 2 MPI ranks with the economy
  and the store give the 1-rank run; wall atoms really leave the lists and go into the store; the
  dumps hold the fluid and the 1 x 1 h patch of the top layer (``dumpwall patch``), whose level is the
  top of the whole wall;
* the critical deck (the drop landed, then tilted in blocks of 50 steps, 30 deg a block): the final
  state (its last restart file) with and without the economy, and on 2 ranks with it, agrees to 1e-10,
  and so do the onsets it reports; across a restart: each resumed from its own restart file written
  mid-run, the runs with and without the economy agree to 1e-10 (a resumed run is compared with a
  resumed run: ``run 100; run 100`` already differs from ``run 200`` by about 1e-7).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import compare_fluid, deck, read_dump, read_dump_frames, run_lammps

from pfsph import scene
from pfsph.decks import find_deck, include_path
from pfsph.params import S_SF_FOR_PAPER_THETA

TOL = 1e-10
BOX = (16.0, 8.0)
SESSILE = find_deck("sessile_drop.lmp")
CRITICAL = find_deck("critical_drop.lmp")
READ_RESTART = deck("read_restart.lmp")
SESSILE_VARS = {"slist": "0.03 0.06", "eq": 20, "ramp": 100, "settle": 50, "hold": 100, "maxchunks": 2,
                "every": 50, "final": 1}
SESSILE_STEPS = 20 + 100 + 50 + 2 * 2 * 100
CRITICAL_VARS = {"s_sf": S_SF_FOR_PAPER_THETA[80.0], "g": 0.02, "eq": 20, "ramp": 100, "settle": 80, "hold": 50,
                 "maxchunks": 1,
                 "refblocks": 2, "block": 50, "dalpha": 30, "alpha_max": 90, "onset_steps": 50, "onset_every": 50,
                 "every": 50, "restart_every": 150}
ECONOMY_RE = re.compile(r"^WALL ECONOMY: (\d+) of (\d+) wall atoms active at the end", re.M)
STORED_RE = re.compile(r"at most (\d+) stored at once")


@pytest.fixture(scope="module")
def drop_data(tmp_path_factory):
    """A lattice drop of R = 1.5 h 0.5 h above a flat 16 x 8 h wall (6 k wall particles, 555 fluid)."""
    path = tmp_path_factory.mktemp("scene") / "drop.data"
    scene.place_droplet(scene.flat_wall(*BOX), scene.droplet(radius=1.5), gap=0.5).write(path)
    return path


def run_sessile(folder, data, economy, wallstore, nprocs=1, **more):
    variables = {**SESSILE_VARS, "data": data, "economy": economy, "wallstore": wallstore,
                 "params": include_path("calibrated"), "inputs": SESSILE.parent, **more}
    run = run_lammps(SESSILE.read_text(), folder, nprocs=nprocs, vars=variables, name="sessile.lmp", timeout=300)
    return run.log, read_dump(folder / "sessile.final.txt")


@pytest.fixture(scope="module")
def sessile_base(tmp_path_factory):
    return tmp_path_factory.mktemp("sessile")


@pytest.fixture(scope="module")
def sessile_runs(drop_data, sessile_base):
    return {name: run_sessile(sessile_base / name, drop_data, *how) for name, how in
            {"no": ("no", "no"), "yes": ("yes", "no"), "store": ("yes", "yes")}.items()}


def test_sessile_trajectories_agree_with_and_without_the_economy(sessile_runs):
    _, no = sessile_runs["no"]
    for name in ("yes", "store"):
        log, last = sessile_runs[name]
        pos, vel = compare_fluid(last, no)
        assert pos < TOL and vel < TOL, (name, pos, vel)
        active, total = (int(v) for v in ECONOMY_RE.search(log).groups())
        assert active < 0.5 * total, (active, total)  # most of the wall is left out of the lists
    assert int(STORED_RE.search(sessile_runs["store"][0]).group(1)) > 1000  # and out of LAMMPS's arrays
    assert not ECONOMY_RE.search(sessile_runs["no"][0])
    # the final state holds every atom (the store gives its atoms back at the end of each run)
    assert len(sessile_runs["store"][1]["id"]) == len(no["id"])


def test_the_noise_is_the_same_with_and_without_the_economy(drop_data, tmp_path):
    """Fluctuating pfsph (``-var temperature``, pfsph_model.lmp): the random force of a pair is keyed on its IDs,
    not on where the atoms are stored, so the fluid's trajectory is the same with the wall left out of the lists
    and out of LAMMPS's arrays (the store), on 1 and 2 ranks."""
    noise = {"temperature": 3e-4, "noise_seed": 11}
    log, base = run_sessile(tmp_path / "no", drop_data, "no", "no", **noise)
    assert "temperature 0.0003 seed 11" in log
    quiet = run_sessile(tmp_path / "quiet", drop_data, "no", "no")[1]
    assert compare_fluid(base, quiet)[1] > 1e-3  # the noise acts
    for name, how, nprocs in (("store", ("yes", "yes"), 1), ("store2", ("yes", "yes"), 2)):
        pos, vel = compare_fluid(run_sessile(tmp_path / name, drop_data, *how, nprocs=nprocs, **noise)[1], base)
        assert pos < TOL and vel < TOL, (name, pos, vel)


def test_sessile_dumps_hold_the_fluid_and_the_wall_patch(sessile_runs, sessile_base):
    log, last = sessile_runs["store"]
    top = last["z"][last["type"] == 2].max()
    for frame in read_dump_frames(sessile_base / "store" / "sessile.s0.06.dump"):
        wall = frame["type"] == 2
        assert np.count_nonzero(frame["type"] == 1) == np.count_nonzero(last["type"] == 1)
        assert 0 < np.count_nonzero(wall) < 40 and frame["z"][wall].max() == pytest.approx(top, abs=1e-6)
        assert frame["x"][wall].max() - frame["x"][wall].min() < 1.0


@pytest.mark.slow
def test_sessile_two_ranks_with_the_wall_store_equal_one(sessile_runs, drop_data, tmp_path):
    _, two = run_sessile(tmp_path, drop_data, "yes", "yes", nprocs=2)
    pos, vel = compare_fluid(two, sessile_runs["no"][1])
    assert pos < TOL and vel < TOL, (pos, vel)


def test_sessile_deck_refuses_an_unknown_economy_and_dumped_wall(drop_data, tmp_path):
    for key, value in (("economy", "maybe"), ("wallstore", "perhaps"), ("dumpwall", "half")):
        variables = {**SESSILE_VARS, "data": drop_data, "params": include_path("calibrated"),
                     "inputs": SESSILE.parent, key: value}
        run = run_lammps(SESSILE.read_text(), tmp_path / key, vars=variables, name="sessile.lmp", check=False)
        assert run.returncode != 0 and f"ERROR: {key} must be" in run.log + run.stdout, key


def run_critical(folder, data, economy, wallstore, nprocs=1, restart=None):
    variables = {**CRITICAL_VARS, "data": data, "economy": economy, "wallstore": wallstore,
                 "params": include_path("calibrated"), "inputs": CRITICAL.parent}
    if restart is not None:
        variables["restart"] = restart
    run = run_lammps(CRITICAL.read_text(), folder, nprocs=nprocs, vars=variables, name="critical.lmp", timeout=300,
                     extra_args=("-log", "log.from.lammps") if restart else ())
    last = max(folder.glob("critical.*.restart"), key=lambda p: int(p.name.split(".")[1]))
    out = f"{last.stem}.txt"
    run_lammps(READ_RESTART, folder, vars={"restart": last.name, "out": out})
    onsets = [line for line in (folder / "critical.onsets").read_text().splitlines() if line.startswith("ONSET")]
    return run.log, read_dump(folder / out), onsets, last.name


@pytest.fixture(scope="module")
def critical_base(tmp_path_factory):
    return tmp_path_factory.mktemp("critical")


@pytest.fixture(scope="module")
def critical_runs(drop_data, critical_base):
    return {name: run_critical(critical_base / name, drop_data, *how) for name, how in
            {"no": ("no", "no"), "store": ("yes", "yes")}.items()}


@pytest.mark.slow
def test_critical_trajectories_and_onsets_agree_with_and_without_the_economy(critical_runs):
    log, last, onsets, name = critical_runs["store"]
    _, last_no, onsets_no, name_no = critical_runs["no"]
    assert name == name_no and onsets == onsets_no and onsets, (name, name_no, onsets, onsets_no)
    pos, vel = compare_fluid(last, last_no)
    assert pos < TOL and vel < TOL, (pos, vel)
    assert int(STORED_RE.search(log).group(1)) > 1000


@pytest.mark.slow
def test_critical_two_ranks_with_the_economy_equal_one(critical_runs, drop_data, tmp_path):
    _, last, onsets, _ = run_critical(tmp_path, drop_data, "yes", "yes", nprocs=2)
    pos, vel = compare_fluid(last, critical_runs["no"][1])
    assert pos < TOL and vel < TOL and onsets == critical_runs["no"][2], (pos, vel)


def test_critical_deck_without_restart_files_runs_to_its_end(drop_data, tmp_path):
    """restart_every = 0 (no restart files): the block logic's restart test must not divide by it."""
    variables = {**CRITICAL_VARS, "restart_every": 0, "alpha_max": 30, "data": drop_data,
                 "params": include_path("calibrated"), "inputs": CRITICAL.parent}
    run = run_lammps(CRITICAL.read_text(), tmp_path, vars=variables, name="critical.lmp", timeout=300, check=False)
    assert run.returncode == 0, run.log[-2000:]
    assert not list(tmp_path.glob("critical.*.restart")) and "END step" in (tmp_path / "critical.onsets").read_text()


@pytest.mark.slow
def test_critical_runs_resumed_from_a_restart_agree_with_and_without_the_economy(critical_runs, critical_base,
                                                                                  drop_data, tmp_path):
    """Each run resumed from its own restart file of step 150 (the settle stage) in a copy of its folder."""
    import shutil

    finals = {}
    for name, (economy, store) in {"no": ("no", "no"), "store": ("yes", "yes")}.items():
        src = critical_base / name
        folder = tmp_path / name
        folder.mkdir()
        for f in ("critical.150.restart", "critical.onsets", "critical.track"):
            if (src / f).is_file():
                shutil.copy(src / f, folder / f)
        finals[name] = run_critical(folder, drop_data, economy, store, restart="critical.150.restart")
    assert finals["store"][3] == finals["no"][3] == critical_runs["no"][3]
    pos, vel = compare_fluid(finals["store"][1], finals["no"][1])
    assert pos < TOL and vel < TOL, (pos, vel)
