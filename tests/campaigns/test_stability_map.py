"""The stability map (pfsph.calibration.stability_map): its grid, its classification and its smoke size.

* the sessile deck exposes fix pfsph/dt's factors as -var knobs whose defaults are the fix's own (and the deck's
  dtmax 0.1), so the default run is unchanged;
* the laptop grid covers the knobs of the map (time-step factor x acoustic limit, s_sf x wall model, and the
  lines in mu, R, S and the cohesion normalisation);
* the point classifier applies the stated tolerances (angle, leak) on top of the log's rules;
* the smoke size runs two points of the time-step plane: f = 1 is stable, f = 8 without the acoustic limit fails
  and fix pfsph/density stops it at run time (about 30 s);
* two silent failures of the map (the drop lifted off the wall by a lowered vdW scale, cohesion each with the
  calibrated set) are warned by the deck and its include file and so classified inaccurate, at smoke size;
* the committed laptop table (results/stability/map_laptop.csv) is what docs/stability.md says it is.
"""

from __future__ import annotations

import re

import pytest

from conftest import REPO

from pfsph.campaign import ResultsTable
from pfsph.params import spacing
from pfsph.lammps_log import scan_log
from pfsph.stability import FAILED, INACCURATE, STABLE


def _driver():
    from pfsph.calibration import stability_map

    return stability_map


def test_deck_exposes_the_time_step_factors_with_the_fix_defaults():
    deck = (REPO / "inputs" / "sessile_drop.lmp").read_text()
    assert "fix             dt fluid pfsph/dt cv ${cv} ca ${ca} cmu ${cmu} cs ${cs} dtmax ${dtmax}" in deck
    defaults = dict(re.findall(r"^variable (cv|ca|cmu|cs|dtmax)\s+index\s+(\S+)", deck, flags=re.M))
    # lammps-package/doc/fix_pfsph_dt.rst, "Default": cv = ca = cs = 0.25, cmu = 1; the deck's own dtmax 0.1
    assert {k: float(v) for k, v in defaults.items()} == {"cv": 0.25, "ca": 0.25, "cmu": 1.0, "cs": 0.25,
                                                          "dtmax": 0.1}
    assert _driver().DT == {"cv": 0.25, "ca": 0.25, "cmu": 1.0, "cs": 0.25, "dtmax": 0.1}


def test_laptop_grid_covers_the_knobs():
    d = _driver()
    grid = d.points("laptop")
    names = [p["name"] for p in grid]
    assert len(names) == len(set(names))
    by = {}
    for p in grid:
        by.setdefault(p["plane"], []).append(p)
    dt = {(p["dt_factor"], p["acoustic"]) for p in by["dt"]}
    assert {f for f, _ in dt} >= {1.0, 2.0, 4.0, 8.0} and {a for _, a in dt} == {0, 1, 2}
    assert len(dt) == len(by["dt"]) == 25
    off = next(p for p in by["dt"] if p["dt_factor"] == 8.0 and p["acoustic"] == 0)
    assert (off["cv"], off["ca"], off["dtmax"], off["cs"]) == (2.0, 2.0, 0.8, d.ACOUSTIC_OFF)
    assert next(p for p in by["dt"] if p["dt_factor"] == 8.0 and p["acoustic"] == 2)["cs"] == 2.0
    assert {(p["s_sf"], p["summed_wall"]) for p in by["wall"]} == {(s, w) for s in (0.01, 0.03, 0.06, 0.08, 0.1, 0.12,
                                                                                     0.15, 0.2) for w in (0, 1)}
    assert min(p["mu"] for p in by["mu"]) == 0.001 and max(p["mu"] for p in by["mu"]) == 0.1
    assert sorted(p["R"] for p in by["R"]) == [1.0, 1.25, 1.75, 2.0]
    assert sorted(p["S_ratio"] for p in by["S"]) == [0.8, 0.9, 1.1, 1.2]
    assert {p["cohesion_each"] for p in by["cohesion"]} == {1}
    # outside its own plane every point is the baseline: R = 1.5 h, s_sf = 0.06, the calibrated set
    base = d.points("smoke")[0]
    assert (base["R"], base["s_sf"], base["wall"], base["mu"], base["cohesion"], base["S_ratio"]) == (
        1.5, 0.06, "constant", 1.0, "shared", 1.0)


