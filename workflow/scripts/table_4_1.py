"""Rule table_4_1: Table 4.1, the quantifiers of one experiment window beside the study's printed values.

The window's values are recomputed from the stored window (τ, m of the recording, fixed-rate threshold) and
checked against the stored RQA of the recording, so the table is exactly what the cube holds."""

import numpy as np

from bearingrqa.cube import read_cube, read_window
from bearingrqa.experiment import recording_file
from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots import one_window_table
from bearingrqa.rqa import QUANTIFIERS, RQASettings, rqa_window
from bearingrqa.tables import write_table

# The study's Table 4.1 (thesis §4.5.1): "one short-time series" of the experiment, case not stated.
STUDY_TABLE_4_1 = {"DET": 0.9120, "L": 5.725, "L_max": 2983, "ENTR": 0.281, "LAM": 0.9484, "TT": 4.0845,
                   "V_max": 24, "T1": 20.1351, "T2": 70.9559, "RPDE": 0.6292, "CLS": 0.5726, "TRANS": 0.5521}

log = setup_rule_logging(snakemake.log[0], "table_4_1")
stored = read_cube(recording_file(snakemake.input.rqa, snakemake.params.recording))
w = int(snakemake.params.window)
window, attrs = read_window(recording_file(snakemake.input.windows, snakemake.params.recording), w)
tau, m = int(attrs["tau"]), int(attrs["m"])
settings = RQASettings.from_config({"recurrence": snakemake.params.recurrence, "rqa": snakemake.params.rqa})
values = rqa_window(window, settings, tau, m)
for q in QUANTIFIERS:
    cube_value = float(stored[q].isel(window=w))
    if not np.isclose(values[q], cube_value, rtol=1e-12, atol=0, equal_nan=True):
        raise ValueError(f"{q}: recomputed {values[q]!r} differs from the stored {cube_value!r}")
table = one_window_table(values, STUDY_TABLE_4_1)
extra = {"recording": snakemake.params.recording, "window": w, "tau": tau, "m": m, "epsilon": values["epsilon"],
         "RR": values["RR"], "data_source": snakemake.params.data_source}
source = ("virtual rig — generated, not measured" if snakemake.params.data_source == "virtual-rig"
          else "measured recordings")
caption = (f"Table 4.1. Recurrence quantifiers of one window: recording {extra['recording']}, window {w} "
           f"(τ = {tau}, m = {m}, RR = {values['RR']:.4f}, ε = {values['epsilon']:.4g}; {source}). "
           "Column study_table_4_1: the study's printed values (case not stated in the study).")
write_table(table, snakemake.output.csv[: -len(".csv")], decimals=4, caption=caption)
log.info("Table 4.1 from %s window %d: %s", extra["recording"], w, table["this_run"].round(4).to_dict())
log.info("case: %s", extra)
