"""Exceptions raised by the pfsph toolkit.

Every error the toolkit raises on bad input subclasses :class:`ValueError`, so
callers can catch them all at once, and names the offending value.
"""


class PfsphError(ValueError):
    """Base class of all input errors of the pfsph toolkit."""


class ParameterError(PfsphError):
    """A parameter is outside its admissible range (e.g. Hurst exponent not in (0, 1))."""


class DumpError(PfsphError):
    """A LAMMPS dump or data file is unreadable, truncated or lacks a needed column."""


class LogError(PfsphError):
    """A LAMMPS log file is unreadable or lacks the needed thermo columns."""


class EmptyClusterError(PfsphError):
    """A selection (fluid particles, main drop, sphere of radius r_v) holds no particles."""


class DropNotOnWallError(PfsphError):
    """The drop does not touch the wall, so no contact angle exists."""


class FitError(PfsphError):
    """A fit has too few points or is ill-conditioned."""
