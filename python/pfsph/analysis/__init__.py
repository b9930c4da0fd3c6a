"""Measurements on pfsph dump trajectories (MDAnalysis ``AnalysisBase`` subclasses).

Modules, one per measurement:

* :mod:`~pfsph.analysis.contact_angle` -- spherical-cap fit and the paper's cross-section method
* :mod:`~pfsph.analysis.kinematics` -- main drop, centre of mass, front/rear, velocity
* :mod:`~pfsph.analysis.film` -- films left on the wall
* :mod:`~pfsph.analysis.surface_tension` -- virial pressure (eq. 25) and Young-Laplace sigma
* :mod:`~pfsph.analysis.dimensionless` -- Bo, Bo', Ca, Re, capillary length, scaling fits

Submodules are imported on first use so that ``import pfsph.analysis`` is cheap.
"""

import importlib

_SUBMODULES = ("contact_angle", "kinematics", "film", "surface_tension", "dimensionless", "drop")


def __getattr__(name):
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
