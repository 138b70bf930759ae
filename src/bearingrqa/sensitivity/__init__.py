"""The sensitivity stage (SPEC §11, thesis §7.4.3, Table 7.10): quadratic fits of every RQA quantifier over the
clearance, per bearing and speed; a hit is a vertex in the normal class; the share of bearings hit is Table 7.10.

Modules, in the data's order: ``settings`` (bases, fit names, table stems, :class:`SensitivitySettings`; light),
``fits`` (one fit and many at once, the latter in the numba kernel ``_fits``, vertex, hit), ``vertices`` (window
statistics of the experiment cube and the whole analysis, :func:`analyse`), ``tables`` (the Table 7.10 analogues,
the study's printed table and the two side by side).
"""

from bearingrqa._faces import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {
    "settings": ("BASES", "COMPARISON_STEM", "MIN_CLEARANCES", "SensitivitySettings", "TABLE_STEM", "fit_names",
        "table_stems",),
    "fits": ("BOUND_TOLERANCE_UM", "hit_mask", "is_hit", "middle_slice", "quadratic_fit", "quadratic_fits",
        "skip_reason", "vertex",),
    "vertices": ("BASIS_VARIABLE", "TABLE_QUANTIFIERS", "analyse", "clearance_x", "clearance_x_with_notes",
        "window_statistics", "window_values",),
    "tables": ("comparison_table", "format_top", "latex_caption", "sensitivity_table", "speed_column",
        "study_table_7_10", "table_caption", "top_quantifiers", "write_tables",),
})
