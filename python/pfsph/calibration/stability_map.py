"""The stability map (docs/stability.md): small sessile drops run over the knobs that make SPH fail.

    pfsph campaign stability-map smoke|laptop
    python -m pfsph.calibration figures stability-map SIZE

Every point is one run of ``inputs/sessile_drop.lmp`` with its checks on (fix pfsph/check, the deck's
default): a lattice drop of radius R (1.5 h unless the point varies R) on a 1 h wall of (4R + 4) x (4R + 4)
h (:func:`pfsph.calibration.contact_angle.make_scene`), the calibrated set, landed at one s_sf (0.06 unless
the point varies it) and held one chunk.  The last stage's dump is measured (``analyze_stage``: cap angle,
fluid below the top of the wall), and the run is classified with :func:`pfsph.stability.classify_run`
against the stated tolerances (:data:`TOLERANCES`, also written on every row):

* ``failed``: the log's rules (an ``ERROR``, a non-zero exit, non-finite thermo, lost atoms, cut short);
* ``inaccurate``: a fix pfsph/check warning, dangerous builds, the cap angle more than
  ``theta_tol`` = 10 deg from the calibrated value at that s_sf (the centre of the advancing/receding
  window of :data:`pfsph.params.CALIBRATED_THETA`; s_sf without a calibrated value: no angle test), or
  any fluid particle deeper than ``leak_depth`` = 0.2 h below the top wall atom in any frame of the dump
  (``leak_tol`` = 0; ``leak_max`` counts every particle below the top, the hollows of the top layer included);
* ``stable``: otherwise.

``detected_by`` says who saw a failure or an inaccuracy: ``check`` (fix pfsph/check stopped the run),
``check-warning`` (it warned), ``deck-warning`` (the deck or its model set warned of a drop off the wall or
of a cohesion normalisation the set was not calibrated with: pfsph.stability.DECK_WARNINGS), ``density`` (fix pfsph/density stopped at the vdW singularity), ``lammps``
(another ERROR of LAMMPS), ``classifier`` (nothing was printed while the run ran: only the measurement
after the run found it, i.e. a silent failure of the run-time checks) or ``-`` (stable).

The planes and lines (:func:`points`):

* ``dt``: the time-step factor f (cv = ca = 0.25 f and dtmax = 0.1 f; cmu = 1) against the acoustic limit
  (``acoustic`` 0: off, cs = 1e30, eqs. 20-22 only as in the paper; 1: on at its factor 0.25; 2: on and
  scaled too, cs = 0.25 f);
* ``wall``: s_sf against the wall model (``summed_wall`` 0: constant density 39.2, 1: summed, eq. 16);
* ``mu``, ``R``, ``S``, ``cohesion``: lines in the viscosity, the drop radius in h, the vdW scale S
  (``S_ratio`` = S / 16.9975) and the normalisation of eq. 15 (``cohesion_each`` 0: shared, 1: each).

``python -m pfsph.calibration figures stability-map SIZE`` draws the map of each plane and the lines (:data:`FIGURES`, with ``pfsph plot stability``) into
``results/stability/figures/<figure>_<SIZE>.png``; a line's figure plots its knob against ``last_step`` (the last
thermo step: how far a failed run got; -1: no thermo row) with the baseline point ``dt-f1-ac1``.

Sizes: ``smoke`` (two points, f = 1 and f = 8 without the acoustic limit, short stages: about 30 s; used by
``tests/campaigns/test_stability_map.py``) and ``laptop`` (all planes and lines, 56 runs).  Rows go to
``results/stability/map_<SIZE>.csv`` with ``wall_s`` and ``core_s`` (CPU seconds of LAMMPS) per run.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

from pfsph import params
from pfsph.calibration import copy_deck, inputs_var
from pfsph.calibration.contact_angle import analyze_stage, make_scene
from pfsph.campaign import ResultsTable, Timer, cores, children_cpu_seconds
from pfsph.dumpio import data_atom_count
from pfsph.errors import UsageError
from pfsph.lammps_log import scan_log, scan_log_text, without_source_location
from pfsph.run import LammpsRunError
from pfsph.stability import DECK_WARNINGS, FAILED, INACCURATE, STABLE, Verdict, classify_run

DECKS = ("sessile_drop.lmp",)
#: the calibrated model (s_ff for sigma = 0.25, g for Bo = 1) on a constant 1 h wall
MODEL = {"wall": "constant", "s": params.CALIBRATED.s_ff, "sigma": params.CALIBRATED.sigma, "mu": 1.0,
         "cohesion": "shared", "scale": params.VDW_SCALE}
#: the deck's time-step factors (lammps-package/doc/fix_pfsph_dt.rst; inputs/sessile_drop.lmp's dtmax)
DT = {"cv": 0.25, "ca": 0.25, "cmu": 1.0, "cs": 0.25, "dtmax": 0.1}
ACOUSTIC_OFF = 1.0e30  # a cs so large that the acoustic limit never binds
BASE = {"R": 1.5, "s_sf": 0.06}
#: the stated tolerances of "inaccurate": cap angle against the calibrated one [deg]; fluid particles deeper than
#: leak_depth [h] below the top wall atom in any frame of the stage's dump (fix pfsph/check's default leak depth:
#: resting fluid reaches 0.12 h into the hollows of the top layer, docs/stability.md), at most leak_tol of them
TOLERANCES = {"theta_tol": 10.0, "leak_depth": 0.2, "leak_tol": 0, "pair_fraction": 0.5, "paired_tol": 0.01}
GRIDS = {
    "smoke": {"vars": {"eq": 100, "ramp": 1000, "settle": 1000, "hold": 500, "maxchunks": 1, "every": 100}},
    "laptop": {"vars": {"eq": 100, "ramp": 1000, "settle": 1000, "hold": 1000, "maxchunks": 1, "every": 100}},
}
WALL_THICKNESS = 1.0
SIZES = tuple(GRIDS)


def box(radius: float) -> float:
    """Wall edge of the calibration's scenes: 4 R + 4 h."""
    return 4.0 * radius + 4.0


