"""The benchmark's statistics: interleaved rounds, ratios taken within a round, best and median."""

import pytest

from pfsph import bench, timing


def test_rounds_rotate_so_no_model_always_runs_first():
    keys = [("pfsph", 1), ("mdpd", 1), ("pfsph", 2)]
    firsts = {timing.rounds_order(keys, k)[0] for k in range(3)}
    assert firsts == set(keys)
    assert sorted(timing.rounds_order(keys, 4)) == sorted(keys)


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
    info = timing.machine()
    assert info["cores"] >= 1 and info["cpu"]


def test_hybrid_speedup_against_one_rank_one_thread_within_rounds():
    runs = [{"ranks": r, "threads": t, "round": rnd, "particle_steps_per_s": rate * f}
            for rnd, f in ((0, 1.0), (1, 0.5)) for (r, t), rate in (((1, 1), 100.0), ((2, 1), 190.0), ((1, 2), 170.0))]
    h = bench.summarise_hybrid(runs)
    assert h[(2, 1)]["speedup"]["median"] == pytest.approx(1.9)
    assert h[(1, 2)]["speedup"]["min"] == pytest.approx(1.7)
    assert h[(1, 1)]["best"] == 100.0 and h[(1, 1)]["median"] == 75.0


def test_sizes_cost_per_core_relative_to_cheapest():
    runs = [{"atoms": n, "ranks": 1, "round": 0, "particle_steps_per_s": rate, "bytes_per_particle": b}
            for n, rate, b in ((2048, 5e5, 900.0), (16384, 1e6, 800.0), (131072, 8e5, 780.0))]
    s = bench.summarise_sizes(runs)
    assert s[16384]["ns_per_particle_step"] == pytest.approx(1000.0)
    assert s[2048]["relative"] == pytest.approx(2.0) and s[131072]["relative"] == pytest.approx(1.25)
    assert s[2048]["bytes_per_particle"] == 900.0


def test_targets_report_met_and_missed():
    summary = {"table": {("pfsph", 2): {"median": 1.1e6}},
               "ratios": {("pfsph", "sph/taitwater/morris", 1): {"median": 1.9, "min": 1.8, "max": 2.0}},
               "speedup": {"pfsph": {"median": 1.85, "min": 1.8, "max": 1.9}}}
    sizes = {2048: {"relative": 1.4}, 16384: {"relative": 1.0}}
    rows = {w: (v, met) for w, v, _, met in bench.targets(summary, None, sizes)}
    assert rows["pfsph on 2 cores, particle-steps/s (median, best layout)"] == (1.1e6, True)
    assert rows["pfsph / sph/taitwater/morris at 1 rank(s)"] == (1.9, False)
    assert rows["pfsph speed-up 1 -> 2 MPI ranks"] == (1.85, True)
    assert [met for w, (v, met) in rows.items() if w.startswith("cost per particle-step")] == [False]


def test_equal_particle_steps_per_size():
    assert bench.steps_for(16) == 300 and bench.steps_for(8) == 2400 and bench.steps_for(64) == 20


def test_the_flags_of_a_build_from_source_come_from_its_cmake_cache(tmp_path):
    build = tmp_path / "build-intree"
    build.mkdir()
    lmp = build / "lmp"
    lmp.write_text("#!/bin/sh\n")
    lmp.chmod(0o755)
    (build / "CMakeCache.txt").write_text(
        "# For build in directory: x\n//Flags used by the CXX compiler\nCMAKE_CXX_FLAGS:STRING=-fPIC\n"
        "CMAKE_CXX_FLAGS_RELEASE:STRING=-O3 -DNDEBUG\nCMAKE_BUILD_TYPE:STRING=Release\nBUILD_OMP:BOOL=on\n"
        "CMAKE_CXX_COMPILER:FILEPATH=/usr/bin/c++\n"
        "CMAKE_PROJECT_lammps_INCLUDE:UNINITIALIZED=/src/cmake/pfsph-in-tree.cmake\n")
    lines = bench.build_flags(lmp)
    assert "build type Release: -fPIC -O3 -DNDEBUG -fopenmp" in lines[0]
    assert lines[1].startswith("pfsph styles (in-tree)") and "-fno-math-errno" in lines[1]
    (build / "CMakeCache.txt").unlink()
    assert "flags unknown" in bench.build_flags(lmp)[0]


def test_the_installed_plugin_records_its_flags():
    lines = bench.build_flags(None)
    assert lines[1].startswith("pfsph styles (plugin): compiler: ") and "-fno-math-errno" in lines[1]


def test_another_lmp_must_be_an_executable_file(tmp_path):
    from pfsph.errors import MissingFileError
    from pfsph.run import lmp_command

    with pytest.raises(MissingFileError, match="no executable file"):
        lmp_command(1, tmp_path / "nowhere" / "lmp")
    exe = tmp_path / "lmp"
    exe.write_text("#!/bin/sh\n")
    exe.chmod(0o755)
    assert lmp_command(1, exe) == [str(exe)]
