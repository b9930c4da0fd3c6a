"""The demo's reference values, defaults and argument checks, and one short free-drop run through `pfsph demo`
(the full sessile demo is `make demo`)."""

from __future__ import annotations

import json

import pytest

from pfsph import cli, demo
from pfsph.params import CALIBRATED, CALIBRATED_THETA, PAPER, s_sf_for_theta


def test_reference_text_names_the_calibrated_window_and_the_papers_angle():
    text = demo.reference_text(CALIBRATED.s_ff, 0.06)
    assert "calibration: 63-66 deg" in text
    assert "paper's 60 deg" in text
    assert demo.reference_text(CALIBRATED.s_ff, 0.01) == "calibration: 107-114 deg; the paper's 110 deg"


def test_reference_text_at_the_papers_s_ff_and_elsewhere():
    assert demo.reference_text(PAPER.s_ff, 0.03) == "paper: 60 deg at s_sf = 0.03"
    assert demo.reference_text(0.095, 0.03) == "no reference value at this s_ff, s_sf"
    assert demo.reference_text(CALIBRATED.s_ff, 0.2) == "no reference value at this s_ff, s_sf"


def test_calibrated_window_is_ordered_and_decreasing():
    keys = sorted(CALIBRATED_THETA)
    for k in keys:
        advancing, receding = CALIBRATED_THETA[k]
        assert advancing >= receding, k
    centres = [sum(CALIBRATED_THETA[k]) / 2 for k in keys]
    assert centres == sorted(centres, reverse=True)


def test_defaults_are_the_calibrated_set(capsys):
    with pytest.raises(SystemExit):
        demo.main(["--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert f"--s-sf S_SF fluid-solid strength s_sf (default {s_sf_for_theta(60.0):g}" in text
    assert f"--s-ff S_FF fluid-fluid strength s_ff (default {CALIBRATED.s_ff:g}" in text
    with pytest.raises(SystemExit):
        demo.main(["--free-drop", "--help"])
    assert f"--s S fluid-fluid strength s_ff (default {CALIBRATED.s_ff:g}" in " ".join(capsys.readouterr().out.split())


def test_free_drop_runs_through_the_front_door(tmp_path, capsys):
    out = tmp_path / "demo"
    code = cli.main(["demo", "--free-drop", "--radius", "1.5", "--steps", "200", "--equil", "0", "--out", str(out)])
    assert code == 0
    text = capsys.readouterr().out
    assert f"s_ff = {CALIBRATED.s_ff}" in text and f"(paper: {PAPER.sigma} at s_ff = {PAPER.s_ff:g})" in text
    result = json.loads((out / "result.json").read_text())
    assert result["s_ff"] == CALIBRATED.s_ff and result["frames"] > 0
    assert f"pair_coeff      * * {CALIBRATED.s_ff:g}" in (out / "log.lammps").read_text()


@pytest.mark.parametrize("argv, message", [
    (["--free-drop", "--equil", "-5"], "--equil -5"),
    (["--free-drop", "--steps", "10"], "--steps 10"),
    (["--free-drop", "--radius", "1.0"], "--radius 1.0"),
])
def test_bad_arguments_are_named(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        demo.main(argv)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err
