"""The demo's reference values and argument checks (no LAMMPS run; the demo itself is `make demo`)."""

from __future__ import annotations

import pytest

from pfsph import demo


def test_reference_text_names_the_calibrated_window_and_the_papers_angle():
    text = demo.reference_text(0.078, 0.06)
    assert "calibration: 63-66 deg" in text
    assert "paper's 60 deg" in text
    assert demo.reference_text(0.078, 0.01) == "calibration: 107-114 deg; the paper's 110 deg"


def test_reference_text_at_the_papers_s_ff_and_elsewhere():
    assert demo.reference_text(0.05, 0.03) == "paper: 60 deg at s_sf = 0.03"
    assert demo.reference_text(0.095, 0.03) == "no reference value at this s_ff, s_sf"
    assert demo.reference_text(0.078, 0.2) == "no reference value at this s_ff, s_sf"


def test_calibrated_window_is_ordered_and_decreasing():
    keys = sorted(demo.CALIBRATED_THETA)
    for k in keys:
        advancing, receding = demo.CALIBRATED_THETA[k]
        assert advancing >= receding, k
    centres = [sum(demo.CALIBRATED_THETA[k]) / 2 for k in keys]
    assert centres == sorted(centres, reverse=True)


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
