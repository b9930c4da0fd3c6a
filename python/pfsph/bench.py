"""Throughput benchmark: pfsph against LAMMPS's own SPH and many-body DPD styles.

All models run the same configuration (``inputs/bench_throughput.lmp``: an fcc
lattice at number density 39.2 per h^3, 16,384 particles by default, cutoff h = 1,
skin 0.1, periodic box, 300 steps, fixed time step) on 1 and 2 MPI ranks.

Machines are noisy (shared vCPUs), so one run per model means little.  The runs
are **interleaved and repeated**: each round runs every (model, ranks) once, in
an order that rotates from round to round, and ``--repeats`` rounds (default 3)
are made.  The table reports, per model and rank count, the best (minimum) and
the median loop time as particle-steps per second, and the ratios are taken
**within each round** (runs measured side by side) and then summarised by their
median and range over the rounds: pfsph against each model at equal ranks, and
each model's speed-up from the first to the last rank count.  The machine (CPU,
vector flags, cores) and the LAMMPS build are printed with the table.

Two more tables come from the same deck, interleaved and repeated the same way:

* **hybrid**: pfsph on MPI ranks x OpenMP threads (the /omp styles through
  ``-sf omp -pk omp N``): 1 x 1, 2 x 1 and 1 x 2 on two cores, with the
  speed-up of each against 1 x 1 within a round;
* **sizes**: the cost of one particle-step (ns, on one rank) from 2,048 to
  1,048,576 particles (8 to 64 fcc cells a side), relative to the cheapest size,
  and the memory per particle that LAMMPS reports for the run;
* **wall**: the wall-share table of :mod:`pfsph.bench_wall`: drops of the paper's
  sizes on its 128 x 64 h wall with and without ``fix pfsph/wall/active``, and a
  wall-area sweep, against the free drop (about 15 min; its CSV goes to a
  temporary folder, ``python -m pfsph.bench_wall --csv ...`` keeps it).

The last lines compare the measured numbers with the project's targets
(docs/performance.md).

    pfsph bench [--cells 16] [--steps 300] [--ranks 1 2] [--repeats 3]
                [--tables models hybrid sizes wall] [--sizes 8 16 32 64] [--json out.json]

(or ``python -m pfsph.bench``).  Nothing is asserted: this is a measurement.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
from pathlib import Path

from .errors import LogError
from .lammps_log import lammps_version, loop_summary, memory_per_rank
from .params import NUMBER_DENSITY
from .decks import find_deck, include_path
from .run import run_deck
from .timing import machine, rounds_order

FCC_ATOMS_PER_CELL = 4
DECK = "bench_throughput.lmp"

#: model name (as printed) -> the deck's ``model`` variable
MODELS = {
    "pfsph": "pfsph",
    "sph/taitwater/morris": "sph_taitwater",
    "mdpd": "mdpd",
}

#: the tables the benchmark can print
TABLES = ("models", "hybrid", "sizes", "wall")
#: MPI ranks x OpenMP threads of the hybrid table
HYBRID = ((1, 1), (2, 1), (1, 2))
#: particle-steps of one run at the default size (16 cells, 300 steps); the sizes table keeps it
PARTICLE_STEPS = FCC_ATOMS_PER_CELL * 16**3 * 300
#: the project's throughput targets (docs/performance.md)
TARGET_RATE_2_CORES = 1.0e6
TARGET_RATIO_TAITWATER = 2.0
TARGET_SPEEDUP = 1.8
TARGET_SIZE_SPREAD = 1.3


def _cmake_cache(path: Path) -> dict:
    """``{KEY: value}`` of a CMakeCache.txt (``KEY:TYPE=value`` lines)."""
    out = {}
    for line in path.read_text(errors="replace").splitlines():
        if line and not line.startswith(("#", "//")) and "=" in line and ":" in line.split("=", 1)[0]:
            key, value = line.split("=", 1)
            out[key.split(":", 1)[0]] = value
    return out


def build_flags(lmp: Path | None = None) -> list[str]:
    """What the LAMMPS styles and the pfsph styles of a run were compiled with, one line each.

    ``lmp`` None: the environment's LAMMPS (the PyPI wheel, whose own styles carry the wheel's build
    flags, which it does not record) and the installed plugin (``pfsph_build_flags.txt``, written by this
    project's CMake build beside the styles).  Another ``lmp``: the CMakeCache.txt of its build folder (its
    folder or the one above), for LAMMPS's styles; an in-tree pfsph build (cmake/pfsph-in-tree.cmake) adds
    its own options to pfsph's sources only.
    """
    if lmp is None:
        from .plugin import plugin_dir

        flags = Path(plugin_dir()) / "pfsph_build_flags.txt"
        plugin = (" ".join(flags.read_text().split()) if flags.is_file()
                  else "not recorded (a plugin built before pfsph_build_flags.txt existed)")
        return ["LAMMPS styles (sph/taitwater/morris, mdpd): the PyPI wheel's build (flags not recorded; a "
                "generic x86-64 build)", f"pfsph styles (plugin): {plugin}"]
    lmp = Path(lmp).resolve()
    for folder in (lmp.parent, lmp.parent.parent):
        cache = folder / "CMakeCache.txt"
        if cache.is_file():
            c = _cmake_cache(cache)
            kind = c.get("CMAKE_BUILD_TYPE", "")
            flags = " ".join(f for f in (c.get("CMAKE_CXX_FLAGS", ""), c.get(f"CMAKE_CXX_FLAGS_{kind.upper()}", ""))
                             if f)
            omp = " -fopenmp (BUILD_OMP)" if c.get("BUILD_OMP", "").lower() in ("on", "1", "true", "yes") else ""
            lines = [f"LAMMPS styles: {c.get('CMAKE_CXX_COMPILER', '?')}, build type {kind or '-'}: {flags}{omp} "
                     f"({cache})"]
            if "pfsph-in-tree.cmake" in c.get("CMAKE_PROJECT_lammps_INCLUDE", ""):
                lines.append(f"pfsph styles (in-tree): the same{omp} plus -fno-math-errno -fopenmp-simd "
                             "(cmake/pfsph-in-tree.cmake)")
            else:
                lines.append("pfsph styles: as that build loads them (a plugin: its own build's flags)")
            return lines
    return [f"LAMMPS {lmp}: no CMakeCache.txt in its folder or the one above: flags unknown"]


def run_model(model: str, cells: int, steps: int, ranks: int, workdir: Path, threads: int = 0,
              lmp: Path | None = None) -> dict:
    """Run one model and return its loop time, particle-steps per second and memory per particle.

    ``threads`` = 0 runs the plain styles; ``threads`` >= 1 the /omp styles on that many
    OpenMP threads per rank (``-sf omp -pk omp threads``).  ``lmp``: another LAMMPS executable
    (a build from source) instead of the environment's.
    """
    extra_args, extra_env = (), None
    if threads:
        extra_args = ("-sf", "omp", "-pk", "omp", threads)
        extra_env = {"OMP_NUM_THREADS": threads}
    run = run_deck(find_deck(DECK), workdir, nprocs=ranks, log_name="none", timeout=3600,
                   variables={"model": MODELS[model], "cells": cells, "steps": steps,
                              "params": include_path("paper")},
                   extra_args=extra_args, extra_env=extra_env, lmp=lmp)
    try:
        loop = loop_summary(run.output)
    except LogError as exc:
        raise LogError(f"benchmark run of {model} on {ranks} ranks: {exc}") from None
    seconds, nsteps, natoms = loop.seconds, loop.steps, loop.atoms
    memory = memory_per_rank(run.output)
    return {
        "lammps": lammps_version(run.output),
        "model": model,
        "ranks": ranks,
        "threads": threads,
        "atoms": int(natoms),
        "steps": int(nsteps),
        "seconds": seconds,
        "particle_steps_per_s": natoms * nsteps / seconds,
        # LAMMPS's estimate of what it allocated (atoms, ghosts, neighbour lists), all ranks
        "bytes_per_particle": memory * 2**20 * ranks / natoms if memory else None,
    }


def steps_for(cells: int, steps: int = 300) -> int:
    """Steps of a run of ``cells`` cells a side that make as many particle-steps as 16 cells x ``steps``."""
    return max(20, round(steps * 16**3 / cells**3))


def ratios_within_rounds(runs: list[dict], key, num, den) -> dict | None:
    """Median and range over rounds of rate(num) / rate(den), both from the same round."""
    by_round = {}
    for x in runs:
        by_round.setdefault(x["round"], {})[key(x)] = x["particle_steps_per_s"]
    vals = sorted(rd[num] / rd[den] for rd in by_round.values() if num in rd and den in rd)
    return {"median": statistics.median(vals), "min": vals[0], "max": vals[-1]} if vals else None


def summarise_hybrid(runs: list[dict]) -> dict:
    """Best and median rate per (ranks, threads), and the speed-up of each against 1 x 1 within rounds."""
    key = lambda x: (x["ranks"], x["threads"])  # noqa: E731
    out = {}
    for rt in sorted({key(x) for x in runs}):
        rates = sorted(x["particle_steps_per_s"] for x in runs if key(x) == rt)
        out[rt] = {"best": rates[-1], "median": statistics.median(rates), "n": len(rates),
                   "speedup": ratios_within_rounds(runs, key, rt, (1, 1))}
    return out


def summarise_sizes(runs: list[dict]) -> dict:
    """Per particle count: median ns per particle-step (times ranks: per core), relative to the cheapest."""
    out = {}
    for n in sorted({x["atoms"] for x in runs}):
        mine = [x for x in runs if x["atoms"] == n]
        cost = statistics.median(1e9 * x["ranks"] / x["particle_steps_per_s"] for x in mine)
        mem = [x["bytes_per_particle"] for x in mine if x["bytes_per_particle"]]
        out[n] = {"ns_per_particle_step": cost, "n": len(mine),
                  "bytes_per_particle": statistics.median(mem) if mem else None}
    cheapest = min(v["ns_per_particle_step"] for v in out.values())
    for v in out.values():
        v["relative"] = v["ns_per_particle_step"] / cheapest
    return out


def targets(summary: dict | None, hybrid: dict | None, sizes: dict | None) -> list[tuple[str, float, float, bool]]:
    """(what, measured, target, met) for each target the measured tables can answer."""
    rows = []
    two_core = []
    if summary and ("pfsph", 2) in summary["table"]:
        two_core.append(summary["table"][("pfsph", 2)]["median"])
    if hybrid:
        two_core += [v["median"] for (r, t), v in hybrid.items() if r * t == 2]
    if two_core:
        best = max(two_core)
        rows.append(("pfsph on 2 cores, particle-steps/s (median, best layout)", best, TARGET_RATE_2_CORES,
                     best >= TARGET_RATE_2_CORES))
    if summary:
        for (a, b, r), v in summary["ratios"].items():
            if b == "sph/taitwater/morris" and v:
                rows.append((f"pfsph / sph/taitwater/morris at {r} rank(s)", v["median"], TARGET_RATIO_TAITWATER,
                             v["median"] >= TARGET_RATIO_TAITWATER))
        sp = summary["speedup"].get("pfsph")
        if sp:
            rows.append(("pfsph speed-up 1 -> 2 MPI ranks", sp["median"], TARGET_SPEEDUP,
                         sp["median"] >= TARGET_SPEEDUP))
    if hybrid and (1, 2) in hybrid and hybrid[(1, 2)]["speedup"]:
        sp = hybrid[(1, 2)]["speedup"]["median"]
        rows.append(("pfsph/omp speed-up 1 -> 2 threads", sp, TARGET_SPEEDUP, sp >= TARGET_SPEEDUP))
    if sizes and len(sizes) > 1:
        spread = max(v["relative"] for v in sizes.values())
        rows.append((f"cost per particle-step, most/least over {min(sizes)}-{max(sizes)} particles", spread,
                     TARGET_SIZE_SPREAD, spread <= TARGET_SIZE_SPREAD))
    return rows


def summarise(runs: list[dict], models: list[str], ranks: list[int]) -> dict:
    """Best and median throughput per (model, ranks); ratios within rounds, summarised over rounds."""
    table = {}
    for model in models:
        for r in ranks:
            mine = [x for x in runs if x["model"] == model and x["ranks"] == r]
            rates = sorted(x["particle_steps_per_s"] for x in mine)
            table[(model, r)] = {"best": rates[-1], "median": statistics.median(rates), "n": len(rates)}
    key = lambda x: (x["model"], x["ranks"])  # noqa: E731
    ratios = {}
    if "pfsph" in models:
        for model in models:
            for r in ranks:
                ratios[("pfsph", model, r)] = ratios_within_rounds(runs, key, ("pfsph", r), (model, r))
    speedup = {model: ratios_within_rounds(runs, key, (model, ranks[-1]), (model, ranks[0])) for model in models} \
        if len(ranks) > 1 else {}
    return {"table": table, "ratios": ratios, "speedup": speedup}


def _interleave(configs: list, repeats: int, run, label) -> list[dict]:
    """Run every config once per round, in an order rotated from round to round."""
    runs = []
    for rnd in range(repeats):
        for cfg in rounds_order(configs, rnd):
            res = run(cfg)
            res["round"] = rnd
            runs.append(res)
            print(f"  round {rnd + 1}: {label(cfg):34s} {res['seconds']:8.2f} s  "
                  f"{res['particle_steps_per_s'] / 1e3:8.1f} k particle-steps/s", flush=True)
    return runs


def main(argv: list[str] | None = None, prog: str = "python -m pfsph.bench") -> int:
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    parser.add_argument("--cells", type=int, default=16, help="fcc cells per side (16 -> 16,384 particles)")
    parser.add_argument("--steps", type=int, default=300, help="time steps per run")
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2], help="MPI rank counts")
    parser.add_argument("--repeats", type=int, default=3, help="rounds of interleaved runs (at least 1; 3)")
    parser.add_argument("--models", nargs="+", default=list(MODELS), choices=list(MODELS))
    parser.add_argument("--tables", nargs="+", default=list(TABLES), choices=list(TABLES),
                        help="tables to measure (default: all)")
    parser.add_argument("--sizes", type=int, nargs="+", default=[8, 16, 32, 64],
                        help="fcc cells per side of the sizes table (8 -> 2,048 ... 64 -> 1,048,576 particles)")
    parser.add_argument("--json", type=Path, help="also write every run and the summary here")
    parser.add_argument("--lmp", type=Path,
                        help="another LAMMPS executable to run (e.g. a build from source with pfsph in-tree, "
                             "where pfsph and sph/taitwater share the compiler flags), under the mpiexec beside "
                             "it or on PATH")
    args = parser.parse_args(argv)
    if args.cells < 3 or args.steps < 1 or min(args.ranks) < 1 or args.repeats < 1 or min(args.sizes) < 3:
        parser.error("need --cells >= 3, --sizes >= 3, --steps >= 1, ranks >= 1 and --repeats >= 1")

    natoms = FCC_ATOMS_PER_CELL * args.cells**3
    host = machine()
    print(f"pfsph benchmark: {natoms} particles (fcc, n = {NUMBER_DENSITY}/h^3), cutoff 1 h, skin 0.1 h, "
          f"{args.steps} steps; {args.repeats} interleaved rounds per table")
    print(f"machine: {host['cpu']}, {host['cores']} cores, flags {' '.join(host['flags']) or '-'}")
    doc = {"machine": host, "cells": args.cells, "steps": args.steps}
    version = None
    summary = hybrid = sizes = None
    with tempfile.TemporaryDirectory(prefix="pfsph-bench-") as tmp:
        def run(cfg):
            nonlocal version
            res = run_model(*cfg[:4], Path(tmp), threads=cfg[4], lmp=args.lmp)
            version = version or res.get("lammps")
            res.pop("lammps", None)
            return res

        if "models" in args.tables:
            print(f"\nmodels: {len(args.models)} models x ranks {args.ranks}")
            configs = [(m, args.cells, args.steps, r, 0) for r in args.ranks for m in args.models]
            runs = _interleave(configs, args.repeats, run, lambda c: f"{c[0]} {c[3]} rank(s)")
            summary = summarise(runs, args.models, args.ranks)
            doc["runs"] = runs
            print("\n| model | ranks | k particle-steps/s, best | median | pfsph / model, median of rounds (range) |")
            print("|---|---|---|---|---|")
            for (model, r), row in summary["table"].items():
                ratio = summary["ratios"].get(("pfsph", model, r))
                rtxt = f"{ratio['median']:.2f} ({ratio['min']:.2f}-{ratio['max']:.2f})" if ratio else "-"
                print(f"| {model} | {r} | {row['best'] / 1e3:.1f} | {row['median'] / 1e3:.1f} | {rtxt} |")
            if summary["speedup"]:
                print(f"\nspeed-up from {args.ranks[0]} to {args.ranks[-1]} ranks, median of rounds (range):")
                for model, sp in summary["speedup"].items():
                    print(f"  {model:22s} {sp['median']:.2f} ({sp['min']:.2f}-{sp['max']:.2f})")
            doc["summary"] = {
                "table": [{"model": m, "ranks": r, **v} for (m, r), v in summary["table"].items()],
                "ratios": [{"models": [a, b], "ranks": r, **(v or {})} for (a, b, r), v in summary["ratios"].items()],
                "speedup": summary["speedup"]}

        if "hybrid" in args.tables:
            print("\nhybrid: pfsph on MPI ranks x OpenMP threads (-sf omp -pk omp N)")
            configs = [("pfsph", args.cells, args.steps, r, t) for r, t in HYBRID]
            runs = _interleave(configs, args.repeats, run, lambda c: f"pfsph/omp {c[3]} rank(s) x {c[4]} thread(s)")
            hybrid = summarise_hybrid(runs)
            doc["hybrid_runs"] = runs
            print("\n| ranks x threads | k particle-steps/s, best | median | speed-up vs 1 x 1, median (range) |")
            print("|---|---|---|---|")
            for (r, t), v in hybrid.items():
                sp = v["speedup"]
                print(f"| {r} x {t} | {v['best'] / 1e3:.1f} | {v['median'] / 1e3:.1f} | "
                      f"{sp['median']:.2f} ({sp['min']:.2f}-{sp['max']:.2f}) |")
            doc["hybrid"] = [{"ranks": r, "threads": t, **v} for (r, t), v in hybrid.items()]

        if "sizes" in args.tables:
            print(f"\nsizes: pfsph on 1 rank, {args.sizes} fcc cells a side, steps for equal particle-steps")
            configs = [("pfsph", c, steps_for(c, args.steps), 1, 0) for c in args.sizes]
            runs = _interleave(configs, args.repeats, run,
                               lambda c: f"pfsph {FCC_ATOMS_PER_CELL * c[1]**3} particles x {c[2]} steps")
            sizes = summarise_sizes(runs)
            doc["size_runs"] = runs
            print("\n| particles | ns per particle-step (1 core), median | relative to cheapest | memory, bytes per particle |")
            print("|---|---|---|---|")
            for n, v in sizes.items():
                mem = f"{v['bytes_per_particle']:.0f}" if v["bytes_per_particle"] else "-"
                print(f"| {n} | {v['ns_per_particle_step']:.0f} | {v['relative']:.2f} | {mem} |")
            doc["sizes"] = [{"particles": n, **v} for n, v in sizes.items()]

        if "wall" in args.tables:
            from . import bench_wall

            print("\nwall: the wall's share of a step, with and without fix pfsph/wall/active (pfsph.bench_wall)")
            bench_wall.main(["--repeats", str(args.repeats), "--csv", str(Path(tmp) / "wall_economy.csv")])

    where = f"{args.lmp}" if args.lmp else "PyPI wheel, MPICH; the pfsph plugin"
    print(f"\nLAMMPS {version or '?'} ({where}); compiler flags of the ratios' two sides:")
    doc["builds"] = build_flags(args.lmp)
    for line in doc["builds"]:
        print(f"  {line}")
    rows = targets(summary, hybrid, sizes)
    if rows:
        print("\ntargets (docs/performance.md):")
        for what, value, goal, met in rows:
            print(f"  {'met    ' if met else 'NOT met'}  {what}: {value:,.2f} (target {goal:,.2f})")
    doc["lammps"] = version
    doc["targets"] = [{"what": w, "measured": v, "target": g, "met": m} for w, v, g, m in rows]
    if args.json:
        args.json.write_text(json.dumps(doc, indent=2))
    return 0


if __name__ == "__main__":
    from .errors import report_errors

    sys.exit(report_errors(main))