def reference_theta(s_sf: float):
    """The calibrated cap angle at s_sf (centre of the advancing/receding window), or None."""
    pair = params.CALIBRATED_THETA.get(round(float(s_sf), 6))
    return None if pair is None else 0.5 * (pair[0] + pair[1])


def _point(plane, name, **knobs):
    """One run: its deck variables and the map's coordinates."""
    p = {"plane": plane, "name": name, "R": BASE["R"], "s_sf": BASE["s_sf"], **MODEL, **DT, "dt_factor": 1.0,
         "acoustic": 1}
    p.update(knobs)
    p["summed_wall"] = int(p["wall"] == "summed")
    p["cohesion_each"] = int(p["cohesion"] == "each")
    p["S_ratio"] = round(p["scale"] / params.VDW_SCALE, 6)
    return p


def dt_point(f: float, acoustic: int) -> dict:
    cs = {0: ACOUSTIC_OFF, 1: DT["cs"], 2: DT["cs"] * f}[acoustic]
    return _point("dt", f"dt-f{f:g}-ac{acoustic}", dt_factor=f, acoustic=acoustic, cv=DT["cv"] * f,
                  ca=DT["ca"] * f, cs=cs, dtmax=DT["dtmax"] * f)


def points(size: str) -> list:
    """The runs of ``size``, in the order they are run."""
    if size not in GRIDS:
        raise UsageError(f"unknown size {size!r}: choose one of {', '.join(GRIDS)}")
    if size == "smoke":
        return [dt_point(1.0, 1), dt_point(8.0, 0)]
    out = [dt_point(f, a) for a in (1, 0, 2) for f in (1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0)]
    out += [dt_point(5.0, 0), dt_point(10.0, 2), dt_point(12.0, 2), dt_point(16.0, 2)]  # the edges
    out += [_point("wall", f"wall-{w}-ssf{s:g}", s_sf=s, wall=w)
            for w in ("constant", "summed") for s in (0.01, 0.03, 0.06, 0.08, 0.1, 0.12, 0.15, 0.2)]
    out += [_point("mu", f"mu{m:g}", mu=m) for m in (0.1, 0.03, 0.01, 0.003, 0.001)]
    out += [_point("R", f"R{r:g}", R=r) for r in (1.0, 1.25, 1.75, 2.0)]
    out += [_point("S", f"S{k:g}", scale=params.VDW_SCALE * k) for k in (0.8, 0.9, 1.1, 1.2)]
    out += [_point("cohesion", f"cohesion-each-ssf{s:g}", cohesion="each", s_sf=s) for s in (0.06, 0.01)]
    return out


def steps(size: str) -> int:
    v = GRIDS[size]["vars"]
    return int(v["eq"] + v["ramp"] + v["settle"] + v["hold"] * v["maxchunks"])


def detected_by(logs, texts=()) -> tuple:
    """Who reported trouble while the run ran, and the first such message: see the module docstring."""
    scans = [scan_log(p) for p in logs] + [scan_log_text(t) for t in texts]
    errors = [e for s in scans for e in s.errors]
    warnings = [w for s in scans for w in s.warnings if "Fix pfsph/check" in w]
    deck = [w for s in scans for w in s.warnings if any(re.search(p, w) for p in DECK_WARNINGS)]
    if errors:
        e = without_source_location(errors[0])
        who = "check" if "Fix pfsph/check" in e else "density" if "Fix pfsph/density" in e else "lammps"
        return who, e[:300]
    if warnings:
        return "check-warning", warnings[0][:300]
    if deck:
        return "deck-warning", deck[0][:300]
    return "", ""


