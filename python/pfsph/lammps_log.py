"""Reading LAMMPS logs: the one module that does it.

A LAMMPS log (or the screen output of ``lmp``) holds, for every ``run``, a thermo block (a
``Step ...`` header, one row of numbers per thermo output) closed by a ``Loop time of ...`` line,
the timer table and the neighbour-list statistics after it, and messages (``ERROR``, ``WARNING``,
the decks' own prints) anywhere in between.  Everything in pfsph that reads a log reads it here:

:func:`read_thermo`
    the thermo blocks of a *finished* log, through ``lammps.formats.LogFile`` (LAMMPS's own
    reader): one dict of numpy arrays per ``run``.
:func:`thermo_blocks`
    the thermo blocks read line by line, for what LogFile does not serve: LogFile keeps a run only
    once its ``Loop time`` line is written, so the last run of a killed log is lost; it skips every
    row that holds a letter other than e/E, so a ``nan`` or ``inf`` row is dropped; and a message
    printed between two thermo rows (fix pfsph/check's ``WARNING`` lines) must not end the block.
    Here a block runs from its header to its ``Loop time`` line; inside it, a line with one number
    (``nan`` and ``inf`` included) per column is a row, and any other line is a message, skipped.
:func:`step_times`
    the one conversion of dump steps to simulation time (``fix pfsph/dt`` varies the step, so a
    step number is no time), from the ``Step`` and ``Time`` columns of one or more logs of a run.
:func:`loop_summary` / :func:`loop_summaries`
    the ``Loop time`` line of a run, its timer table, CPU use and neighbour-list builds.
:func:`scan_log_text` / :func:`scan_log`
    a :class:`LogScan`: the errors, warnings, crashes, non-finite rows and lost atoms of a log, and
    whether it is complete (what :mod:`pfsph.stability` classifies).
:func:`total_wall_seconds`, :func:`lammps_version`, :func:`memory_per_rank`
    the closing wall time, the version banner and the memory line.
:data:`THERMO_STEP`
    the step of a thermo row in screen output as it streams (progress bars).

Examples
--------
::

    from pfsph.lammps_log import read_thermo, step_times, thermo_blocks
    thermo = read_thermo("log.lammps")[-1]          # the last run: {'Step': array, 'Temp': ...}
    times = step_times(["log.a", "log.b"], [0, 500, 1000])
    blocks = thermo_blocks(open("log.killed").read())
    blocks[-1].finished, blocks[-1].column("Step")[-1]
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import LogError, existing_file

#: lines of the MPI launcher or the shell that mean the process died
CRASH_PATTERNS = (r"exited on signal", r"BAD TERMINATION", r"Segmentation fault", r"MPI_Abort",
                  r"^Killed\b", r"core dumped")

_ERROR = re.compile(r"^\s*ERROR\b")
WARNING_LINE = re.compile(r"^\s*WARNING\b")
#: where in its sources LAMMPS raised an ERROR: " (/path/to/fix_pfsph_density.cpp:347)" or " (src/variable.cpp:2562)"
SOURCE_LOCATION = re.compile(r"\s*\([^()\s]+\.(?:cpp|h):\d+\)")


def without_source_location(text: str) -> str:
    """``text`` (an ERROR line) without LAMMPS's source file and line: a checkout's path is not a result, and
    a table that quotes it would differ between two clones of the same run."""
    return SOURCE_LOCATION.sub("", text)
_HEADER = re.compile(r"^\s*Step\s")
_LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.M)
_TOTAL = re.compile(r"^Total wall time: (\d+):(\d+):(\d+)", re.M)
_LOST = re.compile(r"Lost atoms")
# fix pfsph/wall/active store yes: the Atoms column counts the atoms LAMMPS holds, which rises and
# falls as wall atoms leave for the store and come back (LAMMPS's own lost-atom check still counts)
_WALL_STORE = re.compile(r"^fix pfsph/wall/active: store yes")
_DANGEROUS = re.compile(r"^Dangerous builds\s*=\s*(\d+)")
_BUILDS = re.compile(r"^Neighbor list builds\s*=\s*(\d+)", re.M)
_CPU = re.compile(r"([0-9.]+)% CPU use with")
_SECTION = re.compile(r"^(Pair|Bond|Kspace|Neigh|Comm|Output|Modify|Other)\s*\|\s*([0-9.eE+-]+)?\s*\|"
                      r"\s*([0-9.eE+-]+)", re.M)
_MEMORY = re.compile(r"Per MPI rank memory allocation \(min/avg/max\) = [0-9.eE+-]+ \| ([0-9.eE+-]+) \|")
_VERSION = re.compile(r"^LAMMPS \((.+?)\)", re.M)
_CRASH = re.compile("|".join(CRASH_PATTERNS), re.MULTILINE)
#: the start of a thermo row in a stream of screen output (its step, group 1), for progress reports while a
#: run goes on; a finished or killed log is read with :func:`thermo_blocks`
THERMO_STEP = re.compile(r"^\s*(\d+)\s+[-+0-9.eE]")


def _text(path) -> str:
    return existing_file(path, "log file", LogError).read_text(encoding="utf-8", errors="replace")


def _number(token: str) -> float | None:
    try:
        return float(token)  # also 'nan', '-nan', 'inf', '-inf' as printed by C's printf
    except ValueError:
        return None


# ----------------------------------------------------------------------------- the line reader

_HEAD, _ROW, _LOOPED, _LINE = "header", "row", "loop", "line"


def _events(lines):
    """``(kind, keys, payload)`` of every line: a thermo header, a thermo row, a Loop time line, or another line.

    A row is a line inside a block (between its header and its Loop time line) with one number per
    column; ``payload`` is then the tuple of values.  Any other line inside a block, a message or a line
    cut off by a kill, is an ordinary ``line`` and does not end the block.
    """
    keys = None
    for line in lines:
        if _HEADER.match(line):
            keys = line.split()
            yield _HEAD, keys, line
            continue
        if _LOOP.match(line):
            yield _LOOPED, keys, line
            keys = None
            continue
        if keys is not None:
            tokens = line.split()
            if len(tokens) == len(keys):
                values = tuple(_number(t) for t in tokens)
                if None not in values:
                    yield _ROW, keys, values
                    continue
        yield _LINE, keys, line


@dataclass
class ThermoBlock:
    """The thermo output of one ``run``: its column names, its rows, and whether its Loop time line came."""

    keys: list
    rows: list = field(default_factory=list)
    finished: bool = False

    def column(self, name: str) -> np.ndarray:
        """The values of column ``name`` (a KeyError names the columns there are)."""
        if name not in self.keys:
            raise KeyError(f"thermo column {name!r} not in {self.keys}")
        k = self.keys.index(name)
        return np.array([row[k] for row in self.rows], dtype=float)

    def as_dict(self) -> dict:
        """Column name -> numpy array."""
        return {name: self.column(name) for name in self.keys}


def thermo_blocks(text: str) -> list[ThermoBlock]:
    """The thermo blocks of a log's text, the unfinished last one of a killed run included."""
    blocks = []
    for kind, keys, payload in _events(text.splitlines()):
        if kind == _HEAD:
            blocks.append(ThermoBlock(keys=keys))
        elif kind == _ROW:
            blocks[-1].rows.append(payload)
        elif kind == _LOOPED and keys is not None:
            blocks[-1].finished = True
    return blocks


