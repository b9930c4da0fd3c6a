"""Run LAMMPS input decks with the pfsph plugin, as a subprocess: the one deck runner.

One place that knows how to start ``lmp`` (serial or under the wheel's
``mpiexec``), pass ``-var`` parameters, show progress from the thermo output
and turn a failed run into an exception that quotes LAMMPS's ``ERROR`` line:
:func:`run_deck` for one run; :func:`run_resumable` for a run of a campaign,
which resumes a killed attempt from its last restart file, starts a changed
setup from scratch (:func:`setup_id`), and records the cost of every attempt.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from .decks import find_deck, include_path
from .dumpio import data_atom_count
from .errors import MissingFileError, ParameterError, PfsphError
from .lammps_log import THERMO_STEP, scan_log_text, total_wall_seconds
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


def lmp_command(nprocs: int = 1, lmp: str | Path | None = None) -> list[str]:
    """``lmp`` of the active environment, behind ``mpiexec -n nprocs`` when nprocs > 1.

    ``lmp`` names another LAMMPS executable (e.g. a build from source, as ``pfsph bench --lmp``); it runs
    under the ``mpiexec`` beside it or on PATH (its own MPI), never the environment's MPICH.
    """
    if nprocs < 1:
        raise ParameterError(f"nprocs must be >= 1, not {nprocs}")
    if lmp is not None:
        path = Path(lmp)
        if not (path.is_file() and os.access(path, os.X_OK)):
            raise MissingFileError(f"lmp = {str(lmp)!r} is no executable file")
        if nprocs == 1:
            return [str(path)]
        mpiexec = shutil.which("mpiexec", path=str(path.parent)) or shutil.which("mpiexec")
        if mpiexec is None:
            raise MissingFileError(f"no 'mpiexec' beside {str(lmp)!r} or on PATH")
        return [mpiexec, "-n", str(nprocs), str(path)]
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
             extra_env=None, lmp=None) -> RunResult:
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
    lmp : str or Path, optional
        Another LAMMPS executable (:func:`lmp_command`), run in the caller's environment as it is: the
        installed plugin is not put on its ``LAMMPS_PLUGIN_PATH`` (a build from source has the styles
        in itself, or its own plugin).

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
    cmd = lmp_command(nprocs, lmp) + ["-in", str(deck), "-log", log_name, "-nocite"] + [str(a) for a in extra_args]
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
    env = lammps_environment() if lmp is None else dict(os.environ)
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


# ----------------------------------------------------------------------------- a run that resumes

def restart_files(workdir: Path, pattern: str | None) -> list:
    """The non-empty restart files of ``pattern`` in ``workdir``, newest (highest step) first."""
    if not pattern:
        return []
    files = [p for p in workdir.glob(pattern) if p.is_file() and p.stat().st_size > 0]

    def step(path):
        numbers = re.findall(r"\d+", path.name)
        return (int(numbers[-1]) if numbers else -1, path.stat().st_mtime)

    return sorted(files, key=step, reverse=True)


def read_attempts(workdir: Path) -> list:
    """The entries of ``workdir/attempts.jsonl``, one per attempt (unreadable lines skipped)."""
    path = workdir / "attempts.jsonl"
    if not path.is_file():
        return []
    out = []
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            entry = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(entry, dict):
            out.append(entry)
    return out


#: the deck's include files of inputs/ (pfsph_model.lmp, start_or_resume.lmp): ``include ${inputs}/NAME``
INCLUDE_RE = re.compile(r"^\s*include\s+\$\{inputs\}/(\S+)", re.M)


def setup_id(deck: Path, variables: dict) -> str:
    """What an attempt ran: a hash of the deck, the -var values and the files that ``params`` and ``data``
    name, and the include files the deck takes from the folder ``inputs`` names.  Attempts with the same id
    can resume each other's restart files."""
    text = Path(deck).read_bytes()
    h = hashlib.sha256(text)
    for name in sorted(variables):
        value = str(variables[name])
        h.update(f"\0{name}={value}".encode())
        if name in ("params", "data") and Path(value).is_file():
            h.update(Path(value).read_bytes())
    if "inputs" in variables:
        for include in INCLUDE_RE.findall(text.decode(errors="replace")):
            path = Path(str(variables["inputs"])) / include
            if path.is_file():
                h.update(f"\0{include}\0".encode() + path.read_bytes())
    return h.hexdigest()[:16]


