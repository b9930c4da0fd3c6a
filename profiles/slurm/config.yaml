# Snakemake profile: every run a Slurm job (snakemake-executor-plugin-slurm).
#   snakemake --profile profiles/slurm --config size=paper        (on the login node, from the checkout)
#   pfsph campaign inclined paper --profile slurm                (the same)
# Snakemake itself stays on the login node (in tmux/screen) and submits; scenes, tables and figures
# are localrules.  Per-run requests (cpus = the rule's threads = `ranks`, mem_mb, runtime in minutes)
# come from config/config.yaml.  docs/cluster.md, "Campaigns on Slurm".
executor: slurm
jobs: 100                          # most jobs queued or running at once
rerun-incomplete: true
keep-going: true
printshellcmds: true
rerun-triggers: [mtime, params, input]
latency-wait: 60                   # shared file systems show a job's outputs late
# Job states from squeue, not sacct: without slurmdbd (cluster/slurm-local.sh, small clusters)
# sacct answers "accounting storage is disabled" and Snakemake would wait forever after the jobs
# finished.  Finished jobs stay in squeue for MinJobAge (slurm.conf, 300 s by default), longer than
# Snakemake's status interval.  On a cluster with accounting, `sacct` works as well.
slurm-status-command: squeue
# Every job runs in the same environment as this Snakemake (the .venv, on a shared file system).
default-resources:
  slurm_partition: ""              # empty: the cluster's default partition; set yours here
  slurm_account: ""                # empty: the plugin's guess (sacctmgr); set yours here
