"""Speed against accuracy from the committed results tables: which runs form a sequence, what each
sequence says (pfsph.convergence), the charts and ``results/convergence/summary.csv``.

    pfsph plot convergence [--results results] [--out results/convergence]

Everything is read from CSV rows of ``results/`` (never from runs), so the charts are redrawn in
seconds without LAMMPS (``make figures``).  A sequence is a set of runs of one quantity that differ
in one knob:

* ``R`` (resolution; ``h = 1/R``, R the drop radius in kernel supports h): free drops of the Laplace
  test (``calibration/sigma.csv``, equilibrated series), sessile drops held until stationary at Bo = 1
  (``calibration/contact_angle.csv``, cases ``R*-const-t1-{up,down}-st2-sff0.078`` and the landings
  ``R*-const-t1-land-st2-sff0.078``); g is set for Bo = 1 at every R, so the physics is the same and
  only the resolution changes;
* ``hold`` (the longest a stage may run, hold x maxchunks steps, with its stationarity tolerance):
  the same case with short and long stages, where both went through the same s_sf before;
* ``wall_thickness``: 1 h and 2 h walls, where both went through the same s_sf before;
* ``equil``: the equilibration of the free drops (1000 and 4000 steps at mu = 30);
* the tables ``convergence/theta0_<size>.csv`` of the sequence campaign :mod:`pfsph.calibration.convergence`
  (one-stage landings in R and in hold length; not the smoke size);
* ``R_fixed_bo``: the inclined campaigns' size ``resolution`` (``inclined/critical_resolution.csv``,
  ``inclined/sliding_resolution.csv``), R at fixed Bo and Bo' (g ~ R^-2, stage lengths ~ R^2).

Quantities: ``sigma_laplace`` (sigma = R dP/2 inside r_v = R - 1.5 h), ``theta_advancing`` (cap-fit angle
of the stages of an increasing s_sf list), ``theta_receding`` (the stages after the first of a
decreasing list) and ``theta_landing`` (the first stage of a decreasing list, where the drop lands
and spreads, and the single-stage landing cases); ``ca_sliding`` (Ca at the velocity plateau),
``critical_theta_min``, ``critical_theta_max`` and ``critical_bo_prime`` (at the onset of sliding).

Cost.  The committed wall times were measured on a shared 2-core machine whose load went from 2 to 6
jobs: the same 9694-particle sessile scene ran at 40 steps/s in one case and 153 steps/s in another.
Costs that differ by that much for the same work would put the Pareto front wherever the load was
low, so the charts use the work of a run -- its fluid particle-steps, the measure of
:mod:`pfsph.workflow`'s cost model (all particle-steps on a summed wall, whose wall-wall pairs are
computed) -- converted to core-seconds at the best throughput measured among the runs of its kind
(free drops; sessile drops on a constant wall; on a summed wall): core-seconds on an unloaded core.
The measured core-seconds are in the summary too.
The work of a sessile-drop stage is that of its case up to the end of the stage (``stage_end_step``;
for fixed-length stages ``steps_case - (stages after it) x hold``): what the run paid to produce that
number, its earlier stages included.

The error of a run is the bound :func:`pfsph.convergence.error_bounds` gives against the Richardson
estimate where the sequence is in the asymptotic range, else against its finest run (whose own error
is then the last change).  Quantities for which ``results/`` holds no sequence are listed in
:data:`MISSING` and written to the summary with the reason.
"""

from __future__ import annotations

import csv
import math
import re
import textwrap
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .campaign import ResultsTable
from .convergence import Extrapolation, error_bounds, extrapolate, fixed_reference, pareto_front, recommend
from .errors import MissingFileError
from .params import CALIBRATED, PAPER

