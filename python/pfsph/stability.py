"""Is a run stable, inaccurate or failed?  The classifier of the stability map (docs/stability.md).

One run is classified from its LAMMPS log(s), its exit status and, optionally, a measured
quantity against a reference:

``failed``
    the run did not produce a trustworthy trajectory: an ``ERROR`` line (LAMMPS's own, the
    decks' ``print 'ERROR: ...'``, or fix pfsph/check's with *action error*), a non-zero exit
    status, a crash line of the MPI launcher or the shell (``exited on signal``, ``BAD
    TERMINATION``, ``Segmentation fault``, ...), a thermo row with a NaN or infinite value, lost
    atoms (a ``Lost atoms`` line or the ``Atoms`` thermo column falling), or a run cut short (a
    ``run`` without its closing ``Loop time`` line, no closing ``Total wall time`` line, or fewer
    steps than expected);
``inaccurate``
    the run completed, but a fix pfsph/check ``WARNING`` was printed (a leak into the wall, a time
    step below its floor with *action warn*), LAMMPS reported dangerous neighbour-list builds, or the
    measured quantity lies farther from its reference than the stated tolerance (or no finite value
    was measured);
``stable``
    otherwise.

Every verdict carries its reasons, the decisive one first, and the other warnings of the log as
notes.

Why this reads the log line by line (:func:`pfsph.lammps_log.scan_log`): LAMMPS's thermo reader
(:func:`pfsph.lammps_log.read_thermo`, i.e. ``lammps.formats.LogFile``) skips every thermo line that holds a
letter other than e/E -- so a row with ``nan`` or ``inf`` is dropped, not read -- and keeps the
thermo of a run only when its ``Loop time`` line follows; the two things a failing run leaves behind
are exactly what it cannot see (``tests/toolkit/test_stability.py`` checks that).  Here the lines are scanned
once, for messages, thermo rows and the closing lines, and nothing else.

Examples
--------
::

    from pfsph.stability import classify_run
    v = classify_run(["runs/x/log.lammps"], exit_code=0, quantity=63.9, reference=64.3, tolerance=5.0)
    v.status, v.reason          # ('stable', 'completed ...')
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

from .errors import ParameterError
from .lammps_log import WARNING_LINE, scan_log, scan_log_text

STABLE, INACCURATE, FAILED = "stable", "inaccurate", "failed"
#: the classes, from best to worst
CLASSES = (STABLE, INACCURATE, FAILED)

#: a warning of fix pfsph/check (lammps-package/doc/fix_pfsph_check.rst): makes a completed run inaccurate
CHECK_WARNING = r"Fix pfsph/check"
#: the decks' warnings of a wrong answer the run-time checks cannot see (docs/stability.md, "silent failures"):
#: a sessile drop that ended its stage off the wall (inputs/sessile_drop.lmp, -var liftoff), and a model set run
#: with a cohesion normalisation its s_ff and sigma do not belong to (inputs/params_*.lmp); each makes a
#: completed run inaccurate
LIFTOFF_WARNING = r"drop off the wall at s_sf"
COHESION_WARNING = r"cohesion \S+ with the \S+ set, whose"
DECK_WARNINGS = (LIFTOFF_WARNING, COHESION_WARNING)
#: the decks' own warning that a stage ended before it was stationary (inputs/critical_drop.lmp); not a
#: default reason for "inaccurate" (pass it in ``inaccurate_warnings`` to make it one)
NOT_STATIONARY = r"still moved .* after \d+ chunks"
@dataclass(frozen=True)
class Verdict:
    """The class of one run and why.

    Attributes
    ----------
    status : str
        :data:`STABLE`, :data:`INACCURATE` or :data:`FAILED`.
    reasons : tuple of str
        Why, the decisive reason first.
    notes : tuple of str
        Other warnings of the log that did not decide the class.
    last_step : int or None
        The last thermo step of the run (all logs).
    """

    status: str
    reasons: tuple
    notes: tuple = ()
    last_step: int | None = None

    @property
    def reason(self) -> str:
        return "; ".join(self.reasons)

    def row(self) -> dict:
        """Columns for a results table: ``stability``, ``stability_reason``, ``stability_notes``."""
        return {"stability": self.status, "stability_reason": self.reason,
                "stability_notes": "; ".join(self.notes)}


def _first(lines, more="") -> str:
    extra = f" (and {len(lines) - 1} more{more})" if len(lines) > 1 else ""
    return f"{lines[0]}{extra}"


def classify_run(logs=(), exit_code=None, quantity=None, reference=None, tolerance=None, relative=False,
                 expected_steps=None, inaccurate_warnings=(CHECK_WARNING, *DECK_WARNINGS), texts=()) -> Verdict:
    """Classify one run as stable, inaccurate or failed (module docstring: the rules).

    Parameters
    ----------
    logs : path or sequence of paths
        The run's LAMMPS logs in the order they were written (a resumed run has one per attempt);
        completeness is read from the last one, messages from all.
    exit_code : int, optional
        Exit status of LAMMPS (or of the script that ran it); non-zero means failed.
    quantity : float, optional
        The measured value.
    reference, tolerance : float, optional
        The value it should have and the largest acceptable |quantity - reference|.
    relative : bool, optional
        ``tolerance`` is a fraction of |reference|.
    expected_steps : int, optional
        The last step the run should reach; fewer means it was cut short.
    inaccurate_warnings : sequence of str, optional
        Regular expressions: a ``WARNING`` line matching one makes a completed run inaccurate
        (default: fix pfsph/check's and :data:`DECK_WARNINGS`); other warnings become notes.
    texts : sequence of str, optional
        Log texts instead of (or after) files, e.g. a run's captured screen output.

    Returns
    -------
    Verdict
    """
    if isinstance(logs, (str, Path)):
        logs = [logs]
    scans = [scan_log(p) for p in logs] + [scan_log_text(t, name=f"text {k}") for k, t in enumerate(texts)]
    if not scans and exit_code is None:
        raise ParameterError("classify_run needs a log (logs or texts) or an exit status")
    if tolerance is not None and (not math.isfinite(float(tolerance)) or float(tolerance) < 0):
        raise ParameterError(f"tolerance must be a finite number >= 0, got {tolerance!r}")

    failed, inaccurate, notes = [], [], []
    if exit_code is not None and int(exit_code) != 0:
        code = int(exit_code)
        failed.append(f"killed by signal {-code}" if code < 0 else f"exit status {code}")
    errors = [e for s in scans for e in s.errors]
    if errors:
        failed.append(_first(errors, " ERROR lines"))
    crashes = [c for s in scans for c in s.crashes]
    if crashes:
        failed.append("the process died: " + _first(crashes))
    nonfinite = [f"{n}" for s in scans for n in s.nonfinite]
    if nonfinite:
        failed.append("non-finite thermo output at " + _first(nonfinite, " rows"))
    lost = [x for s in scans for x in s.lost]
    if lost:
        failed.append("lost atoms: " + _first(lost))
    last = scans[-1] if scans else None
    steps = [s.last_step for s in scans if s.last_step is not None]
    last_step = max(steps) if steps else None
    if last is not None:
        where = f" (last thermo step {last_step})" if last_step is not None else " (no thermo row)"
        if last.runs_started > last.runs_finished:
            failed.append("cut short: a run has no closing 'Loop time' line" + where)
        elif not last.complete:
            failed.append("cut short: the log has no closing 'Total wall time' line" + where)
    if expected_steps is not None and (last_step is None or last_step < int(expected_steps)):
        failed.append(f"cut short: reached step {last_step}, expected {int(expected_steps)}")

    patterns = [re.compile(p) for p in inaccurate_warnings]
    for s in scans:
        for w in s.warnings:
            (inaccurate if any(p.search(w) for p in patterns) else notes).append(w)
    builds = sum(s.dangerous_builds for s in scans)
    if builds:
        inaccurate.append(f"{builds} dangerous neighbour-list build(s): pairs may have been missed")
    if reference is not None and tolerance is not None:
        q = math.nan if quantity is None else float(quantity)
        ref = float(reference)
        tol = float(tolerance) * (abs(ref) if relative else 1.0)
        unit = f" ({float(tolerance):g} of |reference|)" if relative else ""
        if not math.isfinite(q):
            inaccurate.append(f"no finite value measured (reference {ref:g})")
        elif abs(q - ref) > tol:
            inaccurate.append(f"quantity {q:g} is {abs(q - ref):.4g} from the reference {ref:g}, more than the "
                              f"tolerance {tol:.4g}{unit}")
    if failed:
        return Verdict(FAILED, tuple(failed), tuple(inaccurate + notes), last_step)
    if inaccurate:
        warned = [w for w in inaccurate if WARNING_LINE.match(w)]
        if len(warned) > 1:  # the first warning line stands for the others
            inaccurate = [_first(warned, " such warnings")] + [w for w in inaccurate if not WARNING_LINE.match(w)]
        return Verdict(INACCURATE, tuple(inaccurate), tuple(notes), last_step)
    within = ""
    if reference is not None and tolerance is not None:
        within = f"; quantity {float(quantity):g} within {float(tolerance):g}{' (relative)' if relative else ''} " \
                 f"of the reference {float(reference):g}"
    return Verdict(STABLE, (f"completed (last step {last_step}): no ERROR, no fix pfsph/check warning, finite "
                            f"thermo{within}",), tuple(notes), last_step)
