"""The pfsph command line: scenes, analyses, units, errors."""

import json

import numpy as np
import pytest

from pfsph import cli, dumpio
from pfsph.analysis import contact_angle as ca
from pfsph.analysis import synthetic


def run(argv, capsys):
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_help_lists_subcommands(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    for word in ("scene", "analyze", "units", "plot"):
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
    assert "pfsph/density" in (tmp_path / "in.relax").read_text()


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
    (["scene", "rough-wall", "--hurst", "1.2", "--out", "x.data"], "Hurst exponent"),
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
