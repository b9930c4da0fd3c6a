"""Reading LAMMPS dumps and data files for pfsph analyses (and writing small test dumps).

Dumps are read with MDAnalysis (``format="LAMMPSDUMP"``); this module adds the
checks MDAnalysis does not make -- required columns present, no frame truncated --
and turns reader failures into :class:`~pfsph.errors.DumpError` that say what is
wrong and where (frame, timestep, line), :func:`frame_problem`.  LAMMPS data files
(``atom_style atomic``) are read back into a :class:`~pfsph.scene.Scene` with
:func:`read_data`.

MDAnalysis notes (2.11) that the analyses rely on:

* extra per-atom columns (``f_dens[1]``, ``c_stress[1]``, ...) are read with
  ``additional_columns`` and appear, sorted by atom id, in ``ts.data[name]``;
* positions are shifted so that the box starts at the origin;
* ``ts.time`` is the dump's step times ``dt`` (default 1); with a variable time
  step (``fix pfsph/dt``) take times from the log, :func:`pfsph.lammps_log.step_times`.

Logs are read by :mod:`pfsph.lammps_log`.
"""

import warnings
from itertools import islice
from pathlib import Path

import numpy as np

from .errors import DumpError, existing_file

#: Columns every pfsph analysis needs.
BASE_COLUMNS = ("id", "type", "x", "y", "z")
#: Per-atom virial stress times volume from ``compute stress/atom NULL``.
STRESS_COLUMNS = ("c_stress[1]", "c_stress[2]", "c_stress[3]")
#: Density and pressure from ``fix pfsph/density``.
DENSITY_COLUMNS = ("f_dens[1]", "f_dens[2]")


def dump_columns(path):
    """Column names of the first frame of a LAMMPS text dump.

    Parameters
    ----------
    path : str or Path
        Dump file.

    Returns
    -------
    list of str

    Raises
    ------
    DumpError
        If the file is missing, empty, not a text dump, or ends inside its first header.
    """
    path = existing_file(path, "dump file", DumpError)
    with open(path, encoding="utf-8", errors="replace") as fh:
        for i, line in enumerate(fh):
            if line.startswith("ITEM: ATOMS"):
                return line.split()[2:]
            if i > 50:
                break
    if path.stat().st_size == 0:
        raise DumpError(f"dump file {str(path)!r} is empty")
    with open(path, encoding="utf-8", errors="replace") as fh:
        looks_like_dump = fh.readline().startswith(_HEADER[0])
    problem = frame_problem(path) if looks_like_dump else None
    raise DumpError(problem or f"{str(path)!r} is not a LAMMPS text dump (no 'ITEM: ATOMS' header line)")


#: The nine header lines of a frame of a ``dump custom`` text file: the item each
#: starts with, None for a value line (timestep, atom count, box bounds).
_HEADER = ("ITEM: TIMESTEP", None, "ITEM: NUMBER OF ATOMS", None, "ITEM: BOX BOUNDS", None, None, None,
           "ITEM: ATOMS")


