"""Analyses of the RQA cubes (SPEC §11 and after): the sensitivity table (Table 7.10).

Modules: ``settings`` (what the workflow reads to lay out its jobs; light), ``sensitivity`` (quadratic fits over
clearance, hits in the normal class, Table 7.10), ``features`` (classical vibration indicators of windows beside
their RQA, per recording, SPEC §14), ``monitoring`` (grouped cross-validation of clearance models on those
features, against dummies, with bootstrap intervals), ``significance`` (findings against chance, SPEC §13:
permutation nulls, noise chance levels, bootstrap intervals, effect sizes, the study's Table 7.10 against its
design, the three-way verdict), ``model_verdicts`` (the model page's three statistics and their null),
``damping_scan`` (the damping-law scan).
"""

from bearingrqa._faces import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {
    "settings": (
        "BASES", "COMPARISON_STEM", "DampingScanSettings", "RobustnessSettings", "SCAN_AXES", "fit_names",
        "table_stems",
    ),
    "features": (
        "GROUPS", "IndicatorSettings", "RQA_FEATURES", "SIGNALS", "STATISTICS", "band_energy", "characteristic_lines",
        "envelope_spectrum", "feature_table", "feature_units", "features_dataset", "indicator_units", "line_bins",
        "raw_windows", "recording_features", "recording_indicators", "spectral_shape", "table_dataset",
        "time_indicators", "welch_psd", "window_indicators",
    ),
    "monitoring": (
        "DUMMY", "MonitoringResult", "MonitoringSettings", "NOT_ASSESSED", "POOLED", "Task", "assess",
        "cross_validated", "design", "feature_columns", "gain", "group_bootstrap", "group_splits", "interval",
        "make_dummy", "make_model", "metric_draws", "scopes", "task_target",
    ),
    "sensitivity": (
        "SensitivitySettings", "TABLE_QUANTIFIERS", "analyse", "clearance_x",
        "comparison_table", "hit_mask", "is_hit", "middle_slice", "quadratic_fit", "quadratic_fits",
        "sensitivity_table", "study_table_7_10", "top_quantifiers", "vertex", "window_statistics",
        "window_values", "write_tables",
    ),
    "significance": (
        "FINDING_KEYS", "MEAN_TOLERANCE_PP", "STUDY_TOP", "VERDICTS", "bootstrap_means",
        "cells_table", "chance_text", "effect_size_table", "eta_squared", "eta_squared_null", "experiment_chance",
        "finding_key", "headline_table", "hit_tables", "largest_effects", "load_chance", "model_chance",
        "noise_chance_tables", "noise_hit_rate", "p_values", "permutation_null", "sensitivity_chance",
        "sensitivity_significance", "study_test", "table_array", "three_way_verdict", "verdict_record",
        "write_significance_tables",
    ),
    "model_verdicts": (
        "MIN_FROM_UM", "MODEL_STATISTICS", "STUDY_BREAK_UM", "TOL_UM", "criterion_met", "model_arrays", "model_null",
        "model_shares", "permute_along_ric", "poincare_spread", "step_location",
    ),
    "damping_scan": (
        "SCAN_AXIS_LABELS", "gather", "point_config", "region_text", "scan",
        "scan_dataset", "scan_table",
    ),
})
