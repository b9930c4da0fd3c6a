# Section 5: sliding drops on prewetted walls (Figs. 13-15).  Scene, run and analysis are walls.smk's; here
# the figures and the target `prewetted` (pfsph campaign prewetted SIZE).


def prewetted_dry_table(w):
    """The inclined campaign's table of the same size, where it exists: the calibrated set's dry lines."""
    path = Path(RESULTS) / f"sliding_{w.size}.csv"
    return [str(path)] if path.is_file() else []


rule figure_prewetted:
    """Fig. 14 analogue (Ca against Bo sin alpha, prewetted and dry) and Fig. 15 analogue (gamma and the
    velocity ratio against mu), and the numbers drawn (summary JSON)."""
    input:
        csv=f"{RESULTS_ROOT}/prewetted/sliding_prewetted_{{size}}.csv",
        dry=prewetted_dry_table,
    output:
        ca=f"{RESULTS_ROOT}/prewetted/figures/ca_bo_{{size}}.png",
        gamma=f"{RESULTS_ROOT}/prewetted/figures/gamma_mu_{{size}}.png",
        summary=f"{RESULTS_ROOT}/prewetted/summary_{{size}}.json",
    log:
        f"{RUNS_ROOT}/prewetted/{{size}}/figure.log",
    params:
        dry=lambda w, input: f"--dry {input.dry}" if input.dry else "",
        # the paper fits gamma on R > 4.31 h only: smaller drops are stuck below the critical Bond number
        radius=lambda w: (f"--min-radius {r}" if (r := (wf.wall_size_config(config, 'prewetted', w.size)
                                                       .get("analysis") or {}).get("gamma_min_radius")) else ""),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    localrule: True
    shell:
        "{PY} {SCRIPTS}/films_figures.py prewetted {input.csv} {output.ca} {output.gamma} {output.summary} "
        "{params.dry} {params.radius} > {log} 2>&1"


rule prewetted:
    """Every table and figure of the prewetted campaign of the size chosen with --config size=..."""
    input:
        f"{RESULTS_ROOT}/prewetted/sliding_prewetted_{SIZE}.csv",
        f"{RESULTS_ROOT}/prewetted/figures/ca_bo_{SIZE}.png",
        f"{RESULTS_ROOT}/prewetted/figures/gamma_mu_{SIZE}.png",
        f"{RESULTS_ROOT}/prewetted/summary_{SIZE}.json",
    localrule: True
