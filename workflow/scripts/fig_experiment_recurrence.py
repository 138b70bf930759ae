"""Rule fig_experiment_recurrence: Figs 7.36–7.38, recurrence plots of the first window of the study's three
cases, with the recording's own τ and m (results/windows/{batch}/{rec}.nc) and the RQA's threshold (fixed rate,
SPEC §8, or fixed ε)."""

from bearingrqa.cube import read_window
from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots import recurrence_figure, recurrence_of_window, save_figure
from bearingrqa.rqa import RQASettings

log = setup_rule_logging(snakemake.log[0], "fig_experiment_recurrence")
rec = snakemake.params.recurrence
settings = RQASettings.from_config({"recurrence": rec})
window = int(snakemake.params.window)
source = "virtual rig, generated" if snakemake.params.data_source == "virtual-rig" else "measured"
for k, (path, case) in enumerate(zip(snakemake.params.windows, snakemake.params.cases, strict=True)):
    samples, attrs = read_window(path, window)
    tau, m = int(attrs["tau"]), int(attrs["m"])
    R, eps = recurrence_of_window(samples, tau, m, rec["rate"], rec["norm"], rec["theiler"],
                                  settings.window_epsilon(samples))
    info = (f"window {window} ({len(samples)} samples), τ = {tau}, m = {m}, {settings.threshold_label()}, "
            f"{rec['norm']} norm, ε = {eps:.3g}, Theiler w = {rec['theiler']}")
    title = (f"Recurrence plot, RIC = {case['ric_um']:g} µm, bearing {case['bearing']}, "
             f"f_s = {case['speed_hz']:g} Hz ({source})")
    fig = recurrence_figure(R, dt_s=1.0 / float(attrs["analysis_rate_hz"]), title=title,
                            figure_number=f"7.{36 + k}", info=info)
    save_figure(fig, [snakemake.output.png[k], snakemake.output.pdf[k]])
    log.info("%s: %s", path, info)
