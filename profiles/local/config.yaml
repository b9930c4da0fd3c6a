# Snakemake profile: the campaign on this machine.
#   snakemake --profile profiles/local --config size=laptop      (from the checkout's root)
#   pfsph campaign inclined laptop                                (the same)
# Each run takes `ranks` cores of config/config.yaml (its threads:); --cores is what they share.
cores: 2
# a campaign killed at any point and started again: jobs that were running are redone (from the
# deck's last restart file), finished ones never
rerun-incomplete: true
keep-going: true
printshellcmds: true
# what makes a finished run stale: newer inputs (scene, deck), other -var values, another input set;
# not an edited rule body or script (a day of paper runs is not redone for a comment): --forcerun RULE
rerun-triggers: [mtime, params, input]
latency-wait: 5
