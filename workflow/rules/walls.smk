# Sections 5 and 6: sliding drops on prewetted walls and on rough walls, scene -> run -> analyze.  One set
# of rules for both campaigns (the {campaign} wildcard: prewetted or rough); their grids are the sections
# `prewetted` and `rough` of config/config.yaml, expanded by pfsph.workflow.wall_grid.  The run is the
# section-4.2 deck in its run folder through workflow/scripts/run_deck.py (resume from restart files,
# run.json written last), as in sliding.smk.

WALL_RUN = f"{RUNS_ROOT}/{{campaign}}/{{size}}/{{entry}}/T{{T}}_R{{R}}_ssf{{s_sf}}_a{{alpha}}_mu{{mu}}"
WALL_SCENE = f"{RUNS_ROOT}/{{campaign}}/{{size}}/scenes/{{entry}}_T{{T}}_R{{R}}"
WALL_CONSTRAINTS = dict(campaign="prewetted|rough", entry=wf.ENTRY_NAME, T="[0-9.]+")

_wall_grids = {}


def wall_grid(campaign, size):
    """{key: WallRun} of one campaign and size (config errors stop the workflow here)."""
    if (campaign, size) not in _wall_grids:
        _wall_grids[(campaign, size)] = {r.key: r for r in wf.wall_grid(config, campaign, size)}
    return _wall_grids[(campaign, size)]


def wall_run(w):
    """The WallRun of a run folder's wildcards."""
    key = f"{w.entry}/T{w.T}_R{w.R}_ssf{w.s_sf}_a{w.alpha}_mu{w.mu}"
    runs = wall_grid(w.campaign, w.size)
    if key not in runs:
        raise ValueError(f"{w.campaign}/{w.size}: no run {key} in the grid of config/config.yaml")
    return runs[key]


def wall_scene_run(w):
    """A run of the grid on the scene of these wildcards (they share entry, film and radius)."""
    key = f"{w.entry}_T{w.T}_R{w.R}"
    for run in wall_grid(w.campaign, w.size).values():
        if run.scene_key == key:
            return run
    raise ValueError(f"{w.campaign}/{w.size}: no run of the grid stands on scene {key}")


def wall_size(w):
    return wf.wall_size_config(config, w.campaign, w.size)


def wall_physical(run):
    """The run's parameters, for the size's -var templates and the run record."""
    return {"R": wf.fmt(run.R), "s_sf": wf.fmt(run.s_sf), "theta0": "" if run.theta0 is None else wf.fmt(run.theta0),
            "alpha": wf.fmt(run.alpha), "mu": wf.fmt(run.mu), "T": wf.fmt(run.prewet),
            "ssf0": wf.fmt(run.s_sf if run.prewet > 0 else 0.0)}


def wall_deck_args(w):
    """The command-line tail of run_deck.py: the size's -var, the wall's -var, the record, restarts."""
    run, c = wall_run(w), wall_size(w)
    phys = wall_physical(run)
    args = ["--var prefix sliding", f"--ranks {c.get('ranks', 1)}", f"--total-steps {wf.run_steps(c)}"]
    for name, value in c["vars"].items():
        args.append(f"--var {name} '{str(value).format(**phys)}'")
    args += [f"--var {name} '{value}'" for name, value in run.vars]
    meta = {"campaign": run.campaign, "size": run.size, **{k: phys[k] for k in ("R", "theta0", "s_sf", "alpha", "mu")},
            "entry": run.entry, "wall": run.wall, "params": run.params, "prewet": phys["T"],
            "hurst": "" if run.hurst is None else wf.fmt(run.hurst)}
    args += [f"--meta '{k}={v}'" for k, v in meta.items()]
    if c.get("restart_glob"):
        args.append(f"--restart-glob '{c['restart_glob']}'")
    return " ".join(args)


rule scene_wall:
    """A drop above its wall: pfsph scene droplet with the wall's options and the film (shared by the runs
    of one entry, film and radius)."""
    output:
        data=f"{WALL_SCENE}.data",
        meta=f"{WALL_SCENE}.json",
    log:
        f"{WALL_SCENE}.log",
    wildcard_constraints:
        **WALL_CONSTRAINTS,
    params:
        args=lambda w: " ".join(
            ["--box", *(str(x) for x in wall_size(w)["box"]), "--lz", str(wall_size(w)["lz"]),
             "--thickness", str(wall_size(w)["wall_thickness"]), "--gap", str(wall_size(w)["gap"])]
            + (["--prewet", w.T] if float(w.T) > 0 else [])
            + [f"'{a}'" for a in wf.scene_arguments(wall_scene_run(w).scene)]),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    localrule: True                            # seconds to a minute (a film on the paper's 128 x 64 h wall)
    shell:
        "{PFSPH} scene droplet --radius {wildcards.R} {params.args} --out {output.data} > {log} 2>&1"


