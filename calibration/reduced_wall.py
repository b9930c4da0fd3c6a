"""The reduced rough wall on a run: particle counts, and a sliding drop on the full and on the reduced wall.

    .venv/bin/python calibration/reduced_wall.py [--only NAME ...] [--list]
    pfsph campaign run reduced-wall [--list]

``pfsph.scene.rough_wall`` keeps, by default, only the wall within one kernel support (plus a margin
from the grid) of where fluid can be (``depth=1``); ``depth=None`` fills every column down to
``thickness`` below the lowest point, as before.  This driver appends to
``results/roughness/reduced_wall.csv``:

* ``paper-wall-full``, ``paper-wall-depth1``, ``paper-wall-depth2``: the paper's 128 x 64 h rough wall
  (zeta = 0.75, rms 1 h, seed 3, as in docs/toolkit.md): particle counts of the full and the reduced
  walls; a scene only (``steps`` 0, ``wall_s`` is the time to build it);
* ``slide-<case>-<wall>-economy-<no|yes>``: ``inputs/sliding_drop.lmp`` with a lattice drop of
  R = 2 h, 0.5 h above a 16 x 16 h rough wall (zeta = 0.5, rms 0.4 h, seed 1), the calibrated set
  (``constant wall 39.2``), alpha = 90 deg, mu = 0.1, s_sf = 0.035, 4000 steps, with the wall economy
  of ``fix pfsph/wall/active`` off and on.  Cases: ``paperg``, the paper's g = 0.0001139 (the deck's
  default; the drop lands and stays pinned), ``g0.002`` (the landing gravity, 5 g = 0.01, presses
  fluid into the wall; the drop slides 1.7 h) and ``g0.0005`` (full wall only: does a landing gravity of
  0.0025 let fluid in too?).  Walls: ``full``, ``reduced`` (depth 1), and two controls of the full
  wall: ``tworanks``, the same run on 2 MPI ranks (another domain decomposition of the same physics),
  and ``shifted``, the scene moved by 0.1 h in x (the deck's ``velocity ... loop geom`` then draws
  other initial velocities: another realisation of the same run, its spread).

Each run's row has the particle counts, steps, ``wall_s`` (the run), ``loop_s`` (LAMMPS's loop times),
seconds per step, what the dump (every 100 steps from step 1500) says of the fluid in the wall (the
lowest height of a fluid particle above the local surface, negative inside the wall, the particles more
than one layer spacing below the surface in the last frame, and, reduced wall, its closest approach to a
wall particle the reduced wall leaves out), and, for the reduced wall and the controls, the agreement
with the full wall of the same case and economy: the largest difference of the centre of mass (x and z,
every 100 steps, from the thermo output; x less the shift), of the fluid positions every 500 steps
(``dpos_<step>``, full precision, from the restart files, minimum image in x and y; ``final_dpos_max``
at the last step) and of the simulated time.

Rows already in the table are not run again.  Run folders go to ``runs/roughness/<name>/`` of the
checkout (not committed).  The machine is shared: seconds per step are those of one core with other
jobs beside it.
"""

from __future__ import annotations

import argparse
import re
import resource
import shutil
import sys
from pathlib import Path

import numpy as np

from pfsph import scene
from pfsph.campaign import CampaignPaths, ResultsTable, Timer, cores
from pfsph.lammps_log import loop_summaries, read_thermo
from pfsph.params import PAPER, S_SF_FOR_PAPER_THETA

ROOT = CampaignPaths.beside(__file__).root
PATHS = CampaignPaths(root=ROOT, name="roughness")  # results/roughness/; runs under runs/roughness/
TABLE = "reduced_wall.csv"

PAPER_WALL = {"lx": 128.0, "ly": 64.0, "hurst": 0.75, "rms": 1.0, "seed": 3}
PAPER_DEPTHS = {"full": None, "depth1": 1.0, "depth2": 2.0}

