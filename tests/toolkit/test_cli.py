"""The pfsph command line: scenes, analyses, units, parameters, demo, bench, campaigns, errors."""

import argparse
import inspect
import json
import sys
from pathlib import Path

import pytest

from pfsph import campaign, cli, decks, dumpio, params, run as runmod, scene
from pfsph.analysis import contact_angle as ca
from pfsph.analysis import synthetic
from pfsph.errors import MissingFileError, PfsphError
from pfsph.options import fill_library_defaults, library_default

REPO = Path(__file__).resolve().parents[2]


def run(argv, capsys):
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_help_lists_subcommands(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    for word in ("scene", "analyze", "units", "plot", "params", "demo", "bench", "campaign"):
        assert word in out


def test_scene_droplet_and_rough_wall(tmp_path, capsys):
    code, out, _ = run(["scene", "droplet", "--radius", "2", "--box", "10", "10", "--prewet", "0.4",
                        "--out", str(tmp_path / "d.data")], capsys)
    assert code == 0
    doc = json.loads(out)
    meta = json.loads((tmp_path / "d.json").read_text())
    assert meta["counts"] == doc["counts"] and meta["film"]["thickness"] == 0.4
    code, out, _ = run(["scene", "rough-wall", "--box", "12", "12", "--hurst", "0.75", "--rms", "0.3",
                        "--out", str(tmp_path / "r.data")], capsys)
    assert code == 0
    assert json.loads(out)["measured"]["hurst_psd"] == pytest.approx(0.75, abs=0.05)


def test_relax_deck(tmp_path, capsys):
    code, _, _ = run(["scene", "relax-deck", "--length", "4", "--out", str(tmp_path / "b.data"),
                      "--deck", str(tmp_path / "in.relax")], capsys)
    assert code == 0
    # the options left out take the library's defaults
    assert (tmp_path / "in.relax").read_text() == scene.relaxation_deck(str(tmp_path / "b.data"), "relaxed.data")


def test_contact_angle_matches_api(tmp_path, capsys):
    s = synthetic.spherical_cap(100, 200.0, seed=1)
    path = tmp_path / "c.dump"
    dumpio.write_dump(path, [(0, synthetic.dump_table(s["positions"], s["types"]))], s["box"])
    code, out, _ = run(["analyze", "contact-angle", str(path), "--quiet", "--csv", str(tmp_path / "c.csv")],
                       capsys)
    assert code == 0
    doc = json.loads(out)
    api = ca.measure_contact_angle(s["positions"][s["types"] == 1], s["positions"][s["types"] == 2],
                                   s["box"][:, 1])
    assert doc["last"]["theta_cap"] == pytest.approx(api["theta_cap"], abs=1e-3)
    assert doc["last"]["theta_cap"] == pytest.approx(100, abs=3)
    assert (tmp_path / "c.csv").read_text().startswith("frame,time,theta_cap")


def test_units(capsys):
    code, out, _ = run(["units", "1800", "time"], capsys)
    assert code == 0 and json.loads(out)["si"] == pytest.approx(0.11625)
    code, out, _ = run(["units", "0.357e-3", "length", "--to-model"], capsys)
    assert json.loads(out)["model"] == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("argv, message", [
    (["scene", "rough-wall", "--box", "8", "8", "--hurst", "1.2", "--rms", "0.3", "--out", "x.data"],
     "Hurst exponent"),
    (["units", "1", "furlong"], "unknown dimension"),
])
def test_errors_exit_2(tmp_path, capsys, argv, message, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(argv, capsys)
    assert code == 2
    assert err.startswith("error: ") and message in err
    assert "Traceback" not in err


def test_dump_errors_exit_2(tmp_path, capsys):
    s = synthetic.spherical_cap(90, 40.0, seed=0)
    path = tmp_path / "c.dump"
    dumpio.write_dump(path, [(0, synthetic.dump_table(s["positions"], s["types"]))], s["box"])
    code, _, err = run(["analyze", "surface-tension", str(path), "--quiet"], capsys)
    assert code == 2 and "c_stress[1]" in err
    lifted = s["positions"].copy()
    lifted[s["types"] == 1, 2] += 3.0
    dumpio.write_dump(path, [(0, synthetic.dump_table(lifted, s["types"]))], s["box"] + [[0, 0], [0, 0], [0, 3]])
    code, _, err = run(["analyze", "contact-angle", str(path), "--quiet"], capsys)
    assert code == 2 and "does not touch the wall" in err
    code, _, err = run(["analyze", "film", str(tmp_path / "missing.dump")], capsys)
    assert code == 2 and "does not exist" in err


def test_plot_drop(tmp_path, capsys):
    s = synthetic.spherical_cap(90, 40.0, seed=0)
    path = tmp_path / "c.dump"
    dumpio.write_dump(path, [(0, synthetic.dump_table(s["positions"], s["types"]))], s["box"])
    code, _, _ = run(["plot", "drop", str(path), "--out", str(tmp_path / "d.png")], capsys)
    assert code == 0 and (tmp_path / "d.png").stat().st_size > 1000


def _cap_dump(path, frames=1):
    s = synthetic.spherical_cap(90, 40.0, seed=0)
    table = synthetic.dump_table(s["positions"], s["types"])
    dumpio.write_dump(path, [(100 * i, table) for i in range(frames)], s["box"])
    return path


# ----------------------------------------------------------------------------- scenes: each kind its own options

@pytest.mark.parametrize("wall", ["none", "rough"])
def test_flat_wall_has_no_wall_option(tmp_path, capsys, wall):
    """Defects: --wall none ended in an AttributeError traceback, --wall rough wrote a rough wall."""
    with pytest.raises(SystemExit) as exc:
        cli.main(["scene", "flat-wall", "--wall", wall, "--box", "4", "4", "--out", str(tmp_path / "f.data")])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "unrecognized arguments: --wall" in err and "Traceback" not in err
    assert not (tmp_path / "f.data").exists()


@pytest.mark.parametrize("argv, kind", [
    (["flat-wall", "--box", "4", "4"], "flat-wall"),
    (["flat-wall", "--box", "4", "4", "--prewet", "0.3", "--seed", "2"], "prewetted-flat-wall"),
    (["rough-wall", "--box", "6", "6", "--hurst", "0.5", "--rms", "0.2"], "rough-wall"),
    (["droplet", "--radius", "1.5", "--wall", "none"], "droplet"),
    (["droplet", "--radius", "1.5", "--box", "8", "8", "--thickness", "1.2"], "droplet-on-flat-wall"),
    (["droplet", "--particles", "300", "--wall", "rough", "--hurst", "0.5", "--rms", "0.2", "--box", "8", "8",
      "--wall-seed", "4"], "droplet-on-rough-wall"),
])
def test_each_scene_kind_writes_its_kind(tmp_path, capsys, argv, kind):
    code, _, err = run(["scene", *argv, "--out", str(tmp_path / "s.data")], capsys)
    assert code == 0, err
    assert json.loads((tmp_path / "s.json").read_text())["kind"] == kind


@pytest.mark.parametrize("argv, message", [
    (["droplet", "--radius", "1.5", "--wall", "none", "--box", "8", "8"], "--box: only for a drop on a wall"),
    (["droplet", "--radius", "1.5", "--wall", "none", "--gap", "0.5"], "--gap: only for a drop on a wall"),
    (["droplet", "--radius", "1.5", "--box", "8", "8", "--hurst", "0.5"], "--hurst: only for a rough wall"),
    (["droplet", "--radius", "1.5", "--box", "8", "8", "--wall", "rough", "--rms", "0.2"],
     "a rough wall needs --hurst"),
    (["droplet", "--radius", "1.5"], "a wall needs --box"),
    (["flat-wall", "--box", "4", "4", "--seed", "3"], "--seed: only with --prewet"),
])
def test_options_of_other_kinds_are_refused(tmp_path, capsys, argv, message):
    code, _, err = run(["scene", *argv, "--out", str(tmp_path / "s.data")], capsys)
    assert code == 2 and err.startswith("error: ") and message in err
    assert not (tmp_path / "s.data").exists()


@pytest.mark.parametrize("argv", [
    ["flat-wall", "--box", "4", "4", "--hurst", "0.5"],
    ["flat-wall", "--box", "4", "4", "--placement", "lattice"],
    ["rough-wall", "--box", "4", "4", "--hurst", "0.5", "--rms", "0.2", "--gap", "1"],
])
def test_wall_kinds_lack_the_drop_options(tmp_path, capsys, argv):
    with pytest.raises(SystemExit) as exc:
        cli.main(["scene", *argv, "--out", str(tmp_path / "s.data")])
    assert exc.value.code == 2 and "unrecognized arguments" in capsys.readouterr().err


def _actions(parser):
    """Every action of ``parser`` and of its subcommands, as (command, action)."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                for cmd, act in _actions(sub):
                    yield f"{name} {cmd}".strip(), act
        else:
            yield "", action


def test_defaults_come_from_the_library_signatures():
    """Every option that feeds a library parameter names a real one and holds no default of its own."""
    fed = [(cmd, a) for cmd, a in _actions(cli.build_parser()) if getattr(a, "feeds", None)]
    assert len(fed) > 30
    for cmd, action in fed:
        assert action.default is None, (cmd, action.dest)
        library_default(action.feeds)  # raises TypeError where the parameter was renamed


def test_placement_default_is_the_librarys(tmp_path, capsys):
    """Defect: --placement defaulted to lattice in the CLI, to random in scene.droplet()."""
    library = inspect.signature(scene.droplet).parameters["placement"].default
    code, _, _ = run(["scene", "droplet", "--radius", "1.5", "--wall", "none", "--out", str(tmp_path / "d.data")],
                     capsys)
    assert code == 0
    assert json.loads((tmp_path / "d.json").read_text())["parameters"]["placement"] == library
    with pytest.raises(SystemExit):
        cli.main(["scene", "droplet", "--help"])
    assert f"(default {library})" in " ".join(capsys.readouterr().out.split())


def test_analysis_defaults_are_filled_from_the_library():
    args = cli.build_parser().parse_args(["analyze", "film", "x.dump"])
    fill_library_defaults(args)
    from pfsph.analysis.film import FilmAnalysis

    sig = inspect.signature(FilmAnalysis).parameters
    assert (args.density, args.cell, args.film_height) == tuple(sig[k].default for k in ("density", "cell",
                                                                                         "film_height"))


# ----------------------------------------------------------------------------- errors: only the package's own

def test_truncated_dump_says_where(tmp_path, capsys):
    """Defect: a truncated dump gave 'IndexError: list index out of range'."""
    path = _cap_dump(tmp_path / "c.dump", frames=2)
    text = path.read_text().splitlines(keepends=True)
    path.write_text("".join(text[:-20]))
    code, _, err = run(["analyze", "contact-angle", str(path), "--quiet"], capsys)
    assert code == 2 and err.startswith("error: ")
    assert "truncated" in err and "frame 2" in err and "IndexError" not in err


def test_a_bug_keeps_its_traceback(monkeypatch, capsys):
    """Defect: main caught IndexError (and ValueError, OSError), which hid bugs."""
    def bug(args):
        return [][0]

    monkeypatch.setattr(cli, "_cmd_units", bug)
    with pytest.raises(IndexError):
        cli.main(["units", "1", "time"])


def test_missing_files_are_package_errors(tmp_path, capsys):
    assert issubclass(MissingFileError, PfsphError) and issubclass(MissingFileError, FileNotFoundError)
    with pytest.raises(MissingFileError, match="no_such_deck.lmp"):
        decks.find_deck("no_such_deck.lmp")
    with pytest.raises(MissingFileError, match="does not exist"):
        runmod.run_deck(tmp_path / "missing.lmp", tmp_path)
    code, _, err = run(["scene", "flat-wall", "--box", "4", "4", "--out", str(tmp_path / "no" / "f.data")], capsys)
    assert code == 2 and "its folder does not exist" in err


def test_plot_frame_out_of_range(tmp_path, capsys):
    path = _cap_dump(tmp_path / "c.dump")
    code, _, err = run(["plot", "drop", str(path), "--frame", "5", "--out", str(tmp_path / "d.png")], capsys)
    assert code == 2 and "--frame 5" in err and "1 frames" in err


# ----------------------------------------------------------------------------- params, demo, bench

def test_params_prints_and_writes_the_sets(tmp_path, capsys):
    code, out, _ = run(["params"], capsys)
    assert code == 0
    assert json.loads(out)["calibrated"]["s_ff"] == params.CALIBRATED.s_ff
    code, _, _ = run(["params", "--write", str(tmp_path)], capsys)
    assert code == 0
    assert (tmp_path / "params_calibrated.lmp").read_text() == params.lammps_include(params.CALIBRATED)


@pytest.mark.parametrize("argv, code, text", [
    (["demo", "--help"], 0, "usage: pfsph demo"),
    (["demo", "--free-drop", "--help"], 0, "usage: pfsph demo --free-drop"),
    (["demo", "--free-drop", "--equil", "-5"], 2, "--equil -5"),
    (["bench", "--help"], 0, "usage: pfsph bench"),
    (["bench", "--cells", "2"], 2, "need --cells >= 3"),
])
def test_demo_and_bench_take_their_own_options(capsys, argv, code, text):
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == code
    out, err = capsys.readouterr()
    assert text in out + err


def test_bench_runs_its_deck(tmp_path, capsys):
    out = tmp_path / "bench.json"
    # the models table alone: the default tables add the wall-share table (pfsph.bench_wall, about
    # 15 min of the paper's drops; tests/plugin/test_wall_economy.py tests its driver)
    code, text, _ = run(["bench", "--cells", "4", "--steps", "20", "--ranks", "1", "--repeats", "1",
                         "--tables", "models", "--json", str(out)], capsys)
    assert code == 0 and "| mdpd | 1 |" in text and "the wall's share" not in text
    rows = json.loads(out.read_text())["runs"]
    assert [r["model"] for r in rows] == ["pfsph", "sph/taitwater/morris", "mdpd"]
    assert all(r["atoms"] == 4 * 4**3 and r["steps"] == 20 for r in rows)


# ----------------------------------------------------------------------------- campaigns

def test_campaign_status_sums_the_tables(tmp_path, capsys):
    table = campaign.ResultsTable(tmp_path / "calibration" / "sigma.csv")
    table.append({"name": "a", "status": "ok", "wall_s": 3600.0, "cores": 2})
    table.append({"name": "b", "status": "failed: LammpsRunError: boom", "wall_s": 1800.0, "cores": 1})
    (tmp_path / "other.csv").write_text("name,value\nx,1\n")
    code, out, _ = run(["campaign", "status", str(tmp_path), "--json", str(tmp_path / "s.json")], capsys)
    assert code == 0
    row = next(line for line in out.splitlines() if line.startswith("calibration/sigma.csv"))
    assert row.split()[1] == "2" and "1 failed, 1 ok" in row and "5400" in row and "2.50" in row
    assert "1 without status" in out and "total, 2 tables" in out
    assert {s["rows"] for s in json.loads((tmp_path / "s.json").read_text())} == {1, 2}
    code, _, err = run(["campaign", "status", str(tmp_path / "none")], capsys)
    assert code == 2 and "does not exist" in err


@pytest.fixture
def checkout(tmp_path, monkeypatch):
    """A fake checkout: inputs/, calibration/_shared.py (not a driver) and a driver that records its arguments."""
    (tmp_path / "inputs").mkdir()
    drivers = tmp_path / "calibration"
    drivers.mkdir()
    (drivers / "_shared.py").write_text("")
    (drivers / "echo_args.py").write_text(
        "import json, os, sys\n"
        "open('record.json', 'w').write(json.dumps({'argv': sys.argv[1:], 'cwd': os.getcwd(),"
        " 'python': sys.executable}))\n"
        "sys.exit(3 if '--fail' in sys.argv else 0)\n")
    (tmp_path / "sub").mkdir()
    monkeypatch.chdir(tmp_path / "sub")
    return tmp_path


def test_campaign_run_forwards_to_the_driver(checkout, capsys):
    code, _, _ = run(["campaign", "run", "echo-args", "--only", "R2", "--list"], capsys)
    assert code == 0
    record = json.loads((checkout / "record.json").read_text())
    assert record["argv"] == ["--only", "R2", "--list"]
    assert record["cwd"] == str(checkout.resolve()) and record["python"] == sys.executable
    assert run(["campaign", "run", "echo_args", "--fail"], capsys)[0] == 3
    code, out, _ = run(["campaign", "run"], capsys)
    assert code == 0 and out.split() == ["echo-args"]
    code, _, err = run(["campaign", "run", "_shared"], capsys)
    assert code == 2 and "no driver '_shared'" in err and "echo-args" in err


def test_campaign_run_needs_a_checkout(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(["campaign", "run", "sigma"], capsys)
    assert code == 2 and "needs a pfsph checkout" in err


def test_campaign_list_names_every_campaign_and_its_engine(capsys, tmp_path):
    code, out, _ = run(["campaign", "list", "--json", str(tmp_path / "list.json")], capsys)
    assert code == 0
    listed = {row["campaign"]: row for row in json.loads((tmp_path / "list.json").read_text())}
    for name in ("inclined", "prewetted", "rough", "regime"):
        assert listed[name]["engine"] == "snakemake" and "smoke" in listed[name]["sizes"].split()
    drivers = {p.stem.replace("_", "-") for p in (REPO / "calibration").glob("*.py") if not p.stem.startswith("_")}
    assert {n for n, r in listed.items() if r["engine"] == "driver"} == drivers
    assert "sigma-slab" in out and "snakemake" in out
