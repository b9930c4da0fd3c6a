"""Do the paper's 40 and 25 degree angles exist in the calibrated model without fluid inside the wall?

    pfsph campaign low-angles smoke|laptop

The paper's prewetted runs (section 5) use theta0 = 25 and 40 deg.  With the calibrated model
(s_ff = 0.078, ``constant wall 39.2``) the plain lattice wall lets fluid into the hollows of its top
layer above s_sf = 0.06 and reaches no stationary angle below about 60 deg
(docs/calibration.md sections 4.4-4.5).  This driver measures theta0(s_sf) on other walls,
each s_sf held until stationary (``contact_angle.STATIONARY``), with the advancing (increasing
s_sf) and the receding (decreasing s_sf) branch, and counts the fluid below the top wall layer
in every frame:

* ``plain``: the column lattice of the fluid's density (spacing 0.294 h), the reference;
* ``fine``: a lattice of twice the number density and half the mass (spacing 0.233 h), the same mass
  density, so the fluid's summation density and the wall's constant 39.2 are unchanged.  F_ij acts per
  pair, so at equal s_sf the fine wall attracts twice as strongly: its s_sf axis is compared with
  the plain wall's at ``s_sf * n_wall / n_fluid`` (column ``s_sf_equiv``);
* ``amorphous``: a random slab relaxed to a minimum particle distance (no lattice hollows);
* ``repulsion``: the plain lattice with the pair style's short-range fluid-wall repulsion;
* ``summed``: the paper's literal wall, whose density is summed like the fluid's (the paper's
  s_ff = 0.05 and its slab sigma, and the calibrated s_ff): the hypothesis that the paper's low
  angles come from a wall that takes fluid in, quantified by the leak counts at each angle.

One row per (case, s_sf) goes to the size's table (laptop: ``results/calibration/low_angles.csv``),
measured as in :mod:`pfsph.calibration.contact_angle` (cap fit and the paper's four sections over the
second half of each stage, drift first to last quarter, leaks).
"""

from __future__ import annotations

from pfsph.calibration import contact_angle as ca
from pfsph.params import NUMBER_DENSITY, PAPER_LITERAL

SIZES = ("smoke", "laptop")
DECKS = ca.DECKS

HELD = {**ca.STATIONARY, **ca.CALIBRATED_VARS}
FINE = {"wall_density": 2 * NUMBER_DENSITY, "wall_mass": 0.5}
REP = {"rep": 10, "rrep": 0.25}
FINE_UP = "0.025 0.03 0.0325 0.035 0.0375 0.04 0.045"  # literal: the fine wall's own s_sf sweep
#: the paper's s_ff = 0.05 with its slab sigma (0.131) choosing g for Bo = 1, the summed wall
PAPER_SUMMED = {"wall": "summed", "s": PAPER_LITERAL.s_ff, "sigma": PAPER_LITERAL.sigma, **ca.STATIONARY}

R2 = (2.0, 12.0, 1.0)
R25 = (2.5, 14.0, 1.0)

CASES = {
    # a finer lattice of equal mass density: s_sf 0.025-0.045 is 0.05-0.09 of the plain wall's adhesion,
    # across the band 0.06-0.078 where the mean-field Young equation puts 60 deg to complete wetting
    "R2-fine-up": (R2, {"wall": "constant", "slist": FINE_UP, **FINE, **HELD}),
    # receding from the last tight stage of R2-fine-up (0.0375: fluid in the top-layer hollows only)
    "R2-fine-down": (R2, {"wall": "constant", "slist": "0.0375 0.035 0.0325 0.03 0.025", **FINE, **HELD}),  # literal: a sweep
    "R2.5-fine-up": (R25, {"wall": "constant", "slist": "0.025 0.03 0.035 0.0375 0.04", **FINE, **HELD}),  # literal: a sweep
    # the paper's literal wall at its own s_ff, up to the paper's 40 and 25 deg s_sf (0.04, 0.05)
    "R2-summed-paper-up": (R2, {"slist": "0.01 0.02 0.03 0.04 0.05", **PAPER_SUMMED}),
    "R2-summed-paper-down": (R2, {"slist": "0.05 0.04 0.03 0.02 0.01", **PAPER_SUMMED}),
    "R2.5-summed-paper-up": (R25, {"slist": "0.01 0.02 0.03 0.04 0.05", **PAPER_SUMMED}),
    # the over-dense wall 41 (P_wall = +2.2, tight up to 0.12): 60 deg at s_sf = 0.10 and a film at 0.12
    # (docs/calibration.md 4.4); does any angle lie in between?
    "R2-const41-up-gap": (R2, {"wall": "constant", "rhowall": 41.0, "slist": "0.10 0.105 0.11 0.115 0.12", **HELD}),
    # the plain lattice with the pair style's short-range fluid-wall repulsion (F0 = 10, rc = 0.25 h:
    # closes the top-layer hollows, docs/model.md section 6), through the s_sf where the plain wall leaks
    "R2-rep10-up": (R2, {"wall": "constant", "slist": "0.06 0.07 0.08 0.09 0.10 0.11 0.12", **REP, **HELD}),
    "R2-rep10-down": (R2, {"wall": "constant", "slist": "0.12 0.11 0.10 0.09 0.08 0.07 0.06", **REP, **HELD}),
    "R2.5-rep10-up": (R25, {"wall": "constant", "slist": "0.06 0.07 0.08 0.09 0.10 0.11 0.12", **REP, **HELD}),
    # an amorphous wall relaxed to a nearest distance of 0.85 spacings (no lattice hollows; pfsph.scene.flat_wall)
    "R2-amorphous-up": (R2, {"wall": "constant", "slist": "0.06 0.07 0.08 0.09 0.10", "wall_placement": "amorphous",
                             **HELD}),
    # the summed wall with the calibrated s_ff
    "R2-summed-cal-up": (R2, {"wall": "summed", "slist": "0.01 0.02 0.04 0.06", **HELD}),
}


#: CI: the fine wall and the repulsive wall, a small drop through two stages, briefly (the chain, not the angle)
SMOKE = {
    "R1.5-fine-up-smoke": ((1.5, 8.0, 1.0), {"wall": "constant", "slist": "0.03 0.04", **FINE, **ca.CALIBRATED_VARS,
                                            **ca.SMOKE_STAGES}),
    "R1.5-rep10-up-smoke": ((1.5, 8.0, 1.0), {"wall": "constant", "slist": "0.06 0.08", **REP, **ca.CALIBRATED_VARS,
                                             **ca.SMOKE_STAGES}),
}


def cases(size: str) -> dict:
    return {name: ca.setup(spec) for name, spec in (SMOKE if size == "smoke" else CASES).items()}


def run_case(size: str, name: str, work, table) -> None:
    ca.run_stages(name, (SMOKE if size == "smoke" else CASES)[name], work, table)
