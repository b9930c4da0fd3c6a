"""The ``pfsph`` command, the toolkit's one front door: scenes, measurements, units, parameters, the demo,
the benchmark and the campaigns.

Examples
--------
::

    pfsph scene droplet --radius 4.82 --placement lattice --box 32 32 --out drop.data
    pfsph scene rough-wall --box 128 64 --hurst 0.5 --rms 1.0 --wall-seed 3 --out rough.data
    pfsph analyze contact-angle dump.drop --json angles.json --csv angles.csv
    pfsph analyze kinematics dump.slide --log log.lammps --window 300
    pfsph analyze surface-tension dump.free
    pfsph units 0.0001139 acceleration
    pfsph params                          # the parameter sets; --write DIR writes the deck include files
    pfsph demo --s-sf 0.01                # the sessile-drop demo; --free-drop for the free drop
    pfsph bench --cells 8 --ranks 1
    pfsph campaign status results/
    pfsph campaign contact-angle smoke
    pfsph campaign run report
    pfsph campaign classify runs/x/log.lammps --exit-code 0   # stable, inaccurate or failed, and why
    pfsph plot convergence                # error against cost from results/*.csv (make figures)

Results are printed as JSON (or written with ``--json``); ``--csv`` writes one
row per frame.  Bad input ends with ``error: ...`` and exit status 2: the
command catches the package's own errors (:class:`pfsph.errors.PfsphError`)
and nothing else, so that a bug keeps its traceback.

Defaults live in one place, the library's signatures (PySPH's pattern): an
option that feeds a library parameter is declared with ``default=None`` and
passed on only when given, so that the library's own default applies
otherwise; its help shows that default, read with :func:`inspect.signature`.
"""

import argparse
import contextlib
import csv
import inspect
import json
import subprocess
import sys
from pathlib import Path

from . import scene
from .options import fill_library_defaults, given, library_default, option
from .scene.options import add_droplet_options, add_flat_options, add_outputs, add_rough_options, add_wall_options
from .errors import MissingFileError, ParameterError, UsageError, check_positive, report_errors
from .params import FLUID_TYPE, NUMBER_DENSITY, WALL_TYPE

EPILOG = f"""Model units: h = m = 1 (kernel support and particle mass); number density {NUMBER_DENSITY:g} per h^3.
Particle types: {FLUID_TYPE} = fluid, {WALL_TYPE} = wall. Gravity of an inclined wall points along +x (eq. 23).
See docs/toolkit.md for a walk-through."""

#: options that name a file the command writes: their folder must exist before the command starts
OUTPUT_OPTIONS = ("out", "json", "csv", "deck")
#: the folder of the campaign drivers in a checkout (every .py file in it not starting with _ is a driver;
#: their shared code lives in pfsph.campaign)
DRIVER_FOLDER = "calibration"


def _emit(args, summary, rows=None):
    text = json.dumps(scene.jsonable(summary), indent=2, sort_keys=True)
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
                writer.writerow(scene.jsonable(row))


def _check_outputs(args):
    """A MissingFileError, before any work is done, if the folder of an output file does not exist."""
    for dest in OUTPUT_OPTIONS:
        path = getattr(args, dest, None)
        if path and not Path(path).resolve().parent.is_dir():
            raise MissingFileError(f"cannot write {str(path)!r}: its folder does not exist")


# ----------------------------------------------------------------------------- defaults: the library's

def _shown(value):
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, (tuple, list)):
        return " ".join(_shown(v) for v in value)
    return str(value)


