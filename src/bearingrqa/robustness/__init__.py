"""The robustness stage (SPEC §13): every finding of the sensitivity stage and the model pages set against what
chance alone would give. Here a chance level is drawn; a verdict against it is three-way.

Modules: ``settings`` (section ``robustness``, the seeded streams; light), ``verdicts`` (reproduced / not
reproduced / indistinguishable from chance: the rule), ``nulls`` (permutation and noise nulls of the sensitivity
table, p-values, null summaries), ``effects`` (bootstrap intervals, clearance effect sizes η²), ``study_design``
(the study's printed Table 7.10 against its own design's chance), ``significance`` (the whole sensitivity analysis
of a cube against chance, its tables), ``model_statistics`` (the model page's three statistics and their
permutation null), ``chance`` (the chance entries of the report pages), ``specification_grid`` (the choices of the
specification curve; light) and ``specification`` (the specification curve of the headline sensitivity).
"""

from bearingrqa._faces import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {
    "settings": ("RobustnessSettings", "SPAWN_KEY", "STREAMS",),
    "verdicts": ("CHANCE", "NOT_ASSESSED", "NOT_REPRODUCED", "REPRODUCED", "VERDICTS", "three_way_verdict",
        "verdict_of",),
    "nulls": ("NullSummary", "hit_counts", "hit_tables", "nanmean", "noise_chance_tables", "noise_hit_rate", "p_values",
        "percentile_band", "permutation_null", "summarise_null", "table_array",),
    "effects": ("bootstrap_means", "eta_squared", "eta_squared_null", "eta_squared_tables",),
    "study_design": ("design_points", "study_design_null", "study_table_test", "study_test",),
    "significance": ("MEAN_TOLERANCE_PP", "MIN_BEARINGS", "STUDY_TOP", "TOP_K", "TOP_MAX_TIED", "assessment_reason",
        "cells_table", "effect_size_table", "headline_table", "largest_effects", "sensitivity_significance",
        "top_group_meets", "write_significance_tables",),
    "model_statistics": ("BAND_LOW_UM", "MINIMA_QUANTIFIERS", "MINIMA_SHARE", "MIN_FROM_UM", "MIN_POINTS",
        "MODEL_STATISTICS", "QUIET_RATIO", "STUDY_BREAK_UM", "TOL_UM", "criterion_met", "minimum_location",
        "model_arrays", "model_null", "model_shares", "permute_along_ric", "poincare_spread", "quiet_band_ratio",
        "share", "step_location",),
    "chance": ("chance_entry", "chance_text", "experiment_chance", "model_chance", "sensitivity_chance",),
    "specification_grid": ("AGGREGATIONS", "ALLOWED", "EMBEDDINGS", "FITS", "NORMS", "RQASpec", "RQA_CHOICES",
        "SECTION", "SPEC_CHOICES", "SpecificationSettings", "THRESHOLDS",),
    "specification": ("CurveArrays", "SPEC_BLOCK_WINDOWS", "aggregate_windows", "best_of", "curve_arrays",
        "null_ranks_p", "place", "read_curve", "spec_headlines", "specification_curve", "specification_rqa",
        "summary_line", "windows_embedding",),
})