def retire_stale(workdir: Path, setup: str, keep=()) -> Path | None:
    """If the last attempt recorded in ``workdir`` ran another setup, move every file of the folder (but
    ``keep`` and earlier ``stale.*``) into a new ``stale.<k>/`` and return it; else None.  Attempts recorded
    without a setup (before setups were recorded) count as this one."""
    attempts = read_attempts(workdir)
    if not attempts or attempts[-1].get("setup") in (None, setup):
        return None
    k = 1
    while (workdir / f"stale.{k}").exists():
        k += 1
    dest = workdir / f"stale.{k}"
    dest.mkdir()
    for p in sorted(workdir.iterdir()):
        if p.name in keep or p.name.startswith("stale."):
            continue
        os.replace(p, dest / p.name)
    return dest


def _attempt(deck, workdir, variables, ranks, restart, attempt, setup, log_name, total_steps, echo):
    """One LAMMPS process of a resumable run; returns (exit status, first and last thermo step, ERROR lines,
    wall s, log name)."""
    variables = dict(variables)
    if restart is not None:
        variables["restart"] = restart.name  # LAMMPS runs in the run folder
        step = re.findall(r"\d+", restart.name)
        log_name = f"log.from{step[-1]}.lammps" if step else f"log.{attempt}.lammps"
    with open(workdir / "attempts.jsonl", "a", encoding="utf-8") as fh:
        fh.write(json.dumps({"attempt": attempt, "start": time.time(), "host": os.uname().nodename,
                             "restart": restart.name if restart else None, "log": log_name,
                             "setup": setup}) + "\n")
    # the log is written here, line by line as LAMMPS prints it, not by LAMMPS: LAMMPS buffers its log
    # file, and a run killed by SIGKILL would lose the thermo lines of its last minutes (the analyses
    # need the times of every dumped step)
    cmd = lmp_command(ranks) + ["-in", str(deck), "-log", "none", "-nocite"]
    for name, value in variables.items():
        cmd += ["-var", name, str(value)]
    stdbuf = shutil.which("stdbuf")
    if stdbuf:  # line-buffered LAMMPS screen output: progress reaches the log as it happens
        cmd = [stdbuf, "-oL", "-eL"] + cmd
    echo(f"run_deck: attempt {attempt} in {workdir}" + (f", resuming from {restart.name}" if restart else ""))
    echo("run_deck: " + " ".join(cmd))

    t0 = time.perf_counter()
    env = lammps_environment()
    if ranks > 1:  # the ranks of one run share its node (its Slurm job: cpus-per-task = ranks)
        env.setdefault("HYDRA_LAUNCHER", "fork")
    proc = subprocess.Popen(cmd, cwd=workdir, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, bufsize=1)

    def stop(signum, _frame):
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
        echo(f"run_deck: stopped by signal {signum} (restart files kept for the next attempt)")
        sys.exit(128 + signum)

    handlers = {s: signal.signal(s, stop) for s in (signal.SIGTERM, signal.SIGINT)}
    first = last = None
    tenth = 0
    errors = []
    try:
        with open(workdir / log_name, "w", encoding="utf-8") as log:
            for line in proc.stdout:
                echo(line, end="")
                log.write(line)
                log.flush()
                if line.startswith("ERROR"):
                    errors.append(line.strip())
                m = THERMO_STEP.match(line)
                if m:
                    step = int(m.group(1))
                    first = step if first is None else first
                    last = step if last is None else max(last, step)
                    if total_steps and step * 10 // total_steps > tenth:
                        tenth = step * 10 // total_steps
                        echo(f"progress: step {step} of {total_steps} ({100 * step // total_steps}%), "
                             f"{time.perf_counter() - t0:.0f} s")
            proc.wait()
    finally:
        for s, handler in handlers.items():
            signal.signal(s, handler)
    return proc.returncode, first, last, errors, time.perf_counter() - t0, log_name


