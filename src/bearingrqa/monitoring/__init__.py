"""The monitoring stage (SPEC §14, thesis §8): can the clearance of a bearing the models never saw be told from its
vibration? Here monitoring starts.

Modules: ``features`` (the classical vibration indicators and the RQA quantifiers of every recording's windows, the
feature table), ``tasks`` (section ``monitoring``, the tasks, targets, feature sets, scopes and design matrices),
``cross_validation`` (models and dummies, grouped splits, group bootstrap intervals and gains) and ``assessment``
(every task, scope and feature set cross-validated against the dummy).
"""

from bearingrqa._faces import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {
    "features": ("BLOCK_WINDOWS", "GROUPS", "IndicatorSettings", "LINE_KINDS", "RAW_UNITS", "RQA_FEATURES",
        "RQA_IN_SAMPLES", "SCALE_FREE", "SIGNALS", "SPECTRAL_INDICATORS", "STATISTICS", "TIME_INDICATORS",
        "band_energy", "characteristic_lines", "envelope_spectrum", "feature_table", "feature_units",
        "features_dataset", "indicator_units", "line_bins", "line_peak", "raw_windows", "recording_features",
        "recording_indicators", "spectral_shape", "table_dataset", "time_indicators", "welch_psd",
        "window_indicators",),
    "tasks": ("DUMMY", "FEATURE_GROUPS", "LOG_INDICATORS", "LOWER_IS_BETTER", "METRICS", "MonitoringSettings",
        "NOT_ASSESSED", "POOLED", "SPEED_COLUMN", "Task", "design", "feature_columns", "is_level", "numeric", "scopes",
        "task_target",),
    "cross_validation": ("cross_validated", "gain", "group_bootstrap", "group_splits", "interval", "make_dummy",
        "make_model", "metric_draws", "scorer",),
    "assessment": ("MonitoringResult", "assess",),
})
