# bearing-rqa default configuration: the embedded, laptop-sized reproduction.
# Every parameter of ../shared/SPEC.md §1–§11, with units in the key names or comments.
# Validated at start-up against workflow/schemas/config.schema.json.

# Seed of everything random (virtual rig). Same config + seed => identical numbers.
seed: 2309

# §1 Bearing NTN 2309SK [Tables 6.6–6.8]
bearing:
  bore_mm: 45.0
  outer_diameter_mm: 100.0
  width_mm: 36.0
  pitch_diameter_mm: 71.810          # d_m
  ball_diameter_mm: 15.875           # D used by the model [Table 7.1]
  catalogue_ball_diameter_mm: 15.870 # D of Table 6.6; Table 6.7's frequencies follow from it
  contact_angle_deg: 15.52           # alpha (pressure angle)
  balls_per_row: 13                  # two staggered rows => 26 balls
  clearance_classes_um:              # radial internal clearance classes [Table 6.8], [low, high] µm
    C2: [14.0, 27.0]
    CN: [22.0, 39.0]
    C3: [33.0, 52.0]
    C4: [45.0, 65.0]

# §2 The 2-DOF model [Ch. 5, Tables 7.1–7.2]
model:
  mass_kg: 1.0                       # m, shaft + inner ring
  load_deflection_factor: 5.928e+10  # K, N/m^1.5 (= 1 874 580 N/mm^1.5)
  contact_exponent: 1.5              # gamma, Hertz point contact
  row2_clearance_ratio: 0.9          # c2 = ratio * RIC (odd balls); c1 = RIC (even balls)
  force_x_N: 0.0
  force_y_N: 50.0                    # external vertical load
  waviness:
    inner_amplitude_um: 0.4          # U_i
    inner_count: 28                  # N_i, undulations on the inner ring
    inner_phase_rad: 0.0
    outer_amplitude_um: 0.28         # U_o
    outer_count: 19                  # N_o
    outer_phase_rad: 0.0
    angle: contact                   # contact: at the balls' contact angles (SPEC §2) | printed: Eqs 5.7-5.8 at
                                     # the fixed ψ₀ (each ball a constant offset; a reading of the model family)
  eccentricity:                      # rotating unbalance e [Table 7.2]; linear interpolation between speeds
    speeds_hz: [10.0, 20.0, 30.0, 40.0, 50.0]
    values_um: [0.35, 0.80, 0.71, 0.59, 0.65]
  damping:                           # ASSUMPTION (the study gives no numbers, SPEC §2):
    c0_Ns_per_m: 300.0               # c = c0 (1 - k_ric RIC/ric_ref) (1 + k_f (f_s - f_ref)/f_span)
    k_ric: 0.5
    k_f: 0.2
    ric_ref_um: 50.0
    speed_ref_hz: 30.0
    speed_span_hz: 40.0
  integration:
    max_step_us: 10.0                # upper bound of the fixed RK4 step; an integer number fits one revolution
    transient_s: 1.0                 # discarded before recording
    revolutions: 100                 # recorded revolutions (= Poincaré points per RIC)
    sensor_rate_hz: 1562.5           # acceleration output rate after anti-aliasing decimation
  sweep:                             # §3 bifurcation sweep
    ric_start_um: 0.5
    ric_stop_um: 50.0
    ric_step_um: 0.5
    speeds_hz: [10.0, 20.0, 30.0, 40.0, 50.0]
  orbits:                            # §3 Figs 7.7–7.14
    speed_hz: 30.0
    ric_um: [5.5, 16.0, 30.0, 48.0]

# §4 Experiment data
experiment:
  manifest: null                     # path to a manifest CSV of real recordings; null => virtual rig
  analysis_rate_hz: 1562.5           # recordings at other rates are resampled (polyphase) to this
  default_fs_hz: 1562.5              # rate assumed when the manifest has no fs_hz column
  batch: bearing                     # recordings per validate/prepare/RQA job: bearing (all of one bearing's
                                     # recordings in one job: few process start-ups, for a laptop) | recording
                                     # (one job each, packed into SLURM group jobs: config/full.yaml). Same numbers.