def classify_point(logs, texts, exit_code, theta, leak, s_sf, expected, paired=None) -> Verdict:
    """classify_run with the angle tolerance, then the leak tolerance (fluid below the wall top) and the
    pairing tolerance (``paired``: the largest fraction of paired fluid particles in a frame) on top."""
    ref = reference_theta(s_sf)
    verdict = classify_run(logs, exit_code=exit_code, texts=texts, expected_steps=expected,
                           quantity=theta, reference=ref, tolerance=TOLERANCES["theta_tol"] if ref else None)
    if verdict.status != FAILED and leak is not None and leak > TOLERANCES["leak_tol"]:
        verdict = _inaccurate(verdict, f"leak: {leak} fluid particle(s) more than {TOLERANCES['leak_depth']:g} h below "
                                       f"the top wall atom in a frame of the dump, more than the tolerance "
                                       f"{TOLERANCES['leak_tol']}")
    if verdict.status != FAILED and paired is not None and paired > TOLERANCES["paired_tol"]:
        verdict = _inaccurate(verdict, f"particle pairing: {100 * paired:.3g} % of the fluid particles have a neighbour "
                                       f"closer than {TOLERANCES['pair_fraction']:g} x the spacing in a frame of the "
                                       f"dump, more than the tolerance {100 * TOLERANCES['paired_tol']:g} %")
    return verdict


def _inaccurate(verdict: Verdict, reason: str) -> Verdict:
    """``verdict`` made inaccurate with ``reason`` after the reasons it already had for being inaccurate."""
    reasons = verdict.reasons if verdict.status == INACCURATE else ()
    return Verdict(INACCURATE, (*reasons, reason), verdict.notes, verdict.last_step)


def dt_range(text: str) -> dict:
    """Smallest and largest time step and the last simulated time of the thermo rows (``Dt``, ``Time``)."""
    keys, dts, time = None, [], math.nan
    for line in text.splitlines():
        tokens = line.split()
        if tokens[:1] == ["Step"]:
            keys = tokens
            continue
        if keys is None or len(tokens) != len(keys) or "Dt" not in keys:
            continue
        try:
            row = dict(zip(keys, map(float, tokens)))
        except ValueError:
            continue
        dts.append(row["Dt"])
        time = row.get("Time", time)
    finite = [d for d in dts if math.isfinite(d)]
    return {"dt_min": min(finite) if finite else math.nan, "dt_max": max(finite) if finite else math.nan,
            "time_end": time}


def deep_leak(dump: Path, depth: float) -> int:
    """Most fluid particles (type 1) deeper than ``depth`` below the top wall atom (type 2) in one frame."""
    import numpy as np

    from pfsph.dumpio import open_dump

    u = open_dump(dump)
    fluid, wall = u.select_atoms("type 1"), u.select_atoms("type 2")
    most = 0
    for _ in u.trajectory:
        top = wall.positions[:, 2].max()
        most = max(most, int(np.count_nonzero(fluid.positions[:, 2] < top - depth)))
    return most


def pairing(dump: Path) -> dict:
    """Nearest-neighbour statistics of the fluid over the dump's frames (pfsph.analysis.structure.Pairing):
    the smallest distance, the largest and the last fraction of paired particles (nearest neighbour closer
    than ``pair_fraction`` x the spacing n^(-1/3))."""
    from pfsph.analysis.structure import Pairing
    from pfsph.dumpio import open_dump

    r = Pairing(open_dump(dump), fraction=TOLERANCES["pair_fraction"]).run().results
    return {"nn_min": r.nn_min_all, "nn_median_last": float(r.nn_median[-1]), "paired_max": r.paired_max,
            "paired_last": r.paired_last}



def cases(size: str) -> dict:
    """``{name: point}``: the map's coordinates and the deck variables of every run."""
    return {p["name"]: p for p in points(size)}


def run_case(size: str, name: str, work: Path, table: ResultsTable) -> None:
    run_one(size, cases(size)[name], table, work)


