"""The Snakemake campaigns of section 4 (workflow/, config/config.yaml, profiles/).

* the dry-run grid of each size has the expected jobs; an unknown size or a bad grid is an error;
* the smoke campaign runs locally: one CSV row per run, with its cost, and the figures;
* a campaign killed mid-way (SIGTERM, SIGKILL) and started again gives the same tables and repeats no
  finished run: from Snakemake's own records (its metadata and its log of the resumed invocation);
* the Slurm profile runs the smoke campaign on a real single-node Slurm (cluster/slurm-local.sh);
  skipped only where slurmctld cannot start, with the reason, and never where PFSPH_REQUIRE_SLURM=1 (CI).

Every campaign runs in a temporary folder (snakemake --directory), never in the checkout's results/.
"""

from __future__ import annotations

import copy
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pfsph import workflow as wf
from pfsph.params import NUMBER_DENSITY, S_SF_FOR_PAPER_THETA
from pfsph.errors import ParameterError
from snakemake_records import (SNAKEFILE, jobs_in_log, job_stats, metadata, read_table, recorded, same_tables,
                               snakemake)

ROOT = Path(__file__).resolve().parents[2]
CONFIG = wf.load_config(ROOT / "config" / "config.yaml")
#: the folders of the section-4 campaigns, <runs>/inclined and <results>/inclined (one convention for all)
RUNS = Path(CONFIG["runs"]) / "inclined"
RESULTS = Path(CONFIG["results"]) / "inclined"
def expected_jobs(size):
    """Jobs of a size's campaign, counted from config/config.yaml independently of the workflow."""
    sc = CONFIG["sizes"][size]
    c, s = sc["critical"], sc["sliding"]
    n_crit = len(c["radius"]) * len(c["theta0"])
    n_slide = len(s["radius"]) * len(s["theta0"]) * len(s["alpha"]) * len(s["mu"])
    return {"scene": len(c["radius"]) + len(s["radius"]), "run_critical": n_crit, "analyze_critical": n_crit,
            "run_sliding": n_slide, "analyze_sliding": n_slide, "table": 2, "figure": 2,
            "figure_throughput": 1, "all": 1}


def run_records(workdir, size="smoke"):
    return sorted((Path(workdir) / RUNS / size).glob("*/*/run.json"))


# ----------------------------------------------------------------------------- grid


@pytest.mark.slow
@pytest.mark.parametrize("size", ["smoke", "laptop", "paper", "resolution"])
def test_dry_run_has_the_grid(tmp_path, size):
    res = snakemake(tmp_path, "--dry-run", "--quiet", "rules", size=size)
    assert res.returncode == 0, res.stdout + res.stderr
    stats = job_stats(res.stdout + res.stderr)
    expected = expected_jobs(size)
    expected["total"] = sum(expected.values())
    assert stats == expected
    if size == "paper":  # section 4.2: 81 Bo sin(alpha) per theta0 (9 radii x 9 inclinations), 3 viscosities
        assert stats["run_sliding"] == 81 * 3 * 3


@pytest.mark.slow
def test_unknown_size_is_an_error(tmp_path):
    res = snakemake(tmp_path, "--dry-run", size="huge")
    assert res.returncode != 0
    assert "unknown campaign size 'huge'" in res.stdout + res.stderr
    cli = subprocess.run([sys.executable, "-m", "pfsph.cli", "campaign", "inclined", "huge", "-n"],
                         capture_output=True, text=True, cwd=ROOT, check=False)
    assert cli.returncode == 2 and cli.stderr.startswith("error: unknown campaign size 'huge'"), cli.stderr


@pytest.mark.parametrize("campaign, key, value, message", [
    ("sliding", "alpha", [-10], r"alpha must lie in \[0, 90\]"),
    ("sliding", "alpha", [95], r"alpha must lie in \[0, 90\]"),
    ("sliding", "alpha", ["steep"], "alpha must be a number"),
    ("critical", "theta0", [40], "no calibrated s_sf for theta0 = 40"),
    ("sliding", "mu", [0], "mu must be > 0"),
    ("critical", "radius", [-1], "radius must be > 0"),
])
def test_bad_grid_is_an_error(campaign, key, value, message):
    config = copy.deepcopy(CONFIG)
    config["sizes"]["smoke"][campaign][key] = value
    with pytest.raises(ParameterError, match=message):
        wf.grid(config, "smoke")