#: quantity -> title, unit (printed), relative error?, tolerances of the recommendations
QUANTITIES = {
    "sigma_laplace": ("sigma, Laplace test (drop virial inside r_v = R - 1.5 h)", "", True, (0.10, 0.05)),
    "theta_advancing": ("theta0, advancing branch (cap fit)", "deg", False, (5.0, 2.0)),
    "theta_receding": ("theta0, receding branch (cap fit)", "deg", False, (5.0, 2.0)),
    "theta_landing": ("theta0 of the landing drop (first stage, cap fit)", "deg", False, (5.0, 2.0)),
    "ca_sliding": ("Ca = mu v / sigma of the sliding drop at its plateau", "", True, (0.10, 0.05)),
    "critical_theta_min": ("theta_min of the critical drop at its onset of sliding", "deg", False, (5.0, 2.0)),
    "critical_theta_max": ("theta_max of the critical drop at its onset of sliding", "deg", False, (5.0, 2.0)),
    "critical_bo_prime": ("Bo' (eq. 27) of the critical drop at its onset of sliding", "", True, (0.10, 0.05)),
}
#: knob -> axis title, format of one setting
KNOBS = {
    "R": ("resolution R/h", "R = {:g} h"),
    "R_slab": ("resolution R/h, against the planar slab", "R = {:g} h"),
    "hold": ("stage length (hold x chunks) and stationarity test", "{}"),
    "wall_thickness": ("wall thickness", "wall {:g} h"),
    "equil": ("equilibration of the free drop", "equil {:g} steps"),
    "R_fixed_bo": ("resolution R/h at fixed Bo, Bo' (g ~ R^-2, stages ~ R^2)", "R = {:g} h"),
}
#: the calibration's default setting of each quantity (marked in the charts): the free drop of the deck
#: inputs/surface_tension.lmp and of `pfsph demo --free-drop` (R = 2.5 h, equilibrated 1000 steps); the sessile
#: drop of the calibrated angles pfsph.params.CALIBRATED_THETA and of `pfsph demo` (R = 2 h), held as
#: docs/calibration.md section 4.5 (1000 x <= 12 steps: the hold knob's value 12000) on a 1 h wall
_SESSILE = {"R": 2.0, "hold": 12000.0, "wall_thickness": 1.0}
DEFAULTS = {"sigma_laplace": {"R": 2.5, "R_slab": 2.5, "equil": 1000}, "theta_advancing": _SESSILE,
            "theta_receding": _SESSILE, "theta_landing": _SESSILE,
            # the laptop campaigns' drops (config/config.yaml): sliding R = 2 h; critical R = 2-3 h, the
            # resolution sequence's reference R = 2.5 h
            "ca_sliding": {"R_fixed_bo": 2.0}, "critical_theta_min": {"R_fixed_bo": 2.5},
            "critical_theta_max": {"R_fixed_bo": 2.5}, "critical_bo_prime": {"R_fixed_bo": 2.5}}
#: the paper's drops (section 4): R_eq = 1.77-5.85 h
PAPER_RADII = (1.77, 5.85)
#: quantities of issue 13 for which results/ holds no sequence yet, and why
MISSING = (
    ("sigma_slab", "one slab size only (5566 particles, 4000 steps per s_ff in calibration/sigma_slab.csv): no "
                   "resolution, box or run-length sequence"),
    ("ca_sliding", "no inclined/sliding_resolution.csv with two radii at a plateau (pfsph campaign inclined "
                   "resolution); the laptop sliding drops are all R = 2 h"),
    ("critical_theta_min", "no inclined/critical_resolution.csv with two radii (pfsph campaign inclined "
                           "resolution); the laptop critical drops share one g, so Bo' changes with R there"),
    ("critical_theta_max", "as critical_theta_min"),
    ("critical_bo_prime", "as critical_theta_min"),
    ("dt_factors", "no convergence run varies the factors of fix pfsph/dt yet (the sessile deck takes them as "
                   "-var cv ca cmu cs; the stability map varies them up to failure)"),
)
#: the stationarity tolerance of the held stages whose rows predate the tol column (pfsph.calibration.contact_angle
#: DEFAULTS: 0.005 h per chunk)
OLD_TOL = 0.005


