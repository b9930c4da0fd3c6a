"""The calibration campaigns: what each case runs and measures; Snakemake runs them (workflow/rules/calibration.smk).

Every calibration campaign is a module of this package with one interface:

``SIZES``
    The sizes it has (``smoke`` for CI, then ``laptop`` or the sizes of its sequences); config/config.yaml's
    ``calibration`` section names the table each size writes.
``cases(size)``
    The cases of a size, in the order the table lists them: ``{name: setup}``.  A name is built from the
    physical parameters of the case; its setup (JSON) is what it runs, deck variables and scene, so that a
    changed setup runs the case again (Snakemake's params trigger) in a fresh folder (:func:`run`).
``run_case(size, name, work, table)``
    Runs the case in its folder ``work`` and appends its row(s) to ``table`` (a
    :class:`pfsph.campaign.ResultsTable`), each row with its physical parameters, its measurement and its
    cost (``wall_s`` or ``wall_s_case``, ``cores``).
``EXTRA`` (optional)
    Names of further tables a case writes into its folder as ``<extra>.csv`` (the film map's frames,
    the structure's curves).
``needs(size, name)``, ``ranks(size, name)`` (optional)
    The cases whose folders a case reads (they run first: the reduced wall's comparisons with the full
    wall), and the MPI ranks of a case (default 1).

The campaigns (:data:`CAMPAIGNS`): ``sigma-drop`` (free drops: sigma(R), Fig. 2, with the density profiles and
the pressure in shells), ``sigma-slab`` (planar slabs: sigma(s_ff) and its setup spread),
``contact-angle`` (theta0(s_sf), section 3.2), ``low-angles`` (other walls for the paper's 25 and 40 deg),
``film-map`` (films on prewetted walls, Fig. 12 as a map), ``stability-map`` (docs/stability.md),
``convergence`` (the resolution and hold sequences of docs/convergence.md) and ``structure`` (is the fluid at
rest a liquid: docs/model.md section 11), ``reduced-wall`` (the reduced rough wall against the full one)
and ``viscosity`` (the shear viscosity of fluctuating pfsph from decaying shear waves: docs/model.md
section 12).

:func:`run` is one case (the rule ``calibration_case``: ``python -m pfsph.calibration run ...``), :func:`table`
the size's table from the cases' records (the table rules), in case order, so it is the same whatever order
the cases finished in.
"""

from __future__ import annotations

import csv
import importlib
import json
import os
import platform
import shutil
import time
from pathlib import Path

from ..campaign import ResultsTable, children_cpu_seconds
from ..lammps_log import without_source_location
from ..errors import ParameterError

#: campaign name -> module of this package
CAMPAIGNS = {
    "sigma-drop": "sigma_drop",
    "sigma-slab": "sigma_slab",
    "contact-angle": "contact_angle",
    "low-angles": "low_angles",
    "film-map": "film_stability",
    "stability-map": "stability_map",
    "convergence": "convergence",
    "structure": "structure",
    "reduced-wall": "reduced_wall",
    "viscosity": "viscosity",
}
#: the columns :func:`run` adds to every row
RECORD = ("campaign", "size", "case", "host")
#: the folder of the decks a case copies (:func:`copy_deck`): the checkout's inputs/ (``run --inputs``), else
#: where :func:`pfsph.decks.find_deck` finds them
_INPUTS: list = []


def module(campaign: str):
    """The module of ``campaign`` (a ParameterError naming the known ones for another name)."""
    if campaign not in CAMPAIGNS:
        raise ParameterError(f"unknown calibration campaign {campaign!r}: choose one of {', '.join(CAMPAIGNS)}")
    return importlib.import_module(f"{__name__}.{CAMPAIGNS[campaign]}")


def sizes(campaign: str) -> tuple:
    return tuple(module(campaign).SIZES)


def cases(campaign: str, size: str) -> dict:
    """``{name: setup}`` of ``campaign`` at ``size`` (a ParameterError for a size it does not have)."""
    mod = module(campaign)
    if size not in mod.SIZES:
        raise ParameterError(f"calibration campaign {campaign!r} has no size {size!r}: choose one of "
                             f"{', '.join(mod.SIZES)}")
    return mod.cases(size)


