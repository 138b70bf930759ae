"""Rule fig_table_4_1_window: Figs 4.3–4.5 on the window of Table 4.1: the series (raw acceleration and the
conditioned series the RQA reads), its amplitude spectrum raw and conditioned (Fig 4.4), and its recurrence plot with
the recording's τ, m and the RQA's threshold (Fig 4.5)."""

from bearingrqa.cube import read_window
from bearingrqa.experiment import Preprocessing, read_summaries, recording_file
from bearingrqa.logs import setup_rule_logging
from bearingrqa.monitoring import raw_windows
from bearingrqa.plots import recurrence_figure, recurrence_of_window, save_figure, spectrum_figure, window_series_figure
from bearingrqa.rqa import RQASettings

log = setup_rule_logging(snakemake.log[0], "fig_table_4_1_window")
rec, w = snakemake.params.recording, int(snakemake.params.window)
cfg = dict(snakemake.params.items())
pre = Preprocessing.from_config(cfg)
summary = read_summaries(snakemake.input.validated)[rec]
conditioned, attrs = read_window(recording_file(snakemake.input.windows, rec), w)
raw = raw_windows(snakemake.input.recording, float(summary["fs_hz"]), pre)[w]
fs = float(attrs["analysis_rate_hz"])
source = "virtual rig, generated" if snakemake.params.data_source == "virtual-rig" else "measured"
case = f"{rec}, window {w} ({len(conditioned)} samples, {source})"
png, pdf = snakemake.output.png, snakemake.output.pdf
figures = [
    window_series_figure(conditioned, raw, fs, f"The window of Table 4.1: {case}"),
    spectrum_figure(raw, fs, "raw acceleration", "m/s²", f"Spectrum of the raw window: {case}", pre.lowpass_hz),
    spectrum_figure(conditioned, fs, "conditioned series", "σ", f"Spectrum of the conditioned window: {case}",
                    pre.lowpass_hz),
]
rq = snakemake.params.recurrence
settings = RQASettings.from_config({"recurrence": rq})
tau, m = int(attrs["tau"]), int(attrs["m"])
R, eps = recurrence_of_window(conditioned, tau, m, rq["rate"], rq["norm"], rq["theiler"],
                              settings.window_epsilon(conditioned))
figures.append(recurrence_figure(R, dt_s=1.0 / fs, title=f"Recurrence plot of the window of Table 4.1: {case}",
                                 figure_number="4.5", info=f"τ = {tau}, m = {m}, {settings.threshold_label()}, "
                                 f"{rq['norm']} norm, ε = {eps:.3g}, Theiler w = {rq['theiler']}"))
for k, fig in enumerate(figures):
    save_figure(fig, [png[k], pdf[k]])
    log.info("wrote %s", png[k])
