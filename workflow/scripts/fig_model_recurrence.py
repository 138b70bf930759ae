"""Rule fig_model_recurrence: Figs 7.17–7.20, recurrence plots of one model window at the orbit clearances,
with the τ and m stored with the model windows and the RQA's threshold (fixed rate, SPEC §8, or fixed ε)."""

from bearingrqa.cube import read_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots import nearest, recurrence_figure, recurrence_of_window, save_figure
from bearingrqa.rqa import RQASettings

log = setup_rule_logging(snakemake.log[0], "fig_model_recurrence")
ds = read_cube(snakemake.input[0])
rec = snakemake.params.recurrence
settings = RQASettings.from_config({"recurrence": rec})
fs = float(ds.attrs["analysis_rate_hz"])
speed = float(ds.attrs["speed_hz"])
window = int(snakemake.params.window)
for k, ric_wanted in enumerate(snakemake.params.ric_um):
    ric = nearest(ds["ric"].values, [ric_wanted])[0]
    tau, m = int(ds["tau"].sel(ric=ric)), int(ds["m"].sel(ric=ric))
    samples = ds["acc_vertical"].sel(ric=ric).isel(window=window).values
    R, eps = recurrence_of_window(samples, tau, m, rec["rate"], rec["norm"], rec["theiler"],
                                  settings.window_epsilon(samples))
    note = "" if abs(ric - ric_wanted) < 1e-9 else f" (nearest sweep clearance to {ric_wanted:g} µm)"
    info = (f"model window {window}, τ = {tau}, m = {m}, {settings.threshold_label()}, {rec['norm']} norm, "
            f"ε = {eps:.3g}, Theiler w = {rec['theiler']}")
    fig = recurrence_figure(R, dt_s=1.0 / fs, title=f"Recurrence plot, RIC = {ric:g} µm{note}, f_s = {speed:g} Hz",
                            figure_number=f"7.{17 + k}", info=info)
    save_figure(fig, [snakemake.output.png[k], snakemake.output.pdf[k]])
    log.info("RIC %g µm (asked %g): %s", ric, ric_wanted, info)