def earlier_attempts(workdir: Path, attempt: int) -> list:
    """The cost of the attempts before ``attempt`` (killed, or resumed from): per attempt its ``wall_s``, from
    its start (attempts.jsonl) to the last line of its log (flushed line by line, so that is about when it
    stopped), and ``steps_run``, between its first and last thermo steps; None where its log is gone."""
    out = []
    for entry in read_attempts(workdir):
        if entry.get("attempt", attempt) >= attempt:
            continue
        # its log: kept as killed.<attempt>.<log> where a later attempt started from scratch (same name)
        log = next((p for p in (workdir / f"killed.{entry.get('attempt')}.{entry.get('log')}",
                                workdir / str(entry.get("log")), workdir / f"failed.{entry.get('log')}")
                    if p.is_file()), None)
        cost = {"attempt": entry.get("attempt"), "log": entry.get("log"), "wall_s": None, "steps_run": None}
        if log is not None:
            if isinstance(entry.get("start"), (int, float)):
                cost["wall_s"] = round(max(0.0, log.stat().st_mtime - entry["start"]), 3)
            scan = scan_log_text(log.read_text(errors="replace"))
            cost["steps_run"] = scan.last_step - scan.first_step if scan.last_step is not None else 0
        out.append(cost)
    return out


def count_atoms(data: Path):
    """Particles of a scene: the JSON beside the data file (fluid/wall), else the data file's header."""
    meta = data.with_suffix(".json")
    if meta.is_file():
        counts = json.loads(meta.read_text()).get("counts", {})
        if "total" in counts:
            return counts
    total = data_atom_count(data)
    return {"total": total} if total else {}


def _echo(text, end="\n"):
    sys.stdout.write(text + end)
    sys.stdout.flush()


