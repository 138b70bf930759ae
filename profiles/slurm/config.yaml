# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm 2.8.0, Snakemake 9):
#   snakemake --workflow-profile profiles/slurm --configfile config/full.yaml
# Every rule declares threads, mem_mb and runtime (minutes) from measured figures (docs/cluster.md);
# the values below are fall-backs and cluster-wide settings. Site specifics go on the command line, e.g.
#   --default-resources mem_mb=1000 runtime=30 slurm_partition=compute slurm_account=myproject
# (on the command line it replaces the list below, so repeat mem_mb and runtime)
# (without an account the plugin guesses one from sacctmgr; --slurm-no-account submits without -A).
executor: slurm
jobs: 100                      # SLURM jobs queued or running at a time
latency-wait: 60               # s to wait for outputs to appear on the shared file system
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
retries: 1                     # resubmit a failed job once (node failures, pre-emption)
default-resources:
  - mem_mb=1000
  - runtime=30
# Per-recording jobs (validate_batch -> prepare_batch -> rqa_batch, group "recording"; config/full.yaml sets
# experiment.batch: recording, one recording per batch) are submitted as group jobs: 25 recordings per SLURM
# job, so the 300 recordings of config/full.yaml make 12 SLURM jobs instead of 900. `cores` caps the width of
# one group job: at most 4 of its jobs run side by side, so a group job asks for 4 CPUs and 4 x the largest
# job's memory; its runtime is the sum of its layers' longest jobs.
group-components:
  - recording=25
cores: 4
# Status checks: first one after 40 s, then every 40 s growing to 180 s while nothing finishes.
# The plugin's status command defaults to sacct when it is installed; on clusters without accounting
# (sacct fails) use squeue and a MinJobAge of at least 120 s:   --slurm-status-command squeue
slurm-init-seconds-before-status-checks: 40
slurm-logdir: logs/slurm