class _HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Help texts end with the library default of the parameter an option feeds (imported when shown)."""

    def _get_help_string(self, action):
        text = action.help or ""
        feeds = getattr(action, "feeds", None)
        if feeds and text is not argparse.SUPPRESS:
            default = library_default(feeds)
            if default is not inspect.Parameter.empty and default is not None:
                text += f" (default {_shown(default)})".replace("%", "%%")
        return text


class _Parser(argparse.ArgumentParser):
    """The parser of ``pfsph`` and of every subcommand: the help formatter above, no abbreviated options
    (``--wall`` must not read as ``--wall-thickness``)."""

    def __init__(self, *args, formatter_class=_HelpFormatter, allow_abbrev=False, **kwargs):
        super().__init__(*args, formatter_class=formatter_class, allow_abbrev=allow_abbrev, **kwargs)


def _refuse(args, dests, reason):
    """A UsageError if any of the options ``dests`` was given: ``reason`` says when they apply."""
    given = ["--" + d.replace("_", "-") for d in dests if getattr(args, d, None) is not None]
    if given:
        raise UsageError(f"{', '.join(given)}: {reason}")


# ----------------------------------------------------------------------------- scenes

WALL_OPTIONS = ("box", "lz", "thickness", "prewet", "film_placement", "wall_density", "wall_mass", "wall_refine", "wall_seed")
ROUGH_OPTIONS = ("hurst", "rms", "lambda_min", "lambda_max", "wall_depth", "full_wall")
FLAT_OPTIONS = ("wall_placement", "wall_min_distance")


def _wall_material(args):
    """Number density and particle mass of the wall: ``--wall-density``/``--wall-mass``, or ``--wall-refine K``
    (K times the fluid's number density, mass 1/K: the fluid's mass density on a finer lattice)."""
    if args.wall_refine is None:
        return given(args, density="wall_density", mass="wall_mass")
    _refuse(args, ("wall_density", "wall_mass"), "not with --wall-refine (it sets both)")
    k = check_positive("--wall-refine", args.wall_refine)
    return {"density": k * (NUMBER_DENSITY if args.density is None else args.density), "mass": 1.0 / k}


def _wall(args, kind):
    """The ``flat`` or ``rough`` wall of the options given, prewetted with ``--prewet``."""
    if args.box is None:
        raise UsageError("a wall needs --box LX LY")
    lx, ly = args.box
    common = {**given(args, "thickness", "density", "lz"), **_wall_material(args)}
    if kind == "flat":
        _refuse(args, ROUGH_OPTIONS, "only for a rough wall (--wall rough)")
        if getattr(args, "wall_placement", None) in (None, "lattice"):
            _refuse(args, ("wall_seed",), "only for a rough wall or --wall-placement random or amorphous")
        wall = scene.flat_wall(lx, ly, **common, **given(args, placement="wall_placement",
                                                         min_distance="wall_min_distance", seed="wall_seed"))
    else:
        _refuse(args, FLAT_OPTIONS, "only for a flat wall")
        missing = [f"--{d}" for d in ("hurst", "rms") if getattr(args, d) is None]
        if missing:
            raise UsageError(f"a rough wall needs {' and '.join(missing)}")
        _refuse(args, ("wall_depth",) if args.full_wall else (), "not with --full-wall")
        depth = {"depth": None} if args.full_wall else given(args, depth="wall_depth")
        wall = scene.rough_wall(lx, ly, args.hurst, args.rms, **common, **depth,
                                **given(args, "lambda_min", "lambda_max", seed="wall_seed"))
    if args.prewet is None:
        _refuse(args, ("film_placement",), "only with --prewet (it places the film)")
        return wall
    return scene.prewet(wall, args.prewet, **given(args, "density", "seed", placement="film_placement"))


def _cmd_scene_droplet(args):
    drop = scene.droplet(**given(args, "radius", "density", "placement", "seed", n_particles="particles"))
    if args.wall == "none":
        _refuse(args, WALL_OPTIONS + ROUGH_OPTIONS + FLAT_OPTIONS + ("gap",),
                "only for a drop on a wall (--wall flat or rough)")
        result = drop
    else:
        result = scene.place_droplet(_wall(args, args.wall), drop, **given(args, "gap", "lz"))
    data, meta = result.write(args.out)
    _emit(args, {"data": str(data), "metadata": str(meta), "counts": result.counts(),
                 "radius": drop.metadata["parameters"]["radius"]})


def _cmd_scene_wall(args):
    if args.prewet is None:
        _refuse(args, ("seed",), "only with --prewet (it seeds the film)")
    wall = _wall(args, args.kind)
    data, meta = wall.write(args.out)
    _emit(args, {"data": str(data), "metadata": str(meta), "counts": wall.counts(),
                 "measured": wall.metadata.get("measured")})


def _cmd_scene_relax(args):
    box = scene.random_box(args.length, **given(args, "density", "seed"))
    data, meta = box.write(args.out)
    deck = scene.relaxation_deck(str(data), args.relaxed,
                                 **given(args, "viscosity", "v_stop", "max_steps", "density"))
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
    _emit(args, {"dump": args.dump, **run.results.summary}, run.table())


def _cmd_kinematics(args):
    from . import dumpio
    from .analysis.kinematics import DropKinematics
    from .lammps_log import step_times

    u = dumpio.open_dump(args.dump)
    times = None
    if args.log:
        sl = slice(args.start, args.stop, args.step)
        steps = [u.trajectory.ts.data["step"] for _ in u.trajectory[sl]]
        times = step_times(args.log, steps)
    run = DropKinematics(u, window=args.window, times=times, downhill_deg=args.downhill,
                         film_height=args.film_height, verbose=not args.quiet).run(**_frames(args))
    _emit(args, {"dump": args.dump, **run.results.summary}, run.table())


def _cmd_film(args):
    from . import dumpio
    from .analysis.film import FilmAnalysis

    u = dumpio.open_dump(args.dump)
    run = FilmAnalysis(u, density=args.density, cell=args.cell, film_height=args.film_height,
                       verbose=not args.quiet).run(**_frames(args))
    _emit(args, {"dump": args.dump, **run.results.summary}, run.table())


def _cmd_film_stability(args):
    from .analysis.film_stability import analyze_run

    if not args.log:
        print("warning: no --log: frame times are the dump's step numbers (fix pfsph/dt varies dt; give the "
              "run's log)", file=sys.stderr)
    run = analyze_run(args.dumps, args.log, verbose=not args.quiet, **_frames(args),
                      **given(args, "cell", "contact_height", "leak_depth", "pile_height", "covered_threshold",
                              "min_patch", "confirm"))
    _emit(args, {"dumps": args.dumps, "logs": args.log, **run.results.summary}, run.table())


def _cmd_surface_tension(args):
    from . import dumpio
    from .analysis.surface_tension import SurfaceTension

    u = dumpio.open_dump(args.dump, columns=dumpio.STRESS_COLUMNS)
    run = SurfaceTension(u, radius=args.radius, density=args.density, verbose=not args.quiet).run(**_frames(args))
    _emit(args, {"dump": args.dump, **run.results.summary}, run.table())


def _cmd_critical(args):
    from .analysis.critical import critical_drop

    result = critical_drop(args.prefix, log=args.log, **given(args, "threshold", "confirm", "sigma"))
    _emit(args, result.results.summary)


def _cmd_sliding(args):
    from .analysis.sliding import analyze_run
    from .errors import check_inclination

    check_inclination(args.alpha)
    if not args.log:
        print("warning: no --log: frame times are the dump's step numbers, so v, Ca and Re are per step "
              "(fix pfsph/dt varies dt; give the run's log)", file=sys.stderr)
    surface = {}
    if args.surface is not None:  # a wall that is not flat: heights above the wall under each particle
        from .analysis.drop import SurfaceMap

        surface["surface"] = SurfaceMap.from_data(args.surface)
    run = analyze_run(args.dumps, args.log, alpha=args.alpha, mu=args.mu, verbose=not args.quiet, **_frames(args),
                      **given(args, "g", "sigma", "window", "fraction", "min_travel", "detect", "contact_height",
                              "film_height", "film_particles"), **surface)
    _emit(args, {"dumps": args.dumps, "logs": args.log, **run.results.summary}, run.table())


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
    n = u.trajectory.n_frames
    if not -n <= args.frame < n:
        raise ParameterError(f"--frame {args.frame}: {args.dump} has {n} frames (0 ... {n - 1}, or -1 for the last)")
    u.trajectory[args.frame]
    fig = plot_drop_views(u.atoms.positions, u.atoms.types.astype(int))
    fig.savefig(args.out, dpi=150)
    _emit(args, {"figure": args.out, "frame": int(u.trajectory.ts.frame)})


def _cmd_plot_convergence(args):
    from . import speed_accuracy

    results = Path(args.results)
    report = speed_accuracy.build(results)
    written = speed_accuracy.write_outputs(report, Path(args.out) if args.out else results / "convergence")
    _emit(args, {"written": [str(p) for p in written], "sequences": len(report),
                 "asymptotic": [f"{r.series.quantity} / {r.series.knob} / {r.series.title}: "
                                f"p = {r.extrapolation.order:.3g}, Q_inf = {r.extrapolation.q_inf:.4g} "
                                f"+- {r.extrapolation.q_inf_err:.2g}" for r in report if r.extrapolation.asymptotic],
                 "no_sequence": [q for q, _ in speed_accuracy.MISSING]})


def _cmd_plot_stability(args):
    import matplotlib

    matplotlib.use("Agg")
    from .campaign import ResultsTable
    from .figures import plot_stability_map

    path = Path(args.table)
    if not path.is_file():
        raise MissingFileError(f"results table {str(path)!r} does not exist")
    rows = ResultsTable(path).rows()
    for key in (args.x, args.y, args.column):
        if rows and key not in rows[0]:
            raise UsageError(f"{path} has no column {key!r}: its columns are {', '.join(rows[0])}")
    where = []
    for cond in args.where:
        key, sep, value = cond.partition("=")
        if not sep or not key:
            raise UsageError(f"--where takes COLUMN=VALUE, got {cond!r}")
        if rows and key not in rows[0]:
            raise UsageError(f"{path} has no column {key!r} (--where {cond}): its columns are {', '.join(rows[0])}")
        where.append((key, value))
    if where:  # a row is drawn when it matches any of them
        rows = [r for r in rows if any(r.get(k) == v for k, v in where)]
    rows = [r for r in rows if r.get(args.column)]
    if not rows:
        raise ParameterError(f"{path} has no row with a {args.column!r} value (classify the runs first: "
                             "pfsph campaign classify)")
    try:
        x = [float(r[args.x]) for r in rows]
        y = [float(r[args.y]) for r in rows]
    except ValueError as exc:
        raise ParameterError(f"{path}: the columns {args.x!r} and {args.y!r} must be numbers ({exc})") from None
    try:
        fig = plot_stability_map(x, y, [r[args.column] for r in rows], args.x, args.y, logx=args.logx,
                                 logy=args.logy)
    except ValueError as exc:
        raise ParameterError(f"{path}: {exc}") from None
    if args.title:
        fig.axes[0].set_title(args.title, fontsize=9)
    fig.savefig(args.out, dpi=130)
    counts = {}
    for r in rows:
        counts[r[args.column]] = counts.get(r[args.column], 0) + 1
    _emit(args, {"figure": args.out, "runs": len(rows), "classes": counts})


# ----------------------------------------------------------------------------- params, demo, bench

def _cmd_params(args):
    from . import params

    return params.main(args.argv, prog="pfsph params")


def _cmd_demo(args):
    from . import demo

    return demo.main(args.argv, prog="pfsph demo")


def _cmd_bench(args):
    from . import bench

    return bench.main(args.argv, prog="pfsph bench")


# ----------------------------------------------------------------------------- campaigns

def _cmd_campaign_status(args):
    from . import campaign

    folder = Path(args.results)
    if not folder.is_dir():
        raise MissingFileError(f"results folder {str(folder)!r} does not exist")
    summaries = [campaign.summary(path) for path in sorted(folder.rglob("*.csv"))]
    if args.json:
        Path(args.json).write_text(json.dumps(scene.jsonable(summaries), indent=2) + "\n", encoding="utf-8")
    if not summaries:
        print(f"no results tables (*.csv) under {folder}")
        return 0
    lines = [(f"{folder}/", "rows", "status", "wall s", "core-h")]
    for s in summaries:
        status = ", ".join(f"{count} {key}" for key, count in _status_counts(s["status"]).items())
        lines.append((str(Path(s["table"]).relative_to(folder)), str(s["rows"]), status,
                      f"{s['wall_s']:.0f}", f"{s['core_hours']:.2f}"))
    lines.append((f"total, {len(summaries)} tables", str(sum(s["rows"] for s in summaries)), "",
                  f"{sum(s['wall_s'] for s in summaries):.0f}", f"{sum(s['core_hours'] for s in summaries):.2f}"))
    widths = [max(len(line[i]) for line in lines) for i in range(5)]
    for line in lines:
        print(f"{line[0]:<{widths[0]}}  {line[1]:>{widths[1]}}  {line[2]:<{widths[2]}}  "
              f"{line[3]:>{widths[3]}}  {line[4]:>{widths[4]}}".rstrip())
    return 0


def _cmd_campaign_list(args):
    """``pfsph campaign list``: every campaign, the engine that runs it, its sizes and what it is."""
    import ast

    from . import workflow

    rows = []
    try:
        root = _workflow_root()
    except MissingFileError:
        root = None
    if root is not None:
        config = workflow.load_config(root / "config" / "config.yaml")
        for name, target in workflow.TARGETS.items():
            sizes = config["sizes"] if name in ("inclined", "trailing-films") else config[name]["sizes"]
            rows.append((name, "snakemake", " ".join(sizes), f"pfsph campaign {name} SIZE (target {target})"))
        from . import calibration

        for name, section in (config.get("calibration") or {}).items():
            doc = (calibration.module(name).__doc__ or "").strip().splitlines()
            rows.append((name, "snakemake", " ".join(section["sizes"]),
                         (doc[0] if doc else "") + f" (pfsph campaign {name} SIZE, target {name.replace('-', '_')})"))
        for driver in sorted((root / DRIVER_FOLDER).glob("*.py")):
            if driver.stem.startswith("_"):
                continue
            doc = ast.get_docstring(ast.parse(driver.read_text(encoding="utf-8"))) or ""
            rows.append((driver.stem.replace("_", "-"), "driver", "",
                         (doc.strip().splitlines() or [""])[0] + f" (pfsph campaign run {driver.stem.replace('_', '-')})"))
    if args.json:
        Path(args.json).write_text(json.dumps([dict(zip(("campaign", "engine", "sizes", "what"), r)) for r in rows],
                                              indent=2) + "\n", encoding="utf-8")
    if not rows:
        print("no campaigns: pfsph campaign list needs a pfsph checkout (workflow/, config/, calibration/)")
        return 0
    widths = [max(len(r[i]) for r in rows) for i in range(3)]
    for r in rows:
        print(f"{r[0]:<{widths[0]}}  {r[1]:<{widths[1]}}  {r[2]:<{widths[2]}}  {r[3]}".rstrip())
    return 0


def _cmd_campaign_classify(args):
    from .stability import CHECK_WARNING, classify_run

    verdict = classify_run(args.logs, exit_code=args.exit_code, quantity=args.quantity, reference=args.reference,
                           tolerance=args.tolerance, relative=args.relative, expected_steps=args.expected_steps,
                           inaccurate_warnings=(CHECK_WARNING, *args.inaccurate_warning))
    _emit(args, {"logs": args.logs, "status": verdict.status, "reasons": list(verdict.reasons),
                 "notes": list(verdict.notes), "last_step": verdict.last_step})


def _status_counts(status):
    """Rows per status, the long ones cut to their first clause ("analysis failed: DropNotOnWallError: ...")."""
    counts = {}
    for key, n in sorted(status.items()):
        short = "without status" if key == "-" else key.split(":")[0].strip()
        counts[short] = counts.get(short, 0) + n
    return counts


def _checkout():
    """The pfsph checkout around the working directory: the folder holding calibration/ and inputs/."""
    here = Path.cwd().resolve()
    for folder in (here, *here.parents):
        if (folder / DRIVER_FOLDER).is_dir() and (folder / "inputs").is_dir():
            return folder
    raise MissingFileError(f"pfsph campaign run needs a pfsph checkout: no {DRIVER_FOLDER}/ beside inputs/ in "
                           f"{here} or above (the drivers are not installed with the package)")


def _cmd_campaign_run(args):
    root = _checkout()
    drivers = sorted(p.stem for p in (root / DRIVER_FOLDER).glob("*.py")
                     if not p.stem.startswith("_"))
    if args.driver is None:
        print("\n".join(name.replace("_", "-") for name in drivers))
        return 0
    name = args.driver.removesuffix(".py").replace("-", "_")
    if name not in drivers:
        raise UsageError(f"no driver {args.driver!r} in {root / DRIVER_FOLDER}: choose one of "
                         + ", ".join(d.replace("_", "-") for d in drivers))
    return subprocess.run([sys.executable, str(root / DRIVER_FOLDER / f"{name}.py"), *args.args],
                          cwd=root, check=False).returncode


def _workflow_root():
    """The checkout holding the Snakemake campaigns: workflow/Snakefile and config/config.yaml."""
    here = Path.cwd().resolve()
    for folder in (here, *here.parents, Path(__file__).resolve().parents[2]):
        if (folder / "workflow" / "Snakefile").is_file() and (folder / "config" / "config.yaml").is_file():
            return folder
    raise MissingFileError(f"no workflow/Snakefile with config/config.yaml in {here} or above: the campaigns "
                           "run from a pfsph checkout")


def _hours(x):
    return f"{x:.2f}" if x >= 0.1 else f"{x:.2g}"


def _cmd_campaign_estimate(args):
    from . import workflow

    root = _workflow_root()
    config = workflow.load_config(Path(args.config) if args.config else root / "config" / "config.yaml")
    sizes = list(config["sizes"]) if args.size == "all" else [args.size]
    estimates = [workflow.estimate(config, size) for size in sizes]  # an unknown size stops here
    for est in estimates:  # sections 5-6 (prewetted and rough walls), where the config has their grids
        for name in workflow.WALL_CAMPAIGNS:
            if est["size"] in (config.get(name) or {}).get("sizes", {}):
                est["campaigns"][name] = workflow.wall_estimate(config, name, est["size"])
                est["core_hours"] += est["campaigns"][name]["core_hours"]
    inclined = Path(config["results"]) / "inclined"
    measured = workflow.measured_throughput(sorted((root / inclined).glob("*.csv")))
    tp = config["throughput"]
    print(f"cost model: a step costs N_fluid / {float(tp['fluid']):.3g} + N_wall / {float(tp['wall']):.3g} "
          f"core-seconds ({tp.get('source', 'config/config.yaml')})"
          + (f"; a summed wall N_wall / {float(tp['wall_summed']):.3g}" if "wall_summed" in tp else ""))
    for deck, rate in (tp.get("fluid_by_deck") or {}).items():
        print(f"  {deck}: N_fluid / {float(rate):.3g}")
    if measured:
        print(f"finished runs: {measured['median'] / 1e3:.0f} k fluid particle-steps/s per core, median of "
              f"{measured['runs']} runs in {inclined}/*.csv (range {measured['min'] / 1e3:.0f}-"
              f"{measured['max'] / 1e3:.0f} k)")
    for est in estimates:
        size = est["size"]
        for name, c in est["campaigns"].items():
            line = (f"{size:>7} {name:<9} {c['runs']:4d} runs x {c['steps_per_run']:6d} steps at most: "
                    f"{_hours(c['core_hours']):>8} core-hours (longest run {_hours(c['max_run_core_hours'])})")
            if measured:
                c["core_hours_measured"] = c["fluid_particle_steps"] / measured["median"] / 3600.0
                line += f"; {_hours(c['core_hours_measured'])} at the finished runs' throughput"
            print(line)
        print(f"{size:>7} in all: {_hours(est['core_hours'])} core-hours = {_hours(est['core_hours'] / args.cores)} h "
              f"on {args.cores} cores")
    if args.json:
        Path(args.json).write_text(json.dumps(estimates if args.size == "all" else estimates[0], indent=2) + "\n",
                                   encoding="utf-8")
    return 0


def _add_inclined_options(p):
    p.add_argument("--profile", default="local",
                   help="Snakemake profile: local or slurm (profiles/), or a folder (default local)")
    p.add_argument("--cores", type=int, help="cores for the local profile (default: the profile's, 2)")
    p.add_argument("--directory", help="where runs/ and results/ go (default: the checkout)")


def _cmd_campaign_inclined(args):
    """``pfsph campaign inclined|prewetted|rough|regime|<calibration campaign>|calibration SIZE``: Snakemake on
    the campaign's target."""
    import importlib.util

    from . import workflow

    name = getattr(args, "workflow_campaign", "inclined")

    # the options may also come after SIZE, among the snakemake arguments
    own = argparse.ArgumentParser(add_help=False)
    _add_inclined_options(own)
    later, args.snakemake_args = own.parse_known_args(args.snakemake_args)
    for key, value in vars(later).items():
        if value != own.get_default(key):
            setattr(args, key, value)
    root = _workflow_root()
    config = workflow.load_config(root / "config" / "config.yaml")
    # an unknown size or a bad grid stops here, before Snakemake starts
    calibration_names = tuple(config.get("calibration") or {})
    if name in ("inclined", "trailing-films"):
        workflow.grid(config, args.size)
    elif name == "calibration":
        from . import calibration

        have = [c for c in calibration_names if args.size in config["calibration"][c]["sizes"]]
        if not have:
            raise ParameterError(f"no calibration campaign has the size {args.size!r}: the sizes are "
                                 + ", ".join(sorted({z for c in calibration_names for z in config["calibration"][c]["sizes"]})))
        for c in have:
            calibration.tables(config, c, args.size)
    elif name in calibration_names:
        from . import calibration

        calibration.tables(config, name, args.size)
    elif name == "regime":
        workflow.regime_sources(config, args.size)
    else:
        workflow.wall_grid(config, name, args.size)
    if importlib.util.find_spec("snakemake") is None:
        raise MissingFileError("snakemake is not installed: pip install '.[campaign]' (or make install)")
    profile = Path(args.profile)
    if not profile.is_dir():
        profile = root / "profiles" / args.profile
    if not (profile / "config.yaml").is_file():
        choices = sorted(p.name for p in (root / "profiles").iterdir() if (p / "config.yaml").is_file())
        raise UsageError(f"no Snakemake profile {args.profile!r}: choose one of {', '.join(choices)} "
                         "or give a folder holding a config.yaml")
    directory = Path(args.directory).resolve() if args.directory else root
    base = [sys.executable, "-m", "snakemake", "--snakefile", str(root / "workflow" / "Snakefile"),
            "--directory", str(directory)]
    cmd = base + ["--profile", str(profile), "--config", f"size={args.size}"]
    if args.cores:
        cmd += ["--cores", str(args.cores)]
    cmd += args.snakemake_args
    if name != "inclined":  # the target first: snakemake's --config and --quiet take every word after them
        cmd.insert(3, workflow.TARGETS.get(name, name.replace("-", "_")))
    with _front_door(directory):
        if workflow.stale_locks(directory):  # a campaign killed by SIGKILL (or a crash) left Snakemake's locks
            print(f"pfsph campaign {name}: removing the locks a killed campaign left in "
                  f"{directory / '.snakemake'}", flush=True)
            subprocess.run(base + ["--unlock", "--config", f"size={args.size}"], check=True, capture_output=True)
        print(f"pfsph campaign {name}: " + " ".join(cmd), flush=True)
        return _run_forwarding_sigterm(cmd)


