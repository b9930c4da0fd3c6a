"""A run killed while LAMMPS writes a restart file (pfsph.run.run_resumable).

The kill leaves the newest restart file cut short.  The next attempt tries it, LAMMPS refuses it
("Incomplete or corrupted LAMMPS restart file"), and the attempt goes on from the restart file before it,
or from the data file when there is none; the refused try's log is kept as ``failed.<log>``.  The
campaign kill test (tests/campaigns/test_workflow.py) can land on that moment by chance; here it is made
on purpose.
"""

from __future__ import annotations

import pytest

from pfsph import scene
from pfsph.decks import find_deck
from pfsph.run import run_resumable

DECK = find_deck("sliding_drop.lmp")
GLOB = "slide.*.restart"
#: a small drop through all stages of the sliding deck in 500 steps, a restart file every 100
STAGES = {"mu": 1.0, "g": 0.003, "gland": 1, "eq": 100, "land": 100, "settle": 100, "every": 50,
          "restart_every": 100, "hold": 50, "tilt": 50, "steps": 100, "prefix": "slide"}


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """One run to its end: its restart files at steps 100-500 are the ones a killed run would have left."""
    work = tmp_path_factory.mktemp("whole")
    wall = scene.flat_wall(8.0, 8.0, lz=8.0)
    scene.place_droplet(wall, scene.droplet(radius=1.2), gap=0.5).write(work / "drop.data")
    record = run_resumable(DECK, work, {"data": "drop.data", **STAGES}, restart_glob=GLOB)
    assert record["steps"] == 500 and record["resumed_from_step"] is None
    return work


def killed_at(finished, work, restarts, cut):
    """``work`` as a run killed while writing restart file ``cut`` would leave it: the data file, the
    restart files ``restarts`` (all but ``cut`` complete, ``cut`` half written), and no record."""
    (work / "drop.data").write_bytes((finished / "drop.data").read_bytes())
    for step in restarts:
        data = (finished / f"slide.{step}.restart").read_bytes()
        (work / f"slide.{step}.restart").write_bytes(data[: len(data) // 2] if step == cut else data)


def test_a_restart_cut_short_resumes_from_the_one_before(finished, tmp_path):
    killed_at(finished, tmp_path, (100, 200, 300), cut=300)
    record = run_resumable(DECK, tmp_path, {"data": "drop.data", **STAGES}, restart_glob=GLOB)
    assert record["resumed_from_step"] == 200 and record["steps"] == 500
    (failed,) = tmp_path.glob("failed.*")
    assert "Incomplete or corrupted LAMMPS restart file" in failed.read_text()


def test_the_only_restart_cut_short_starts_from_the_data_file(finished, tmp_path):
    killed_at(finished, tmp_path, (100,), cut=100)
    record = run_resumable(DECK, tmp_path, {"data": "drop.data", **STAGES}, restart_glob=GLOB)
    assert record["resumed_from_step"] is None and record["steps"] == 500 and record["steps_run"] == 500
    (failed,) = tmp_path.glob("failed.*")
    assert "Incomplete or corrupted LAMMPS restart file" in failed.read_text()
