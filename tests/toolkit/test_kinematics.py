"""Drop kinematics: a synthetic drop translated at known speed across the periodic boundary."""

import numpy as np
import pytest

from pfsph import dumpio, scene
from pfsph.analysis import kinematics, synthetic
from pfsph.params import NUMBER_DENSITY

#: the drop's radius, h
RADIUS = 1.6  # literal: a drop radius, not the EOS's kT
#: thickness of the film, h
FILM = 0.4


def _moving_drop_dump(path, speed, n_frames=12, dt_frame=50.0, with_film=False):
    wall = scene.flat_wall(12.0, 8.0)
    if with_film:
        wall = scene.prewet(wall, FILM, seed=1)
    drop = scene.droplet(radius=RADIUS, seed=2, placement="random")
    s = scene.place_droplet(wall, drop, x=9.0, y=4.0)
    fluid_drop = np.zeros(len(s.types), bool)
    fluid_drop[-drop.n_fluid:] = True
    rng = np.random.default_rng(0)
    frames = []
    for k in range(n_frames):
        pos = s.positions.copy()
        pos[fluid_drop, 0] += speed * k * dt_frame
        # front fluctuations of the wetting process
        pos[fluid_drop] += rng.normal(0, 0.05, (fluid_drop.sum(), 3))
        pos[:, 0] = np.mod(pos[:, 0], 12.0)
        frames.append((int(k * dt_frame * 100), synthetic.dump_table(pos, s.types)))
    dumpio.write_dump(path, frames, s.box)
    return s


@pytest.mark.parametrize("film", [False, True])
def test_speed_across_periodic_boundary(tmp_path, film):
    speed = 0.02  # h per time unit: 11 h in 550 time units, crossing x = 12 once
    _moving_drop_dump(tmp_path / "m.dump", speed, with_film=film)
    u = dumpio.open_dump(tmp_path / "m.dump")
    times = np.arange(12) * 50.0
    k = kinematics.DropKinematics(u, times=times, window=200.0).run()
    assert k.results.mean_velocity == pytest.approx(speed, rel=0.02)
    assert k.results.mean_velocity_com == pytest.approx(speed, rel=0.01)
    assert np.nanmax(np.abs(k.results.velocity_com - speed)) < 0.1 * speed
    assert np.ptp(k.results.com[:, 0]) == pytest.approx(speed * 550, rel=0.02)
    assert np.all(k.results.front > k.results.rear)
    n_true = scene.droplet(radius=RADIUS, seed=2, placement="random").n_fluid
    if film:  # film in the cells under the drop (footprint radius R + 1 cell) counts to the drop
        assert np.all(k.results.n_drop >= n_true)
        assert np.all(k.results.n_drop <= n_true + NUMBER_DENSITY * FILM * np.pi * (RADIUS + 1.0) ** 2)
    else:
        assert set(k.results.n_drop) == {n_true}


def test_times_from_the_log_replace_frame_times(tmp_path):
    _moving_drop_dump(tmp_path / "m.dump", 0.02, n_frames=6)
    u = dumpio.open_dump(tmp_path / "m.dump")
    times = np.array([0.0, 40.0, 100.0, 150.0, 190.0, 250.0])  # a varying dt, as with fix pfsph/dt
    k = kinematics.DropKinematics(u, times=times[::2]).run(step=2)
    np.testing.assert_array_equal(k.times, times[::2])
    assert [row["time"] for row in k.table()] == times[::2].tolist()
    assert k.results.com.shape == (3, 3) and "times" not in k.results
    with pytest.raises(ValueError, match="6 times given for 3 analyzed frames"):
        kinematics.DropKinematics(u, times=times).run(step=2)


def test_time_of_maximum_velocity():
    t = np.linspace(0, 100, 51)
    v = np.where(t < 50, 0.01 * t, 0.5 - 0.002 * (t - 50))  # speeds up, then slows down
    x = np.concatenate([[0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])
    w = kinematics.window_velocity(t, x, 10.0)
    assert t[np.nanargmax(w)] == pytest.approx(50, abs=4)
    assert np.nanmax(w) == pytest.approx(0.5, abs=0.03)


def test_bad_window():
    with pytest.raises(ValueError, match="window"):
        kinematics.window_velocity([0, 1, 2], [0, 1, 2], 0.0)
