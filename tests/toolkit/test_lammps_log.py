"""pfsph.lammps_log, the one reader of LAMMPS logs: thermo blocks, killed logs, timer tables, step -> time."""

import numpy as np
import pytest

from pfsph.errors import LogError
from pfsph.lammps_log import (last_step_time, loop_summaries, loop_summary, read_thermo, scan_log_text, step_times,
                              thermo_blocks, total_wall_seconds)

# a finished run, then a second one killed mid-row; a fix's WARNING and a deck's print between rows
LOG = """LAMMPS (22 Jul 2025 - Update 4)
Per MPI rank memory allocation (min/avg/max) = 3.1 | 3.25 | 3.4 Mbytes
   Step          Time          Temp          Atoms
         0   0              0.1            100
       100   5.0            0.2            100
WARNING: Fix pfsph/check: 1 fluid particles below the wall top (leak) at step 150
       200   10.0           0.3            100
Loop time of 2.5 on 2 procs for 200 steps with 100 atoms

93.5% CPU use with 2 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 1.2        | 1.5        | 1.8        |   0.0 | 60.00
Neigh   | 0.1        | 0.2        | 0.3        |   0.0 |  8.00
Comm    | 0.3        | 0.4        | 0.5        |   0.0 | 16.00
Output  | 0          | 0          | 0          |   0.0 |  0.00
Modify  | 0.2        | 0.3        | 0.4        |   0.0 | 12.00
Other   |            | 0.1        |            |       |  4.00

Neighbor list builds = 7
Dangerous builds = 1
   Step          Time          Temp          Atoms
       200   10.0           0.3            100
stage two begins
       300   15.0           nan            100
       400   20.0           0.5            98
       500   25.0      0.
"""


def test_thermo_blocks_keep_the_killed_run_and_read_past_messages():
    blocks = thermo_blocks(LOG)
    assert [b.finished for b in blocks] == [True, False]
    np.testing.assert_array_equal(blocks[0].column("Step"), [0, 100, 200])  # the WARNING did not end the block
    np.testing.assert_array_equal(blocks[1].column("Step"), [200, 300, 400])  # the cut-off last line is no row
    assert np.isnan(blocks[1].column("Temp")[1])  # a nan row is read, not dropped
    with pytest.raises(KeyError, match="'Press' not in"):
        blocks[0].column("Press")
    assert last_step_time(LOG) == (400, 20.0)
    assert last_step_time("no thermo here\n") == (None, None)


def test_read_thermo_is_lammps_logfile_on_finished_runs(tmp_path):
    path = tmp_path / "log.lammps"
    path.write_text(LOG)
    runs = read_thermo(path)
    assert len(runs) == 1  # LogFile keeps a run once its Loop time line came: the killed one is not there
    np.testing.assert_array_equal(runs[0]["Time"], [0.0, 5.0, 10.0])
    with pytest.raises(LogError, match="does not exist"):
        read_thermo(tmp_path / "nope.log")
    (tmp_path / "empty.log").write_text("LAMMPS (22 Jul 2025)\n")
    with pytest.raises(LogError, match="holds no thermo output"):
        read_thermo(tmp_path / "empty.log")


def test_step_times_over_a_killed_log_and_its_resumed_one(tmp_path):
    (tmp_path / "log.a").write_text(LOG)
    (tmp_path / "log.b").write_text("   Step Time\n 400 21.0\n 600 31.0\nLoop time of 1 on 1 procs for 200 steps with 98 atoms\n")
    t = step_times([tmp_path / "log.a", tmp_path / "log.b"], [0, 150, 400, 500])
    np.testing.assert_allclose(t, [0.0, 7.5, 21.0, 26.0])  # the later log wins at step 400
    with pytest.raises(LogError, match="outside the logs"):
        step_times(tmp_path / "log.a", [500])
    (tmp_path / "log.c").write_text("   Step Temp\n 0 1.0\n")
    with pytest.raises(LogError, match="lacks a 'Time' thermo column"):
        step_times(tmp_path / "log.c", [0])
    with pytest.raises(LogError, match="at least one log"):
        step_times([], [0])


def test_loop_summary_reads_the_timer_table_and_the_statistics():
    loop = loop_summary(LOG)
    assert (loop.seconds, loop.procs, loop.steps, loop.atoms) == (2.5, 2, 200, 100)
    assert loop.cpu_pct == 93.5 and loop.builds == 7
    assert loop.sections == {"pair": 1.5, "neigh": 0.2, "comm": 0.4, "output": 0.0, "modify": 0.3, "other": 0.1}
    assert len(loop_summaries(LOG)) == 1
    with pytest.raises(LogError, match="1 'Loop time' line"):
        loop_summary(LOG, which=1)
    assert total_wall_seconds(LOG) is None
    assert total_wall_seconds(LOG + "Total wall time: 1:02:03\n") == 3723.0


def test_scan_sees_what_a_failing_run_leaves():
    scan = scan_log_text(LOG)
    assert (scan.runs_started, scan.runs_finished, scan.complete) == (2, 1, False)
    assert (scan.first_step, scan.last_step, scan.dangerous_builds) == (0, 400, 1)
    assert scan.nonfinite == ["step 300: Temp = nan"]
    assert scan.lost == ["step 400: Atoms fell from 100 to 98"]
    assert len(scan.warnings) == 1 and scan.warnings[0].startswith("WARNING: Fix pfsph/check")
