"""Rule damping_scan: the scan's parts gathered (results/robustness/damping_scan.nc), the table behind the phase
diagrams and one phase-diagram figure per model verdict statistic (issue 13)."""

from bearingrqa.claims import gather, region_text, scan_table
from bearingrqa.cube import provenance_attrs, read_cube, write_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.plots import FIGURE_STEMS, damping_phase_figure, save_figure
from bearingrqa.tables import write_table

log = setup_rule_logging(snakemake.log[0], "damping_scan")
ds = gather([read_cube(p) for p in snakemake.input])
ds.attrs.update(provenance_attrs(snakemake.config, data_source="model"))
damping = snakemake.params.damping
default = {"c0_Ns_per_m": float(damping["c0_Ns_per_m"]), "k_ric": float(damping["k_ric"]),
           "force_y_N": float(snakemake.params.force_y_N), "waviness_scale": 1.0}
ds.attrs["default_point"] = ", ".join(f"{k} = {v:g}" for k, v in default.items())
ds.attrs["model_c0"], ds.attrs["model_k_ric"] = default["c0_Ns_per_m"], default["k_ric"]  # the claims' S4
ds.attrs["region_all_three"] = region_text(ds)
ds.attrs["region_all_three_beyond_chance"] = region_text(ds, beyond_chance=True)
write_cube(ds, snakemake.output.nc)
table = scan_table(ds)
write_table(table, snakemake.output.table[: -len(".csv")], decimals=3, caption=(
    f"Damping-law scan: per point (c0 N·s/m, k_ric, F_y N, waviness factor) the share, one-sided permutation p, "
    f"chance of the criterion and three-way verdict of each model statistic; RIC {ds.attrs['ric_um']} µm, speeds "
    f"{' '.join(f'{s:g}' for s in ds['speed'].values)} Hz, {ds.attrs['permutations']} permutations per point. "
    f"Default law: {ds.attrs['default_point']}. All three criteria met: {ds.attrs['region_all_three']}; all three "
    f"reproduced beyond chance: {ds.attrs['region_all_three_beyond_chance']}."))
for statistic, stem in FIGURE_STEMS.items():
    paths = [p for p in snakemake.output.figures if f"/{stem}." in p]
    save_figure(damping_phase_figure(ds, statistic, default), paths)
    log.info("%s: %s", statistic, paths[0])
log.info("all three criteria met: %s", ds.attrs["region_all_three"])
log.info("all three beyond chance: %s", ds.attrs["region_all_three_beyond_chance"])
