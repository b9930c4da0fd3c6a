"""Resumable results tables (pfsph.campaign): rows keyed by name, widened headers, locked appends, costs."""

import multiprocessing
from pathlib import Path

import pytest

from pfsph.campaign import CampaignPaths, ResultsTable, summary
from pfsph.errors import ParameterError


def test_rows_are_keyed_by_name_and_the_header_widens(tmp_path):
    table = ResultsTable(tmp_path / "t.csv")
    assert table.rows() == [] and not table.done("a")
    table.append({"name": "a", "wall_s": 1.5, "cores": 1})
    table.append({"name": "b", "wall_s": 2.25, "cores": 2, "sigma": 0.2531234567})
    assert table.done("a") and table.done("b") and not table.done("c")
    rows = table.rows()
    assert [r["name"] for r in rows] == ["a", "b"]
    assert rows[0]["sigma"] == "" and rows[1]["sigma"] == "0.253123"
    with pytest.raises(ParameterError, match="needs a 'name'"):
        table.append({"wall_s": 1.0})


def test_a_run_made_again_replaces_its_row_in_place(tmp_path):
    table = ResultsTable(tmp_path / "t.csv")
    for name in ("a", "b", "c"):
        table.append({"name": name, "wall_s": 1.0})
    table.append({"name": "b", "wall_s": 3.0, "paired_max": 0.02}, replace=True)
    rows = table.rows()
    assert [r["name"] for r in rows] == ["a", "b", "c"]
    assert rows[1]["wall_s"] == "3" and rows[1]["paired_max"] == "0.02" and rows[0]["paired_max"] == ""
    table.append({"name": "d", "wall_s": 4.0}, replace=True)  # nothing to replace: appended
    table.append({"name": "a", "wall_s": 5.0})  # without replace: a second row
    assert [r["name"] for r in table.rows()] == ["a", "b", "c", "d", "a"]


def _append_many(path, tag, n):
    table = ResultsTable(path)
    for i in range(n):
        table.append({"name": f"{tag}{i}", "wall_s": 1.0})


def test_parallel_drivers_lose_no_row(tmp_path):
    path = tmp_path / "shared.csv"
    ctx = multiprocessing.get_context("fork")
    procs = [ctx.Process(target=_append_many, args=(path, tag, 25)) for tag in "xy"]
    for p in procs:
        p.start()
    for p in procs:
        p.join(60)
    names = {r["name"] for r in ResultsTable(path).rows()}
    assert names == {f"{t}{i}" for t in "xy" for i in range(25)}


def test_summary_counts_each_case_once(tmp_path):
    table = ResultsTable(tmp_path / "stages.csv")
    for stage in range(3):  # one run of case A, three stage rows carrying its cost
        table.append({"name": f"A@{stage}", "case": "A", "wall_s_case": 100.0, "cores": 2, "status": "ok"})
    table.append({"name": "B@0", "case": "B", "wall_s_case": 50.0, "cores": 1, "status": "failed: x"})
    s = summary(table.path)
    assert s["rows"] == 4
    assert s["status"] == {"ok": 3, "failed: x": 1}
    assert s["wall_s"] == pytest.approx(150.0)
    assert s["core_hours"] == pytest.approx((200.0 + 50.0) / 3600.0)


def test_paths_of_a_driver(tmp_path):
    (tmp_path / "inputs").mkdir()
    (tmp_path / "calibration").mkdir()
    paths = CampaignPaths.beside(tmp_path / "calibration" / "sigma.py")
    assert paths.results == tmp_path / "results" / "calibration"
    assert paths.runs == tmp_path / "calibration" / "runs"
    assert paths.figures == paths.results / "figures"
    with pytest.raises(ParameterError, match="not inside a pfsph checkout"):
        CampaignPaths.beside(tmp_path / "elsewhere" / "x" / "driver.py")


DRIVERS = sorted(p for p in (Path(__file__).resolve().parents[2] / "calibration").glob("*.py")
                 if not p.name.startswith("_"))


@pytest.mark.slow
@pytest.mark.parametrize("driver", DRIVERS, ids=[p.stem for p in DRIVERS])
def test_a_driver_s_help_runs_nothing_and_leaves_the_results_as_they_are(driver):
    """``--help`` answers with the usage; no driver reads it as a folder, a case or nothing and rewrites a table."""
    import subprocess
    import sys

    results = driver.parents[1] / "results"
    before = {p: p.stat().st_mtime_ns for p in results.rglob("*") if p.is_file()}
    res = subprocess.run([sys.executable, str(driver), "--help"], capture_output=True, text=True, timeout=120,
                         cwd=driver.parents[1])
    assert res.returncode == 0 and "usage:" in res.stdout.lower(), res.stdout[-500:] + res.stderr[-500:]
    after = {p: p.stat().st_mtime_ns for p in results.rglob("*") if p.is_file()}
    assert after == before, sorted(str(p) for p in set(after) ^ set(before) | {p for p in before if after.get(p) != before[p]})