def _run_forwarding_sigterm(cmd) -> int:
    """Run ``cmd``; a SIGTERM to this process alone (``timeout``, ``kill PID``) goes on to it, so that Snakemake
    stops its jobs and ends as it does when the whole process group gets the signal (Slurm's ``scancel``)."""
    import signal

    proc = subprocess.Popen(cmd)
    previous = signal.signal(signal.SIGTERM, lambda signum, frame: proc.send_signal(signum))
    try:
        return proc.wait()
    finally:
        signal.signal(signal.SIGTERM, previous)


@contextlib.contextmanager
def _front_door(directory):
    """Hold ``directory`` for this ``pfsph campaign``: an flock, which the kernel drops when the process ends,
    however it ends (so a SIGKILL leaves nothing behind); a UsageError if another ``pfsph campaign`` holds it."""
    import fcntl

    folder = Path(directory) / ".snakemake"
    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / "pfsph-campaign.lock", "a") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise UsageError(f"another pfsph campaign runs in {directory}: wait for it, or stop it first") from None
        yield


# ----------------------------------------------------------------------------- parser

def _add_scene_parsers(sub):
    p = sub.add_parser("scene", help="write a LAMMPS data file (+ JSON metadata) to start a run from")
    scs = p.add_subparsers(dest="scene", metavar="KIND", required=True)

    p = scs.add_parser("droplet", help="a spherical drop, bare or resting on a flat, rough or prewetted wall",
                       epilog="Example: pfsph scene droplet --radius 4.82 --placement lattice --box 32 32 "
                              "--out drop.data")
    add_droplet_options(p)
    p.set_defaults(func=_cmd_scene_droplet)

    for kind, help_text, epilog in (
            ("flat", "a flat wall slab tiling the periodic box", None),
            ("rough", "a self-affine rough wall by spectral synthesis (measured zeta in the JSON)",
             "Example: pfsph scene rough-wall --box 128 64 --hurst 0.75 --rms 1 --out rough.data")):
        builder = f"{kind}_wall"
        p = scs.add_parser(f"{kind}-wall", help=help_text, epilog=epilog)
        add_wall_options(p, builder, box_required=True)
        if kind == "rough":
            add_rough_options(p, required=True)
        else:
            add_flat_options(p)
        option(p, "--density", type=float, feeds=f"scene:{builder}:density",
               help="number density of wall and film, per h^3")
        option(p, "--seed", type=int, feeds="scene:prewet:seed", help="seed of the film positions, with --prewet")
        add_outputs(p)
        p.set_defaults(func=_cmd_scene_wall, kind=kind)

    p = scs.add_parser("relax-deck", help="random periodic fluid box + the LAMMPS deck that relaxes it")
    p.add_argument("--length", type=float, required=True, help="cube edge, h")
    p.add_argument("--deck", required=True, help="LAMMPS input file to write")
    p.add_argument("--relaxed", default="relaxed.data", help="data file the deck writes (default relaxed.data)")
    option(p, "--viscosity", type=float, feeds="scene:relaxation_deck:viscosity", help="relaxation viscosity")
    option(p, "--v-stop", type=float, feeds="scene:relaxation_deck:v_stop",
           help="stop when all speeds are below this")
    option(p, "--max-steps", type=int, feeds="scene:relaxation_deck:max_steps", help="at most this many steps")
    option(p, "--density", type=float, feeds="scene:random_box:density", help="number density, per h^3")
    option(p, "--seed", type=int, feeds="scene:random_box:seed", help="seed of the random positions")
    add_outputs(p, "data file of the random box")
    p.set_defaults(func=_cmd_scene_relax)


