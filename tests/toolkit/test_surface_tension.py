"""Surface tension from a synthetic virial field of known pressure."""

import numpy as np
import pytest

from pfsph import dumpio, scene
from pfsph.analysis import surface_tension as st
from pfsph.analysis import synthetic
from pfsph.errors import DumpError, FitError, ParameterError
from pfsph.params import NUMBER_DENSITY, PAPER


def _drop_dump(path, radius, pressure, seed=0, shift=(0.0, 0.0, 0.0), columns=True, placement="random"):
    d = scene.droplet(radius=radius, seed=seed, placement=placement)
    n = NUMBER_DENSITY
    box_len = 2 * radius + 6.0
    pos = d.positions + box_len / 2 + np.asarray(shift)
    pos[:, :2] = np.mod(pos[:, :2], box_len)
    r = np.linalg.norm(d.positions, axis=1)
    # per-atom stress*volume: -P/n on each diagonal inside; a huge, opposite surface layer in the outer 0.5 h (r_v = R - h excludes it)
    s = np.where(r <= radius - 0.5, -pressure / n, 50.0 * pressure / n)
    stress = np.repeat(s[:, None], 3, axis=1)
    cols = ["id", "type", "x", "y", "z"] + (list(dumpio.STRESS_COLUMNS) if columns else [])
    table = synthetic.dump_table(pos, d.types, extra=stress if columns else None)
    dumpio.write_dump(path, [(0, table)], [[0, box_len]] * 3, columns=cols)
    return d


def test_sigma_from_known_pressure(tmp_path):
    radius, pressure = 4.0, 0.125  # sigma = R P / 2 = 0.25, the paper's value
    _drop_dump(tmp_path / "d.dump", radius, pressure, shift=(3.5, 0.0, 0.0))
    u = dumpio.open_dump(tmp_path / "d.dump", columns=dumpio.STRESS_COLUMNS)
    res = st.SurfaceTension(u).run().results
    assert res.radius[0] == pytest.approx(radius, rel=0.01)
    assert res.pressure[0] == pytest.approx(pressure, rel=0.05)
    assert res.sigma[0] == pytest.approx(0.25, rel=0.06)


def test_sigma_from_slope_over_drops(tmp_path):
    radii = np.array([3.0, 4.0, 5.0])
    sigma = PAPER.sigma
    pressures = []
    for i, r in enumerate(radii):
        _drop_dump(tmp_path / f"d{i}.dump", r, 2 * sigma / r, seed=i, placement="lattice")
        u = dumpio.open_dump(tmp_path / f"d{i}.dump", columns=dumpio.STRESS_COLUMNS)
        pressures.append(st.SurfaceTension(u, radius=r).run().results.pressure[0])
    fit = st.sigma_from_drops(radii, pressures)
    assert fit["sigma"] == pytest.approx(sigma, rel=0.08)
    assert abs(fit["intercept"]) < 0.01


def test_missing_stress_columns(tmp_path):
    _drop_dump(tmp_path / "d.dump", 3.0, 0.1, columns=False)
    with pytest.raises(DumpError, match=r"c_stress\[1\]"):
        dumpio.open_dump(tmp_path / "d.dump", columns=dumpio.STRESS_COLUMNS)
    u = dumpio.open_dump(tmp_path / "d.dump")
    with pytest.raises(DumpError, match="compute stress/atom"):
        st.SurfaceTension(u)


def test_errors():
    with pytest.raises(ParameterError, match="r_v"):
        st.virial_pressure(np.zeros((3, 3)), np.zeros((3, 3)), [0, 0, 0], -0.5)
    with pytest.raises(FitError, match="at least 3"):
        st.sigma_from_drops([1, 2], [1, 2])
