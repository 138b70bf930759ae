# Default workflow profile: Snakemake 9 reads it whenever no --workflow-profile is given (`--workflow-profile
# none` skips it; profiles/slurm replaces it). It makes the plain command resume a run that was killed:
#   snakemake -j2   ... kill -9 ...   snakemake -j2   (the same command goes on where the first stopped)
# rerun-incomplete: outputs of jobs that were running when the run died are rebuilt instead of stopping with
#   IncompleteFilesException (the outputs of finished jobs are kept: every output is written atomically).
# Snakemake's lock stays on: a second run started in the same folder stops at once with one line naming the first
#   (PID, start time, host), and the lock a killed run leaves behind is recognised and cleared by the next run,
#   which logs it (the Snakefile's guard_runs, src/bearingrqa/runlock.py): no --unlock needed.
# keep-going false: the first failing job stops the run (a bad recording is reported before any analysis).
rerun-incomplete: true
keep-going: false
# scheduler greedy: Snakemake's greedy job selector instead of its default ILP one, which starts the CBC solver at
#   every selection. Same jobs, same outputs; measured on the 2-core reference machine: 20 short jobs in 33.1-33.6 s
#   against 35.5-40.8 s (~0.2 s a job); the default run's job order was already near the best (README, Two commands)
scheduler: greedy
