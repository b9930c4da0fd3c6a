"""The benchmark's statistics: interleaved rounds, ratios taken within a round, best and median."""

import pytest

from pfsph import bench


def test_rounds_rotate_so_no_model_always_runs_first():
    keys = [("pfsph", 1), ("mdpd", 1), ("pfsph", 2)]
    firsts = {bench.rounds_order(keys, k)[0] for k in range(3)}
    assert firsts == set(keys)
    assert sorted(bench.rounds_order(keys, 4)) == sorted(keys)


def test_ratios_come_from_runs_measured_side_by_side():
    # round 0 is slow for everything (a noisy neighbour), round 1 fast: the ratio is 2 in both
    runs = [{"model": m, "ranks": 1, "round": rnd, "particle_steps_per_s": rate * f}
            for rnd, f in ((0, 1.0), (1, 3.0)) for m, rate in (("pfsph", 200.0), ("mdpd", 100.0))]
    s = bench.summarise(runs, ["pfsph", "mdpd"], [1])
    assert s["ratios"][("pfsph", "mdpd", 1)] == {"median": 2.0, "min": 2.0, "max": 2.0}
    assert s["table"][("pfsph", 1)] == {"best": 600.0, "median": 400.0, "n": 2}
    assert s["speedup"] == {}


def test_speedup_between_rank_counts():
    runs = [{"model": "pfsph", "ranks": r, "round": rnd, "particle_steps_per_s": rate}
            for rnd, (a, b) in enumerate(((100.0, 190.0), (100.0, 170.0), (100.0, 180.0)))
            for r, rate in ((1, a), (2, b))]
    sp = bench.summarise(runs, ["pfsph"], [1, 2])["speedup"]["pfsph"]
    assert sp["median"] == pytest.approx(1.8) and sp["min"] == pytest.approx(1.7)


def test_machine_names_the_cpu():
    info = bench.machine()
    assert info["cores"] >= 1 and info["cpu"]
