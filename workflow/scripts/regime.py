#!/usr/bin/env python3
"""The regime table of Fig. 16: one row per run of the campaign tables, classified by its trailing film.

    python workflow/scripts/regime.py --out results/regime/regime_laptop.csv --threshold 0.02 \
        --sources '[{"table": "results/inclined/sliding_laptop.csv", "surface": "dry"}, ...]'

Each row (pfsph.analysis.campaign_tables.regime_rows): the run's surface (dry, prewetted), model set, wall,
s_sf, theta0, R, alpha, mu, film thickness, Re_max and how it is known (plateau, lower bound, not
moving), the fraction of its mass it left on the wall and that deposit's thickness, its regime
(trailing film when the fraction exceeds the threshold) and its cost.  A JSON beside the table holds the
regime boundaries per column of the map and the paper's statements checked against the dry runs.
"""

import argparse
import csv
import json
import os
from pathlib import Path

from pfsph.analysis.campaign_tables import paper_regime_checks, regime_boundaries, regime_rows


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, type=Path)
    p.add_argument("--sources", required=True, help="JSON list of {table, surface, walls, optional}")
    p.add_argument("--threshold", type=float, required=True, help="film threshold (fraction of the drop's mass)")
    args = p.parse_args(argv)
    rows = sorted(regime_rows(json.loads(args.sources), args.threshold), key=lambda r: (r["source"], r["name"]))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    keys = list(rows[0]) if rows else ["source", "name", "regime"]
    tmp = args.out.with_suffix(".tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=keys)
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    os.replace(tmp, args.out)
    summary = {"threshold": args.threshold, "sources": json.loads(args.sources), "runs": len(rows),
               "regimes": {k: sum(r["regime"] == k for r in rows) for k in sorted({r["regime"] for r in rows})},
               "boundaries": regime_boundaries(rows), "paper": paper_regime_checks(rows)}
    args.out.with_suffix(".json").write_text(json.dumps(summary, indent=2, default=str) + "\n", encoding="utf-8")
    print(f"regime: {len(rows)} runs -> {args.out}")


if __name__ == "__main__":
    main()
