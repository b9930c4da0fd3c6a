"""The ``pfsph`` command: build scenes, measure dumps, convert units.

Examples
--------
::

    pfsph scene droplet --radius 4.82 --wall flat --box 32 32 --out drop.data
    pfsph scene rough-wall --box 128 64 --hurst 0.5 --rms 1.0 --seed 3 --out rough.data
    pfsph analyze contact-angle dump.drop --json angles.json --csv angles.csv
    pfsph analyze kinematics dump.slide --log log.lammps --window 300
    pfsph analyze surface-tension dump.free
    pfsph units 0.0001139 acceleration

Results are printed as JSON (or written with ``--json``); ``--csv`` writes one
row per frame.  Bad input ends with ``error: ...`` and exit status 2.
"""

import argparse
import csv
import json
import sys


from .errors import PfsphError
from .scene import jsonable

EPILOG = """Model units: h = m = 1 (kernel support and particle mass); number density 39.2 per h^3.
Particle types: 1 = fluid, 2 = wall. Gravity of an inclined wall points along +x (eq. 23).
See docs/toolkit.md for a walk-through."""


def _emit(args, summary, rows=None):
    text = json.dumps(jsonable(summary), indent=2, sort_keys=True)
    if getattr(args, "json", None):
        with open(args.json, "w", encoding="utf-8") as fh:
            fh.write(text + "\n")
    else:
        print(text)
    if rows is not None and getattr(args, "csv", None):
        with open(args.csv, "w", newline="", encoding="utf-8") as fh:
            writer = csv.DictWriter(fh, fieldnames=list(rows[0].keys()) if rows else ["frame"])
            writer.writeheader()
            for row in rows:
                writer.writerow(jsonable(row))


# ----------------------------------------------------------------------------- scenes

def _wall_from_args(args):
    from . import scene

    lx, ly = args.box
    if args.wall == "flat":
        wall = scene.flat_wall(lx, ly, thickness=args.wall_thickness, density=args.density, lz=args.lz)
    elif args.wall == "rough":
        wall = scene.rough_wall(lx, ly, args.hurst, args.rms, args.lambda_min, args.lambda_max,
                                thickness=args.wall_thickness, density=args.density, lz=args.lz,
                                seed=args.wall_seed)
    else:
        return None
    if args.prewet:
        wall = scene.prewet(wall, args.prewet, density=args.density, seed=args.seed)
    return wall


def _cmd_scene_droplet(args):
    from . import scene

    drop = scene.droplet(radius=args.radius, n_particles=args.particles, density=args.density,
                         placement=args.placement, seed=args.seed)
    wall = _wall_from_args(args)
    result = drop if wall is None else scene.place_droplet(wall, drop, gap=args.gap)
    data, meta = result.write(args.out)
    _emit(args, {"data": str(data), "metadata": str(meta), "counts": result.counts(),
                 "radius": drop.metadata["parameters"]["radius"]})


def _cmd_scene_wall(args):
    wall = _wall_from_args(args)
    data, meta = wall.write(args.out)
    _emit(args, {"data": str(data), "metadata": str(meta), "counts": wall.counts(),
                 "measured": wall.metadata.get("measured")})


def _cmd_scene_relax(args):
    from . import scene

    box = scene.random_box(args.length, density=args.density, seed=args.seed)
    data, meta = box.write(args.out)
    deck = scene.relaxation_deck(str(data), args.relaxed, viscosity=args.viscosity, v_stop=args.v_stop,
                                 max_steps=args.max_steps, density=args.density)
    with open(args.deck, "w", encoding="utf-8") as fh:
        fh.write(deck)
    _emit(args, {"data": str(data), "metadata": str(meta), "deck": args.deck, "counts": box.counts()})


# ----------------------------------------------------------------------------- analyses

def _frames(args):
    return {"start": args.start, "stop": args.stop, "step": args.step}


