"""Shared helpers for the pfsph test suite.

Every test drives LAMMPS as a separate process (never the in-process Python
module), inside pytest's ``tmp_path``.  Import the helpers directly::

    from conftest import run_lammps, read_dump, write_data, parse_thermo

The helpers:

* :func:`run_lammps` -- run a deck of ``tests/decks/`` (or, for the few generated
  decks of the scaffolding, a text) in a folder with ``lmp`` (optionally under
  ``mpiexec -n N``), return a :class:`LammpsRun` with the log text, raising
  :class:`LammpsError` (with the log tail) on a non-zero exit.
* :func:`deck` -- the path of a deck of ``tests/decks/`` (tests/decks/README.md);
  :func:`model` -- the ``-var params`` of a model set (``inputs/params_<set>.lmp``,
  written from pfsph.params), which every deck that runs the model includes.
* :func:`read_dump` / :func:`read_dump_frames` -- read ``dump custom`` /
  ``write_dump custom`` text files into numpy arrays sorted by atom id.
* :func:`write_data` -- write a small ``atom_style atomic`` data file
  (with optional Velocities section).
* :func:`parse_thermo` -- thermo tables of a log as dicts of numpy arrays.
* :func:`load_kernel` -- the one Python kernel implementation,
  ``python/pfsph/kernel.py``, loaded by path (no reinstall needed).

Fixtures: ``lmp`` (``run_lammps`` bound to ``tmp_path``), ``kernel_module``.

LAMMPS text lives in ``tests/decks/`` (as LAMMPS's unittest keeps the inputs of its
tests as files): a test varies a deck through ``-var`` (``vars=``), never by
formatting its text.
"""

from __future__ import annotations

import importlib.util
import os
import shlex
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
#: the decks of the tests (tests/decks/README.md); every deck run from here gets ``-var decks DECKS``
DECKS = REPO / "tests" / "decks"
VENV_BIN = REPO / ".venv" / "bin"
#: LAMMPS executable (override with the environment variable PFSPH_LMP).
LMP = Path(os.environ.get("PFSPH_LMP", VENV_BIN / "lmp"))
#: mpiexec matching the wheel's MPICH (override with PFSPH_MPIEXEC, a command
#: line such as "mpirun --allow-run-as-root --oversubscribe").
MPIEXEC = os.environ.get("PFSPH_MPIEXEC", str(VENV_BIN / "mpiexec"))
#: plugin to load with ``plugin load`` at the top of every deck (PFSPH_PLUGIN),
#: for LAMMPS builds that do not auto-load LAMMPS_PLUGIN_PATH; empty: none.
PLUGIN = os.environ.get("PFSPH_PLUGIN", "")
KERNEL_PY = REPO / "python" / "pfsph" / "kernel.py"

# Keep runs to one thread each: the test machine has few shared cores.
_BASE_ENV = {"OMP_NUM_THREADS": "1"}


class LammpsError(RuntimeError):
    """LAMMPS exited with a non-zero status; ``.run`` holds the :class:`LammpsRun`."""

    def __init__(self, message: str, run: "LammpsRun"):
        super().__init__(message)
        self.run = run


@dataclass
class LammpsRun:
    """Result of :func:`run_lammps` (a CompletedProcess-like object).

    Attributes
    ----------
    args: the command line that was run.
    returncode: exit status of ``lmp`` / ``mpiexec``.
    stdout, stderr: captured screen output of rank 0 and error stream.
    log: text of the LAMMPS log file (``log.lammps`` in ``workdir``;
        the screen text if no log file was written).
    workdir: the folder the deck ran in (dumps and data files land here).
    deck: path of the input deck.
    """

    args: list
    returncode: int
    stdout: str
    stderr: str
    log: str
    workdir: Path
    deck: Path
    extra: dict = field(default_factory=dict)

    @property
    def output(self) -> str:
        """Log, stdout and stderr together (for searching error messages)."""
        return "\n".join((self.log, self.stdout, self.stderr))

    def thermo(self, index: int = -1) -> dict:
        """Thermo table number ``index`` of the log (default: the last run)."""
        tables = parse_thermo(self.log)
        if not tables:
            raise ValueError(f"no thermo output in log of {self.deck}")
        return tables[index]

    def path(self, name: str) -> Path:
        """Path of a file written by the run (relative to ``workdir``)."""
        return self.workdir / name

    def check_returncode(self) -> None:
        """Raise :class:`LammpsError` if the run failed."""
        if self.returncode != 0:
            raise LammpsError(
                f"LAMMPS failed (exit {self.returncode}) for {self.deck}\n"
                f"--- log tail ---\n{_tail(self.output)}",
                self,
            )


