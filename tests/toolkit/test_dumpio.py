"""Reading dumps, data files and logs: what a truncated, malformed or missing file says.

A run killed while LAMMPS writes leaves a dump that ends anywhere: inside a
frame's header, between atom lines, or inside an atom line.  Each must be a
:class:`~pfsph.errors.DumpError` that names the frame, its timestep and the line
(issue 9, section 4), not a reader's IndexError.
"""

import numpy as np
import pytest

from pfsph import dumpio, scene
from pfsph.errors import DumpError, LogError
from pfsph.lammps_log import read_thermo

N_ATOMS = 40
HEADER = 9  # lines of a frame header
FRAME = HEADER + N_ATOMS


@pytest.fixture
def dump_lines(tmp_path):
    """Lines of a whole dump of 4 frames (timesteps 0, 200, 400, 600) of N_ATOMS atoms."""
    rng = np.random.default_rng(0)
    frames = [(200 * k, np.column_stack([np.arange(1, N_ATOMS + 1), np.ones(N_ATOMS), 5 * rng.random((N_ATOMS, 3))]))
              for k in range(4)]
    path = tmp_path / "whole.dump"
    dumpio.write_dump(path, frames, [[0, 5], [0, 5], [0, 5]])
    return path.read_text().splitlines(keepends=True)


def _write(tmp_path, lines, tail=""):
    path = tmp_path / "cut.dump"
    path.write_text("".join(lines) + tail)
    return path


def test_whole_dump_opens(tmp_path, dump_lines):
    u = dumpio.open_dump(_write(tmp_path, dump_lines))
    assert u.trajectory.n_frames == 4 and u.atoms.n_atoms == N_ATOMS
    assert dumpio.frame_problem(tmp_path / "cut.dump") is None
    # a last line without its newline is whole
    u = dumpio.open_dump(_write(tmp_path, dump_lines[:-1], dump_lines[-1].rstrip("\n")))
    assert u.trajectory.n_frames == 4


@pytest.mark.parametrize("keep, message", [
    (FRAME + 25, r"is truncated: frame 2 \(timestep 200\) has 16 of 40 atom lines \(the file ends at line 74\)"),
    (30, r"is truncated: frame 1 \(timestep 0\) has 21 of 40 atom lines"),
    (2 * FRAME + HEADER, r"is truncated: frame 3 \(timestep 400\) has 0 of 40 atom lines"),
    (FRAME + 4, r"is truncated: it ends inside the header of frame 2 \(timestep 200\) at line 53"),
    (2 * FRAME + 1, r"is truncated: it ends inside the header of frame 3 at line 99"),
    (5, r"is truncated: it ends inside the header of frame 1 \(timestep 0\) at line 5"),
])
def test_truncated_dump_says_where(tmp_path, dump_lines, keep, message):
    with pytest.raises(DumpError, match=message):
        dumpio.open_dump(_write(tmp_path, dump_lines[:keep]))


def test_dump_cut_inside_an_atom_line(tmp_path, dump_lines):
    path = _write(tmp_path, dump_lines[:-1], "40 1 0.3")
    with pytest.raises(DumpError, match=r"is truncated: frame 4 \(timestep 600\) ends inside atom line 40 of 40, "
                                        r"at line 196, which has 3 of 5 columns"):
        dumpio.open_dump(path)


def test_malformed_dumps_say_where(tmp_path, dump_lines):
    extra = dump_lines[:FRAME] + [dump_lines[FRAME - 1]] + dump_lines[FRAME:]
    with pytest.raises(DumpError, match=r"line 50 should start with 'ITEM: TIMESTEP' \(frame 2\).*"
                                        r"frame 1 has more than its 40 atom lines"):
        dumpio.open_dump(_write(tmp_path, extra))
    fewer = dump_lines[:FRAME + 3] + [f"{N_ATOMS - 1}\n"] + dump_lines[FRAME + 4:2 * FRAME - 1]
    with pytest.raises(DumpError, match=r"frame 2 \(timestep 200\) has 39 atoms but frame 1 has 40"):
        dumpio.open_dump(_write(tmp_path, fewer))
    short = list(dump_lines)
    short[FRAME + HEADER + 4] = "5 1 0.5\n"
    assert dumpio.frame_problem(_write(tmp_path, short)) == (
        f"dump {str(tmp_path / 'cut.dump')!r}: line 63 (atom line 5 of frame 2 (timestep 200)) has 3 of 5 columns")


def test_missing_empty_and_foreign_files(tmp_path):
    with pytest.raises(DumpError, match="dump file .*nope.dump' does not exist"):
        dumpio.open_dump(tmp_path / "nope.dump")
    with pytest.raises(DumpError, match="is not a file"):
        dumpio.open_dump(tmp_path)
    (tmp_path / "empty.dump").write_text("")
    with pytest.raises(DumpError, match="is empty"):
        dumpio.open_dump(tmp_path / "empty.dump")
    (tmp_path / "junk.dump").write_text("hello\nworld\n")
    with pytest.raises(DumpError, match="not a LAMMPS text dump"):
        dumpio.open_dump(tmp_path / "junk.dump")
    with pytest.raises(LogError, match="does not exist"):
        read_thermo(tmp_path / "nope.log")


def test_read_data_round_trip_and_errors(tmp_path):
    wall = scene.flat_wall(6.0, 6.0)
    data, _ = scene.place_droplet(wall, scene.droplet(radius=1.5, seed=1)).write(tmp_path / "s.data")
    back = dumpio.read_data(data)
    np.testing.assert_allclose(back.box, [[0, 6], [0, 6], [0, 16]])
    assert back.counts() == {"fluid": scene.droplet(radius=1.5).n_fluid, "wall": wall.n_wall,
                             "total": back.types.size}
    assert back.metadata == {"kind": "read", "source": str(data)}
    bad = tmp_path / "bad.data"
    bad.write_text("not a data file\n")
    with pytest.raises(DumpError, match="bad.data"):
        dumpio.read_data(bad)
    with pytest.raises(DumpError, match="data file .* does not exist"):
        dumpio.read_data(tmp_path / "missing.data")
