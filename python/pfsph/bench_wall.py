"""Wall economy benchmark: what a flat wall costs a drop, with and without ``fix pfsph/wall/active``.

A drop of radius R rests on a flat wall (``pfsph.scene``: the lattice drop at its resting position,
one spacing above the wall's top layer) and runs ``inputs/sliding_drop.lmp``'s first stage
(equilibration: no gravity, no fluid-solid attraction) for ``--steps`` steps.  Three variants of each
case:

* ``no``: the whole wall binned, listed and sent (``-var economy no``);
* ``yes``: the wall economy (``-var economy yes``: only wall atoms near the fluid are listed);
* ``free``: the same drop without a wall, in its own box (the fluid-only baseline);
* ``store`` (only with ``--variants``): the economy and the wall store (``-var economy yes -var
  wallstore yes``: wall atoms far from the fluid also leave LAMMPS's atom arrays).

Two sets of cases: the paper's domain (128 x 64 h, flat wall, 472 k wall particles) at the drop
radii of the paper's sliding runs (1.77, 2.5, 3.5, 4.31, 5.85 h), and a wall-area sweep at R = 2 h
(16 x 16, 32 x 32, 64 x 64, 128 x 64 h).  The time per step is LAMMPS's loop time over the steps
(setup excluded).  The wall share of a step is ``(t_wall - t_free) / t_wall``: everything the wall
adds, the fluid-wall pairs of the contact included.

Machines are noisy (shared vCPUs), so the runs are **interleaved and repeated**: each round runs
every (case, variant) once, in an order that rotates from round to round, ``--repeats`` rounds
(default 3).  Shares and speed-ups are taken **within each round** and summarised by their median
and range.  Every run becomes one CSV row (``--csv``, default
``results/performance/wall_economy.csv``); ``--plot PNG`` draws the shares (CPU-time basis, below) from that CSV.

    python -m pfsph.bench_wall [--steps 200] [--repeats 3] [--csv FILE] [--plot PNG] [--extras]
    python -m pfsph.bench_wall --variants yes store free --radii 1.77 2.5 --areas   # the store
    python -m pfsph.bench_wall --plot-only results/performance/wall_economy.csv --plot out.png

``--extras`` (or ``--only-extras``) adds three comparisons, interleaved and repeated the same way:
R = 1.77 h on a 16 x 16 h wall against the free drop (what the fluid-wall contact alone costs), the
paper's wall without its deepest layer (which no fluid particle above the wall reaches) against the
scene's wall, both with the economy, and a free drop of R = 3.5 h with its particles shuffled, run
with atom sorting (``economy no``) and without (``economy yes``: LAMMPS does not sort with
``atom_modify first``).

The tables are printed twice: from LAMMPS's loop times, and from the loop times times the run's
CPU share ("% CPU use"), which leaves out the time other processes held the core.

Nothing is asserted: this is a measurement.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import re
import statistics
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import scene
from .errors import LogError
from .lammps_log import loop_summary
from .run import run_deck
from .decks import find_deck
from .timing import machine, rounds_order, write_rows

DECK = "sliding_drop.lmp"
#: the paper's domain for the sliding drops (section 4.2), h
PAPER_BOX = (128.0, 64.0)
#: drop radii of the paper's sliding runs, h
PAPER_RADII = (1.77, 2.5, 3.5, 4.31, 5.85)
#: wall areas of the sweep (LX, LY), h, and its drop radius, h
AREAS = ((16.0, 16.0), (32.0, 32.0), (64.0, 64.0), (128.0, 64.0))
AREA_RADIUS = 2.0
VARIANTS = ("no", "yes", "free")
#: every variant a run can be (--variants): the default three and the wall store
ALL_VARIANTS = ("no", "yes", "store", "free")
#: the goal of issue 12: the wall takes less than this share of a step
GOAL = 0.10

ACTIVE_RE = re.compile(r"WALL ECONOMY: (\d+) of (\d+) wall atoms active at the end")
STORED_RE = re.compile(r"at most (\d+) stored at once")

CSV_FIELDS = ["set", "radius", "lx", "ly", "fluid", "wall", "variant", "round", "steps", "loop_s",
              "ms_per_step", "cpu_pct", "pair_s", "neigh_s", "comm_s", "modify_s", "other_s", "builds",
              "active_wall", "stored_peak"]


@dataclass(frozen=True)
class Case:
    """One drop on one wall: ``set`` is ``size`` (paper domain) or ``area`` (the sweep)."""

    set: str
    radius: float
    lx: float
    ly: float

    @property
    def label(self) -> str:
        return f"R={self.radius:g} {self.lx:g}x{self.ly:g}"


def cases(radii=PAPER_RADII, areas=AREAS, area_radius=AREA_RADIUS) -> list[Case]:
    """The paper-domain cases, one per radius, then the area sweep at ``area_radius``."""
    out = [Case("size", float(r), *PAPER_BOX) for r in radii]
    out += [Case("area", float(area_radius), float(lx), float(ly)) for lx, ly in areas]
    return out


def write_scenes(items: list[Case], folder: Path) -> dict:
    """Data files of every case and of the free drop of every radius: ``{key: (path, counts)}``.

    Keys are ``(case, "wall")`` and ``(radius, "free")``.
    """
    out = {}
    for case in items:
        drop = scene.droplet(radius=case.radius)
        if (case.radius, "free") not in out:
            path = folder / f"free_R{case.radius:g}.data"
            drop.write(path)
            out[(case.radius, "free")] = (path, drop.counts())
        both = scene.place_droplet(scene.flat_wall(case.lx, case.ly), drop)
        path = folder / f"wall_R{case.radius:g}_{case.lx:g}x{case.ly:g}.data"
        both.write(path)
        out[(case, "wall")] = (path, both.counts())
    return out


def without_deepest_layer(s):
    """The scene without its deepest wall layer (flat wall): the layer a fluid particle above the
    wall's top layer never reaches (it lies more than h below the top layer)."""
    wall = s.types == scene.WALL
    zmin = s.positions[wall, 2].min()
    keep = ~(wall & (s.positions[:, 2] < zmin + 1e-6))
    return dataclasses.replace(s, positions=s.positions[keep], types=s.types[keep])