@dataclass
class Series:
    """One sequence: a quantity measured at several settings of one knob, with the cost of each run."""

    quantity: str
    knob: str
    label: str
    setting: list = field(default_factory=list)
    h: list = field(default_factory=list)
    q: list = field(default_factory=list)
    q_err: list = field(default_factory=list)
    cost: list = field(default_factory=list)
    measured: list = field(default_factory=list)
    work: list = field(default_factory=list)
    names: list = field(default_factory=list)
    point_labels: list = field(default_factory=list)
    note: str = ""
    family: str = ""
    #: an independent reference (value, uncertainty, what it is) instead of the sequence's own
    reference: tuple = ()

    @property
    def title(self) -> str:
        """``family, label`` (the label alone where the series is its own family)."""
        return self.label if self.family in ("", self.label) else f"{self.family}, {self.label}"

    def add(self, setting, h, q, q_err, run, name, label):
        """One run; ``run`` is its :class:`Cost`."""
        self.setting.append(setting)
        self.h.append(h)
        self.q.append(q)
        self.q_err.append(q_err)
        self.cost.append(run.core_s)
        self.measured.append(run.measured_core_s)
        self.work.append(run.work)
        self.names.append(name)
        self.point_labels.append(label)

    def default_index(self):
        value = DEFAULTS.get(self.quantity, {}).get(self.knob)
        for k, s in enumerate(self.setting):
            if value is not None and isinstance(s, (int, float)) and math.isclose(s, value):
                return k
        return None


@dataclass
class SeriesResult:
    """A sequence with its extrapolation, error bounds, Pareto front and recommendations."""

    series: Series
    extrapolation: Extrapolation
    error: np.ndarray
    front: list
    recommended: dict

    @property
    def relative(self) -> bool:
        return QUANTITIES[self.series.quantity][2]


