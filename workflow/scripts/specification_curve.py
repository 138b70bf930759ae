"""Rule specification_curve: the headline sensitivity under every specification of `robustness.specifications`, its
permutation null, bootstrap interval and verdict; the share beyond chance and the best specification against the
max-over-specifications null (issue 24)."""

import json
import time

from bearingrqa.atomic import write_text
from bearingrqa.cube import provenance_attrs, read_cube, write_cube
from bearingrqa.logs import setup_rule_logging
from bearingrqa.robustness import SpecificationSettings, place, specification_curve, summary_line
from bearingrqa.sensitivity import TABLE_QUANTIFIERS, SensitivitySettings

log = setup_rule_logging(snakemake.log[0], "specification_curve")
p = snakemake.params
grid = SpecificationSettings.from_config({"robustness": {"specifications": p.specifications},
                                          "recurrence": {"theiler": p.theiler}})
sensitivity = SensitivitySettings.from_sections(p.sensitivity, p.clearance_classes)
cube = read_cube(snakemake.input.cube)
quantifiers = [q for q in TABLE_QUANTIFIERS if q in cube]  # the 12 of Table 7.10
rqa_values = {}
for rqa_id in dict.fromkeys(grid.table()["rqa_spec"]):
    files = p.part_files.get(rqa_id)
    rqa_values[rqa_id] = None if files is None else place([read_cube(f) for f in files], cube, quantifiers)
    log.info("%s: %s", rqa_id, "the run's own RQA (the experiment cube)" if files is None else f"{len(files)} parts")
t0 = time.perf_counter()
table, draws, summary = specification_curve(cube, rqa_values, grid, sensitivity, float(p.robustness["alpha"]),
                                            int(p.robustness["permutations"]), int(p.robustness["bootstrap"]),
                                            int(p.seed), quantifiers)
log.info("%d specifications in %.1f s (B = %d, bootstrap %d): %s", len(table), time.perf_counter() - t0,
         p.robustness["permutations"], p.robustness["bootstrap"], summary["status"])
summary["line"] = summary_line(summary)
log.info("%s", summary["line"])
write_text(snakemake.output.csv, table.to_csv())
caption = (f"Specification curve of the headline sensitivity (overall mean of the Table 7.10 analogue, %): one row "
           f"per specification, its permutation null (mean, 95 % band; B = {p.robustness['permutations']}, the same "
           f"permutation of the clearance labels for every specification), one-sided p, bootstrap 95 % interval and "
           f"verdict (within {summary['tolerance_pp']:g} pp of the study's {summary['study_pct']:.1f} % and p < "
           f"{summary['alpha']:g}). {summary['line']} Data source: {summary['data_source']}.")
write_text(snakemake.output.md, caption + "\n\n" + table.to_markdown(floatfmt=".3f") + "\n")
draws.attrs.update(provenance_attrs(snakemake.config, data_source=cube.attrs.get("data_source")))
write_cube(draws, snakemake.output.nc)
write_text(snakemake.output.summary, json.dumps(summary, indent=1, default=float))
