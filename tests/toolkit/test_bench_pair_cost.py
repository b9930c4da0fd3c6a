"""python -m pfsph.bench_pair_cost: its pair count against a brute-force count, and the rows of a small
interleaved run."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pfsph import bench_pair_cost
from pfsph.params import H, S_SF_FOR_PAPER_THETA


def brute_force_pairs(fluid, wall, box, periodic_z):
    """Fluid-fluid plus fluid-wall pairs closer than h, by the minimum image over every pair."""
    lengths = np.array(box, dtype=float)

    def distances(a, b):
        d = a[:, None, :] - b[None, :, :]
        for k in range(3 if periodic_z else 2):
            d[..., k] -= lengths[k] * np.round(d[..., k] / lengths[k])
        return np.sqrt((d ** 2).sum(axis=-1))

    ff = distances(fluid, fluid)
    n = int((ff[np.triu_indices(len(fluid), 1)] < H).sum())
    if len(wall):
        n += int((distances(fluid, wall) < H).sum())
    return n


@pytest.mark.parametrize("periodic_z", [False, True])
def test_the_pairs_within_h_are_those_a_brute_force_count_finds(periodic_z):
    rng = np.random.default_rng(3)
    box = (4.0, 3.0, 5.0)
    # coordinates outside [0, L) too (LAMMPS dumps wrapped ones, but a data file's may lie on the edge)
    fluid = rng.uniform(-1.0, 5.0, size=(300, 3)) * [1.0, 0.75, 0.8]
    wall = np.column_stack([rng.uniform(0, 4, 120), rng.uniform(0, 3, 120), rng.uniform(-0.5, 0.4, 120)])
    if periodic_z:
        fluid[:, 2] = np.mod(fluid[:, 2], box[2])
        wall[:, 2] = np.mod(wall[:, 2], box[2])
    counted = bench_pair_cost.pairs_within(fluid.copy(), wall.copy(), np.array(box), periodic_z)
    assert counted == brute_force_pairs(np.mod(fluid, box) if periodic_z else
                                        np.column_stack([np.mod(fluid[:, :2], box[:2]), fluid[:, 2]]),
                                        np.column_stack([np.mod(wall[:, :2], box[:2]), wall[:, 2]]),
                                        box, periodic_z)
    assert counted > 0


def test_a_small_run_gives_a_row_per_case_and_round_with_its_ratio(monkeypatch, tmp_path):
    small = {
        "benchmark": dataclasses.replace(bench_pair_cost.CASES["benchmark"],
                                         variables={"model": "pfsph", "cells": 3, "steps": 20}),
        "slab": dataclasses.replace(bench_pair_cost.CASES["slab"],
                                    variables={"cells": 3, "vacuum": 2, "steps": 20, "every": 10}),
        "sessile": dataclasses.replace(bench_pair_cost.CASES["sessile"],
                                       variables={"slist": S_SF_FOR_PAPER_THETA[80.0], "eq": 10, "ramp": 10, "settle": 10, "hold": 20,
                                                  "maxchunks": 1, "every": 10},
                                       scene=("drop", 1.2, 6.0, 6.0, 6.0, 0.0)),
    }
    monkeypatch.setattr(bench_pair_cost, "CASES", small)
    rows = bench_pair_cost.measure(["slab", "sessile"], rounds=2, folder=tmp_path, echo=lambda _: None)
    assert sorted((r["round"], r["case"]) for r in rows) == [(r, c) for r in (0, 1)
                                                              for c in ("benchmark", "sessile", "slab")]
    for r in rows:
        assert r["pairs"] > 0 and r["steps"] > 0 and r["cpu_s"] > 0 and r["ns_per_pair"] > 0
        assert r["pairs_min"] <= r["pairs"] <= r["pairs_max"]
        if r["case"] == "benchmark":
            assert r["ratio"] == 1.0 and r["atoms"] == 108 and r["frames"] == 1
    sessile = next(r for r in rows if r["case"] == "sessile")
    assert sessile["atoms"] > sessile["fluid"] > 0      # the wall's atoms are in the final frame
    assert sessile["frames"] > 1                        # the stage's dump frames are counted too
    assert sessile["runs"] == 4                         # eq, ramp, settle and the one hold
    text = bench_pair_cost.report(rows)
    assert "ns per pair interaction" in text and "sessile" in text
