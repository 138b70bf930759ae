"""The claims stage (SPEC §15): every checkable statement of the study's chapters 7 and 8 judged by one mechanism.
Here a verdict is decided.

Modules, lowest first: ``settings`` (the criteria's tolerances and their strict and lenient readings, the claims
rules' params, the damping-law scan's section; light), ``criteria`` (the kinds of criterion, their chance levels,
bounds and margins), ``evidence`` (what the model claims read of a sweep or a scan point), ``registry`` (what a claim
is, what it needs and reads, the pieces the chapters share), the chapters ``model_response`` (§7.2), ``model_rqa``
(§7.4.1–7.4.2), ``printed`` (the study's printed numbers), ``experiment_claims`` (§7.3, §7.4.3), ``synthesis`` (§7.5,
ch. 8), ``catalogue`` (the ordered registry), ``fragility`` (verdicts re-judged with the strict and lenient
tolerances), ``ledger`` (the registry evaluated, counted and written), ``across_laws`` (the model claims at every
law, the max-over-laws null) and ``damping_scan`` (the scan itself: a model sweep per law, scored and its claims
evaluated per point).
"""

from bearingrqa._faces import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {
    "settings": ("ClaimSettings", "DampingScanSettings", "MIN_SCAN_CLEARANCES", "SCAN_AXES", "claim_params",),
    "criteria": ("CIRCULAR", "INCONSISTENT", "KINDS", "LEDGER_VERDICTS", "Outcome", "RELATIONS", "UNTESTABLE",
        "VERDICT_COLOURS", "bounded", "chance_words", "constancy", "curve_share", "exact_chance", "extremum_at",
        "finish", "insensitivity", "jump_at", "location", "margin", "margin_of", "meets", "not_assessed", "periodicity",
        "permuted", "printed_check", "ratio_below", "sliced", "spearman", "trend", "variation", "with_null",),
    "evidence": ("model_evidence", "random_spread", "rqa_roughness", "section_spread",),
    "registry": ("BEYOND", "CROSS_CLAIMS", "Chapter", "Claim", "ClaimData", "EVALUATION_ERRORS", "EVIDENCE", "EXP_OUT",
        "MODEL_OUT", "MODEL_RQA_OUT", "MON_OUT", "NEEDS", "NO_MODEL", "NO_MODEL_RQA", "PLACEHOLDER_TOLERANCE",
        "PRINTED_10", "PRINTED_DT", "SCOPES", "SENS_OUT", "STUDY", "STUDY_BREAK_UM", "from_entry", "unmet_need",),
    "catalogue": ("MODEL_CLAIMS", "REGISTRY", "claim_order",),
    "fragility": ("BISECTIONS", "FRAGILE", "JUDGED", "ROBUST", "flip_value", "flips_text", "judge",
        "tolerance_fragility",),
    "ledger": ("COLUMNS", "RIG_INPUT", "circular", "counts", "evaluate", "evidence_class", "finding_counts", "findings",
        "ledger_records", "load_ledger", "merge_records", "p_or_interval", "registry_markdown", "rig_inputs",
        "robustness_counts", "section_key", "standing_counts", "write_ledger",),
    "across_laws": ("best_law_null", "damping_laws", "laws_table", "point_claims",),
    "damping_scan": ("FIXED_MODE_HEAD_SAMPLES", "SCAN_AXIS_LABELS", "SCAN_AXIS_UNITS", "gather", "point_config",
        "region_text", "revolutions_for", "scan", "scan_dataset", "scan_table", "score_point", "simulate_point",),
})