# §4 Virtual test rig (generated data, never measured)
rig:
  bearings: 10
  ric_um: [8.0, 16.0, 25.0, 32.0, 40.0, 48.0]
  speeds_hz: [10.0, 20.0, 30.0, 40.0, 50.0]
  n_samples: 12000                   # samples per recording at fs_hz (config/full.yaml: 10 minutes)
  fs_hz: 1562.5
  mounted_ric_sd_um: 1.0             # mounted RIC = nominal + N(0, sd)
  waviness_amplitude_spread: 0.30    # amplitudes x U(1 - s, 1 + s)
  inner_count_range: [26, 30]        # N_i drawn uniformly from this range (inclusive)
  outer_count_range: [17, 21]        # N_o
  damping_sd: 0.1                    # damping x N(1, sd)
  speed_jitter_sd: 0.005             # relative speed jitter, x N(1, sd)
  noise_sd: 0.05                     # sensor noise, fraction of the signal's standard deviation
  transfer:                          # housing transfer path: second-order resonance
    resonance_hz: 450.0
    damping_ratio: 0.2
  temperature:
    ambient_c: 22.0                  # outer-ring temperature at start
    outer_rise_c_per_10hz: 1.5       # outer-ring warming per 10 Hz of speed
    noise_sd_c: 0.02                 # thermistor noise
    adc_noise_v: 0.0005              # divider voltage noise, V

# §5 Temperature -> operating clearance [§6.4]
thermal:
  supply_voltage_V: 5.0              # V_in of the divider
  divider_resistance_ohm: 10000.0    # R2
  r0_ohm: 10000.0                    # thermistor resistance at T0
  t0_K: 298.15
  beta_K: 3455.0                     # B-parameter
  expansion_per_K: 12.0e-6           # alpha, steel

# §6 Preprocessing
preprocessing:
  zscore: true
  lowpass_hz: 100.0
  filter_order: 4                    # Butterworth, zero-phase sosfiltfilt
  window_samples: 3000               # 1.92 s at 1562.5 Hz
  window_step_samples: 3000          # = window => non-overlapping

# §7 Embedding
embedding:
  mode: auto                         # auto: estimated per recording; fixed: the values below
  tau: 8                             # samples (fixed mode, experiment)
  m: 3                               # embedding dimension (fixed mode, experiment)
  model_mode: fixed                  # model series: the study used tau = 5, m = 5 [Table 7.8]
  model_tau: 5
  model_m: 5
  mi_bins: 16
  max_tau: 50                        # samples searched for the first MI minimum
  fnn_rtol: 10.0
  fnn_atol: 2.0
  fnn_fraction: 0.01                 # m = smallest dimension with FNN fraction below this
  max_dim: 10
  fnn_curve: to_m                    # FNN fractions up to m (NaN above; ~45 % faster) or full: every d <= max_dim
  estimate_max_samples: 12000       # auto mode: τ and m from the first samples of the filtered recording; 3000
                                     # (one window, as the study did for the model) takes 1/3 of prepare_batch's
                                     # time but moves τ, m and one verdict (S8): docs/experiment.md

# §8 Recurrence plot
recurrence:
  rate: 0.05                         # fixed recurrence rate RR
  norm: max                          # max | euclidean
  theiler: 1                         # Theiler window w (1: only the main diagonal excluded)
  threshold: rate                    # rate: ε from the fixed recurrence rate above (the study's method, SPEC §8)
                                     # | epsilon: a fixed ε, as most RQA work and every other package offers
  epsilon: 1.0                       # fixed ε (threshold: epsilon); the windows are z-scored, so ≈ units of σ
  epsilon_scale: absolute            # absolute: ε in the units of the analysed series | std: ε x the window's std

# §9 RQA
rqa:
  l_min: 2
  v_min: 2
  entropy_normalisation: log_lines   # log_lines: / ln(N - l_min + 1); none
  rpde_normalisation: t_max          # t_max (CRP Toolbox) | n (Little et al. 2007: ln of longest possible)
  trans_denominator: triples         # triples: sum k(k-1) (Eq 4.38) | a2 (CRP Toolbox: sum of A^2)

# §11 Sensitivity
sensitivity:
  normal_class: CN                   # the class whose range counts as a hit
  middle_fit_clearances: 4           # fit (b) uses the middle 4 of the 6 clearances

