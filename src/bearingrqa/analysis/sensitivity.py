"""Sensitivity of the RQA quantifiers to the radial internal clearance (SPEC §11, thesis §7.4.3, Table 7.10).

Per bearing, speed and quantifier: the mean and standard deviation over windows at each clearance, then a
quadratic in RIC fitted to the means of (a) all clearances and (b) the middle ``middle_fit_clearances`` of
them. A *hit* is a parabola that opens upward (leading coefficient > 0) with its vertex inside the normal
clearance class (CN = 22–39 µm, bounds inclusive). Sensitivity(q, f_s) = the share (%) of the bearings with a
fit that hit. The x of each point is the recording's measured clearance, not the nominal one: the mounted
clearance ``mounted_ric_um`` (basis ``mounted``) or the operating clearance ``operating_ric_um`` = mounted − ΔRIC
(basis ``operating``). Which clearances form fit (b) is decided on the nominal clearance axis of the cube.

:func:`analyse` returns one dataset holding everything (window statistics, fit coefficients, vertices, hits,
sensitivities, counts); :func:`sensitivity_table` turns it into the Table 7.10 analogue and
:func:`comparison_table` sets that beside the study's printed Table 7.10 (:func:`study_table_7_10`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from importlib.resources import files
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from bearingrqa.analysis.settings import BASES, COMPARISON_STEM, MIN_CLEARANCES, TABLE_STEM, fit_names
from bearingrqa.rqa import QUANTIFIERS

#: Quantifiers of Table 7.10: all but RR, which the fixed-recurrence-rate threshold holds constant.
TABLE_QUANTIFIERS = tuple(q for q in QUANTIFIERS if q != "RR")
#: Clearance bases of the fits and the per-recording cube variable that gives each point's x (µm).
BASIS_VARIABLE = {"mounted": "mounted_ric_um", "operating": "operating_ric_um"}
#: A quadratic needs three points: fewer clearances overall ⇒ the analysis is skipped, fewer for one
#: bearing ⇒ that bearing is left out of the share (and counted).
#: Vertices within this distance (µm) of a class bound count as inside (the bounds are inclusive).
BOUND_TOLERANCE_UM = 1e-9


@dataclass(frozen=True)
class SensitivitySettings:
    """Config section ``sensitivity`` plus the normal class's range from ``bearing.clearance_classes_um``."""

    normal_class: str = "CN"
    normal_range_um: tuple[float, float] = (22.0, 39.0)
    middle_fit_clearances: int = 4

    def __post_init__(self):
        low, high = self.normal_range_um
        if not high > low:
            raise ValueError(f"normal clearance range must be [low, high], got {self.normal_range_um}")
        if self.middle_fit_clearances < MIN_CLEARANCES:
            raise ValueError(f"middle_fit_clearances must be ≥ {MIN_CLEARANCES}, got {self.middle_fit_clearances}")

    @classmethod
    def from_sections(cls, sensitivity: dict[str, Any], clearance_classes_um: dict[str, Sequence[float]]):
        name = sensitivity["normal_class"]
        if name not in clearance_classes_um:
            raise ValueError(f"sensitivity.normal_class {name!r} is not one of {sorted(clearance_classes_um)}")
        low, high = clearance_classes_um[name]
        return cls(name, (float(low), float(high)), int(sensitivity["middle_fit_clearances"]))

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> SensitivitySettings:
        """From a whole config (sections ``sensitivity`` and ``bearing``)."""
        return cls.from_sections(config["sensitivity"], config["bearing"]["clearance_classes_um"])


# ---- fit definitions --------------------------------------------------------------------------------------


def middle_slice(n_clearances: int, middle: int) -> slice:
    """Positions (in the sorted nominal clearances) of the middle ``middle``: as many dropped at each end;
    an odd surplus drops one more at the top. Fewer clearances than ``middle`` ⇒ all of them."""
    k = min(middle, n_clearances)
    start = (n_clearances - k) // 2
    return slice(start, start + k)