def _add_analysis_common(p):
    p.add_argument("dump", help="LAMMPS dump custom file (id type x y z ...)")
    p.add_argument("--start", type=int, help="first frame")
    p.add_argument("--stop", type=int, help="stop before this frame")
    p.add_argument("--step", type=int, help="frame stride")
    p.add_argument("--json", help="write the summary JSON here instead of printing it")
    p.add_argument("--csv", help="write one row per frame here")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def _add_analysis_parsers(sub):
    p = sub.add_parser("analyze", help="measure a dump trajectory")
    ans = p.add_subparsers(dest="analysis", metavar="MEASUREMENT", required=True)
    density = ("--density", "density", "number density, per h^3")
    film = ("--film-height", "film_height", "fluid columns lower than this are film, h")
    # command, its function, the library callable its options feed, those options (flag, parameter, help),
    # help, epilog
    for name, func, feeds, options, help_text, epilog in (
            ("contact-angle", _cmd_contact_angle, "analysis.contact_angle:measure_contact_angle",
             [density, ("--downhill", "downhill_deg", "downhill direction in x-y, degrees, 0 = +x"),
              ("--base-offset", "base_offset",
               "surface plane above the top wall layer, h (default half the particle spacing)"),
              ("--film-height", "film_height",
               "cut fluid columns lower than this (h) from the drop: use on prewetted walls")],
             "contact angles: cap fit and the paper's four-section method",
             "Example: pfsph analyze contact-angle dump.drop --csv angles.csv"),
            ("kinematics", _cmd_kinematics, "analysis.kinematics:DropKinematics",
             [("--window", "window", "velocity window, time units (default the span / 5)"),
              ("--downhill", "downhill_deg", "direction of motion in x-y, degrees, 0 = +x"), film],
             "centre of mass, front, rear and velocity of the main drop", None),
            ("film", _cmd_film, "analysis.film:FilmAnalysis",
             [density, ("--cell", "cell", "cell size of the thickness map, h"), film],
             "film left on the wall: mass fraction, thickness map and profile", None),
            ("surface-tension", _cmd_surface_tension, "analysis.surface_tension:SurfaceTension",
             [density, ("--radius", "radius", "drop radius R, h (default from the drop volume)")],
             "virial pressure (eq. 25) and sigma = R dP / 2 of a free drop",
             "The dump needs c_stress[1] c_stress[2] c_stress[3] (compute stress/atom NULL).")):
        p = ans.add_parser(name, help=help_text, epilog=epilog)
        _add_analysis_common(p)
        for flag, param, text in options:
            option(p, flag, type=float, feeds=f"{feeds}:{param}", fill=True, help=text)
        p.set_defaults(func=func)
    ans.choices["kinematics"].add_argument("--log", help="LAMMPS log with Step and Time columns "
                                                         "(needed with fix pfsph/dt)")

    p = ans.add_parser("critical", help="onsets of the advancing and receding contact lines, theta_max, theta_min "
                                        "and Bo' of a critical-drop run (inputs/critical_drop.lmp, section 4.1)",
                       epilog="Example: pfsph analyze critical runs/critical --json critical.json. PREFIX is the "
                              "run's -var prefix: PREFIX.track, PREFIX.onsets, PREFIX.onset_advancing.dump, "
                              "PREFIX.onset_receding.dump.")
    p.add_argument("prefix", metavar="PREFIX", help="output prefix of the run (with its folder)")
    p.add_argument("--log", help="read the deck's SETUP/ONSET lines from this LAMMPS log instead of PREFIX.onsets")
    p.add_argument("--json", help="write the summary JSON here instead of printing it")
    option(p, "--threshold", type=float, feeds="analysis.critical:critical_drop:threshold",
           help="onset threshold on the front/rear displacement, h (default: the run's -var onset)")
    option(p, "--confirm", type=int, feeds="analysis.critical:critical_drop:confirm",
           help="blocks in a row over the threshold that make an onset (default: the run's -var confirm)")
    option(p, "--sigma", type=float, feeds="analysis.critical:critical_drop:sigma",
           help="surface tension of Bo' (default: the run's, from its parameter set)")
    p.set_defaults(func=_cmd_critical)

    p = ans.add_parser("sliding", help="velocity plateau, Ca, Bo sin(alpha), Re, footprint shape and trailing film "
                                       "of a sliding drop (inputs/sliding_drop.lmp, section 4.2)",
                       epilog="Example: pfsph analyze sliding slide.dump --log log.lammps --alpha 90 --mu 0.1 "
                              "--json slide.json. After a resume: pfsph analyze sliding slide.dump "
                              "slide.from12000.dump --log log.lammps --log log.resume ... (joined by step).")
    p.add_argument("dumps", nargs="+", metavar="DUMP", help="the run's dump(s) (id type x y z ix iy iz ...)")
    p.add_argument("--log", action="append", metavar="LOG",
                   help="the run's LAMMPS log, for the frame times (fix pfsph/dt varies dt); repeat after a resume")
    option(p, "--alpha", type=float, required=True, feeds="analysis.sliding:SlidingDrop:alpha",
           help="inclination of the wall, degrees in [0, 90] (the deck's -var alpha)")
    option(p, "--mu", type=float, required=True, feeds="analysis.sliding:SlidingDrop:mu",
           help="viscosity of the run (the deck's -var mu)")
    for flag, param, text in (("--g", "g", "magnitude of gravity of the run"),
                              ("--sigma", "sigma", "surface tension of Ca and Bo"),
                              ("--window", "window", "velocity window, time units (default the span / 8)"),
                              ("--fraction", "fraction", "plateau band: windowed velocities within this fraction "
                                                         "of the plateau velocity"),
                              ("--min-travel", "min_travel", "a front that advances less than this never moves, h"),
                              ("--contact-height", "contact_height", "contact-line particles lie this close to "
                                                                     "the wall's top layer, h"),
                              ("--film-height", "film_height", "fluid columns lower than this are film, h")):
        option(p, flag, type=float, feeds=f"analysis.sliding:SlidingDrop:{param}", help=text)
    option(p, "--detect", choices=["com", "front"], feeds="analysis.sliding:SlidingDrop:detect",
           help="find the plateau on the centre of mass or the front (v is the front's)")
    option(p, "--film-particles", type=int, metavar="N", feeds="analysis.sliding:SlidingDrop:film_particles",
           help="a prewetted wall's film particles at the start (the scene's fluid less its drop): left out of "
                "the drop volume of Bo and Re")
    p.add_argument("--surface", metavar="DATA",
                   help="the run's scene data file: heights are measured above the wall under each particle "
                        "(a rough wall), not above its highest particle")
    for flag, text in (("--start", "first frame"), ("--stop", "stop before this frame"), ("--step", "frame stride")):
        p.add_argument(flag, type=int, help=text)
    p.add_argument("--json", help="write the summary JSON here instead of printing it")
    p.add_argument("--csv", help="write one row per frame here")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_sliding)
    _add_film_stability_parser(ans)


