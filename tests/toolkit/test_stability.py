"""The stability classifier (pfsph.stability) on hand-made LAMMPS logs: stable, inaccurate, failed.

The logs are built from the pieces a real pfsph log has (the thermo header and rows of
inputs/sessile_drop.lmp, the "Loop time", "Dangerous builds" and "Total wall time" lines, the
messages of fix pfsph/check quoted in docs/stability.md); each case changes one piece and checks
the class and the reason the classifier gives.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pfsph.lammps_log import scan_log_text
from pfsph.stability import FAILED, INACCURATE, NOT_STATIONARY, STABLE, classify_run

REPO = Path(__file__).resolve().parents[2]

HEADER = "   Step          Time            Dt          Atoms        KinEng         v_zc          v_leak    "
# the echo of the sessile deck's wall choice: one line, quoting a deck's ERROR message (as LAMMPS echoes an if:
# the commands in quotes before their variables are substituted)
IF_LINE = ('if "${wall} == constant" then   "fix dens all pfsph/density eos vdw ${kT} ${avdw} ${bvdw} scale ${scale} '
           'constant wall ${rhowall}" elif "${wall} == summed"   "fix dens all pfsph/density eos vdw ${kT} ${avdw} '
           '${bvdw} scale ${scale}" else   "print \'ERROR: wall must be summed or constant, not ${wall}\'"   "quit 1"')
PREAMBLE = """LAMMPS (22 Jul 2025 - Update 4)
variable        wall index constant
""" + IF_LINE + """
fix             check fluid pfsph/check finite density lost dt
fix             leakcheck fluid pfsph/check leak wall action warn
run             300
Per MPI rank memory allocation (min/avg/max) = 5.121 | 5.121 | 5.121 Mbytes
"""


def row(step, atoms=9694, kin="0.1932", zc="2.6635583"):
    return f"{step:10d}   {step * 0.04:<14.6g}  0.043637491  {atoms:8d}   {kin:<14} {zc:<14} 0"


def loop(steps, atoms=9694, dangerous=0):
    return (f"Loop time of 1.35034 on 1 procs for {steps} steps with {atoms} atoms\n\n"
            "Performance: 843463.872 tau/day, 222.166 timesteps/s, 2.154 Matom-step/s\n"
            f"Neighbor list builds = 6\nDangerous builds = {dangerous}\n")


def log(*runs, total=True):
    """A log of several runs; each run is a list of thermo lines (and messages between them), closed with
    its Loop time unless it ends with None."""
    text = PREAMBLE
    for lines in runs:
        closed = lines[-1] is not None
        body = [x for x in lines if x is not None]
        text += HEADER + "\n" + "\n".join(body) + "\n"
        if closed:
            text += loop(300)
        text += "run             300\n"
    if total:
        text += "Total wall time: 0:00:44\n"
    return text


CLEAN = log([row(0), row(200), row(300)], [row(300), row(400), row(600)])


def classify(text, **kw):
    return classify_run(texts=[text], **kw)


def test_clean_log_is_stable():
    v = classify(CLEAN, exit_code=0)
    assert v.status == STABLE, v.reasons
    assert v.reason.startswith("completed (last step 600)")
    assert v.last_step == 600


def test_reference_log_of_the_sessile_deck_is_stable():
    v = classify_run(REPO / "inputs" / "log.15Dec26.sessile_drop.g++.1", exit_code=0)
    assert v.status == STABLE, v.reasons


def test_check_error_fails():
    msg = ("ERROR: Fix pfsph/check: non-finite force f of atom 7 at step 5: (inf, 0.0444, 0.2462); 1 atom(s) of "
           "group all have a non-finite position, velocity or force (src/fix_pfsph_check.cpp:412)")
    text = PREAMBLE + HEADER + "\n" + row(0) + "\n" + msg + "\n"  # LAMMPS stops: no Loop time, no Total wall time
    v = classify(text, exit_code=1)
    assert v.status == FAILED
    assert "exit status 1" in v.reasons
    assert any("Fix pfsph/check: non-finite force f of atom 7 at step 5" in r for r in v.reasons)
    assert any(r.startswith("cut short") for r in v.reasons)


def test_error_without_exit_status_fails():
    v = classify(CLEAN + "ERROR: Lost atoms: original 9694 current 9690 (src/thermo.cpp:494)\n")
    assert v.status == FAILED
    assert v.reasons[0].startswith("ERROR: Lost atoms")


def test_nan_in_thermo_fails():
    text = log([row(0), row(200, kin="nan", zc="-nan"), row(300, kin="inf")])
    v = classify(text, exit_code=0)
    assert v.status == FAILED
    assert v.reasons[0] == "non-finite thermo output at step 200: KinEng = nan, v_zc = nan (and 1 more rows)"


def test_falling_atom_count_fails():
    v = classify(log([row(0), row(200, atoms=9690), row(300, atoms=9690)]), exit_code=0)
    assert v.status == FAILED
    assert v.reasons == ("lost atoms: step 200: Atoms fell from 9694 to 9690",)
    warned = log([row(0), "WARNING: Lost atoms: original 9694 current 9693 (src/thermo.cpp:487)", row(300)])
    assert classify(warned).status == FAILED


@pytest.mark.parametrize("case", ["no loop time", "no total wall time", "too few steps", "killed"])
def test_run_cut_short_fails(case):
    kw = {"exit_code": 0}
    if case == "no loop time":
        text = log([row(0), row(300)], [row(300), row(400), None], total=False)
    elif case == "no total wall time":
        text = log([row(0), row(300)], total=False)
    elif case == "too few steps":
        text, kw["expected_steps"] = CLEAN, 1000
    else:
        text, kw["exit_code"] = log([row(0), row(300)], [row(300), row(400), None], total=False), -9
    v = classify(text, **kw)
    assert v.status == FAILED
    expected = {"no loop time": "cut short: a run has no closing 'Loop time' line (last thermo step 400)",
                "no total wall time": "cut short: the log has no closing 'Total wall time' line (last thermo step 300)",
                "too few steps": "cut short: reached step 600, expected 1000",
                "killed": "killed by signal 9"}[case]
    assert expected in v.reasons


def test_nonzero_exit_of_a_clean_log_fails():
    v = classify(CLEAN, exit_code=2)
    assert (v.status, v.reasons) == (FAILED, ("exit status 2",))


def test_launcher_crash_fails():
    v = classify(CLEAN + "===   BAD TERMINATION OF ONE OF YOUR APPLICATION PROCESSES\n")
    assert v.status == FAILED
    assert v.reasons[0].startswith("the process died: ===   BAD TERMINATION")


def test_leak_warning_makes_a_completed_run_inaccurate():
    leak = ("WARNING: Fix pfsph/check: atom 9695 of group fluid is 0.446694 below the top of wall group wall at "
            "step 0 (z = 0.7444905, wall top z = 1.1911848); 1 atom(s) of group fluid more than depth 0.2 below it "
            "(src/fix_pfsph_check.cpp:530)")
    v = classify(log([row(0), leak, row(200), leak.replace("atom 9695", "atom 9700"), row(300)]), exit_code=0)
    assert v.status == INACCURATE
    assert v.reasons[0].startswith("WARNING: Fix pfsph/check: atom 9695 of group fluid is 0.446694 below the top")
    assert v.reasons[0].endswith("(and 1 more such warnings)")


def test_other_warnings_are_notes_unless_asked_for():
    deck = "WARNING step 7650: z_cm still moved 0.00742 > 0.002 h after 4 chunks; tilting anyway"
    text = log([row(0), deck, row(300)])
    v = classify(text)
    assert v.status == STABLE and v.notes == (deck,)
    v = classify(text, inaccurate_warnings=(NOT_STATIONARY,))
    assert (v.status, v.reasons) == (INACCURATE, (deck,))


def test_dangerous_builds_make_a_run_inaccurate():
    text = CLEAN.replace("Dangerous builds = 0", "Dangerous builds = 3", 1)
    v = classify(text)
    assert (v.status, v.reasons) == (INACCURATE, ("3 dangerous neighbour-list build(s): pairs may have been missed",))


def test_quantity_against_reference():
    assert classify(CLEAN, quantity=63.9, reference=64.3, tolerance=5.0).status == STABLE
    v = classify(CLEAN, quantity=56.0, reference=64.3, tolerance=5.0)
    assert v.status == INACCURATE
    assert v.reasons == ("quantity 56 is 8.3 from the reference 64.3, more than the tolerance 5",)
    v = classify(CLEAN, quantity=0.28, reference=0.253, tolerance=0.10, relative=True)
    assert v.status == INACCURATE and "(0.1 of |reference|)" in v.reason
    assert classify(CLEAN, quantity=0.27, reference=0.253, tolerance=0.10, relative=True).status == STABLE
    v = classify(CLEAN, quantity=float("nan"), reference=64.3, tolerance=5.0)
    assert (v.status, v.reasons) == (INACCURATE, ("no finite value measured (reference 64.3)",))
    # failure beats inaccuracy, and the inaccuracy is kept as a note
    v = classify(CLEAN, exit_code=1, quantity=56.0, reference=64.3, tolerance=5.0)
    assert v.status == FAILED and v.notes[0].startswith("quantity 56")


def test_echoed_commands_are_not_messages():
    scan = scan_log_text(CLEAN)
    assert scan.errors == [] and scan.warnings == []  # the if command above quotes 'ERROR: wall must be ...'
    assert (scan.runs_started, scan.runs_finished, scan.complete) == (2, 2, True)


def test_resumed_run_reads_completeness_from_its_last_log(tmp_path):
    killed = tmp_path / "log.lammps"
    killed.write_text(log([row(0), row(300)], [row(300), row(400), None], total=False))
    resumed = tmp_path / "log.from400.lammps"
    resumed.write_text(log([row(400), row(500), row(600)]))
    v = classify_run([killed, resumed], exit_code=0)
    assert v.status == STABLE and v.last_step == 600
    assert classify_run([resumed, killed], exit_code=0).status == FAILED


def test_thermo_reader_cannot_see_what_the_classifier_needs(tmp_path):
    """Why pfsph.stability scans the text: the toolkit's thermo reader drops NaN rows and unfinished runs."""
    from pfsph.lammps_log import read_thermo

    path = tmp_path / "log.lammps"
    path.write_text(log([row(0), row(200, kin="nan"), row(300)], [row(300), row(400), None], total=False))
    runs = read_thermo(path)
    assert len(runs) == 1  # the unfinished second run is not there
    assert list(runs[0]["Step"]) == [0, 300]  # the NaN row is not there either
    assert np.all(np.isfinite(runs[0]["KinEng"]))
    scan = scan_log_text(path.read_text())
    assert scan.nonfinite == ["step 200: KinEng = nan"] and scan.runs_started == 2 and scan.last_step == 400


