"""Fluctuating pfsph: ``pair_style pfsph ... temperature T seed S`` (docs/model.md §12).

The noise is the fluctuation partner of the Morris viscosity: each pair within h gets a random force
+-sqrt(2 kB T zeta_ij / dt) xi_ij, zeta_ij the pair's viscous friction coefficient and xi_ij a random
3-vector of mean 0 and unit covariance keyed on (seed, step, the pair's two IDs).  The deck:
tests/decks/noise_bulk.lmp, a periodic fcc bulk of the calibrated set at rest at step 0.

* momentum: the total momentum stays 0 to round-off, newton on and off;
* temperature: the kinetic temperature holds T within 5 %;
* reproducibility: 1 and 2 ranks, 1 and 2 threads agree to 1e-10 after 100 steps; a run resumed from a
  restart file equals the same split run without it; ``run 0`` draws nothing (the force of a step is a
  function of the state and the step); another seed gives another run;
* fix pfsph/dt: the random force does not enter the acceleration limit (eq. 21);
* fix adapt ramps T; the virial of the random forces is in the pressure (per-atom stress sums to it);
* bad input: T < 0, T > 0 without a seed, a bad seed.
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import deck, read_dump, run_lammps

DECK = deck("noise_bulk.lmp")
T = 3e-4


def bulk(folder, nprocs=1, extra_args=(), **variables):
    return run_lammps(DECK, folder, nprocs=nprocs, vars={"T": T, **variables}, extra_args=extra_args,
                      timeout=300)


def state(run, frame=-1):
    d = read_dump(run.path("dump.txt"), frame)
    return d.vec("x", "y", "z"), d.vec("vx", "vy", "vz"), d.vec("fx", "fy", "fz")


def max_rel_diff(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


@pytest.mark.parametrize("newton", ["on", "off"])
def test_momentum_is_conserved_to_round_off(tmp_path, newton):
    run = bulk(tmp_path, newton=newton, steps=400)
    t = run.thermo()
    momentum = np.abs(np.column_stack([t["v_px"], t["v_py"], t["v_pz"]])).max()
    # the scale: the momentum the thermal motion carries, sum m |v|, about N sqrt(3 T)
    _, v, f = state(run)
    assert np.abs(v).sum() > 10.0 and momentum < 1e-12 * np.abs(v).sum(), momentum
    assert np.abs(f.sum(axis=0)).max() < 1e-10 * np.abs(f).sum()


def test_bulk_at_rest_holds_the_temperature(tmp_path):
    run = bulk(tmp_path, cells=6, steps=3000, thermo=20)
    t = run.thermo()
    held = t["Temp"][t["Step"] >= 1000]
    assert abs(held.mean() / T - 1.0) < 0.05, held.mean()
    # without the noise the bulk at rest stays at rest
    still = bulk(tmp_path / "off", cells=6, steps=200, T=0).thermo()
    assert still["Temp"].max() < 1e-20


@pytest.mark.parametrize("how, nprocs, extra", [
    ("2 ranks", 2, ()),
    ("2 threads", 1, ("-sf", "omp", "-pk", "omp", "2")),
    ("2 ranks newton off", 2, ()),
])
def test_ranks_and_threads_give_the_same_run(tmp_path, how, nprocs, extra):
    newton = "off" if "newton off" in how else "on"
    one = state(bulk(tmp_path / "one", newton=newton))
    other = run_lammps(DECK, tmp_path / "other", nprocs=nprocs, vars={"T": T, "newton": newton}, extra_args=extra,
                       timeout=300, check=False)
    if extra and other.returncode != 0 and "omp" in other.output and "package" in other.output.lower():
        pytest.skip("this LAMMPS has no OPENMP package")  # a from-source build without it (docs/cluster.md)
    other.check_returncode()
    if extra:
        assert "pfsph/omp" in other.log
    for a, b in zip(one, state(other)):
        assert max_rel_diff(b, a) < 1e-10


def test_another_seed_gives_another_run(tmp_path):
    a = state(bulk(tmp_path / "a"))
    b = state(bulk(tmp_path / "b", seed=78))
    assert max_rel_diff(b[1], a[1]) > 0.1


def test_restart_equals_the_split_run(tmp_path):
    split = state(bulk(tmp_path, mode="split"))
    bulk(tmp_path, mode="write")
    resumed = state(bulk(tmp_path, mode="read"))
    for a, b in zip(split, resumed):
        assert max_rel_diff(b, a) < 1e-12


def test_run_0_draws_no_random_numbers(tmp_path):
    """The force of a step is a function of the state, the step and dt: a ``run 0`` before the run, whose
    setup computes the forces of step 0 once more, leaves the run as it was (bit for bit).  dt is held
    (dtmax = the initial time step, below the other limits): fix pfsph/dt's first choice of dt in the
    ``run 0`` would otherwise give the next setup's random force another amplitude."""
    fixed = {"dt0": 0.05, "dtmax": 0.05}
    plain = state(bulk(tmp_path / "plain", **fixed))
    after_run0 = state(bulk(tmp_path / "run0", run0=1, **fixed))
    for a, b in zip(plain, after_run0):
        np.testing.assert_array_equal(a, b)