def setup_text(campaign: str, size: str, name: str) -> str:
    """The setup of one case as canonical JSON (the rule's rerun trigger and the folder's ``setup.json``)."""
    all_cases = cases(campaign, size)
    if name not in all_cases:
        raise ParameterError(f"calibration campaign {campaign!r} at size {size!r} has no case {name!r}: "
                             f"choose one of {', '.join(all_cases)}")
    return json.dumps(all_cases[name], sort_keys=True, default=str)


def extras(campaign: str) -> tuple:
    return tuple(getattr(module(campaign), "EXTRA", ()))


def needs(campaign: str, size: str, name: str) -> list:
    """The cases whose folders case ``name`` reads: they run before it."""
    mod = module(campaign)
    return list(mod.needs(size, name)) if hasattr(mod, "needs") else []


def ranks(campaign: str, size: str, name: str) -> int:
    """MPI ranks of case ``name`` (the rule's threads)."""
    mod = module(campaign)
    return int(mod.ranks(size, name)) if hasattr(mod, "ranks") else 1


def tables(config: dict, campaign: str, size: str) -> dict:
    """``{"table": path, "extra": {stem: path}, "runtime": min, "mem_mb": MB}`` of ``campaign`` at ``size`` in
    the campaign configuration's ``calibration`` section (config/config.yaml), the paths relative to
    ``config["results"]``; a ParameterError for a campaign or size the config or the package lacks, or
    extra tables other than those the campaign writes."""
    section = config.get("calibration") or {}
    if campaign not in section:
        raise ParameterError(f"config/config.yaml has no calibration campaign {campaign!r}: choose one of "
                             f"{', '.join(section) or '(none)'}")
    have = section[campaign]["sizes"]
    if size not in have:
        raise ParameterError(f"calibration campaign {campaign!r} has no size {size!r} in config/config.yaml: "
                             f"choose one of {', '.join(have)}")
    cases(campaign, size)  # the package has the size too
    spec = dict(have[size])
    spec["extra"] = dict(spec.get("extra") or {})
    if set(spec["extra"]) != set(extras(campaign)):
        raise ParameterError(f"config/config.yaml calibration/{campaign}/sizes/{size}/extra: the campaign writes "
                             f"the extra tables {', '.join(extras(campaign)) or '(none)'}, the config names "
                             f"{', '.join(spec['extra']) or '(none)'}")
    return spec



def _retire(work: Path, setup: str) -> Path | None:
    """A folder that ran another setup goes to ``<work>.stale.<k>/``: a changed case starts afresh and the old
    files stay for the user.  Returns the new place, or None."""
    record = work / "setup.json"
    if not work.is_dir() or not any(work.iterdir()):
        return None
    if record.is_file() and record.read_text(encoding="utf-8").strip() == setup:
        return None
    k = 1
    while work.with_name(f"{work.name}.stale.{k}").exists():
        k += 1
    dest = work.with_name(f"{work.name}.stale.{k}")
    os.replace(work, dest)
    return dest


