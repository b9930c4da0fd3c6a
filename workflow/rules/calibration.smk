# The calibration campaigns (pfsph.calibration.CAMPAIGNS): free drops and slabs (sigma), contact angles, low
# angles, the film map, the stability map, the convergence sequences, the structure of the fluid at rest and
# the reduced rough wall.
#
#   case (one per case of the size) ──▶ table (the size's table, and its extra tables)
#
# Targets: one per campaign, named as the campaign with underscores (sigma_slab, contact_angle, ...: the
# table of --config size=...), and `calibration` (every campaign that has the size).  The cases of a size and
# what a case runs are the package's; the config's `calibration` section names each size's tables.

import json

from pfsph import calibration as cal

CALIBRATION = config["calibration"]


def calibration_case_dir(campaign, size, case):
    return f"{RUNS_ROOT}/{campaign}/{size}/{case}"


def calibration_spec(campaign, size):
    return cal.tables(config, campaign, size)  # a size the config or the package lacks: an error here


def calibration_records(campaign, size):
    return [f"{calibration_case_dir(campaign, size, case)}/record.json" for case in cal.cases(campaign, size)]


def calibration_decks(campaign):
    return [ROOT / "inputs" / deck for deck in cal.module(campaign).DECKS] + DECK_BLOCKS


def calibration_targets(size, campaigns=None):
    """The tables of every calibration campaign (of ``campaigns``) that has ``size``."""
    out = []
    for campaign, section in CALIBRATION.items():
        if size in section["sizes"] and (campaigns is None or campaign in campaigns):
            spec = calibration_spec(campaign, size)
            out += [f"{RESULTS_ROOT}/{spec['table']}", *(f"{RESULTS_ROOT}/{p}" for p in spec["extra"].values())]
    return out


rule calibration_case:
    """One case of a calibration campaign in its run folder: its rows, extra tables and cost (record.json)."""
    input:
        decks=lambda w: calibration_decks(w.calibration),
        # the cases whose folders this one reads (the reduced wall's full wall)
        needs=lambda w: [f"{calibration_case_dir(w.calibration, w.calsize, c)}/record.json"
                         for c in cal.needs(w.calibration, w.calsize, w.case)],
    output:
        record=f"{RUNS_ROOT}/{{calibration}}/{{calsize}}/{{case}}/record.json",
    log:
        f"{RUNS_ROOT}/{{calibration}}/{{calsize}}/{{case}}.log",
    params:
        workdir=lambda w: calibration_case_dir(w.calibration, w.calsize, w.case),
        # what the case runs (scene, deck variables): a changed setup runs it again, in a fresh folder
        setup=lambda w: cal.setup_text(w.calibration, w.calsize, w.case),
    wildcard_constraints:
        calibration="|".join(CALIBRATION),
        calsize="[a-z0-9_-]+",
        case="[A-Za-z0-9_.@-]+",
    threads: lambda w: cal.ranks(w.calibration, w.calsize, w.case)
    resources:
        mem_mb=lambda w: calibration_spec(w.calibration, w.calsize)["mem_mb"],
        runtime=lambda w: calibration_spec(w.calibration, w.calsize)["runtime"],
    shell:
        "{PY} -m pfsph.calibration run {wildcards.calibration} {wildcards.calsize} {wildcards.case} "
        "--workdir {params.workdir} --json {output.record} --inputs $(dirname {input.decks[0]}) > {log} 2>&1"


# the table rules: one per campaign and size (their outputs are the config's paths)
for _campaign, _section in CALIBRATION.items():
    for _size in _section["sizes"]:
        _spec = calibration_spec(_campaign, _size)

        rule:
            name:
                f"calibration_table_{_campaign.replace('-', '_')}_{_size}"
            input:
                calibration_records(_campaign, _size),
            output:
                table=f"{RESULTS_ROOT}/{_spec['table']}",
                extra=[f"{RESULTS_ROOT}/{p}" for p in _spec["extra"].values()],
            log:
                f"{RUNS_ROOT}/{_campaign}/{_size}/table.log",
            params:
                extra=" ".join(f"--extra {stem}={RESULTS_ROOT}/{p}" for stem, p in _spec["extra"].items()),
            threads: 1
            resources:
                mem_mb=1000,
                runtime=10,
            localrule: True
            shell:
                "{PY} -m pfsph.calibration table --out {output.table} {params.extra} {input} > {log} 2>&1"

    rule:
        name:
            _campaign.replace("-", "_")
        input:
            calibration_targets(SIZE, [_campaign]),
        localrule: True


rule calibration:
    """Every calibration campaign that has the size of --config size=..."""
    input:
        calibration_targets(SIZE),
    localrule: True
