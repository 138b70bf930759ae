"""The study's tables as DataFrames, and one writer for CSV, Markdown and LaTeX copies."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pandas as pd

from bearingrqa.atomic import write_text
from bearingrqa.bearing import BearingGeometry, characteristic_frequencies
from bearingrqa.experiment import clearance_reduction_tables


def table_6_7(bearing_cfg: dict[str, Any]) -> pd.DataFrame:
    """Table 6.7: characteristic frequencies per 1 Hz of shaft speed, Table 6.6 geometry (D = 15.870 mm)."""
    freqs = characteristic_frequencies(BearingGeometry.from_config(bearing_cfg, catalogue=True), 1.0)
    table = pd.DataFrame({"value_hz": freqs.as_dict()})
    table.index.name = "characteristic_frequency"
    return table


def tables_7_3_to_7_7(bearing_cfg: dict[str, Any], thermal_cfg: dict[str, Any]) -> dict[float, pd.DataFrame]:
    """Tables 7.3–7.7: per speed (Hz), the printed ΔT (°C) and the ΔRIC (µm) it implies, clearances as columns."""
    long = clearance_reduction_tables(bearing_cfg["pitch_diameter_mm"], thermal_cfg["expansion_per_K"])
    tables = {}
    for speed, group in long.groupby("speed_hz"):
        wide = group.set_index("ric_um")[["delta_t_c", "delta_ric_um"]].T
        wide.columns = [f"{ric:g} um" for ric in wide.columns]
        wide.index = ["delta_T [degC]", "delta_RIC [um]"]
        wide.index.name = "quantity"
        tables[float(speed)] = wide
    return tables


def write_table(
    df: pd.DataFrame, stem: str | os.PathLike, *, decimals: int = 3, caption: str = "", latex: bool = False
) -> list[Path]:
    """Write ``df`` as ``stem.csv`` (full precision) and ``stem.md`` (rounded, caption first); ``stem.tex`` too
    if ``latex``. Returns the written paths."""
    stem = Path(stem)
    written = [stem.with_suffix(".csv"), stem.with_suffix(".md")]
    write_text(written[0], df.to_csv())
    markdown = df.to_markdown(floatfmt=f".{decimals}f")
    write_text(written[1], (f"{caption}\n\n" if caption else "") + markdown + "\n")
    if latex:
        written.append(stem.with_suffix(".tex"))
        write_text(
            written[-1], df.to_latex(float_format=f"%.{decimals}f", caption=caption or None)
        )
    return written