def frame_problem(path):
    """What is wrong with the frames of a LAMMPS text dump, or None if every frame is whole.

    Reads the whole file: every frame must have the nine header lines of
    ``dump custom``, then as many atom lines as its atom count, each with one
    value per column, and all frames the same atom count.

    Parameters
    ----------
    path : str or Path
        The LAMMPS text dump to check.

    Returns
    -------
    str or None
        The first problem, naming the frame (counted from 1), its timestep and the
        line, e.g. ``dump 'x.dump' is truncated: frame 3 (timestep 600) has 120 of
        1289 atom lines (the file ends at line 2820)``.
    """
    where = f"dump {str(path)!r}"
    n_first = None
    with open(path, encoding="utf-8", errors="replace") as fh:
        lines = enumerate(fh, start=1)
        for frame, first in enumerate(lines, start=1):
            header = [first, *islice(lines, len(_HEADER) - 1)]
            at = f"frame {frame}" + (f" (timestep {header[1][1].strip()})" if len(header) > 1 else "")
            for (lineno, text), item in zip(header, _HEADER):
                if item is not None and not text.startswith(item):
                    more = lineno == first[0] and frame > 1 and not text.startswith("ITEM:")
                    return (f"{where}: line {lineno} should start with {item!r} (frame {frame}) but reads "
                            f"{text.strip()[:60]!r}"
                            + (f": frame {frame - 1} has more than its {n_first} atom lines" if more else ""))
            if len(header) < len(_HEADER):
                return f"{where} is truncated: it ends inside the header of {at} at line {header[-1][0]}"
            lineno, count = header[3]
            if not count.strip().isdigit():
                return f"{where}: line {lineno} should hold the atom count of frame {frame} but reads {count.strip()!r}"
            n_atoms = int(count)
            n_first = n_atoms if n_first is None else n_first
            if n_atoms != n_first:
                return (f"{where}: {at} has {n_atoms} atoms but frame 1 has {n_first}; "
                        "the analyses need the same atoms in every frame")
            problem = _atom_lines_problem(where, lines, at, n_atoms, len(header[8][1].split()) - 2, header[8][0])
            if problem:
                return problem
    return None


def _atom_lines_problem(where, lines, at, n_atoms, n_columns, lineno):
    """Read the ``n_atoms`` atom lines of frame ``at`` from ``lines``; what is wrong with them, or None."""
    got = 0
    for lineno, text in islice(lines, n_atoms):
        got += 1
        have = len(text.split())
        if have != n_columns:
            if next(lines, None) is None:
                return (f"{where} is truncated: {at} ends inside atom line {got} of {n_atoms}, at line "
                        f"{lineno}, which has {have} of {n_columns} columns")
            return f"{where}: line {lineno} (atom line {got} of {at}) has {have} of {n_columns} columns"
    if got < n_atoms:
        return f"{where} is truncated: {at} has {got} of {n_atoms} atom lines (the file ends at line {lineno})"
    return None


def _count_lines(path):
    """Number of lines of a file, and its last line if it does not end with a newline (else None)."""
    n = 0
    with open(path, "rb") as fh:
        while True:
            chunk = fh.read(1 << 20)
            if not chunk:
                break
            n += chunk.count(b"\n")
        fh.seek(max(0, fh.tell() - 4096))
        tail = fh.read()
    if not tail or tail.endswith(b"\n"):
        return n, None
    return n + 1, tail.rsplit(b"\n", 1)[-1].decode("utf-8", "replace")


def open_dump(path, columns=(), check_complete=True):
    """Open a LAMMPS dump as an MDAnalysis Universe, with pfsph's checks.

    Parameters
    ----------
    path : str or Path
        LAMMPS ``dump custom`` text file with at least ``id type x y z``.
    columns : sequence of str, optional
        Extra per-atom columns the analysis needs (e.g. :data:`STRESS_COLUMNS`);
        a missing one raises :class:`~pfsph.errors.DumpError` naming it.
    check_complete : bool, optional
        Compare the file's line count with the frames MDAnalysis found, and check
        that its last line is whole, so that a truncated last frame is an error
        rather than silently dropped.

    Returns
    -------
    MDAnalysis.Universe
        Extra columns are in ``universe.trajectory.ts.data``.

    Raises
    ------
    DumpError
        If the dump is missing, lacks a column, or is truncated or malformed; the
        message says where (:func:`frame_problem`).
    """
    import MDAnalysis as mda

    path = Path(path)
    have = dump_columns(path)
    coords = {"x", "y", "z"} <= set(have) or {"xu", "yu", "zu"} <= set(have)
    missing = [c for c in ("id", "type") if c not in have] + ([] if coords else ["x y z"])
    missing += [c for c in columns if c not in have]
    if missing:
        raise DumpError(
            f"dump {str(path)!r} lacks column(s) {', '.join(missing)}; it has: {' '.join(have)}"
        )
    extra = [c for c in have if c not in ("id", "type", "x", "y", "z", "xu", "yu", "zu",
                                           "vx", "vy", "vz", "fx", "fy", "fz")]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            u = mda.Universe(str(path), format="LAMMPSDUMP", additional_columns=extra or None, dt=1.0)
    except Exception as exc:
        raise DumpError(frame_problem(path)
                        or f"cannot read dump {str(path)!r}: {type(exc).__name__}: {exc}") from None
    if check_complete:
        expected = u.trajectory.n_frames * (len(_HEADER) + u.atoms.n_atoms)
        found, unterminated = _count_lines(path)
        if found != expected or (unterminated is not None and len(unterminated.split()) != len(have)):
            raise DumpError(frame_problem(path) or (
                f"dump {str(path)!r} is truncated or has a varying atom count: {found} lines, but "
                f"{u.trajectory.n_frames} complete frames of {u.atoms.n_atoms} atoms need {expected}"))
    return u


