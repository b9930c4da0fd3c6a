"""Model units of the pairwise-force SPH model and their SI equivalents.

The model of Kordilla et al. (2013) works in units where the kernel support
``h`` and the particle mass ``m`` are 1.  The paper fixes the SI scale by three
correspondences, which this module turns into one conversion object:

* length: the 128 h long domain is 45.7 mm, so ``h = 45.7 mm / 128 = 0.357 mm``;
* time: model time 1800 is 116.25 ms, so one time unit is ``6.458e-5 s``;
* mass: the model mass density (number density 39.2 per h^3 times m = 1) is
  that of water, 1000 kg/m^3, so ``m = 1000 kg/m^3 * h^3 / 39.2``.

With these, the paper's ``g = 0.0001139`` is 9.75 m/s^2 and
``sigma = 0.25`` is 0.0696 N/m, close to water.

Examples
--------
>>> from pfsph.units import PAPER_UNITS
>>> round(PAPER_UNITS.to_si(0.0001139, "acceleration"), 2)
9.75
>>> round(PAPER_UNITS.from_si(0.357e-3, "length"), 3)
1.0
"""

from dataclasses import asdict, dataclass

from .errors import ParameterError
from .params import PAPER

#: Dimensions as exponents of (mass, length, time).
DIMENSIONS = {
    "dimensionless": (0, 0, 0),
    "length": (0, 1, 0),
    "area": (0, 2, 0),
    "volume": (0, 3, 0),
    "time": (0, 0, 1),
    "mass": (1, 0, 0),
    "velocity": (0, 1, -1),
    "acceleration": (0, 1, -2),
    "force": (1, 1, -2),
    "energy": (1, 2, -2),
    "density": (1, -3, 0),
    "number_density": (0, -3, 0),
    "pressure": (1, -1, -2),
    "surface_tension": (1, 0, -2),
    "dynamic_viscosity": (1, -1, -1),
    "kinematic_viscosity": (0, 2, -1),
    "stress_volume": (1, 2, -2),
}

#: SI unit names of :data:`DIMENSIONS`, for reports.
SI_NAMES = {
    "dimensionless": "1",
    "length": "m",
    "area": "m^2",
    "volume": "m^3",
    "time": "s",
    "mass": "kg",
    "velocity": "m/s",
    "acceleration": "m/s^2",
    "force": "N",
    "energy": "J",
    "density": "kg/m^3",
    "number_density": "1/m^3",
    "pressure": "Pa",
    "surface_tension": "N/m",
    "dynamic_viscosity": "Pa s",
    "kinematic_viscosity": "m^2/s",
    "stress_volume": "Pa m^3",
}

#: Paper values: domain length 128 h = 45.7 mm.
PAPER_DOMAIN_LENGTH_H = PAPER.domain[0]
PAPER_DOMAIN_LENGTH_M = 45.7e-3
#: Paper values: model time 1800 = 116.25 ms.
PAPER_TIME_MODEL = 1800.0
PAPER_TIME_S = 116.25e-3
#: Paper values: number density 39.2 per h^3 (m = 1) stands for water.
PAPER_NUMBER_DENSITY = PAPER.number_density
WATER_DENSITY_SI = 1000.0


@dataclass(frozen=True)
class ModelUnits:
    """SI values of the model's length, time and mass units.

    Parameters
    ----------
    length_m : float
        SI length of one model length unit (the kernel support h), in m.
    time_s : float
        SI duration of one model time unit, in s.
    mass_kg : float
        SI mass of one model mass unit (one particle of mass 1), in kg.
    """

    length_m: float
    time_s: float
    mass_kg: float

    def __post_init__(self):
        for name in ("length_m", "time_s", "mass_kg"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and value > 0):
                raise ParameterError(f"ModelUnits.{name} must be a positive number, got {value!r}")

    @classmethod
    def from_paper(cls):
        """Units implied by Kordilla et al. (2013), see the module docstring.

        Returns
        -------
        ModelUnits
        """
        length = PAPER_DOMAIN_LENGTH_M / PAPER_DOMAIN_LENGTH_H
        time = PAPER_TIME_S / PAPER_TIME_MODEL
        mass = WATER_DENSITY_SI * length**3 / PAPER_NUMBER_DENSITY
        return cls(length_m=length, time_s=time, mass_kg=mass)

    def factor(self, dimension):
        """SI value of one model unit of ``dimension``.

        Parameters
        ----------
        dimension : str or tuple of 3 numbers
            A key of :data:`DIMENSIONS` or exponents ``(mass, length, time)``.

        Returns
        -------
        float
            Multiply a model value by this to get its SI value.
        """
        if isinstance(dimension, str):
            if dimension not in DIMENSIONS:
                raise ParameterError(
                    f"unknown dimension {dimension!r}; choose one of {sorted(DIMENSIONS)}"
                )
            exps = DIMENSIONS[dimension]
        else:
            try:
                exps = tuple(float(e) for e in dimension)
            except TypeError:
                raise ParameterError(f"dimension must be a name or 3 exponents, got {dimension!r}") from None
            if len(exps) != 3:
                raise ParameterError(f"dimension needs 3 exponents (mass, length, time), got {dimension!r}")
        em, el, et = exps
        return self.mass_kg**em * self.length_m**el * self.time_s**et

    def to_si(self, value, dimension):
        """Convert a model value (scalar or array) to SI.

        Parameters
        ----------
        value : float or array_like
            Value in model units.
        dimension : str or tuple
            See :meth:`factor`.

        Returns
        -------
        float or numpy.ndarray
            Value in SI units (see :data:`SI_NAMES`).
        """
        return _scale(value, self.factor(dimension))

    def from_si(self, value, dimension):
        """Convert an SI value (scalar or array) to model units.

        Parameters
        ----------
        value : float or array_like
            Value in SI units.
        dimension : str or tuple
            See :meth:`factor`.

        Returns
        -------
        float or numpy.ndarray
            Value in model units.
        """
        return _scale(value, 1.0 / self.factor(dimension))

    def as_dict(self):
        """The three base units plus derived factors for reports (JSON-ready)."""
        out = asdict(self)
        out["factors_si"] = {name: self.factor(name) for name in DIMENSIONS}
        out["si_names"] = dict(SI_NAMES)
        return out


def _scale(value, factor):
    import numpy as np

    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"cannot convert non-numeric value {value!r}") from None
    out = arr * factor
    return float(out) if out.ndim == 0 else out


#: The conversion every pfsph report uses unless told otherwise.
PAPER_UNITS = ModelUnits.from_paper()