def test_stability_map_is_drawn_from_csv_rows(tmp_path):
    """`pfsph plot stability` draws a hand-made table (one class column) and counts the classes; an unknown
    class or a missing column is refused."""
    import csv as csvmod
    import json

    from pfsph import cli

    table = tmp_path / "runs.csv"
    rows = [{"name": f"r{k}", "R": R, "dt_factor": f, "stability": c}
            for k, (R, f, c) in enumerate([(1.5, 0.5, "failed"), (2, 0.25, "stable"), (2, 0.5, "inaccurate"),
                                           (3, 0.25, "stable"), (3, 0.5, "stable"), (1.5, 0.25, "")])]
    with open(table, "w", newline="") as fh:
        w = csvmod.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    out, js = tmp_path / "map.png", tmp_path / "map.json"
    assert cli.main(["plot", "stability", str(table), "--x", "R", "--y", "dt_factor", "--out", str(out),
                     "--json", str(js)]) == 0
    assert out.stat().st_size > 0
    summary = json.loads(js.read_text())
    assert summary["runs"] == 5 and summary["classes"] == {"failed": 1, "stable": 3, "inaccurate": 1}
    assert cli.main(["plot", "stability", str(table), "--x", "R", "--y", "mu", "--out", str(out)]) == 2
    rows[0]["stability"] = "exploded"
    with open(table, "w", newline="") as fh:
        w = csvmod.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    assert cli.main(["plot", "stability", str(table), "--x", "R", "--y", "dt_factor", "--out", str(out)]) == 2


def test_particle_pairing_makes_a_completed_map_point_inaccurate():
    """pfsph.calibration.stability_map: a completed run within the angle tolerance is inaccurate when more than
    1 % of its fluid particles are paired in a frame, and stays stable below that."""
    from pfsph.calibration import stability_map as smap

    ok = smap.classify_point([], [CLEAN], 0, 64.0, 0, 0.06, None, paired=0.001)
    assert ok.status == STABLE
    bad = smap.classify_point([], [CLEAN], 0, 64.0, 0, 0.06, None, paired=0.2)
    assert bad.status == INACCURATE and bad.reason.startswith("particle pairing: 20 %")