def skip_reason(n_clearances: int) -> str | None:
    """None if a quadratic can be fitted, else why the analysis is skipped."""
    if n_clearances < MIN_CLEARANCES:
        return (f"skipped: needs ≥ {MIN_CLEARANCES} clearances for a quadratic fit, the data have "
                f"{n_clearances}")
    return None


# ---- one fit ---------------------------------------------------------------------------------------------


def quadratic_fit(x: Sequence[float], y: Sequence[float]) -> np.ndarray:
    """Least-squares quadratic y ≈ c0 + c1 x + c2 x² through the finite (x, y) pairs; returns (c0, c1, c2).

    NaN coefficients if fewer than three distinct finite x remain. Fitted on a scaled domain
    (``numpy.polynomial.Polynomial.fit``) and converted back to x in its own units.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    if np.unique(x[ok]).size < MIN_CLEARANCES:
        return np.full(3, np.nan)
    coef = np.polynomial.Polynomial.fit(x[ok], y[ok], 2).convert().coef
    out = np.zeros(3)
    out[: coef.size] = coef
    return out


def vertex(coef: Sequence[float]) -> float:
    """x of the parabola's extremum, −c1 / (2 c2); NaN for a straight line or missing fit."""
    c0, c1, c2 = (float(c) for c in coef)
    if not np.isfinite(c2) or c2 == 0.0:
        return float("nan")
    return -c1 / (2.0 * c2)


def is_hit(coef: Sequence[float], normal_range_um: tuple[float, float]) -> bool:
    """Upward parabola (c2 > 0) whose vertex lies in [low, high] (inclusive)."""
    return bool(hit_mask(np.asarray(coef, dtype=float), normal_range_um))


# ---- many fits at once ------------------------------------------------------------------------------------


