"""The Table 7.10 analogues of a sensitivity analysis (:func:`bearingrqa.sensitivity.analyse`): the table per fit
and clearance basis with its caption (Markdown, CSV, LaTeX), the study's printed Table 7.10, and the two side by
side.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from bearingrqa.sensitivity.settings import BASES, COMPARISON_STEM, MIN_CLEARANCES, TABLE_STEM


def speed_column(speed_hz: float) -> str:
    return f"{float(speed_hz):g} Hz"


def sensitivity_table(result: xr.Dataset, fit: str, basis: str) -> pd.DataFrame:
    """Table 7.10 analogue (%): one row per quantifier plus a ``mean`` row, one column per speed plus ``mean``
    (of the speed columns; the corner is the overall mean). NaN everywhere if the analysis was skipped."""
    pct = result["sensitivity_pct"].sel(fit=fit, basis=basis).transpose("quantifier", "speed")
    table = pd.DataFrame(pct.values, index=pd.Index(result["quantifier"].values, name="quantifier"),
                         columns=[speed_column(s) for s in result["speed"].values])
    with np.errstate(all="ignore"):
        table["mean"] = table.mean(axis=1, skipna=True)
        table.loc["mean"] = table.mean(axis=0, skipna=True)
    return table


def table_caption(result: xr.Dataset, fit: str, basis: str) -> str:
    """What the table is, its fit and basis, how many bearings each share counts, and any skip or note."""
    low, high = (float(v) for v in str(result.attrs["normal_range_um"]).split())
    kind = "fit (b), middle clearances (headline)" if fit == result.attrs["headline_fit"] else "fit (a), all clearances"
    parts = [
        f"Table 7.10 analogue: sensitivity (%) of the RQA quantifiers, share of bearings whose quadratic fit "
        f"of the window means opens upward with its vertex in {result.attrs['normal_class']} "
        f"[{low:g}, {high:g}] µm. {kind}: nominal clearances {result.attrs[f'fit_{fit}_nominal_clearances_um']} µm; "
        f"x = {basis} clearance; data source: {result.attrs.get('data_source', 'unknown')}."
    ]
    status = result.attrs.get("status", "ok")
    if status != "ok":
        parts.append(status + ".")
    else:
        n_fit = result["n_fitted"].sel(fit=fit, basis=basis)
        n_exc = result["n_excluded"].sel(fit=fit, basis=basis)
        per_speed = ", ".join(
            f"{speed_column(s)}: {int(n_fit.sel(speed=s).min())}"
            + (f"–{int(n_fit.sel(speed=s).max())}" if int(n_fit.sel(speed=s).max()) != int(n_fit.sel(speed=s).min())
               else "")
            for s in result["speed"].values)
        parts.append(f"Bearings per share (denominator) — {per_speed}; {int(n_exc.max())} at most left out "
                     f"(fewer than {MIN_CLEARANCES} clearances with data).")
    if result.attrs.get("notes"):
        parts.append(str(result.attrs["notes"]) + ".")
    return " ".join(parts)


_LATEX = {"%": r"\%", "≥": r"$\geq$", "—": "--", "−": "-", "–": "--", "Δ": r"$\Delta$", "_": r"\_", "&": r"\&",
          "#": r"\#"}


def latex_caption(text: str) -> str:
    """``text`` with LaTeX's special characters escaped and the symbols outside pdflatex's UTF-8 set spelled out."""
    return "".join(_LATEX.get(ch, ch) for ch in text)


def study_table_7_10() -> pd.DataFrame:
    """The study's printed Table 7.10 (%): index quantifier, columns speeds in Hz (float) and ``mean``."""
    with files("bearingrqa.data").joinpath("study_table_7_10.csv").open() as fh:
        table = pd.read_csv(fh, comment="#", index_col="quantifier")
    table.columns = [c if c == "mean" else float(c) for c in table.columns]
    return table.astype(float)


def top_quantifiers(means: pd.Series, k: int = 3) -> list[tuple[str, float]]:
    """The ``k`` quantifiers of highest mean sensitivity, plus any tied with the k-th (NaN last, never listed)."""
    s = means.drop(labels=["mean"], errors="ignore").dropna().sort_values(ascending=False, kind="stable")
    if s.empty:
        return []
    cut = s.iloc[min(k, s.size) - 1]
    return [(str(q), float(v)) for q, v in s.items() if v >= cut]


