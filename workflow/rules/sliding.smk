# Section 4.2: sliding drops.  The drop equilibrates on the wall at its inclination, gravity is ramped
# up, and the front is tracked until its velocity reaches a plateau: Ca = mu v / sigma against Bo sin(alpha).

SLIDING = f"{RUNS}/{{size}}/sliding/R{{R}}_ssf{{s_sf}}_a{{alpha}}_mu{{mu}}"


rule run_sliding:
    """One sliding drop: inputs/sliding_drop.lmp in its run folder, resumed from its last restart file."""
    input:
        data=f"{RUNS}/{{size}}/sliding/scenes/R{{R}}.data",
        deck=ROOT / "inputs" / campaign_config("sliding")["deck"],
        blocks=DECK_BLOCKS,
        params=PARAMS,
    output:
        json=f"{SLIDING}/run.json",
    log:
        f"{SLIDING}/run.log",
    params:
        workdir=lambda w: run_dir(w, "sliding"),
        args=lambda w: deck_args(w, "sliding"),
    threads: lambda w: size_campaign(w.size, "sliding").get("ranks", 1)
    resources:
        mem_mb=run_resources("sliding", "mem_mb"),
        runtime=run_resources("sliding", "runtime"),
    shell:
        "{PY} {SCRIPTS}/run_deck.py --deck {input.deck} --params {input.params} --data {input.data} "
        "--workdir {params.workdir} --json {output.json} {params.args} > {log} 2>&1"


rule analyze_sliding:
    """Front velocity at its plateau, Ca (eq. 30), Bo (eq. 26), Re, footprint shape, trailing film."""
    input:
        run=f"{SLIDING}/run.json",
    output:
        json=f"{SLIDING}/analysis.json",
    log:
        f"{SLIDING}/analysis.log",
    params:
        dir=lambda w: run_dir(w, "sliding"),
        # the size's gravity, where its vars set one (the deck's default is the paper's g)
        gflag=lambda w: run_gravity_flag(w, "sliding"),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    shell:
        # every attempt's dump and log: sliding.dump + sliding.from<step>.dump, log.lammps + log.from<step>.lammps;
        # a run killed before its dump started (the landing stages) has no sliding.dump, only the resumed one's
        "shopt -s nullglob; logs=(); for f in {params.dir}/log.lammps {params.dir}/log.from*.lammps; "
        "do if [ -e $f ]; then logs+=(--log $f); fi; done; "
        "dumps=(); for f in {params.dir}/sliding.dump {params.dir}/sliding.from*.dump; "
        "do if [ -e $f ]; then dumps+=($f); fi; done; "
        "{PFSPH} analyze sliding \"${{dumps[@]}}\" \"${{logs[@]}}\" "
        "--alpha {wildcards.alpha} --mu {wildcards.mu} {params.gflag} --quiet --json {output.json} > {log} 2>&1"


rule trailing_film:
    """The film a dry sliding drop leaves on the wall (section 5's initial film): pfsph.calibration.trailing_films."""
    input:
        run=f"{SLIDING}/run.json",
        analysis=f"{SLIDING}/analysis.json",
    output:
        record=f"{SLIDING}/trailing_film.json",
    log:
        f"{SLIDING}/trailing_film.log",
    params:
        dir=lambda w: run_dir(w, "sliding"),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    shell:
        "{PY} -m pfsph.calibration.trailing_films {params.dir} --size {wildcards.size} --json {output.record} "
        "> {log} 2>&1"


rule trailing_films_table:
    """One row per dry sliding run of the size: the film it left (results/films/trailing_films_<size>.csv)."""
    input:
        lambda w: runs_of("sliding", w.size, "trailing_film.json"),
    output:
        f"{RESULTS_ROOT}/films/trailing_films_{{size}}.csv",
    log:
        f"{RUNS}/{{size}}/sliding/trailing_films_table.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    localrule: True
    shell:
        "{PY} -m pfsph.calibration table --out {output} {input} > {log} 2>&1"


rule trailing_films:
    """Target: the trailing films of the dry sliding runs of --config size=... (pfsph campaign trailing-films SIZE)."""
    input:
        f"{RESULTS_ROOT}/films/trailing_films_{SIZE}.csv" if any(r.campaign == "sliding" for r in GRID) else [],
    localrule: True
