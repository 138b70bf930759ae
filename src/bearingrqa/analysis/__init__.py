"""Analyses of the RQA cubes (SPEC §11 and after): the sensitivity table (Table 7.10).

Modules: ``sensitivity`` (quadratic fits over clearance, hits in the normal class, Table 7.10).
"""

from bearingrqa._faces import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {
    "sensitivity": (
        "BASES", "COMPARISON_STEM", "SensitivitySettings", "TABLE_QUANTIFIERS", "analyse", "comparison_table",
        "fit_names", "is_hit", "middle_slice", "quadratic_fit", "sensitivity_table", "study_table_7_10",
        "table_stems", "top_quantifiers", "vertex", "write_tables",
    ),
})
