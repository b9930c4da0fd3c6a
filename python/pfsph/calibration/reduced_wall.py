"""The reduced rough wall on a run: particle counts, and a sliding drop on the full and on the reduced wall.

    pfsph campaign reduced-wall smoke|laptop

``pfsph.scene.rough_wall`` keeps, by default, only the wall within one kernel support (plus a margin
from the grid) of where fluid can be (``depth=1``); ``depth=None`` fills every column down to
``thickness`` below the lowest point, as before.  The campaign ``reduced-wall`` writes, at the laptop size,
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

A case other than the full wall runs after the full wall of its case and economy (:func:`needs`) and reads
its track from the full wall's folder beside its own.  The smoke size (CI) runs one case on an 8 x 8 h wall,
briefly: the full and the reduced wall, two ranks and the economy.  The machine is shared: seconds per
step are those of one core with other jobs beside it.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from pfsph import scene
from pfsph.calibration import copy_deck, inputs_var
from pfsph.campaign import ResultsTable, Timer, cores, children_cpu_seconds
from pfsph.lammps_log import loop_summaries, read_thermo
from pfsph.params import PAPER, S_SF_FOR_PAPER_THETA

SIZES = ("smoke", "laptop")
DECKS = ("sliding_drop.lmp",)
PAPER_WALL = {"lx": 128.0, "ly": 64.0, "hurst": 0.75, "rms": 1.0, "seed": 3}
PAPER_DEPTHS = {"full": None, "depth1": 1.0, "depth2": 2.0}

SLIDE_WALL = {"lx": 16.0, "ly": 16.0, "hurst": 0.5, "rms": 0.4, "seed": 1}
SLIDE_DROP = {"radius": 2.0, "gap": 0.5}
SLIDE_VARS = {"alpha": 90, "mu": 0.1, "s_sf": S_SF_FOR_PAPER_THETA[80.0], "eq": 200, "land": 800, "settle": 500,
              "hold": 0, "tilt": 500, "steps": 2000, "every": 100, "check": "yes"}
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
#: the sizes: the sliding scene (wall, drop, deck variables, restart interval), its runs and the paper walls
GRIDS = {
    "laptop": {"wall": SLIDE_WALL, "drop": SLIDE_DROP, "vars": SLIDE_VARS, "restart_every": RESTART_EVERY,
               "slides": SLIDES, "paper": PAPER_DEPTHS},
    # CI: the chain, not the physics (an 8 x 8 h wall, R = 1.5 h, 800 steps)
    "smoke": {"wall": {**SLIDE_WALL, "lx": 8.0, "ly": 8.0}, "drop": {"radius": 1.5, "gap": 0.5},
              "vars": {**SLIDE_VARS, "eq": 100, "land": 300, "settle": 100, "tilt": 100, "steps": 200},
              "restart_every": 400,
              "slides": [("g0.002", "full", "no"), ("g0.002", "reduced", "no"), ("g0.002", "tworanks", "no"),
                         ("g0.002", "full", "yes")],
              "paper": {}},
}

READ_RESTART = """read_restart ${f}
write_dump all custom ${out} id type x y z vx vy vz modify format float %.17g sort id
"""
DONE_RE = re.compile(r"^SLIDING DONE at step (\d+) time (\S+): x_cm = (\S+) h", re.M)


def slide_name(case, wall, economy) -> str:
    return f"slide-{case}-{wall}-economy-{economy}"


def total_steps(size: str) -> int:
    v = GRIDS[size]["vars"]
    return sum(v[k] for k in ("eq", "land", "settle", "hold", "tilt", "steps"))


def cases(size: str) -> dict:
    """``{name: setup}``: the paper walls (a scene, its depth) and the sliding runs (case, wall, economy, the
    scene and the deck variables), in the order they run; each run after the full wall of its group."""
    spec = GRIDS[size]
    out = {f"paper-wall-{k}": {"kind": "scene", **PAPER_WALL, "depth": depth} for k, depth in spec["paper"].items()}
    for case, which, economy in spec["slides"]:
        depth, shift, ranks = WALLS[which]
        out[slide_name(case, which, economy)] = {
            "kind": "run", "case": case, "wall_kind": which, "economy": economy, "g": CASES[case], "depth": depth,
            "shift_x": shift, "ranks": ranks, **spec["wall"], **spec["drop"], **spec["vars"],
            "restart_every": spec["restart_every"]}
    return out


def needs(size: str, name: str) -> list[str]:
    """The cases ``name`` reads: a run other than the full wall compares with the full wall of its group."""
    c = cases(size)[name]
    if c["kind"] != "run" or c["wall_kind"] == "full":
        return []
    return [slide_name(c["case"], "full", c["economy"])]


def ranks(size: str, name: str) -> int:
    """MPI ranks of the case (the rule's threads)."""
    return int(cases(size)[name].get("ranks", 1))


def run_case(size: str, name: str, work: Path, table: ResultsTable) -> None:
    c = cases(size)[name]
    if c["kind"] == "scene":
        key = name.removeprefix("paper-wall-")
        table.append(paper_row(key, GRIDS[size]["paper"][key]))
        return
    row, this = slide(size, c["case"], c["wall_kind"], c["economy"], work)
    if c["wall_kind"] != "full":
        reference = track(size, c["case"], "full", c["economy"], work.parent / needs(size, name)[0])
        if reference is None:
            raise RuntimeError(f"{name}: the full wall's run {needs(size, name)[0]} has no track beside {work}")
        row.update(compare(reference, this))
    table.append(row)
    print(", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()), flush=True)


def paper_row(key: str, depth) -> dict:
    """The 128 x 64 h wall, full or reduced to ``depth``: counts and build time."""
    with Timer() as t:
        w = scene.rough_wall(**PAPER_WALL, depth=depth)
    return {"name": f"paper-wall-{key}", "kind": "scene", **_wall_columns(PAPER_WALL, depth),
            "fluid": 0, "wall": w.n_wall, "particles": w.n_wall,
            "full_wall": w.metadata["measured"]["full_wall"],
            "wall_fraction": w.n_wall / w.metadata["measured"]["full_wall"],
            "steps": 0, "wall_s": t.seconds, "cores": cores()}


def _wall_columns(wall, depth):
    return {"box": f"{wall['lx']:g} x {wall['ly']:g}", "hurst": wall["hurst"], "rms": wall["rms"],
            "wall_seed": wall["seed"], "depth": "full" if depth is None else depth}



def slide(size: str, case: str, which: str, economy: str, work: Path) -> tuple[dict, dict]:
    """One sliding-drop run in ``work``: its row (counts, cost, fluid in the wall) and its track."""
    from pfsph.run import run_deck

    spec = GRIDS[size]
    name = slide_name(case, which, economy)
    depth, shift, nranks = WALLS[which]
    every, total = spec["restart_every"], total_steps(size)
    wall = scene.rough_wall(**spec["wall"], depth=depth)
    placed = scene.place_droplet(wall, scene.droplet(radius=spec["drop"]["radius"]), gap=spec["drop"]["gap"])
    placed.positions[:, 0] += shift
    placed.write(work / "slide.data")
    deck = copy_deck("sliding_drop.lmp", work)
    variables = {**spec["vars"], "g": CASES[case], "data": "slide.data", "economy": economy,
                 "restart_every": every, "prefix": "slide", **inputs_var("sliding_drop.lmp")}
    cpu0 = children_cpu_seconds()
    with Timer() as t:
        run_deck(deck, work, variables=variables, timeout=3000, nprocs=nranks)
    core_s = children_cpu_seconds() - cpu0
    for step in range(every, total + 1, every):
        run_deck(_write(work / "read.lmp", READ_RESTART), work, params=None, log_name="log.read",
                 variables={"f": f"slide.{step}.restart", "out": f"state.{step}.txt"})
    log_text = (work / "log.lammps").read_text()
    loops = loop_summaries(log_text)
    loop_s = sum(loop.seconds for loop in loops)
    steps = sum(loop.steps for loop in loops)
    done = DONE_RE.search(log_text)
    thermo = _track(work / "log.lammps")
    row = {"name": name, "kind": "run", "case": case, "wall_kind": which,
           **_wall_columns(spec["wall"], depth), "economy": economy,
           "radius": spec["drop"]["radius"], "gap": spec["drop"]["gap"], "g": CASES[case],
           **{k: spec["vars"][k] for k in ("alpha", "mu", "s_sf")},
           "fluid": placed.n_fluid, "wall": placed.n_wall, "particles": placed.n_fluid + placed.n_wall,
           "full_wall": wall.metadata["measured"]["full_wall"], "wall_fraction": wall.n_wall /
           wall.metadata["measured"]["full_wall"], "steps": steps, "wall_s": t.seconds, "loop_s": loop_s,
           "s_per_step": loop_s / steps, "core_s": core_s, "cores": nranks * cores(),
           "time_end": float(done.group(2)), "x_cm_end": float(done.group(3)),
           "x_cm_moved": float(done.group(3)) - float(thermo["xc"][0]), "shift_x": shift,
           **fluid_in_wall(work / "slide.dump", spec["wall"], depth, shift)}
    return row, track(size, case, which, economy, work)


def track(size: str, case: str, which: str, economy: str, work: Path) -> dict | None:
    """The track of a finished run, from its folder ``work`` (None if it has not run): thermo, the fluid's
    positions every restart interval (less the shift), the simulated time at the end, the box."""
    spec = GRIDS[size]
    every, total = spec["restart_every"], total_steps(size)
    states = [work / f"state.{step}.txt" for step in range(every, total + 1, every)]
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
    for step, path in zip(range(every, total + 1, every), states):
        atoms = np.loadtxt(path, skiprows=9)
        fluid[step] = atoms[atoms[:, 1] == scene.FLUID][:, 2:5] - [shift, 0.0, 0.0]
    return {"thermo": thermo, "states": fluid, "time_end": float(done.group(2)),
            "lengths": np.array([spec["wall"]["lx"], spec["wall"]["ly"]])}


def fluid_in_wall(dump: Path, wall: dict, depth, shift: float = 0.0) -> dict:
    """What the dumped frames say of fluid inside the wall: the lowest height of a fluid particle above the
    local surface s(x, y) in any frame (h; negative: inside the wall), the particles more than one layer
    spacing below s in the last frame and, for a reduced wall, the closest any fluid particle came to a wall
    particle the reduced wall leaves out (h)."""
    from scipy.spatial import cKDTree

    full = scene.rough_wall(**wall, depth=None)
    lengths = full.lengths[:2]
    az = full.metadata["parameters"]["layer_spacing"]
    removed = None
    if depth is not None:
        kept = {tuple(p) for p in np.round(scene.rough_wall(**wall, depth=depth).positions, 9)}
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