def _tail(text: str, nlines: int = 40) -> str:
    lines = [ln for ln in text.splitlines() if ln.strip()]
    return "\n".join(lines[-nlines:])


def deck(name: str) -> Path:
    """The deck ``tests/decks/<name>`` (its path; raises if there is none)."""
    path = DECKS / name
    if not path.is_file():
        raise FileNotFoundError(f"no deck {name} in {DECKS}")
    return path


def model(name: str = "calibrated") -> dict:
    """``{"params": <include file>}``: the ``-var params`` of the model set ``name`` (calibrated, paper)."""
    from pfsph.decks import include_path

    return {"params": str(include_path(name))}


def run_lammps(
    deck_text: "str | Path",
    tmp_path: Path | str,
    nprocs: int = 1,
    vars: Mapping[str, object] | None = None,
    check: bool = True,
    *,
    name: str | None = None,
    timeout: float = 120.0,
    extra_args: Sequence[str] = (),
    nocite: bool = True,
) -> LammpsRun:
    """Run a LAMMPS deck in ``tmp_path`` and return a :class:`LammpsRun`.

    Parameters
    ----------
    deck_text: the input deck: a file (a :class:`~pathlib.Path`, normally ``deck(name)``), run where
        it is, or the text of a deck generated by the test scaffolding, written into ``tmp_path``.
        Paths inside the deck are relative to ``tmp_path``, the working directory of the run; a
        file deck reaches the other files of ``tests/decks/`` as ``${decks}/...``.
    tmp_path: folder to run in (created if missing).
    nprocs: MPI ranks; ``> 1`` runs under the venv's ``mpiexec -n nprocs``.
    vars: LAMMPS index variables, passed as ``-var NAME VALUE`` (a sequence
        value gives several words); ``decks`` is always passed (``DECKS``).
    check: raise :class:`LammpsError` with the log tail if exit != 0.
    name: file name of the deck's log (``<stem>.log``; several runs may share one folder) and of a
        text deck (default: the deck file's name, ``in.lmp`` for a text).
    timeout: seconds before the run is killed (raises subprocess.TimeoutExpired).
    extra_args: further command-line words for ``lmp``.
    nocite: pass ``-nocite`` (no citation reminder; a later ``-cite`` does not undo it).
    """
    workdir = Path(tmp_path)
    workdir.mkdir(parents=True, exist_ok=True)
    if isinstance(deck_text, Path):
        source = deck_text.resolve()
        name = name or source.name
        if PLUGIN:
            # the plugin first, then the deck as it is (an included file keeps its own jump SELF)
            path = workdir / f"{Path(name).stem}.plugin.lmp"
            path.write_text(f"plugin load {PLUGIN}\ninclude {source}\n")
            infile = path
        else:
            infile = source
        deck_path = source
    else:
        name = name or "in.lmp"
        deck_path = infile = workdir / name
        infile.write_text(f"plugin load {PLUGIN}\n{deck_text}" if PLUGIN else deck_text)
    logfile = workdir / (Path(name).stem + ".log")
    if logfile.exists():
        logfile.unlink()
    args = [str(LMP), "-in", str(infile), "-log", logfile.name, *(["-nocite"] if nocite else [])]
    for key, value in {"decks": DECKS, **(vars or {})}.items():
        words = [str(v) for v in value] if isinstance(value, (list, tuple)) else [str(value)]
        args += ["-var", str(key), *words]
    args += list(extra_args)
    if nprocs > 1:
        args = [*shlex.split(MPIEXEC), "-n", str(nprocs), *args]
    env = dict(os.environ)
    env.update(_BASE_ENV)
    proc = subprocess.run(
        args, cwd=workdir, capture_output=True, text=True, timeout=timeout, env=env
    )
    log = logfile.read_text(errors="replace") if logfile.exists() else proc.stdout
    run = LammpsRun(args, proc.returncode, proc.stdout, proc.stderr, log, workdir, deck_path)
    if check:
        run.check_returncode()
    return run