def test_point_classifier_applies_the_stated_tolerances():
    d = _driver()
    log = [REPO / "inputs" / "log.15Dec26.sessile_drop.g++.1"]  # a complete run, stable by its log
    ref = d.reference_theta(0.06)
    assert ref == pytest.approx(64.3)
    assert d.reference_theta(0.1) is None
    assert d.classify_point(log, [], 0, ref + 9.9, 0, 0.06, None).status == STABLE
    far = d.classify_point(log, [], 0, ref - 10.1, 0, 0.06, None)
    assert far.status == INACCURATE and "from the reference 64.3" in far.reason
    assert d.classify_point(log, [], 0, None, 0, 0.06, None).status == INACCURATE  # no angle measured
    leak = d.classify_point(log, [], 0, ref, 1, 0.06, None)
    assert leak.status == INACCURATE and leak.reason.startswith("leak: 1 fluid particle(s) more than 0.2 h")
    assert d.classify_point(log, [], 0, 20.0, 0, 0.1, None).status == STABLE  # no calibrated angle at 0.1
    assert d.classify_point(log, [], 1, ref, 0, 0.06, None).status == FAILED
    assert d.classify_point(log, [], 0, ref, 0, 0.06, 10 ** 6).status == FAILED  # cut short
    text = "WARNING: Fix pfsph/check: atom 9 of group fluid is 0.4 below the top of wall group wall"
    assert d.detected_by([], [text]) == ("check-warning", text)
    err = "ERROR: Fix pfsph/density: van der Waals EOS is singular for atom 5 at step 2"
    assert d.detected_by([], [text, err])[0] == "density"
    assert d.detected_by(log, []) == ("", "")


@pytest.mark.slow
def test_smoke_runs_one_stable_and_one_failed_point(tmp_path):
    """f = 1 with the acoustic limit is stable; f = 8 without it fails at once, stopped at run time."""
    d = _driver()
    table = ResultsTable(tmp_path / "map_smoke.csv")
    stable, failed = d.points("smoke")
    row = d.run_one("smoke", stable, table, tmp_path / "runs" / stable["name"])
    assert row["stability"] == STABLE, row["stability_reason"]
    assert abs(row["theta_cap"] - row["theta_ref"]) <= row["theta_tol"] and row["leak_deep"] == 0
    assert row["last_step"] == d.steps("smoke") and row["detected_by"] == "-"
    assert 0 < row["dt_min"] <= row["dt_max"] <= stable["dtmax"] and row["core_s"] > 0
    row = d.run_one("smoke", failed, table, tmp_path / "runs" / failed["name"])
    assert row["stability"] == FAILED
    assert row["detected_by"] in ("density", "check"), row["stability_reason"]
    assert row["run_time_message"].startswith("ERROR: Fix pfsph/")
    assert row["last_step"] < d.steps("smoke")
    rows = table.rows()
    assert [r["stability"] for r in rows] == [STABLE, FAILED]
    assert all(r["theta_tol"] == "10" and r["leak_tol"] == "0" and float(r["core_s"]) > 0 for r in rows)


@pytest.mark.slow
def test_silent_failures_of_the_map_are_warned_at_smoke_size(tmp_path):
    """Two of the map's silent failures now print a WARNING and are classified inaccurate by it: the vdW scale
    at 0.8 S lifts the drop off the wall (measured 0.82 h; in contact 0.1-0.2 h), and cohesion each with the
    calibrated set. The baseline point prints neither."""
    d = _driver()
    laptop = {p["name"]: p for p in d.points("laptop")}
    table = ResultsTable(tmp_path / "map_smoke.csv")
    baseline = d.run_one("smoke", d.points("smoke")[0], table, tmp_path / "runs" / d.points("smoke")[0]["name"])
    warned = scan_log(tmp_path / "runs" / baseline["name"] / "log.lammps").warnings
    assert not [w for w in warned if "drop off the wall" in w or "WARNING: cohesion" in w], warned
    lifted = d.run_one("smoke", laptop["S0.8"], table, tmp_path / "runs" / "S0.8")
    assert lifted["stability"] == INACCURATE and lifted["detected_by"] == "deck-warning"
    assert re.match(r"WARNING: drop off the wall at s_sf = 0.06, step \d+: its lowest particle is 0\.[5-9]\d* h",
                    lifted["run_time_message"]), lifted["run_time_message"]
    each = d.run_one("smoke", laptop["cohesion-each-ssf0.06"], table, tmp_path / "runs" / "cohesion-each-ssf0.06")
    assert each["stability"] == INACCURATE and each["detected_by"] == "deck-warning"
    assert each["run_time_message"].startswith("WARNING: cohesion each with the calibrated set")


def test_plot_stability_draws_the_rows_it_is_given(tmp_path):
    """`pfsph plot stability --where COLUMN=VALUE`: only matching rows (any of the conditions) are drawn."""
    import json

    from pfsph import cli

    table = ResultsTable(tmp_path / "map.csv")
    for name, plane, f, a, c in [("dt-f1-ac1", "dt", 1, 1, STABLE), ("dt-f8-ac0", "dt", 8, 0, FAILED),
                                 ("mu0.001", "mu", 1, 1, INACCURATE), ("wall-x", "wall", 1, 1, "")]:
        table.append({"name": name, "plane": plane, "dt_factor": f, "acoustic": a, "stability": c})
    out, js = tmp_path / "map.png", tmp_path / "map.json"
    args = ["plot", "stability", str(table.path), "--x", "dt_factor", "--y", "acoustic", "--out", str(out),
            "--json", str(js), "--title", "a title"]
    assert cli.main(args + ["--where", "plane=dt"]) == 0 and out.stat().st_size > 0
    assert json.loads(js.read_text())["classes"] == {STABLE: 1, FAILED: 1}
    assert cli.main(args + ["--where", "plane=mu", "--where", "name=dt-f1-ac1"]) == 0
    assert json.loads(js.read_text())["classes"] == {STABLE: 1, INACCURATE: 1}
    assert cli.main(args + ["--where", "plane=wall"]) == 2  # no classified row left
    assert cli.main(args + ["--where", "planes=dt"]) == 2  # no such column
    assert cli.main(args + ["--where", "plane"]) == 2


