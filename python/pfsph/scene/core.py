"""The :class:`Scene` (particles, box and provenance of an initial configuration) and its writer.

:meth:`Scene.write` writes a LAMMPS data file (``atom_style atomic``) and, beside
it, a JSON file with the parameters, seed, particle counts, measured properties
and package version.  :func:`jsonable` turns numpy values into what JSON holds;
:func:`check_positive` is the argument check every scene builder uses.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import EmptyClusterError, ParameterError, check_positive
from ..params import FLUID_TYPE, NUMBER_DENSITY, WALL_TYPE

#: Atom type of fluid particles (:data:`pfsph.params.FLUID_TYPE`).
FLUID = FLUID_TYPE
#: Atom type of wall particles (:data:`pfsph.params.WALL_TYPE`).
WALL = WALL_TYPE


def _version():
    try:
        from .. import __version__

        return __version__
    except ImportError:
        return "unknown"


@dataclass
class Scene:
    """Particles, box and provenance of an initial configuration.

    Parameters
    ----------
    positions : numpy.ndarray, shape (N, 3)
        Particle positions, h.
    types : numpy.ndarray, shape (N,)
        LAMMPS atom types (:data:`FLUID`, :data:`WALL`).
    box : numpy.ndarray, shape (3, 2)
        Lower and upper box bounds per axis, h.
    masses : dict
        Mass per atom type, m.
    metadata : dict
        Parameters, seed, measured properties; written to the JSON file.
    surface : callable or None
        ``surface(x, y) -> z`` of the wall's top particles (h), if there is a wall.
    height_map : numpy.ndarray, shape (nx, ny), or None
        Top heights of a rough wall's particle columns on its column grid, h
        (:func:`~pfsph.scene.rough_wall`); None for other scenes.
    density : float
        Number density the scene was built at, 1/h^3: the wall's where there is a
        wall.  :func:`~pfsph.scene.place_droplet` puts a drop one spacing
        ``density**(-1/3)`` above the wall.
    film : dict or None
        The fluid film of a prewetted wall (:func:`~pfsph.scene.prewet`):
        ``thickness`` (h), ``density`` (1/h^3), ``layers``, ``n_particles``, ``seed``;
        written to the JSON file as ``film``.  None without a film.
    """

    positions: np.ndarray
    types: np.ndarray
    box: np.ndarray
    masses: dict = field(default_factory=lambda: {FLUID: 1.0, WALL: 1.0})
    metadata: dict = field(default_factory=dict)
    surface: object = None
    height_map: np.ndarray | None = None
    density: float = NUMBER_DENSITY
    film: dict | None = None

    def __post_init__(self):
        self.positions = np.asarray(self.positions, dtype=float).reshape(-1, 3)
        self.types = np.asarray(self.types, dtype=int).reshape(-1)
        self.box = np.asarray(self.box, dtype=float).reshape(3, 2)
        self.density = check_positive("density", self.density)
        if self.types.size != len(self.positions):
            raise ParameterError(
                f"{len(self.positions)} positions but {self.types.size} types"
            )

    @property
    def n_fluid(self):
        """Number of fluid particles."""
        return int(np.count_nonzero(self.types == FLUID))

    @property
    def n_wall(self):
        """Number of wall particles."""
        return int(np.count_nonzero(self.types == WALL))

    @property
    def lengths(self):
        """Box edge lengths (Lx, Ly, Lz), h."""
        return self.box[:, 1] - self.box[:, 0]

    def counts(self):
        """Particle counts per kind, for the JSON metadata."""
        return {"fluid": self.n_fluid, "wall": self.n_wall, "total": int(self.types.size)}

    def record(self):
        """The provenance of this scene: :attr:`metadata` plus the ``film``, if any.

        A scene composed from others (:func:`~pfsph.scene.place_droplet`) keeps the
        records of its parts.
        """
        if self.film is None:
            return dict(self.metadata)
        return {**self.metadata, "film": self.film}

    def info(self):
        """The JSON document written beside the data file."""
        doc = {
            "pfsph_version": _version(),
            "counts": self.counts(),
            "box": self.box.tolist(),
            "masses": {str(k): float(v) for k, v in sorted(self.masses.items())},
            "types": {str(FLUID): "fluid", str(WALL): "wall"},
        }
        doc.update(self.record())
        return jsonable(doc)

    def write(self, path, title=None):
        """Write the LAMMPS data file (``atom_style atomic``) and its JSON metadata.

        Positions are wrapped into the periodic x-y box; z must lie inside the box.

        Parameters
        ----------
        path : str or Path
            Data file to write; the JSON goes to the same name with suffix ``.json``.
        title : str, optional
            First line of the data file.

        Returns
        -------
        tuple of Path
            ``(data_path, json_path)``.

        Raises
        ------
        EmptyClusterError
            If the scene holds no particles.
        ParameterError
            If a particle lies outside the box in z.
        """
        path = Path(path)
        if self.types.size == 0:
            raise EmptyClusterError("the scene holds no particles; nothing to write")
        pos = self.positions.copy()
        lo, hi = self.box[:, 0], self.box[:, 1]
        length = hi - lo
        pos[:, :2] = lo[:2] + np.mod(pos[:, :2] - lo[:2], length[:2])
        outside = (pos[:, 2] < lo[2]) | (pos[:, 2] > hi[2])
        if np.any(outside):
            z = pos[outside, 2]
            raise ParameterError(
                f"{int(outside.sum())} particles lie outside the box in z "
                f"(z from {z.min():.3f} to {z.max():.3f}, box {lo[2]:.3f}..{hi[2]:.3f})"
            )
        ntypes = max(max(self.masses), int(self.types.max()))
        kind = self.metadata.get("kind", "scene")
        lines = [
            title or f"LAMMPS data file: pfsph scene '{kind}' (pfsph {_version()})",
            "",
            f"{self.types.size} atoms",
            f"{ntypes} atom types",
            "",
            f"{lo[0]:.10g} {hi[0]:.10g} xlo xhi",
            f"{lo[1]:.10g} {hi[1]:.10g} ylo yhi",
            f"{lo[2]:.10g} {hi[2]:.10g} zlo zhi",
            "",
            "Masses",
            "",
        ]
        for t in range(1, ntypes + 1):
            lines.append(f"{t} {float(self.masses.get(t, 1.0)):.10g}")
        lines += ["", "Atoms # atomic", ""]
        ids = np.arange(1, self.types.size + 1)
        body = np.column_stack([ids, self.types, pos])
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "w", encoding="ascii") as fh:
            fh.write("\n".join(lines) + "\n")
            np.savetxt(fh, body, fmt=["%d", "%d", "%.8f", "%.8f", "%.8f"])
        json_path = path.with_suffix(".json")
        with open(json_path, "w", encoding="utf-8") as fh:
            json.dump(self.info(), fh, indent=2, sort_keys=True)
            fh.write("\n")
        return path, json_path


def jsonable(obj):
    """``obj`` with numpy values turned into plain Python ones and non-finite floats into None."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return jsonable(obj.item())
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj
