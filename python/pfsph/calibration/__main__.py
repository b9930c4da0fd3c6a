"""The calibration campaigns' commands, for the rules of workflow/rules/calibration.smk and for a look by hand.

    python -m pfsph.calibration list [CAMPAIGN [SIZE]]
    python -m pfsph.calibration run CAMPAIGN SIZE CASE --workdir DIR --json RECORD [--inputs DIR]
    python -m pfsph.calibration table --out CSV [--extra STEM=CSV ...] [--merge] RECORD ...
    python -m pfsph.calibration figures CAMPAIGN SIZE [--results DIR]

Run the campaigns themselves with ``pfsph campaign CAMPAIGN SIZE`` (Snakemake: resume, setup changes,
Slurm); ``run`` is one case of one.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..errors import report_errors
from . import CAMPAIGNS, cases, module, run, sizes, table, tables


def _list(args) -> int:
    names = [args.campaign] if args.campaign else list(CAMPAIGNS)
    for name in names:
        for size in ([args.size] if args.size else sizes(name)):
            grid = cases(name, size)
            print(f"{name} {size}: {len(grid)} cases")
            if args.campaign:
                for key, setup in grid.items():
                    print(f"  {key}  {setup}")
    return 0


def _figures(args) -> int:
    from ..workflow import load_config

    root = Path(args.results)
    config = load_config(Path(args.config))
    spec = tables(config, args.campaign, args.size)
    folder = root / Path(spec["table"]).parent / "figures"
    mod = module(args.campaign)
    if args.campaign == "film-map":
        print(mod.figures(root / spec["table"], args.size, folder, root / spec["extra"]["frames"]))
    elif args.campaign == "stability-map":
        for out in mod.figures(root / spec["table"], args.size, folder):
            print(out)
    else:
        raise SystemExit(f"error: campaign {args.campaign!r} draws no figures here (film-map, stability-map do)")
    return 0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m pfsph.calibration", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="action", required=True)
    q = sub.add_parser("list", help="the campaigns, their sizes and cases")
    q.add_argument("campaign", nargs="?", choices=list(CAMPAIGNS))
    q.add_argument("size", nargs="?")
    q.set_defaults(func=_list)
    q = sub.add_parser("run", help="run one case and write its record (JSON)")
    q.add_argument("campaign", choices=list(CAMPAIGNS))
    q.add_argument("size")
    q.add_argument("case")
    q.add_argument("--workdir", required=True, help="the case's run folder")
    q.add_argument("--json", required=True, help="the record to write")
    q.add_argument("--inputs", help="the folder of the decks (default: inputs/ as pfsph finds it)")
    q.set_defaults(func=lambda a: run(a.campaign, a.size, a.case, a.workdir, a.json, a.inputs) and 0)
    q = sub.add_parser("table", help="a size's table from the records of its cases, in the order given")
    q.add_argument("records", nargs="+")
    q.add_argument("--out", required=True)
    q.add_argument("--extra", action="append", default=[], metavar="STEM=CSV", help="an extra table of the records")
    q.add_argument("--merge", action="store_true",
                   help="replace the rows of the records' cases in the tables as they are, keep the others")
    q.set_defaults(func=lambda a: table(a.records, a.out, dict(e.split("=", 1) for e in a.extra), a.merge) and 0)
    q = sub.add_parser("figures", help="draw a size's figures from its tables (film-map, stability-map)")
    q.add_argument("campaign", choices=list(CAMPAIGNS))
    q.add_argument("size")
    q.add_argument("--results", default="results", help="the results folder (default results)")
    q.add_argument("--config", default="config/config.yaml", help="the campaign configuration")
    q.set_defaults(func=_figures)
    args = p.parse_args(argv)
    return report_errors(lambda: args.func(args))


if __name__ == "__main__":
    sys.exit(main())