def shuffled(s, seed=1):
    """The scene with its particles in random order: a drop whose particles have mixed."""
    order = np.random.default_rng(seed).permutation(len(s.types))
    return dataclasses.replace(s, positions=s.positions[order], types=s.types[order])


#: the extra comparisons (``--extras``): label -> (scene builder, variants, what it measures)
EXTRAS = {
    "contact": (lambda: scene.place_droplet(scene.flat_wall(16.0, 16.0), scene.droplet(radius=1.77)),
                ("no", "yes"), "R = 1.77 h on a 16 x 16 h wall: the fluid-wall contact without a large wall"),
    "free": (lambda: scene.droplet(radius=1.77), ("free",), "R = 1.77 h, no wall: the baseline of contact"),
    "layers5": (lambda: scene.place_droplet(scene.flat_wall(*PAPER_BOX), scene.droplet(radius=1.77)),
                ("yes",), "R = 1.77 h on the paper's wall, 5 layers (the scene's wall)"),
    "layers4": (lambda: without_deepest_layer(
                    scene.place_droplet(scene.flat_wall(*PAPER_BOX), scene.droplet(radius=1.77))),
                ("yes",), "R = 1.77 h on the paper's wall without its deepest layer"),
    "shuffled": (lambda: shuffled(scene.droplet(radius=3.5)), ("no", "yes"),
                 "R = 3.5 h free drop in random order: sorted (economy no) or not (economy yes)"),
}