def test_theta0_maps_to_the_calibrated_s_sf():
    runs = wf.grid(CONFIG, "paper", "sliding")
    assert {(r.theta0, r.s_sf) for r in runs} == set(S_SF_FOR_PAPER_THETA.items())
    assert runs[0].key == "R1.77_ssf0.06_a10_mu0.01"


def test_resolution_size_scales_gravity_and_stages_with_the_radius():
    """size resolution: g ~ R^-2 keeps Bo' (eq. 27) of its reference radius, stage lengths ~ R^2."""
    from pfsph.analysis.dimensionless import bond_number_prime

    c = wf.run_config(CONFIG, "resolution", "sliding")
    ref, big = wf.run_vars(c, 2.0), wf.run_vars(c, 3.0)
    assert ref == c["vars"]  # the reference radius runs the size's own numbers
    assert big["g"] == pytest.approx(ref["g"] * (2.0 / 3.0) ** 2, rel=1e-5)
    assert big["steps"] == round(ref["steps"] * 2.25) and isinstance(big["steps"], int)
    assert big["mu"] == ref["mu"] and big["eq"] == ref["eq"]  # not named: unchanged
    assert (bond_number_prime(NUMBER_DENSITY, big["g"], 3.0, 0.25, 90) ==
            pytest.approx(bond_number_prime(NUMBER_DENSITY, ref["g"], 2.0, 0.25, 90), rel=1e-5))
    assert wf.run_steps(c, 3.0) > wf.run_steps(c, 2.0) == wf.run_steps(c)
    crit = wf.run_config(CONFIG, "resolution", "critical")
    small = wf.run_vars(crit, 1.5)
    assert small["dalpha"] == pytest.approx(1.0 * (2.5 / 1.5) ** 2, rel=1e-5)  # float stays float
    assert small["onset"] == pytest.approx(0.25 * 1.5 / 2.5)
    assert wf.run_vars(wf.run_config(CONFIG, "laptop", "sliding"), 3.0) == CONFIG["sizes"]["laptop"]["sliding"]["vars"]


@pytest.mark.parametrize("spec, message", [
    ({"radius": 2, "vars": {"nothere": 1}}, "names 'nothere', which is not among the vars"),
    ({"radius": 2, "vars": {"s_sf": 1}}, "var 's_sf' must be a number to scale"),
    ({"radius": 2, "vars": {"g": "two"}}, "the exponent of 'g' must be a number"),
    ({"radius": 0, "vars": {"g": -2}}, "reference radius must be > 0"),
    ({"vars": {"g": -2}}, "scale_with_radius must be"),
])
def test_bad_scale_with_radius_is_an_error(spec, message):
    c = {**wf.run_config(CONFIG, "laptop", "sliding"), "scale_with_radius": spec}
    with pytest.raises(ParameterError, match=message):
        wf.run_vars(c, 3.0)


@pytest.mark.slow
def test_dry_run_passes_the_scaled_variables(tmp_path):
    res = snakemake(tmp_path, "--dry-run", "--printshellcmds", size="resolution")
    assert res.returncode == 0, res.stdout + res.stderr
    out = res.stdout + res.stderr
    line = next(x for x in out.splitlines() if "run_deck.py" in x and "sliding/R3_" in x)
    assert "--var g '0.000151867'" in line and "--var steps '54000'" in line
    assert "--g 0.000151867" in next(x for x in out.splitlines() if "analyze sliding" in x and "sliding/R3_" in x)


