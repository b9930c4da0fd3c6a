"""python -m pfsph.bench_noise: the rows of a small interleaved benchmark, and its refusals."""

from __future__ import annotations

import pytest

from pfsph import bench_noise
from pfsph.errors import ParameterError


def test_a_small_benchmark_gives_a_row_per_run_and_the_ratios_of_its_round():
    rows = bench_noise.benchmark(T=3e-4, rounds=2, cells=3, eq=20, steps=40, models=("off", "noise"),
                                 echo=lambda _: None)
    assert sorted((r["round"], r["model"]) for r in rows) == [(0, "noise"), (0, "off"), (1, "noise"), (1, "off")]
    for r in rows:
        assert r["atoms"] == 108 and r["steps"] == 40 and r["cpu_s"] > 0 and r["model_time"] > 0
        if r["model"] == "off":
            assert r["ratio_per_step"] == 1.0 and r["temp"] < 1e-20
        else:
            assert r["ratio_per_step"] > 0 and r["temp"] > 1e-5  # no timing is asserted: a measurement
    assert "per model time / off" in bench_noise.report(rows, 3e-4)


def test_the_baseline_and_the_arguments_are_checked():
    with pytest.raises(ParameterError, match="must include 'off'"):
        bench_noise.benchmark(models=("noise",))
    with pytest.raises(ParameterError, match="--T > 0"):
        bench_noise.main(["--T", "0"])
