# Small configuration for tests and quick checks (merged over config/config.yaml with --configfile).
rig:
  bearings: 2
  ric_um: [8.0, 32.0, 48.0]
  speeds_hz: [30.0]
  n_samples: 6000
model:
  integration:
    transient_s: 0.3
    revolutions: 60
  sweep:
    ric_start_um: 5.0
    ric_stop_um: 45.0
    ric_step_um: 20.0
    speeds_hz: [30.0]
  orbits:
    speed_hz: 30.0
    ric_um: [5.5, 30.0]
robustness:                          # small nulls and a 2-point damping scan: the tests' report build stays quick
  permutations: 200
  noise_draws: 500
  bootstrap: 200
  model_permutations: 200
  study_design:
    draws: 500
  model_family:                      # each reading's default point only: 4 points x 5 RIC x 1 speed
    readings: {spec: 0, printed_waviness: 0, constant_damping: 0, row2_equal: 0}
    speeds_hz: [30.0]
    ric_um: [2.0, 5.5, 16.0, 30.0, 48.0]  # the claims' orbit cases and one small clearance
    jobs: 1
  specifications:                    # one extra RQA (the study's embedding): 16 specifications
    embedding: [estimated, study]
claims:
  permutations: 200
monitoring:
  bootstrap: 200
