"""The newcomer's demo: a sessile drop on a flat wall and its static contact angle.

    python -m pfsph.demo [--s-sf 0.04] [--s-ff 0.078] [--radius 2] [--wall constant] [--np 1] [--out demo-output]
    python -m pfsph.demo --free-drop [--radius 2.5] [--steps 3000]

Default: the paper's section 3.2 protocol at low resolution (``inputs/sessile_drop.lmp``):
a drop of R = 2 h (about 1300 particles) is made by ``pfsph.scene`` just above a
1 h thick wall, equilibrated without gravity, brought down by ramping gravity
(Bo = 1) and the fluid-solid strength s_sf together, and held at s_sf.  The
contact angle is measured with both methods of ``pfsph.analysis.contact_angle``
(spherical-cap fit and the paper's four cross-sections) and printed beside the
paper's value and the model's calibrated surface tension (docs/calibration.md);
a side view with the fitted cap is written to ``contact_angle.png``.

``--free-drop``: the free drop of section 3.1 (``inputs/surface_tension.lmp``),
its radius, Laplace pressure and sigma = R dP / 2.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from .run import run_deck

PAPER_SIGMA = 0.25  # paper, section 3.1, at s_ff = 0.05 (model units)


def find_deck(name: str) -> Path:
    """An input deck of ``inputs/``: the working directory's, else the installed copy."""
    for base in (Path.cwd(), Path(__file__).resolve().parent):
        path = base / "inputs" / name
        if path.is_file():
            return path
    raise FileNotFoundError(f"inputs/{name} not found: reinstall pfsph (pip install .)")


def analyse(dump: Path, skip_fraction: float = 0.5) -> dict:
    """Radius, Laplace pressure and sigma of the drop, averaged over the later frames."""
    from .analysis.surface_tension import SurfaceTension
    from .dumpio import STRESS_COLUMNS, open_dump

    universe = open_dump(dump, columns=STRESS_COLUMNS)
    nframes = universe.trajectory.n_frames
    start = int(nframes * skip_fraction)
    st = SurfaceTension(universe).run(start=start)
    res = st.results
    return {
        "frames": int(nframes - start),
        "radius": float(np.mean(res.radius)),
        "laplace_pressure": float(np.mean(res.pressure)),
        "laplace_pressure_std": float(np.std(res.pressure)),
        "eos_pressure": float(np.mean(res.eos_pressure)),
        "sigma": float(np.mean(res.sigma)),
        "sigma_std": float(np.std(res.sigma)),
    }


def draw(dump: Path, out: Path) -> Path:
    """Side and top views of the last frame."""
    import matplotlib

    matplotlib.use("Agg")
    from .dumpio import open_dump
    from .figures import plot_drop_views

    universe = open_dump(dump)
    universe.trajectory[-1]
    fig = plot_drop_views(universe.atoms.positions, universe.atoms.types)
    fig.suptitle("free drop after relaxation (side x-z, top x-y)")
    fig.savefig(out, dpi=120)
    return out