def read_thermo(path) -> list[dict]:
    """The thermo output of a finished LAMMPS log, via ``lammps.formats.LogFile``.

    Parameters
    ----------
    path : str or Path
        LAMMPS log file.

    Returns
    -------
    list of dict
        One dict per finished ``run``: thermo keyword -> numpy array.

    Raises
    ------
    LogError
        If the file is missing or unreadable, or holds no finished thermo block (a log killed in its
        first run: read it with :func:`thermo_blocks`).
    """
    path = existing_file(path, "log file", LogError)
    try:
        from lammps.formats import LogFile
    except ImportError as exc:
        raise LogError(f"reading logs needs the LAMMPS Python module: {exc}") from None
    try:
        log = LogFile(str(path))
    except Exception as exc:
        raise LogError(f"cannot parse log {str(path)!r}: {type(exc).__name__}: {exc}") from None
    runs = [{k: np.asarray(v, dtype=float) for k, v in run.items()} for run in log.runs]
    if not runs:
        raise LogError(f"log {str(path)!r} holds no thermo output")
    return runs


# ----------------------------------------------------------------------------- step -> time

def step_time_pairs(path) -> list[tuple[int, float]]:
    """``(step, time)`` of every thermo row of a log with ``Step`` and ``Time`` columns, killed logs included."""
    blocks = thermo_blocks(_text(path))
    timed = [b for b in blocks if "Time" in b.keys]
    pairs = [(int(s), float(t)) for b in timed for s, t in zip(b.column("Step"), b.column("Time"))
             if math.isfinite(s)]
    if not pairs:
        what = "lacks a 'Time' thermo column (use thermo_style custom step time ...)" if blocks else \
            "holds no thermo output"
        raise LogError(f"log {str(path)!r} {what}")
    return pairs