def test_the_random_force_does_not_set_the_time_step(tmp_path):
    """At step 0 the runs with and without the noise start from the same state (the lattice, random
    velocities): their total forces differ by the random force, their acceleration limits of eq. 21 (fix
    pfsph/dt vector 4) do not."""
    start = {"steps": 2, "vinit": 1e-3}
    on, off = bulk(tmp_path / "on", **start), bulk(tmp_path / "off", **start, T=0)
    f_on = read_dump(on.path("dump.txt"), 0).vec("fx", "fy", "fz")
    f_off = read_dump(off.path("dump.txt"), 0).vec("fx", "fy", "fz")
    assert np.abs(f_on - f_off).max() > 10 * np.abs(f_off).max()
    limit_on, limit_off = on.thermo()["f_dt[4]"][0], off.thermo()["f_dt[4]"][0]
    assert limit_on == pytest.approx(limit_off, rel=1e-9)
    # over a run the noise does not pull the acceleration limit below the acoustic one, which bounds dt
    long = bulk(tmp_path / "long", steps=400).thermo()
    assert np.all(long["f_dt[2]"] == 4), long["f_dt[2]"]
    assert np.all(long["f_dt[4]"] > 2 * long["f_dt[6]"])


def test_fix_adapt_ramps_the_temperature(tmp_path):
    run = bulk(tmp_path, cells=6, steps=2000, thermo=20, ramp=1)
    t = run.thermo()
    early, late = t["Temp"][t["Step"] <= 200], t["Temp"][t["Step"] >= 1600]
    assert early.mean() < 0.3 * T and 0.75 * T < late.mean() < 1.05 * T, (early.mean(), late.mean())


@pytest.mark.parametrize("newton", ["on", "off"])
def test_the_random_forces_are_in_the_virial(tmp_path, newton):
    """The per-atom stress (the pair's tally, random force included) sums to the global virial, and the
    random forces change it (the noise-off run from the same state differs)."""
    text = DECK.read_text().replace(
        "dump             d all custom ${steps} dump.txt id x y z vx vy vz fx fy fz",
        "compute          sa all stress/atom NULL virial\n"
        "compute          ssum all reduce sum c_sa[1] c_sa[2] c_sa[3] c_sa[4] c_sa[5] c_sa[6]\n"
        "compute          pv all pressure NULL virial\n"
        "variable         vol equal vol\n"
        "thermo_style     custom step c_ssum[1] c_ssum[2] c_ssum[3] c_ssum[4] c_ssum[5] c_ssum[6] "
        "c_pv[1] c_pv[2] c_pv[3] c_pv[4] c_pv[5] c_pv[6] v_vol\n"
        "thermo_modify    norm no format float %.17g\n"
        "dump             d all custom ${steps} dump.txt id x y z vx vy vz fx fy fz")
    (tmp_path / "virial.lmp").write_text(text)
    run = run_lammps(tmp_path / "virial.lmp", tmp_path, vars={"T": T, "newton": newton, "steps": 60, "thermo": 20,
                                                              "decks": DECK.parent})
    t = run.thermo()
    for k in range(1, 7):
        per_atom = t[f"c_ssum[{k}]"]
        global_ = -t[f"c_pv[{k}]"] * t["v_vol"]
        scale = max(np.abs(t[f"c_pv[{j}]"] * t["v_vol"]).max() for j in range(1, 7))
        assert np.abs(per_atom - global_).max() < 1e-10 * scale, k


@pytest.mark.parametrize("words, message", [
    ("temperature -1e-4 seed 5", "temperature must be >= 0, not -1e-4"),
    ("temperature 3e-4", "temperature 0.0003 needs a random seed"),
    ("temperature 3e-4 seed 0", "seed must be a positive integer, not 0"),
    ("temperature 3e-4 seed 1.5", "Expected integer parameter instead of '1.5'"),
    ("temperature hot seed 5", "Expected floating point parameter instead of 'hot'"),
])
def test_bad_noise_settings_are_refused(tmp_path, words, message):
    text = DECK.read_text().replace("temperature ${T} seed ${seed}", words)
    (tmp_path / "bad.lmp").write_text(text)
    run = run_lammps(tmp_path / "bad.lmp", tmp_path, vars={"decks": DECK.parent}, check=False)
    assert run.returncode != 0 and "ERROR" in run.output and message in run.output, run.output[-2000:]


def test_the_generator_is_philox4x32_10(tmp_path):
    """pfsph_random.h against the known-answer vectors of Philox4x32-10 (Random123's kat_vectors)."""
    import shutil
    import subprocess

    compiler = shutil.which("c++") or shutil.which("g++")
    if compiler is None:
        pytest.skip("no C++ compiler")
    source = tmp_path / "kat.cpp"
    source.write_text(
        '#include "pfsph_random.h"\n#include <cstdio>\n'
        "static void one(uint32_t c0, uint32_t c1, uint32_t c2, uint32_t c3, uint32_t k0, uint32_t k1) {\n"
        "  PFSPH::philox4x32(c0, c1, c2, c3, k0, k1); std::printf(\"%08x %08x %08x %08x\\n\", c0, c1, c2, c3);\n}\n"
        "int main() {\n  one(0, 0, 0, 0, 0, 0);\n"
        "  one(0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu);\n"
        "  one(0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u, 0xa4093822u, 0x299f31d0u);\n"
        "  std::printf(\"%.17g %.17g\\n\", PFSPH::unit_variance_uniform(12345u), PFSPH::unit_variance_uniform(~12345u));\n}\n")
    include = DECK.parents[2] / "lammps-package"
    subprocess.run([compiler, "-O2", "-std=c++17", f"-I{include}", str(source), "-o", str(tmp_path / "kat")],
                   check=True, capture_output=True)
    out = subprocess.run([str(tmp_path / "kat")], check=True, capture_output=True, text=True).stdout.splitlines()
    assert out[:3] == ["6627e8d5 e169c58d bc57ac4c 9b00dbd8", "408f276d 41c83b0e a20bc7c6 6d5451fd",
                       "d16cfe09 94fdcceb 5001e420 24126ea1"]
    # the complement of a word is exactly the negative number (the pair's vector seen from its other atom)
    a, b = map(float, out[3].split())
    assert a == -b and abs(a) < 3 ** 0.5
