"""What a deck costs per pair interaction, against the throughput benchmark, on a free core.

A step of pfsph is two passes over the pairs within the kernel support h: the density pass (fix
pfsph/density) and the force pass (pair pfsph).  The unit of work is therefore the **pair interaction**:
one pair within h in one pass, 2 x (pairs within h) per step.  A deck's cost per pair interaction is its
CPU time per step over that; the ratio to the benchmark (``inputs/bench_throughput.lmp``, the periodic
bulk at rest of ``pfsph bench``) says how much a deck pays beyond the pairs themselves: its fixes
(density, dt, check, ave/time, gravity), the setup of its ``run`` blocks, energy and virial on output
steps, dumps, neighbour lists of wall atoms, small N per rank, surfaces.

The pairs are counted here, independently of the plugin, with a k-d tree (scipy ``cKDTree``, periodic
in x and y, and in z where the deck is): fluid-fluid and fluid-wall pairs within h, since a constant wall
(the calibrated set, every case here) drops the wall-wall pairs from the lists.  The frames counted are
the deck's own dumps (their fluid; the wall is frozen) and the final state of every atom, written after
the deck ends by a two-line wrapper (``include`` the deck, ``write_dump``); the benchmark has the final
frame only.  The count is the mean over those frames (its range is printed: the drop spreads).

The cases are the decks at their campaign sizes (config/config.yaml and pfsph.calibration: the laptop
grids), their stages shortened in proportion (:data:`CASES` says by how much), the campaign's output
intervals kept:

==================  ===========================================================================
benchmark           ``bench_throughput.lmp``: 16 fcc cells (16,384 particles), the paper's set, fixed dt
surface_tension     ``surface_tension.lmp``: a R = 3 h lattice drop (sigma-drop)
slab                ``surface_tension_slab.lmp``: 11 cells, vacuum 8 (sigma-slab)
sessile             ``sessile_drop.lmp``: R = 2 h on a 12 x 12 h wall (contact-angle), the 7 s_sf stages
critical            ``critical_drop.lmp``: R = 2.5 h on 16 x 16 h (critical laptop), tilt blocks of 150
sliding             ``sliding_drop.lmp``: R = 2 h on 32 x 16 h (sliding laptop), 90 deg, mu = 0.1
prewetted           ``sliding_drop.lmp``: R = 2 h on a 0.3 h film, 12 x 10 h (prewetted laptop, calibrated)
rough               ``sliding_drop.lmp``: R = 2 h on a zeta = 0.5, rms 0.25 h wall, 24 x 12 h (rough laptop)
film                ``film_stability.lmp``: a 0.3 h film on 12 x 12 h (film-map laptop)
==================  ===========================================================================

Every case runs once per round, the rounds interleaved (the order rotated from round to round), on one
rank; its cost is the sum of its ``run`` blocks' loop times times their CPU share (% CPU use), so that what
other processes took from the core is left out.  The ratio to the benchmark is taken within each round
(median and range printed), with the timer table (pair, neigh, comm, modify, output, other) per pair
interaction beside it, so that where a deck's step goes is read off (of the run blocks that print the
table: the critical deck's tilt blocks run with ``post no``).  The target (issue 21): 1.3x, or 1.4x
with a measured physics reason.

    python -m pfsph.bench_pair_cost [--cases sessile critical] [--rounds 3] [--csv FILE]

Nothing is asserted: this is a measurement.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .decks import find_deck, include_path
from .errors import ParameterError, report_errors
from .lammps_log import loop_summaries
from .params import H, S_SF_FOR_PAPER_THETA
from .run import run_deck
from .timing import machine, rounds_order, write_rows

TARGET = 1.3
ALLOWED = 1.4
SECTIONS = ("pair", "neigh", "comm", "modify", "output", "other")
FIELDS = (["case", "round", "atoms", "fluid", "pairs", "pairs_min", "pairs_max", "frames", "steps", "runs",
           "loop_s", "cpu_s", "ns_per_pair", "ratio", "tabled_steps"] + [f"{s}_s" for s in SECTIONS] + ["cpu"])


@dataclass(frozen=True)
class Case:
    """A deck at its campaign size: the deck, its scene (None: the deck makes its own atoms), its -var, and
    whether z is periodic (a drop or slab in a periodic box) or not (a wall)."""

    deck: str
    variables: dict
    scene: tuple = ()          # ("drop", R, lx, ly, lz, gap) | ("prewet", R, lx, ly, lz, T) | ("rough", ...) | ("film", ...)
    periodic_z: bool = False
    params: str = "calibrated"
    dumps: tuple = ("*.dump",)
    extra: dict = field(default_factory=dict)


S80 = S_SF_FOR_PAPER_THETA[80.0]
S60 = S_SF_FOR_PAPER_THETA[60.0]
G3_SLIDING = 0.0003417   # 3 x the paper's g of section 4.2, the laptop grids' (config/config.yaml)
G3_CRITICAL = 0.000492   # 3 x the paper's g of section 4.1


def _slide(eq, land, settle, hold, tilt, steps, restart_every):
    """The sliding deck's stages of a laptop grid (config/config.yaml), each divided by 8, its output
    intervals as they are (alpha = 90 deg, mu = 0.1, 3 x the paper's g)."""
    return {"alpha": 90, "mu": 0.1, "g": G3_SLIDING, "eq": eq // 8, "land": land // 8, "settle": settle // 8,
            "hold": hold // 8, "tilt": tilt // 8, "steps": steps // 8, "every": 200, "restart_every": restart_every}


#: the campaigns' stages, shortened in proportion (so that each stage keeps its share of the run) and with
#: their output intervals (thermo, dump, restart) as the campaigns run them
CASES = {
    "benchmark": Case("bench_throughput.lmp", {"model": "pfsph", "cells": 16, "steps": 600}, periodic_z=True,
                      params="paper"),
    # sigma-drop laptop: equil 1000 + 3000 steps, a dump with the per-atom stress every 500; here a third
    "surface_tension": Case("surface_tension.lmp", {"R": 3.0, "start": "lattice", "equil": 330, "steps": 1000,
                                                    "every": 500, "s": 0.05, "cohesion": "shared"},
                            periodic_z=True),
    # sigma-slab laptop: 4000 steps, thermo every 100; here a third
    "slab": Case("surface_tension_slab.lmp", {"cells": 11, "vacuum": 8, "steps": 1330, "every": 100},
                 periodic_z=True),
    # contact-angle laptop: eq 300, ramp 1500, settle 1500, 7 stages of 1500; here a fifth
    "sessile": Case("sessile_drop.lmp", {"slist": "0.05 0.04 0.03 0.02 0.01 0.005 0.001", "eq": 60, "ramp": 300,
                                         "settle": 300, "hold": 300, "maxchunks": 1, "every": 100},
                    scene=("drop", 2.0, 12.0, 12.0, 10.0, 0.5)),
    # critical laptop: eq 500, ramp 2000, settle 1500, hold 900 (up to 4 chunks), 4 reference blocks, blocks of
    # 150 steps 1 deg apart up to the onsets; here a quarter of the first stages and blocks 15 deg apart
    "critical": Case("critical_drop.lmp", {"s_sf": S80, "g": G3_CRITICAL, "eq": 125, "ramp": 500, "settle": 375,
                                           "hold": 225, "maxchunks": 1, "refblocks": 4, "block": 150,
                                           "dalpha": 15, "alpha_max": 90, "every": 150, "restart_every": 3000},
                     scene=("drop", 2.5, 16.0, 16.0, 12.0, 0.5)),
    "sliding": Case("sliding_drop.lmp", {"s_sf": S80, **_slide(500, 1500, 1000, 1000, 1000, 24000, 4000)},
                    scene=("drop", 2.0, 32.0, 16.0, 12.0, 0.5)),
    "prewetted": Case("sliding_drop.lmp", {"s_sf": S60, "ssf0": S60, **_slide(300, 1000, 700, 700, 700, 14000, 4000)},
                      scene=("prewet", 2.0, 12.0, 10.0, 10.0, 0.3)),
    "rough": Case("sliding_drop.lmp", {"s_sf": S80, "leakzwall": "local 0.3",
                                       **_slide(500, 1500, 1000, 1000, 1000, 20000, 4000)},
                  scene=("rough", 2.0, 24.0, 12.0, 12.0, 0.5)),
    # film-map laptop: relax 400, up to 60000 steps or 400 time units (fix halt); here relax 50, 2000 steps
    "film": Case("film_stability.lmp", {"s_sf": S80, "mu": 0.03, "relax": 50, "steps": 2000, "tmax": 400,
                                        "every": 200, "restart_every": 2000},
                 scene=("film", 0.0, 12.0, 12.0, 8.0, 0.3)),
}
WRAPPER = "include {deck}\nwrite_dump all custom final.pairs.dump id type x y z modify sort id\n"


def make_scene(spec: tuple, folder: Path) -> Path | None:
    """The data file of a case's scene (the campaigns' builders), or None for a deck that makes its atoms."""
    from . import scene

    if not spec:
        return None
    kind, radius, lx, ly, lz, extra = spec
    folder.mkdir(parents=True, exist_ok=True)
    if kind == "film":
        wet = scene.prewet(scene.flat_wall(lx, ly, thickness=1.0, lz=lz), extra, seed=7)
        return wet.write(folder / "film.data")[0]
    if kind == "rough":
        wall = scene.rough_wall(lx, ly, hurst=0.5, rms=0.25, lambda_max=12.0, thickness=1.0, lz=lz, seed=6)
    else:
        wall = scene.flat_wall(lx, ly, thickness=1.0, lz=lz)
    gap = extra if kind in ("drop", "rough") else 0.5
    if kind == "prewet":
        wall = scene.prewet(wall, extra, seed=7)
    placed = scene.place_droplet(wall, scene.droplet(radius=radius, placement="lattice"), gap=gap)
    return placed.write(folder / f"{kind}.data")[0]


def pairs_within(fluid: np.ndarray, wall: np.ndarray, box: np.ndarray, periodic_z: bool,
                 cutoff: float = H) -> int:
    """Fluid-fluid plus fluid-wall pairs closer than ``cutoff`` (periodic in x, y, and z if ``periodic_z``).

    ``box`` is the edge lengths (lx, ly, lz).  A k-d tree over positions wrapped into the box; z, when not
    periodic, is shifted to start at 0 and left open.
    """
    from scipy.spatial import cKDTree

    lengths = np.array([box[0], box[1], box[2] if periodic_z else np.inf], dtype=float)
    points = [np.asarray(p, dtype=float).reshape(-1, 3) for p in (fluid, wall)]
    z0 = min((p[:, 2].min() for p in points if len(p)), default=0.0)
    for p in points:
        p[:, :2] = np.mod(p[:, :2], lengths[:2])
        p[:, 2] = np.mod(p[:, 2], lengths[2]) if periodic_z else p[:, 2] - z0
        np.minimum(p, np.nextafter(lengths, 0), out=p)   # a coordinate that rounds to L itself
    tf = cKDTree(points[0], boxsize=lengths)
    n = int(tf.count_neighbors(tf, cutoff) - len(points[0])) // 2
    if len(points[1]):
        n += int(tf.count_neighbors(cKDTree(points[1], boxsize=lengths), cutoff))
    return n


def _frames(path: Path):
    """(types, positions, box lengths) of every frame of a LAMMPS text dump with id type x y z."""
    from .dumpio import open_dump

    u = open_dump(path)
    types = np.asarray(u.atoms.types).astype(int)
    for ts in u.trajectory:
        yield types, u.atoms.positions.astype(float).copy(), np.asarray(ts.dimensions[:3], dtype=float)


def count_pairs(folder: Path, case: Case) -> dict:
    """The pairs within h of a finished run: mean, min and max over its dumped frames and its final state."""
    final = list(_frames(folder / "final.pairs.dump"))[-1]
    types, pos, box = final
    wall = pos[types != 1]
    counts = [pairs_within(pos[types == 1], wall, box, case.periodic_z)]
    for pattern in case.dumps:
        for dump in sorted(folder.glob(pattern)):
            if dump.name == "final.pairs.dump":
                continue
            for t, p, _ in _frames(dump):
                counts.append(pairs_within(p[t == 1], wall, box, case.periodic_z))
    return {"pairs": float(np.mean(counts)), "pairs_min": min(counts), "pairs_max": max(counts),
            "frames": len(counts), "atoms": len(types), "fluid": int((types == 1).sum())}


def run_case(name: str, data: Path | None, folder: Path, count: bool) -> dict:
    """One run of a case's deck (through the wrapper): CPU seconds, steps and the timer table; with
    ``count``, the pairs of its frames too."""
    case = CASES[name]
    folder.mkdir(parents=True, exist_ok=True)
    deck = find_deck(case.deck)
    (folder / "in.wrapper").write_text(WRAPPER.format(deck=deck), encoding="utf-8")
    variables = {**case.variables, "params": include_path(case.params), "inputs": deck.parent}
    if data is not None:
        variables["data"] = data
    result = run_deck(folder / "in.wrapper", folder, variables, log_name="log.lammps", timeout=3600)
    loops = loop_summaries(result.log.read_text(errors="replace"))
    if not loops:
        raise ParameterError(f"the {name} run printed no 'Loop time' line (see {result.log})")

    def share(lp):
        return lp.cpu_pct / 100.0 if lp.cpu_pct == lp.cpu_pct else 1.0

    out = {"steps": sum(lp.steps for lp in loops), "runs": len(loops),
           "loop_s": sum(lp.seconds for lp in loops), "cpu_s": sum(lp.seconds * share(lp) for lp in loops)}
    # a run block with ``post no`` (the critical deck's blocks) prints no timer table: the sections are
    # those of the blocks that print one, over their steps
    tabled = [lp for lp in loops if lp.sections]
    out["tabled_steps"] = sum(lp.steps for lp in tabled)
    for s in SECTIONS:
        out[f"{s}_s"] = sum(lp.sections.get(s, 0.0) * share(lp) for lp in tabled)
    if count:
        out.update(count_pairs(folder, case))
    return out


def measure(names, rounds: int, folder: Path, echo=print) -> list[dict]:
    """Every case once per round, interleaved; the pair count from each case's first run."""
    if "benchmark" not in names:
        names = ["benchmark", *names]
    data = {n: make_scene(CASES[n].scene, folder / "scenes" / n) for n in names}
    cpu = machine()["cpu"]
    counted: dict = {}
    rows = []
    for r in range(rounds):
        for name in rounds_order(list(names), r):
            out = run_case(name, data[name], folder / f"{name}_{r}", count=name not in counted)
            if name not in counted:
                counted[name] = {k: out.pop(k) for k in ("pairs", "pairs_min", "pairs_max", "frames", "atoms",
                                                          "fluid")}
            row = {"case": name, "round": r, **counted[name], **out, "cpu": cpu}
            row["ns_per_pair"] = 1e9 * row["cpu_s"] / (row["steps"] * 2.0 * row["pairs"])
            rows.append(row)
            echo(f"round {r}: {name}: {row['cpu_s']:.2f} s CPU for {row['steps']} steps in {row['runs']} runs, "
                 f"{row['pairs']:.0f} pairs within h, {row['ns_per_pair']:.2f} ns per pair interaction")
    for r in range(rounds):
        base = next(x for x in rows if x["round"] == r and x["case"] == "benchmark")
        for x in rows:
            if x["round"] == r:
                x["ratio"] = x["ns_per_pair"] / base["ns_per_pair"]
    return rows


def report(rows: list[dict]) -> str:
    """Per case: pairs, ns per pair interaction, the ratio to the benchmark (median, range over rounds) and the
    timer table's sections in ns per pair interaction (medians)."""
    head = (f"{'case':<16} {'fluid':>6} {'pairs':>8} {'pairs/fl':>8} {'ns/pair':>8} {'ratio (range)':>20}  "
            + " ".join(f"{s:>6}" for s in SECTIONS) + "   (sections: ns per pair interaction)")
    lines = [head]
    for name in dict.fromkeys(x["case"] for x in rows):
        mine = [x for x in rows if x["case"] == name]
        ratios = [x["ratio"] for x in mine]
        per = 2.0 * mine[0]["pairs"]
        secs = [statistics.median(1e9 * x[f"{s}_s"] / (max(x["tabled_steps"], 1) * per) for x in mine)
                for s in SECTIONS]
        verdict = "" if name == "benchmark" else ("  ok" if statistics.median(ratios) <= TARGET else
                                                  "  <= 1.4" if statistics.median(ratios) <= ALLOWED else "  over")
        lines.append(f"{name:<16} {mine[0]['fluid']:>6} {mine[0]['pairs']:>8.0f} "
                     f"{mine[0]['pairs'] / max(mine[0]['fluid'], 1):>8.1f} "
                     f"{statistics.median(x['ns_per_pair'] for x in mine):>8.2f} "
                     f"{statistics.median(ratios):>6.2f} ({min(ratios):.2f}-{max(ratios):.2f})      "
                     + " ".join(f"{v:6.2f}" for v in secs) + verdict)
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m pfsph.bench_pair_cost", description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", nargs="+", choices=[c for c in CASES if c != "benchmark"],
                   default=[c for c in CASES if c != "benchmark"])
    p.add_argument("--rounds", type=int, default=3, help="interleaved rounds (default 3)")
    p.add_argument("--csv", type=Path, help="write every run as a row here")
    args = p.parse_args(argv)
    if args.rounds < 1:
        raise SystemExit(f"python -m pfsph.bench_pair_cost: --rounds {args.rounds}: give at least 1")

    def go():
        with tempfile.TemporaryDirectory(prefix="pfsph-bench-pairs-") as tmp:
            rows = measure(args.cases, args.rounds, Path(tmp))
        info = machine()
        print(f"\n{info['cpu']} ({', '.join(info['flags'])}), {info['cores']} cores; 1 rank; "
              f"{args.rounds} interleaved rounds; target <= {TARGET} (or {ALLOWED} with a physics reason)")
        print(report(rows))
        if args.csv:
            write_rows(args.csv, rows, FIELDS)

    return report_errors(go)


if __name__ == "__main__":
    sys.exit(main())
