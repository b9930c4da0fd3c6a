"""The model's numbers, in one place: the paper's printed parameters, the parameter sets the decks run,
the calibration results and the s_sf <-> theta0 table.

Everything else imports from here: the scene builders, the analyses, the demo,
the calibration drivers, the docs scripts, and the input decks, which read the
LAMMPS include files written from this module (``inputs/params_calibrated.lmp``,
``inputs/params_paper.lmp``; ``python -m pfsph.params --write`` rewrites them and
``tests/toolkit/test_params.py`` fails when they are out of date).  A user who
recalibrates edits this file and runs that command.

Units: the model's, h = m = 1 (docs/model.md section 1).

Sources
-------
* :data:`PAPER`: Kordilla, Tartakovsky & Geyer (2013), sections 2-4, as printed.
* :data:`CALIBRATED`, :data:`SLAB_SIGMA`, :data:`CALIBRATED_THETA`,
  :data:`S_SF_FOR_PAPER_THETA`: docs/calibration.md, from the rows of
  ``results/calibration/*.csv`` (``tests/toolkit/test_params.py`` checks them against the CSVs).
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .eos import VanDerWaals, vdw_zero_pressure_scale
from .errors import ParameterError, check_positive

#: Number density of the paper, particles per h^3 (= mass density, m = 1).
NUMBER_DENSITY = 39.2
#: Kernel support h in model units (the pair cutoff).
H = 1.0
#: LAMMPS atom types of every pfsph scene and deck.
FLUID_TYPE = 1
WALL_TYPE = 2


def spacing(density: float = NUMBER_DENSITY) -> float:
    """Mean particle spacing ``a = n**(-1/3)`` (h) at number density ``density`` (1/h^3)."""
    n = check_positive("density", density)
    return n ** (-1.0 / 3.0)


@dataclass(frozen=True)
class PaperValues:
    """The paper's printed parameters (sections 2-4), as printed, including those that do not work.

    docs/model.md says which of them the package can use as they are and why the others deviate.
    """

    number_density: float = NUMBER_DENSITY
    kernel_constant: float = 81.0 / (359.0 * math.pi)  # printed; the exact normalisation is 9/(40 pi)
    eos_kT: float = 1.6
    eos_a: float = 3.0
    eos_b: float = 1.0 / 3.0
    cohesion_A: float = 2.0
    cohesion_B: float = -1.0
    cohesion_h1: float = 0.8
    cohesion_h2: float = 1.0
    s_ff: float = 0.05
    #: surface tension the paper reports at s_ff = 0.05 (section 3.1)
    sigma: float = 0.25
    #: static contact angles of Fig. 5 by s_sf, degrees (section 3.2)
    theta: dict = field(default_factory=lambda: {0.01: 110.0, 0.02: 80.0, 0.03: 60.0, 0.04: 40.0, 0.05: 25.0})
    #: gravity of the critical-drop runs (section 4.1) and of the sliding drops (section 4.2)
    g_critical: float = 0.000164
    g_sliding: float = 0.0001139
    viscosities: tuple = (0.01, 0.03, 0.1)
    #: the sliding-drop domain, h (section 4.2)
    domain: tuple = (128.0, 64.0, 16.0)


PAPER = PaperValues()

#: kernel of eq. 5: the constant that normalises it (the package uses this one)
KERNEL_CONSTANT = 9.0 / (40.0 * math.pi)

#: vdW density scale S that puts rho = 39.2 on the liquid zero-pressure root of the paper's
#: kT, a, b (docs/model.md section 3); the decks print it to 4 decimals
VDW_SCALE = round(vdw_zero_pressure_scale(PAPER.eos_kT, PAPER.eos_a, PAPER.eos_b, NUMBER_DENSITY), 4)


@dataclass(frozen=True)
class ModelSet:
    """One complete set of model parameters, as a deck runs it.

    Parameters
    ----------
    name : str
        ``calibrated`` or ``paper``; the deck include file is ``inputs/params_<name>.lmp``.
    s_ff : float
        Fluid-fluid interaction strength of eq. 15.
    sigma : float
        Surface tension this set has (planar slab), used to choose g for a Bond number.
    wall : {"constant", "summed"}
        Wall density: held at ``wall_density`` (calibrated) or summed by eq. 16 (the paper).
    cohesion : {"shared", "each"}
        Normalisation of W1, W2 in eq. 15 (docs/model.md section 4).
    """

    name: str
    s_ff: float
    sigma: float
    wall: str
    cohesion: str = "shared"
    number_density: float = NUMBER_DENSITY
    wall_density: float = NUMBER_DENSITY
    eos_kT: float = PAPER.eos_kT
    eos_a: float = PAPER.eos_a
    eos_b: float = PAPER.eos_b
    vdw_scale: float = VDW_SCALE
    note: str = ""

    @property
    def eos(self) -> VanDerWaals:
        return VanDerWaals(self.eos_kT, self.eos_a, self.eos_b, self.vdw_scale)

    def lammps_variables(self) -> dict:
        """The deck variables of this set, name -> (value, comment)."""
        return {
            "s": (f"{self.s_ff:g}", "fluid-fluid strength s_ff of eq. 15"),
            "sigma": (f"{self.sigma:g}", "surface tension of this set (planar slab): g from the Bond number"),
            "cohesion": (self.cohesion, "normalisation of W1, W2 in eq. 15 (docs/model.md)"),
            "rho0": (f"{self.number_density:g}", "number density = mean mass density, per h^3"),
            "kT": (f"{self.eos_kT:g}", "vdW EOS eq. 17"),
            "avdw": (f"{self.eos_a:g}", "vdW EOS eq. 17"),
            "bvdw": (f"{self.eos_b:.10f}", "vdW EOS eq. 17"),
            "scale": (f"{self.vdw_scale:g}", "vdW density scale S: liquid zero-pressure root at rho0"),
            "wall": (self.wall, "wall density: constant (rho = rhowall) or summed (eq. 16)"),
            "rhowall": (f"{self.wall_density:g}", "wall density with wall = constant"),
        }


#: The set the docs recommend and every deck defaults to (docs/calibration.md): sigma = 0.25 at s_ff = 0.078,
#: a constant-density wall that keeps the fluid out.
CALIBRATED = ModelSet("calibrated", s_ff=0.078, sigma=0.25, wall="constant",
                      note="docs/calibration.md: planar slab sigma = 0.253 +- 0.003 at s_ff = 0.078")
#: The paper's printed s_ff and summed wall; sigma is what this model measures there (0.131, not the printed 0.25).
#: The vdW scale is the one deviation that cannot be avoided (the unscaled EOS is singular at rho = 39.2).
PAPER_LITERAL = ModelSet("paper", s_ff=PAPER.s_ff, sigma=0.131, wall="summed",
                         note="the paper's s_ff and wall; sigma measured here (planar slab, docs/calibration.md)")
MODEL_SETS = {m.name: m for m in (CALIBRATED, PAPER_LITERAL)}

#: Surface tension of the planar slab by s_ff (cohesion shared, vdW scale S; docs/calibration.md section 3,
#: results/calibration/sigma_slab.csv)
SLAB_SIGMA = {0.035: 0.008, 0.05: 0.131, 0.07: 0.217, 0.078: 0.25, 0.095: 0.325}

#: Static contact angles of the calibrated set (s_ff = 0.078, R = 2 h, constant wall, Bo = 1;
#: docs/calibration.md section 4.5): (advancing, receding) cap-fit angles of drops held until stationary, degrees
CALIBRATED_THETA = {0.005: (116.5, 110.5), 0.01: (113.9, 106.8), 0.02: (103.8, 96.7), 0.03: (93.0, 77.2),
                    0.04: (82.7, 68.7), 0.05: (72.7, 65.3), 0.06: (65.8, 62.8)}
#: The s_sf of the calibrated set that stands for each of the paper's angles (window centre), degrees -> s_sf.
#: 40 and 25 deg are not reached by a wall that keeps the fluid out (docs/calibration.md section 4.4).
S_SF_FOR_PAPER_THETA = {110.0: 0.01, 80.0: 0.035, 60.0: 0.06}


def model_set(name: str) -> ModelSet:
    """The parameter set called ``name`` (``calibrated`` or ``paper``)."""
    try:
        return MODEL_SETS[name]
    except KeyError:
        raise ParameterError(f"unknown parameter set {name!r}; choose one of {sorted(MODEL_SETS)}") from None


def slab_sigma(s_ff: float):
    """Calibrated planar-slab surface tension at ``s_ff``, or None where it was not measured."""
    return SLAB_SIGMA.get(round(float(s_ff), 4))


def s_sf_for_theta(theta_deg: float) -> float:
    """The calibrated s_sf that stands for the paper's static angle ``theta_deg`` (110, 80 or 60 degrees).

    Raises
    ------
    ParameterError
        For an angle the calibrated model does not reach with a tight wall (40, 25 deg) or that the paper
        does not use.
    """
    key = float(theta_deg)
    if key in S_SF_FOR_PAPER_THETA:
        return S_SF_FOR_PAPER_THETA[key]
    raise ParameterError(
        f"no calibrated s_sf for theta0 = {theta_deg!r} deg: the calibrated set maps "
        f"{sorted(S_SF_FOR_PAPER_THETA, reverse=True)} deg (40 and 25 deg are not reached with a wall that "
        "keeps the fluid out, docs/calibration.md)")


def theta_for_s_sf(s_sf: float):
    """The paper's angle that a calibrated ``s_sf`` stands for, or None."""
    for theta, s in S_SF_FOR_PAPER_THETA.items():
        if math.isclose(s, float(s_sf), rel_tol=0, abs_tol=1e-9):
            return theta
    return None