def run_extras(repeats: int, steps: int, folder: Path) -> list[dict]:
    """The extra comparisons, interleaved and repeated as the main set; one row per run."""
    data = {}
    for label, (build, _, _) in EXTRAS.items():
        s = build()
        path = folder / f"extra_{label}.data"
        s.write(path)
        data[label] = (path, s.counts())
    keys = [(label, v) for label, (_, variants, _) in EXTRAS.items() for v in variants]
    rows = []
    for rnd in range(repeats):
        for label, variant in rounds_order(keys, rnd):
            path, counts = data[label]
            res = run_case(path, variant, steps, folder / "run")
            rows.append({"extra": label, "variant": variant, "round": rnd, "fluid": counts["fluid"],
                         "wall": counts["wall"], **res})
            print(f"  round {rnd + 1}: extra {label:9s} {variant:4s}: {res['ms_per_step']:8.2f} ms/step",
                  flush=True)
    return rows


def format_extras(rows: list[dict], basis: str = "wall") -> str:
    """Median time per step of each extra (label, variant), and the ratios within rounds."""
    by = {}
    for r in rows:
        by.setdefault((r["extra"], r["variant"]), {})[int(r["round"])] = step_ms(r, basis)
    out = [f"\nextras: ms per step ({'loop time' if basis == 'wall' else 'loop time x CPU share'}), "
           "median (range) of rounds", "| case | economy | fluid | wall | ms per step |", "|---|---|---|---|---|"]
    counts = {(r["extra"], r["variant"]): (r["fluid"], r["wall"]) for r in rows}
    for key, vals in by.items():
        st = _stats(list(vals.values()))
        out.append(f"| {key[0]} | {key[1]} | {counts[key][0]} | {counts[key][1]} | "
                   f"{st['median']:.2f} ({st['min']:.2f} to {st['max']:.2f}) |")

    def ratio(a, b):
        common = sorted(set(by.get(a, {})) & set(by.get(b, {})))
        if not common:
            return "-"
        st = _stats([by[a][k] / by[b][k] for k in common])
        return f"{st['median']:.3f} ({st['min']:.3f} to {st['max']:.3f})"

    def share(a, b):
        common = sorted(set(by.get(a, {})) & set(by.get(b, {})))
        if not common:
            return "-"
        st = _stats([(by[a][k] - by[b][k]) / by[a][k] for k in common])
        return f"{100 * st['median']:.1f} % ({100 * st['min']:.1f} to {100 * st['max']:.1f})"

    out.append(f"contact share on the 16 x 16 h wall, economy: {share(('contact', 'yes'), ('free', 'free'))}; "
               f"no economy: {share(('contact', 'no'), ('free', 'free'))}")
    out.append(f"4 layers / 5 layers (economy): {ratio(('layers4', 'yes'), ('layers5', 'yes'))}")
    out.append(f"shuffled free drop, unsorted (economy) / sorted: {ratio(('shuffled', 'yes'), ('shuffled', 'no'))}")
    return "\n".join(out)


def parse_log(text: str) -> dict:
    """Loop time, timer sections (average over ranks, s), neighbour builds and active wall atoms."""
    try:
        loop = loop_summary(text)
    except LogError as exc:
        raise LogError(f"wall benchmark run: {exc}") from None
    active = ACTIVE_RE.search(text)
    stored = STORED_RE.search(text)
    return {"loop_s": loop.seconds, "steps": loop.steps, "cpu_pct": loop.cpu_pct,
            **{f"{k}_s": loop.sections.get(k, float("nan")) for k in ("pair", "neigh", "comm", "modify", "other")},
            "builds": loop.builds,
            "active_wall": int(active.group(1)) if active else -1,
            "stored_peak": int(stored.group(1)) if stored else -1}


def run_case(data: Path, variant: str, steps: int, workdir: Path) -> dict:
    """One run of the deck's first stage on ``data``; ``variant`` is no, yes, store or free."""
    variables = {"data": data, "economy": "yes" if variant in ("yes", "store") else "no",
                 "wallstore": "yes" if variant == "store" else "no", "eq": steps,
                 "land": 0, "settle": 0, "hold": 0, "tilt": 0, "steps": 0, "every": steps,
                 "restart_every": 10 * steps}
    run = run_deck(find_deck(DECK), workdir, variables=variables, log_name="log.lammps", timeout=3600)
    result = parse_log(run.output)
    result["ms_per_step"] = 1e3 * result["loop_s"] / result["steps"]
    return result