def test_estimate_states_core_hours():
    est = wf.estimate(CONFIG, "paper")
    assert est["campaigns"]["sliding"]["runs"] == 729
    assert est["core_hours"] > est["campaigns"]["sliding"]["core_hours"] > 100
    laptop = wf.estimate(CONFIG, "laptop")
    assert laptop["core_hours"] <= 4.0  # 2 h on 2 cores
    cli = subprocess.run([sys.executable, "-m", "pfsph.cli", "campaign", "estimate", "--size", "paper"],
                         capture_output=True, text=True, cwd=ROOT, check=False)
    assert cli.returncode == 0, cli.stderr
    assert re.search(r"paper in all: [0-9.]+ core-hours", cli.stdout)


# ----------------------------------------------------------------------------- running


@pytest.fixture(scope="module")
def smoke_local(tmp_path_factory):
    """The smoke campaign, uninterrupted, on the local profile."""
    workdir = tmp_path_factory.mktemp("smoke-local")
    t0 = time.perf_counter()
    res = snakemake(workdir)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    return workdir, time.perf_counter() - t0


def check_smoke_results(workdir):
    results = Path(workdir) / RESULTS
    for campaign in wf.CAMPAIGNS:
        table = read_table(results / f"{campaign}_smoke.csv")
        assert set(table) == {r.name for r in wf.grid(CONFIG, "smoke", campaign)}
        for row in table.values():
            for cost in ("particles", "steps", "wall_s", "cores"):
                assert float(row[cost]) > 0, (row["name"], cost)
        assert (results / "figures" / f"{campaign}_smoke.png").stat().st_size > 0
    assert (results / "figures" / "throughput_smoke.png").stat().st_size > 0


