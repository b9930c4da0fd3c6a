"""Throughput benchmark: pfsph against LAMMPS's own SPH and many-body DPD styles.

All models run the same configuration in the same invocation (machines are
noisy, so only ratios measured together mean something): an fcc lattice at
number density 39.2 per h^3 (16,384 particles by default), cutoff h = 1,
skin 0.1, periodic box, 300 steps, fixed time step, on 1 and 2 MPI ranks.

    python -m pfsph.bench [--cells 16] [--steps 300] [--ranks 1 2] [--json out.json]

Prints particle-steps per second of each model and the ratio of pfsph to each
baseline at equal ranks.  Nothing is asserted: this is a measurement.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import tempfile
from pathlib import Path

from .plugin import lammps_environment
from .run import lmp_command

NUMBER_DENSITY = 39.2  # particles per h^3, as in the paper
FCC_ATOMS_PER_CELL = 4

COMMON = """units lj
atom_style {atom_style}
boundary p p p
lattice fcc {density}
region box block 0 {cells} 0 {cells} 0 {cells}
create_box 1 box
create_atoms 1 box
mass 1 1.0
neighbor 0.1 bin
neigh_modify every 1 delay 0 check yes
comm_modify vel yes
"""

# pfsph: full model (summation density + vdW EOS, pressure, viscosity, cohesion)
PFSPH = """velocity all create 0.01 4928 loop geom
pair_style pfsph 1.0 cohesion shared
pair_coeff 1 1 0.05 0.1
fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scale 16.9975
fix nve all nve
timestep 0.005
"""

# LAMMPS SPH: summation density + Tait EOS + Morris viscosity
SPH_TAIT = """set group all sph/rho 39.2
velocity all create 0.01 4928 loop geom
pair_style hybrid/overlay sph/rhosum 1 sph/taitwater/morris
pair_coeff 1 1 sph/rhosum 1.0
pair_coeff 1 1 sph/taitwater/morris 39.2 1.0 0.1 1.0
fix integrate all sph
timestep 0.005
"""

# LAMMPS many-body DPD: density + mDPD forces (cutoff 1, density cutoff 0.75)
MDPD = """velocity all create 0.01 4928 loop geom
pair_style hybrid/overlay mdpd/rhosum mdpd 1.0 1.0 9872598
pair_coeff 1 1 mdpd/rhosum 0.75
pair_coeff 1 1 mdpd -40 25 18.0 1.0 0.75
fix integrate all mvv/dpd
timestep 0.005
"""

MODELS = {
    "pfsph": ("atomic", PFSPH),
    "sph/taitwater/morris": ("sph", SPH_TAIT),
    "mdpd": ("mdpd", MDPD),
}

LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def build_deck(model: str, cells: int, steps: int) -> str:
    """LAMMPS input for one model on the shared benchmark configuration."""
    atom_style, body = MODELS[model]
    return (
        COMMON.format(atom_style=atom_style, density=NUMBER_DENSITY, cells=cells)
        + body
        + "thermo 100\n"
        + f"run {steps}\n"
    )


def run_model(model: str, cells: int, steps: int, ranks: int, workdir: Path) -> dict:
    """Run one model and return its loop time and particle-steps per second."""
    deck = workdir / f"in.{model.replace('/', '_')}.{ranks}"
    deck.write_text(build_deck(model, cells, steps))
    cmd = lmp_command(ranks) + ["-in", str(deck), "-log", "none", "-nocite"]
    proc = subprocess.run(
        cmd, cwd=workdir, env=lammps_environment(), capture_output=True, text=True, timeout=1800
    )
    match = LOOP_RE.search(proc.stdout)
    if proc.returncode != 0 or match is None:
        tail = "\n".join((proc.stdout + proc.stderr).splitlines()[-15:])
        raise RuntimeError(f"benchmark run of {model} on {ranks} ranks failed:\n{tail}")
    seconds, _, nsteps, natoms = (float(g) for g in match.groups())
    return {
        "model": model,
        "ranks": ranks,
        "atoms": int(natoms),
        "steps": int(nsteps),
        "seconds": seconds,
        "particle_steps_per_s": natoms * nsteps / seconds,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m pfsph.bench", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("--cells", type=int, default=16, help="fcc cells per side (16 -> 16,384 particles)")
    parser.add_argument("--steps", type=int, default=300, help="time steps per run")
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2], help="MPI rank counts")
    parser.add_argument("--models", nargs="+", default=list(MODELS), choices=list(MODELS))
    parser.add_argument("--json", type=Path, help="also write the results here")
    args = parser.parse_args(argv)
    if args.cells < 3 or args.steps < 1 or min(args.ranks) < 1:
        parser.error("need --cells >= 3, --steps >= 1 and ranks >= 1")

    natoms = FCC_ATOMS_PER_CELL * args.cells**3
    print(f"pfsph benchmark: {natoms} particles (fcc, n = {NUMBER_DENSITY}/h^3), "
          f"cutoff 1 h, skin 0.1 h, {args.steps} steps")
    results = []
    with tempfile.TemporaryDirectory(prefix="pfsph-bench-") as tmp:
        for ranks in args.ranks:
            for model in args.models:
                res = run_model(model, args.cells, args.steps, ranks, Path(tmp))
                results.append(res)
                print(f"  {model:22s} {ranks} rank(s): {res['seconds']:8.2f} s  "
                      f"{res['particle_steps_per_s'] / 1e3:8.1f} k particle-steps/s", flush=True)

    print("\n| model | ranks | k particle-steps/s | pfsph / model |")
    print("|---|---|---|---|")
    for res in results:
        ref = next(r for r in results if r["ranks"] == res["ranks"] and r["model"] == "pfsph") \
            if "pfsph" in args.models else None
        ratio = f"{ref['particle_steps_per_s'] / res['particle_steps_per_s']:.2f}" if ref else "-"
        print(f"| {res['model']} | {res['ranks']} | {res['particle_steps_per_s'] / 1e3:.1f} | {ratio} |")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