def _stats(values: list[float]) -> dict:
    values = sorted(values)
    return {"median": statistics.median(values), "min": values[0], "max": values[-1], "n": len(values)}


def step_ms(row: dict, basis: str = "wall") -> float:
    """Time per step of a run, ms: LAMMPS's loop (wall-clock) time, or that times its CPU share.

    On a shared machine the loop time of a run includes the time other processes held its core;
    ``cpu`` counts only the time the run itself was on a CPU (LAMMPS's "% CPU use" of the loop).
    """
    ms = float(row["ms_per_step"])
    return ms * float(row["cpu_pct"]) / 100.0 if basis == "cpu" else ms


def summarise(rows: list[dict], basis: str = "wall") -> list[dict]:
    """Per case: median time per step of each variant, and the wall shares and speed-up within rounds.

    The variants of a case are those its rounds ran (``free`` and ``yes`` are needed); a share or
    speed-up whose variant did not run is None.
    """
    by_case: dict = {}
    for r in rows:
        key = (r["set"], float(r["radius"]), float(r["lx"]), float(r["ly"]))
        by_case.setdefault(key, {}).setdefault(int(r["round"]), {})[r["variant"]] = r
    table = []
    for (kind, radius, lx, ly), rounds in by_case.items():
        ran = [v for v in ALL_VARIANTS if any(v in rd for rd in rounds.values())]
        if "free" not in ran or "yes" not in ran:
            continue
        full = [rd for rd in rounds.values() if all(v in rd for v in ran)]
        if not full:
            continue
        ms = {v: _stats([step_ms(rd[v], basis) for rd in full]) for v in ran}

        def share(v):
            if v not in ran:
                return None
            return _stats([(step_ms(rd[v], basis) - step_ms(rd["free"], basis)) / step_ms(rd[v], basis)
                           for rd in full])

        first = full[0]
        table.append({
            "set": kind, "radius": radius, "lx": lx, "ly": ly,
            "fluid": int(first["yes"]["fluid"]), "wall": int(first["yes"]["wall"]),
            "active_wall": int(first["yes"]["active_wall"]),
            "ms": ms, "share_no": share("no"), "share_yes": share("yes"), "share_store": share("store"),
            "speedup": _stats([step_ms(rd["no"], basis) / step_ms(rd["yes"], basis) for rd in full])
            if "no" in ran else None,
            "speedup_store": _stats([step_ms(rd["yes"], basis) / step_ms(rd["store"], basis) for rd in full])
            if "store" in ran else None,
            "builds": int(first["yes"]["builds"]),
        })
    return table


EXTRA_FIELDS = ["extra", "variant", "round", "fluid", "wall", "steps", "loop_s", "ms_per_step", "cpu_pct",
                "pair_s", "neigh_s", "comm_s", "modify_s", "other_s", "builds", "active_wall"]




def read_csv(path: Path) -> list[dict]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def format_table(table: list[dict], basis: str = "wall") -> str:
    """The summary as markdown tables, one per set."""
    def pct(s):
        if s is None:
            return "-"
        return f"{100 * s['median']:.1f} ({100 * s['min']:.1f} to {100 * s['max']:.1f})"

    def med(t, v):
        return f"{t['ms'][v]['median']:.2f}" if v in t["ms"] else "-"

    def times(s):
        return "-" if s is None else f"{s['median']:.2f}"

    out = []
    for kind, title in (("size", "paper domain 128 x 64 h"), ("area", "wall-area sweep")):
        rows = [t for t in table if t["set"] == kind]
        if not rows:
            continue
        what = "loop time" if basis == "wall" else "loop time x CPU share"
        out.append(f"\n{title}: ms per step ({what}), median of rounds; wall share (t_wall - t_free) / t_wall, "
                   "median (range) over rounds")
        store = any("store" in t["ms"] for t in rows)
        out.append("| R (h) | wall (h x h) | fluid | wall particles | active wall (end) | free | no economy | "
                   "economy | share, no economy (%) | share, economy (%) | speed-up |"
                   + (" economy + store | share, economy + store (%) | economy / store |" if store else ""))
        out.append("|---|---|---|---|---|---|---|---|---|---|---|" + ("---|---|---|" if store else ""))
        for t in rows:
            line = (f"| {t['radius']:g} | {t['lx']:g} x {t['ly']:g} | {t['fluid']} | {t['wall']} | "
                    f"{t['active_wall']} | {med(t, 'free')} | {med(t, 'no')} | "
                    f"{med(t, 'yes')} | {pct(t['share_no'])} | {pct(t['share_yes'])} | "
                    f"{times(t['speedup'])} |")
            if store:
                line += f" {med(t, 'store')} | {pct(t['share_store'])} | {times(t['speedup_store'])} |"
            out.append(line)
    return "\n".join(out)


