# Section 6: sliding drops on self-affine rough walls and on the smooth wall (Figs. 17-18).  Scene, run
# and analysis are walls.smk's; here the figure and the target `rough` (pfsph campaign rough SIZE).

import json


rule figure_rough:
    """Figs. 17-18 analogue: each drop's velocity over the same drop's on the smooth wall, against zeta."""
    input:
        csv=f"{RESULTS_ROOT}/rough/sliding_rough_{{size}}.csv",
    output:
        png=f"{RESULTS_ROOT}/rough/figures/velocity_{{size}}.png",
        summary=f"{RESULTS_ROOT}/rough/summary_{{size}}.json",
    log:
        f"{RUNS_ROOT}/rough/{{size}}/figure.log",
    params:
        # each wall's scene options (its rms), for the figure's series
        walls=lambda w: json.dumps({k: (v or {}).get("scene", {}) for k, v in config["rough"]["walls"].items()}),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    localrule: True
    shell:
        "{PY} {SCRIPTS}/films_figures.py rough {input.csv} {output.png} {output.summary} --walls '{params.walls}' "
        "> {log} 2>&1"


rule rough:
    """Every table and figure of the rough-wall campaign of the size chosen with --config size=..."""
    input:
        f"{RESULTS_ROOT}/rough/sliding_rough_{SIZE}.csv",
        f"{RESULTS_ROOT}/rough/figures/velocity_{SIZE}.png",
        f"{RESULTS_ROOT}/rough/summary_{SIZE}.json",
    localrule: True