def quadratic_fits(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """:func:`quadratic_fit` of every row at once: x and y broadcast to (..., n points); returns (..., 3)
    coefficients (c0, c1, c2), x in its own units, NaN where fewer than three distinct finite x remain.

    Closed-form normal equations (Cramer's rule) on x centred and scaled to [−1, 1] per row, so a permutation
    or bootstrap null of millions of 4- and 6-point fits needs no Python loop.
    """
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    ok = np.isfinite(x) & np.isfinite(y)
    lo = np.where(ok, x, np.inf).min(axis=-1, keepdims=True)
    hi = np.where(ok, x, -np.inf).max(axis=-1, keepdims=True)
    with np.errstate(invalid="ignore"):
        centre = np.where(np.isfinite(lo), 0.5 * (lo + hi), 0.0)
        half = np.where(np.isfinite(lo) & (hi > lo), 0.5 * (hi - lo), 1.0)
    t = np.where(ok, (x - centre) / half, 0.0)
    w = ok.astype(float)
    yw = np.where(ok, y, 0.0)
    t2 = t * t
    s0, s1, s2, s3, s4 = (w.sum(-1), (w * t).sum(-1), (w * t2).sum(-1), (w * t2 * t).sum(-1), (w * t2 * t2).sum(-1))
    b0, b1, b2 = yw.sum(-1), (yw * t).sum(-1), (yw * t2).sum(-1)
    # adjugate of the symmetric normal matrix [[s0, s1, s2], [s1, s2, s3], [s2, s3, s4]]
    a00, a01, a02 = s2 * s4 - s3 * s3, s2 * s3 - s1 * s4, s1 * s3 - s2 * s2
    a11, a12, a22 = s0 * s4 - s2 * s2, s1 * s2 - s0 * s3, s0 * s2 - s1 * s1
    det = s0 * a00 + s1 * a01 + s2 * a02
    xs = np.sort(np.where(ok, x, np.nan), axis=-1)
    distinct = ok.any(axis=-1) + (np.diff(xs, axis=-1) > 0).sum(axis=-1)
    good = (distinct >= MIN_CLEARANCES) & (det > 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        det = np.where(good, det, np.nan)
        k0 = (a00 * b0 + a01 * b1 + a02 * b2) / det
        k1 = (a01 * b0 + a11 * b1 + a12 * b2) / det
        k2 = (a02 * b0 + a12 * b1 + a22 * b2) / det
    c, h = centre[..., 0], half[..., 0]
    return np.stack([k0 - k1 * c / h + k2 * c * c / (h * h), k1 / h - 2.0 * k2 * c / (h * h), k2 / (h * h)],
                    axis=-1)


def hit_mask(coef: np.ndarray, normal_range_um: tuple[float, float]) -> np.ndarray:
    """:func:`is_hit` of every row of (..., 3) coefficients: c2 > 0 and vertex −c1 / (2 c2) in [low, high]
    (inclusive, ± BOUND_TOLERANCE_UM); False where not fitted."""
    c1, c2 = coef[..., 1], coef[..., 2]
    low, high = normal_range_um
    up = np.isfinite(c2) & (c2 > 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        vert = np.where(up, -c1 / (2.0 * np.where(up, c2, 1.0)), np.nan)
    return up & (vert >= low - BOUND_TOLERANCE_UM) & (vert <= high + BOUND_TOLERANCE_UM)


# ---- the whole analysis ----------------------------------------------------------------------------------


def window_values(cube: xr.Dataset, quantifiers: Sequence[str]) -> np.ndarray:
    """The windows' values of ``quantifiers`` as one array (bearing, ric, speed, quantifier, window)."""
    stack = xr.concat([cube[q] for q in quantifiers], dim=pd.Index(list(quantifiers), name="quantifier"))
    return stack.transpose("bearing", "ric", "speed", "quantifier", "window").values


def window_statistics(cube: xr.Dataset, quantifiers: Sequence[str]) -> xr.Dataset:
    """Mean, sample std (ddof = 1; NaN with < 2 windows) and count of the finite windows, per
    (bearing, ric, speed, quantifier). NaN windows are ignored; a recording without any is NaN."""
    values = window_values(cube, quantifiers)
    finite = np.isfinite(values)
    count = finite.sum(axis=-1)
    total = np.where(finite, values, 0.0).sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, total / count, np.nan)
        sq = np.where(finite, (values - mean[..., None]) ** 2, 0.0).sum(axis=-1)
        std = np.where(count > 1, np.sqrt(sq / (count - 1)), np.nan)
    dims = ("bearing", "ric", "speed", "quantifier")
    return xr.Dataset(
        {
            "mean": (dims, mean, {"long_name": "mean of the quantifier over the recording's windows",
                                  "units": "units of the quantifier (see quantifier_units)"}),
            "std": (dims, std, {"long_name": "sample standard deviation (ddof = 1) over the windows",
                                "units": "units of the quantifier (see quantifier_units)"}),
            "n_windows_used": (dims, count.astype(np.int32), {"long_name": "finite windows", "units": "1"}),
        },
        coords={"bearing": cube["bearing"].values, "ric": cube["ric"].values, "speed": cube["speed"].values,
                "quantifier": list(quantifiers)},
    )


def _clearance_x(cube: xr.Dataset) -> tuple[np.ndarray, list[str]]:
    """x (µm) of every (bearing, ric, speed) per basis, and notes on fallbacks."""
    notes = []
    shape = (cube.sizes["bearing"], cube.sizes["ric"], cube.sizes["speed"])
    nominal = np.broadcast_to(cube["ric"].values[None, :, None], shape).astype(float)
    x = np.empty((*shape, len(BASES)))
    for k, basis in enumerate(BASES):
        name = BASIS_VARIABLE[basis]
        if name in cube:
            x[..., k] = cube[name].transpose("bearing", "ric", "speed").values
        elif basis == "mounted":
            x[..., k] = nominal
            notes.append("cube has no mounted_ric_um: mounted basis uses the nominal clearance")
        else:
            x[..., k] = x[..., 0]
            notes.append("cube has no operating_ric_um: operating basis uses the mounted clearance")
    if "delta_t_c" in cube:
        present = np.isfinite(x[..., 0])
        no_temp = present & ~np.isfinite(cube["delta_t_c"].transpose("bearing", "ric", "speed").values)
        if no_temp.any():
            notes.append(f"{int(no_temp.sum())} of {int(present.sum())} recordings have no temperatures: their "
                         "operating clearance is the mounted clearance")
    return x, notes


def clearance_x(cube: xr.Dataset) -> np.ndarray:
    """x (µm) of every (bearing, ric, speed) per basis (mounted, operating): (bearing, ric, speed, basis)."""
    return _clearance_x(cube)[0]


def analyse(cube: xr.Dataset, settings: SensitivitySettings,
            quantifiers: Sequence[str] = TABLE_QUANTIFIERS) -> xr.Dataset:
    """The sensitivity analysis of an experiment cube (dims bearing, ric, speed, window; SPEC §10).

    Returns a dataset with
    ``mean``, ``std``, ``n_windows_used`` (bearing, ric, speed, quantifier); ``x_um`` (bearing, ric, speed,
    basis); ``coef`` (bearing, speed, quantifier, fit, basis, power), ``vertex_um``, ``leading_coefficient``,
    ``hit`` (1 / 0, NaN where the bearing had too few clearances), ``n_points`` (bearing, speed, quantifier, fit,
    basis); ``sensitivity_pct``, ``n_fitted``, ``n_excluded`` (quantifier, speed, fit, basis). ``attrs['status']``
    is ``'ok'`` or the skip reason (fewer than 3 clearances: statistics only, fits NaN).
    """
    quantifiers = [q for q in quantifiers if q in cube]
    if not quantifiers:
        raise ValueError("the cube holds none of the quantifiers asked for")
    n_ric = cube.sizes["ric"]
    fits = fit_names(n_ric, settings.middle_fit_clearances)
    fit_positions = {fits[0]: middle_slice(n_ric, settings.middle_fit_clearances), fits[1]: slice(0, n_ric)}
    rics = cube["ric"].values.astype(float)
    if np.any(np.diff(rics) <= 0):
        cube = cube.sortby("ric")
        rics = cube["ric"].values.astype(float)
    stats = window_statistics(cube, quantifiers)
    x, notes = _clearance_x(cube)
    reason = skip_reason(n_ric)

    nb, ns, nq, nf, nbasis = cube.sizes["bearing"], cube.sizes["speed"], len(quantifiers), len(fits), len(BASES)
    coef = np.full((nb, ns, nq, nf, nbasis, 3), np.nan)
    n_points = np.zeros((nb, ns, nq, nf, nbasis), dtype=np.int32)
    means = stats["mean"].values  # bearing, ric, speed, quantifier
    if reason is None:
        for f, fit in enumerate(fits):
            sl = fit_positions[fit]
            xs = np.moveaxis(x[:, sl], 1, -1)[:, :, None, :, :]      # bearing, speed, 1, basis, point
            ys = np.moveaxis(means[:, sl], 1, -1)[:, :, :, None, :]  # bearing, speed, quantifier, 1, point
            n_points[:, :, :, f] = (np.isfinite(xs) & np.isfinite(ys)).sum(axis=-1)
            coef[:, :, :, f] = quadratic_fits(xs, ys)
    c2 = coef[..., 2]
    fitted = np.isfinite(c2)
    with np.errstate(invalid="ignore", divide="ignore"):
        vert = np.where(fitted & (c2 != 0), -coef[..., 1] / (2.0 * c2), np.nan)
    low, high = settings.normal_range_um
    hit_bool = hit_mask(coef, settings.normal_range_um)
    hit = np.where(fitted, hit_bool.astype(float), np.nan)
    n_fitted = fitted.sum(axis=0)
    n_hits = hit_bool.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        pct = np.where(n_fitted > 0, 100.0 * n_hits / n_fitted, np.nan)
    n_excluded = nb - n_fitted

    fit_clearances = {fit: " ".join(f"{r:g}" for r in rics[fit_positions[fit]]) for fit in fits}
    units = [str(cube[q].attrs.get("units", "")) for q in quantifiers]
    dims5 = ("bearing", "speed", "quantifier", "fit", "basis")
    dims4 = ("quantifier", "speed", "fit", "basis")
    ds = stats.assign(
        x_um=(("bearing", "ric", "speed", "basis"), x,
              {"units": "µm", "long_name": "clearance of each point: mounted or operating (mounted − ΔRIC)"}),
        coef=((*dims5, "power"), coef,
              {"long_name": "quadratic fit mean ≈ c0 + c1 x + c2 x², x in µm",
               "units": "quantifier units per µm^power"}),
        vertex_um=(dims5, vert, {"units": "µm", "long_name": "vertex of the fitted parabola, −c1 / (2 c2)"}),
        leading_coefficient=(dims5, coef[..., 2],
                             {"units": "quantifier units per µm²", "long_name": "c2 (> 0: opens upward)"}),
        hit=(dims5, hit, {"units": "1", "long_name": f"c2 > 0 and vertex in {settings.normal_class} "
                          f"[{low:g}, {high:g}] µm; NaN: too few clearances for a fit"}),
        n_points=(dims5, n_points, {"units": "1", "long_name": "clearances with a finite mean in the fit"}),
        sensitivity_pct=(dims4, np.moveaxis(pct, 1, 0),
                         {"units": "%", "long_name": "share of the fitted bearings with a hit"}),
        n_fitted=(dims4, np.moveaxis(n_fitted, 1, 0).astype(np.int32),
                  {"units": "1", "long_name": "bearings with enough clearances for the fit (the denominator)"}),
        n_excluded=(dims4, np.moveaxis(n_excluded, 1, 0).astype(np.int32),
                    {"units": "1", "long_name": "bearings left out: fewer than 3 clearances with data"}),
    )
    ds = ds.assign_coords(
        fit=("fit", list(fits), {"long_name": "fit (b): middle clearances (headline); fit (a): all clearances"}),
        basis=("basis", list(BASES)),
        power=("power", [0, 1, 2]),
        quantifier_units=("quantifier", units),
    )
    ds["ric"].attrs.update({"units": "µm", "long_name": "nominal radial internal clearance"})
    ds["speed"].attrs.update({"units": "Hz", "long_name": "shaft speed"})
    ds.attrs.update({
        "status": reason or "ok",
        "normal_class": settings.normal_class,
        "normal_range_um": f"{low:g} {high:g}",
        "middle_fit_clearances": settings.middle_fit_clearances,
        "headline_fit": fits[0],
        **{f"fit_{fit}_nominal_clearances_um": fit_clearances[fit] for fit in fits},
        "x_definition": "x of each point = the recording's mounted_ric_um (basis mounted) or operating_ric_um "
                        "(basis operating) from the cube; fit subsets chosen on the nominal clearance axis",
        "hit_definition": "leading coefficient > 0 and vertex within the normal class, bounds inclusive",
        "notes": "; ".join(notes) if notes else "",
    })
    for key in ("data_source", "config_hash", "bearingrqa_version"):
        if key in cube.attrs:
            ds.attrs[f"cube_{key}"] = cube.attrs[key]
    if "data_source" in cube.attrs:
        ds.attrs["data_source"] = cube.attrs["data_source"]
    return ds


# ---- tables ----------------------------------------------------------------------------------------------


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


# ---- writing ---------------------------------------------------------------------------------------------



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
