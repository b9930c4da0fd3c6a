"""End to end: toolkit scenes and decks run in LAMMPS, measurements read them back.

* the paper's pre-relaxation deck (random start, s = 0, high viscosity) made by
  ``pfsph scene relax-deck`` runs and lowers the particle speeds, and
  ``inputs/relax_random_fluid.lmp`` run by itself with the same ``-var`` values
  relaxes to the same particles;
* a small free drop from ``inputs/surface_tension.lmp`` gives a finite, positive
  surface tension for ``cohesion shared``, the same through the Python API and
  the ``pfsph analyze surface-tension`` command.
"""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

from conftest import REPO, VENV_BIN, parse_thermo

from pfsph import decks, scene
from pfsph.analysis.surface_tension import SurfaceTension
from pfsph.dumpio import STRESS_COLUMNS, open_dump, read_data
from pfsph.run import run_deck
from pfsph.decks import find_deck


def test_relaxation_deck_runs_and_damps(tmp_path):
    cli = [str(VENV_BIN / "pfsph"), "scene", "relax-deck", "--length", "3", "--seed", "7",
           "--out", str(tmp_path / "random.data"), "--deck", str(tmp_path / "relax.lmp"),
           "--relaxed", "relaxed.data", "--max-steps", "300", "--v-stop", "1e-9"]
    subprocess.run(cli, check=True, capture_output=True, text=True, timeout=60)
    run = run_deck(tmp_path / "relax.lmp", tmp_path, timeout=300)
    assert (tmp_path / "relaxed.data").is_file()
    table = parse_thermo(run.output)[-1]
    vmax = table["v_vmax"]
    # random placement gives large pressure-driven speeds that the viscosity damps
    assert np.all(np.isfinite(vmax))
    assert vmax[-1] < 0.5 * vmax.max()


def test_relaxation_deck_is_the_inputs_deck(tmp_path):
    settings = {"viscosity": 0.8, "max_steps": 100, "check_every": 50, "v_stop": 1e-9}
    scene.random_box(3.0, seed=7).write(tmp_path / "random.data")
    (tmp_path / "in.relax").write_text(scene.relaxation_deck("random.data", "wrapped.data", **settings))
    run_deck(tmp_path / "in.relax", tmp_path, timeout=300, log_name="log.wrapped")
    alone = {"data_in": "random.data", "data_out": "alone.data", "mu": 0.8, "max_steps": 100,
             "check_every": 50, "v_stop": 1e-9, "params": decks.include_path("calibrated").resolve()}
    run_deck(find_deck("relax_random_fluid.lmp"), tmp_path, variables=alone, timeout=300, log_name="log.alone")
    wrapped, by_itself = read_data(tmp_path / "wrapped.data"), read_data(tmp_path / "alone.data")
    np.testing.assert_array_equal(wrapped.positions, by_itself.positions)
    assert not np.array_equal(wrapped.positions, read_data(tmp_path / "random.data").positions)


@pytest.fixture(scope="module")
def small_drop(tmp_path_factory):
    work = tmp_path_factory.mktemp("drop")
    run_deck(REPO / "inputs" / "surface_tension.lmp", work, timeout=600,
             variables={"R": 2.0, "steps": 1200, "every": 300, "dump": "drop.dump"})
    return work / "drop.dump"


def test_free_drop_sigma_positive_and_same_via_cli(small_drop, tmp_path):
    universe = open_dump(small_drop, columns=STRESS_COLUMNS)
    api = SurfaceTension(universe).run(start=2).results
    assert np.all(np.isfinite(api.sigma))
    assert api.sigma_mean > 0.0

    out = tmp_path / "sigma.json"
    subprocess.run([str(VENV_BIN / "pfsph"), "analyze", "surface-tension", str(small_drop),
                    "--start", "2", "--quiet", "--json", str(out)],
                   check=True, capture_output=True, text=True, timeout=120)
    cli = json.loads(out.read_text())
    assert cli["sigma_mean"] == pytest.approx(api.sigma_mean, rel=1e-12)
