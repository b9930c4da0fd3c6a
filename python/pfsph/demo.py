"""The newcomer's demo: a free drop relaxing under its own surface tension.

    python -m pfsph.demo [--radius 2.5] [--steps 3000] [--np 1] [--out demo-output]

Runs ``inputs/surface_tension.lmp`` (the paper's section 3.1 set-up: a drop in
zero gravity, s_ff = 0.05), then measures from its dumps the drop radius, the
Laplace pressure (virial pressure of eq. 25 inside r_v = R - h) and the
Young-Laplace surface tension sigma = R dP / 2, and draws the drop.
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


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pfsph.demo", description=__doc__.split("\n\n")[0])
    parser.add_argument("--radius", type=float, default=2.5, help="drop radius in h (default 2.5)")
    parser.add_argument("--steps", type=int, default=3000, help="time steps (default 3000)")
    parser.add_argument("--s", type=float, default=0.05, help="fluid-fluid strength s_ff (default 0.05)")
    parser.add_argument("--np", dest="nprocs", type=int, default=1, help="MPI ranks (default 1)")
    parser.add_argument("--out", type=Path, default=Path("demo-output"), help="output folder")
    args = parser.parse_args(argv)
    if args.radius < 1.5:
        parser.error(f"--radius {args.radius} h is too small: r_v = R - h must hold particles")
    if args.steps < 200:
        parser.error(f"--steps {args.steps} is too few to relax the drop")

    deck = find_deck("surface_tension.lmp")
    every = max(args.steps // 10, 1)
    print(f"pfsph demo: free drop, R = {args.radius} h, s_ff = {args.s}, {args.steps} steps "
          f"on {args.nprocs} rank(s); output in {args.out}/")
    t0 = time.perf_counter()
    run = run_deck(deck, args.out, nprocs=args.nprocs, total_steps=args.steps, progress=True,
                   variables={"R": args.radius, "s": args.s, "steps": args.steps, "every": every,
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


if __name__ == "__main__":
    sys.exit(main())
