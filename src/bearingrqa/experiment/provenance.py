"""Where each quantity the virtual rig writes comes from (issue 28): the 2-DOF model, the rig's config, or the study's
printed tables. Light on purpose (no model, no scipy): the claims ledger reads it to tell a circular claim (one whose
statistic reads what the rig was given) from a test of the model.
"""

from __future__ import annotations

from bearingrqa.experiment.schema import TRUTH_PREFIX

SOURCES = ("model", "configured", "printed")

#: Where every quantity the rig writes comes from (issue 28): ``model`` (computed by the 2-DOF model and the signal
#: path: housing transfer, sensor noise), ``configured`` (set by the rig's config) or ``printed`` (taken from the
#: study's tables). A claim whose statistic reads a configured or printed quantity is circular on the rig's data.
#: Keys: the recording's columns, the manifest's (truth) columns and the quantities derived from them downstream.
PROVENANCE = {
    "time_s": "configured",          # rig.fs_hz, rig.n_samples
    "acc_vertical": "model",         # the model's ÿ through the housing transfer path, plus sensor noise
    "acc_horizontal": "model",
    "v_or": "configured",            # outer ring: ambient + rise per 10 Hz of rig.temperature
    "v_ir": "printed",               # inner ring: the outer ring + the printed ΔT of Tables 7.3–7.7
    "t_outer_c": "configured",       # from v_or (thermistor chain)
    "t_inner_c": "printed",          # from v_ir
    "delta_t_c": "printed",          # t_inner − t_outer: the printed ΔT interpolated
    "delta_ric_um": "printed",       # the thermal reduction of the printed ΔT (SPEC §5)
    "operating_ric_um": "printed",   # mounted − ΔRIC
    "mounted_ric_um": "configured",  # nominal + rig.mounted_ric_sd_um (the design's clearance axis)
    "bearing": "configured", "ric_um": "configured", "speed_hz": "configured", "path": "configured",
    "fs_hz": "configured", "data_source": "configured",
    **{f"{TRUTH_PREFIX}{name}": source for name, source in (
        ("mounted_ric_um", "configured"), ("operating_ric_um", "printed"), ("delta_t_c", "printed"),
        ("delta_ric_um", "printed"), ("speed_hz", "configured"), ("inner_count", "configured"),
        ("outer_count", "configured"), ("inner_amplitude_um", "configured"), ("outer_amplitude_um", "configured"),
        ("inner_phase_rad", "configured"), ("outer_phase_rad", "configured"), ("damping_Ns_per_m", "configured"))},
}
#: What a real recording would need in place of each configured or printed quantity a claim reads.
REAL_DATA_NEEDED = {
    "t_outer_c": "measured outer-ring temperatures (thermistor voltages v_or)",
    "t_inner_c": "measured inner-ring temperatures (thermistor voltages v_ir)",
    "delta_t_c": "measured ring temperatures of both rings (v_ir, v_or)",
    "delta_ric_um": "measured ring temperatures (the thermal reduction follows from their difference)",
    "operating_ric_um": "measured ring temperatures",
    "mounted_ric_um": "the clearances measured at mounting",
}
