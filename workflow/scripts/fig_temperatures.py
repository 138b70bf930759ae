"""Rule fig_temperatures: Fig 7.16, ring temperatures of one bearing from its thermistor voltages (SPEC §5)."""

import json

import pandas as pd

from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots_experiment import RingTemperatures, nearest, temperature_figure
from bearingrqa.plotstyle import save_figure
from bearingrqa.recordings import read_recording
from bearingrqa.thermal import Thermistor

log = setup_rule_logging(snakemake.log[0], "fig_temperatures")
thermistor = Thermistor.from_config(snakemake.params.thermal)
series, means = [], []
for path, summary_path in zip(snakemake.input.recordings, snakemake.input.validated, strict=True):
    summary = json.load(open(summary_path))
    rec = read_recording(path, summary["fs_hz"])
    if not rec.has_temperatures:
        log.info("%s: no thermistor voltages", path)
        continue
    temps = RingTemperatures.from_voltages(summary["speed_hz"], summary["ric_um"], rec.time_s, rec.v_ir, rec.v_or,
                                           thermistor)
    series.append(temps)
    means.append({"ric_um": temps.ric_um, "speed_hz": temps.speed_hz, "inner_c": float(temps.inner_c.mean()),
                  "outer_c": float(temps.outer_c.mean())})
shown = []
if series:
    ric = nearest([s.ric_um for s in series], [snakemake.params.ric_um])[0]
    shown = [s for s in series if s.ric_um == ric]
fig = temperature_figure(shown, pd.DataFrame(means), bearing=snakemake.params.bearing,
                         data_source=snakemake.params.data_source)
save_figure(fig, [snakemake.output.png, snakemake.output.pdf])
log.info("bearing %s: %d recordings with temperatures, %d shown in the time-series panel", snakemake.params.bearing,
         len(series), len(shown))