# §13 Findings against chance (beyond the study; issue 13): chance levels, p-values, intervals, damping scan
robustness:
  seed: null                         # null => the top-level seed (own SeedSequence streams, spawn key 13013)
  alpha: 0.05                        # a verdict's statistic with one-sided p >= alpha is "indistinguishable from chance"
  permutations: 1000                 # B: clearance labels permuted within each (bearing, speed), sensitivity and η²
  noise_draws: 2000                  # Monte Carlo draws of Gaussian noise per bearing design (noise chance level)
  bootstrap: 1000                    # bootstrap replicates (bearings, and windows within recordings)
  model_permutations: 1000           # permutations along the clearance axis of the model verdicts
  study_design:                      # the study's Table 7.10 design, for the null of its printed counts
    bearings: 10                     # bearings per cell (the printed % are counts of 10)
    ric_um: [8.0, 16.0, 25.0, 32.0, 40.0, 48.0]  # nominal clearances, µm (fit (b): the middle 4)
    mounted_ric_sd_um: 1.0           # mounting scatter of each recording's clearance, µm (SPEC §13 reference)
    draws: 2000                      # Monte Carlo draws of the whole printed table under noise
  model_family:                      # issue 29, SPEC §17 (docs/model.md): every model claim of the ledger at every
                                     # point of a Morris design (SALib) over the model's plausible readings.
    readings:                        # structural reading: Morris trajectories r (r (k + 1) points over its k
                                     # inputs; 0: its default point only). Each reading's default point is run too.
      spec: 2                        # SPEC §2 as configured: waviness at the contact angles, damping linear in
                                     # RIC, row 2 at model.row2_clearance_ratio
      printed_waviness: 0            # Eqs 5.7-5.8 as printed: waviness at the fixed ψ₀ = 2πj/n of Eq 5.2
                                     # (default: its default point; config/full.yaml: r = 6 in every reading)
      constant_damping: 0            # damping constant in RIC (k_ric = 0; the spec design visits k_ric = 0 too)
      row2_equal: 0                  # both rows at one clearance (row2_clearance_ratio 1.0): the claim S5
    levels: 4                        # Morris grid levels p
    inputs:                          # [low, high] of each continuous input (docs/model.md gives each reason)
      c0_Ns_per_m: [100.0, 1000.0]   # damping c0, N·s/m: unprinted; the spread of ball-bearing damping
      k_ric: [0.0, 0.9]              # damping slope over RIC: from constant to nearly vanishing at 50 µm
      k_f: [-0.5, 0.5]               # damping slope over speed: the study gives neither size nor sign
      mass_kg: [0.5, 2.0]            # shaft + inner ring, kg (printed 1 kg, Table 7.1)
      force_y_N: [25.0, 100.0]       # vertical load, N (printed 50 N: "a small load" of the housing's upper half)
      waviness_scale: [0.5, 2.0]     # factor on both printed waviness amplitudes (0.4 / 0.28 µm)
      unbalance_scale: [0.5, 2.0]    # factor on the printed unbalance (Table 7.2)
      stiffness_scale: [0.7, 1.3]    # factor on the printed load-deflection factor K
    speeds_hz: [10.0, 30.0, 50.0]    # shaft speeds of each point's sweep, Hz; [] => model.sweep.speeds_hz
    ric_um: [0.5, 2.0, 3.5, 5.5, 8.0, 10.0, 12.0, 14.0, 16.0, 18.0, 22.0, 26.0, 28.0, 30.0, 32.0, 36.0, 40.0,
             44.0, 48.0, 50.0]      # the family's clearances (µm): chosen so every model claim can be judged at each
                                     # point (below 5 µm for M1; 5.5/16/30/48 for M7, M8, R1; steps near 16 and 30
                                     # for M3, M4; 0-12 µm for R9, R13)
    revolutions: 1                   # recorded revolutions, raised at each speed to one analysis window (the main
                                     # sweep records model.integration.revolutions: its Poincaré spreads read 100)
    jobs: 2                          # family jobs (points shared round robin); 2 x 9 + 4 = 22 points x 20 RIC
                                     # x 3 speeds: ~ 7 s per point, ~ 160 s of job time on 2 busy cores
  specifications:                    # issue 24: the specification curve of the headline (docs/robustness.md); every
                                     # combination of the values below is one specification. Default grid (small):
                                     # the 3 embeddings x both fits x both bases x mean/median = 24 specifications,
                                     # 3 RQAs of the windows of which the run's own (RR 0.05, max, estimated) is the
                                     # cube's: 2 extra RQAs (~2 x 45 s of job time). config/full.yaml: the factorial.
    rate: [0.05]                     # recurrence rates of the fixed-rate threshold
    threshold: [rate]                # rate: fixed recurrence rate (the study's) | epsilon: fixed ε = epsilon_std x σ
    epsilon_std: 0.5                 # ε of the fixed-ε threshold, x each window's standard deviation
    embedding: [estimated, study, estimated_tau_m3]  # the windows' own τ, m | the study's τ, m (below) for all |
                                     # the windows' own τ with the study's m
    norm: [max]                      # max | euclidean
    fit: [middle, all]               # middle: fit (b), sensitivity.middle_fit_clearances | all: fit (a)
    basis: [mounted, operating]      # the clearance of the fits' x
    aggregation: [mean, median]      # a recording's value: the mean | the median of its windows
    study_tau: 8                     # the study's embedding (Table 7.9: τ = 7-10, m = 3), samples
    study_m: 3
    jobs: 1                          # jobs per extra RQA (the recordings' batches shared round robin)