def run_one(size: str, p: dict, table: ResultsTable, work: Path) -> dict:
    """Run, measure and classify the point ``p`` of ``size`` in ``work``, append its row to ``table`` and
    return it."""
    from pfsph.run import run_deck

    name = p["name"]
    data = make_scene(work, p["R"], box(p["R"]), WALL_THICKNESS)
    variables = {**GRIDS[size]["vars"], "data": data.name, "slist": f"{p['s_sf']:g}",
                 **{k: p[k] for k in ("wall", "s", "sigma", "mu", "cohesion", "cv", "ca", "cmu", "cs", "dtmax")},
                 "scale": f"{p['scale']:.10g}"}
    deck = copy_deck("sessile_drop.lmp", work)
    log = work / "log.lammps"
    log.unlink(missing_ok=True)
    exit_code, output = 0, ""
    cpu0 = children_cpu_seconds()
    with Timer() as t:
        try:
            output = run_deck(deck, work, variables={**variables, **inputs_var("sessile_drop.lmp")}, timeout=900).output
        except LammpsRunError as exc:
            exit_code, output = 1, str(exc)
    core_s = children_cpu_seconds() - cpu0
    particles = data_atom_count(data)
    logs, texts = ([log], []) if log.is_file() else ([], [output])
    row = {"name": name, "size": size, **{k: v for k, v in p.items() if k != "name"},
           "scale": f"{p['scale']:.10g}", "box": box(p["R"]), "particles": particles,
           "theta_ref": reference_theta(p["s_sf"]) or "", **TOLERANCES, "expected_steps": steps(size)}
    dump = work / f"sessile.s{p['s_sf']:g}.dump"
    theta = leak = paired = None
    if exit_code == 0 and dump.is_file():
        leak = row["leak_deep"] = deep_leak(dump, TOLERANCES["leak_depth"])
        row.update(pairing(dump))
        paired = row["paired_max"]
        try:
            m = analyze_stage(dump)
            row.update(m)
            theta = m["theta_cap"]
            row["status"] = "ok"
        except Exception as exc:  # a failed measurement is a result (e.g. the drop spread into a film)
            row["status"] = f"analysis failed: {type(exc).__name__}: {exc}"
    else:
        row["status"] = "run failed"
    row.update(dt_range(log.read_text(errors="replace") if log.is_file() else output))
    verdict = classify_point(logs, texts, exit_code, theta, leak, p["s_sf"], steps(size), paired)
    who, message = detected_by(logs, texts)
    if verdict.status == STABLE:
        who = "-"
    elif not who:
        who = "classifier"
    row.update({"last_step": -1 if verdict.last_step is None else verdict.last_step, "wall_s": t.seconds,
                "core_s": core_s, "cores": cores(), **verdict.row(), "detected_by": who, "run_time_message": message})
    row["stability_reason"] = without_source_location(str(row.get("stability_reason", "")))
    table.append(row)
    return row


BASELINE = "dt-f1-ac1"  # the calibrated point of every line: f = 1, R = 1.5 h, s_sf = 0.06, mu = 1, S, shared
#: the figures of a size: file stem, x, y, the rows drawn (--where), log x, title
FIGURES = (
    ("map_dt", "dt_factor", "acoustic", ("plane=dt",), True, "dt factor f; acoustic 0: off, 1: cs 0.25, 2: cs 0.25 f"),
    ("map_wall", "s_sf", "summed_wall", ("plane=wall",), False, f"s_sf; wall 0: constant {params.NUMBER_DENSITY:g}, 1: summed"),
    ("line_mu", "mu", "last_step", ("plane=mu", f"name={BASELINE}"), True, "viscosity mu (R = 1.5 h, s_sf = 0.06)"),
    ("line_R", "R", "last_step", ("plane=R", f"name={BASELINE}"), False, "drop radius R / h (s_sf = 0.06)"),
    ("line_S", "S_ratio", "last_step", ("plane=S", f"name={BASELINE}"), False, "vdW scale S / S_calibrated"),
    ("line_cohesion", "cohesion_each", "s_sf", ("plane=cohesion", f"name={BASELINE}", "name=wall-constant-ssf0.01"),
     False, "cohesion normalisation: 0 shared, 1 each"),
)


def figures(table: Path, size: str, folder: Path) -> list:
    """Draw the figures of ``size`` from its ``table`` into ``folder`` with ``pfsph plot stability``; returns
    the files written."""
    import subprocess
    import sys

    if not Path(table).is_file():
        raise UsageError(f"no table {table}: run the size first")
    have = {r["plane"] for r in ResultsTable(table).rows()}
    Path(folder).mkdir(parents=True, exist_ok=True)
    written = []
    for stem, x, y, where, logx, title in FIGURES:
        if where[0].split("=", 1)[1] not in have:
            continue
        out = Path(folder) / f"{stem}_{size}.png"
        cmd = ["plot", "stability", str(table), "--x", x, "--y", y, "--out", str(out), "--title", title]
        cmd += [a for w in where for a in ("--where", w)] + (["--logx"] if logx else [])
        done = subprocess.run([str(Path(sys.executable).with_name("pfsph")), *cmd], capture_output=True, text=True)
        if done.returncode != 0:
            raise UsageError(f"pfsph {' '.join(cmd)} failed: {done.stderr.strip()[-500:]}")
        written.append(out)
    return written
