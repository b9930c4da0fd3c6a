"""The calibration campaigns on Snakemake (pfsph.calibration, workflow/rules/calibration.smk, config/config.yaml).

* the config and the package agree: every campaign, its sizes, the tables and extra tables of each size;
  a case's name is a valid folder name and its setup is JSON; a bad campaign, size or case is an error
  naming it;
* a case whose setup changed starts afresh: its old folder is kept beside it, never resumed;
* the smoke size of every campaign runs locally (``pfsph campaign calibration smoke``) and reproduces the
  committed smoke tables (``results/*/..._smoke.csv``) to 1e-9, cost columns aside; every row has its cost;
* a calibration campaign killed mid-way (SIGTERM to its process group, as Slurm sends it) and started again
  runs no finished case again and gives the same tables.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pfsph import calibration as cal
from pfsph import workflow as wf
from pfsph.errors import ParameterError
from snakemake_records import jobs_in_log, read_table, same_tables

ROOT = Path(__file__).resolve().parents[2]
CONFIG = wf.load_config(ROOT / "config" / "config.yaml")
PFSPH = str(Path(sys.executable).with_name("pfsph"))
#: the case-name pattern of the rule calibration_case (a folder name)
CASE = re.compile(r"^[A-Za-z0-9_.@-]+$")


def smoke_tables():
    """{path relative to <results>: committed table} of every campaign's smoke size, extra tables included."""
    out = []
    for name in CONFIG["calibration"]:
        spec = cal.tables(CONFIG, name, "smoke")
        out += [spec["table"], *spec["extra"].values()]
    return out


def test_config_and_package_name_the_same_campaigns_and_sizes():
    assert set(CONFIG["calibration"]) == set(cal.CAMPAIGNS)
    for name, section in CONFIG["calibration"].items():
        assert set(section["sizes"]) == set(cal.sizes(name)), name
        assert "smoke" in section["sizes"], name
        for size in section["sizes"]:
            spec = cal.tables(CONFIG, name, size)
            assert spec["table"].endswith(".csv") and set(spec["extra"]) == set(cal.extras(name))
            cases = cal.cases(name, size)
            assert cases, (name, size)
            for key in cases:
                assert CASE.match(key) and ".stale." not in key, (name, size, key)
                assert json.loads(cal.setup_text(name, size, key)) == json.loads(json.dumps(cases[key], default=str))
    # one table per campaign and size: no two write the same file
    paths = [cal.tables(CONFIG, n, z)["table"] for n, s in CONFIG["calibration"].items() for z in s["sizes"]]
    assert len(paths) == len(set(paths))