def run(campaign: str, size: str, name: str, work: str | Path, out: str | Path, inputs: str | Path | None = None) -> dict:
    """Run one case in ``work`` and write its record ``out`` (JSON: setup, rows, extra tables) atomically.

    A folder left by a killed attempt of the same setup is reused, so a case whose module resumes (the
    film map, from its restart files) goes on from there; any other module runs the case again.  Rows an
    attempt had written are dropped first.
    """
    mod = module(campaign)
    setup = setup_text(campaign, size, name)
    _INPUTS[:] = [Path(inputs).resolve()] if inputs else []
    work = Path(work).resolve()
    stale = _retire(work, setup)
    if stale is not None:
        print(f"{work}: another setup ran here; its files moved to {stale}", flush=True)
    work.mkdir(parents=True, exist_ok=True)
    (work / "setup.json").write_text(setup + "\n", encoding="utf-8")
    table = ResultsTable(work / "rows.csv")
    for stem in ("rows", *extras(campaign)):
        (work / f"{stem}.csv").unlink(missing_ok=True)
    cpu0, t0 = children_cpu_seconds(), time.perf_counter()
    mod.run_case(size, name, work, table)
    wall_s, core_s = time.perf_counter() - t0, children_cpu_seconds() - cpu0
    rows = table.rows()
    if not rows:
        raise ParameterError(f"{campaign} case {name!r} wrote no row")
    host = platform.node()
    for row in rows:
        for key, value in row.items():  # an ERROR line quoted in a row: without the checkout's path
            if isinstance(value, str) and (".cpp:" in value or ".h:" in value):
                row[key] = without_source_location(value)
        if not row.get("wall_s") and not row.get("wall_s_case"):
            row["wall_s"] = f"{wall_s:.6g}"
        if not row.get("core_s") and not row.get("core_s_case"):
            row["core_s_case" if len(rows) > 1 else "core_s"] = f"{core_s:.6g}"
        row.setdefault("cores", "1")
        row.update(campaign=campaign, size=size, case=row.get("case") or name, host=host)
    record = {"campaign": campaign, "size": size, "case": name, "setup": json.loads(setup), "rows": rows,
              "extra": {stem: ResultsTable(work / f"{stem}.csv").rows() for stem in extras(campaign)},
              "wall_s": wall_s, "core_s": core_s}
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp")
    tmp.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
    os.replace(tmp, out)
    return record


def write_csv(path: str | Path, rows: list) -> Path:
    """``rows`` (dicts) to ``path``, the header the union of their keys in first-seen order, atomically (no
    rows: an empty file)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    keys = list(dict.fromkeys(k for r in rows for k in r))
    tmp = path.with_suffix(".tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        if keys:
            writer = csv.DictWriter(fh, fieldnames=keys, restval="")
            writer.writeheader()
            writer.writerows(rows)
    os.replace(tmp, path)
    return path


def table(records: list, out: str | Path, extra_out: dict | None = None, merge: bool = False) -> Path:
    """The table ``out`` from the case records (JSON files of :func:`run`), in the order given; each extra
    table (``{stem: path}``) from the records' extra tables.

    With ``merge``, the records' rows replace those of their cases in the tables as they are (a row of the
    case, by its ``case`` column or its name), in place, and the other rows stay: one case run again by hand
    (``python -m pfsph.calibration run``) into a committed table whose other cases have no record here.
    """
    loaded = [json.loads(Path(r).read_text(encoding="utf-8")) for r in records]
    names = [row["name"] for rec in loaded for row in rec["rows"]]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ParameterError(f"rows named twice in {out}: {', '.join(twice)}")
    cases_run = {rec["case"] for rec in loaded}

    def combined(path, new):
        if not merge or not Path(path).is_file():
            return new
        old = ResultsTable(path).rows()
        mine = [k for k, r in enumerate(old) if r.get("name") in names or r.get("case") in cases_run
                or r.get("run") in cases_run]
        at = mine[0] if mine else len(old)
        kept = [r for k, r in enumerate(old) if k not in set(mine)]
        at -= sum(1 for k in mine if k < at)
        return kept[:at] + new + kept[at:]

    write_csv(out, combined(out, [row for rec in loaded for row in rec["rows"]]))
    for stem, path in (extra_out or {}).items():
        write_csv(path, combined(path, [row for rec in loaded for row in rec["extra"].get(stem, [])]))
    return Path(out)


def deck_path(name: str) -> Path:
    """``inputs/<name>``: in the folder :func:`run` was given, else where :func:`pfsph.decks.find_deck` finds it."""
    from ..decks import find_deck

    if _INPUTS and (_INPUTS[0] / name).is_file():
        return _INPUTS[0] / name
    return find_deck(name)


def copy_deck(name: str, work: Path) -> Path:
    """A snapshot of ``inputs/<name>`` in the run folder (LAMMPS re-reads a deck at every jump); the deck
    finds its include files in the folder it came from (``-var inputs``, :func:`inputs_var`)."""
    deck = Path(work) / name
    shutil.copyfile(deck_path(name), deck)
    return deck


def inputs_var(name: str) -> dict:
    """``{"inputs": folder}`` of the deck ``name`` (its include files), for the deck variables."""
    return {"inputs": str(deck_path(name).parent)}
