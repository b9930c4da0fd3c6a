# Shared by the rules: the size, the grid, paths, the command lines of the scripts.

import sys

from pfsph import workflow as wf
from pfsph.params import theta_for_s_sf

ROOT = Path(workflow.basedir).parent           # the checkout: inputs/, config/, workflow/
SCRIPTS = Path(workflow.basedir) / "scripts"
PY = sys.executable                            # the environment that runs snakemake runs the jobs
PFSPH = str(Path(sys.executable).parent / "pfsph")
PARAMS = ROOT / "inputs" / "params_calibrated.lmp"
#: the blocks the decks include (${inputs}/...): a changed block changes the run, as a changed deck does
DECK_BLOCKS = [ROOT / "inputs" / name for name in ("pfsph_model.lmp", "start_or_resume.lmp", "wall_economy.lmp",
                                                  "wall_economy_report.lmp")]
# one path convention for every rule: runs under <runs>/<campaign>/<size>/, tables and figures under
# <results>/<campaign>/ (config/config.yaml runs, results), relative to snakemake's --directory
RUNS_ROOT = config["runs"]
RESULTS_ROOT = config["results"]
RUNS = f"{RUNS_ROOT}/inclined"                 # the section-4 campaigns (critical, sliding): one campaign folder
RESULTS = f"{RESULTS_ROOT}/inclined"
SIZE = str(config["size"])
# unknown size, bad angle, theta0 without s_sf: error here (a size only calibration campaigns have: no runs)
CALIBRATION_ONLY = SIZE not in config["sizes"] and any(SIZE in c["sizes"] for c in config["calibration"].values())
GRID = [] if CALIBRATION_ONLY else wf.grid(config, SIZE)

wildcard_constraints:
    size="[a-z0-9_-]+",
    campaign="critical|sliding",
    R="[0-9.]+",
    s_sf="[0-9.]+",
    alpha="[0-9.]+",
    mu="[0-9.]+",


def campaign_config(campaign):
    return config["campaigns"][campaign]


def size_campaign(size, campaign):
    return wf.size_config(config, size)[campaign]


def run_dir(w, campaign):
    key = f"R{w.R}_ssf{w.s_sf}" + (f"_a{w.alpha}_mu{w.mu}" if campaign == "sliding" else "")
    return f"{RUNS}/{w.size}/{campaign}/{key}"


def physical(w, campaign):
    """The run's physical parameters from its wildcards (theta0 from s_sf)."""
    values = {"R": w.R, "s_sf": w.s_sf, "theta0": wf.fmt(theta_for_s_sf(float(w.s_sf)))}
    if campaign == "sliding":
        values.update(alpha=w.alpha, mu=w.mu)
    return values


def deck_args(w, campaign):
    """The command-line tail of workflow/scripts/run_deck.py: -var, --meta, ranks, restart, progress."""
    c = wf.run_config(config, w.size, campaign)
    sc = size_campaign(w.size, campaign)
    phys = physical(w, campaign)
    radius = float(w.R)
    args = [f"--var prefix {campaign}", f"--ranks {sc.get('ranks', 1)}",
            f"--total-steps {wf.run_steps(c, radius)}"]
    for name, value in wf.run_vars(sc, radius).items():
        args.append(f"--var {name} '{str(value).format(**phys)}'")
    args += [f"--meta {k}={v}" for k, v in [("campaign", campaign), ("size", w.size), *phys.items()]]
    if c.get("restart_glob"):
        args.append(f"--restart-glob '{c['restart_glob']}'")
    return " ".join(args)


def run_gravity_flag(w, campaign):
    """``--g G`` of the analysis where the run's vars set a gravity (the deck's default is the paper's g)."""
    v = wf.run_vars(size_campaign(w.size, campaign), float(w.R))
    return f"--g {v['g']}" if "g" in v else ""


def run_resources(campaign, key):
    return lambda w: size_campaign(w.size, campaign).get(key)


def targets(size):
    out = []
    for campaign in wf.CAMPAIGNS:
        if any(r.campaign == campaign for r in GRID):
            out.append(f"{RESULTS}/{campaign}_{size}.csv")
            out.append(f"{RESULTS}/figures/{campaign}_{size}.png")
    out.append(f"{RESULTS}/figures/throughput_{size}.png")
    return out


def runs_of(campaign, size, filename):
    return [f"{RUNS}/{size}/{campaign}/{r.key}/{filename}" for r in GRID if r.campaign == campaign]


rule scene:
    """A drop above a flat wall: pfsph scene droplet (shared by the runs of one radius)."""
    output:
        data=f"{RUNS}/{{size}}/{{campaign}}/scenes/R{{R}}.data",
        meta=f"{RUNS}/{{size}}/{{campaign}}/scenes/R{{R}}.json",
    log:
        f"{RUNS}/{{size}}/{{campaign}}/scenes/R{{R}}.log",
    params:
        box=lambda w: " ".join(str(x) for x in size_campaign(w.size, w.campaign)["box"]),
        lz=lambda w: size_campaign(w.size, w.campaign)["lz"],
        thickness=lambda w: size_campaign(w.size, w.campaign)["wall_thickness"],
        gap=lambda w: size_campaign(w.size, w.campaign)["gap"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    localrule: True                            # seconds, even for the paper's 128 x 64 h wall: no Slurm job
    shell:
        "{PFSPH} scene droplet --radius {wildcards.R} --wall flat --box {params.box} --lz {params.lz} "
        "--thickness {params.thickness} --gap {params.gap} --out {output.data} > {log} 2>&1"
