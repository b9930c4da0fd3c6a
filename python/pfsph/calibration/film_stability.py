"""The film-stability map (paper section 5, Fig. 12 as a measured map): films on prewetted flat walls.

    pfsph campaign film-map smoke|laptop
    python -m pfsph.calibration figures film-map SIZE

Every point is one run of ``inputs/film_stability.lmp``: a flat 1 h wall of ``box`` x ``box`` h
covered by a lattice film of mass-equivalent thickness T (``pfsph.scene.prewet``, its default
placement), no drop, the calibrated set (s_ff = 0.078, constant wall 39.2), mu = 0.03 (the paper's
Fig. 12), no gravity, at one s_sf; the deck's settling stage (400 steps with a drag) and then the
free film up to model time ``tmax`` (or ``steps``).  The free stage's dump is classified by
:class:`pfsph.analysis.film_stability.FilmStability` (its defaults: wet cells of 0.5 h, broken below
a covered fraction of 0.9 or with two patches, for two frames in a row): ``verdict``,
``breakup_time`` (model time of the log) and ``breakup_after`` (since the start of the free stage).

The grid: s_sf in {0.01, 0.035, 0.06} (the calibrated 110, 80 and 60 deg,
:data:`pfsph.params.S_SF_FOR_PAPER_THETA`) and {0.08, 0.10} beyond the last calibrated angle, where
the constant-density wall lets fluid into its top layer (docs/calibration.md section 4.4: the
``leak_*`` columns), times T in {0.3, 0.4, 0.5} h (the paper's 0.3-0.5 h; 0.3 h is also the value
``results/films/trailing_films_laptop.csv`` recommends; run in the order 0.3, 0.5, 0.4), and at the laptop size the
boundary points again with seed 8 (``GRIDS["laptop"]["repeat"]``).  ``paper`` is the
paper's statement for the angle: broken for theta0 >= 60 deg; the paper's stable 25-40 deg have no
calibrated s_sf.

Sizes: ``smoke`` (box 4 h, T = 0.5 h, s_sf 0.01 and 0.06, 800 free steps: about 2 core-s; used by
``tests/toolkit/test_film_stability.py``) and ``laptop`` (box 12 h, the whole grid, up to t = 400).  Rows go to
``results/films/film_stability_<SIZE>.csv`` with ``wall_s`` and ``core_s`` (CPU seconds of LAMMPS) per
run, and the frames of every run (covered fraction, patches, largest hole, highest fluid) to
``results/films/film_stability_<SIZE>_frames.csv`` (the extra table ``frames``); a run killed mid-way
resumes from its last restart file (``wall_s``, ``core_s``: every attempt, from the run folder's
``cost.json``), and a run whose LAMMPS part finished is only measured again.  ``python -m pfsph.calibration
figures film-map SIZE`` draws ``results/films/figures/film_stability_<SIZE>.png`` from the tables.
"""

from __future__ import annotations

import csv
import json
import re
import time
from pathlib import Path

from pfsph import params
from pfsph.calibration import copy_deck, inputs_var
from pfsph.campaign import ResultsTable, cores, children_cpu_seconds
from pfsph.errors import UsageError

DECK = "film_stability.lmp"
DECKS = (DECK,)
EXTRA = ("frames",)
MU, G, SEED = 0.03, 0.0, 7
WALL_THICKNESS = 1.0
#: the s_sf of the paper's 110, 80 and 60 degrees in the calibrated set
PAPER_ANGLES_S_SF = tuple(sorted(params.S_SF_FOR_PAPER_THETA.values()))
GRIDS = {
    "smoke": {"box": 4.0, "lz": 6.0, "s_sf": (0.01, 0.06), "thickness": (0.5,),
              "vars": {"relax": 400, "damp": 1.0, "steps": 800, "tmax": 0, "every": 50, "restart_every": 400}},
    "laptop": {"box": 12.0, "lz": 8.0, "s_sf": (*PAPER_ANGLES_S_SF, 0.08, 0.10), "thickness": (0.3, 0.5, 0.4),
               "vars": {"relax": 400, "damp": 1.0, "steps": 60000, "tmax": 400, "every": 200,
                        "restart_every": 2000},
               # the map's boundary again with another seed (film lattice and velocity noise): how the
               # verdicts and breakup times move with the start
               "repeat": {"seed": 8, "s_sf": PAPER_ANGLES_S_SF, "thickness": (0.4, 0.5)}},
}
SIZES = tuple(GRIDS)
#: the paper's angle of each calibrated s_sf (the inverse of pfsph.params.S_SF_FOR_PAPER_THETA)
THETA_OF = {s: theta for theta, s in params.S_SF_FOR_PAPER_THETA.items()}
#: the frame columns of the frames table
FRAME_COLUMNS = ("covered", "n_patches", "n_holes", "largest_hole", "largest_patch", "high_fraction", "mean_height",
                 "max_height", "n_below", "n_leak")


