"""The command-line options of the scene builders: what ``pfsph scene`` takes, declared once.

The ``pfsph`` command (:mod:`pfsph.cli`) builds its ``scene`` subcommands with these; the workflow
(:mod:`pfsph.workflow`) checks a campaign's scene options against :func:`droplet_option_names`, the
options of ``pfsph scene droplet``, which its rules call.  Every option that feeds a builder's
parameter takes its default from the builder's signature (:mod:`pfsph.options`).
"""

import argparse

from ..options import option


def add_outputs(p, out_help="data file to write (a .json with metadata goes beside it)"):
    p.add_argument("--out", required=True, help=out_help)
    p.add_argument("--json", help="write the summary here instead of printing it")


def add_wall_options(p, builder, box_required):
    g = p.add_argument_group("wall")
    g.add_argument("--box", type=float, nargs=2, metavar=("LX", "LY"), required=box_required,
                   help="periodic box lengths in x and y, h (the paper: 32 32 or 128 64)")
    option(g, "--lz", type=float, feeds=f"scene:{builder}:lz",
           help="box height, h (with a drop: at least h above the drop's top)")
    option(g, "--thickness", "--wall-thickness", type=float, feeds=f"scene:{builder}:thickness",
           help="wall depth below its surface (its lowest point, if rough), h; at least h")
    option(g, "--prewet", type=float, metavar="T", feeds="scene:prewet:thickness",
           help="cover the wall with a fluid film of thickness T, h (the paper: 0.3-0.5)")
    option(g, "--film-placement", choices=["lattice", "random"], feeds="scene:prewet:placement",
           help="the film's particles, with --prewet: layers on the wall's grid (runnable), or random x, y "
                "(for synthetic analyses: LAMMPS refuses its density peaks)")
    option(g, "--wall-density", type=float, metavar="N", feeds=f"scene:{builder}:density",
           help="number density of the wall alone, per h^3 (default: --density)")
    option(g, "--wall-mass", type=float, metavar="M", feeds=f"scene:{builder}:mass",
           help="mass of a wall particle (the data file's Masses of type 2)")
    g.add_argument("--wall-refine", type=float, metavar="K",
                   help="a wall K times as dense as the fluid with particles of mass 1/K: the fluid's mass "
                        "density on a finer lattice (instead of --wall-density and --wall-mass)")
    option(g, "--wall-seed", type=int, feeds="scene:rough_wall:seed",
           help="seed of the rough wall's spectral synthesis, or of a random or amorphous flat wall")


def add_flat_options(p):
    g = p.add_argument_group("flat wall")
    option(g, "--wall-placement", choices=["lattice", "random", "amorphous"], feeds="scene:flat_wall:placement",
           help="columns on a grid; random positions (not relaxed); or random positions relaxed to a nearest "
                "distance (--wall-min-distance) under a top layer in the plane of the wall's top")
    option(g, "--wall-min-distance", type=float, metavar="D", feeds="scene:flat_wall:min_distance",
           help="nearest distance of two particles of the amorphous wall, h (default 0.85 particle spacings)")


def add_rough_options(p, required):
    g = p.add_argument_group("rough wall (self-affine, by spectral synthesis)")
    option(g, "--hurst", type=float, required=required, feeds="scene:rough_wall:hurst",
           help="Hurst exponent zeta in (0, 1) (the paper: 0.25, 0.5, 0.75)")
    option(g, "--rms", type=float, required=required, feeds="scene:rough_wall:rms", help="rms height, h")
    option(g, "--lambda-min", type=float, feeds="scene:rough_wall:lambda_min",
           help="short cut-off wavelength, h (default 4 particle spacings, about 1.2 h)")
    option(g, "--lambda-max", type=float, feeds="scene:rough_wall:lambda_max",
           help="long cut-off wavelength, h (default min(LX, LY))")
    option(g, "--wall-depth", type=float, metavar="D", feeds="scene:rough_wall:depth",
           help="keep only the wall within D h of where fluid can be: 1 for a constant-density wall "
                "(the calibrated set), 2 for a summed one (the paper's)")
    g.add_argument("--full-wall", action="store_true", default=None,
                   help="fill every column down to --thickness below the lowest point (instead of --wall-depth)")


def add_droplet_options(p):
    """The options of ``pfsph scene droplet``: the drop, the wall under it, the outputs."""
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--radius", type=float, help="drop radius R, h")
    g.add_argument("--particles", type=int, help="number of drop particles (the radius follows from the density)")
    option(p, "--placement", choices=["random", "lattice"], feeds="scene:droplet:placement",
           help="random positions, the paper's start, which must be relaxed first (relax-deck): their local "
                "densities exceed the van der Waals EOS singularity; or an fcc lattice cut to the sphere")
    option(p, "--seed", type=int, feeds="scene:droplet:seed", help="seed of the random drop and of the film")
    option(p, "--density", type=float, feeds="scene:droplet:density",
           help="number density n of drop, wall and film, per h^3")
    p.add_argument("--wall", choices=["flat", "rough", "none"], default="flat",
                   help="the wall under the drop (default flat); none: the bare drop in its own box")
    option(p, "--gap", type=float, feeds="scene:place_droplet:gap",
           help="height of the drop above its resting position on the wall, h")
    add_wall_options(p, "flat_wall", box_required=False)
    add_flat_options(p)
    add_rough_options(p, required=False)
    add_outputs(p)


def droplet_option_names() -> set:
    """The option names (``dest``) of ``pfsph scene droplet``."""
    parser = argparse.ArgumentParser(add_help=False)
    add_droplet_options(parser)
    return {a.dest for a in parser._actions if a.option_strings}