def free_drop_main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pfsph.demo --free-drop", description="free drop relaxing under surface tension")
    parser.add_argument("--radius", type=float, default=2.5, help="drop radius in h (default 2.5)")
    parser.add_argument("--steps", type=int, default=3000, help="measured time steps (default 3000)")
    parser.add_argument("--equil", type=int, default=1000,
                        help="equilibration steps at viscosity 30 before the measured run (default 1000)")
    parser.add_argument("--s", type=float, default=0.05, help="fluid-fluid strength s_ff (default 0.05)")
    parser.add_argument("--np", dest="nprocs", type=int, default=1, help="MPI ranks (default 1)")
    parser.add_argument("--out", type=Path, default=Path("demo-output"), help="output folder")
    args = parser.parse_args(argv)
    if args.radius < 1.5:
        parser.error(f"--radius {args.radius} h is too small: r_v = R - h must hold particles")
    if args.steps < 200:
        parser.error(f"--steps {args.steps} is too few to relax the drop")
    if args.equil < 0:
        parser.error(f"--equil {args.equil} must not be negative")

    deck = find_deck("surface_tension.lmp")
    every = max(args.steps // 10, 1)
    print(f"pfsph demo: free drop, R = {args.radius} h, s_ff = {args.s}, {args.equil} + {args.steps} steps "
          f"on {args.nprocs} rank(s); output in {args.out}/")
    t0 = time.perf_counter()
    run = run_deck(deck, args.out, nprocs=args.nprocs, total_steps=args.equil + args.steps, progress=True,
                   variables={"R": args.radius, "s": args.s, "steps": args.steps, "equil": args.equil, "every": every,
                              "dump": "drop.dump"})
    wall = time.perf_counter() - t0
    result = analyse(args.out / "drop.dump")
    picture = draw(args.out / "drop.dump", args.out / "drop.png")
    result.update(wall_seconds=wall, nprocs=args.nprocs, steps=args.steps, s_ff=args.s, log=str(run.log))
    (args.out / "result.json").write_text(json.dumps(result, indent=2))

    print(f"\n  drop radius R            {result['radius']:.3f} h")
    print(f"  Laplace pressure dP      {result['laplace_pressure']:.4f} +- {result['laplace_pressure_std']:.4f}"
          f"  (virial, eq. 25, inside R - h)")
    print(f"  sigma = R dP / 2         {result['sigma']:.4f} +- {result['sigma_std']:.4f}"
          f"  (paper: {PAPER_SIGMA} at s_ff = 0.05)")
    print(f"  run time                 {wall:.1f} s")
    print(f"  picture                  {picture}")
    return 0



#: Paper's static contact angles (section 3.2, Fig. 5) for s_sf = 0.01 ... 0.05, degrees.
PAPER_THETA = {0.01: 110.0, 0.02: 80.0, 0.03: 60.0, 0.04: 40.0, 0.05: 25.0}

#: Surface tension of this model from the planar-slab calibration (docs/calibration.md section 3,
#: docs/results/sigma_slab.csv), cohesion shared, vdW scale 16.9975, by s_ff.
CALIBRATED_SIGMA = {0.035: 0.008, 0.05: 0.131, 0.07: 0.217, 0.078: 0.25, 0.095: 0.325}
#: calibrated s_ff (sigma = 0.25) and the s_sf that gives about 60 deg with it (docs/calibration.md section 4)
DEFAULT_S_FF = 0.078
DEFAULT_S_SF = 0.06
#: static contact angles of the calibrated set (s_ff = 0.078, R = 2 h, constant wall, Bo = 1; docs/calibration.md
#: section 4.5): advancing and receding cap-fit angles of drops held until stationary, degrees
CALIBRATED_THETA = {0.005: (116.5, 110.5), 0.01: (113.9, 106.8), 0.02: (103.8, 96.7), 0.03: (93.0, 77.2),
                    0.04: (82.7, 68.7), 0.05: (72.7, 65.3), 0.06: (65.8, 62.8)}
#: the s_sf of the calibrated set that gives each of the paper's angles (window centre)
CALIBRATED_FOR_PAPER = {0.01: 110.0, 0.035: 80.0, 0.06: 60.0}


def reference_text(s_ff: float, s_sf: float) -> str:
    """What the measured angle is to be compared with: the calibration's window, the paper's angle."""
    key = round(s_sf, 4)
    parts = []
    if round(s_ff, 4) == DEFAULT_S_FF and key in CALIBRATED_THETA:
        adv, rec = CALIBRATED_THETA[key]
        parts.append(f"calibration: {rec:.0f}-{adv:.0f} deg")
        if key in CALIBRATED_FOR_PAPER:
            parts.append(f"the paper's {CALIBRATED_FOR_PAPER[key]:.0f} deg")
    elif round(s_ff, 4) == 0.05 and key in PAPER_THETA:
        parts.append(f"paper: {PAPER_THETA[key]:.0f} deg at s_sf = {s_sf:g}")
    return "; ".join(parts) if parts else "no reference value at this s_ff, s_sf"


def sessile_steps(args) -> dict:
    return {"eq": 300, "ramp": args.ramp, "settle": args.hold, "hold": args.hold, "maxchunks": 1, "every": 100}


def measure_sessile(dump: Path, picture: Path) -> dict:
    """Both contact-angle methods over the second half of the stage; picture of the last frame."""
    import matplotlib

    matplotlib.use("Agg")
    from .analysis import drop as dropmod
    from .analysis.contact_angle import ContactAngle, measure_contact_angle
    from .dumpio import open_dump
    from .figures import plot_contact_angle_fit

    universe = open_dump(dump)
    nframes = universe.trajectory.n_frames
    res = ContactAngle(universe).run(start=nframes // 2).results
    universe.trajectory[-1]
    fluid = universe.select_atoms("type 1").positions.astype(float)
    wall = universe.select_atoms("type 2").positions.astype(float)
    lengths = universe.trajectory.ts.dimensions[:3].astype(float)
    last = measure_contact_angle(fluid, wall, lengths)
    mask = dropmod.select_drop(fluid, lengths, dropmod.wall_top(wall))
    pts = fluid[mask]
    pts = dropmod.make_whole(pts, lengths, dropmod.periodic_center(pts, lengths))
    fig = plot_contact_angle_fit(pts, last["base"], last)
    fig.axes[0].set_title("sessile drop, last frame: cap fit (black), section tangents (red)")
    fig.savefig(picture, dpi=120)
    leaked = int(np.count_nonzero(fluid[:, 2] < dropmod.wall_top(wall)))
    contact = float(np.mean(last["sections"]["contact_radius"]))
    return {"frames": int(nframes - nframes // 2), "section_contact_radius": contact,
            "cap_base_radius": float(last["cap"]["base_radius"]),
            "theta_cap": float(np.mean(res.theta_cap)), "theta_cap_std": float(np.std(res.theta_cap)),
            "theta_sections": float(np.mean(res.theta_mean)),
            "theta_sections_std": float(np.std(res.theta_sections)), "leaked": leaked}


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--free-drop" in argv:
        argv.remove("--free-drop")
        return free_drop_main(argv)
    parser = argparse.ArgumentParser(prog="python -m pfsph.demo", description=__doc__.split("\n\n")[0],
                                     epilog="--free-drop runs the free-drop demo of section 3.1 instead")
    parser.add_argument("--s-sf", type=float, default=DEFAULT_S_SF,
                        help=f"fluid-solid strength s_sf (default {DEFAULT_S_SF}: about 60 deg, docs/calibration.md)")
    parser.add_argument("--s-ff", type=float, default=DEFAULT_S_FF,
                        help=f"fluid-fluid strength s_ff (default {DEFAULT_S_FF}: sigma = 0.25, docs/calibration.md)")
    parser.add_argument("--radius", type=float, default=2.0, help="drop radius in h (default 2)")
    parser.add_argument("--wall", choices=["constant", "summed"], default="constant",
                        help="wall density: constant 39.2 (default, calibrated) or summed (paper's literal)")
    parser.add_argument("--ramp", type=int, default=1500, help="steps of the gravity and s_sf ramp (1500)")
    parser.add_argument("--hold", type=int, default=1500, help="steps to settle and steps measured (1500 each)")
    parser.add_argument("--np", dest="nprocs", type=int, default=1, help="MPI ranks (default 1)")
    parser.add_argument("--out", type=Path, default=Path("demo-output"), help="output folder")
    args = parser.parse_args(argv)
    if not 0.0 <= args.s_sf <= 0.1:
        parser.error(f"--s-sf {args.s_sf} outside 0 ... 0.1")
    if args.radius < 1.5:
        parser.error(f"--radius {args.radius} h is too small for a contact angle")
    from . import scene

    box = max(12.0, float(np.ceil(6.0 * args.radius)))
    args.out.mkdir(parents=True, exist_ok=True)
    wall = scene.flat_wall(box, box, thickness=1.0, lz=2 * args.radius + 6)
    drop = scene.droplet(radius=args.radius, placement="lattice")
    placed = scene.place_droplet(wall, drop, gap=0.5)
    placed.write(args.out / "sessile.data")
    steps = sessile_steps(args)
    total = steps["eq"] + steps["ramp"] + steps["settle"] + steps["hold"]
    sigma = CALIBRATED_SIGMA.get(round(args.s_ff, 4))
    variables = dict(steps, data="sessile.data", slist=f"{args.s_sf:g}", wall=args.wall, s=args.s_ff,
                     sigma=sigma if sigma else 0.25, prefix="demo")
    print(f"pfsph demo: sessile drop, R = {args.radius} h ({placed.n_fluid} fluid, {placed.n_wall} wall particles), "
          f"s_ff = {args.s_ff:g}, s_sf = {args.s_sf:g}, Bo = 1, {args.wall} wall, {total} steps on {args.nprocs} rank(s); "
          f"output in {args.out}/")
    t0 = time.perf_counter()
    run = run_deck(find_deck("sessile_drop.lmp"), args.out, variables=variables, nprocs=args.nprocs,
                   total_steps=total, progress=True)
    wall_s = time.perf_counter() - t0
    result = measure_sessile(args.out / f"demo.s{args.s_sf:g}.dump", args.out / "contact_angle.png")
    key = round(args.s_sf, 4)
    calibrated = round(args.s_ff, 4) == DEFAULT_S_FF
    paper = CALIBRATED_FOR_PAPER.get(key) if calibrated else PAPER_THETA.get(key) if round(args.s_ff, 4) == 0.05 else None
    result.update(s_sf=args.s_sf, radius=args.radius, wall=args.wall, steps=total, wall_seconds=wall_s,
                  nprocs=args.nprocs, paper_theta=paper, calibrated_theta_window=CALIBRATED_THETA.get(key) if calibrated else None, s_ff=args.s_ff, calibrated_sigma=sigma, log=str(run.log))
    (args.out / "result.json").write_text(json.dumps(result, indent=2))
    paper_txt = reference_text(args.s_ff, args.s_sf)
    print(f"\n  contact angle, cap fit          {result['theta_cap']:.1f} +- {result['theta_cap_std']:.1f} deg"
          f"   ({paper_txt})")
    note = "paper's method"
    if result["section_contact_radius"] < 0.5 * result["cap_base_radius"]:
        # the cubic hull fit put the contact line near the axis: the drop's one-particle foot
        # defeats it (docs/calibration.md section 4.2); the cap fit is the value to use
        note = (f"paper's method; FAILED here: its contact line lies {result['section_contact_radius']:.2f} h "
                f"from the axis, the cap's base radius is {result['cap_base_radius']:.2f} h")
    print(f"  contact angle, four sections    {result['theta_sections']:.1f} +- "
          f"{result['theta_sections_std']:.1f} deg  ({note})")
    sigma_txt = f"{sigma:g}" if sigma else "not calibrated at this s_ff"
    print(f"  surface tension sigma           {sigma_txt}  (calibration table at s_ff = {args.s_ff:g}, "
          f"planar slab, docs/calibration.md; paper: {PAPER_SIGMA} at s_ff = 0.05)")
    print(f"  fluid below the wall top        {result['leaked']}")
    print(f"  run time                        {wall_s:.1f} s")
    print(f"  picture                         {args.out / 'contact_angle.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