def test_bad_campaign_size_and_case_are_errors_naming_them():
    with pytest.raises(ParameterError, match="'sigma-foam'.*sigma-slab"):
        cal.module("sigma-foam")
    with pytest.raises(ParameterError, match="has no size 'paper'"):
        cal.tables(CONFIG, "sigma-slab", "paper")
    with pytest.raises(ParameterError, match="no case 'slab-x'"):
        cal.setup_text("sigma-slab", "smoke", "slab-x")
    bad = json.loads(json.dumps(CONFIG))
    bad["calibration"]["film-map"]["sizes"]["smoke"]["extra"] = {}
    with pytest.raises(ParameterError, match="extra tables frames"):
        cal.tables(bad, "film-map", "smoke")
    res = subprocess.run([PFSPH, "campaign", "sigma-slab", "paper", "-n"], capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 2 and "has no size 'paper'" in res.stderr, res.stderr
    res = subprocess.run([PFSPH, "campaign", "calibration", "huge", "-n"], capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 2 and "no calibration campaign has the size 'huge'" in res.stderr, res.stderr


def test_the_schema_refuses_a_size_without_its_table(tmp_path):
    bad = json.loads(json.dumps(CONFIG))
    del bad["calibration"]["structure"]["sizes"]["smoke"]["table"]
    with pytest.raises(ParameterError, match="calibration/structure/sizes/smoke.*'table' is a required property"):
        wf.validate_config(bad, ROOT / "workflow" / "schemas" / "config.schema.yaml")


def test_campaign_list_names_every_calibration_campaign():
    res = subprocess.run([PFSPH, "campaign", "list"], capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 0, res.stderr
    lines = {line.split()[0]: line for line in res.stdout.splitlines() if line.strip()}
    for name, section in CONFIG["calibration"].items():
        assert name in lines and "snakemake" in lines[name] and " ".join(section["sizes"]) in lines[name], lines


def test_a_changed_setup_starts_afresh_beside_the_old_folder(tmp_path, monkeypatch):
    """pfsph.calibration.run: a folder that ran another setup moves to <case>.stale.<k>/; the same setup reuses it."""
    import types

    calls = []

    def run_case(size, name, work, table):
        calls.append(sorted(p.name for p in work.iterdir()))
        (work / "left.txt").write_text("x")
        table.append({"name": name, "value": 1.0, "cores": 1})

    fake = types.SimpleNamespace(SIZES=("smoke",), DECKS=(), run_case=run_case,
                                 cases=lambda size: {"a": {"steps": fake.steps}}, steps=10)
    monkeypatch.setitem(cal.CAMPAIGNS, "fake", "fake")
    monkeypatch.setattr(cal, "module", lambda name: fake)
    work, out = tmp_path / "fake" / "smoke" / "a", tmp_path / "record.json"
    rec = cal.run("fake", "smoke", "a", work, out)
    assert rec["rows"][0]["value"] == "1" and float(rec["rows"][0]["wall_s"]) >= 0
    assert rec["rows"][0]["campaign"] == "fake" and rec["rows"][0]["size"] == "smoke" and rec["rows"][0]["host"]
    cal.run("fake", "smoke", "a", work, out)  # the same setup: the same folder, its files kept
    assert "left.txt" in calls[-1] and not list(work.parent.glob("a.stale.*"))
    fake.steps = 20
    cal.run("fake", "smoke", "a", work, out)  # another setup: a fresh folder, the old one kept
    assert "left.txt" not in calls[-1]
    stale = work.parent / "a.stale.1"
    assert (stale / "left.txt").is_file() and json.loads((stale / "setup.json").read_text()) == {"steps": 10}
    assert json.loads((work / "setup.json").read_text()) == {"steps": 20}


def campaign(directory, *args, **popen):
    cmd = [PFSPH, "campaign", "calibration", "smoke", "--directory", str(directory), "--cores", "2", *args]
    if popen:
        return subprocess.Popen(cmd, cwd=ROOT, stdout=popen.pop("stdout"), stderr=subprocess.STDOUT, text=True,
                                start_new_session=True)
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=900, check=False)


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    """The calibration's smoke size, once, in a temporary folder."""
    directory = tmp_path_factory.mktemp("calibration")
    t0 = time.perf_counter()
    res = campaign(directory)
    assert res.returncode == 0, res.stdout[-4000:] + res.stderr[-4000:]
    return directory, time.perf_counter() - t0


def positional(path):
    """An extra table (curves, frames, profiles: rows without a unique name) as {row number: row}."""
    lines = Path(path).read_text().splitlines()
    return {k: dict(zip(lines[0].split(","), line.split(","))) for k, line in enumerate(lines[1:])} if lines else {}


@pytest.mark.slow
def test_smoke_reproduces_the_committed_smoke_tables(smoke_run):
    directory, seconds = smoke_run
    results = directory / CONFIG["results"]
    for name in CONFIG["calibration"]:
        spec = cal.tables(CONFIG, name, "smoke")
        for rel in (spec["table"], *spec["extra"].values()):
            assert (ROOT / "results" / rel).is_file(), f"{rel}: the committed smoke table (pfsph campaign calibration smoke)"
        ran = read_table(results / spec["table"])
        same_tables(ran, read_table(ROOT / "results" / spec["table"]), 1e-9)
        assert set(ran) >= set(cal.cases(name, "smoke")) or name in ("contact-angle", "low-angles"), name
        for row in ran.values():  # every row: its cost, its campaign and case
            assert row.get("wall_s") or row.get("wall_s_case"), (name, row["name"])
            assert row["cores"] and row["campaign"] == name and row["size"] == "smoke" and row["case"], (name, row)
        for rel in spec["extra"].values():
            same_tables(positional(results / rel), positional(ROOT / "results" / rel), 1e-9)
    print(f"calibration smoke: {seconds:.0f} s")


@pytest.mark.slow
def test_a_killed_calibration_resumes_without_running_finished_cases(tmp_path, smoke_run):
    """SIGTERM to the front door's process group once two cases have finished; the next start runs only the
    cases without a record, and the tables equal those of the uninterrupted campaign."""
    reference, _ = smoke_run
    out = open(tmp_path / "first.log", "w")
    proc = campaign(tmp_path, stdout=out)
    deadline = time.monotonic() + 300
    while len(list((tmp_path / CONFIG["runs"]).glob("*/smoke/*/record.json"))) < 2:
        assert proc.poll() is None and time.monotonic() < deadline, (tmp_path / "first.log").read_text()[-3000:]
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGTERM)
    assert proc.wait(timeout=60) != 0
    out.close()
    done = {p.parent.name for p in (tmp_path / CONFIG["runs"]).glob("*/smoke/*/record.json")}
    # a case that wrote its record as the signal came is incomplete to Snakemake, which removes the record
    assert 1 <= len(done) < sum(len(cal.cases(n, "smoke")) for n in cal.CAMPAIGNS)
    res = campaign(tmp_path)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    logs = sorted((tmp_path / ".snakemake" / "log").glob("*.snakemake.log"), key=lambda p: p.stat().st_mtime)
    again = {Path(o).parent.name for o in jobs_in_log(logs[-1].read_text()) if o.endswith("record.json")}
    assert again and not done & again, (done, again)
    for name in CONFIG["calibration"]:
        rel = cal.tables(CONFIG, name, "smoke")["table"]
        a, b = read_table(reference / CONFIG["results"] / rel), read_table(tmp_path / CONFIG["results"] / rel)
        resumed = {n for n, row in b.items() if row.get("resumed_from_step")}  # a film resumed from its restart file
        same_tables({n: a[n] for n in a if n not in resumed}, {n: b[n] for n in b if n not in resumed}, 1e-9)
        same_tables({n: a[n] for n in resumed}, {n: b[n] for n in resumed}, 0.05)


@pytest.mark.slow
def test_trailing_films_of_the_smoke_sliding_runs_reproduce_the_committed_table(tmp_path):
    """pfsph campaign trailing-films smoke: the inclined smoke's sliding runs, then the film each left
    (rule trailing_film), one row per run keyed by its physical parameters, as committed."""
    res = subprocess.run([PFSPH, "campaign", "trailing-films", "smoke", "--directory", str(tmp_path)], cwd=ROOT,
                         capture_output=True, text=True, timeout=600, check=False)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    ran = read_table(tmp_path / CONFIG["results"] / "films" / "trailing_films_smoke.csv")
    sliding = [r for r in wf.grid(CONFIG, "smoke") if r.campaign == "sliding"]
    assert set(ran) == {r.key for r in sliding}
    for row in ran.values():
        assert float(row["wall_s"]) > 0 and float(row["run_wall_s"]) > 0 and row["size"] == "smoke"
        assert row["dump"] == f"{row['name']}/sliding.dump"
    same_tables(ran, read_table(ROOT / "results" / "films" / "trailing_films_smoke.csv"), 1e-9)


def test_table_merge_replaces_only_the_rows_of_the_cases_run_again(tmp_path):
    """python -m pfsph.calibration table --merge: one case run again by hand into a table whose other cases have
    no record here keeps their rows, in place; without --merge the table is the records' alone."""
    old = tmp_path / "t.csv"
    cal.write_csv(old, [{"name": "a@1", "case": "a", "x": "1"}, {"name": "b@1", "case": "b", "x": "2"},
                        {"name": "b@2", "case": "b", "x": "3"}, {"name": "c@1", "case": "c", "x": "4"}])
    rec = tmp_path / "b.json"
    rec.write_text(json.dumps({"case": "b", "rows": [{"name": "b@1", "case": "b", "x": "20"}], "extra": {}}))
    res = subprocess.run([sys.executable, "-m", "pfsph.calibration", "table", "--merge", "--out", str(old), str(rec)],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert [(r["name"], r["x"]) for r in cal.ResultsTable(old).rows()] == [("a@1", "1"), ("b@1", "20"), ("c@1", "4")]
    cal.table([rec], old)
    assert [r["name"] for r in cal.ResultsTable(old).rows()] == ["b@1"]


@pytest.mark.slow
def test_a_film_case_killed_mid_run_resumes_from_its_restart_file(tmp_path):
    """The film map's case through pfsph.run.run_resumable: SIGTERM once the first restart file is written,
    then the same command again goes on from the newest restart file (attempts 2) and gives the row of an
    uninterrupted run (5 %: the neighbour lists are rebuilt at the restart)."""
    case = "ssf0.06_T0.5"

    def command(work):
        return [sys.executable, "-m", "pfsph.calibration", "run", "film-map", "smoke", case, "--workdir", str(work),
                "--json", str(work / "record.json"), "--inputs", str(ROOT / "inputs")]

    whole = tmp_path / "whole"
    assert subprocess.run(command(whole), capture_output=True, text=True, timeout=300).returncode == 0
    reference = json.loads((whole / "record.json").read_text())["rows"][0]
    for trial in range(3):  # the smoke film runs 1200 steps in about 1.5 s: the kill can come too late
        work = tmp_path / f"killed{trial}"
        proc = subprocess.Popen(command(work), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)
        while proc.poll() is None and not list(work.glob("film.*.restart")):
            time.sleep(0.002)
        time.sleep(0.1)  # a restart file cut short by the kill is skipped for the one before (here: none)
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)
            assert proc.wait(timeout=60) != 0
            break
    else:
        pytest.skip("the smoke film finished before the kill in 3 trials")
    assert not (work / "record.json").exists()
    res = subprocess.run(command(work), capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    row = json.loads((work / "record.json").read_text())["rows"][0]
    assert int(row["attempts"]) == 2 and int(row["resumed_from_step"]) >= 400, row
    same_tables({case: reference}, {case: row}, 0.05)