@pytest.mark.slow
def test_smoke_campaign_runs_locally(smoke_local):
    workdir, seconds = smoke_local
    check_smoke_results(workdir)
    assert seconds < 120
    log = next(p for p in run_records(workdir) if "sliding" in str(p)).parent / "run.log"
    assert "progress: step" in log.read_text()  # each run's progress in its log
    again = snakemake(workdir)  # finished: nothing to do
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL], ids=["SIGTERM", "SIGKILL"])
def test_killed_campaign_resumes_without_repeating_runs(tmp_path, smoke_local, sig):
    """The whole campaign is killed (its process group: Snakemake, the job scripts, LAMMPS) once one run
    has finished and another has written a restart file; SIGTERM as a scheduler or `timeout` sends it,
    SIGKILL as a crash.  (SIGTERM to Snakemake alone makes it finish its running jobs and stop.)"""
    runs_dir = tmp_path / RUNS / "smoke"
    glob = {c: CONFIG["campaigns"][c]["restart_glob"] for c in wf.CAMPAIGNS}

    def state():
        done = [p for p in run_records(tmp_path) if recorded(tmp_path, p.relative_to(tmp_path))]
        restarted = [d for d in runs_dir.glob("*/R*")
                     if not (d / "run.json").exists() and any(d.glob(glob[d.parent.name]))]
        return done, restarted

    with open(tmp_path / "first.out", "w") as out:
        proc = snakemake(tmp_path, stdout=out, start_new_session=True)
        deadline = time.time() + 120
        while proc.poll() is None and time.time() < deadline:
            if all(state()):  # at once, whatever Snakemake is doing (pfsph.workflow.make_sigterm_safe)
                break
            time.sleep(0.05)
        assert proc.poll() is None, "the campaign ended before it could be killed mid-way"
        os.killpg(proc.pid, sig)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)  # to clean up: the test has failed
            proc.wait(timeout=30)
            pytest.fail(f"the campaign still ran 20 s after {sig.name}")
    time.sleep(0.5)
    # no job of the killed campaign runs on (their command lines name the campaign's folder)
    survivors = subprocess.run(["pgrep", "-af", str(tmp_path)], capture_output=True, text=True).stdout.splitlines()
    assert not survivors, f"processes of the killed campaign still run: {survivors}"
    done, with_restart = state()  # what had finished, and what had a restart file, when it died
    assert done and with_restart
    before = {p: (p.stat().st_mtime_ns, metadata(tmp_path, p.relative_to(tmp_path))) for p in done}

    if any((tmp_path / ".snakemake" / "locks").glob("*")):  # a crashed Snakemake leaves its lock behind
        subprocess.run([sys.executable, "-m", "snakemake", "--snakefile", str(SNAKEFILE), "--directory",
                        str(tmp_path), "--unlock", "--config", "size=smoke"], capture_output=True, check=True)
    logs_before = set((tmp_path / ".snakemake" / "log").glob("*.log"))
    res = snakemake(tmp_path)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    check_smoke_results(tmp_path)

    # Snakemake's records: the resumed invocation ran none of the finished runs ...
    (resumed_log,) = set((tmp_path / ".snakemake" / "log").glob("*.log")) - logs_before
    ran = jobs_in_log(resumed_log.read_text())
    for path in before:
        assert str(path.relative_to(tmp_path)) not in ran
    assert any(o.endswith("run.json") for o in ran), "the unfinished runs must run again"
    # ... and left their outputs and their metadata as they were
    for path, (mtime, meta) in before.items():
        assert path.stat().st_mtime_ns == mtime
        assert metadata(tmp_path, path.relative_to(tmp_path)) == meta
    # a killed run that had written a restart file went on from it, not from the start
    for d in with_restart:
        record = json.loads((d / "run.json").read_text())
        if not record["resumed_from_step"]:
            # the kill can land while LAMMPS writes the restart file: then the resume tries that file,
            # LAMMPS refuses it, and the run starts again from scratch (pfsph.run.run_resumable); that
            # failed try is kept as failed.<log>, and nothing else may make a run start from scratch
            failed = sorted(d.glob("failed.*"))
            assert failed, f"{d.name} started again from scratch although it had a restart file: {record}"
            assert "ERROR" in failed[0].read_text(errors="replace"), failed[0]
            continue
        # its cost counts the killed attempt too: the steps and the time it ran before it was killed
        (killed, *_) = record["earlier_attempts"]
        assert killed["attempt"] == 1 and killed["steps_run"] > 0 and killed["wall_s"] > 0, record
        assert record["wall_s"] == pytest.approx(record["wall_s_last_attempt"] + sum(
            c["wall_s"] for c in record["earlier_attempts"]), abs=2e-3)
        assert record["steps_run"] > record["steps"] - record["resumed_from_step"]

    # the same tables as the uninterrupted campaign; a run resumed from a restart file is not bitwise
    # the same (the neighbour lists are rebuilt), so its measurements agree to a tolerance
    reference, _ = smoke_local
    for campaign in wf.CAMPAIGNS:
        a = read_table(Path(reference) / RESULTS / f"{campaign}_smoke.csv")
        b = read_table(tmp_path / RESULTS / f"{campaign}_smoke.csv")
        resumed = {n for n, row in b.items() if row.get("resumed_from_step")}
        same_tables({n: a[n] for n in a if n not in resumed}, {n: b[n] for n in b if n not in resumed}, 1e-9)
        same_tables({n: a[n] for n in resumed}, {n: b[n] for n in resumed}, 0.05)


# ----------------------------------------------------------------------------- Slurm


@pytest.fixture(scope="module")
def local_slurm():
    """A single-node Slurm on localhost (cluster/slurm-local.sh), or a skip with the reason; in CI
    (PFSPH_REQUIRE_SLURM=1) a failure instead of a skip."""
    required = os.environ.get("PFSPH_REQUIRE_SLURM") == "1"

    def unavailable(reason):
        if required:
            pytest.fail(f"PFSPH_REQUIRE_SLURM=1 but Slurm is unavailable: {reason}")
        pytest.skip(f"no local Slurm: {reason}")

    if os.geteuid() != 0:
        unavailable("cluster/slurm-local.sh starts munged, slurmctld and slurmd as root, and this is not root")
    if not shutil.which("slurmctld") and not shutil.which("apt-get"):
        unavailable("slurmctld is not installed (Debian: apt-get install slurm-wlm munge)")
    script = str(ROOT / "cluster" / "slurm-local.sh")
    was_up = shutil.which("sinfo") and subprocess.run(["sinfo", "-h"], capture_output=True).returncode == 0
    res = subprocess.run([script, "start"], capture_output=True, text=True, timeout=300, check=False)
    if res.returncode != 0:
        unavailable(f"slurmctld did not start: {res.stderr.strip() or res.stdout.strip()}")
    print(res.stdout.strip())
    yield
    if not was_up:  # leave the machine as it was
        subprocess.run([script, "stop"], capture_output=True, timeout=60, check=False)


