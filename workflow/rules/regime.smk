# Fig. 16: the regime map, Re_max against s_sf on dry and prewetted walls, each run classified by the mass it
# left on the wall (config/config.yaml `regime`).  Drawn from the tables of the other campaigns of the same
# size (a missing table is made by its campaign; an optional one is left out); target `regime`.

import json


def regime_config(size):
    return wf.wall_size_config(config, "regime", size)


def regime_inputs(w):
    return [s["table"] for s in wf.regime_sources(config, w.size)
            if not s["optional"] or Path(s["table"]).is_file()]


rule table_regime:
    """results/regime/regime_<size>.csv: one row per run of the source tables, with Re_max and regime; the
    regime boundaries and the paper's statements checked (JSON beside it)."""
    input:
        regime_inputs,
    output:
        csv=f"{RESULTS_ROOT}/regime/regime_{{size}}.csv",
        summary=f"{RESULTS_ROOT}/regime/regime_{{size}}.json",
    log:
        f"{RUNS_ROOT}/regime/{{size}}/table.log",
    params:
        sources=lambda w: json.dumps([s for s in wf.regime_sources(config, w.size)
                                      if not s["optional"] or Path(s["table"]).is_file()]),
        threshold=lambda w: regime_config(w.size).get("film_threshold", 0.02),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    localrule: True
    shell:
        "{PY} {SCRIPTS}/regime.py --out {output.csv} --threshold {params.threshold} --sources '{params.sources}' "
        "> {log} 2>&1"


rule figure_regime:
    """Fig. 16 analogue: Re_max against s_sf, dry and prewetted, coloured by regime."""
    input:
        csv=f"{RESULTS_ROOT}/regime/regime_{{size}}.csv",
    output:
        png=f"{RESULTS_ROOT}/regime/figures/regime_{{size}}.png",
    log:
        f"{RUNS_ROOT}/regime/{{size}}/figure.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    localrule: True
    shell:
        "{PY} {SCRIPTS}/films_figures.py regime {input.csv} {output.png} > {log} 2>&1"


rule regime:
    """The regime map of the size chosen with --config size=... (and the campaigns it needs)."""
    input:
        f"{RESULTS_ROOT}/regime/regime_{SIZE}.csv",
        f"{RESULTS_ROOT}/regime/figures/regime_{SIZE}.png",
    localrule: True