def _add_film_stability_parser(ans):
    p = ans.add_parser("film-stability", help="does a film on a prewetted wall stay or break up: covered fraction, "
                                              "dry holes, wet patches, verdict and breakup time "
                                              "(inputs/film_stability.lmp, section 5, Fig. 12)",
                       epilog="Example: pfsph analyze film-stability film.dump --log log.lammps --json film.json. "
                              "After a resume: give both dumps and both logs (joined by step).")
    p.add_argument("dumps", nargs="+", metavar="DUMP", help="the run's dump(s) (id type x y z ...)")
    p.add_argument("--log", action="append", metavar="LOG",
                   help="the run's LAMMPS log, for the frame times (fix pfsph/dt varies dt); repeat after a resume")
    feeds = "analysis.film_stability:FilmStability"
    for flag, param, kind, text in (
            ("--cell", "cell", float, "edge of the cells of the wet map, h"),
            ("--contact-height", "contact_height", float, "fluid this close above the wall's top layer wets a cell, h"),
            ("--leak-depth", "leak_depth", float, "fluid deeper than this below the top layer is inside the wall, h"),
            ("--pile-height", "pile_height", float, "fluid higher than this above the top layer has piled up, h"),
            ("--covered-threshold", "covered_threshold", float, "a frame with less of the wall covered is broken"),
            ("--min-patch", "min_patch", float, "smallest wet set counted as a patch, h^2"),
            ("--confirm", "confirm", int, "broken frames in a row that make a breakup")):
        option(p, flag, type=kind, feeds=f"{feeds}:{param}", help=text)
    for flag, text in (("--start", "first frame"), ("--stop", "stop before this frame"), ("--step", "frame stride")):
        p.add_argument(flag, type=int, help=text)
    p.add_argument("--json", help="write the summary JSON here instead of printing it")
    p.add_argument("--csv", help="write one row per frame here")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_film_stability)