@pytest.mark.slow
def test_slurm_profile_runs_the_smoke_campaign(tmp_path, local_slurm, smoke_local):
    res = snakemake(tmp_path, "--slurm-init-seconds-before-status-checks", "1",
                    "--seconds-between-status-checks", "2", profile="slurm", timeout=240)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    check_smoke_results(tmp_path)
    # every run was a Slurm job
    for record in run_records(tmp_path):
        assert json.loads(record.read_text())["slurm_job_id"], record
    reference, _ = smoke_local
    for campaign in wf.CAMPAIGNS:
        same_tables(read_table(Path(reference) / RESULTS / f"{campaign}_smoke.csv"),
                    read_table(tmp_path / RESULTS / f"{campaign}_smoke.csv"), 1e-9)


def test_a_rerun_with_another_setup_does_not_resume_the_old_restart_files(tmp_path):
    """pfsph.run.setup_id changes with the deck, a -var or the data file's content; retire_stale moves what
    the attempts of another setup left into stale.<k>/ (nothing is deleted) and leaves a folder of the same
    setup, or of attempts recorded before setups were, alone."""
    from pfsph import run as rd

    deck, data = tmp_path / "deck.lmp", tmp_path / "scene.data"
    deck.write_text("run 100\n")
    data.write_text("1 atoms\n")
    base = rd.setup_id(deck, {"data": str(data), "g": "0.001"})
    assert base == rd.setup_id(deck, {"g": "0.001", "data": str(data)})
    assert base != rd.setup_id(deck, {"data": str(data), "g": "0.002"})
    data.write_text("2 atoms\n")
    assert base != rd.setup_id(deck, {"data": str(data), "g": "0.001"})
    deck.write_text("run 200\n")
    assert rd.setup_id(deck, {"g": "0.001"}) != rd.setup_id(tmp_path / "scene.data", {"g": "0.001"})

    run = tmp_path / "run"
    run.mkdir()
    (run / "attempts.jsonl").write_text(json.dumps({"attempt": 1, "log": "log.lammps", "setup": "aaaa"}) + "\n")
    for name in ("log.lammps", "sliding.4000.restart", "sliding.dump", "log.from4000.lammps", "run.log"):
        (run / name).write_text(name)
    assert rd.retire_stale(run, "aaaa", keep={"run.log"}) is None  # the same setup: resume as before
    stale = rd.retire_stale(run, "bbbb", keep={"run.log"})
    assert stale == run / "stale.1"
    assert sorted(p.name for p in run.iterdir()) == ["run.log", "stale.1"]
    assert (stale / "sliding.4000.restart").read_text() == "sliding.4000.restart"
    assert rd.restart_files(run, "sliding.*.restart") == []
    assert rd.retire_stale(run, "bbbb") is None  # no attempts left in the folder
    (run / "attempts.jsonl").write_text(json.dumps({"attempt": 1, "log": "log.lammps"}) + "\n")
    assert rd.retire_stale(run, "cccc") is None  # recorded before setups were: resumed as before
    (run / "attempts.jsonl").write_text(json.dumps({"attempt": 1, "setup": "dddd"}) + "\n")
    assert rd.retire_stale(run, "cccc") == run / "stale.2"