# §15 The study's claims (beyond the study, issue 22): the tolerances of the ledger's criteria, written before their
# results were seen (docs/claims.md gives each claim's criterion). α is robustness.alpha.
claims:
  near_um: 5.0                       # "near / about 30 µm": within ± this
  jump_tol_um: 2.0                   # "a slight discontinuity at 16 µm": the largest step within 16 ± this
  majority: 0.5                      # "at most speeds / mostly": a share above this
  most: 0.8                          # "nearly all": a share at least this
  min_rho: 0.5                       # a trend ("rises", "falls", "grows"): mean signed Spearman ρ at least this
  cv_bound: 0.05                     # "insensitive / about constant": coefficient of variation over the levels
  constancy_tol: 0.05                # "near 1": every level mean within ± this of the value
  closed_ratio: 0.05                 # a closed orbit: Poincaré spread ≤ this × peak-to-peak of the series
  negligible_ratio: 0.1              # "negligible beside": RMS ratio ≤ this
  small_ratio: 0.2                   # "a very small range": median spread ≤ this × the median above 5 µm
  fluctuation_ratio: 2.0             # "fluctuates": variation ≥ this × the variation elsewhere
  small_ric_um: 12.0                 # "small clearance", "0-12 µm": up to this
  slight_rel: 0.1                    # "differ only slightly": median relative range of the quantifiers ≤ this
  smoother_ratio: 0.8                # "removes fluctuations": roughness ratio ≤ this
  about_pp: 5.0                      # "around 80 %": within ± this, percentage points
  mean_tol_pp: 10.0                  # this run "about 73 %": within ± this (as the sensitivity page)
  printed_tol_pp: 0.005              # the rounding of a percentage printed with two decimals
  about_um: 0.25                     # "~2-3.5 µm": the range widened by this
  quiet_ratio: 2.0                   # "small amplitudes up to 30 µm": the spread above 30 µm ≥ this × that below
  permutations: 1000                 # null draws of each claim (seeded per claim from robustness.seed / seed)
  # Fragility (issue 28): every computed verdict is re-judged with each tolerance its criterion names set to its
  # strict and to its lenient value; a verdict that changes is 'fragile', and the ledger names the value where it
  # flips. A width or an upper bound is halved (strict) and doubled (lenient); a lower bound on a ratio or a
  # correlation is doubled (strict) and halved (lenient); a share ("nearly all") and a reduction ("removes
  # fluctuations") have their distance from 1 halved and doubled. The study's own words are not re-judged:
  # majority ("more than half"), small_ric_um (its 0-12 µm) and the clearance classes.
  strict:
    near_um: 2.5
    jump_tol_um: 1.0
    most: 0.9
    min_rho: 1.0
    cv_bound: 0.025
    constancy_tol: 0.025
    closed_ratio: 0.025
    negligible_ratio: 0.05
    small_ratio: 0.1
    quiet_ratio: 4.0
    fluctuation_ratio: 4.0
    slight_rel: 0.05
    smoother_ratio: 0.6
    about_pp: 2.5
    mean_tol_pp: 5.0
    printed_tol_pp: 0.0025
    about_um: 0.125
  lenient:
    near_um: 10.0
    jump_tol_um: 4.0
    most: 0.6
    min_rho: 0.25
    cv_bound: 0.1
    constancy_tol: 0.1
    closed_ratio: 0.1
    negligible_ratio: 0.2
    small_ratio: 0.4
    quiet_ratio: 1.0
    fluctuation_ratio: 1.0
    slight_rel: 0.2
    smoother_ratio: 0.9
    about_pp: 10.0
    mean_tol_pp: 20.0
    printed_tol_pp: 0.01
    about_um: 0.5

