"""Sequences for the speed-against-accuracy report (docs/convergence.md): the campaign ``convergence``.

    pfsph campaign convergence smoke|landing|hold

Sessile drops landing at one s_sf.  Each run makes the scene with the toolkit's command line
(:func:`pfsph.calibration.contact_angle.make_scene`: a lattice drop of radius R on a 1 h constant-density
wall of (4R + 4) x (4R + 4) h), runs ``inputs/sessile_drop.lmp`` with a one-stage s_sf list (the drop lands
at that s_sf and is held to the stationarity test), measures the stage with ``analyze_stage`` (cap fit,
sections, leaks, drift), classifies the run from its log with :func:`pfsph.stability.classify_run`, and
gives one row, with its cost, to the size's table (``results/convergence/theta0_<SIZE>.csv``).  g follows R
(the deck's Bo = 1), so a sequence in R changes the resolution only.

Sizes (the grids of :data:`GRIDS`):

* ``smoke``: R = 1.5 and 2 h, short stages: proves the chain in about a minute, not the physics;
  ``pfsph plot convergence`` ignores ``*_smoke.csv``;
* ``landing``: R = 2 ... 5 h at s_sf = 0.01, 0.035, 0.06 (the calibrated 110, 80, 60 deg), held to the
  calibration's 0.002 h test: the resolution sequences of theta0 with four or more runs;
* ``hold``: R = 2 h, chunks of 250 ... 2000 steps: the hold-length sequence.
"""

from __future__ import annotations

from pathlib import Path

from pfsph.calibration import copy_deck, inputs_var
from pfsph.calibration.contact_angle import analyze_stage, make_scene
from pfsph.campaign import ResultsTable, Timer, cores
from pfsph.dumpio import data_atom_count
from pfsph.errors import UsageError
from pfsph.params import CALIBRATED, S_SF_FOR_PAPER_THETA
from pfsph.run import LammpsRunError
from pfsph.stability import classify_run
from pfsph.workflow import wall_particles

DECKS = ("sessile_drop.lmp",)
#: the calibrated model (s_ff for sigma = 0.25, g for Bo = 1), constant 1 h wall, as docs/calibration.md §4.5
MODEL = {"wall": "constant", "s": CALIBRATED.s_ff, "sigma": CALIBRATED.sigma, "mu": 1.0}
#: the s_sf of the paper's 110, 80 and 60 degrees in the calibrated set
PAPER_ANGLES_S_SF = tuple(sorted(S_SF_FOR_PAPER_THETA.values()))
HELD = {"eq": 300, "ramp": 1500, "settle": 1500, "tol": 0.002, "every": 100}
GRIDS = {
    "smoke": {"radii": (1.5, 2.0), "s_sf": (0.06,), "holds": ((500, 1),),
              "vars": {"eq": 100, "ramp": 1000, "settle": 1000, "tol": 0.002, "every": 100}},
    "landing": {"radii": (2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0), "s_sf": PAPER_ANGLES_S_SF, "holds": ((1000, 12),),
                "vars": HELD},
    "hold": {"radii": (2.0,), "s_sf": PAPER_ANGLES_S_SF, "holds": ((250, 12), (500, 12), (1000, 12), (2000, 12)),
             "vars": HELD},
}
WALL_THICKNESS = 1.0
SIZES = tuple(GRIDS)


def box(radius: float) -> float:
    """Wall edge of the calibration's scenes: 12, 14, 16, 18, 20 h for R = 2, 2.5, 3, 3.5, 4 h."""
    return 4.0 * radius + 4.0


def runs(size: str) -> list:
    """(name, R, s_sf, hold, maxchunks) of the grid of ``size``."""
    if size not in GRIDS:
        raise UsageError(f"unknown size {size!r}: choose one of {', '.join(GRIDS)}")
    grid = GRIDS[size]
    return [(f"R{r:g}-ssf{s:g}-hold{h}x{c}", r, s, h, c)
            for s in grid["s_sf"] for r in grid["radii"] for h, c in grid["holds"]]


def most_steps(size: str, hold: int, chunks: int) -> int:
    v = GRIDS[size]["vars"]
    return int(v["eq"] + v["ramp"] + v["settle"] + hold * chunks)


def cases(size: str) -> dict:
    """``{name: setup}``: R, s_sf, the hold and every deck variable of the run."""
    return {name: {"R": r, "s_sf": s, "box": box(r), "wall_thickness": WALL_THICKNESS,
                   **MODEL, **GRIDS[size]["vars"], "hold": h, "maxchunks": c}
            for name, r, s, h, c in runs(size)}


def run_case(size: str, name: str, work: Path, table: ResultsTable) -> None:
    c = cases(size)[name]
    run_one(size, name, c["R"], c["s_sf"], c["hold"], c["maxchunks"], table, work)


def run_one(size: str, name: str, radius: float, s_sf: float, hold: int, chunks: int, table: ResultsTable,
            work: Path) -> dict:
    from pfsph.run import run_deck

    data = make_scene(work, radius, box(radius), WALL_THICKNESS)
    variables = {**MODEL, **GRIDS[size]["vars"], "data": data.name, "slist": f"{s_sf:g}", "hold": hold,
                 "maxchunks": chunks}
    deck = copy_deck("sessile_drop.lmp", work)
    exit_code, output = 0, ""
    with Timer() as t:
        try:
            output = run_deck(deck, work, variables={**variables, **inputs_var("sessile_drop.lmp")}).output
        except LammpsRunError as exc:
            exit_code, output = 1, str(exc)
    particles = data_atom_count(data)
    steps = None
    for line in output.splitlines():
        if line.startswith("STAGE END"):  # "STAGE END s_sf = 0.06: step 9300, z_cm = ..."
            steps = int(line.split("step ")[1].split(",")[0])
    log = work / "log.lammps"
    verdict = classify_run([log] if log.is_file() else [], exit_code=exit_code, texts=[] if log.is_file() else [output])
    row = {"name": name, "size": size, "R": radius, "s_sf": s_sf, "hold": hold, "maxchunks": chunks,
           "tol": variables["tol"], "box": box(radius), "wall_thickness": WALL_THICKNESS, "wall": MODEL["wall"],
           "s_ff": MODEL["s"], "sigma_for_g": MODEL["sigma"], "mu": MODEL["mu"], "particles": particles,
           "fluid_particles": particles - wall_particles((box(radius), box(radius)), WALL_THICKNESS),
           "steps": steps, "wall_s": t.seconds, "cores": cores(),
           **verdict.row()}
    dump = work / f"sessile.s{s_sf:g}.dump"
    if exit_code or not dump.is_file():
        row["status"] = f"failed: {verdict.reason}"
    else:
        try:
            row.update(analyze_stage(dump))
            row["status"] = "ok"
        except Exception as exc:  # a failed measurement is a result (e.g. the drop spread into a film)
            row["status"] = f"analysis failed: {type(exc).__name__}: {exc}"
    table.append(row)
    return row
