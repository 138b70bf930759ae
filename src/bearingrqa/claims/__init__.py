"""The claims stage (SPEC §15): every checkable statement of the study's chapters 7 and 8 judged by one mechanism.
Here a verdict is decided.

Modules, lowest first: ``settings`` (the criteria's tolerances and their strict and lenient readings, the claims
rules' params, the model family's section; light), ``criteria`` (the kinds of criterion, their chance levels,
bounds and margins), ``evidence`` (what the model claims read of a sweep or a family point), ``registry`` (what a claim
is, what it needs and reads, the pieces the chapters share), the chapters ``model_response`` (§7.2), ``model_rqa``
(§7.4.1–7.4.2), ``printed`` (the study's printed numbers), ``experiment_claims`` (§7.3, §7.4.3), ``synthesis`` (§7.5,
ch. 8), ``catalogue`` (the ordered registry), ``fragility`` (verdicts re-judged with the strict and lenient
tolerances), ``ledger`` (the registry evaluated, counted and written), ``model_family`` (the model family's
points: a structural reading and inputs each, simulated and judged by the ledger) and ``family_analysis`` (the
points read together: the best point against the max-over-design null, the Morris indices).
"""

from bearingrqa._faces import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {
    "settings": ("ClaimSettings", "FAMILY_INPUTS", "FAMILY_INPUT_UNITS", "FAMILY_READINGS", "MIN_FAMILY_CLEARANCES",
        "ModelFamilySettings", "claim_params", "family_defaults",),
    "criteria": ("CIRCULAR", "INCONSISTENT", "KINDS", "LEDGER_VERDICTS", "Outcome", "RELATIONS", "UNTESTABLE",
        "VERDICT_COLOURS", "bounded", "chance_words", "constancy", "curve_share", "exact_chance", "extremum_at",
        "finish", "insensitivity", "jump_at", "location", "margin", "margin_of", "meets", "not_assessed", "periodicity",
        "permuted", "printed_check", "ratio_below", "sliced", "spearman", "trend", "variation", "with_null",),
    "evidence": ("HARMONICS", "harmonic_frequencies", "line_amplitudes", "model_evidence", "random_spread",
        "rqa_roughness", "section_spread",),
    "registry": ("BEYOND", "CROSS_CLAIMS", "Chapter", "Claim", "ClaimData", "EVALUATION_ERRORS", "EVIDENCE", "EXP_OUT",
        "MODEL_OUT", "MODEL_RQA_OUT", "MON_OUT", "NEEDS", "NO_MODEL", "NO_MODEL_RQA", "PLACEHOLDER_TOLERANCE",
        "PRINTED_10", "PRINTED_DT", "SCOPES", "SENS_OUT", "STUDY", "STUDY_BREAK_UM", "anchor", "from_entry",
        "unmet_need",),
    "catalogue": ("MODEL_CLAIMS", "REGISTRY", "claim_order",),
    "fragility": ("BISECTIONS", "FRAGILE", "JUDGED", "ROBUST", "flip_value", "flips_text", "judge",
        "tolerance_fragility",),
    "ledger": ("COLUMNS", "RIG_INPUT", "circular", "counts", "evaluate", "evidence_class", "finding_counts", "findings",
        "ledger_records", "load_ledger", "merge_records", "p_or_interval", "registry_markdown", "rig_inputs",
        "robustness_counts", "section_key", "standing_counts", "write_ledger",),
    "model_family": ("FIXED_MODE_HEAD_SAMPLES", "calibrated_model", "calibrated_point", "calibrated_settings", "gather",
        "judge_points", "point_claims", "point_config", "points_dataset", "revolutions_for", "run_points",
        "simulate_point", "simulate_points",),
    "family_analysis": ("HOLDING", "best_point_null", "deciding_inputs", "family_summary", "family_table",
        "morris_indices",),
})