SLIDE_WALL = {"lx": 16.0, "ly": 16.0, "hurst": 0.5, "rms": 0.4, "seed": 1}
SLIDE_DROP = {"radius": 2.0, "gap": 0.5}
SLIDE_VARS = {"alpha": 90, "mu": 0.1, "s_sf": S_SF_FOR_PAPER_THETA[80.0], "eq": 200, "land": 800, "settle": 500,
              "hold": 0, "tilt": 500, "steps": 2000, "every": 100, "check": "yes"}
STEPS = sum(SLIDE_VARS[k] for k in ("eq", "land", "settle", "hold", "tilt", "steps"))
CASES = {"paperg": PAPER.g_sliding, "g0.002": 0.002, "g0.0005": 0.0005}
#: wall -> kept depth, the shift of the whole scene in x (h) and the MPI ranks of the run
WALLS = {"full": (None, 0.0, 1), "reduced": (1.0, 0.0, 1), "tworanks": (None, 0.0, 2), "shifted": (None, 0.1, 1)}
#: restart files (full-precision states) every this many steps
RESTART_EVERY = 500
#: (case, wall, economy) of the runs, in the order they run; the full wall first in each group
SLIDES = [("paperg", "full", "no"), ("paperg", "reduced", "no"), ("paperg", "tworanks", "no"),
          ("paperg", "shifted", "no"), ("paperg", "full", "yes"), ("paperg", "reduced", "yes"),
          ("g0.002", "full", "no"), ("g0.002", "reduced", "no"), ("g0.002", "tworanks", "no"),
          ("g0.002", "shifted", "no"), ("g0.0005", "full", "no")]

READ_RESTART = """read_restart ${f}
write_dump all custom ${out} id type x y z vx vy vz modify format float %.17g sort id
"""
DONE_RE = re.compile(r"^SLIDING DONE at step (\d+) time (\S+): x_cm = (\S+) h", re.M)


def slide_name(case, wall, economy) -> str:
    return f"slide-{case}-{wall}-economy-{economy}"


def names() -> list[str]:
    return [f"paper-wall-{k}" for k in PAPER_DEPTHS] + [slide_name(*run) for run in SLIDES]


def paper_rows() -> list[dict]:
    """The 128 x 64 h wall, full and reduced: counts and build time."""
    rows = []
    for key, depth in PAPER_DEPTHS.items():
        with Timer() as t:
            w = scene.rough_wall(**PAPER_WALL, depth=depth)
        rows.append({"name": f"paper-wall-{key}", "kind": "scene", **_wall_columns(PAPER_WALL, depth),
                     "fluid": 0, "wall": w.n_wall, "particles": w.n_wall,
                     "full_wall": w.metadata["measured"]["full_wall"],
                     "wall_fraction": w.n_wall / w.metadata["measured"]["full_wall"],
                     "steps": 0, "wall_s": t.seconds, "cores": cores()})
    return rows


def _wall_columns(wall, depth):
    return {"box": f"{wall['lx']:g} x {wall['ly']:g}", "hurst": wall["hurst"], "rms": wall["rms"],
            "wall_seed": wall["seed"], "depth": "full" if depth is None else depth}