def _cmd_contact_angle(args):
    from . import dumpio
    from .analysis.contact_angle import ContactAngle

    u = dumpio.open_dump(args.dump)
    run = ContactAngle(u, verbose=not args.quiet, downhill_deg=args.downhill, density=args.density,
                       base_offset=args.base_offset, film_height=args.film_height).run(**_frames(args))
    r = run.results
    _emit(args, {"dump": args.dump, "frames": len(r.frames), "summary": r.summary, "units": "degrees",
                 "last": {k: r[k][-1] for k in ("theta_cap", "theta_cap_err", "theta_mean", "theta_std",
                                                "theta_advancing", "theta_receding", "theta_max", "theta_min")},
                 "last_sections": r.theta_sections[-1]}, run.table())


def _cmd_kinematics(args):
    from . import dumpio
    from .analysis.kinematics import DropKinematics

    u = dumpio.open_dump(args.dump)
    times = None
    if args.log:
        sl = slice(args.start, args.stop, args.step)
        steps = [u.trajectory.ts.data["step"] for _ in u.trajectory[sl]]
        times = dumpio.step_times(args.log, steps)
    run = DropKinematics(u, window=args.window, times=times, downhill_deg=args.downhill,
                         film_height=args.film_height, verbose=not args.quiet).run(**_frames(args))
    r = run.results
    _emit(args, {"dump": args.dump, "frames": len(r.times), "window": r.window, "v_max": r.v_max,
                 "t_v_max": r.t_v_max, "mean_velocity": r.mean_velocity, "mean_velocity_err": r.mean_velocity_err,
                 "mean_velocity_com": r.mean_velocity_com, "units": "h, model time"}, run.table())


def _cmd_film(args):
    from . import dumpio
    from .analysis.film import FilmAnalysis

    u = dumpio.open_dump(args.dump)
    run = FilmAnalysis(u, density=args.density, cell=args.cell, film_height=args.film_height,
                       verbose=not args.quiet).run(**_frames(args))
    r = run.results
    _emit(args, {"dump": args.dump, "frames": len(r.times), "film_fraction": r.film_fraction[-1],
                 "mean_thickness": r.mean_thickness[-1], "coverage": r.coverage[-1],
                 "profile_x": r.profile_x, "profile": r.profile, "units": "h"}, run.table())


def _cmd_surface_tension(args):
    from . import dumpio
    from .analysis.surface_tension import SurfaceTension

    u = dumpio.open_dump(args.dump, columns=dumpio.STRESS_COLUMNS)
    run = SurfaceTension(u, radius=args.radius, density=args.density, verbose=not args.quiet).run(**_frames(args))
    r = run.results
    _emit(args, {"dump": args.dump, "frames": len(r.times), "sigma_mean": r.sigma_mean, "sigma_std": r.sigma_std,
                 "pressure_mean": r.pressure_mean, "radius": r.radius[-1], "r_v": r.r_v[-1],
                 "units": "model units (h = m = 1)"}, run.table())


def _cmd_units(args):
    from .units import PAPER_UNITS, SI_NAMES

    if args.to_model:
        value = PAPER_UNITS.from_si(args.value, args.dimension)
        _emit(args, {"si": args.value, "model": value, "dimension": args.dimension})
    else:
        value = PAPER_UNITS.to_si(args.value, args.dimension)
        _emit(args, {"model": args.value, "si": value, "si_unit": SI_NAMES.get(args.dimension),
                     "dimension": args.dimension})


def _cmd_plot_drop(args):
    import matplotlib

    matplotlib.use("Agg")
    from . import dumpio
    from .figures import plot_drop_views

    u = dumpio.open_dump(args.dump)
    u.trajectory[args.frame]
    fig = plot_drop_views(u.atoms.positions, u.atoms.types.astype(int))
    fig.savefig(args.out, dpi=150)
    _emit(args, {"figure": args.out, "frame": int(u.trajectory.ts.frame)})


# ----------------------------------------------------------------------------- parser