# §14 Clearance monitoring (beyond the study, issue 14): features of every recording from the windows the RQA
# uses — the 12 RQA quantifiers and classical indicators of the raw (m/s², before the z-score) and of the
# conditioned series — and scikit-learn models of the clearance, cross-validated leaving one group out.
monitoring:
  target: operating_ric_um           # regression target: a numeric column of results/monitoring/features.csv
                                     # (manifest or summary column; here the operating clearance, µm); null: none
  classes: ric_um                    # classification target: each value of this column is a class (here the
                                     # nominal clearance, µm); null: no classification
  normal_class: CN                   # binary task "`classes` value in bearing.clearance_classes_um[CN] or not";
                                     # null: none
  group: bearing                     # cross-validation groups: leave one out, so no group is in training and test
  per_speed: true                    # also one model per speed (the pooled model always, with speed_hz an input)
  feature_sets:                      # name: feature groups (rqa: the 12 RQA quantifiers; raw: classical
    rqa: [rqa]                       # indicators of the raw acceleration; cond: the same of the conditioned
    classical: [raw, cond]           # series, blind to amplitude like the RQA)
    both: [rqa, raw, cond]
    classical_conditioned: [cond]
  comparisons:                       # [a, b]: gain of set a over set b, with a paired bootstrap interval
    - [both, classical]              # does RQA add to the classical indicators?
    - [rqa, classical_conditioned]   # RQA against classical indicators equally blind to amplitude
    - [rqa, classical]
  statistics: [mean, std]            # per-recording statistics of the window values used as features
  regression: ridge                  # ridge (RidgeCV over ridge_alphas) | random_forest
  classification: logistic           # logistic (class-balanced, C = logistic_c) | random_forest (class-balanced)
  ridge_alphas: [0.01, 0.1, 1.0, 10.0, 100.0, 1000.0, 10000.0]  # chosen per fit by efficient leave-one-out
  logistic_c: 0.1                    # inverse L2 penalty of the logistic regression (standardised features)
  n_estimators: 100                  # trees of a random forest (seeded, one thread)
  bootstrap: 1000                    # B: resamples of the groups (bearings) with replacement per interval
  confidence: 0.95                   # percentile interval
  importance_set: both               # feature set of the pooled models that get a permutation importance; null
  importance_repeats: 3              # permutations per feature and held-out group
  importance_top: 15                 # strongest features listed and drawn
  seed: null                         # null: the top-level seed
  welch_segment_samples: 1500        # Welch PSD segment (Hann, 50 % overlap): 1.04 Hz bins at 1562.5 Hz
  band_halfwidth: 0.05               # bands f × (1 ± 0.05) around each line, at least its nearest bin
  harmonics: [1, 2]                  # of the shaft frequency and of FTF, BPFO, BPFI, BSF (Table 6.7 × speed)
  envelope_band_raw_hz: [250.0, 700.0]         # band-pass before the Hilbert envelope of the raw signal, Hz:
                                               # around the housing resonance, below the 781 Hz Nyquist limit
  envelope_band_conditioned_hz: [20.0, 95.0]   # the same for the conditioned series: below its 100 Hz low-pass
  envelope_filter_order: 4           # Butterworth band-pass, zero-phase