def _cpu_children() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def slide(case: str, which: str, economy: str) -> tuple[dict, dict]:
    """One sliding-drop run: its row (counts, cost, fluid in the wall) and its track."""
    from pfsph.run import run_deck

    name = slide_name(case, which, economy)
    depth, shift, ranks = WALLS[which]
    work = ROOT / "runs" / "roughness" / name
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    wall = scene.rough_wall(**SLIDE_WALL, depth=depth)
    placed = scene.place_droplet(wall, scene.droplet(radius=SLIDE_DROP["radius"]), gap=SLIDE_DROP["gap"])
    placed.positions[:, 0] += shift
    placed.write(work / "slide.data")
    deck = work / "sliding_drop.lmp"  # a snapshot: LAMMPS re-reads the deck at every jump
    shutil.copyfile(PATHS.inputs / "sliding_drop.lmp", deck)
    variables = {**SLIDE_VARS, "g": CASES[case], "data": "slide.data", "economy": economy,
                 "restart_every": RESTART_EVERY, "prefix": "slide"}
    cpu0 = _cpu_children()
    with Timer() as t:
        run_deck(deck, work, variables=variables, timeout=3000, nprocs=ranks)
    core_s = _cpu_children() - cpu0
    for step in range(RESTART_EVERY, STEPS + 1, RESTART_EVERY):
        run_deck(_write(work / "read.lmp", READ_RESTART), work, params=None, log_name="log.read",
                 variables={"f": f"slide.{step}.restart", "out": f"state.{step}.txt"})
    log_text = (work / "log.lammps").read_text()
    loops = loop_summaries(log_text)
    loop_s = sum(loop.seconds for loop in loops)
    steps = sum(loop.steps for loop in loops)
    done = DONE_RE.search(log_text)
    thermo = _track(work / "log.lammps")
    row = {"name": name, "kind": "run", "case": case, "wall_kind": which,
           **_wall_columns(SLIDE_WALL, depth), "economy": economy,
           "radius": SLIDE_DROP["radius"], "gap": SLIDE_DROP["gap"], "g": CASES[case],
           **{k: SLIDE_VARS[k] for k in ("alpha", "mu", "s_sf")},
           "fluid": placed.n_fluid, "wall": placed.n_wall, "particles": placed.n_fluid + placed.n_wall,
           "full_wall": wall.metadata["measured"]["full_wall"], "wall_fraction": wall.n_wall /
           wall.metadata["measured"]["full_wall"], "steps": steps, "wall_s": t.seconds, "loop_s": loop_s,
           "s_per_step": loop_s / steps, "core_s": core_s, "cores": ranks * cores(),
           "time_end": float(done.group(2)), "x_cm_end": float(done.group(3)),
           "x_cm_moved": float(done.group(3)) - float(thermo["xc"][0]), "shift_x": shift,
           **fluid_in_wall(work / "slide.dump", depth, shift)}
    return row, track(case, which, economy)


def track(case: str, which: str, economy: str) -> dict | None:
    """The track of a finished run, from its folder (None if it has not run): thermo, the fluid's positions
    every RESTART_EVERY steps (less the shift), the simulated time at the end, the box."""
    work = ROOT / "runs" / "roughness" / slide_name(case, which, economy)
    states = [work / f"state.{step}.txt" for step in range(RESTART_EVERY, STEPS + 1, RESTART_EVERY)]
    log = work / "log.lammps"
    if not (log.is_file() and all(p.is_file() for p in states)):
        return None
    done = DONE_RE.search(log.read_text())
    if done is None:
        return None
    shift = WALLS[which][1]
    thermo = _track(log)
    thermo["xc"] = thermo["xc"] - shift
    fluid = {}
    for step, path in zip(range(RESTART_EVERY, STEPS + 1, RESTART_EVERY), states):
        atoms = np.loadtxt(path, skiprows=9)
        fluid[step] = atoms[atoms[:, 1] == scene.FLUID][:, 2:5] - [shift, 0.0, 0.0]
    return {"thermo": thermo, "states": fluid, "time_end": float(done.group(2)),
            "lengths": np.array([SLIDE_WALL["lx"], SLIDE_WALL["ly"]])}