def _add_scene_common(p, wall_default):
    p.add_argument("--out", required=True, help="data file to write (a .json with metadata goes beside it)")
    p.add_argument("--density", type=float, default=39.2, help="number density n, particles per h^3 (39.2)")
    p.add_argument("--seed", type=int, default=0, help="seed of random placement (drop, film)")
    p.add_argument("--wall", choices=["flat", "rough", "none"], default=wall_default, help="wall under the drop")
    p.add_argument("--box", type=float, nargs=2, metavar=("LX", "LY"), default=(32.0, 32.0),
                   help="periodic box lengths in x and y, h (32 32)")
    p.add_argument("--lz", type=float, default=16.0, help="box height, h (16)")
    p.add_argument("--wall-thickness", type=float, default=1.0, help="wall thickness, h, at least 1 (1)")
    p.add_argument("--hurst", type=float, default=0.5, help="rough wall: Hurst exponent in (0, 1) (0.5)")
    p.add_argument("--rms", type=float, default=1.0, help="rough wall: rms height, h (1)")
    p.add_argument("--lambda-min", type=float, default=None, help="rough wall: short cut-off wavelength, h")
    p.add_argument("--lambda-max", type=float, default=None, help="rough wall: long cut-off wavelength, h")
    p.add_argument("--wall-seed", type=int, default=0, help="rough wall: seed of the spectral synthesis (0)")
    p.add_argument("--prewet", type=float, default=0.0, help="film thickness on the wall, h (paper: 0.3-0.5)")
    p.add_argument("--json", help="write the summary here instead of printing it")


