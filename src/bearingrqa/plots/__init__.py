"""Figures of the study (SPEC §12), one module per family, one style for all.

Modules: ``catalogue`` (figure stems and the recordings the figures show; no matplotlib), ``style`` (style,
titles, saving), ``model`` (Figs 7.2–7.14), ``recurrence`` (recurrence-plot panels), ``experiment`` (Figs
7.16–7.38, Table 4.1), ``sensitivity`` (Figs 7.39–7.43), ``robustness`` (findings against chance: null
distributions, effect sizes), ``monitoring`` (clearance monitoring: predicted vs true, confusion matrices,
importance, amplitude), ``claims`` (the claims at a glance, each claim's evidence, the model family's counts and
Morris indices), ``specification`` (the specification curve of the headline sensitivity, issue 24).
"""

from bearingrqa._faces import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {
    "catalogue": ("STUDY_FIGURES", "FigureCases", "figure_cases", "nearest",),
    "style": (
        "MEASUREMENT_SHADE", "QUANTIFIER_LABELS", "apply_style", "figure_title", "nanmean_std", "new_figure",
        "quantifier_label", "save_figure", "speed_colours",
    ),
    "model": ("bifurcation_figure", "damping_figure", "fft_figure", "orbit_figure", "waviness_figure",),
    "recurrence": ("plot_recurrence", "plot_recurrence_panels",),
    "experiment": (
        "RingTemperatures", "TemperatureTrace", "model_quantifier_figure",
        "normalised_series_figure", "one_window_table", "quantifier_vs_ric", "recurrence_figure",
        "recurrence_of_window", "spectrum_figure", "temperature_figure", "window_series_figure",
    ),
    "sensitivity": ("figure_case", "quantifier_fit_figure",),
    "monitoring": (
        "amplitude_figure", "confusion_figure", "importance_figure", "not_assessed_figure", "predicted_vs_true_figure",
    ),
    "robustness": ("effect_size_figure", "sensitivity_null_figure",),
    "claims": ("claim_evidence_figure", "claims_glance_figure", "family_counts_figure", "morris_figure"),
    "specification": ("specification_curve_figure",),
})