# ---------------------------------------------------------------------------
# log parsing


def parse_thermo(log_text: str) -> list[dict]:
    """Thermo tables of a LAMMPS log, one dict per ``run`` (:func:`pfsph.lammps_log.thermo_blocks`).

    Each dict maps a column name as printed in the header (``Step``, ``PotEng``,
    ``f_dens``, ``v_x`` ...) to a float numpy array; the last run of a killed log is
    there too, and messages between rows are skipped.  Use ``thermo_modify format
    float %.17g`` in decks that compare numbers.
    """
    from pfsph.lammps_log import thermo_blocks

    return [block.as_dict() for block in thermo_blocks(log_text)]


# ---------------------------------------------------------------------------
# dump files


@dataclass
class DumpFrame:
    """One snapshot of a ``dump custom`` file, rows sorted by ``id``.

    ``data`` maps column names (as in the ITEM: ATOMS line, e.g. ``fx`` or
    ``f_dens[1]``) to numpy arrays; ``frame["fx"]`` is a shortcut.
    ``box`` is a (3, 2) array of lo/hi bounds (orthogonal boxes), ``boundary``
    the boundary words (``pp pp pp``).
    """

    timestep: int
    natoms: int
    box: np.ndarray
    boundary: list
    data: dict

    def __getitem__(self, key: str) -> np.ndarray:
        return self.data[key]

    def __contains__(self, key: str) -> bool:
        return key in self.data

    @property
    def columns(self) -> list:
        return list(self.data)

    def vec(self, *names: str) -> np.ndarray:
        """Columns stacked as an (N, len(names)) array, e.g. ``vec('fx','fy','fz')``."""
        return np.column_stack([self.data[n] for n in names])

    @property
    def volume(self) -> float:
        return float(np.prod(self.box[:, 1] - self.box[:, 0]))


def read_dump_frames(path: Path | str) -> list[DumpFrame]:
    """All snapshots of a ``dump custom`` text file (each sorted by id)."""
    lines = Path(path).read_text().splitlines()
    frames: list[DumpFrame] = []
    k = 0
    while k < len(lines):
        if not lines[k].startswith("ITEM: TIMESTEP"):
            k += 1
            continue
        timestep = int(lines[k + 1])
        assert lines[k + 2].startswith("ITEM: NUMBER OF ATOMS"), lines[k + 2]
        natoms = int(lines[k + 3])
        bounds_line = lines[k + 4].split()
        boundary = bounds_line[3:] if "xy" not in bounds_line else bounds_line[6:]
        box = np.array([[float(v) for v in lines[k + 5 + d].split()[:2]] for d in range(3)])
        cols = lines[k + 8].split()[2:]
        start = k + 9
        body = lines[start : start + natoms]
        arr = np.array([[float(v) for v in ln.split()] for ln in body], dtype=float)
        arr = arr.reshape(natoms, len(cols))
        if "id" in cols:
            arr = arr[np.argsort(arr[:, cols.index("id")], kind="stable")]
        data = {}
        for j, c in enumerate(cols):
            col = arr[:, j]
            data[c] = col.astype(np.int64) if c in ("id", "type", "mol", "proc") else col
        frames.append(DumpFrame(timestep, natoms, box, boundary, data))
        k = start + natoms
    if not frames:
        raise ValueError(f"no snapshot in dump file {path}")
    return frames


def read_dump(path: Path | str, index: int = -1) -> DumpFrame:
    """Snapshot number ``index`` (default the last) of a dump file, sorted by id."""
    return read_dump_frames(path)[index]


def compare_fluid(a, b):
    """Largest |a - b| of fluid x and v, each over the largest |a|, of two full-precision frames (ids, types and
    the fluid's image flags must be equal): the wall economy's tests."""
    fluid = a["type"] == 1
    assert np.array_equal(a["id"], b["id"]) and np.array_equal(a["type"], b["type"])
    for k in ("ix", "iy", "iz"):
        assert np.array_equal(a[k][fluid], b[k][fluid]), f"image flags {k} differ"
    pos = max(np.abs(a[k][fluid] - b[k][fluid]).max() for k in "xyz") / max(np.abs(a[k][fluid]).max() for k in "xyz")
    vel = max(np.abs(a[k][fluid] - b[k][fluid]).max() for k in ("vx", "vy", "vz")) / \
        max(np.abs(a[k][fluid]).max() for k in ("vx", "vy", "vz"))
    return pos, vel


