"""Numbers across the runs of the campaign tables (sections 5 and 6, Figs. 14-16, 18).

The tables (``results/<campaign>/*.csv``, one row per run of ``pfsph analyze sliding``) hold one drop
each; the paper's statements compare drops:

* :func:`gamma_fits`: the Podgorski scaling, eq. 31, fitted per wall, s_sf, viscosity and film
  (Figs. 14, 15), on the drops that reached a velocity plateau;
* :func:`velocity_ratios`: the velocity of each drop against that of its reference, the same drop on
  another wall (prewetted against dry, Fig. 15's "nearly tripled"; rough against smooth, Fig. 18);
* :func:`re_max` and :func:`classify`: the largest Reynolds number of a run and whether it left a
  trailing film (Fig. 16), and :func:`regime_rows`, one row per run of several tables.

Rows are dicts of strings (a CSV row); numbers that a row lacks are NaN.  Computing only: the figures
are drawn by ``workflow/scripts/films_figures.py``.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from ..errors import FitError, MissingFileError, ParameterError
from . import dimensionless

#: fraction of its mass a drop must lose to the wall to leave a trailing film (the regime config's default)
FILM_THRESHOLD = 0.02
#: the regimes of :func:`classify`
REGIMES = ("no trailing film", "trailing film", "not moving", "spread into a film", "unknown")
#: the plateau reason of a run whose drop spread into a film (pfsph.analysis.sliding.SPREAD)
SPREAD = "spread into a film"


def read_table(path) -> list:
    """Rows of a results table (CSV) as dicts of strings."""
    path = Path(path)
    if not path.is_file():
        raise MissingFileError(f"results table {str(path)!r} does not exist")
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def number(row, key) -> float:
    """``row[key]`` as a float; NaN where it is missing or not a number."""
    try:
        return float(row.get(key, ""))
    except (TypeError, ValueError):
        return float("nan")


def surface_of(row) -> str:
    """``prewetted`` (a film of thickness > 0 at the start) or ``dry``."""
    return "prewetted" if number(row, "prewet") > 0 else "dry"


def moved(row) -> bool:
    """Whether the drop slid: a plateau, or a velocity that was still rising at the end."""
    return row.get("plateau_reason") in ("plateau", "still accelerating", "peak too short")


def spread(row) -> bool:
    """Whether the run's drop became a film: none in any frame (the plateau reason :data:`SPREAD`), or none left
    at the end of a run in which it was followed for a while."""
    return row.get("plateau_reason") == SPREAD or (number(row, "drop_particles_end") == 0
                                                   and number(row, "frames_without_drop") > 0)


def re_max(row):
    """The largest Reynolds number of a run (eq. 33) and how it is known.

    Returns
    -------
    (float, str)
        Re at the velocity plateau (``"plateau"``); else from the largest windowed velocity of the
        centre of mass, ``plateau_v_max`` (``"lower bound"``: still accelerating, or a peak too short for
        a plateau); NaN and ``"not moving"`` for a drop that never moved; NaN and ``"unknown"`` otherwise.
    """
    if row.get("plateau_reason") == "plateau" and math.isfinite(number(row, "re")):
        return number(row, "re"), "plateau"
    if moved(row):
        v, rho, vol, mu = (number(row, k) for k in ("plateau_v_max", "density", "volume", "mu"))
        if all(math.isfinite(x) for x in (v, rho, vol, mu)) and v > 0 and vol > 0 and mu > 0:
            return float(dimensionless.reynolds_number(rho, v, vol, mu)), "lower bound"
    if row.get("plateau_reason") == "never moves":
        return float("nan"), "not moving"
    if row.get("plateau_reason") == SPREAD:
        return float("nan"), SPREAD
    return float("nan"), "unknown"


def classify(row, threshold=FILM_THRESHOLD) -> str:
    """The regime of a run (Fig. 16): ``"trailing film"`` when it lost more than ``threshold`` of its mass
    to the wall (``deposit_fraction``, net of film taken up on a prewetted wall), ``"no trailing film"``
    when it moved and lost less, ``"not moving"``, ``"spread into a film"`` (no drop left to follow: the whole
    drop is film) and ``"unknown"`` (no deposit measured)."""
    if not (isinstance(threshold, (int, float)) and math.isfinite(threshold) and threshold > 0):
        raise ParameterError(f"film threshold must be a positive fraction, got {threshold!r}")
    reason = row.get("plateau_reason")
    if spread(row):
        return SPREAD  # no drop at the end: it did not leave a film behind, it became one
    if not moved(row):
        return "not moving" if reason == "never moves" else "unknown"
    deposit = deposit_of(row)[0]
    if not math.isfinite(deposit):
        return "unknown"
    return "trailing film" if deposit > threshold else "no trailing film"


def deposit_of(row):
    """The fraction of its mass a run's drop left on the wall, and where it comes from.

    ``deposit_fraction`` (pfsph analyze sliding: medians of the first and last frames); in a table
    written before that column existed, on a dry wall, the trail fraction's rise from the first to the
    last frame (``trail_fraction_last - trail_fraction_start``: there all fluid is the drop and its
    trail, so this is the same mass balance, of one frame each).

    Returns
    -------
    (float, str)
        The fraction (NaN if neither is there) and ``"deposit_fraction"``, ``"trail_fraction"`` or ``""``.
    """
    deposit = number(row, "deposit_fraction")
    if math.isfinite(deposit):
        return deposit, "deposit_fraction"
    rise = number(row, "trail_fraction_last") - number(row, "trail_fraction_start")
    if surface_of(row) == "dry" and math.isfinite(rise):
        return rise, "trail_fraction"
    return float("nan"), ""


def group_key(row, keys):
    return tuple(row.get(k, "") for k in keys)


def gamma_fits(rows, keys=("params", "entry", "s_sf", "theta0", "mu", "prewet"), min_radius=None):
    """eq. 31, ``Ca = gamma Bo sin(alpha) - Delta_theta``, fitted per group of rows.

    Parameters
    ----------
    rows : list of dict
        Table rows (``bo_sin_alpha``, ``ca``, ``plateau_reason``, ``R`` and the ``keys``).
    keys : tuple of str
        Columns whose values make a group.
    min_radius : float, optional
        Only drops larger than this radius, h (the paper fits R > 4.31 h only).

    Returns
    -------
    list of dict
        Per group: its ``keys`` values, ``n`` drops at a plateau, and ``gamma``, ``gamma_err``,
        ``delta_theta``, ``r_squared`` where 3 or more of them span Bo sin(alpha), else ``reason``.
    """
    groups = {}
    for row in rows:
        groups.setdefault(group_key(row, keys), []).append(row)
    out = []
    for key, members in groups.items():
        pts = [(number(r, "bo_sin_alpha"), number(r, "ca")) for r in members
               if r.get("plateau_reason") == "plateau" and (min_radius is None or number(r, "R") > min_radius)]
        pts = [p for p in pts if all(math.isfinite(x) for x in p)]
        fit = dict(zip(keys, key), n=len(pts), runs=len(members))
        try:
            x, y = (np.array(v) for v in zip(*pts)) if pts else (np.array([]), np.array([]))
            fit.update(dimensionless.fit_podgorski(y, x))
            fit["n"] = len(pts)
        except FitError as exc:
            fit["reason"] = str(exc)
        out.append(fit)
    return out


def velocity_ratios(rows, reference, match=("R", "s_sf", "alpha", "mu")):
    """Each run's drop velocity over that of its reference run, the same drop on the reference wall.

    Parameters
    ----------
    rows : list of dict
        Table rows (``v``, ``plateau_v_max``, ``plateau_reason`` and the ``match`` columns).
    reference : callable
        ``reference(row) -> bool``: the rows that are references (the dry wall, the smooth wall).
    match : tuple of str
        Columns a run and its reference share.

    Returns
    -------
    list of dict
        Per run that is not a reference and has one: ``name``, the ``match`` values, ``reference``
        (its name), ``v``, ``v_reference`` (h per time unit, the plateau velocity, else the largest
        velocity reached), ``ratio``, and ``kind``: ``"plateau"`` when both reached a plateau,
        ``"largest"`` when either did not (a ratio of largest velocities), ``"not moving"`` when the run
        never moved (ratio 0), ``"reference not moving"`` when its reference did not (no ratio), and
        ``"spread into a film"`` / ``"reference spread into a film"`` when a drop left none to follow (no ratio).
    """
    refs = {group_key(r, match): r for r in rows if reference(r)}
    out = []
    for row in rows:
        if reference(row):
            continue
        ref = refs.get(group_key(row, match))
        if ref is None:
            continue

        def speed(r):
            if r.get("plateau_reason") == "plateau":
                return number(r, "v"), True
            if moved(r):
                return number(r, "plateau_v_max"), False
            return 0.0, False

        v, vp = speed(row)
        v0, v0p = speed(ref)
        entry = dict(zip(match, group_key(row, match)), name=row.get("name"), reference=ref.get("name"), v=v,
                     v_reference=v0)
        if spread(ref):
            entry.update(ratio=float("nan"), kind="reference spread into a film")
        elif spread(row):
            entry.update(ratio=float("nan"), kind=SPREAD)
        elif not moved(ref):
            entry.update(ratio=float("nan"), kind="reference not moving")
        elif not moved(row):
            entry.update(ratio=0.0, kind="not moving")
        else:
            entry.update(ratio=v / v0 if v0 > 0 else float("nan"), kind="plateau" if vp and v0p else "largest")
        out.append(entry)
    return out


def regime_rows(sources, threshold=FILM_THRESHOLD, root="."):
    """One row per run of several tables: its surface, parameters, Re_max and regime (Fig. 16).

    Parameters
    ----------
    sources : list of dict
        ``table`` (a results CSV, relative to ``root``), and optionally ``surface`` (``dry`` or
        ``prewetted``: every row's; default from the row's ``prewet``), ``walls`` (only rows of these
        walls or entries), ``optional`` (a missing table is skipped, not an error).
    threshold : float
        Film threshold of :func:`classify`.

    Returns
    -------
    list of dict
        ``source``, ``name``, ``surface``, ``params``, ``wall``, ``s_sf``, ``theta0``, ``R``, ``alpha``,
        ``mu``, ``prewet``, ``re_max``, ``re_max_kind``, ``deposit_fraction`` (:func:`deposit_of`),
        ``deposit_from``, ``deposit_thickness``,
        ``trail_fraction_last``, ``regime``, ``core_hours`` (the run's cost).
    """
    out = []
    for src in sources:
        path = Path(root) / src["table"]
        if not path.is_file():
            if src.get("optional"):
                continue
            raise MissingFileError(f"regime source table {str(path)!r} does not exist (run its campaign first)")
        walls = src.get("walls")
        for row in read_table(path):
            wall = row.get("wall") or ""
            if walls and wall not in walls and row.get("entry", "") not in walls:
                continue
            value, kind = re_max(row)
            out.append({
                "source": src["table"], "name": row.get("name"),
                "surface": src.get("surface") or surface_of(row),
                "params": row.get("params") or "calibrated", "wall": wall or "flat",
                "s_sf": row.get("s_sf"), "theta0": row.get("theta0"), "R": row.get("R"), "alpha": row.get("alpha"),
                "mu": row.get("mu"), "prewet": row.get("prewet") or 0, "re_max": value, "re_max_kind": kind,
                "deposit_fraction": deposit_of(row)[0], "deposit_from": deposit_of(row)[1],
                "deposit_thickness": number(row, "deposit_thickness"),
                "trail_fraction_last": number(row, "trail_fraction_last"),
                "regime": classify(row, threshold), "core_hours": number(row, "core_hours"),
            })
    return out


#: the paper's statements on the regimes of Fig. 16 (section 5), each a test on the dry-wall runs:
#: (statement, which runs it speaks of, the regime it expects of them)
PAPER_REGIME_STATEMENTS = (
    ("no trailing films at 110 deg for every viscosity",
     lambda t, mu: abs(t - 110.0) < 1e-6, "no trailing film"),
    ("at 60-80 deg the drops of mu = 0.1 are free of trailing films",
     lambda t, mu: 60.0 <= t <= 80.0 and abs(mu - 0.1) < 1e-9, "no trailing film"),
    ("at 60-80 deg the drops of mu < 0.1 leave trailing films",
     lambda t, mu: 60.0 <= t <= 80.0 and mu < 0.1 - 1e-9, "trailing film"),
    ("below 80 deg with mu <= 0.03 all drops leave trailing films",
     lambda t, mu: t < 80.0 and mu <= 0.03 + 1e-9, "trailing film"),
)


def paper_regime_checks(rows):
    """The paper's regime statements (:data:`PAPER_REGIME_STATEMENTS`) against the dry-wall rows of
    :func:`regime_rows` that moved: per statement the runs it speaks of, how many agree, and which do not
    (``"no run"`` where the grid has none)."""
    out = []
    for text, applies, expected in PAPER_REGIME_STATEMENTS:
        runs = [r for r in rows if r["surface"] == "dry" and r["regime"] in ("no trailing film", "trailing film")
                and math.isfinite(number(r, "theta0")) and applies(number(r, "theta0"), number(r, "mu"))]
        disagree = [r["name"] for r in runs if r["regime"] != expected]
        out.append({"statement": text, "expected": expected, "runs": len(runs), "agree": len(runs) - len(disagree),
                    "disagree": disagree, "verdict": "no run" if not runs else
                    ("agrees" if not disagree else f"{len(disagree)} of {len(runs)} disagree")})
    return out


def regime_boundaries(rows):
    """Where the regime changes along Re, per column of the map (params, surface, s_sf), from its runs.

    Returns
    -------
    list of dict
        ``params``, ``surface``, ``s_sf``, ``re_low``, ``re_high`` (the measured Re range of the column's
        moving runs), ``boundary``: the Re between the largest film-free and the smallest filmed Re
        (their geometric mean) where every film-free run lies below every filmed one; ``"none"`` where
        all runs have one regime; ``"mixed"`` where the regimes overlap in Re; ``regimes`` (counts).
    """
    columns = {}
    for r in rows:
        if r["regime"] in ("no trailing film", "trailing film") and math.isfinite(number(r, "re_max")):
            columns.setdefault((r["params"], r["surface"], r["s_sf"]), []).append(r)
    out = []
    for (params, surface, s_sf), members in sorted(columns.items(), key=lambda kv: (kv[0][0], kv[0][1],
                                                                                     float(kv[0][2]))):
        free = [number(r, "re_max") for r in members if r["regime"] == "no trailing film"]
        film = [number(r, "re_max") for r in members if r["regime"] == "trailing film"]
        res = free + film
        entry = {"params": params, "surface": surface, "s_sf": s_sf, "re_low": min(res), "re_high": max(res),
                 "regimes": {"no trailing film": len(free), "trailing film": len(film)}}
        if not free or not film:
            entry["boundary"] = "none"
        elif max(free) < min(film):
            entry["boundary"] = math.sqrt(max(free) * min(film))
        else:
            entry["boundary"] = "mixed"
        out.append(entry)
    return out