def _f(value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _rows(results: Path, table: str) -> list:
    return [r for r in ResultsTable(results / table).rows() if r.get("status") == "ok"]


@dataclass(frozen=True)
class Cost:
    """What one run (or stage) cost: its work and two prices of it.

    Attributes
    ----------
    work : float
        Particle-steps of the particles whose pairs are computed: the fluid (free drops, constant-density
        walls, whose wall-wall pairs are excluded) or all (summed walls).
    core_s : float
        ``work`` at the best throughput measured among the runs of its kind (core-seconds, unloaded core).
    measured_core_s : float
        Measured wall time times cores (its share up to the end of the stage).
    """

    work: float
    core_s: float
    measured_core_s: float


def _priced(runs):
    """{key: Cost} from {key: (work, measured core-s)}: each kind at its own best throughput."""
    rates = [w / m for w, m in runs.values() if m > 0 and math.isfinite(w / m)]
    best = max(rates) if rates else math.nan
    return {k: Cost(w, w / best, m) for k, (w, m) in runs.items()}


def sigma_series(results: Path) -> list:
    """Laplace-test sequences of calibration/sigma.csv: R (equilibrated drops) and the equilibration length."""
    rows = _rows(results, "calibration/sigma.csv")
    slabs = _rows(results, "calibration/sigma_slab.csv")
    prices = _priced({r["name"]: (_f(r["particles"]) * ((_f(r.get("equil")) if r.get("equil") else 0.0)
                                                         + _f(r["steps"])),
                                  _f(r["wall_s"]) * (_f(r.get("cores")) or 1.0)) for r in rows})
    out = []
    for s_ff in sorted({round(_f(r["s_ff"]), 4) for r in rows}, reverse=True):
        seq = Series("sigma_laplace", "R", f"s_ff = {s_ff:g}",
                     note="equilibrated 1000 steps at mu = 30, measured 2000 steps at mu = 3")
        pat = re.compile(rf"^R([0-9.]+)-shared-lattice-eq30-s{re.escape(f'{s_ff:g}')}$")
        for r in sorted(rows, key=lambda r: _f(r["R_set"])):
            if pat.match(r["name"]) and math.isfinite(_f(r.get("sigma_rv15"))):
                R = _f(r["R_set"])
                seq.add(R, 1.0 / R, _f(r["sigma_rv15"]), _f(r.get("sigma_std_rv15")), prices[r["name"]], r["name"],
                        KNOBS["R"][1].format(R))
        if len(seq.q) >= 2:
            out.append(seq)
            slab = [r for r in slabs if r.get("cohesion") == "shared" and math.isclose(_f(r["s_ff"]), s_ff)]
            if slab:
                ref = Series("sigma_laplace", "R_slab", seq.label, reference=(_f(slab[0]["sigma"]),
                             _f(slab[0]["sigma_sem"]), "planar slab"),
                             note=f"against the planar slab {slab[0]['name']} (calibration/sigma_slab.csv): the "
                                  "accuracy of the Laplace test, not its convergence")
                for k in range(len(seq.q)):
                    ref.add(seq.setting[k], seq.h[k], seq.q[k], seq.q_err[k],
                            Cost(seq.work[k], seq.cost[k], seq.measured[k]), seq.names[k], seq.point_labels[k])
                out.append(ref)
        for R in sorted({_f(r["R_set"]) for r in rows}):
            pair = [r for r in rows if _f(r["R_set"]) == R and math.isclose(_f(r["s_ff"]), s_ff)
                    and re.search(r"-shared-lattice-eq(30|long)-s", r["name"]) and _f(r.get("equil")) > 0]
            if len({_f(r["equil"]) for r in pair}) < 2:
                continue
            seq = Series("sigma_laplace", "equil", f"R = {R:g} h", family=f"s_ff = {s_ff:g}")
            for r in sorted(pair, key=lambda r: _f(r["equil"])):
                n = _f(r["equil"])
                seq.add(n, 1.0 / n, _f(r["sigma_rv15"]), _f(r.get("sigma_std_rv15")), prices[r["name"]], r["name"],
                        KNOBS["equil"][1].format(n))
            out.append(seq)
    return out


def _stages(rows):
    """case -> list of its rows in stage order."""
    cases = defaultdict(list)
    for r in rows:
        cases[r["case"]].append(r)
    for case in cases.values():
        case.sort(key=lambda r: int(_f(r["stage"])))
    return cases


def _history(stages, k):
    return tuple(round(_f(r["s_sf"]), 4) for r in stages[:k])


def stage_end(stages, k) -> float:
    """The step at which stage ``k`` of a case ended: ``stage_end_step``, or for fixed-length stages
    (``maxchunks`` 1, rows written before that column) ``steps_case - (stages after it) x hold``."""
    row = stages[k]
    end = _f(row.get("stage_end_step"))
    if math.isfinite(end):
        return end
    if _f(row.get("maxchunks") or 1) == 1 and math.isfinite(_f(row.get("hold"))):
        return _f(row["steps_case"]) - (len(stages) - 1 - k) * _f(row["hold"])
    return math.nan


def fluid_particles(row) -> float:
    """Fluid particles of a sessile-drop case: its particles less those of its flat wall."""
    from .workflow import wall_particles

    box = _f(row["box"])
    density = _f(row.get("wall_density")) if row.get("wall_density") else None
    kw = {"density": density} if density and math.isfinite(density) else {}
    return _f(row["particles"]) - wall_particles((box, box), _f(row["wall_thickness"]), **kw)


def stage_costs(cases) -> dict:
    """{row name: Cost} of every stage: the work of its case up to the end of the stage, priced at the best
    throughput of the cases on the same kind of wall."""
    out = {}
    for wall in {stages[0].get("wall") for stages in cases.values()}:
        runs, rates = {}, []
        for stages in cases.values():
            if stages[0].get("wall") != wall:
                continue
            # a summed wall computes its wall-wall pairs: all its particles work, not only the fluid
            fluid = fluid_particles(stages[0]) if wall == "constant" else _f(stages[0]["particles"])
            total = _f(stages[0]["steps_case"])
            measured = _f(stages[0]["wall_s_case"]) * (_f(stages[0].get("cores")) or 1.0)
            if measured > 0 and math.isfinite(fluid * total / measured):
                rates.append(fluid * total / measured)
            for k, r in enumerate(stages):
                end = stage_end(stages, k)
                runs[r["name"]] = (fluid * end, measured * end / total)
        best = max(rates) if rates else math.nan
        out.update({k: Cost(w, w / best, m) for k, (w, m) in runs.items()})
    return out


def _quantity(row, stage) -> str:
    if row.get("direction") == "up":
        return "theta_advancing"
    return "theta_landing" if stage == 0 else "theta_receding"


def _add_theta(seq, setting, h, row, label, costs):
    seq.add(setting, h, _f(row["theta_cap"]), _f(row.get("theta_cap_std")), costs[row["name"]], row["name"], label)


def theta_series(results: Path) -> list:
    """Contact-angle sequences of calibration/contact_angle.csv: R, hold, wall thickness."""
    rows = [r for r in _rows(results, "calibration/contact_angle.csv") if math.isfinite(_f(r.get("theta_cap")))]
    # every stage of a case, the failed ones too: they take part in the case's steps
    cases = _stages(rows)
    costs = stage_costs(_stages([r for r in ResultsTable(results / "calibration/contact_angle.csv").rows()
                                 if r.get("case") in cases]))
    out = []
    # resolution: held to the tight test at the calibrated s_ff, Bo = 1 (g for each R)
    sff = re.escape(f"{CALIBRATED.s_ff:g}")  # the case names carry the s_ff they ran
    res = re.compile(rf"^R([0-9.]+)-const-t1-(up|down|land)-st2-sff{sff}$")
    groups = defaultdict(list)
    for case, stages in cases.items():
        m = res.match(case)
        if not m:
            continue
        for k, r in enumerate(stages):
            groups[(_quantity(r, k), round(_f(r["s_sf"]), 4))].append((_f(m.group(1)), r))
    for (quantity, s_sf), members in sorted(groups.items()):
        if len(members) < 2:
            continue
        seq = Series(quantity, "R", f"s_sf = {s_sf:g}",
                     note=f"s_ff = {CALIBRATED.s_ff:g}, Bo = 1, constant 1 h wall, stages held to the 0.002 h test; the cases "
                          "run different s_sf lists, so the stages before this one differ")
        for R, r in sorted(members, key=lambda m: m[0]):
            _add_theta(seq, R, 1.0 / R, r, KNOBS["R"][1].format(R), costs)
        out.append(seq)
    # other knobs: cases that differ in one part of their name, compared where both went through the same s_sf
    for knob, pattern in (("hold", rf"^(?P<base>R2-const-t1-(?:up|down))(?P<var>|-st|-st2)(?P<tail>-sff{sff}|-bo1|)$"),
                          ("wall_thickness", r"^(?P<base>R2-(?:const|summed))-t(?P<var>[12])(?P<tail>-(?:up|down)"
                                             rf"(?:-sff{sff})?)$")):
        pat = re.compile(pattern)
        families = defaultdict(list)
        for case in cases:
            m = pat.match(case)
            if m:
                families[(m.group("base"), m.group("tail"))].append((m.group("var"), case))
        for (base, tail), variants in sorted(families.items()):
            if knob == "hold" and tail == "-bo1":
                continue  # Bo = 1 at s_ff 0.05 was run held only: no shorter variant to compare with
            if len(variants) < 2:
                continue
            by_s = defaultdict(list)
            for _, case in variants:
                stages = cases[case]
                for k, r in enumerate(stages):
                    by_s[(_quantity(r, k), round(_f(r["s_sf"]), 4))].append((case, k, r))
            for (quantity, s_sf), members in sorted(by_s.items()):
                histories = {_history(cases[c], k) for c, k, _ in members}
                if len(members) < 2 or len(histories) != 1:
                    continue  # one variant only, or different s_sf before this stage
                s_ff = f"{CALIBRATED.s_ff:g}" if f"{CALIBRATED.s_ff:g}" in tail else f"{PAPER.s_ff:g}"
                wall = base.split("-", 2)[1]
                seq = Series(quantity, knob, f"s_sf = {s_sf:g}", family=f"{wall} wall, s_ff = {s_ff}",
                             note="R = 2 h; the variants went through the same s_sf before this stage")
                for case, _, r in sorted(members, key=lambda m: _knob_value(knob, m[2])):
                    value = _knob_value(knob, r)
                    _add_theta(seq, value, 1.0 / value, r, _knob_label(knob, r), costs)
                out.append(seq)
    return out


def _knob_value(knob, row) -> float:
    if knob == "hold":
        return _f(row["hold"]) * _f(row["maxchunks"] or 1)
    return _f(row["wall_thickness"])


def _knob_label(knob, row) -> str:
    if knob == "hold":
        chunks = int(_f(row["maxchunks"] or 1))
        tol = _f(row.get("tol")) if row.get("tol") else OLD_TOL
        hold = int(_f(row["hold"]))
        return f"{hold} steps" if chunks == 1 else f"{hold} x <= {chunks}, tol {tol:g} h"
    return KNOBS["wall_thickness"][1].format(_f(row["wall_thickness"]))


def driver_series(results: Path) -> list:
    """Landing sequences of the convergence driver (pfsph.calibration.convergence): the tables
    ``convergence/theta0_<size>.csv`` but the smoke one; runs classified failed are left out."""
    out = []
    for path in sorted((results / "convergence").glob("theta0_*.csv")):
        if path.stem.endswith("_smoke"):
            continue
        rows = [r for r in ResultsTable(path).rows() if r.get("status") == "ok" and r.get("stability") != "failed"
                and math.isfinite(_f(r.get("theta_cap")))]
        prices = _priced({r["name"]: (_f(r["fluid_particles"]) * _f(r["steps"]),
                                      _f(r["wall_s"]) * (_f(r.get("cores")) or 1.0)) for r in rows})
        by_protocol, by_run = defaultdict(list), defaultdict(list)
        for r in rows:
            chunks = _f(r.get("maxchunks") or 1)
            by_protocol[(_f(r["s_sf"]), _f(r["hold"]), chunks, _f(r["tol"]))].append(r)
            by_run[(_f(r["R"]), _f(r["s_sf"]))].append(r)
        for (s_sf, hold, chunks, tol), members in sorted(by_protocol.items()):
            if len({_f(r["R"]) for r in members}) < 2:
                continue
            seq = Series("theta_landing", "R", f"s_sf = {s_sf:g}", family=f"{path.stem}, hold {hold:g} x <= {chunks:g}",
                         note=f"{path.name}: one stage, held to the {tol:g} h test; s_ff = {CALIBRATED.s_ff:g}, Bo = 1")
            for r in sorted(members, key=lambda r: _f(r["R"])):
                R = _f(r["R"])
                seq.add(R, 1.0 / R, _f(r["theta_cap"]), _f(r.get("theta_cap_std")), prices[r["name"]], r["name"],
                        KNOBS["R"][1].format(R))
            out.append(seq)
        for (R, s_sf), members in sorted(by_run.items()):
            if len({_knob_value("hold", r) for r in members}) < 2:
                continue
            seq = Series("theta_landing", "hold", f"s_sf = {s_sf:g}", family=f"{path.stem}, R = {R:g} h",
                         note=f"{path.name}: one stage")
            for r in sorted(members, key=lambda r: _knob_value("hold", r)):
                value = _knob_value("hold", r)
                seq.add(value, 1.0 / value, _f(r["theta_cap"]), _f(r.get("theta_cap_std")), prices[r["name"]],
                        r["name"], _knob_label("hold", r))
            out.append(seq)
    return out


#: the resolution sequences of the inclined campaigns (config/config.yaml size ``resolution``): table ->
#: (quantity, value column, its noise column, rows kept); a sliding drop counts only at a velocity plateau
INCLINED = {
    "inclined/sliding_resolution.csv": (
        ("ca_sliding", "ca", "ca_err", lambda r: r.get("plateau_found") == "True"),),
    "inclined/critical_resolution.csv": (
        ("critical_theta_min", "critical_theta_min_mean", "critical_theta_min_std", None),
        ("critical_theta_max", "critical_theta_max_at_critical", "critical_theta_max_std", None),
        ("critical_bo_prime", "critical_bo_prime", "critical_bo_prime_err", None)),
}


def inclined_series(results: Path) -> list:
    """Resolution sequences at fixed Bo and Bo' of the inclined campaigns' size ``resolution``
    (:data:`INCLINED`): the critical angles and Bo' at the onset of sliding, and Ca at the plateau.

    The work of a run is its fluid particle-steps (constant-density wall, wall-wall pairs excluded, the
    far wall left out by the wall economy), priced at the best throughput among the table's runs."""
    out = []
    for table, quantities in INCLINED.items():
        path = results / table
        if not path.is_file():
            continue
        rows = [r for r in ResultsTable(path).rows() if _f(r.get("R")) > 0]
        prices = _priced({r["name"]: (_f(r["fluid_particles"]) * _f(r.get("steps_run") or r.get("steps")),
                                      _f(r["wall_s"]) * (_f(r.get("cores")) or 1.0)) for r in rows})
        for quantity, column, noise, keep in quantities:
            groups = defaultdict(list)
            for r in rows:
                if math.isfinite(_f(r.get(column))) and (keep is None or keep(r)):
                    groups[(_f(r["theta0"]), _f(r.get("alpha")), _f(r.get("mu")))].append(r)
            for (theta0, alpha, mu), members in sorted(groups.items()):
                if len({_f(r["R"]) for r in members}) < 2:
                    continue
                label = f"theta0 = {theta0:g}" + (f", alpha = {alpha:g}, mu = {mu:g}" if math.isfinite(alpha) else "")
                seq = Series(quantity, "R_fixed_bo", label,
                             note=f"{table}: g ~ R^-2 and stage lengths ~ R^2 (config/config.yaml, scale_with_radius)")
                for r in sorted(members, key=lambda r: _f(r["R"])):
                    R = _f(r["R"])
                    seq.add(R, 1.0 / R, _f(r[column]), _f(r.get(noise)), prices[r["name"]], r["name"],
                            KNOBS["R_fixed_bo"][1].format(R))
                out.append(seq)
    return out


def analyze(seq: Series) -> SeriesResult:
    """Extrapolation, error bounds, Pareto front and recommendations of one sequence."""
    q_err = seq.q_err if all(math.isfinite(e) for e in seq.q_err) else None
    if seq.reference:
        ext = fixed_reference(seq.h, seq.q, *seq.reference)
    else:
        ext = extrapolate(seq.h, seq.q, q_err)
    relative = QUANTITIES[seq.quantity][2]
    error = error_bounds(seq.q, ext, relative=relative)
    front = pareto_front(seq.cost, error)
    rec = {tol: recommend(seq.cost, error, tol) for tol in QUANTITIES[seq.quantity][3]}
    return SeriesResult(seq, ext, error, front, rec)


def build(results) -> list:
    """Every sequence of the tables under ``results`` (a ``results/`` folder), analyzed."""
    results = Path(results)
    if not results.is_dir():
        raise MissingFileError(f"results folder {str(results)!r} does not exist")
    series = sigma_series(results) + theta_series(results) + driver_series(results) + inclined_series(results)
    return [analyze(s) for s in series]


# ----------------------------------------------------------------------------- outputs

def _num(x, digits=4):
    return "" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{digits}g}"


