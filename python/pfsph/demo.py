"""The newcomer's demo: a sessile drop on a flat wall and its static contact angle.

    pfsph demo [--s-sf 0.04] [--s-ff 0.078] [--radius 2] [--wall constant] [--np 1] [--out demo-output]
    pfsph demo --free-drop [--radius 2.5] [--steps 3000] [--s 0.078]

(``python -m pfsph.demo`` takes the same options.)  Every default parameter is the
calibrated set of :mod:`pfsph.params`, the one the docs recommend.

Default: the paper's section 3.2 protocol at low resolution (``inputs/sessile_drop.lmp``):
a drop of R = 2 h (about 1300 particles) is made by ``pfsph.scene`` just above a
1 h thick wall, equilibrated without gravity, brought down by ramping gravity
(Bo = 1) and the fluid-solid strength s_sf together, and held at s_sf.  The
contact angle is measured with both methods of ``pfsph.analysis.contact_angle``
(spherical-cap fit and the paper's four cross-sections) and printed beside the
paper's value and the model's calibrated surface tension (docs/calibration.md; the
numbers come from :mod:`pfsph.params`);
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

from .params import CALIBRATED, CALIBRATED_THETA, PAPER, s_sf_for_theta, slab_sigma, theta_for_s_sf
from .decks import find_deck, include_path
from .run import run_deck

#: the paper's static angle the sessile demo reproduces by default, degrees (its calibrated s_sf: params)
DEMO_THETA = 60.0


def analyze(dump: Path, skip_fraction: float = 0.5) -> dict:
    """Radius (h), Laplace pressure and sigma of the free drop, averaged over the later frames.

    Parameters
    ----------
    dump : pathlib.Path
        Dump of ``inputs/surface_tension.lmp`` with the stress columns.
    skip_fraction : float, optional
        Fraction of the frames skipped at the start (relaxation).

    Returns
    -------
    dict
        ``frames``, ``radius`` (h), ``laplace_pressure`` and its ``_std``, ``eos_pressure``
        (pressure units), ``sigma`` and ``sigma_std`` (force per length).
    """
    from .analysis.surface_tension import SurfaceTension
    from .dumpio import STRESS_COLUMNS, open_dump

    universe = open_dump(dump, columns=STRESS_COLUMNS)
    st = SurfaceTension(universe).run(start=int(universe.trajectory.n_frames * skip_fraction))
    res = st.results
    return {
        "frames": int(st.n_frames),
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


def free_drop_main(argv=None, prog: str = "python -m pfsph.demo --free-drop") -> int:
    parser = argparse.ArgumentParser(prog=prog, description="free drop relaxing under surface tension")
    parser.add_argument("--radius", type=float, default=2.5, help="drop radius in h (default 2.5)")
    parser.add_argument("--steps", type=int, default=3000, help="measured time steps (default 3000)")
    parser.add_argument("--equil", type=int, default=1000,
                        help="equilibration steps at viscosity 30 before the measured run (default 1000)")
    parser.add_argument("--s", type=float, default=CALIBRATED.s_ff,
                        help=f"fluid-fluid strength s_ff (default {CALIBRATED.s_ff:g}, the calibrated set; "
                             f"the paper's is {PAPER.s_ff:g})")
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
                   variables={"params": include_path(CALIBRATED.name), "R": args.radius, "s": args.s,
                              "steps": args.steps, "equil": args.equil, "every": every, "dump": "drop.dump"})
    wall = time.perf_counter() - t0
    result = analyze(args.out / "drop.dump")
    picture = draw(args.out / "drop.dump", args.out / "drop.png")
    result.update(wall_seconds=wall, nprocs=args.nprocs, steps=args.steps, s_ff=args.s, log=str(run.log))
    (args.out / "result.json").write_text(json.dumps(result, indent=2))

    print(f"\n  drop radius R            {result['radius']:.3f} h")
    print(f"  Laplace pressure dP      {result['laplace_pressure']:.4f} +- {result['laplace_pressure_std']:.4f}"
          f"  (virial, eq. 25, inside R - h)")
    print(f"  sigma = R dP / 2         {result['sigma']:.4f} +- {result['sigma_std']:.4f}"
          f"  (paper: {PAPER.sigma} at s_ff = {PAPER.s_ff:g})")
    print(f"  run time                 {wall:.1f} s")
    print(f"  picture                  {picture}")
    return 0


def reference_values(s_ff: float, s_sf: float):
    """The calibration's (advancing, receding) window and the paper's angle at ``s_ff``, ``s_sf``, degrees.

    With the calibrated s_ff: the window of :data:`pfsph.params.CALIBRATED_THETA` and the paper's angle that
    ``s_sf`` stands for; with the paper's s_ff: no window and the paper's angle at ``s_sf``.  None where there
    is none.
    """
    key = round(s_sf, 4)
    if round(s_ff, 4) == CALIBRATED.s_ff:
        return CALIBRATED_THETA.get(key), theta_for_s_sf(key)
    if round(s_ff, 4) == PAPER.s_ff:
        return None, PAPER.theta.get(key)
    return None, None


def reference_text(s_ff: float, s_sf: float) -> str:
    """What the measured angle is to be compared with: the calibration's window, the paper's angle."""
    window, paper = reference_values(s_ff, s_sf)
    if window is not None:
        adv, rec = window
        return f"calibration: {rec:.0f}-{adv:.0f} deg" + (f"; the paper's {paper:.0f} deg" if paper else "")
    if paper is not None and round(s_ff, 4) == PAPER.s_ff:
        return f"paper: {paper:.0f} deg at s_sf = {s_sf:g}"
    return "no reference value at this s_ff, s_sf"


def sessile_steps(args) -> dict:
    return {"eq": 300, "ramp": args.ramp, "settle": args.hold, "hold": args.hold, "maxchunks": 1, "every": 100}


def measure_sessile(dump: Path, picture: Path) -> dict:
    """Both contact-angle methods over the second half of the stage; picture of the last frame.

    Returns
    -------
    dict
        ``frames``; ``theta_cap``, ``theta_sections`` and their ``_std`` over the frames (degrees);
        of the last frame ``section_contact_radius`` and ``cap_base_radius`` (h) and ``leaked``, the
        fluid particles below the wall's top layer.
    """
    import matplotlib

    matplotlib.use("Agg")
    from .analysis.contact_angle import ContactAngle, measure_contact_angle
    from .analysis.drop import main_drop
    from .dumpio import open_dump
    from .figures import plot_contact_angle_fit

    universe = open_dump(dump)
    angles = ContactAngle(universe).run(start=universe.trajectory.n_frames // 2)
    res = angles.results
    universe.trajectory[-1]
    lengths = universe.trajectory.ts.dimensions[:3]
    last = measure_contact_angle(angles.fluid, angles.wall, lengths)
    drop = main_drop(angles.fluid, lengths, wall=angles.wall)
    fig = plot_contact_angle_fit(drop.positions, last["base"], last)
    fig.axes[0].set_title("sessile drop, last frame: cap fit (black), section tangents (red)")
    fig.savefig(picture, dpi=120)
    leaked = int(np.count_nonzero(angles.fluid.positions[:, 2].astype(float) < drop.wall_top))
    contact = float(np.mean(last["sections"]["contact_radius"]))
    return {"frames": int(angles.n_frames), "section_contact_radius": contact,
            "cap_base_radius": float(last["cap"]["base_radius"]),
            "theta_cap": float(np.mean(res.theta_cap)), "theta_cap_std": float(np.std(res.theta_cap)),
            "theta_sections": float(np.mean(res.theta_mean)),
            "theta_sections_std": float(np.std(res.theta_sections)), "leaked": leaked}


def main(argv=None, prog: str = "python -m pfsph.demo") -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--free-drop" in argv:
        argv.remove("--free-drop")
        return free_drop_main(argv, prog=f"{prog} --free-drop")
    s_sf = s_sf_for_theta(DEMO_THETA)
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0],
                                     epilog="--free-drop runs the free-drop demo of section 3.1 instead")
    parser.add_argument("--s-sf", type=float, default=s_sf,
                        help=f"fluid-solid strength s_sf (default {s_sf:g}: about {DEMO_THETA:.0f} deg, "
                             "docs/calibration.md)")
    parser.add_argument("--s-ff", type=float, default=CALIBRATED.s_ff,
                        help=f"fluid-fluid strength s_ff (default {CALIBRATED.s_ff:g}: sigma = {CALIBRATED.sigma:g}, "
                             "docs/calibration.md)")
    parser.add_argument("--radius", type=float, default=2.0, help="drop radius in h (default 2)")
    parser.add_argument("--wall", choices=["constant", "summed"], default=CALIBRATED.wall,
                        help=f"wall density: constant {CALIBRATED.wall_density:g} (default, calibrated) "
                             "or summed (paper's literal)")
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
    sigma = slab_sigma(args.s_ff)
    variables = dict(steps, params=include_path(CALIBRATED.name), data="sessile.data", slist=f"{args.s_sf:g}",
                     wall=args.wall, s=args.s_ff, sigma=sigma if sigma else CALIBRATED.sigma, prefix="demo")
    print(f"pfsph demo: sessile drop, R = {args.radius} h ({placed.n_fluid} fluid, {placed.n_wall} wall particles), "
          f"s_ff = {args.s_ff:g}, s_sf = {args.s_sf:g}, Bo = 1, {args.wall} wall, {total} steps on {args.nprocs} rank(s); "
          f"output in {args.out}/")
    t0 = time.perf_counter()
    run = run_deck(find_deck("sessile_drop.lmp"), args.out, variables=variables, nprocs=args.nprocs,
                   total_steps=total, progress=True)
    wall_s = time.perf_counter() - t0
    result = measure_sessile(args.out / f"demo.s{args.s_sf:g}.dump", args.out / "contact_angle.png")
    window, paper = reference_values(args.s_ff, args.s_sf)
    result.update(s_sf=args.s_sf, radius=args.radius, wall=args.wall, steps=total, wall_seconds=wall_s,
                  nprocs=args.nprocs, paper_theta=paper, calibrated_theta_window=window, s_ff=args.s_ff,
                  calibrated_sigma=sigma, log=str(run.log))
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
          f"planar slab, docs/calibration.md; paper: {PAPER.sigma} at s_ff = {PAPER.s_ff:g})")
    print(f"  fluid below the wall top        {result['leaked']}")
    print(f"  run time                        {wall_s:.1f} s")
    print(f"  picture                         {args.out / 'contact_angle.png'}")
    return 0


if __name__ == "__main__":
    from .errors import report_errors

    sys.exit(report_errors(main))
