"""What a deck's wall costs: the sessile and critical decks on a small and a large wall, with and without
the wall economy (``inputs/wall_economy.lmp``, the decks' default).

The held-out case of the decks-as-cheap-as-the-benchmark work: a lattice drop of R = 2 h above a flat 1 h wall
of 12 x 12 h and of 48 x 48 h (8.4 k and 133 k wall particles), the calibrated set; 0.5 h above it for the
sessile deck (it lands during the ramp), on it for the critical deck (as the inclined smoke campaign).

* ``sessile``: ``inputs/sessile_drop.lmp`` at s_sf = 0.035 (80 deg), 1,200 steps: eq 200, ramp 400, settle
  200, one hold of 400;
* ``critical``: ``inputs/critical_drop.lmp`` at s_sf = 0.035 and 3 times the paper's g: eq 200, ramp 400,
  settle 200, hold 200, two reference blocks, then blocks of 100 steps tilted 15 deg a block up to 90 deg
  (its many short ``run`` blocks), to its own end (both onsets, or 90 deg);
* ``sliding``: ``inputs/sliding_drop.lmp`` at s_sf = 0.035, alpha = 90 deg, mu = 0.1 and 3 times the paper's g
  (the laptop grid's): eq 200, land 400, settle 200, tilt 200, 800 steps sliding (dumped every 200).

``--fit`` also prints the cost model of the campaigns (config/config.yaml ``throughput``) these runs give:
per deck, the fluid particle-steps per CPU second on the small wall with the economy (median over the
rounds), and what a wall particle adds, (t_large - t_small) / (N_wall,large - N_wall,small) per step.

Each variant (wall size x economy ``yes`` (with the wall store) or ``no``) runs the whole deck, setup of
every ``run`` block included: the cost is the sum of its loop times times its CPU share (% CPU use:
what other processes took from the core is left out), and the wall time of the LAMMPS process.  The
runs are interleaved and repeated: each round runs every variant once, in an order that rotates from
round to round.  The ratio large wall / small wall is taken within each round, and its median and range
printed with the target (1.15).  Every run is a CSV row (``--csv``).

    python -m pfsph.bench_decks [--decks sessile critical] [--repeats 3] [--csv FILE]

Nothing is asserted: this is a measurement.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from . import scene
from .decks import find_deck, include_path
from .errors import report_errors
from .lammps_log import loop_summaries
from .params import S_SF_FOR_PAPER_THETA
from .timing import machine, rounds_order, write_rows

RADIUS = 2.0
WALLS = (12.0, 48.0)
TARGET = 1.15  # large wall / small wall, with the economy
S_SF = S_SF_FOR_PAPER_THETA[80.0]
DECKS = {
    "sessile": ("sessile_drop.lmp", {"slist": S_SF, "eq": 200, "ramp": 400, "settle": 200, "hold": 400,
                                     "maxchunks": 1, "every": 200}),
    "critical": ("critical_drop.lmp", {"s_sf": S_SF, "g": 0.000492, "eq": 200, "ramp": 400, "settle": 200,
                                       "hold": 200, "maxchunks": 1, "refblocks": 2, "block": 100, "dalpha": 15,
                                       "alpha_max": 90, "every": 200, "restart_every": 0}),
    "sliding": ("sliding_drop.lmp", {"s_sf": S_SF, "alpha": 90, "mu": 0.1, "g": 0.0003417, "eq": 200, "land": 400,
                                     "settle": 200, "hold": 0, "tilt": 200, "steps": 800, "every": 200,
                                     "restart_every": 100000}),
}
FIELDS = ["deck", "wall", "economy", "round", "fluid", "wall_particles", "steps", "loop_s", "cpu_s", "process_s",
          "runs", "cpu"]


GAP = {"sessile": 0.5, "critical": 0.0, "sliding": 0.5}


def scenes(folder: Path) -> dict:
    """``{(deck, wall edge): (data file, fluid, wall particles)}``: the drop above each wall."""
    out = {}
    for deck, gap in GAP.items():
        for edge in WALLS:
            wall = scene.flat_wall(edge, edge, thickness=1.0, lz=2 * RADIUS + 6.0)
            placed = scene.place_droplet(wall, scene.droplet(radius=RADIUS, placement="lattice"), gap=gap)
            path, _ = placed.write(folder / f"{deck}_R{RADIUS:g}_wall{edge:g}.data")
            out[deck, edge] = (path, placed.n_fluid, placed.n_wall)
    return out


def run_variant(deck: str, data: Path, economy: str, folder: Path) -> dict:
    """One run of the deck; its loop and CPU seconds, summed over its ``run`` blocks."""
    from .run import lmp_command

    name, variables = DECKS[deck]
    path = find_deck(name)
    folder.mkdir(parents=True, exist_ok=True)
    values = {**variables, "data": data, "economy": economy, "wallstore": economy,
              "params": include_path("calibrated"), "inputs": path.parent}
    cmd = lmp_command(1) + ["-in", str(path), "-log", "log.lammps", "-nocite"]
    for key, value in values.items():
        cmd += ["-var", key, str(value)]
    t0 = time.perf_counter()
    done = subprocess.run(cmd, cwd=folder, capture_output=True, text=True, check=False)
    seconds = time.perf_counter() - t0
    text = (folder / "log.lammps").read_text(errors="replace") if (folder / "log.lammps").is_file() else ""
    if done.returncode != 0:
        raise RuntimeError(f"{deck} ({economy}) failed in {folder}: {(done.stdout + done.stderr)[-800:]}")
    loops = loop_summaries(text)
    return {"steps": sum(lp.steps for lp in loops), "loop_s": sum(lp.seconds for lp in loops),
            "cpu_s": sum(lp.seconds * (lp.cpu_pct if lp.cpu_pct == lp.cpu_pct else 100.0) / 100.0 for lp in loops),
            "process_s": seconds, "runs": len(loops)}


def measure(decks, repeats: int, folder: Path) -> list[dict]:
    data = scenes(folder)
    keys = [(d, edge, economy) for d in decks for edge in WALLS for economy in ("yes", "no")]
    cpu = machine()["cpu"]
    rows = []
    for r in range(repeats):
        for deck, edge, economy in rounds_order(keys, r):
            path, fluid, wall = data[deck, edge]
            out = run_variant(deck, path, economy, folder / f"{deck}_{edge:g}_{economy}_{r}")
            rows.append({"deck": deck, "wall": f"{edge:g} x {edge:g}", "economy": economy, "round": r,
                         "fluid": fluid, "wall_particles": wall, **out, "cpu": cpu})
            print(f"round {r}: {deck} on {edge:g} x {edge:g} h, economy {economy}: {out['cpu_s']:.2f} s CPU, "
                  f"{out['loop_s']:.2f} s loop, {out['steps']} steps in {out['runs']} runs", flush=True)
    return rows


def summary(rows: list[dict]) -> str:
    """Per deck and economy, the large-wall / small-wall ratio of the cost per step within each round: median
    (range)."""
    small, large = (f"{e:g} x {e:g}" for e in WALLS)
    lines = [f"{'deck':<9} {'economy':<8} {'basis':<8} {'small ms/step':>13} {'large ms/step':>13}  large / small "
             f"(median, range over rounds; target <= {TARGET} with the economy)"]
    for deck in dict.fromkeys(r["deck"] for r in rows):
        for economy in ("yes", "no"):
            for basis in ("cpu_s", "loop_s"):
                by = {}
                for r in rows:
                    if r["deck"] == deck and r["economy"] == economy:
                        by.setdefault(r["round"], {})[r["wall"]] = float(r[basis]) / float(r["steps"])
                ratios = [v[large] / v[small] for v in by.values() if small in v and large in v]
                if not ratios:
                    continue
                med_s = statistics.median(v[small] for v in by.values())
                med_l = statistics.median(v[large] for v in by.values())
                lines.append(f"{deck:<9} {economy:<8} {basis:<8} {1e3 * med_s:13.3f} {1e3 * med_l:13.3f}  "
                             f"{statistics.median(ratios):.3f} ({min(ratios):.3f}-{max(ratios):.3f})")
    return "\n".join(lines)


def fit(rows: list[dict]) -> str:
    """The cost model these runs give, per deck: fluid particle-steps per CPU second on the small wall with
    the economy, and wall particle-steps per CPU second from the large wall's extra cost (median over rounds)."""
    small, large = (f"{e:g} x {e:g}" for e in WALLS)
    lines = [f"{'deck':<9} {'fluid particle-steps/s':>23} {'wall particle-steps/s':>22}  (economy yes, CPU time, "
             "median (range) over rounds)"]
    for deck in dict.fromkeys(r["deck"] for r in rows):
        by = {}
        for r in rows:
            if r["deck"] == deck and r["economy"] == "yes":
                by.setdefault(r["round"], {})[r["wall"]] = r
        fluid, wall = [], []
        for runs in by.values():
            if small not in runs or large not in runs:
                continue
            a, b = runs[small], runs[large]
            per_step = (float(a["cpu_s"]) / a["steps"], float(b["cpu_s"]) / b["steps"])
            fluid.append(a["fluid"] / per_step[0])
            extra = per_step[1] - per_step[0]
            wall.append((b["wall_particles"] - a["wall_particles"]) / extra if extra > 0 else float("inf"))
        if fluid:
            finite = [w for w in wall if w != float("inf")]
            w_text = (f"{statistics.median(wall):.3g}" if len(finite) == len(wall) else
                      f">= {min(finite):.3g}" if finite else "unmeasurable")
            lines.append(f"{deck:<9} {statistics.median(fluid):>12.4g} ({min(fluid):.3g}-{max(fluid):.3g}) "
                         f"{w_text:>22}")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m pfsph.bench_decks", description=__doc__.split("\n\n")[0])
    p.add_argument("--decks", nargs="+", choices=list(DECKS), default=["sessile"])
    p.add_argument("--repeats", type=int, default=3, help="interleaved rounds (default 3)")
    p.add_argument("--csv", type=Path, help="write every run as a row here")
    p.add_argument("--fit", action="store_true", help="also print the cost model the runs give")
    args = p.parse_args(argv)

    def go():
        with tempfile.TemporaryDirectory(prefix="pfsph-bench-decks-") as tmp:
            rows = measure(args.decks, args.repeats, Path(tmp))
        print(f"\n{machine()['cpu']}, 1 rank; R = {RADIUS:g} h, the calibrated set, s_sf = {S_SF:g}")
        print(summary(rows))
        if args.fit:
            print("\ncost model (config/config.yaml throughput) from these runs:")
            print(fit(rows))
        if args.csv:
            write_rows(args.csv, rows, FIELDS)

    return report_errors(go)


if __name__ == "__main__":
    sys.exit(main())