def test_cost_of_a_run_counts_its_killed_attempts(tmp_path):
    """pfsph.run.earlier_attempts: a killed attempt's time (its start to its log's last line) and steps; one
    from scratch that a later attempt overwrote is read from the log the later attempt set aside."""
    from pfsph import run as run_deck

    def thermo(first, last):
        rows = "\n".join(f"{s:8d}   {s * 0.05:.3f}" for s in range(first, last + 1, 100))
        return f"   Step          Time\n{rows}\n"

    start = time.time() - 100.0
    entries = [{"attempt": 1, "start": start, "log": "log.lammps"},
               {"attempt": 2, "start": start + 40.0, "log": "log.lammps"},
               {"attempt": 3, "start": start + 80.0, "log": "log.from800.lammps"}]
    (tmp_path / "attempts.jsonl").write_text("".join(json.dumps(e) + "\n" for e in entries))
    (tmp_path / "killed.1.log.lammps").write_text(thermo(0, 300))
    (tmp_path / "log.lammps").write_text(thermo(0, 900))
    os.utime(tmp_path / "killed.1.log.lammps", (start + 30.0, start + 30.0))
    os.utime(tmp_path / "log.lammps", (start + 75.0, start + 75.0))
    before = run_deck.earlier_attempts(tmp_path, 3)
    assert [(c["attempt"], c["steps_run"]) for c in before] == [(1, 300), (2, 900)]
    assert [c["wall_s"] for c in before] == [pytest.approx(30.0, abs=0.01), pytest.approx(35.0, abs=0.01)]
    assert run_deck.earlier_attempts(tmp_path, 1) == []


# ----------------------------------------------------------------------------- the schema of the configuration

SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


def test_the_configuration_fits_its_schema():
    wf.validate_config(CONFIG, SCHEMA)  # load_config validated it already; once more, on its own


@pytest.mark.parametrize("where, value, message", [
    (("sizes", "smoke", "critical", "radius"), ["big"], "sizes/smoke/critical/radius/0: 'big' is not of type 'number'"),
    (("sizes", "smoke", "sliding", "ranks"), 0, "sizes/smoke/sliding/ranks: 0 is less than the minimum of 1"),
    (("campaigns", "critical", "deck"), "critical_drop", "campaigns/critical/deck: 'critical_drop' does not match"),
    (("prewetted", "walls", "paper", "params"), "literal", "prewetted/walls/paper/params: 'literal' is not one of"),
    (("rough", "sizes", "smoke", "box"), [8], "rough/sizes/smoke/box: [8] is too short"),
    (("throughput", "speed"), 1.0, "throughput: Additional properties are not allowed ('speed' was unexpected)"),
])
def test_the_schema_names_the_bad_value(where, value, message):
    config = copy.deepcopy(CONFIG)
    node = config
    for key in where[:-1]:
        node = node[key]
    node[where[-1]] = value
    with pytest.raises(ParameterError) as err:
        wf.validate_config(config, SCHEMA)
    assert message in str(err.value)


@pytest.mark.slow
def test_the_snakefile_validates_the_configuration(tmp_path):
    res = snakemake(tmp_path, "-n", size="Smoke!")
    assert res.returncode != 0 and "does not match" in res.stdout + res.stderr, res.stdout[-2000:] + res.stderr[-2000:]


#: the lint that workflow/README.md ("snakemake --lint") justifies; any other is a finding
JUSTIFIED_LINT = ("Specify a conda environment or container for each rule",
                  "Shell command directly uses variable PY from outside of the rule",
                  "Shell command directly uses variable SCRIPTS from outside of the rule",
                  "Shell command directly uses variable PFSPH from outside of the rule",
                  "Mixed rules and functions in same snakefile")


@pytest.mark.slow
def test_lint_reports_only_what_the_readme_justifies(tmp_path):
    res = subprocess.run([sys.executable, "-m", "snakemake", "--lint", "--snakefile", str(SNAKEFILE), "--directory",
                          str(tmp_path), "--config", "size=smoke"], capture_output=True, text=True, timeout=300)
    found = {line.strip()[2:].rstrip(".:") for line in (res.stdout + res.stderr).splitlines()
             if line.strip().startswith("* ")}
    assert found, "snakemake --lint printed no lint at all: is this still Snakemake's lint?"
    assert found <= set(JUSTIFIED_LINT), sorted(found - set(JUSTIFIED_LINT))