def test_committed_laptop_table_is_what_the_docs_say():
    """results/stability/map_laptop.csv: the classes and detectors quoted in docs/stability.md."""
    rows = {r["name"]: r for r in ResultsTable(REPO / "results" / "stability" / "map_laptop.csv").rows()}
    d = _driver()
    assert set(rows) == {p["name"] for p in d.points("laptop")}
    cls = {n: (r["stability"], r["detected_by"]) for n, r in rows.items()}
    # time step: the acoustic limit at 0.25 keeps f = 1 ... 8 stable; without it f >= 5 fails, scaled cs >= 2.5 fails,
    # each stopped by fix pfsph/density at step 1-3
    for f in ("1", "1.5", "2", "3", "4", "6", "8"):
        assert cls[f"dt-f{f}-ac1"] == (STABLE, "-") and cls[f"dt-f{f}-ac2"] == (STABLE, "-")
    for f in ("1", "1.5", "2", "3", "4"):
        assert cls[f"dt-f{f}-ac0"] == (STABLE, "-")
        row = rows[f"dt-f{f}-ac0"]  # dt = dtmax at every thermo row: eqs. 20-22 never bound
        assert float(row["dt_min"]) == float(row["dt_max"]) == pytest.approx(0.1 * float(f), rel=1e-6)
    for name in ("dt-f5-ac0", "dt-f6-ac0", "dt-f8-ac0", "dt-f10-ac2", "dt-f12-ac2", "dt-f16-ac2"):
        assert cls[name] == (FAILED, "density")
        assert re.search(r"EOS is singular for atom \d+ at step [123]:", rows[name]["run_time_message"])
    # the wall plane: constant tight to 0.06, warned from 0.08; summed wrong and silent at 0.01-0.06
    for s in ("0.01", "0.03", "0.06"):
        assert cls[f"wall-constant-ssf{s}"] == (STABLE, "-")
        assert cls[f"wall-summed-ssf{s}"] == (INACCURATE, "classifier")
    for s in ("0.08", "0.1", "0.12", "0.15", "0.2"):
        assert cls[f"wall-constant-ssf{s}"] == (INACCURATE, "check-warning")
    assert cls["wall-summed-ssf0.08"] == cls["wall-summed-ssf0.1"] == (STABLE, "-")  # no reference angle there
    assert float(rows["wall-summed-ssf0.1"]["theta_cap"]) < 5.0
    # the lines
    for m in ("0.1", "0.03", "0.01", "0.003", "0.001"):
        assert cls[f"mu{m}"] == (INACCURATE, "check-warning") and int(rows[f"mu{m}"]["leak_deep"]) > 0
    # particle pairing (docs/stability.md): none at mu >= 0.1, more than the 1 % tolerance at mu <= 0.01
    assert float(rows["dt-f1-ac1"]["paired_max"]) == float(rows["mu0.1"]["paired_max"]) == 0.0
    assert all(float(rows[f"mu{m}"]["paired_max"]) > 0.01 for m in ("0.01", "0.003", "0.001"))
    assert float(rows["mu0.001"]["nn_min"]) < 0.5 * spacing() < float(rows["dt-f1-ac1"]["nn_min"])
    assert cls["R1"] == (INACCURATE, "check-warning")
    assert all(cls[f"R{r}"] == (STABLE, "-") for r in ("1.25", "1.75", "2"))
    assert cls["S0.8"] == cls["S0.9"] == (INACCURATE, "classifier")
    assert cls["S1.1"] == (INACCURATE, "check-warning") and cls["S1.2"] == (FAILED, "check")
    assert "time step collapsed at step 63" in rows["S1.2"]["run_time_message"]
    assert cls["cohesion-each-ssf0.06"] == (INACCURATE, "classifier")
    assert cls["cohesion-each-ssf0.01"] == (INACCURATE, "check-warning")
    assert sum(float(r["core_s"]) for r in rows.values()) == pytest.approx(533, abs=1)
    text = (REPO / "docs" / "stability.md").read_text()
    assert "56 runs and cost 533 core-seconds" in text
    for fig in ("map_dt", "map_wall", "line_mu", "line_R", "line_S", "line_cohesion"):
        assert f"../results/stability/figures/{fig}_laptop.png" in text
        assert (REPO / "results" / "stability" / "figures" / f"{fig}_laptop.png").is_file()