def write_dump(path, frames, box, columns=("id", "type", "x", "y", "z")):
    """Write a LAMMPS text dump (used for synthetic test data; LAMMPS writes real ones).

    Parameters
    ----------
    path : str or Path
        Output file.
    frames : sequence of (int, numpy.ndarray)
        ``(step, table)`` per frame, ``table`` of shape (N, len(columns)).
    box : array_like, shape (3, 2)
        Box bounds, h; x, y periodic, z fixed.
    columns : sequence of str
        Column names, starting with ``id type``.
    """
    box = np.asarray(box, dtype=float).reshape(3, 2)
    with open(path, "w", encoding="ascii") as fh:
        for step, table in frames:
            table = np.asarray(table, dtype=float)
            fh.write(f"ITEM: TIMESTEP\n{int(step)}\nITEM: NUMBER OF ATOMS\n{len(table)}\n")
            fh.write("ITEM: BOX BOUNDS pp pp fm\n")
            for lo, hi in box:
                fh.write(f"{lo:.10g} {hi:.10g}\n")
            fh.write("ITEM: ATOMS " + " ".join(columns) + "\n")
            fmt = ["%d", "%d"] + ["%.8g"] * (len(columns) - 2)
            np.savetxt(fh, table, fmt=fmt)


def data_atom_count(path) -> int:
    """The atom count of a LAMMPS data file's header (``N atoms``), without reading its atoms; 0 if absent."""
    with open(path, encoding="ascii", errors="replace") as fh:
        for line in fh:
            if line.strip().endswith("atoms"):
                return int(line.split()[0])
    return 0


def read_data(path):
    """Read a LAMMPS data file (``atom_style atomic``) into a :class:`~pfsph.scene.Scene`.

    Parameters
    ----------
    path : str or Path
        Data file, e.g. written by :meth:`pfsph.scene.Scene.write`, or by ``write_data``
        at the end of the deck of :func:`pfsph.scene.relaxation_deck`.

    Returns
    -------
    Scene
        Positions (h) and types, sorted by atom id; the box (h) from the file's
        header; ``metadata`` ``{"kind": "read", "source": path}``.

    Raises
    ------
    DumpError
        If the file is missing, unreadable or lacks box bounds.
    """
    import MDAnalysis as mda

    from .scene.core import Scene

    path = existing_file(path, "data file", DumpError)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            u = mda.Universe(str(path), format="DATA", atom_style="id type x y z")
    except Exception as exc:
        raise DumpError(f"cannot read LAMMPS data file {str(path)!r}: {exc}") from None
    box = np.zeros((3, 2))
    with open(path, encoding="utf-8", errors="replace") as fh:
        for line in fh:
            parts = line.split()
            if len(parts) >= 4 and parts[2] in ("xlo", "ylo", "zlo"):
                box["xyz".index(parts[2][0])] = [float(parts[0]), float(parts[1])]
            if parts[:1] == ["Atoms"]:
                break
    if not np.all(box[:, 1] > box[:, 0]):
        raise DumpError(f"data file {str(path)!r} lacks xlo/ylo/zlo box bounds")
    order = np.argsort(u.atoms.ids)
    pos = u.atoms.positions[order].astype(float)
    types = u.atoms.types[order].astype(int)
    return Scene(pos, types, box, metadata={"kind": "read", "source": str(path)})