def plot(table: list[dict], path: Path, basis: str = "cpu") -> Path:
    """Wall share against wall area (sweep) and against drop radius (paper domain), with and without.

    ``table`` is :func:`summarise`'s, on the time ``basis`` named in the axis label.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.6), sharey=True)
    panels = (("area", lambda t: t["lx"] * t["ly"], "wall, h x h (area, h$^2$); R = 2 h", True),
              ("size", lambda t: t["radius"], "drop radius R (h), 128 x 64 h wall", False))
    for ax, (kind, xof, xlabel, logx) in zip(axes, panels):
        rows = sorted((t for t in table if t["set"] == kind), key=xof)
        if not rows:
            ax.set_visible(False)
            continue
        xs = [xof(t) for t in rows]
        for key, label, style in (("share_no", "whole wall listed (economy no)", "o-"),
                                  ("share_yes", "wall economy (economy yes)", "s-"),
                                  ("share_store", "wall economy and store (wallstore yes)", "^-")):
            if any(t.get(key) is None for t in rows):
                continue
            med = [100 * t[key]["median"] for t in rows]
            lo = [100 * (t[key]["median"] - t[key]["min"]) for t in rows]
            hi = [100 * (t[key]["max"] - t[key]["median"]) for t in rows]
            ax.errorbar(xs, med, yerr=[lo, hi], fmt=style, capsize=3, label=label)
        ax.axhline(100 * GOAL, color="grey", ls="--", lw=1, label="goal: 10 %")
        if logx:
            ax.set_xscale("log")
            ax.set_xticks(xs, [f"{t['lx']:g} x {t['ly']:g}\n({xof(t):g})" for t in rows])
            ax.minorticks_off()
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
    shown = [ax for ax in axes if ax.get_visible()]
    if shown:
        what = "CPU time" if basis == "cpu" else "loop time"
        shown[0].set_ylabel(f"wall share of a step (%, {what})")
        shown[0].set_ylim(bottom=min(0.0, shown[0].get_ylim()[0]), top=100.0)
        shown[0].legend(fontsize=8, loc="center right")
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None, prog: str = "python -m pfsph.bench_wall") -> int:
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=200, help="time steps per run (default 200)")
    parser.add_argument("--repeats", type=int, default=3, help="rounds of interleaved runs (default 3)")
    parser.add_argument("--radii", type=float, nargs="+", default=list(PAPER_RADII),
                        help="drop radii on the paper's domain, h (default: the paper's)")
    parser.add_argument("--areas", type=float, nargs="*", default=[v for a in AREAS for v in a],
                        metavar="L", help="wall sizes of the sweep as LX LY pairs, h")
    parser.add_argument("--area-radius", type=float, default=AREA_RADIUS, help="drop radius of the sweep, h")
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=ALL_VARIANTS,
                        help="variants to run (default: no yes free; store: the economy and the wall store); "
                             "yes and free are always run")
    parser.add_argument("--csv", type=Path, default=Path("results/performance/wall_economy.csv"),
                        help="CSV of every run (default results/performance/wall_economy.csv)")
    parser.add_argument("--plot", type=Path, help="draw the wall shares into this PNG")
    parser.add_argument("--plot-only", type=Path, metavar="CSV", help="no runs: summarise and plot this CSV")
    parser.add_argument("--extras", action="store_true",
                        help="also: the contact of a small wall, the wall without its deepest layer, and "
                             "a shuffled free drop sorted or not (CSV: --csv with suffix _extras)")
    parser.add_argument("--only-extras", action="store_true", help="the extras only")
    args = parser.parse_args(argv)

    extras_csv = args.csv.with_name(args.csv.stem + "_extras.csv")
    if args.plot_only:
        rows = read_csv(args.plot_only)
        for basis in ("wall", "cpu"):
            print(format_table(summarise(rows, basis), basis))
        extra = args.plot_only.with_name(args.plot_only.stem + "_extras.csv")
        if extra.is_file():
            for basis in ("wall", "cpu"):
                print(format_extras(read_csv(extra), basis))
        if args.plot:
            print(f"figure: {plot(summarise(rows, 'cpu'), args.plot)}")
        return 0
    if args.only_extras:
        with tempfile.TemporaryDirectory(prefix="pfsph-bench-wall-") as tmp:
            rows = run_extras(args.repeats, args.steps, Path(tmp))
        write_rows(extras_csv, rows, EXTRA_FIELDS)
        for basis in ("wall", "cpu"):
            print(format_extras([{k: str(v) for k, v in r.items()} for r in rows], basis))
        return 0
    if args.steps < 1 or args.repeats < 1 or len(args.areas) % 2:
        parser.error("need --steps >= 1, --repeats >= 1 and --areas as LX LY pairs")
    variants = [v for v in ALL_VARIANTS if v in set(args.variants) | {"yes", "free"}]
    areas = list(zip(args.areas[::2], args.areas[1::2]))
    items = cases(args.radii, areas, args.area_radius)
    keys = [(c, v) for c in items for v in variants]
    host = machine()
    print(f"wall economy benchmark: {len(items)} cases x {len(variants)} variants ({' '.join(variants)}), "
          f"{args.steps} steps each, "
          f"{args.repeats} interleaved rounds")
    print(f"machine: {host['cpu']}, {host['cores']} cores; 1 MPI rank, 1 thread")
    rows = []
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="pfsph-bench-wall-") as tmp:
        tmp = Path(tmp)
        scenes = write_scenes(items, tmp)
        for rnd in range(args.repeats):
            for case, variant in rounds_order(keys, rnd):
                data, counts = scenes[(case.radius, "free")] if variant == "free" else scenes[(case, "wall")]
                res = run_case(data, variant, args.steps, tmp / "run")
                row = {"set": case.set, "radius": case.radius, "lx": case.lx, "ly": case.ly,
                       "fluid": counts["fluid"], "wall": counts["wall"] if variant != "free" else 0,
                       "variant": variant, "round": rnd, **res}
                rows.append(row)
                print(f"  round {rnd + 1}: {case.label:18s} {variant:5s}: {res['ms_per_step']:8.2f} ms/step, "
                      f"{res['cpu_pct']:.0f} % CPU, {res['builds']} builds, active wall {res['active_wall']}, "
                      f"stored {res['stored_peak']}", flush=True)
        extra_rows = run_extras(args.repeats, args.steps, tmp) if args.extras else []
    print(f"\n{len(rows) + len(extra_rows)} runs in {time.perf_counter() - start:.0f} s")
    write_rows(args.csv, rows, CSV_FIELDS)
    if extra_rows:
        write_rows(extras_csv, extra_rows, EXTRA_FIELDS)
    rows = [{k: str(v) for k, v in r.items()} for r in rows]
    for basis in ("wall", "cpu"):
        print(format_table(summarise(rows, basis), basis))
        if extra_rows:
            print(format_extras([{k: str(v) for k, v in r.items()} for r in extra_rows], basis))
    if args.plot:
        print(f"figure: {plot(summarise(rows, 'cpu'), args.plot)}")
    return 0


if __name__ == "__main__":
    from .errors import report_errors

    sys.exit(report_errors(main))
