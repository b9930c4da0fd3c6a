# One results table per campaign and size (a row per run: parameters, measurements, cost), and figures.


rule table:
    """results/inclined/<campaign>_<size>.csv from the run records and analyses of the size's grid."""
    input:
        runs=lambda w: runs_of(w.campaign, w.size, "run.json"),
        analyses=lambda w: runs_of(w.campaign, w.size, "analysis.json"),
    output:
        csv=f"{RESULTS}/{{campaign}}_{{size}}.csv",
    log:
        f"{RUNS}/{{size}}/{{campaign}}_table.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    localrule: True
    shell:
        "{PY} {SCRIPTS}/table.py --out {output.csv} --runs {input.runs} --analyses {input.analyses} > {log} 2>&1"


rule figure:
    """The campaign's figure (Fig. 7 or Fig. 9 analogue) from its table."""
    input:
        csv=f"{RESULTS}/{{campaign}}_{{size}}.csv",
    output:
        png=f"{RESULTS}/figures/{{campaign}}_{{size}}.png",
    log:
        f"{RUNS}/{{size}}/{{campaign}}_figure.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    localrule: True
    shell:
        "{PY} {SCRIPTS}/figures.py {wildcards.campaign} {input.csv} {output.png} > {log} 2>&1"


rule figure_throughput:
    """Measured throughput (particle-steps per second per core) against drop size, every campaign."""
    input:
        csv=lambda w: [f"{RESULTS}/{c}_{w.size}.csv" for c in wf.CAMPAIGNS if any(r.campaign == c for r in GRID)],
    output:
        png=f"{RESULTS}/figures/throughput_{{size}}.png",
    log:
        f"{RUNS}/{{size}}/throughput_figure.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    localrule: True
    shell:
        "{PY} {SCRIPTS}/figures.py throughput {input.csv} {output.png} > {log} 2>&1"
