"""The shape every pfsph analysis shares, after MDAnalysis's own (``analysis/msd.py``, ``analysis/rdf.py``).

* **Inputs**: a Universe or an AtomGroup, and the fluid (and wall) as AtomGroups or selection
  strings (default ``"type 1"`` and ``"type 2"``, :data:`pfsph.params.FLUID_TYPE`, ``WALL_TYPE``).
* **Per-frame results**: numpy arrays in ``self.results``, preallocated in ``_prepare`` from
  ``self.n_frames`` (floats NaN, counts 0) and written at ``[self._frame_index]``: 1-D for a
  scalar per frame, 2-D ``(n_frames, k)`` for a vector.  Each analysis lists them, in table
  order, in its ``PER_FRAME``.
* **Summaries** (means, fits, last-frame maps) are computed in ``_conclude``; the numbers of the
  run, JSON-ready, come from the analysis's ``_summary()`` and land in ``results.summary``, with
  ``frames`` (how many were analyzed) and ``units`` (:attr:`DropAnalysis.UNITS`).  That dict is
  what ``pfsph analyze`` prints and what a campaign's row takes: every analysis has it, and
  nothing else is picked out of ``results`` by its callers.
* **Frames and times**: ``self.frames`` and ``self.times`` (``ts.time``, model units), kept by
  :class:`~MDAnalysis.analysis.base.AnalysisBase`; no analysis stores its own copy.
* :meth:`DropAnalysis.table`: one row per frame for CSV output, ``frame``, ``time``, then every
  per-frame result in ``PER_FRAME`` order, a vector split into one column per component.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from MDAnalysis.analysis.base import AnalysisBase

from ..errors import ParameterError
from .drop import FLUID_SELECTION, select_atoms


@dataclass(frozen=True)
class PerFrame:
    """One per-frame result of an analysis.

    Parameters
    ----------
    name : str
        Key in ``results``.
    dtype : type, optional
        ``float`` (preallocated NaN) or ``int`` (preallocated 0).
    columns : tuple of str, optional
        Table column of each component of a vector result; empty for a scalar.
    """

    name: str
    dtype: type = float
    columns: tuple = ()


class DropAnalysis(AnalysisBase):
    """Base of the pfsph analyses: fluid and wall selection, preallocated per-frame results, table.

    Parameters
    ----------
    atoms : MDAnalysis.Universe or MDAnalysis.AtomGroup
        From :func:`pfsph.dumpio.open_dump`; selection strings select from it.
    fluid : str or MDAnalysis.AtomGroup, optional
        Fluid particles (default ``"type 1"``).
    wall : str or MDAnalysis.AtomGroup or None, optional
        Wall particles (default ``"type 2"`` in the analyses that use a wall); None for none.
    wall_required : bool, optional
        True: the analysis needs wall particles (ParameterError without).  False: a missing
        or empty wall is allowed and :attr:`wall` is then None.
    verbose : bool, optional
        Progress bar.

    Attributes
    ----------
    fluid : MDAnalysis.AtomGroup
    wall : MDAnalysis.AtomGroup or None
    """

    #: the per-frame results, in table order (:class:`PerFrame`)
    PER_FRAME: tuple = ()
    #: the units of the numbers of ``results.summary``
    UNITS: str = "model units (h = m = 1)"

    def __init__(self, atoms, fluid=FLUID_SELECTION, wall=None, wall_required=False, verbose=False):
        super().__init__(atoms.universe.trajectory, verbose=verbose)
        self.fluid = select_atoms(atoms, fluid, "fluid")
        if wall is None and wall_required:
            raise ParameterError(f"{type(self).__name__} needs wall particles: give wall as an AtomGroup "
                                 "or a selection string")
        self.wall = None if wall is None else select_atoms(atoms, wall, "wall", required=wall_required)
        if self.wall is not None and self.wall.n_atoms == 0:
            self.wall = None

    def _prepare(self):
        if self.n_frames == 0:
            raise ParameterError("no frames to analyze: start, stop and step select none of the "
                                 f"{self._trajectory.n_frames} frames of the trajectory")
        for col in self.PER_FRAME:
            shape = (self.n_frames, len(col.columns)) if col.columns else (self.n_frames,)
            self.results[col.name] = np.full(shape, np.nan if col.dtype is float else 0, dtype=col.dtype)

    def run(self, start=None, stop=None, step=None, frames=None, verbose=None, **kwargs):
        """Analyze the frames (MDAnalysis's ``run``), then put the run's numbers in ``results.summary``."""
        super().run(start=start, stop=stop, step=step, frames=frames, verbose=verbose, **kwargs)
        self.results.summary = {"frames": int(self.n_frames), "units": self.UNITS, **self._summary()}
        return self

    def _summary(self) -> dict:
        """The numbers of the run, JSON-ready (every analysis gives its own)."""
        raise NotImplementedError(f"{type(self).__name__} has no _summary()")

    def _store(self, values):
        """Write this frame's entry of every per-frame result named in ``values`` (a mapping)."""
        for col in self.PER_FRAME:
            if col.name in values:
                self.results[col.name][self._frame_index] = values[col.name]

    def table(self):
        """Per-frame rows for CSV output.

        Returns
        -------
        list of dict
            ``frame``, ``time`` (model units), then every per-frame result (see ``PER_FRAME``).
        """
        rows = []
        for i in range(self.n_frames):
            row = {"frame": int(self.frames[i]), "time": float(self.times[i])}
            for col in self.PER_FRAME:
                value = self.results[col.name][i]
                if col.columns:
                    row.update(zip(col.columns, (col.dtype(v) for v in value)))
                else:
                    row[col.name] = col.dtype(value)
            rows.append(row)
        return rows