def _add_analysis_common(p):
    p.add_argument("dump", help="LAMMPS dump custom file (id type x y z ...)")
    p.add_argument("--start", type=int, default=None, help="first frame")
    p.add_argument("--stop", type=int, default=None, help="stop before this frame")
    p.add_argument("--step", type=int, default=None, help="frame stride")
    p.add_argument("--density", type=float, default=39.2, help="number density, per h^3 (39.2)")
    p.add_argument("--json", help="write the summary JSON here instead of printing it")
    p.add_argument("--csv", help="write one row per frame here")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def build_parser():
    """The argument parser of the ``pfsph`` command."""
    parser = argparse.ArgumentParser(
        prog="pfsph", description="Scenes and measurements for pairwise-force SPH drops on walls "
                                  "(Kordilla, Tartakovsky & Geyer 2013) run with LAMMPS.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    sc = sub.add_parser("scene", help="write a LAMMPS data file (+ JSON metadata) to start a run from")
    scs = sc.add_subparsers(dest="scene", metavar="KIND")
    scs.required = True
    p = scs.add_parser("droplet", help="a spherical drop, optionally resting on a flat/rough/prewetted wall",
                       epilog="Example: pfsph scene droplet --radius 4.82 --wall flat --box 32 32 --out drop.data")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--radius", type=float, help="drop radius R, h")
    g.add_argument("--particles", type=int, help="number of drop particles (radius follows from density)")
    p.add_argument("--placement", choices=["random", "lattice"], default="lattice",
                   help="an fcc lattice (default) or random positions, the paper's start: random "
                        "ones must be relaxed first (relax-deck), since their local densities "
                        "exceed the van der Waals EOS singularity")
    p.add_argument("--gap", type=float, default=0.0, help="height of the drop above its resting position, h")
    _add_scene_common(p, "flat")
    p.set_defaults(func=_cmd_scene_droplet)
    p = scs.add_parser("flat-wall", help="a flat wall slab tiling the periodic box")
    _add_scene_common(p, "flat")
    p.set_defaults(func=_cmd_scene_wall, wall="flat")
    p = scs.add_parser("rough-wall", help="a self-affine rough wall by spectral synthesis (measured zeta in JSON)",
                       epilog="Example: pfsph scene rough-wall --box 128 64 --hurst 0.75 --rms 1 --out rough.data")
    _add_scene_common(p, "rough")
    p.set_defaults(func=_cmd_scene_wall, wall="rough")
    p = scs.add_parser("relax-deck", help="random periodic fluid box + the LAMMPS deck that relaxes it")
    p.add_argument("--length", type=float, required=True, help="cube edge, h")
    p.add_argument("--out", required=True, help="data file of the random box")
    p.add_argument("--deck", required=True, help="LAMMPS input file to write")
    p.add_argument("--relaxed", default="relaxed.data", help="data file the deck writes (relaxed.data)")
    p.add_argument("--viscosity", type=float, default=1.0, help="relaxation viscosity (1.0)")
    p.add_argument("--v-stop", type=float, default=1e-4, help="stop when all speeds are below this (1e-4)")
    p.add_argument("--max-steps", type=int, default=20000, help="at most this many steps (20000)")
    p.add_argument("--density", type=float, default=39.2, help="number density, per h^3 (39.2)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random positions")
    p.add_argument("--json", help="write the summary here instead of printing it")
    p.set_defaults(func=_cmd_scene_relax)

    an = sub.add_parser("analyze", help="measure a dump trajectory")
    ans = an.add_subparsers(dest="analysis", metavar="MEASUREMENT")
    ans.required = True
    p = ans.add_parser("contact-angle", help="contact angles: cap fit and the paper's four-section method",
                       epilog="Example: pfsph analyze contact-angle dump.drop --csv angles.csv")
    _add_analysis_common(p)
    p.add_argument("--downhill", type=float, default=0.0, help="downhill direction in x-y, degrees (0 = +x)")
    p.add_argument("--base-offset", type=float, default=None,
                   help="surface plane above the top wall layer, h (half the particle spacing)")
    p.add_argument("--film-height", type=float, default=None,
                   help="cut fluid columns lower than this (h) from the drop: use on prewetted walls")
    p.set_defaults(func=_cmd_contact_angle)
    p = ans.add_parser("kinematics", help="centre of mass, front, rear and velocity of the main drop")
    _add_analysis_common(p)
    p.add_argument("--log", help="LAMMPS log with Step and Time columns (needed with fix pfsph/dt)")
    p.add_argument("--window", type=float, default=None, help="velocity window, time units (span / 5)")
    p.add_argument("--downhill", type=float, default=0.0, help="direction of motion in x-y, degrees (0 = +x)")
    p.add_argument("--film-height", type=float, default=1.0, help="fluid columns lower than this are film, h")
    p.set_defaults(func=_cmd_kinematics)
    p = ans.add_parser("film", help="film left on the wall: mass fraction, thickness map and profile")
    _add_analysis_common(p)
    p.add_argument("--cell", type=float, default=1.0, help="cell size of the thickness map, h (1)")
    p.add_argument("--film-height", type=float, default=1.0, help="fluid columns lower than this are film, h")
    p.set_defaults(func=_cmd_film)
    p = ans.add_parser("surface-tension", help="virial pressure (eq. 25) and sigma = R dP / 2 of a free drop",
                       epilog="The dump needs c_stress[1] c_stress[2] c_stress[3] (compute stress/atom NULL).")
    _add_analysis_common(p)
    p.add_argument("--radius", type=float, default=None, help="drop radius R, h (from the drop volume)")
    p.set_defaults(func=_cmd_surface_tension)

    p = sub.add_parser("units", help="convert a value between model units and SI (paper's scale)")
    p.add_argument("value", type=float)
    p.add_argument("dimension", help="length, time, mass, velocity, acceleration, pressure, surface_tension, ...")
    p.add_argument("--to-model", action="store_true", help="the value is SI; print model units")
    p.add_argument("--json", help="write the result here instead of printing it")
    p.set_defaults(func=_cmd_units)

    p = sub.add_parser("plot", help="figures")
    ps = p.add_subparsers(dest="plot", metavar="FIGURE")
    ps.required = True
    q = ps.add_parser("drop", help="side and top view of one dump frame, coloured by type")
    q.add_argument("dump")
    q.add_argument("--frame", type=int, default=-1, help="frame index (-1 = last)")
    q.add_argument("--out", required=True, help="image file (png, pdf, svg)")
    q.add_argument("--json", help="write the summary here instead of printing it")
    q.set_defaults(func=_cmd_plot_drop)
    return parser


def main(argv=None):
    """Entry point of the ``pfsph`` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        args.func(args)
    except (PfsphError, OSError, ValueError, IndexError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