# ---------------------------------------------------------------------------
# data files


def _fmt(value) -> str:
    """Shortest round-trip text of a float."""
    return repr(float(value))


def write_data(
    path: Path | str,
    positions,
    types,
    masses: Mapping[int, float] | Sequence[float],
    box,
    velocities=None,
    ids=None,
    ntypes: int | None = None,
    title: str = "pfsph test data",
) -> Path:
    """Write an ``atom_style atomic`` data file with full float precision.

    Parameters
    ----------
    positions: (N, 3) coordinates.
    types: (N,) integer atom types (1-based).
    masses: per-type masses, as {type: mass} or a sequence for types 1..n.
    box: (3, 2) lo/hi bounds, or a length-3 sequence of box lengths (lo = 0).
    velocities: optional (N, 3); adds a Velocities section.
    ids: optional atom ids (default 1..N).
    ntypes: number of atom types (default: the largest of types/masses).
    Returns the path written.
    """
    x = np.asarray(positions, dtype=float).reshape(-1, 3)
    t = np.asarray(types, dtype=int).reshape(-1)
    n = len(x)
    if len(t) != n:
        raise ValueError("positions and types differ in length")
    idx = np.arange(1, n + 1) if ids is None else np.asarray(ids, dtype=int)
    if isinstance(masses, Mapping):
        mass_items = sorted((int(k), float(v)) for k, v in masses.items())
    else:
        mass_items = [(k + 1, float(v)) for k, v in enumerate(masses)]
    nt = ntypes or max([int(t.max()) if n else 1] + [k for k, _ in mass_items])
    b = np.asarray(box, dtype=float)
    if b.shape == (3,):
        b = np.column_stack([np.zeros(3), b])
    g = _fmt
    out = [title, "", f"{n} atoms", f"{nt} atom types", ""]
    for d, name in enumerate("xyz"):
        out.append(f"{g(b[d, 0])} {g(b[d, 1])} {name}lo {name}hi")
    out += ["", "Masses", ""]
    out += [f"{k} {g(m)}" for k, m in mass_items]
    out += ["", "Atoms # atomic", ""]
    out += [f"{i} {ty} {g(p[0])} {g(p[1])} {g(p[2])}" for i, ty, p in zip(idx, t, x)]
    if velocities is not None:
        v = np.asarray(velocities, dtype=float).reshape(n, 3)
        out += ["", "Velocities", ""]
        out += [f"{i} {g(u[0])} {g(u[1])} {g(u[2])}" for i, u in zip(idx, v)]
    out.append("")
    path = Path(path)
    path.write_text("\n".join(out))
    return path


# ---------------------------------------------------------------------------
# decks


#: ``run 0`` of the model set ``-var params`` on the data file ``-var data`` (fluid type 1, wall type 2), fluid-wall
#: strength ``-var ssf``: ``forces.txt`` holds every atom's id type x y z fx fy fz rho P, sorted by id
STEP0 = DECKS / "step0.lmp"


# ---------------------------------------------------------------------------
# kernel module


def load_kernel():
    """``python/pfsph/kernel.py`` loaded by path as module ``pfsph_kernel_src``."""
    name = "pfsph_kernel_src"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, KERNEL_PY)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


# ---------------------------------------------------------------------------
# fixtures


@pytest.fixture
def lmp(tmp_path):
    """``run_lammps`` with ``tmp_path`` bound: ``lmp(deck, nprocs=2, vars={...})``."""

    def _run(deck_text, nprocs=1, vars=None, check=True, **kw):
        return run_lammps(deck_text, tmp_path, nprocs=nprocs, vars=vars, check=check, **kw)

    return _run


@pytest.fixture(scope="session")
def kernel_module():
    """The Python kernel implementation (``python/pfsph/kernel.py``)."""
    return load_kernel()
