"""Where the installed pfsph LAMMPS plugin lives.

The wheel's ``lmp`` launcher and ``lammps`` Python module read the
``lammps.plugins`` entry point: :func:`plugin_dir` returns the folder that
holds ``pfsphplugin.so``; LAMMPS auto-loads every ``*plugin.so`` found in
``LAMMPS_PLUGIN_PATH``.
"""

from __future__ import annotations

import os
from pathlib import Path

PLUGIN_NAME = "pfsphplugin.so"


def plugin_dir() -> str:
    """Folder of the installed plugin (``LAMMPS_PLUGIN_PATH`` entry)."""
    return str(Path(__file__).resolve().parent / "lib")


def plugin_path() -> Path:
    """Full path of ``pfsphplugin.so``; raises FileNotFoundError if not built."""
    path = Path(plugin_dir()) / PLUGIN_NAME
    if not path.is_file():
        raise FileNotFoundError(
            f"pfsph plugin not found at {path}: install the package with 'pip install .'"
        )
    return path


def lammps_environment(base: dict | None = None) -> dict:
    """Environment in which ``lmp`` and the ``lammps`` module find the plugin and MPICH."""
    env = dict(os.environ if base is None else base)
    paths = [plugin_dir()] + [p for p in env.get("LAMMPS_PLUGIN_PATH", "").split(":") if p]
    env["LAMMPS_PLUGIN_PATH"] = ":".join(dict.fromkeys(paths))
    mpi_lib = _mpich_libdir()
    if mpi_lib:
        ld = [mpi_lib] + [p for p in env.get("LD_LIBRARY_PATH", "").split(":") if p]
        env["LD_LIBRARY_PATH"] = ":".join(dict.fromkeys(ld))
    return env


def _mpich_libdir() -> str | None:
    """Folder of the PyPI mpich package's libmpi.so.12 (the wheel's MPI)."""
    try:
        from importlib import metadata

        for entry in metadata.files("mpich") or []:
            if entry.name == "libmpi.so.12":
                return str(Path(entry.locate()).resolve().parent)
    except Exception:  # mpich not installed: the system MPI is used
        return None
    return None