def last_step_time(text: str) -> tuple:
    """The last ``(step, time)`` of a log's thermo rows with Step and Time columns, or ``(None, None)``."""
    for block in reversed(thermo_blocks(text)):
        if "Time" in block.keys and block.rows:
            return int(block.column("Step")[-1]), float(block.column("Time")[-1])
    return None, None


def step_times(logs, steps) -> np.ndarray:
    """Times of dump steps from the ``Step`` and ``Time`` thermo columns of one or more logs of one run.

    With ``fix pfsph/dt`` the time step varies, so the dump's step numbers are not times.  The logs
    of a run resumed from a restart overlap at the steps after the restart; the later log (in
    the order given) wins.  A log cut off by a kill is read up to its last whole line.

    Parameters
    ----------
    logs : str or Path, or a sequence of them
        LAMMPS logs with ``thermo_style custom step time ...``.
    steps : array_like
        Dump step numbers.

    Returns
    -------
    numpy.ndarray
        Times, model units, linearly interpolated between thermo lines.

    Raises
    ------
    LogError
        A log without thermo lines or a Time column, or a dump step outside the logs' steps or in a
        gap between their thermo lines longer than the longest interval of any one log (a log
        that does not cover the dump).
    """
    if isinstance(logs, (str, Path)):
        logs = [logs]
    if not logs:
        raise LogError("step_times needs at least one log")
    table, longest = {}, 0
    for log in logs:
        pairs = step_time_pairs(log)
        table.update(pairs)
        steps_of_log = np.unique([s for s, _ in pairs])
        if steps_of_log.size > 1:
            longest = max(longest, int(np.diff(steps_of_log).max()))
    step = np.array(sorted(table), dtype=float)
    time = np.array([table[s] for s in sorted(table)])
    steps = np.asarray(steps, dtype=float)
    if steps.size and (steps.min() < step.min() or steps.max() > step.max()):
        raise LogError(f"dump steps {steps.min():g}..{steps.max():g} are outside the logs' "
                       f"{step.min():g}..{step.max():g}")
    if steps.size and step.size > 1:
        k = np.clip(np.searchsorted(step, steps), 1, step.size - 1)
        gap = step[k] - step[k - 1]
        if longest and np.any(gap > longest):
            bad = steps[gap > longest][0]
            raise LogError(f"dump step {bad:g} lies in a gap of {gap.max():g} steps between the logs' thermo lines "
                           "(a log of the run is missing?)")
    return np.interp(steps, step, time)


# ----------------------------------------------------------------------------- timings

@dataclass(frozen=True)
class LoopSummary:
    """A run's ``Loop time`` line and what LAMMPS prints after it.

    Attributes
    ----------
    seconds : float
        Loop time, s.
    procs, steps, atoms : int
        MPI ranks, steps and atoms of the run.
    cpu_pct : float
        ``% CPU use`` (NaN if absent).
    sections : dict
        Timer table, section name in lower case (pair, neigh, comm, modify, output, other) -> average
        time over the ranks, s.
    builds : int
        ``Neighbor list builds`` (-1 if absent).
    """

    seconds: float
    procs: int
    steps: int
    atoms: int
    cpu_pct: float
    sections: dict
    builds: int


def loop_summaries(text: str) -> list[LoopSummary]:
    """Every ``Loop time`` line of a log's text, each with the timer table and statistics that follow it."""
    matches = list(_LOOP.finditer(text))
    out = []
    for k, match in enumerate(matches):
        after = text[match.end():matches[k + 1].start() if k + 1 < len(matches) else len(text)]
        seconds, procs, steps, atoms = match.groups()
        cpu = _CPU.search(after)
        builds = _BUILDS.search(after)
        out.append(LoopSummary(seconds=float(seconds), procs=int(procs), steps=int(steps), atoms=int(atoms),
                               cpu_pct=float(cpu.group(1)) if cpu else float("nan"),
                               sections={name.lower(): float(avg) for name, _, avg in _SECTION.findall(after)},
                               builds=int(builds.group(1)) if builds else -1))
    return out


def loop_summary(text: str, which: int = 0) -> LoopSummary:
    """The ``Loop time`` line ``which`` (0: the first; -1: the last) of a log's text and its timer table.

    Raises
    ------
    LogError
        If the text has no such ``Loop time`` line.
    """
    loops = loop_summaries(text)
    try:
        return loops[which]
    except IndexError:
        raise LogError(f"the run printed {len(loops)} 'Loop time' line(s), none at index {which}") from None


