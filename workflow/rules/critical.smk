# Section 4.1: critical drops.  The drop is equilibrated, placed on a horizontal wall, and the gravity
# vector is tilted by dalpha every block steps until the advancing and the receding contact lines move.

CRITICAL = f"{RUNS}/{{size}}/critical/R{{R}}_ssf{{s_sf}}"


rule run_critical:
    """One critical drop: inputs/critical_drop.lmp in its run folder, resumed from its last restart file."""
    input:
        data=f"{RUNS}/{{size}}/critical/scenes/R{{R}}.data",
        deck=ROOT / "inputs" / campaign_config("critical")["deck"],
        blocks=DECK_BLOCKS,
        params=PARAMS,
    output:
        json=f"{CRITICAL}/run.json",
    log:
        f"{CRITICAL}/run.log",
    params:
        workdir=lambda w: run_dir(w, "critical"),
        args=lambda w: deck_args(w, "critical"),
    threads: lambda w: size_campaign(w.size, "critical").get("ranks", 1)
    resources:
        mem_mb=run_resources("critical", "mem_mb"),
        runtime=run_resources("critical", "runtime"),
    shell:
        "{PY} {SCRIPTS}/run_deck.py --deck {input.deck} --params {input.params} --data {input.data} "
        "--workdir {params.workdir} --json {output.json} {params.args} > {log} 2>&1"


rule analyze_critical:
    """Onsets of the advancing and receding contact lines, theta_max/theta_min there, Bo' (eq. 27)."""
    input:
        run=f"{CRITICAL}/run.json",
    output:
        json=f"{CRITICAL}/analysis.json",
    log:
        f"{CRITICAL}/analysis.log",
    params:
        prefix=lambda w: f"{run_dir(w, 'critical')}/critical",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    shell:
        "{PFSPH} analyze critical {params.prefix} --json {output.json} > {log} 2>&1"
