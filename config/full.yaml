# Full-length study (merged over config/config.yaml): `--configfile config/full.yaml`.
# 10-minute recordings as in the study (600 s x 1562.5 Hz = 937 500 samples), every 3000-sample window of
# each (312 non-overlapping windows per recording, 93 600 in all for 300 recordings), and the full model
# sweep of config/config.yaml (RIC 0.5...50 µm in 0.5 µm steps x 10...50 Hz, 100 revolutions).
# Sized for a cluster (docs/cluster.md: ≈ 5.9 core-hours projected from measurements); run with
#   snakemake --workflow-profile profiles/slurm --configfile config/full.yaml
experiment:
  batch: recording                   # one recording per job; the SLURM profile packs 25 into a group job
rig:
  bearings: 10
  ric_um: [8.0, 16.0, 25.0, 32.0, 40.0, 48.0]
  speeds_hz: [10.0, 20.0, 30.0, 40.0, 50.0]
  n_samples: 937500                  # 600 s at fs_hz
  fs_hz: 1562.5
preprocessing:
  window_samples: 3000               # 1.92 s at 1562.5 Hz
  window_step_samples: 3000          # non-overlapping: every window of the recording
model:
  integration:
    transient_s: 1.0
    revolutions: 100
  sweep:
    ric_start_um: 0.5
    ric_stop_um: 50.0
    ric_step_um: 0.5
    speeds_hz: [10.0, 20.0, 30.0, 40.0, 50.0]
robustness:                          # issue 29: the model family, 214 points (23 s each: 1.4 core-h, 43 min on 2 cores)
  model_family:                      # issue 29: r = 6 Morris trajectories in every structural reading: 6 x 9 + 6 x 9 +
                                     # 6 x 8 + 6 x 9 design points + 4 default points = 214 points, each a sweep of
                                     # 20 RIC at all five speeds over model.integration.revolutions (100)
    readings: {spec: 6, printed_waviness: 6, constant_damping: 6, row2_equal: 6}
    speeds_hz: []                    # [] => all model.sweep.speeds_hz
    revolutions: 100                 # the main sweep's: Poincaré spreads of 100 points, as the ledger reads
    jobs: 24                         # ~9 points per job
  specifications:                    # issue 24: the full factorial, 3 rates and a fixed ε x 3 embeddings x 2 norms
                                     # = 24 RQAs (23 extra, each ≈ 55 core-min at 93 600 windows: ≈ 21 core-h)
                                     # x 2 fits x 2 bases x 2 aggregations = 192 specifications
    rate: [0.02, 0.05, 0.10]
    threshold: [rate, epsilon]
    embedding: [estimated, study, estimated_tau_m3]
    norm: [max, euclidean]
    fit: [middle, all]
    basis: [mounted, operating]
    aggregation: [mean, median]
    jobs: 12                         # 25 recordings (7800 windows, ≈ 5 min) per job
monitoring:                          # issue 14: the same models; more resamples where a cluster has the time
  bootstrap: 5000                    # resamples of the bearings per interval
  importance_repeats: 10             # permutations per feature and held-out bearing (both: model job 11 -> 15 s)
