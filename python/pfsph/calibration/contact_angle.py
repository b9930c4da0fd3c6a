"""Static contact angles of sessile drops (paper section 3.2, Figs. 3-5): theta0(s_sf), the campaign ``contact-angle``.

    pfsph campaign contact-angle smoke|laptop

For each case: make the scene with the toolkit's command line (``pfsph scene droplet ... --placement
lattice``), run ``inputs/sessile_drop.lmp`` (serial, one core) through its s_sf list, and measure every
stage's dump with :class:`pfsph.analysis.contact_angle.ContactAngle` (cap fit and the paper's four
cross-sections) over the second half of the stage.  The drift of the cap angle between the first and the
last quarter of the stage tells whether it was stationary.  Fluid particles below the top wall layer are
counted in every frame (leaks).  One row per (case, s_sf), named ``<case>@<s_sf>``, goes to the size's
table (laptop: ``results/calibration/contact_angle.csv``).  ``calibration.low_angles`` runs its cases
through :func:`run_stages` too.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np

from pfsph.calibration import copy_deck, inputs_var
from pfsph.campaign import ResultsTable, Timer, cores
from pfsph.dumpio import data_atom_count
from pfsph.params import CALIBRATED, NUMBER_DENSITY, PAPER_LITERAL

SIZES = ("smoke", "laptop")
DECKS = ("sessile_drop.lmp",)
DOWN = "0.05 0.04 0.03 0.02 0.01 0.005 0.001"
UP = "0.001 0.005 0.01 0.02 0.03 0.04 0.05"

#: held until stationary: chunks of 1000 steps until the centre-of-mass height moves < 0.002 h, at most 12
STATIONARY = {"hold": 1000, "maxchunks": 12, "tol": 0.002}
#: the deck variables of the calibrated set: its s_ff, and its slab sigma for g (Bo = 1)
CALIBRATED_VARS = {"s": CALIBRATED.s_ff, "sigma": CALIBRATED.sigma}

# name: scene (radius, box, wall thickness), deck variables
CASES = {
    "R2-const-t1-down": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": DOWN}),
    "R2-const-t1-up": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": UP}),
    "R2-summed-t1-down": ((2.0, 12.0, 1.0), {"wall": "summed", "slist": "0.05 0.03 0.01"}),
    "R2-const-t2-down": ((2.0, 12.0, 2.0), {"wall": "constant", "slist": "0.05 0.03 0.01"}),
    "R2-summed-t2-down": ((2.0, 12.0, 2.0), {"wall": "summed", "slist": "0.05 0.03 0.01"}),
    "R2.5-const-t1-down": ((2.5, 14.0, 1.0), {"wall": "constant", "slist": DOWN}),
    # held until stationary: chunks of 500 steps until the centre-of-mass height moves < 0.005 h (at most 8)
    "R2-const-t1-down-st": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": DOWN, "hold": 500, "maxchunks": 8}),
    "R2-const-t1-up-st": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": UP, "hold": 500, "maxchunks": 8}),
    "R2.5-const-t1-down-st": ((2.5, 14.0, 1.0), {"wall": "constant", "slist": DOWN, "hold": 500, "maxchunks": 8}),
    "R2.5-const-t1-up-st": ((2.5, 14.0, 1.0), {"wall": "constant", "slist": UP, "hold": 500, "maxchunks": 8}),
    "R2-summed-t1-up-st": ((2.0, 12.0, 1.0), {"wall": "summed", "slist": "0.01 0.03 0.05", "hold": 500,
                                              "maxchunks": 8}),
    "R2-const-t1-up-st-mu0.1": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": "0.01 0.03 0.05", "hold": 500,
                                                   "maxchunks": 8, "mu": 0.1}),
    # s_ff = 0.095: the slab surface tension 0.25 (docs/calibration.md), g for sigma = 0.25 (Bo = 1)
    "R2-const-t1-up-st-sff0.095": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": "0.005 0.01 0.02 0.03 0.05 0.07 0.095",
                                                      "hold": 500, "maxchunks": 8, "s": 0.095, "sigma": CALIBRATED.sigma}),
    "R2-const-t1-down-st-sff0.095": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": "0.095 0.07 0.05 0.03 0.02 0.01 0.005",
                                                        "hold": 500, "maxchunks": 8, "s": 0.095, "sigma": CALIBRATED.sigma}),
    # s_ff = 0.078: interpolated slab sigma = 0.25 (docs/calibration.md section 3.4), g for sigma = 0.25
    "R2-const-t1-up-st-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": "0.005 0.01 0.02 0.03 0.04 0.05 0.06 0.08",
                                                      "hold": 500, "maxchunks": 8, **CALIBRATED_VARS}),
    "R2-const-t1-down-st-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": "0.08 0.06 0.05 0.04 0.03 0.02 0.01 0.005",
                                                        "hold": 500, "maxchunks": 8, **CALIBRATED_VARS}),
    # a wall lattice of twice the fluid density (spacing 0.233 h instead of 0.294 h), constant rho 39.2
    "R2-const-t1-dense-down-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": "0.08 0.05 0.03", **CALIBRATED_VARS,
                                                           "wall_density": 2 * NUMBER_DENSITY}),
    # a wall held above the fluid density has P_wall > 0: does its pressure keep the fluid out?
    "R2-const45-t1-down-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "rhowall": 45.0, "slist": "0.08 0.05 0.03",
                                                       **CALIBRATED_VARS}),
    "R2-const42-t1-down-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "rhowall": 42.0, "slist": "0.08 0.05 0.03",
                                                       **CALIBRATED_VARS}),
    # between the two: a slightly over-dense wall with a stronger s_sf
    "R2-const40-t1-down-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "rhowall": 40.0,
                                                       "slist": "0.12 0.10 0.08 0.06 0.04", **CALIBRATED_VARS}),
    "R2-const41-t1-down-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "rhowall": 41.0,
                                                       "slist": "0.12 0.10 0.08 0.06 0.04", **CALIBRATED_VARS}),
    "R2-const41-t1-up-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "rhowall": 41.0,
                                                     "slist": "0.04 0.06 0.08 0.10 0.12", **CALIBRATED_VARS}),
    "R2.5-const41-t1-up-sff0.078": ((2.5, 14.0, 1.0), {"wall": "constant", "rhowall": 41.0,
                                                       "slist": "0.04 0.06 0.08 0.10 0.12", **CALIBRATED_VARS}),
    "R2-const41-t1-up-high-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "rhowall": 41.0,
                                                          "slist": "0.12 0.15 0.18 0.22", **CALIBRATED_VARS}),
    "R2-const41-t1-up-st-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "rhowall": 41.0, "slist": "0.04 0.08 0.12",
                                                        "hold": 500, "maxchunks": 8, **CALIBRATED_VARS}),
    # held longer and to a tighter test (STATIONARY), both directions, the plain wall (tight up to
    # s_sf = 0.06) and the over-dense wall 41
    "R2-const-t1-up-st2-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": "0.005 0.01 0.02 0.03 0.04 0.05 0.06",
        **STATIONARY, **CALIBRATED_VARS}),
    "R2-const-t1-down-st2-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": "0.06 0.05 0.04 0.03 0.02 0.01 0.005",
        **STATIONARY, **CALIBRATED_VARS}),
    "R2-const41-t1-up-st2-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "rhowall": 41.0, "slist": "0.02 0.04 0.06 0.08 0.10 0.12",
        **STATIONARY, **CALIBRATED_VARS}),
    "R2-const41-t1-down-st2-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "rhowall": 41.0, "slist": "0.12 0.10 0.08 0.06 0.04 0.02",
        **STATIONARY, **CALIBRATED_VARS}),
    # the second resolution of the calibrated set (R = 2.5 h)
    "R2.5-const-t1-up-st2-sff0.078": ((2.5, 14.0, 1.0), {"wall": "constant", "slist": "0.005 0.01 0.02 0.03 0.04 0.05 0.06",
        **STATIONARY, **CALIBRATED_VARS}),
    "R2.5-const-t1-down-st2-sff0.078": ((2.5, 14.0, 1.0), {"wall": "constant", "slist": "0.06 0.05 0.04 0.03 0.02 0.01 0.005",
        **STATIONARY, **CALIBRATED_VARS}),
    # a third resolution at the s_sf mapped onto the paper's 110, 80 (about) and 60 deg
    "R3-const-t1-up-st2-sff0.078": ((3.0, 16.0, 1.0), {"wall": "constant", "slist": "0.01 0.03 0.06",
        **STATIONARY, **CALIBRATED_VARS}),
    "R3-const-t1-down-st2-sff0.078": ((3.0, 16.0, 1.0), {"wall": "constant", "slist": "0.06 0.03 0.01",
        **STATIONARY, **CALIBRATED_VARS}),
    # larger drops landed at s_sf = 0.06 (window 2-3 deg at R = 2-3 h): does the rise with resolution go on?
    "R3.5-const-t1-land-st2-sff0.078": ((3.5, 18.0, 1.0), {"wall": "constant", "slist": "0.06",
        **STATIONARY, **CALIBRATED_VARS}),
    "R4-const-t1-land-st2-sff0.078": ((4.0, 20.0, 1.0), {"wall": "constant", "slist": "0.06",
        **STATIONARY, **CALIBRATED_VARS}),
    # where does the plain wall stop being tight, and what angle lies there? s_sf = 0.05 ... 0.08, both ways
    "R2-const-t1-up-st2-high-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": "0.05 0.06 0.07 0.08",
        **STATIONARY, **CALIBRATED_VARS}),
    "R2-const-t1-down-st2-high-sff0.078": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": "0.08 0.07 0.06 0.05",
        **STATIONARY, **CALIBRATED_VARS}),
    # the contact-angle windows with and without the remedy for the solid-like rest state (docs/model.md
    # section 11: fix langevin at T = 0.003, damping time 10), the same three-stage histories
    # (seed 4928, the deck's default, and a second seed 17: the spread of the windows between starts)
    **{f"R2-const-t1-{d}-st2-win{'-noise0.003' if n else ''}{'' if seed == 4928 else f'-seed{seed}'}-sff0.078": (
        (2.0, 12.0, 1.0), {"wall": "constant", "slist": sl, **STATIONARY, **CALIBRATED_VARS, **({"noise": n} if n else {}),
                           **({} if seed == 4928 else {"seed": seed})})
       for d, sl in (("up", "0.01 0.03 0.06"), ("down", "0.06 0.03 0.01")) for n in (0, 0.003) for seed in (4928, 17)},
    # the paper's s_ff = 0.05 at Bo = 1 with its slab sigma (0.131)
    "R2-const-t1-up-st2-bo1": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": UP, "sigma": PAPER_LITERAL.sigma, **STATIONARY}),
    "R2-const-t1-down-st2-bo1": ((2.0, 12.0, 1.0), {"wall": "constant", "slist": DOWN, "sigma": PAPER_LITERAL.sigma, **STATIONARY}),
    # is a 2 h wall tight where the 1 h wall let particles in (s_ff = 0.078, s_sf = 0.08)?
    "R2-const-t2-down-sff0.078": ((2.0, 12.0, 2.0), {"wall": "constant", "slist": "0.08 0.05 0.03", **CALIBRATED_VARS,
                                                     }),
}
#: CI: a small drop through two stages, briefly (proves the chain, not theta0): landed as the stability map's
#: smoke points land, then one chunk per stage
SMOKE_STAGES = {"eq": 100, "ramp": 1000, "settle": 1000, "hold": 300, "maxchunks": 1}
SMOKE = {
    "R1.5-const-t1-up-smoke": ((1.5, 8.0, 1.0), {"wall": "constant", "slist": "0.03 0.06", **SMOKE_STAGES,
                                               **CALIBRATED_VARS}),
}
DEFAULTS = {"s": 0.05, "sigma": 0.32, "eq": 300, "ramp": 1500, "settle": 1500, "hold": 1500, "maxchunks": 1, "tol": 0.005, "every": 100,
            "mu": 1.0}


def make_scene(work: Path, radius: float, box: float, thickness: float, wall_density=None, wall_mass=None,
               wall_placement=None, wall_seed=0) -> Path:
    """The drop 0.5 h above a flat wall: the toolkit's command line, or its API for a wall of its own
    number density, particle mass or placement (the command line sets one density for all)."""
    work.mkdir(parents=True, exist_ok=True)
    if wall_density is not None or wall_mass is not None or wall_placement is not None:
        from pfsph import scene
        from pfsph.scene.core import WALL

        kwargs = {} if wall_placement is None else {"placement": wall_placement, "seed": wall_seed}
        wall = scene.flat_wall(box, box, thickness=thickness, density=wall_density or NUMBER_DENSITY,
                               lz=thickness + 2 * radius + 4, **kwargs)
        drop = scene.droplet(radius=radius, placement="lattice")
        placed = scene.place_droplet(wall, drop, gap=0.5)
        if wall_mass is not None:
            placed.masses[WALL] = float(wall_mass)
        placed.write(work / "sessile.data")
        return work / "sessile.data"
    pfsph = Path(sys.executable).with_name("pfsph")
    cmd = [str(pfsph), "scene", "droplet", "--radius", str(radius), "--wall", "flat", "--box", str(box), str(box),
           "--lz", str(thickness + 2 * radius + 4), "--wall-thickness", str(thickness), "--gap", "0.5",
           "--placement", "lattice", "--out", str(work / "sessile.data"), "--json", str(work / "scene.json")]
    subprocess.run(cmd, check=True)
    return work / "sessile.data"


#: a stage whose fluid lies (99 %) within this height of the top wall layer is a film, not a drop, h
FILM_HEIGHT = 1.0


class FilmError(RuntimeError):
    """The stage has no drop to measure: its fluid spread into a film (``measured``: leaks and height)."""

    def __init__(self, message, measured):
        super().__init__(message)
        self.measured = measured


def analyze_stage(dump: Path) -> dict:
    from pfsph.analysis.contact_angle import ContactAngle
    from pfsph.dumpio import open_dump

    u = open_dump(dump)
    nf = u.trajectory.n_frames
    fluid = u.select_atoms("type 1")
    wall = u.select_atoms("type 2")
    leaks, depth = [], 0.0
    for _ in u.trajectory:
        top = wall.positions[:, 2].max()
        z = fluid.positions[:, 2]
        leaks.append(int(np.count_nonzero(z < top)))
        depth = max(depth, float(top - z.min()))
    # the drop's height in the last frame: 99th percentile of the fluid above the top wall layer
    height = float(np.percentile(z - top, 99))
    out = {"frames": nf, "leak_max": max(leaks), "leak_last": leaks[-1], "leak_depth_max": depth,
           "height_last": height}
    try:
        ca = ContactAngle(u).run(start=max(nf // 2, nf - 10))  # second half, at most the last 1000 steps
    except (IndexError, ValueError, RuntimeError) as exc:
        if height < FILM_HEIGHT:  # no cap to fit: the drop spread into a film (complete wetting)
            raise FilmError(f"no cap: a film, 99 % of the fluid within {height:.2f} h of the wall", out) from exc
        raise
    r = ca.results
    out.update(theta_cap=float(np.mean(r.theta_cap)), theta_cap_std=float(np.std(r.theta_cap)),
               theta_sec=float(np.mean(r.theta_mean)), theta_sec_std=float(np.std(r.theta_sections)),
               theta_min=float(np.mean(r.theta_min)), theta_max=float(np.mean(r.theta_max)),
               n_drop=float(np.mean(r.n_drop)))
    q = max(1, nf // 4)
    try:
        first = ContactAngle(u).run(start=0, stop=q).results.theta_cap
        out["drift_cap"] = float(np.mean(r.theta_cap[-q:]) - np.mean(first))
    except Exception as exc:  # e.g. a large drop still landing early in the stage: no cap on the wall yet
        out["drift_cap"] = float("nan")
        out["drift_note"] = f"first quarter not measurable: {type(exc).__name__}"
    return out


def setup(spec) -> dict:
    """The setup of a case spec ``((R, box, wall thickness), deck variables)``: the scene and every deck
    variable, the deck's defaults filled in."""
    (radius, box, thickness), extra = spec
    return {"R": radius, "box": box, "wall_thickness": thickness, **DEFAULTS, **extra}


