"""Recurrence quantification (SPEC §7–§9): delay embedding, fixed-recurrence-rate recurrence plots and
the 13 RQA values of a window.

Modules: ``names`` (the outputs' names), ``embedding`` (τ from mutual information, m from false nearest
neighbours), ``recurrence`` (distances, threshold, bit-packed plots), ``quantifiers`` (RQA of windows);
``_kernels``, ``_simd`` and ``_network`` (numba kernels) and ``_engine`` (a window from the kernels, threads).
"""

from bearingrqa._faces import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {
    "embedding": (
        "EmbeddingResult", "EmbeddingSettings", "autocorrelation", "delay_embed", "estimate_embedding",
        "false_nearest_neighbours", "first_local_minimum", "first_zero", "mutual_information",
    ),
    "recurrence": (
        "NORMS", "RecurrenceSettings", "distance_matrix", "fixed_rate_threshold", "n_pairs", "pack_rows",
        "recurrence_bits", "recurrence_matrix", "theiler_mask", "threshold_rank", "unpack_rows",
    ),
    "names": ("OUTPUTS", "QUANTIFIERS"),
    "quantifiers": (
        "EPSILON_SCALES", "RQASettings", "THRESHOLDS", "compile_kernels", "rqa_from_matrix", "rqa_window",
        "rqa_windows", "settings_attrs",
    ),
})