def paper_verdict(s_sf: float) -> str:
    """The paper's statement for the angle s_sf stands for: broken for theta0 >= 60 deg, else '-' (none)."""
    theta = THETA_OF.get(round(float(s_sf), 6))
    return "broken" if theta is not None and theta >= 60 else "-"


def points(size: str) -> list:
    """The runs of ``size``, in the order they are run."""
    if size not in GRIDS:
        raise UsageError(f"unknown size {size!r}: choose one of {', '.join(GRIDS)}")
    spec = GRIDS[size]
    out = [{"name": f"ssf{s:g}_T{t:g}", "s_sf": s, "thickness": t, "theta0": THETA_OF.get(s, ""),
            "paper": paper_verdict(s), "seed": SEED} for t in spec["thickness"] for s in spec["s_sf"]]
    rep = spec.get("repeat")
    if rep:
        out += [{"name": f"ssf{s:g}_T{t:g}_seed{rep['seed']}", "s_sf": s, "thickness": t,
                 "theta0": THETA_OF.get(s, ""), "paper": paper_verdict(s), "seed": rep["seed"]}
                for t in rep["thickness"] for s in rep["s_sf"]]
    return out


def make_scene(work: Path, box: float, lz: float, thickness: float, seed: int = SEED) -> Path:
    """The prewetted wall of a point, written as ``work/film.data`` (with its JSON)."""
    from pfsph import scene

    work.mkdir(parents=True, exist_ok=True)
    wet = scene.prewet(scene.flat_wall(box, box, thickness=WALL_THICKNESS, lz=lz), thickness, seed=seed)
    data, _ = wet.write(work / "film.data")
    return data



def _resume_order(path: Path) -> int:
    """0 for the first run's log or dump, the step it resumed from for a resumed run's (``*.from<step>.*``)."""
    m = re.search(r"\.from(\d+)\.", path.name)
    return int(m.group(1)) if m else 0


def write_frames(path: Path, name: str, rows: list) -> None:
    """Put the frame rows of run ``name`` into the frames table ``path`` (CSV), replacing any it had."""
    path = Path(path)
    old = []
    if path.is_file():
        with open(path, newline="", encoding="utf-8") as fh:
            old = [r for r in csv.DictReader(fh) if r.get("run") != name]
    keys = list(rows[0]) if rows else (list(old[0]) if old else ["run"])
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=keys)
        writer.writeheader()
        for r in old + rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items() if k in keys})
    tmp.replace(path)


def read_frames(path: Path) -> list:
    """The rows of a frames table (empty if it does not exist)."""
    path = Path(path)
    if not path.is_file():
        return []
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def cases(size: str) -> dict:
    """``{name: point}``: s_sf, film thickness, seed, the box and the deck variables of every run."""
    spec = GRIDS[size]
    return {p["name"]: {**p, "box": spec["box"], "lz": spec["lz"], "mu": MU, "g": G, **spec["vars"]}
            for p in points(size)}


def run_case(size: str, name: str, work: Path, table: ResultsTable) -> None:
    point = next(p for p in points(size) if p["name"] == name)
    run_one(size, point, table, work, frames=work / "frames.csv")


