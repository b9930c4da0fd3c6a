"""Measurements on pfsph dump trajectories (MDAnalysis ``AnalysisBase`` subclasses).

Every analysis has one shape (:mod:`~pfsph.analysis.base`): it takes a Universe or AtomGroup and
the fluid (and wall) as AtomGroups or selection strings, keeps per-frame results as numpy arrays
in ``results`` (1-D per scalar, 2-D per vector), frame times in ``self.times``, and gives one CSV
row per frame with ``table()``.  All find the drop with :func:`pfsph.analysis.drop.main_drop`.

Modules, one per measurement:

* :mod:`~pfsph.analysis.contact_angle` -- spherical-cap fit and the paper's cross-section method
* :mod:`~pfsph.analysis.kinematics` -- main drop, centre of mass, front/rear, velocity
* :mod:`~pfsph.analysis.film` -- films left on the wall
* :mod:`~pfsph.analysis.film_stability` -- films on prewetted walls: covered fraction, holes, patches, breakup
* :mod:`~pfsph.analysis.surface_tension` -- virial pressure (eq. 25) and Young-Laplace sigma
* :mod:`~pfsph.analysis.sliding` -- sliding drops: velocity plateau, Ca, Bo sin(alpha), Re, footprint, trail
* :mod:`~pfsph.analysis.dimensionless` -- Bo, Bo', Ca, Re, capillary length, scaling fits
* :mod:`~pfsph.analysis.critical` -- critical drops (section 4.1): contact-line onsets, theta_max/theta_min, Bo'
* :mod:`~pfsph.analysis.structure` -- fluid at rest: g(r), Steinhardt q4/q6, mean-square displacement
* :mod:`~pfsph.analysis.campaign_tables` -- across the runs of the campaign tables: gamma, velocity ratios,
  Re_max and the trailing-film regime (sections 5-6, Fig. 16; ``from pfsph.analysis import campaign_tables``)

and beneath them :mod:`~pfsph.analysis.drop` (main drop, clusters, periodic images, wall level),
:mod:`~pfsph.analysis.base` (the shared ``DropAnalysis``) and :mod:`~pfsph.analysis.synthetic`
(caps of known angle for tests).

Submodules are imported on first use so that ``import pfsph.analysis`` is cheap.
"""

import importlib

_SUBMODULES = ("contact_angle", "kinematics", "film", "film_stability", "surface_tension",
               "dimensionless", "critical", "sliding",
               "structure", "drop", "base", "synthetic")


def __getattr__(name):
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
