"""Model <-> SI units of Kordilla et al. (2013)."""

import numpy as np
import pytest

from pfsph.errors import ParameterError
from pfsph.params import NUMBER_DENSITY, PAPER
from pfsph.units import PAPER_UNITS, ModelUnits


def test_paper_base_units():
    assert PAPER_UNITS.length_m == pytest.approx(0.357e-3, rel=2e-3)
    assert PAPER_UNITS.time_s == pytest.approx(6.458e-5, rel=1e-3)
    # 39.2 particles of mass 1 per h^3 is water
    assert PAPER_UNITS.to_si(NUMBER_DENSITY, "density") == pytest.approx(1000.0)


def test_paper_correspondences():
    # t = 1800 <-> 116.25 ms; 128 h <-> 45.7 mm
    assert PAPER_UNITS.to_si(1800, "time") == pytest.approx(116.25e-3)
    assert PAPER_UNITS.to_si(128, "length") == pytest.approx(45.7e-3)
    # film 0.3-0.5 h <-> 107-178 um (paper, section 5)
    assert PAPER_UNITS.to_si(0.3, "length") * 1e6 == pytest.approx(107, abs=1)
    assert PAPER_UNITS.to_si(0.5, "length") * 1e6 == pytest.approx(178.5, abs=1)
    # g = 0.0001139 is close to Earth's gravity, sigma = 0.25 close to water
    assert PAPER_UNITS.to_si(PAPER.g_sliding, "acceleration") == pytest.approx(9.75, abs=0.05)
    assert PAPER_UNITS.to_si(0.25, "surface_tension") == pytest.approx(0.0696, abs=0.001)


def test_round_trip_every_dimension():
    values = np.array([1e-4, 0.25, NUMBER_DENSITY, 7.0])
    for dim in ("length", "time", "mass", "velocity", "pressure", "dynamic_viscosity", (1, -2, 3)):
        back = PAPER_UNITS.from_si(PAPER_UNITS.to_si(values, dim), dim)
        np.testing.assert_allclose(back, values, rtol=1e-12)


def test_explicit_exponents_match_names():
    assert PAPER_UNITS.factor((1, -1, -2)) == pytest.approx(PAPER_UNITS.factor("pressure"))


def test_errors_name_the_value():
    with pytest.raises(ParameterError, match="furlong"):
        PAPER_UNITS.factor("furlong")
    with pytest.raises(ParameterError, match="length_m"):
        ModelUnits(length_m=-1.0, time_s=1.0, mass_kg=1.0)
    with pytest.raises(ValueError, match="non-numeric"):
        PAPER_UNITS.to_si("abc", "length")
    with pytest.raises(ParameterError, match="3 exponents"):
        PAPER_UNITS.factor((1, 2))
