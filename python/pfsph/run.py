"""Run LAMMPS input decks with the pfsph plugin, as a subprocess.

One place that knows how to start ``lmp`` (serial or under the wheel's
``mpiexec``), pass ``-var`` parameters, show progress from the thermo output
and turn a failed run into an exception that quotes LAMMPS's ``ERROR`` line.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from .decks import find_deck, include_path
from .errors import MissingFileError, ParameterError, PfsphError
from .lammps_log import THERMO_STEP, total_wall_seconds
from .plugin import lammps_environment


class LammpsRunError(PfsphError, RuntimeError):
    """LAMMPS stopped with an error; the message carries its ERROR line."""


@dataclass
class RunResult:
    """What a finished run left behind."""

    workdir: Path
    log: Path
    output: str
    wall_seconds: float | None


def lmp_command(nprocs: int = 1) -> list[str]:
    """``lmp`` of the active environment, behind ``mpiexec -n nprocs`` when nprocs > 1."""
    if nprocs < 1:
        raise ParameterError(f"nprocs must be >= 1, not {nprocs}")
    bindir = str(Path(sys.executable).parent)
    lmp = shutil.which("lmp", path=bindir) or shutil.which("lmp")
    if lmp is None:
        raise MissingFileError("no 'lmp' executable found: pip install lammps==2025.7.22.4.0")
    if nprocs == 1:
        return [lmp]
    mpiexec = shutil.which("mpiexec", path=bindir) or shutil.which("mpiexec")
    if mpiexec is None:
        raise MissingFileError("no 'mpiexec' found: pip install mpich")
    return [mpiexec, "-n", str(nprocs), lmp]


def run_deck(deck, workdir, variables=None, nprocs=1, total_steps=None, progress=False,
             log_name="log.lammps", timeout=None, params="calibrated", extra_args=(),
             extra_env=None) -> RunResult:
    """Run ``lmp -in deck`` in ``workdir``.

    Parameters
    ----------
    deck : str or Path
        Input deck file.
    workdir : str or Path
        Folder the run writes into (created if missing).
    variables : dict, optional
        ``-var NAME VALUE`` pairs.
    nprocs : int, optional
        MPI ranks.
    total_steps : int, optional
        Steps the deck runs in all, for the progress bar.
    progress : bool, optional
        Show a tqdm progress bar driven by the thermo step column.
    log_name : str, optional
        LAMMPS log file name inside ``workdir``.
    timeout : float, optional
        Seconds before the run is stopped.
    params : str, optional
        Model parameter set whose include file (``inputs/params_<params>.lmp``, written from
        :mod:`pfsph.params`) is passed as ``-var params PATH``: ``calibrated`` (default) or ``paper``.
        A ``params`` entry in ``variables`` wins; ``None`` passes none.
    extra_args : sequence of str, optional
        More ``lmp`` command-line arguments, e.g. ``["-sf", "omp", "-pk", "omp", "2"]``.
    extra_env : dict, optional
        Environment variables to set for the run (e.g. ``OMP_NUM_THREADS``).

    Returns
    -------
    RunResult

    Raises
    ------
    LammpsRunError
        If LAMMPS exits non-zero; the message quotes its ERROR line.
    MissingFileError
        If the deck, ``lmp`` or ``mpiexec`` is missing (a :class:`FileNotFoundError` too).
    """
    deck = Path(deck).resolve()
    if not deck.is_file():
        raise MissingFileError(f"input deck {str(deck)!r} does not exist")
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = lmp_command(nprocs) + ["-in", str(deck), "-log", log_name, "-nocite"] + [str(a) for a in extra_args]
    variables = dict(variables or {})
    if params is not None and "params" not in variables:
        variables["params"] = include_path(params)
    if "inputs" not in variables:
        # the folder of the decks' include files (inputs/pfsph_model.lmp, inputs/start_or_resume.lmp): the
        # deck's own where it holds them, else inputs/ as find_deck finds it (a deck without include files
        # ignores the variable)
        folder = deck.parent
        if not (folder / "pfsph_model.lmp").is_file():
            try:
                folder = find_deck("pfsph_model.lmp").parent
            except MissingFileError:
                folder = None
        if folder is not None:
            variables["inputs"] = folder
    for name, value in variables.items():
        cmd += ["-var", str(name), str(value)]

    bar = None
    if progress and total_steps:
        from tqdm import tqdm

        bar = tqdm(total=int(total_steps), unit="step", desc=deck.stem, leave=True)
    lines = []
    env = lammps_environment()
    env.update({str(k): str(v) for k, v in (extra_env or {}).items()})
    proc = subprocess.Popen(cmd, cwd=workdir, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, bufsize=1)
    try:
        for line in proc.stdout:
            lines.append(line)
            if bar is not None:
                m = THERMO_STEP.match(line)
                if m and int(m.group(1)) > bar.n:
                    bar.update(min(int(m.group(1)), bar.total) - bar.n)
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise LammpsRunError(f"LAMMPS run of {deck.name} exceeded {timeout} s") from None
    finally:
        if bar is not None:
            bar.close()
    output = "".join(lines)
    if proc.returncode != 0:
        errors = [ln.strip() for ln in lines if ln.startswith("ERROR")]
        detail = errors[0] if errors else "".join(lines[-10:])
        raise LammpsRunError(f"LAMMPS run of {deck.name} failed (exit {proc.returncode}): {detail}")
    return RunResult(workdir=workdir, log=workdir / log_name, output=output,
                     wall_seconds=total_wall_seconds(output))
