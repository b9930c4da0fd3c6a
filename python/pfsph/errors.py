"""Exceptions raised by the pfsph toolkit.

Every error the toolkit raises on bad input subclasses :class:`PfsphError` (a
:class:`ValueError`), so callers can catch them all at once, and names the
offending value.  The ``pfsph`` command catches exactly these: it prints
``error: <message>`` and exits with status 2; any other exception is a bug and
keeps its traceback.
"""

import math
import sys


class PfsphError(ValueError):
    """Base class of all input errors of the pfsph toolkit."""


class UsageError(PfsphError):
    """Command-line options that do not go together (e.g. ``--hurst`` for a flat wall)."""


class MissingFileError(PfsphError, FileNotFoundError):
    """A file the toolkit needs (input deck, driver, results folder, output folder) does not exist."""


class ParameterError(PfsphError):
    """A parameter is outside its admissible range (e.g. Hurst exponent not in (0, 1))."""


class DumpError(PfsphError):
    """A LAMMPS dump or data file is unreadable, truncated or lacks a needed column."""


class LogError(PfsphError):
    """A LAMMPS log file is unreadable or lacks the needed thermo columns."""


class EmptyClusterError(PfsphError):
    """A selection (fluid particles, main drop, sphere of radius r_v) holds no particles."""


class FilmOnlyError(EmptyClusterError):
    """No fluid column stands taller than the film cut: the drop has spread into a film."""


class DropNotOnWallError(PfsphError):
    """The drop does not touch the wall, so no contact angle exists."""


class FitError(PfsphError):
    """A fit has too few points or is ill-conditioned."""


def existing_file(path, what, error):
    """``path`` as a Path, or ``error`` (a PfsphError class) saying that the ``what`` does not exist or is not a file."""
    from pathlib import Path

    path = Path(path)
    if not path.exists():
        raise error(f"{what} {str(path)!r} does not exist")
    if not path.is_file():
        raise error(f"{what} {str(path)!r} is not a file")
    return path


def check_positive(name, value):
    """``value`` as a float, or a :class:`~pfsph.errors.ParameterError` naming ``name`` if not positive and finite."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {value!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise ParameterError(f"{name} must be positive and finite, got {value!r}")
    return v


def check_inclination(alpha):
    """``alpha``, an inclination in degrees, as a float, or a ParameterError unless it lies in [0, 90].

    0 is a horizontal wall (the critical deck starts there), 90 a vertical one; a wall steeper than
    vertical is a ceiling.
    """
    try:
        a = float(alpha)
    except (TypeError, ValueError):
        raise ParameterError(f"inclination alpha must be a number of degrees, got {alpha!r}") from None
    if not (math.isfinite(a) and 0.0 <= a <= 90.0):
        raise ParameterError(f"inclination alpha must lie in [0, 90] degrees, got {alpha!r}")
    return a


def report_errors(func, *args, **kwargs):
    """Run ``func(*args, **kwargs)``; a pfsph error ends with ``error: <message>`` and exit status 2.

    Only :class:`~pfsph.errors.PfsphError` is caught: any other exception is a bug and keeps its
    traceback.  Returns ``func``'s exit status (0 where it returns None).
    """
    try:
        return func(*args, **kwargs) or 0
    except PfsphError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