rule run_wall:
    """One sliding drop on a prewetted or rough wall: inputs/sliding_drop.lmp with the wall's model set."""
    input:
        data=f"{WALL_SCENE}.data",
        deck=lambda w: ROOT / "inputs" / wall_size(w)["deck"],
        blocks=DECK_BLOCKS,
        params=lambda w: ROOT / "inputs" / f"params_{wall_run(w).params}.lmp",
    output:
        json=f"{WALL_RUN}/run.json",
    log:
        f"{WALL_RUN}/run.log",
    wildcard_constraints:
        **WALL_CONSTRAINTS,
    params:
        workdir=lambda w: WALL_RUN.format(**dict(w.items())),
        args=wall_deck_args,
    threads: lambda w: wall_size(w).get("ranks", 1)
    resources:
        mem_mb=lambda w: wall_size(w).get("mem_mb"),
        runtime=lambda w: wall_size(w).get("runtime"),
    shell:
        "{PY} {SCRIPTS}/run_deck.py --deck {input.deck} --params {input.params} --data {input.data} "
        "--workdir {params.workdir} --json {output.json} {params.args} > {log} 2>&1"


rule analyze_wall:
    """Front velocity at its plateau, Ca, Bo, Re, footprint, trail and deposit: pfsph analyze sliding with the
    model set's sigma, the film's particles (prewetted) and the wall's surface map (rough)."""
    input:
        run=f"{WALL_RUN}/run.json",
        scene=f"{WALL_SCENE}.json",
        data=f"{WALL_SCENE}.data",
    output:
        json=f"{WALL_RUN}/analysis.json",
    log:
        f"{WALL_RUN}/analysis.log",
    wildcard_constraints:
        **WALL_CONSTRAINTS,
    params:
        dir=lambda w: WALL_RUN.format(**dict(w.items())),
        flags=lambda w: " ".join(
            [f"--sigma {wall_run(w).model.sigma:g}"]
            + ([f"--g {wall_size(w)['vars']['g']}"] if "g" in wall_size(w)["vars"] else [])
            + [f"--film-height {(wall_size(w).get('analysis') or {}).get('film_height', 0.6)}"]),
        surface=lambda w: "yes" if wall_run(w).hurst is not None else "no",
    threads: 1
    resources:
        mem_mb=4000,
        runtime=60,
    shell:
        # the film: the scene's fluid less its drop (0 on a dry wall); a rough wall: heights above the wall's
        # surface map, from the scene's data file; every attempt's dump and log, as analyze_sliding
        "film=$({PY} -c 'import json, sys; d = json.load(open(sys.argv[1])); "
        "print(d[\"counts\"][\"fluid\"] - d[\"drop\"][\"parameters\"][\"n_particles\"])' {input.scene}); "
        "surface=(); if [ {params.surface} = yes ]; then surface=(--surface {input.data}); fi; "
        "shopt -s nullglob; logs=(); for f in {params.dir}/log.lammps {params.dir}/log.from*.lammps; "
        "do if [ -e $f ]; then logs+=(--log $f); fi; done; "
        "dumps=(); for f in {params.dir}/sliding.dump {params.dir}/sliding.from*.dump; "
        "do if [ -e $f ]; then dumps+=($f); fi; done; "
        "{PFSPH} analyze sliding \"${{dumps[@]}}\" \"${{logs[@]}}\" \"${{surface[@]}}\" --film-particles $film "
        "--alpha {wildcards.alpha} --mu {wildcards.mu} {params.flags} --quiet --json {output.json} > {log} 2>&1"


def wall_runs_of(campaign, size, filename):
    return [f"{RUNS_ROOT}/{campaign}/{size}/{key}/{filename}" for key in wall_grid(campaign, size)]


rule table_wall:
    """results/<campaign>/sliding_<campaign>_<size>.csv: one row per run, with its cost."""
    input:
        runs=lambda w: wall_runs_of(w.campaign, w.size, "run.json"),
        analyses=lambda w: wall_runs_of(w.campaign, w.size, "analysis.json"),
    output:
        csv=f"{RESULTS_ROOT}/{{campaign}}/sliding_{{campaign}}_{{size}}.csv",
    log:
        f"{RUNS_ROOT}/{{campaign}}/{{size}}/table.log",
    wildcard_constraints:
        campaign="prewetted|rough",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    localrule: True
    shell:
        "{PY} {SCRIPTS}/table.py --out {output.csv} --runs {input.runs} --analyses {input.analyses} > {log} 2>&1"
