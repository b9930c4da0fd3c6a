"""The blocks the decks share are written once, each in its include file of inputs/.

* ``inputs/pfsph_model.lmp``: the model of a fluid on a wall (pair style, pair coefficients, the density
  fix and the wall's density), included by the four wall decks;
* ``inputs/start_or_resume.lmp``: start from the data file or resume from a restart file, included by the
  three decks that write restart files.

A block copied back into a deck fails here; so does an include file that stops being straight-line (a
``jump SELF`` in an include file jumps in the include file) or that the decks cannot find from the run
folder (``pfsph.run.run_deck`` passes ``-var inputs``, the folder of the include files).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from pfsph.decks import find_deck
from pfsph.run import run_deck

REPO = Path(__file__).resolve().parents[2]
INPUTS = REPO / "inputs"
MODEL = "pfsph_model.lmp"
START = "start_or_resume.lmp"
#: the decks of a drop or film on a wall, which take the model from MODEL
WALL_DECKS = ("sessile_drop.lmp", "sliding_drop.lmp", "critical_drop.lmp", "film_stability.lmp")
#: those of them that write restart files and resume from them, through START
RESUMING = ("sliding_drop.lmp", "critical_drop.lmp", "film_stability.lmp")

#: the lines of the wall model: no other file of inputs/ may hold one
WALL_MODEL = [r"\bpair_coeff\s+2\s+2\s+0\.0\s+\$\{mu\}", r"\$\{wall\}\s*==", r"\bneigh_modify\s+exclude\s+type\s+2\s+2\b"]
#: decks with a wall model of their own, and why: drop_balance.lmp measures the MPI balance of a drop on a
#: wall whose wall-wall pairs are always excluded (a constant wall whatever the model set's wall), on a box
#: it makes itself (docs/cluster.md)
OWN_WALL_MODEL = {"drop_balance.lmp"}
#: what the model block sets up: a wall deck holds none of it
MODEL_BLOCK = [r"\bpair_style\b", r"\bpair_coeff\s+1\s+1\b", r"\bpair_coeff\s+2\s+2\b", r"\bpfsph/density\b",
               r"\bneigh_modify\s+exclude\b"]
#: what the start block sets up (commands, also inside an if's quotes): a resuming deck holds none of it
START_BLOCK = [r'(^|")\s*' + command + r"\b" for command in
               ("read_data", "read_restart", "units", "atom_style", r"atom_modify\s+map", "boundary", "velocity",
                r"group\s+(fluid|wall)\s+type")] + [r"\brestart_is_none\b"]


def code_lines(path):
    """The LAMMPS text of a file, comments stripped (continuation lines stay separate lines)."""
    for line in path.read_text().splitlines():
        code = line.split("#", 1)[0]
        if code.strip():
            yield code


def files_with(pattern):
    return sorted(p.name for p in INPUTS.glob("*.lmp") if any(re.search(pattern, c) for c in code_lines(p)))


def includes(deck, name):
    return [c for c in code_lines(INPUTS / deck) if re.match(r"\s*include\s+\$\{inputs\}/" + re.escape(name) + r"\s*$", c)]


@pytest.mark.parametrize("pattern", WALL_MODEL)
def test_the_wall_model_is_written_once(pattern):
    assert [name for name in files_with(pattern) if name not in OWN_WALL_MODEL] == [MODEL]


def test_read_restart_is_written_once():
    assert files_with(r"\bread_restart\b") == [START]
    assert files_with(r"\brestart_is_none\b") == [START]


@pytest.mark.parametrize("deck", WALL_DECKS)
def test_the_wall_decks_take_the_model_from_its_include_file(deck):
    assert len(includes(deck, MODEL)) == 1, f"{deck} does not include ${{inputs}}/{MODEL} once"
    for pattern in MODEL_BLOCK:
        found = [c.strip() for c in code_lines(INPUTS / deck) if re.search(pattern, c)]
        assert not found, f"{deck} repeats the model block of inputs/{MODEL}: {found}"


@pytest.mark.parametrize("deck", RESUMING)
def test_the_resuming_decks_start_through_its_include_file(deck):
    assert len(includes(deck, START)) == 1, f"{deck} does not include ${{inputs}}/{START} once"
    for pattern in START_BLOCK:
        found = [c.strip() for c in code_lines(INPUTS / deck) if re.search(pattern, c)]
        assert not found, f"{deck} repeats the start block of inputs/{START}: {found}"
    # the start comes before the model: pair_style needs the atom types of the data or restart file
    text = (INPUTS / deck).read_text()
    assert text.index(f"${{inputs}}/{START}") < text.index(f"${{inputs}}/{MODEL}")


@pytest.mark.parametrize("name", [MODEL, START])
def test_the_include_files_are_straight_line(name):
    """No jump or label: a jump SELF in an include file rewinds the include file, and no jump leaves it."""
    for code in code_lines(INPUTS / name):
        assert not re.search(r"\b(jump|label|include)\b", code), f"inputs/{name}: '{code.strip()}'"


def test_every_deck_finds_its_include_files_through_the_inputs_variable():
    """A deck includes the files of inputs/ as ${inputs}/NAME, and its default inputs is the checkout's inputs/."""
    for deck in sorted(INPUTS.glob("*.lmp")):
        text = deck.read_text()
        for name in re.findall(r"^\s*include\s+\$\{inputs\}/(\S+)", text, re.M):
            assert (INPUTS / name).is_file(), f"{deck.name} includes a missing inputs/{name}"
            assert re.search(r"^variable\s+inputs\s+index\s+inputs\s", text, re.M), \
                f"{deck.name} includes ${{inputs}}/{name} without `variable inputs index inputs`"
            assert text.index("variable inputs") < text.index("${inputs}")


def test_the_include_files_are_installed_with_the_decks():
    """pip install copies every *.lmp of inputs/ into pfsph/inputs (CMakeLists.txt), include files too."""
    cmake = (REPO / "CMakeLists.txt").read_text()
    assert re.search(r'install\(DIRECTORY inputs/ DESTINATION inputs FILES_MATCHING PATTERN "\*\.lmp"\)', cmake)


def test_run_deck_passes_the_folder_of_the_include_files(tmp_path):
    """From any run folder: the deck's own folder where it holds the include files, else inputs/ as
    find_deck finds it (a deck copied alone into its run folder as a snapshot)."""
    alone = tmp_path / "alone" / "snapshot.lmp"
    alone.parent.mkdir()
    alone.write_text('print "INPUTS ${inputs}"\n')
    run = run_deck(alone, tmp_path / "run", timeout=60)
    assert f"INPUTS {find_deck(MODEL).parent}\n" in run.output
    own = tmp_path / "own" / "snapshot.lmp"
    own.parent.mkdir()
    own.write_text(alone.read_text())
    (own.parent / MODEL).write_text((INPUTS / MODEL).read_text())
    run = run_deck(own, tmp_path / "run", timeout=60)
    assert f"INPUTS {own.parent}\n" in run.output