def lammps_include(model: ModelSet) -> str:
    """Text of the LAMMPS include file of ``model`` (``inputs/params_<name>.lmp``)."""
    lines = [
        f"# pfsph model parameters: the '{model.name}' set ({model.note}).",
        "# Written by `python -m pfsph.params --write` from python/pfsph/params.py; edit that file, not this one.",
        "# `index` variables: a -var NAME VALUE on the command line wins over these defaults.",
    ]
    for name, (value, comment) in model.lammps_variables().items():
        lines.append(f"variable {name:9s}index {value:12s} # {comment}")
    lines += [
        f"# s_ff and sigma of this set belong to cohesion {model.cohesion}: the other normalisation gives another",
        "# surface tension and other contact angles, which without this warning go unnoticed (docs/stability.md)",
        f'if "${{cohesion}} != {model.cohesion}" then &',
        f"  \"print 'WARNING: cohesion ${{cohesion}} with the {model.name} set, whose s_ff = {model.s_ff:g} and "
        f"sigma = {model.sigma:g} belong to cohesion {model.cohesion}: sigma and the contact angles differ "
        "(docs/stability.md)'\"",
    ]
    return "\n".join(lines) + "\n"


def main(argv=None, prog="python -m pfsph.params") -> int:
    """Print the parameter sets as JSON, or write the deck include files (``--write DIR``)."""
    parser = argparse.ArgumentParser(prog=prog,
                                     description="print the model's parameter sets, or write the deck include files")
    parser.add_argument("--write", type=Path, nargs="?", const=Path("inputs"), metavar="DIR",
                        help="write params_<set>.lmp for every set into DIR (default inputs/)")
    args = parser.parse_args(argv)
    if args.write:
        for model in MODEL_SETS.values():
            path = args.write / f"params_{model.name}.lmp"
            path.write_text(lammps_include(model), encoding="utf-8")
            print(f"wrote {path}")
        return 0
    import json

    print(json.dumps({"paper": asdict(PAPER), **{k: asdict(v) for k, v in MODEL_SETS.items()},
                      "slab_sigma": SLAB_SIGMA, "s_sf_for_paper_theta": S_SF_FOR_PAPER_THETA},
                     indent=2, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
