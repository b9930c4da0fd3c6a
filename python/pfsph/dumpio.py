"""Reading LAMMPS dumps and logs for pfsph analyses (and writing small test dumps).

Dumps are read with MDAnalysis (``format="LAMMPSDUMP"``); this module adds the
checks MDAnalysis does not make -- required columns present, last frame not
truncated -- and turns reader failures into :class:`~pfsph.errors.DumpError`.

MDAnalysis notes (2.11) that the analyses rely on:

* extra per-atom columns (``f_dens[1]``, ``c_stress[1]``, ...) are read with
  ``additional_columns`` and appear, sorted by atom id, in ``ts.data[name]``;
* positions are shifted so that the box starts at the origin;
* ``ts.time`` is the dump's step times ``dt`` (default 1); with a variable time
  step (``fix pfsph/dt``) take times from the log, :func:`step_times`.

Logs are parsed with ``lammps.formats.LogFile`` from the LAMMPS wheel.
"""

import warnings
from pathlib import Path

import numpy as np

from .errors import DumpError, LogError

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
    """
    path = Path(path)
    if not path.is_file():
        raise DumpError(f"dump file {str(path)!r} does not exist")
    with open(path, encoding="utf-8", errors="replace") as fh:
        for i, line in enumerate(fh):
            if line.startswith("ITEM: ATOMS"):
                return line.split()[2:]
            if i > 50:
                break
    raise DumpError(f"{str(path)!r} is not a LAMMPS text dump (no 'ITEM: ATOMS' header line)")


def _count_lines(path):
    n = 0
    last = b"\n"
    with open(path, "rb") as fh:
        while True:
            chunk = fh.read(1 << 20)
            if not chunk:
                break
            n += chunk.count(b"\n")
            last = chunk[-1:]
    return n + (last != b"\n")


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
        Compare the file's line count with the frames MDAnalysis found, so that a
        truncated last frame is an error rather than silently dropped.

    Returns
    -------
    MDAnalysis.Universe
        Extra columns are in ``universe.trajectory.ts.data``.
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
        raise DumpError(f"cannot read dump {str(path)!r}: {type(exc).__name__}: {exc}") from None
    if check_complete:
        expected = u.trajectory.n_frames * (9 + u.atoms.n_atoms)
        found = _count_lines(path)
        if found != expected:
            raise DumpError(
                f"dump {str(path)!r} is truncated or has a varying atom count: {found} lines, but "
                f"{u.trajectory.n_frames} complete frames of {u.atoms.n_atoms} atoms need {expected}"
            )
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


def read_log(path):
    """Thermo output of a LAMMPS log, via ``lammps.formats.LogFile``.

    Parameters
    ----------
    path : str or Path
        LAMMPS log file.

    Returns
    -------
    list of dict
        One dict per ``run``: thermo keyword -> numpy array.
    """
    path = Path(path)
    if not path.is_file():
        raise LogError(f"log file {str(path)!r} does not exist")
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


def step_times(log_path, steps):
    """Simulation time of dump steps, from the ``Step`` and ``Time`` thermo columns.

    With ``fix pfsph/dt`` the time step varies, so the dump's step numbers are
    not times; the log (``thermo_style custom step time ...``) gives them.

    Parameters
    ----------
    log_path : str or Path
        LAMMPS log.
    steps : array_like
        Dump step numbers.

    Returns
    -------
    numpy.ndarray
        Times, model units, linearly interpolated between thermo lines.
    """
    runs = read_log(log_path)
    step = np.concatenate([r["Step"] for r in runs if "Step" in r] or [np.empty(0)])
    if not all("Time" in r for r in runs):
        raise LogError(f"log {str(log_path)!r} lacks a 'Time' thermo column (use thermo_style custom step time ...)")
    time = np.concatenate([r["Time"] for r in runs])
    order = np.argsort(step, kind="stable")
    step, time = step[order], time[order]
    steps = np.asarray(steps, dtype=float)
    if steps.size and (steps.min() < step.min() or steps.max() > step.max()):
        raise LogError(
            f"dump steps {steps.min():g}..{steps.max():g} are outside the log's {step.min():g}..{step.max():g}"
        )
    return np.interp(steps, step, time)