def run_resumable(deck, workdir, variables, ranks=1, restart_glob=None, total_steps=None, log_name="log.lammps",
                  keep=(), echo=_echo) -> dict:
    """Run ``deck`` in ``workdir`` to its end, resuming from the newest restart file a killed attempt left.

    What it adds to :func:`run_deck` (the campaigns' runner, ``workflow/scripts/run_deck.py``, calls it):

    * **Resume.** The newest readable restart file of ``restart_glob`` in ``workdir`` (written by the deck
      every ``restart_every`` steps) is passed as ``-var restart FILE``, and LAMMPS goes on from there; one
      that LAMMPS cannot start from (cut short by the kill) is skipped for the one before.
    * **Setup.** Each attempt records its setup (:func:`setup_id`); a folder whose last attempt ran another
      setup is not resumed from its restart files: they go to ``stale.<k>/`` (:func:`retire_stale`).
    * **Log.** The screen output goes to ``echo`` and to ``log_name`` (``log.from<step>.lammps`` for an
      attempt resumed at ``<step>``) line by line, so that a killed run keeps every thermo line it printed;
      ``progress:`` lines each tenth of ``total_steps``.
    * **Signals.** SIGTERM and SIGINT stop LAMMPS too; the exit status is 128 + the signal.
    * **Cost.** The record counts every attempt of the run (:func:`earlier_attempts`).

    Parameters
    ----------
    deck : Path
    workdir : Path
        The run folder (created if missing); LAMMPS runs in it.
    variables : dict
        ``-var NAME VALUE`` of the deck (``params``, ``data`` as absolute paths; ``inputs`` is added where the
        deck's folder holds the include files).
    ranks : int
    restart_glob : str, optional
    total_steps : int, optional
    log_name : str
    keep : iterable of str
        Files of ``workdir`` that a change of setup leaves in place (the rule's log, the scene).
    echo : callable
        Where the output goes (default stdout).

    Returns
    -------
    dict
        The run's record: steps, steps_run, resumed_from_step, log, attempts, wall_s (all attempts),
        wall_s_last_attempt, earlier_attempts, lammps_wall_s, cores, deck, host, slurm_job_id.

    Raises
    ------
    LammpsRunError
        If LAMMPS fails; the message quotes its first ERROR line.
    """
    workdir = Path(workdir).resolve()
    workdir.mkdir(parents=True, exist_ok=True)
    deck = Path(deck).resolve()
    if not deck.is_file():
        raise MissingFileError(f"input deck {str(deck)!r} does not exist")
    variables = {str(k): str(v) for k, v in variables.items()}
    # the folder of the deck's include files (inputs/pfsph_model.lmp, inputs/start_or_resume.lmp): LAMMPS
    # runs in the run folder, where the deck's default (inputs, relative) does not lead to them
    if "inputs" not in variables and (deck.parent / "pfsph_model.lmp").is_file():
        variables["inputs"] = str(deck.parent)

    # a rerun with another deck, params, scene or -var: the old attempts' files go to stale.<k>/
    setup = setup_id(deck, variables)
    keep = set(keep) | {Path(variables[k]).name for k in ("data", "params")
                        if k in variables and Path(variables[k]).parent == workdir}
    stale = retire_stale(workdir, setup, keep)
    if stale is not None:
        echo(f"run_deck: WARNING: the last attempt in {workdir} ran another setup (deck, params, scene or -var "
             f"changed since); its files are kept in {stale.name}/ and this run starts from scratch")

    attempts_file = workdir / "attempts.jsonl"
    attempt = len(attempts_file.read_text(encoding="utf-8").splitlines()) + 1 if attempts_file.is_file() else 1
    # newest restart first; one that LAMMPS cannot even start from (cut short by the kill) is skipped
    for restart in restart_files(workdir, restart_glob) + [None]:
        if restart is None and (workdir / log_name).is_file():
            # an earlier attempt from scratch, killed: keep its log (its cost) before this one overwrites it
            owners = [e.get("attempt") for e in read_attempts(workdir)
                      if e.get("log") == log_name and e.get("attempt", attempt) < attempt]
            if owners:
                os.replace(workdir / log_name, workdir / f"killed.{max(owners)}.{log_name}")
        returncode, first, last, errors, wall, used_log = _attempt(deck, workdir, variables, ranks, restart,
                                                                   attempt, setup, log_name, total_steps, echo)
        if returncode == 0 or restart is None or first is not None:
            break
        echo(f"run_deck: WARNING: LAMMPS could not resume from {restart.name} "
             f"({errors[0] if errors else 'no ERROR line'}); trying the one before")
        # the failed attempt's log is not one of the run's logs (the analyses read log.lammps, log.from*.lammps)
        os.replace(workdir / used_log, workdir / f"failed.{used_log}")
    if returncode != 0:
        raise LammpsRunError(f"LAMMPS failed (exit {returncode}): {errors[0] if errors else 'see the log above'}")

    # the attempts before this one cost core time too: wall_s and steps_run are the run's, over all attempts
    before = earlier_attempts(workdir, attempt)
    wall_before = sum(c["wall_s"] or 0.0 for c in before)
    steps_before = sum(c["steps_run"] or 0 for c in before)
    log_text = (workdir / used_log).read_text(errors="replace") if (workdir / used_log).is_file() else ""
    lammps_wall = total_wall_seconds(log_text)
    return {
        "steps": last,
        "steps_run": (last - first + steps_before) if last is not None else None,
        "resumed_from_step": first if restart else None,
        "log": used_log,
        "attempts": attempt,
        "wall_s": round(wall + wall_before, 3),
        "wall_s_last_attempt": round(wall, 3),
        "earlier_attempts": before,
        "lammps_wall_s": int(lammps_wall) if lammps_wall is not None else None,
        "cores": ranks,
        "deck": deck.name,
        "host": os.uname().nodename,
        "slurm_job_id": os.environ.get("SLURM_JOB_ID"),
    }