def summary_rows(report) -> list:
    """One row per sequence and tolerance, then one per quantity without a sequence."""
    rows = []
    for res in report:
        s, e = res.series, res.extrapolation
        title, unit, relative, _ = QUANTITIES[s.quantity]
        d = s.default_index()
        for tol, k in res.recommended.items():
            rows.append({
                "quantity": s.quantity, "knob": s.knob, "series": s.title, "runs": len(s.q),
                "settings": " | ".join(s.point_labels), "values": " | ".join(_num(v) for v in s.q),
                "cost_core_s": " | ".join(_num(c, 3) for c in s.cost),
                "measured_core_s": " | ".join(_num(c, 3) for c in s.measured),
                "work_particle_steps": " | ".join(_num(c, 3) for c in s.work),
                "asymptotic": e.asymptotic, "order": _num(e.order, 3), "order_err": _num(e.order_err, 2),
                "q_inf": _num(e.q_inf), "q_inf_err": _num(e.q_inf_err, 2), "reference_kind": e.reference_kind,
                "reference": _num(e.reference), "reference_err": _num(e.reference_err, 2),
                "error_unit": "fraction" if relative else unit,
                "error_is_bound": math.isfinite(e.reference_err),
                "tolerance": _num(tol),
                "recommended": "" if k is None else s.point_labels[k],
                "recommended_cost_core_s": "" if k is None else _num(s.cost[k], 4),
                "recommended_error": "" if k is None else _num(res.error[k], 3),
                "default": "" if d is None else s.point_labels[d],
                "default_cost_core_s": "" if d is None else _num(s.cost[d], 4),
                "default_error": "" if d is None else _num(res.error[d], 3),
                "reason": e.reason, "note": s.note,
            })
    have = {res.series.quantity for res in report}
    for quantity, why in MISSING:
        if quantity in have:
            continue
        rows.append({"quantity": quantity, "knob": "", "series": "", "runs": 0, "asymptotic": "",
                     "reason": f"no sequence: {why}"})
    return rows


