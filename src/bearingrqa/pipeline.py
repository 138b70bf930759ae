"""Per-recording steps that compose the library: windows + embedding, then RQA per window.

Model and experiment series go through the same functions (SPEC §6: one preprocessing path).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from bearingrqa.embedding import EmbeddingResult, EmbeddingSettings, estimate_embedding
from bearingrqa.rqa import OUTPUTS, RQASettings, rqa_windows, settings_attrs
from bearingrqa.signal import Preprocessing, condition, windows

QUANTIFIER_UNITS = {
    "RR": "1", "DET": "1", "L": "samples", "L_max": "samples", "ENTR": "1", "LAM": "1", "TT": "samples",
    "V_max": "samples", "T1": "samples", "T2": "samples", "RPDE": "1", "CLS": "1", "TRANS": "1",
    "epsilon": "1 (z-scored acceleration)",
}


def prepare_windows(
    series: np.ndarray, fs_hz: float, settings: Preprocessing, embedding: EmbeddingSettings,
    estimate_max_samples: int,
) -> tuple[np.ndarray, EmbeddingResult]:
    """Condition one series, cut its windows and estimate (τ, m) from its first ``estimate_max_samples``."""
    conditioned = condition(series, fs_hz, settings)
    cut = windows(conditioned, settings.window_samples, settings.window_step_samples)
    result = estimate_embedding(conditioned[:estimate_max_samples], embedding)
    return cut, result


def windows_dataset(
    cut: np.ndarray, result: EmbeddingResult, settings: Preprocessing, meta: dict[str, Any]
) -> xr.Dataset:
    """Windows (window × sample) with the embedding found and the curves it came from."""
    ds = xr.Dataset(
        {
            "acc_vertical": (("window", "sample"), cut, {"units": "1", "long_name": "z-scored, low-passed ÿ"}),
            "mutual_information": (("lag",), result.mi_curve, {"units": "nat"}),
            "fnn_fraction": (("dimension",), result.fnn_curve, {"units": "1"}),
        },
        coords={
            "window": np.arange(cut.shape[0]),
            "sample": np.arange(cut.shape[1]),
            "lag": np.arange(len(result.mi_curve)),
            "dimension": np.arange(1, len(result.fnn_curve) + 1),
        },
    )
    ds.attrs.update({
        "tau": result.tau, "m": result.m, "embedding_method": result.method,
        "analysis_rate_hz": settings.analysis_rate_hz, "window_samples": settings.window_samples,
        "window_step_samples": settings.window_step_samples, "lowpass_hz": settings.lowpass_hz or 0.0,
        "filter_order": settings.filter_order, "zscore": int(settings.zscore),
    })
    ds.attrs.update({f"meta_{k}": v for k, v in meta.items() if isinstance(v, (int, float, str))})
    return ds


def rqa_dataset(cut: np.ndarray, tau: int, m: int, settings: RQASettings, threads: int = 1) -> xr.Dataset:
    """RR, the 12 quantifiers and ε of every window as variables over ``window``."""
    values = rqa_windows(cut, settings, tau, m, threads)
    ds = xr.Dataset(
        {name: (("window",), values[name], {"units": QUANTIFIER_UNITS[name]}) for name in OUTPUTS},
        coords={"window": np.arange(cut.shape[0])},
    )
    ds.attrs.update(settings_attrs(settings))
    ds.attrs.update({"tau": int(tau), "m": int(m)})
    return ds


def model_windows(
    simulation: xr.Dataset, settings: Preprocessing, embedding: EmbeddingSettings, estimate_max_samples: int
) -> xr.Dataset:
    """Windows (ric × window × sample) of a model sweep's vertical acceleration, through the experiment's
    preprocessing, with τ and m per clearance (``fixed`` mode: the study's τ = 5, m = 5)."""
    fs = float(simulation.attrs["sensor_rate_hz"])
    cuts, taus, ms, methods = [], [], [], []
    for ric in simulation["ric"].values:
        cut, result = prepare_windows(simulation["acc_vertical"].sel(ric=ric).values, fs, settings, embedding,
                                      estimate_max_samples)
        cuts.append(cut)
        taus.append(result.tau)
        ms.append(result.m)
        methods.append(result.method)
    ds = xr.Dataset(
        {
            "acc_vertical": (("ric", "window", "sample"), np.stack(cuts),
                             {"units": "1", "long_name": "z-scored, low-passed model ÿ"}),
            "tau": (("ric",), np.array(taus), {"units": "samples"}),
            "m": (("ric",), np.array(ms), {"units": "1"}),
        },
        coords={"ric": simulation["ric"], "window": np.arange(cuts[0].shape[0]),
                "sample": np.arange(cuts[0].shape[1])},
    )
    ds.attrs.update({"speed_hz": float(simulation.attrs["speed_hz"]), "analysis_rate_hz": fs,
                     "embedding_method": ",".join(sorted(set(methods)))})
    return ds


def model_rqa(windows_ds: xr.Dataset, settings: RQASettings, threads: int = 1) -> xr.Dataset:
    """RQA (ric × window) of :func:`model_windows`, each clearance with its own τ and m."""
    per_ric = [
        rqa_dataset(windows_ds["acc_vertical"].sel(ric=ric).values, int(windows_ds["tau"].sel(ric=ric)),
                    int(windows_ds["m"].sel(ric=ric)), settings, threads)
        for ric in windows_ds["ric"].values
    ]
    ds = xr.concat(per_ric, dim=xr.DataArray(windows_ds["ric"].values, dims="ric", name="ric"),
                   combine_attrs="override")
    ds = ds.assign(tau=windows_ds["tau"], m=windows_ds["m"])
    ds.attrs.pop("tau", None)
    ds.attrs.pop("m", None)
    ds["ric"].attrs.update({"units": "µm", "long_name": "radial internal clearance"})
    return ds.expand_dims(speed=[windows_ds.attrs["speed_hz"]])