def _add_passthrough(sub, name, help_text, func):
    """A command that hands every argument to the parser of another module (``pfsph NAME --help`` shows it).

    Its own parser has no options: its one prefix character, NUL, cannot occur in a command-line argument,
    so every argument, ``--help`` included, reaches the module's parser as it was typed.
    """
    p = sub.add_parser(name, help=help_text, add_help=False, prefix_chars="\0")
    p.add_argument("argv", nargs="*")
    p.set_defaults(func=func)


def build_parser():
    """The argument parser of the ``pfsph`` command."""
    parser = _Parser(prog="pfsph", description="Scenes and measurements for pairwise-force SPH drops on walls "
                                               "(Kordilla, Tartakovsky & Geyer 2013) run with LAMMPS.",
                     epilog=EPILOG)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    _add_scene_parsers(sub)
    _add_analysis_parsers(sub)

    p = sub.add_parser("units", help="convert a value between model units and SI (paper's scale)")
    p.add_argument("value", type=float)
    p.add_argument("dimension", help="length, time, mass, velocity, acceleration, pressure, surface_tension, ...")
    p.add_argument("--to-model", action="store_true", help="the value is SI; print model units")
    p.add_argument("--json", help="write the result here instead of printing it")
    p.set_defaults(func=_cmd_units)

    p = sub.add_parser("plot", help="figures")
    ps = p.add_subparsers(dest="plot", metavar="FIGURE", required=True)
    q = ps.add_parser("drop", help="side and top view of one dump frame, coloured by type")
    q.add_argument("dump")
    q.add_argument("--frame", type=int, default=-1, help="frame index (default -1, the last)")
    q.add_argument("--out", required=True, help="image file (png, pdf, svg)")
    q.add_argument("--json", help="write the summary here instead of printing it")
    q.set_defaults(func=_cmd_plot_drop)
    q = ps.add_parser("convergence", help="error against cost of every sequence of runs in results/, from the CSV "
                                          "tables only (docs/convergence.md)",
                      epilog="Writes OUT/summary.csv and OUT/figures/convergence_<quantity>.png; runs nothing.")
    q.add_argument("--results", default="results", help="the results folder (default results)")
    q.add_argument("--out", help="output folder (default RESULTS/convergence)")
    q.add_argument("--json", help="write the summary here instead of printing it")
    q.set_defaults(func=_cmd_plot_convergence)
    q = ps.add_parser("stability", help="stability map: the runs of a results table in a plane of two knobs, one "
                                        "colour per class (docs/stability.md)")
    q.add_argument("table", help="results table (CSV) with a class column (pfsph campaign classify)")
    q.add_argument("--x", required=True, help="column of the horizontal knob")
    q.add_argument("--y", required=True, help="column of the vertical knob")
    q.add_argument("--column", default="stability", help="column of the class (default stability)")
    q.add_argument("--logx", action="store_true", help="logarithmic x axis")
    q.add_argument("--logy", action="store_true", help="logarithmic y axis")
    q.add_argument("--where", action="append", default=[], metavar="COLUMN=VALUE",
                   help="draw only the rows whose COLUMN is VALUE (repeatable: a row matching any of them is drawn)")
    q.add_argument("--title", help="title of the figure")
    q.add_argument("--out", required=True, help="image file (png, pdf, svg)")
    q.add_argument("--json", help="write the summary here instead of printing it")
    q.set_defaults(func=_cmd_plot_stability)

    _add_passthrough(sub, "params", "print the model's parameter sets (--write DIR: the deck include files)",
                     _cmd_params)
    _add_passthrough(sub, "demo", "run the sessile-drop demo (--free-drop: the free drop); --help for its options",
                     _cmd_demo)
    _add_passthrough(sub, "bench", "throughput of pfsph against LAMMPS's SPH and mDPD styles; --help for options",
                     _cmd_bench)

    p = sub.add_parser("campaign", help="campaigns: the drivers and the results tables they fill")
    cs = p.add_subparsers(dest="campaign", metavar="ACTION", required=True)
    q = cs.add_parser("list", help="every campaign: its engine (Snakemake or a calibration driver), sizes and what it is")
    q.add_argument("--json", help="also write the list here")
    q.set_defaults(func=_cmd_campaign_list)
    q = cs.add_parser("status", help="rows, status counts and cost of every results table (CSV) under a folder")
    q.add_argument("results", nargs="?", default="results", metavar="RESULTS_DIR",
                   help="folder of the tables (default results)")
    q.add_argument("--json", help="also write the summaries here")
    q.set_defaults(func=_cmd_campaign_status)
    q = cs.add_parser("run", help=f"run a driver of {DRIVER_FOLDER}/ from the checkout's root with this python",
                      epilog=f"Example: pfsph campaign run report. Drivers: the .py files of "
                             f"{DRIVER_FOLDER}/.")
    q.add_argument("driver", nargs="?", metavar="DRIVER",
                   help="driver name, e.g. contact-angle or contact_angle; without one: list the drivers")
    q.add_argument("args", nargs=argparse.REMAINDER, help="the driver's own arguments (e.g. --list, --only NAME)")
    q.set_defaults(func=_cmd_campaign_run)
    q = cs.add_parser("classify", help="classify a run from its LAMMPS log(s): stable, inaccurate or failed, and why "
                                       "(docs/stability.md)",
                      epilog="Example: pfsph campaign classify runs/x/log.lammps --exit-code 0 --quantity 63.9 "
                             "--reference 64.3 --tolerance 5")
    q.add_argument("logs", nargs="+", metavar="LOG", help="the run's logs, in the order they were written")
    q.add_argument("--exit-code", type=int, help="exit status of the run (non-zero: failed)")
    q.add_argument("--quantity", type=float, help="the measured value")
    q.add_argument("--reference", type=float, help="the value it should have")
    q.add_argument("--tolerance", type=float, help="largest acceptable |quantity - reference|")
    q.add_argument("--relative", action="store_true", help="the tolerance is a fraction of |reference|")
    q.add_argument("--expected-steps", type=int, help="the last step the run should reach")
    q.add_argument("--inaccurate-warning", action="append", default=[], metavar="REGEX",
                   help="a WARNING line matching REGEX also makes the run inaccurate (repeatable; fix pfsph/check's "
                        "always do)")
    q.add_argument("--json", help="write the verdict here instead of printing it")
    q.set_defaults(func=_cmd_campaign_classify)
    q = cs.add_parser("estimate", help="core-hours of the campaigns (workflow/: sections 4-6) of a size, before "
                                       "running them",
                      epilog="Example: pfsph campaign estimate --size paper. The grids are config/config.yaml's.")
    q.add_argument("--size", default="all", help="smoke, laptop, paper, resolution or all (default all)")
    q.add_argument("--cores", type=int, default=2, help="cores to convert core-hours to hours (default 2)")
    q.add_argument("--config", help="campaign configuration (default config/config.yaml of the checkout)")
    q.add_argument("--json", help="also write the estimate here")
    q.set_defaults(func=_cmd_campaign_estimate)
    q = cs.add_parser("inclined", help="run the section-4 campaigns (critical and sliding drops) with Snakemake",
                      epilog="Examples: pfsph campaign inclined smoke; pfsph campaign inclined laptop -n (dry run); "
                             "pfsph campaign inclined paper --profile slurm. Every other argument goes to snakemake "
                             "(-n, --forcerun RULE, --until RULE, ...). docs/cluster.md, workflow/README.md.")
    q.add_argument("size", metavar="SIZE", help="the grid of config/config.yaml: smoke, laptop, paper or resolution")
    _add_inclined_options(q)
    q.add_argument("snakemake_args", nargs=argparse.REMAINDER, metavar="...", help="snakemake arguments")
    q.set_defaults(func=_cmd_campaign_inclined)
    for name, what in (("prewetted", "sliding drops on prewetted walls (section 5, Figs. 13-15)"),
                       ("rough", "sliding drops on rough walls and the smooth wall (section 6, Figs. 17-18)"),
                       ("regime", "the regime map of Fig. 16 from the tables of the inclined and prewetted "
                                  "campaigns (running those it needs)"),
                       ("trailing-films", "the films the dry sliding drops leave (section 5's initial film), "
                                          "running the sliding drops it needs")):
        q = cs.add_parser(name, help=f"run the campaign of {what} with Snakemake",
                          epilog=f"Examples: pfsph campaign {name} smoke; pfsph campaign {name} laptop -n (dry run); "
                                 f"pfsph campaign {name} paper --profile slurm. Every other argument goes to "
                                 "snakemake. The grids: config/config.yaml; workflow/README.md.")
        q.add_argument("size", metavar="SIZE", help="the grid of config/config.yaml: smoke, laptop, paper or resolution")
        _add_inclined_options(q)
        q.add_argument("snakemake_args", nargs=argparse.REMAINDER, metavar="...", help="snakemake arguments")
        q.set_defaults(func=_cmd_campaign_inclined, workflow_campaign=name)
    from .calibration import CAMPAIGNS as CALIBRATION

    for name in (*CALIBRATION, "calibration"):
        what = "every calibration campaign of the size" if name == "calibration" else f"the calibration campaign {name}"
        q = cs.add_parser(name, help=f"run {what} with Snakemake (pfsph.calibration; its tables: config/config.yaml)",
                          epilog=f"Examples: pfsph campaign {name} smoke; pfsph campaign {name} laptop -n (dry run). "
                                 "Every other argument goes to snakemake. python -m pfsph.calibration list shows the "
                                 "cases of each size; workflow/README.md.")
        q.add_argument("size", metavar="SIZE", help="a size of the campaign in config/config.yaml (smoke, laptop, ...)")
        _add_inclined_options(q)
        q.add_argument("snakemake_args", nargs=argparse.REMAINDER, metavar="...", help="snakemake arguments")
        q.set_defaults(func=_cmd_campaign_inclined, workflow_campaign=name)
    return parser


def _dispatch(args):
    fill_library_defaults(args)
    _check_outputs(args)
    return args.func(args)


def main(argv=None):
    """Entry point of the ``pfsph`` console script; returns the exit status."""
    args = build_parser().parse_args(argv)
    return report_errors(_dispatch, args)


if __name__ == "__main__":
    sys.exit(main())