def write_summary(report, path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    rows = summary_rows(report)
    keys = list(dict.fromkeys(k for r in rows for k in r))
    tmp = path.with_suffix(".tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    tmp.replace(path)
    return path


def write_outputs(report, out) -> list:
    """``<out>/summary.csv`` and ``<out>/figures/convergence_<quantity>.png``; returns the paths written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .figures import plot_error_cost

    out = Path(out)
    written = [write_summary(report, out / "summary.csv")]
    (out / "figures").mkdir(parents=True, exist_ok=True)
    by_quantity = defaultdict(list)
    for res in report:
        by_quantity[res.series.quantity].append(res)
    for quantity, results in by_quantity.items():
        title, unit, relative, tolerances = QUANTITIES[quantity]
        knobs = [k for k in KNOBS if any(r.series.knob == k for r in results)]
        fig, axes = plt.subplots(1, len(knobs), figsize=(5.2 * len(knobs), 4.4), squeeze=False)
        for ax, knob in zip(axes[0], knobs):
            panel = [r for r in results if r.series.knob == knob]
            families = list(dict.fromkeys(r.series.family or r.series.label for r in panel))
            shown = set()
            for res in panel:
                s, e = res.series, res.extrapolation
                family = s.family or s.label
                own = family == s.label
                scale = 100.0 if relative else 1.0
                legend = None
                if family not in shown:
                    shown.add(family)
                    legend = family if not own else s.label + ("" if e.asymptotic or s.reference else
                                                              " (finest as reference)")
                plot_error_cost(s.cost, res.error * scale,
                                [p if own else f"{p}, {s.label}" for p in s.point_labels], front=res.front,
                                default=s.default_index(), label=legend,
                                estimated=[k for k, q in enumerate(s.q) if e.reference_kind == "finest"
                                           and q == e.reference], color=f"C{families.index(family) % 10}", ax=ax)
            for tol in tolerances:
                ax.axhline(tol * (100.0 if relative else 1.0), color="0.5", lw=0.8, ls=":")
            _log_ticks(ax)
            ax.set_title(KNOBS[knob][0], fontsize=9)
            ax.set_xlabel("cost (core-seconds at the best measured throughput)")
            ax.set_ylabel("error bound (%)" if relative else f"error bound ({unit})")
            ax.legend(fontsize=6)
        caption = (f"{title}: error against cost (star: the calibration's default; dotted: tolerances "
                   f"{', '.join(_num(t * (100 if relative else 1)) for t in tolerances)}"
                   f"{' %' if relative else ' ' + unit}; paper's drops R = {PAPER_RADII[0]}-{PAPER_RADII[1]} h)")
        fig.suptitle(textwrap.fill(caption, width=int(95 * len(knobs))), fontsize=9)  # one panel: two lines
        fig.tight_layout()
        path = out / "figures" / f"convergence_{quantity}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written


def _log_ticks(ax):
    """Plain numbers at 1, 2, 5 x 10^k on both log axes (a narrow range otherwise gets crowded labels)."""
    from matplotlib import ticker

    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        axis.set_minor_formatter(ticker.NullFormatter())


def main(results="results", out=None) -> list:
    """Build the report of ``results`` and write it to ``out`` (default ``<results>/convergence``)."""
    report = build(results)
    return write_outputs(report, Path(out) if out else Path(results) / "convergence")