def fluid_in_wall(dump: Path, depth, shift: float = 0.0) -> dict:
    """What the dumped frames say of fluid inside the wall: the lowest height of a fluid particle above the
    local surface s(x, y) in any frame (h; negative: inside the wall), the particles more than one layer
    spacing below s in the last frame and, for a reduced wall, the closest any fluid particle came to a wall
    particle the reduced wall leaves out (h)."""
    from scipy.spatial import cKDTree

    full = scene.rough_wall(**SLIDE_WALL, depth=None)
    lengths = full.lengths[:2]
    az = full.metadata["parameters"]["layer_spacing"]
    removed = None
    if depth is not None:
        kept = {tuple(p) for p in np.round(scene.rough_wall(**SLIDE_WALL, depth=depth).positions, 9)}
        gone = np.array([p for p in full.positions if tuple(np.round(p, 9)) not in kept])
        removed = cKDTree(np.column_stack([np.mod(gone[:, :2], lengths), gone[:, 2]]), boxsize=[*lengths, 1e3])
    lowest, closest, below = np.inf, np.inf, 0
    for frame in dump.read_text().split("ITEM: TIMESTEP\n")[1:]:
        lines = frame.split("\n")
        atoms = np.array([ln.split() for ln in lines[8:8 + int(lines[2])]], dtype=float)
        fluid = atoms[atoms[:, 1] == scene.FLUID][:, 2:5] - [shift, 0.0, 0.0]
        fluid[:, :2] = np.mod(fluid[:, :2], lengths)
        under = fluid[:, 2] - full.surface(fluid[:, 0], fluid[:, 1])
        lowest = min(lowest, float(under.min()))
        below = int(np.count_nonzero(under < -az))
        if removed is not None:
            closest = min(closest, float(removed.query(fluid)[0].min()))
    row = {"fluid_lowest_over_surface": lowest, "fluid_below_one_layer_end": below}
    if removed is not None:
        row["fluid_closest_to_removed_wall"] = closest
    return row


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def _track(log: Path) -> dict:
    """Step, centre-of-mass x and height of every thermo line of the run, in order."""
    step, xc, zc = [], [], []
    for run in read_thermo(log):
        if "v_xc" in run:
            step.append(run["Step"])
            xc.append(run["v_xc"])
            zc.append(run["v_zc"])
    step, xc, zc = (np.concatenate(v) for v in (step, xc, zc))
    _, first = np.unique(step, return_index=True)  # a run's first line repeats the last of the previous
    return {"step": step[first], "xc": xc[first], "zc": zc[first]}


def compare(full: dict, other: dict) -> dict:
    """Largest differences of another run's track from the full wall's."""
    a, b = full["thermo"], other["thermo"]
    if not np.array_equal(a["step"], b["step"]):
        raise RuntimeError("the two runs logged different steps")
    row = {"track_points": len(a["step"]), "track_dx_max": float(np.abs(a["xc"] - b["xc"]).max()),
           "track_dz_max": float(np.abs(a["zc"] - b["zc"]).max())}
    lengths = np.array([*full["lengths"], np.inf])
    for step, pos in full["states"].items():
        d = other["states"][step] - pos
        d[:, :2] -= lengths[:2] * np.round(d[:, :2] / lengths[:2])
        row[f"dpos_{step}"] = float(np.abs(d).max())
    row["final_dpos_max"] = row[f"dpos_{max(full['states'])}"]
    row["time_end_rel_diff"] = abs(full["time_end"] - other["time_end"]) / full["time_end"]
    return row


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--only", nargs="+", metavar="NAME", help="run only these rows")
    p.add_argument("--list", action="store_true", help="list the rows, run nothing")
    args = p.parse_args(argv)
    wanted = set(args.only or names())
    unknown = wanted - set(names())
    if unknown:
        p.error(f"unknown rows {sorted(unknown)}: choose from {names()}")
    if args.list:
        print("\n".join(names()))
        return 0
    table = ResultsTable(PATHS.results / TABLE)
    for row in paper_rows() if any(n.startswith("paper") and n in wanted and not table.done(n)
                                   for n in names()) else []:
        if row["name"] in wanted and not table.done(row["name"]):
            table.append(row)
            print(f"{row['name']}: {row['wall']} wall particles")
    for case, which, economy in SLIDES:
        name = slide_name(case, which, economy)
        if not (name in wanted and not table.done(name)):
            continue
        row, this = slide(case, which, economy)
        if which != "full":
            reference = track(case, "full", economy)
            if reference is None:  # its row is there but its folder is gone: run it again for the comparison
                _, reference = slide(case, "full", economy)
            row.update(compare(reference, this))
        table.append(row)
        print(", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()),
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
