"""Contact angles of synthetic particle caps of known angle, by both methods."""

import numpy as np
import pytest

from pfsph import dumpio
from pfsph.analysis import contact_angle as ca
from pfsph.analysis import synthetic
from pfsph.errors import DropNotOnWallError, DumpError, EmptyClusterError, ParameterError

VOLUME = 400.0  # h^3, about 15700 particles at n = 39.2 (the paper's drops: 900-78000)


def _split(s):
    return s["positions"][s["types"] == 1], s["positions"][s["types"] == 2], s["box"][:, 1]


@pytest.mark.parametrize("theta", [20, 40, 60, 90, 120, 150])
def test_both_methods_within_3_degrees(theta):
    fluid, wall, lengths = _split(synthetic.spherical_cap(theta, VOLUME, seed=1))
    r = ca.measure_contact_angle(fluid, wall, lengths)
    assert r["theta_cap"] == pytest.approx(theta, abs=3.0)
    assert r["theta_mean"] == pytest.approx(theta, abs=3.0)
    assert len(r["theta_sections"]) == 4
    assert r["theta_cap_err"] < 3.0


def test_random_placement_cap_fit():
    # Poisson particle noise: the cap fit still holds 3 deg
    fluid, wall, lengths = _split(synthetic.spherical_cap(110, VOLUME, seed=2, placement="random"))
    assert ca.measure_contact_angle(fluid, wall, lengths)["theta_cap"] == pytest.approx(110, abs=3.0)


def test_tilted_drop_advancing_receding():
    k = np.tan(np.radians(15.0))  # front 105 deg, rear 75 deg
    fluid, wall, lengths = _split(synthetic.spherical_cap(90, VOLUME, seed=1, shear=k))
    r = ca.measure_contact_angle(fluid, wall, lengths)
    assert r["theta_advancing"] > r["theta_receding"] + 15
    assert r["theta_advancing"] == pytest.approx(105, abs=5)
    assert r["theta_receding"] == pytest.approx(75, abs=5)
    assert r["theta_max"] >= r["theta_advancing"] - 5 and r["theta_min"] <= r["theta_receding"] + 5
    # downhill along -x: the roles swap
    r2 = ca.measure_contact_angle(fluid, wall, lengths, downhill_deg=180.0)
    assert r2["theta_advancing"] == pytest.approx(r["theta_receding"])


def test_drop_across_periodic_boundary():
    s = synthetic.spherical_cap(90, 150.0, seed=3)
    fluid, wall, lengths = _split(s)
    shifted = fluid.copy()
    shifted[:, 0] = np.mod(shifted[:, 0] + lengths[0] / 2, lengths[0])
    a = ca.measure_contact_angle(fluid, wall, lengths)
    b = ca.measure_contact_angle(shifted, wall, lengths)
    assert b["theta_cap"] == pytest.approx(a["theta_cap"], abs=1e-6)


def test_drop_not_touching_wall():
    fluid, wall, lengths = _split(synthetic.spherical_cap(90, 150.0, seed=3))
    lifted = fluid + [0, 0, 2.5]
    with pytest.raises(DropNotOnWallError, match="does not touch the wall"):
        ca.measure_contact_angle(lifted, wall, lengths)


def test_empty_inputs():
    _, wall, lengths = _split(synthetic.spherical_cap(90, 150.0, seed=3))
    with pytest.raises(ParameterError, match="no fluid"):
        ca.measure_contact_angle(np.empty((0, 3)), wall, lengths)
    with pytest.raises(EmptyClusterError, match="no wall"):
        ca.measure_contact_angle(np.ones((30, 3)), np.empty((0, 3)), lengths)


