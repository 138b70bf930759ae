"""Sensitivity of the RQA quantifiers to the radial internal clearance (SPEC §11, thesis §7.4.3, Table 7.10).

Per bearing, speed and quantifier: the mean and standard deviation over windows at each clearance, then a
quadratic in RIC fitted to the means of (a) all clearances and (b) the middle ``middle_fit_clearances`` of
them. A *hit* is a parabola that opens upward (leading coefficient > 0) with its vertex inside the normal
clearance class (CN = 22–39 µm, bounds inclusive). Sensitivity(q, f_s) = the share (%) of the bearings with a
fit that hit. The x of each point is the recording's measured clearance, not the nominal one: the mounted
clearance ``mounted_ric_um`` (basis ``mounted``) or the operating clearance ``operating_ric_um`` = mounted − ΔRIC
(basis ``operating``). Which clearances form fit (b) is decided on the nominal clearance axis of the cube.

:func:`analyse` returns one dataset holding everything (window statistics, fit coefficients, vertices, hits,
sensitivities, counts); :mod:`bearingrqa.sensitivity.tables` turns it into the Table 7.10 analogue.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import xarray as xr

from bearingrqa.rqa import QUANTIFIERS
from bearingrqa.sensitivity.fits import hit_mask, middle_slice, quadratic_fits, skip_reason
from bearingrqa.sensitivity.settings import BASES, SensitivitySettings, fit_names

#: Quantifiers of Table 7.10: all but RR, which the fixed-recurrence-rate threshold holds constant.
TABLE_QUANTIFIERS = tuple(q for q in QUANTIFIERS if q != "RR")


#: Clearance bases of the fits and the per-recording cube variable that gives each point's x (µm).
BASIS_VARIABLE = {"mounted": "mounted_ric_um", "operating": "operating_ric_um"}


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


def clearance_x_with_notes(cube: xr.Dataset) -> tuple[np.ndarray, list[str]]:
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
    return clearance_x_with_notes(cube)[0]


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
    x, notes = clearance_x_with_notes(cube)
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