def total_wall_seconds(text: str) -> float | None:
    """Seconds of the closing ``Total wall time: H:MM:SS`` line, or None for a log that has none."""
    m = _TOTAL.search(text)
    if m is None:
        return None
    hh, mm, ss = (int(g) for g in m.groups())
    return float(3600 * hh + 60 * mm + ss)


def lammps_version(text: str) -> str | None:
    """The version of the ``LAMMPS (...)`` banner, e.g. ``22 Jul 2025 - Update 4``."""
    m = _VERSION.search(text)
    return m.group(1) if m else None


def memory_per_rank(text: str) -> float | None:
    """The average of the first ``Per MPI rank memory allocation`` line, Mbytes."""
    m = _MEMORY.search(text)
    return float(m.group(1)) if m else None


# ----------------------------------------------------------------------------- how a run went

@dataclass
class LogScan:
    """What one LAMMPS log says about how its run went.

    Attributes
    ----------
    name : str
        The log (path or label).
    errors, warnings : list of str
        Lines starting with ``ERROR`` / ``WARNING`` (LAMMPS's, the decks', fix pfsph/check's).
    crashes : list of str
        Lines of the MPI launcher or the shell that mean the process died (:data:`CRASH_PATTERNS`).
    nonfinite : list of str
        Thermo rows holding a NaN or infinite value (``"step N: KEY = nan, ..."``).
    lost : list of str
        ``Lost atoms`` lines and falls of the ``Atoms`` thermo column (not in a log of the wall
        store, ``fix pfsph/wall/active ... store yes``, whose Atoms column counts held atoms).
    runs_started, runs_finished : int
        Thermo headers (one per ``run``) and ``Loop time`` lines.
    first_step, last_step : int or None
        The first and the last thermo step.
    complete : bool
        Whether the log ends with LAMMPS's ``Total wall time`` line.
    dangerous_builds : int
        Sum of the ``Dangerous builds`` counts of the runs.
    """

    name: str = ""
    errors: list = field(default_factory=list)
    warnings: list = field(default_factory=list)
    crashes: list = field(default_factory=list)
    nonfinite: list = field(default_factory=list)
    lost: list = field(default_factory=list)
    runs_started: int = 0
    runs_finished: int = 0
    first_step: int | None = None
    last_step: int | None = None
    complete: bool = False
    dangerous_builds: int = 0


def _scan_row(scan: LogScan, keys, values, atoms, held_only):
    """Take one thermo row into ``scan``; the new ``Atoms`` count."""
    row = dict(zip(keys, values))
    step = row.get("Step", math.nan)
    label = f"{int(step)}" if math.isfinite(step) else f"{step:g}"
    if math.isfinite(step):
        step = int(step)
        scan.first_step = step if scan.first_step is None else scan.first_step
        scan.last_step = step if scan.last_step is None else max(scan.last_step, step)
    bad = [k for k, v in row.items() if not math.isfinite(v)]
    if bad:
        scan.nonfinite.append(f"step {label}: " + ", ".join(f"{k} = {row[k]:g}" for k in bad))
    if "Atoms" in row and math.isfinite(row["Atoms"]) and not held_only:
        if atoms is not None and row["Atoms"] < atoms:
            scan.lost.append(f"step {label}: Atoms fell from {atoms:g} to {row['Atoms']:g}")
        return row["Atoms"]
    return atoms


def scan_log_text(text: str, name: str = "") -> LogScan:
    """Scan the text of a LAMMPS log (or its screen output); see :class:`LogScan`."""
    scan = LogScan(name=name)
    atoms = None
    held_only = False
    for kind, keys, payload in _events(text.splitlines()):
        if kind == _HEAD:
            scan.runs_started += 1
        elif kind == _ROW:
            atoms = _scan_row(scan, keys, payload, atoms, held_only)
        elif kind == _LOOPED:
            scan.runs_finished += 1
        elif _WALL_STORE.match(payload):
            held_only = True
        elif _ERROR.match(payload):
            scan.errors.append(payload.strip())
        elif WARNING_LINE.match(payload):
            scan.warnings.append(payload.strip())
            if _LOST.search(payload):
                scan.lost.append(payload.strip())
        elif _CRASH.search(payload):
            scan.crashes.append(payload.strip())
        elif _TOTAL.match(payload):
            scan.complete = True
        else:
            m = _DANGEROUS.match(payload)
            if m:
                scan.dangerous_builds += int(m.group(1))
    return scan


def scan_log(path) -> LogScan:
    """Scan a LAMMPS log file; see :class:`LogScan`."""
    path = existing_file(path, "log file", LogError)
    return scan_log_text(path.read_text(encoding="utf-8", errors="replace"), name=str(path))