def test_analysis_over_dump(tmp_path):
    s = synthetic.spherical_cap(70, 200.0, seed=4)
    rng = np.random.default_rng(0)
    frames = []
    for step in (0, 100):
        pos = s["positions"] + (s["types"] == 1)[:, None] * rng.normal(0, 0.02, s["positions"].shape)
        frames.append((step, synthetic.dump_table(pos, s["types"])))
    path = tmp_path / "cap.dump"
    dumpio.write_dump(path, frames, s["box"])
    u = dumpio.open_dump(path)
    run = ca.ContactAngle(u).run()
    assert run.results.theta_cap.shape == (2,)
    np.testing.assert_allclose(run.results.theta_cap, 70, atol=3)
    np.testing.assert_allclose(run.times, [0, 100])
    assert run.results.summary["theta_mean"]["mean"] == pytest.approx(70, abs=4)
    assert len(run.table()) == 2


def test_truncated_and_malformed_dump(tmp_path):
    s = synthetic.spherical_cap(90, 30.0, seed=0)
    table = synthetic.dump_table(s["positions"], s["types"])
    path = tmp_path / "d.dump"
    dumpio.write_dump(path, [(0, table), (10, table)], s["box"])
    lines = path.read_text().splitlines(True)
    cut = tmp_path / "cut.dump"
    cut.write_text("".join(lines[:-25]))
    with pytest.raises(DumpError, match="truncated"):
        dumpio.open_dump(cut)
    junk = tmp_path / "junk.dump"
    junk.write_text("hello\nworld\n")
    with pytest.raises(DumpError, match="not a LAMMPS text dump"):
        dumpio.open_dump(junk)
    with pytest.raises(DumpError, match="c_stress"):
        dumpio.open_dump(path, columns=dumpio.STRESS_COLUMNS)
    with pytest.raises(DumpError, match="does not exist"):
        dumpio.open_dump(tmp_path / "nope.dump")


def test_inputs_as_atomgroups_or_selections(tmp_path):
    s = synthetic.spherical_cap(90, 60.0, seed=5)
    path = tmp_path / "cap.dump"
    dumpio.write_dump(path, [(0, synthetic.dump_table(s["positions"], s["types"]))], s["box"])
    u = dumpio.open_dump(path)
    by_string = ca.ContactAngle(u, fluid="type 1", wall="type 2").run()
    by_group = ca.ContactAngle(u.atoms, fluid=u.select_atoms("type 1"), wall=u.select_atoms("type 2")).run()
    assert by_group.results.theta_cap[0] == by_string.results.theta_cap[0]
    assert by_group.results.n_drop.dtype.kind == "i"
    assert list(by_group.table()[0])[:3] == ["frame", "time", "theta_cap"]
    with pytest.raises(ParameterError, match="AtomGroup or a selection string"):
        ca.ContactAngle(u, fluid=1)
    with pytest.raises(ParameterError, match="no wall atoms"):
        ca.ContactAngle(u, wall="type 7")
    with pytest.raises(ParameterError, match="needs wall particles"):
        ca.ContactAngle(u, wall=None)
    with pytest.raises(ParameterError, match="no frames"):
        ca.ContactAngle(u).run(start=5)


def test_main_drop_is_whole_across_the_boundary():
    from pfsph.analysis.drop import main_drop

    s = synthetic.spherical_cap(90, 150.0, seed=3)
    fluid, wall, lengths = _split(s)
    shifted = fluid.copy()
    shifted[:, 0] = np.mod(shifted[:, 0] + lengths[0] / 2, lengths[0])
    drop = main_drop(shifted, lengths, wall=wall)
    assert drop.mask.all() and drop.n_particles == len(fluid)
    assert np.ptp(drop.positions[:, 0]) == pytest.approx(np.ptp(fluid[:, 0]), abs=1e-9)
    assert drop.wall_top == pytest.approx(wall[:, 2].max())
    assert np.mod(drop.com[0] - lengths[0] / 2, lengths[0]) == pytest.approx(s["center"][0], abs=0.05)
    assert drop.com[1] == pytest.approx(s["center"][1], abs=0.05)