def cases(size: str) -> dict:
    return {name: setup(spec) for name, spec in (SMOKE if size == "smoke" else CASES).items()}


def run_case(size: str, name: str, work: Path, table: ResultsTable) -> None:
    """Run case ``name`` of ``size`` in ``work``: a row per stage."""
    run_stages(name, (SMOKE if size == "smoke" else CASES)[name], work, table)


def run_stages(name: str, spec, work: Path, table: ResultsTable) -> None:
    """Run the case ``spec`` (its (scene, variables)) in ``work`` and append a row per stage."""
    from pfsph.run import run_deck

    (radius, box, thickness), extra = spec
    variables = dict(DEFAULTS)
    variables.update(extra)
    wall_density = variables.pop("wall_density", None)
    wall_mass = variables.pop("wall_mass", None)
    wall_placement = variables.pop("wall_placement", None)
    data = make_scene(work, radius, box, thickness, wall_density, wall_mass, wall_placement)
    variables["data"] = data.name
    stages = variables["slist"].split()
    steps_run = None
    deck = copy_deck("sessile_drop.lmp", work)
    with Timer() as t:
        try:
            run = run_deck(deck, work, variables={**variables, **inputs_var("sessile_drop.lmp")})
            status = "ok"
            log = run.output
        except Exception as exc:
            status = f"failed: {exc}"
            log = ""
    particles = data_atom_count(data)
    g = ""
    chunks = {}
    for line in log.splitlines():
        if line.startswith("STAGE END"):  # "STAGE END s_sf = 0.03: step 1000, z_cm = ..."
            chunks[line.split()[4].rstrip(":")] = int(line.split("step ")[1].split(",")[0])
            steps_run = chunks[line.split()[4].rstrip(":")]
        if line.startswith("sessile drop:"):
            g = line.split("g = ")[1].split()[0]
    for order, s in enumerate(stages):
        row = {"name": f"{name}@{s}", "case": name, "R": radius, "box": box, "wall_thickness": thickness,
               "wall": variables["wall"], "direction": "down" if stages == sorted(stages, key=float, reverse=True)
               else "up", "stage": order, "s_sf": float(s), "g": g, "particles": particles, "steps_case": steps_run,
               "hold": variables["hold"], "maxchunks": variables["maxchunks"], "tol": variables["tol"], "stage_end_step": chunks.get(s, ""),
               "mu": variables["mu"], "wall_density": wall_density or NUMBER_DENSITY, "wall_mass": wall_mass or 1.0,
               "wall_placement": wall_placement or "lattice",
               "rhowall": variables.get("rhowall", NUMBER_DENSITY), "noise": variables.get("noise", 0.0), "seed": variables.get("seed", 4928), "s_ff": variables["s"], "sigma_for_g": variables["sigma"], "wall_s_case": t.seconds, "cores": cores()}
        dump = work / f"sessile.s{s}.dump"
        if status != "ok" and not dump.is_file():
            row["status"] = status
        else:
            try:
                row.update(analyze_stage(dump))
                row["status"] = status
            except FilmError as exc:  # complete wetting: contact angle 0
                row.update(exc.measured, theta_cap=0.0, status=f"film: {exc}")
            except Exception as exc:  # failure of the measurement is a result (e.g. drop spread off)
                row["status"] = f"analysis failed: {type(exc).__name__}: {exc}"
        table.append(row)
        print(row["name"], {k: row.get(k) for k in ("theta_cap", "theta_sec", "drift_cap", "leak_max", "status")},
              flush=True)