def run_one(size: str, p: dict, table: ResultsTable, work: Path, frames: Path | None = None) -> dict:
    """Run (or resume) in ``work``, classify and tabulate the point ``p`` of ``size``; returns its row.

    ``frames``: the frames table (CSV, :func:`write_frames`; default none).
    """
    from pfsph.analysis.film_stability import analyze_run
    from pfsph.dumpio import data_atom_count
    from pfsph.lammps_log import last_step_time
    from pfsph.decks import include_path
    from pfsph.run import LammpsRunError, run_resumable

    spec = GRIDS[size]
    work = Path(work)
    data = work / "film.data"
    logs = list(work.glob("log*.lammps")) if work.is_dir() else []
    finished = data.is_file() and any("FILM DONE at step" in q.read_text(errors="replace") for q in logs)
    if not data.is_file():  # a fresh start (a killed attempt's folder keeps its scene, deck and restart files)
        data = make_scene(work, spec["box"], spec["lz"], p["thickness"], seed=p.get("seed", SEED))
    deck = work / DECK  # a snapshot: LAMMPS re-reads the deck at every jump
    if not deck.is_file():
        copy_deck(DECK, work)
    variables = {**spec["vars"], **inputs_var(DECK), "params": str(include_path("calibrated")), "data": str(data), "s_sf": p["s_sf"], "mu": MU, "g": G,
                 "seed": p.get("seed", SEED) + 1, "prefix": "film"}
    exit_code, output, resumed = 0, "", None
    cost_file = work / "cost.json"  # the CPU time of every attempt (run_resumable counts their wall time)
    cost = json.loads(cost_file.read_text()) if cost_file.is_file() else {"wall_s": 0.0, "core_s": 0.0, "attempts": 0}
    if not finished:  # a run whose LAMMPS part finished (its row lost) is only measured again
        cpu0, t0 = children_cpu_seconds(), time.perf_counter()
        lines = []
        try:
            # resumes from the newest restart file a killed attempt left, in pfsph.run's one runner
            record = run_resumable(deck, work, variables, restart_glob="film.*.restart",
                                   total_steps=int(spec["vars"]["relax"]) + int(spec["vars"]["steps"]),
                                   keep=("setup.json", "rows.csv", "frames.csv", "cost.json", DECK, data.name),
                                   echo=lambda text, end="\n": lines.append(text))
            resumed = record["resumed_from_step"]
            cost.update(wall_s=record["wall_s"], attempts=record["attempts"])
        except LammpsRunError as exc:
            exit_code, output = 1, str(exc)
            cost.update(wall_s=cost["wall_s"] + time.perf_counter() - t0, attempts=cost["attempts"] + 1)
        cost["core_s"] += children_cpu_seconds() - cpu0
        cost_file.write_text(json.dumps(cost) + "\n")
    logs = sorted(work.glob("log*.lammps"), key=_resume_order)  # the first run's, then each resume's
    dumps = sorted((d for d in work.glob("film*.dump") if not d.name.endswith(".joined.dump")), key=_resume_order)
    text = "\n".join(q.read_text(errors="replace") for q in logs)
    step, time_end = last_step_time(text)
    done = re.findall(r"^FILM DONE at step (\d+) time ([-+0-9.eE]+)", text, flags=re.M)
    if done:  # fix halt ends a run between two thermo lines
        step, time_end = int(done[-1][0]), float(done[-1][1])
    row = {"name": p["name"], "size": size, "s_sf": p["s_sf"], "theta0": p["theta0"], "thickness": p["thickness"],
           "mu": MU, "g": G, "box": spec["box"], "wall_thickness": WALL_THICKNESS, "seed": p.get("seed", SEED),
           **{k: spec["vars"][k] for k in ("relax", "damp", "tmax")}, "steps_max": spec["vars"]["steps"],
           "particles": data_atom_count(data), "steps_run": step, "time_end": time_end,
           "leak_warnings": len(re.findall(r"^WARNING: Fix pfsph/check", text, flags=re.M)),
           "resumed_from_step": resumed if resumed is not None else "", "paper": p["paper"]}
    free = re.findall(r"^FREE from step (\d+) time ([-+0-9.eE]+)", text, flags=re.M)
    row["t_free"] = float(free[0][1]) if free else ""
    if exit_code == 0 and dumps:
        try:
            run = analyze_run(dumps, logs)
            s = run.results.summary
            t0 = float(run.times[0])
            row.update(status="ok", verdict=s["verdict"], breakup_time=s["breakup_time"],
                       breakup_after=s["breakup_after"],
                       **{k: s[k] for k in ("covered_first", "covered_min", "t_covered_min", "covered_last",
                                            "n_patches_last", "n_patches_max", "n_holes_last", "largest_hole_last",
                                            "largest_hole_max", "max_height_last", "mean_height_last",
                                            "high_fraction_last", "high_fraction_max",
                                            "below_max", "leak_max", "leak_last", "n_fluid", "frames",
                                            "t_first", "t_last")},
                       film_thickness=s["thickness"], **{f"th_{k}": v for k, v in s["thresholds"].items()})
            if frames is not None:
                r = run.results
                write_frames(frames, p["name"], [{"run": p["name"], "frame": i, "time": float(run.times[i]),
                                                  "t_free": float(run.times[i]) - t0,
                                                  **{k: r[k][i].item() for k in FRAME_COLUMNS}}
                                                 for i in range(run.n_frames)])
        except Exception as exc:  # a failed measurement is a result
            row["status"] = f"analysis failed: {type(exc).__name__}: {exc}"
    else:
        row["status"] = "run failed: " + (output.strip().splitlines()[-1][:300] if output.strip() else "no output")
    row.update({"fluid_particles": row.get("n_fluid", ""), "wall_s": cost["wall_s"], "core_s": cost["core_s"],
                "attempts": cost["attempts"], "cores": cores(), "deck": DECK})
    table.append(row)
    return row


def figures(table: Path, size: str, folder: Path, frames_table: Path) -> Path:
    """Draw ``<folder>/film_stability_<size>.png`` from the size's ``table`` and its ``frames_table``; returns
    its path."""
    import matplotlib

    matplotlib.use("Agg")
    from pfsph.figures import plot_film_stability

    if not Path(table).is_file():
        raise UsageError(f"no table {table}: run the size first")
    # the map of the first seed; the repeats with another seed are compared in docs/films_roughness.md
    rows = [r for r in ResultsTable(table).rows() if r.get("status") == "ok" and str(r.get("seed", SEED)) == str(SEED)]
    names = {r["name"] for r in rows}
    frames = [f for f in read_frames(frames_table) if f.get("run") in names]
    Path(folder).mkdir(parents=True, exist_ok=True)
    out = Path(folder) / f"film_stability_{size}.png"
    fig = plot_film_stability(rows, frames, title=f"films on a flat wall, mu = {MU:g}, box {GRIDS[size]['box']:g} h "
                                                   f"({size}, seed {SEED})")
    fig.savefig(out, dpi=130)
    return out