def format_top(top: list[tuple[str, float]]) -> str:
    return ", ".join(f"{q} {v:.1f} %" for q, v in top) if top else "none (no sensitivities)"


def comparison_table(run: pd.DataFrame, study: pd.DataFrame | None = None) -> pd.DataFrame:
    """The study's Table 7.10 beside this run's table (both %), per speed and for the mean:
    ``study <col>``, ``run <col>``, ``run - study <col>``; then ``study rank``/``run rank`` (1 = most sensitive,
    ties share the rank) and a ``mean`` row. Speeds present in only one of them are NaN in the other."""
    study = study_table_7_10() if study is None else study
    study = study.rename(columns={c: speed_column(c) for c in study.columns if c != "mean"})
    study = study.drop(index="mean", errors="ignore")
    run = run.drop(index="mean", errors="ignore")
    rows = list(study.index) + [q for q in run.index if q not in study.index]
    speeds = sorted({c for c in list(study.columns) + list(run.columns) if c != "mean"},
                    key=lambda c: float(c.split()[0]))
    out = pd.DataFrame(index=pd.Index(rows, name="quantifier"))
    for col in [*speeds, "mean"]:
        a = study[col].reindex(rows) if col in study else pd.Series(np.nan, index=rows)
        b = run[col].reindex(rows) if col in run else pd.Series(np.nan, index=rows)
        out[f"study {col}"] = a.to_numpy(float)
        out[f"run {col}"] = b.to_numpy(float)
        out[f"run - study {col}"] = (b - a).to_numpy(float)
    out["study rank"] = out["study mean"].rank(ascending=False, method="min")
    out["run rank"] = out["run mean"].rank(ascending=False, method="min")
    with np.errstate(all="ignore"):
        mean_row = out.mean(axis=0, skipna=True)
    mean_row[["study rank", "run rank"]] = np.nan
    out.loc["mean"] = mean_row
    return out


def write_tables(result: xr.Dataset, tables_dir: str | Path) -> list[Path]:
    """Every sensitivity table (CSV, Markdown, LaTeX) and the study-vs-run comparison (CSV, Markdown) of
    ``result`` under ``tables_dir``. A skipped analysis writes the same files, NaN-valued, saying why."""
    from bearingrqa.tables import write_table

    tables_dir = Path(tables_dir)
    written: list[Path] = []
    for fit in result["fit"].values:
        for basis in BASES:
            table = sensitivity_table(result, str(fit), basis)
            stem = tables_dir / TABLE_STEM.format(fit=fit, basis=basis)
            caption = table_caption(result, str(fit), basis)
            # LaTeX first with a LaTeX-safe caption, then CSV and Markdown again with the plain one
            tex = write_table(table, stem, decimals=1, caption=latex_caption(caption), latex=True)[-1]
            written += [*write_table(table, stem, decimals=1, caption=caption), tex]
    headline = sensitivity_table(result, result.attrs["headline_fit"], "mounted")
    comparison = comparison_table(headline)
    study_top = format_top(top_quantifiers(comparison["study mean"]))
    run_top = format_top(top_quantifiers(comparison["run mean"]))
    run_speeds = [speed_column(s) for s in result["speed"].values]
    study_speeds = [speed_column(s) for s in study_table_7_10().columns if s != "mean"]
    caption = (
        f"The study's printed Table 7.10 beside this run's headline table ({result.attrs['headline_fit']}, "
        f"mounted clearance; data source: {result.attrs.get('data_source', 'unknown')}), in %, and run − study. "
        f"Top-3 by mean sensitivity: study {study_top}; this run {run_top}."
    )
    if run_speeds != study_speeds:
        caption += (f" This run's speeds ({', '.join(run_speeds) or 'none'}) differ from the study's "
                    f"({', '.join(study_speeds)}): its mean is over its own speeds.")
    if result.attrs.get("status", "ok") != "ok":
        caption += f" This run: {result.attrs['status']}."
    written += write_table(comparison, tables_dir / COMPARISON_STEM, decimals=1, caption=caption)
    return written
