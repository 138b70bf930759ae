"""Per-recording steps that compose the library: windows + embedding (streamed), then RQA per window.

Model and experiment series go through the same functions (SPEC §6: one preprocessing path).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from bearingrqa.cube import RowWriter, iter_row_blocks
from bearingrqa.experiment.readers import recording_chunks
from bearingrqa.experiment.schema import CHUNK_ROWS, RecordingError
from bearingrqa.experiment.signal import Preprocessing
from bearingrqa.experiment.sources import Source
from bearingrqa.experiment.streaming import StreamConditioner, condition_windows
from bearingrqa.rqa import (
    OUTPUTS,
    EmbeddingResult,
    EmbeddingSettings,
    RQASettings,
    estimate_embedding,
    rqa_windows,
    settings_attrs,
)

QUANTIFIER_UNITS = {
    "RR": "1", "DET": "1", "L": "samples", "L_max": "samples", "ENTR": "1", "LAM": "1", "TT": "samples",
    "V_max": "samples", "T1": "samples", "T2": "samples", "RPDE": "1", "CLS": "1", "TRANS": "1",
    "epsilon": "1 (z-scored acceleration)",
}


WINDOW_ATTRS = {"units": "1", "long_name": "z-scored, low-passed ÿ"}
RQA_BLOCK_WINDOWS = 256  # windows read and processed at a time: 6 MB of samples


def prepare_windows(
    series: np.ndarray, fs_hz: float, settings: Preprocessing, embedding: EmbeddingSettings,
    estimate_max_samples: int, curves: bool = True,
) -> tuple[np.ndarray, EmbeddingResult]:
    """Condition a series held in memory, cut its windows and estimate (τ, m) from its first
    ``estimate_max_samples`` conditioned samples (the streamed chain of :func:`prepare_recording`); with
    ``curves=False`` a fixed embedding skips the MI and FNN curves."""
    cut, conditioner = condition_windows([series], fs_hz, settings, head_samples=estimate_max_samples)
    return cut, estimate_embedding(conditioner.head()[1], embedding, curves)


def prepare_recording(
    path: str | Path | Source, fs_hz: float, settings: Preprocessing, embedding: EmbeddingSettings,
    estimate_max_samples: int, out_path: str | Path, attrs: dict[str, Any], chunk_rows: int = CHUNK_ROWS,
    block_windows: int = RQA_BLOCK_WINDOWS,
) -> tuple[int, EmbeddingResult]:
    """Stream one recording (a CSV path, or a :class:`~bearingrqa.experiment.sources.Source` of any format) into
    its windows file: read ``acc_vertical`` chunk by chunk, resample,
    low-pass, cut, write each window as it completes, z-score them in place once μ and σ are known, and
    estimate (τ, m) from the first ``estimate_max_samples``. Memory does not grow with the recording: one
    chunk of rows, one window with its margins, ``block_windows`` windows while z-scoring.
    Returns (windows written, embedding)."""
    conditioner = StreamConditioner(fs_hz, settings, head_samples=estimate_max_samples)
    with RowWriter(out_path, "acc_vertical", ("window", "sample"), settings.window_samples,
                   WINDOW_ATTRS) as writer:
        for chunk in recording_chunks(path, ["acc_vertical"], chunk_rows):
            for segment in conditioner.feed(chunk.columns["acc_vertical"]):
                writer.append(segment.filtered)
        for segment in conditioner.finish():
            writer.append(segment.filtered)
        if writer.n_rows == 0:
            raise RecordingError(getattr(path, "path", path), f"{conditioner.n_samples} samples at "
                                 f"{settings.analysis_rate_hz:g} Hz: shorter than one window of "
                                 f"{settings.window_samples}", "acc_vertical")
        writer.transform(conditioner.normalise, block_windows)
        result = estimate_embedding(conditioner.head()[1], embedding)
        ds = windows_metadata(writer.n_rows, result, settings, attrs)
        writer.commit(ds)
    return writer.n_rows, result


def recording_head(path: str | Path | Source, fs_hz: float, settings: Preprocessing, n_samples: int,
                   chunk_rows: int = CHUNK_ROWS) -> tuple[np.ndarray, np.ndarray]:
    """The first ``n_samples`` of a recording at the analysis rate, (z-scored, z-scored and low-passed), with
    μ and σ of the whole recording: one streamed pass, the windows themselves are not kept."""
    conditioner = StreamConditioner(fs_hz, settings, head_samples=n_samples)
    for chunk in recording_chunks(path, ["acc_vertical"], chunk_rows):
        conditioner.feed(chunk.columns["acc_vertical"])
    conditioner.finish()
    return conditioner.head()


def windows_metadata(n_windows: int, result: EmbeddingResult, settings: Preprocessing,
                     attrs: dict[str, Any]) -> xr.Dataset:
    """Everything of a windows file but the windows: coordinates, the embedding found and the curves it
    came from, the preprocessing settings, and ``attrs`` (provenance; ``meta_*`` summary values)."""
    ds = xr.Dataset(
        {
            "mutual_information": (("lag",), result.mi_curve, {"units": "nat"}),
            "fnn_fraction": (("dimension",), result.fnn_curve,
                             {"units": "1", "comment": "NaN: not computed (above m with embedding.fnn_curve = to_m)"}),
        },
        coords={
            "window": np.arange(n_windows),
            "sample": np.arange(settings.window_samples),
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
    ds.attrs.update(attrs)
    return ds


def _quantifier_dataset(values: dict[str, np.ndarray], tau: int, m: int, settings: RQASettings) -> xr.Dataset:
    n = len(values[OUTPUTS[0]])
    ds = xr.Dataset(
        {name: (("window",), values[name], {"units": QUANTIFIER_UNITS[name]}) for name in OUTPUTS},
        coords={"window": np.arange(n)},
    )
    ds.attrs.update(settings_attrs(settings))
    ds.attrs.update({"tau": int(tau), "m": int(m)})
    return ds


def rqa_dataset(cut: np.ndarray, tau: int, m: int, settings: RQASettings, threads: int = 1) -> xr.Dataset:
    """RR, the 12 quantifiers and ε of every window as variables over ``window``."""
    return _quantifier_dataset(rqa_windows(cut, settings, tau, m, threads), tau, m, settings)


def rqa_windows_file(path: str | Path, settings: RQASettings, threads: int = 1,
                     block_windows: int = RQA_BLOCK_WINDOWS) -> tuple[xr.Dataset, dict[str, Any]]:
    """:func:`rqa_dataset` of a windows file, read ``block_windows`` at a time (memory independent of the
    recording's length), with the file's τ and m; also returns the windows file's attributes."""
    with xr.open_dataset(path, engine="netcdf4") as windows:
        attrs = dict(windows.attrs)
    tau, m = int(attrs["tau"]), int(attrs["m"])
    parts = [rqa_windows(block, settings, tau, m, threads)
             for block in iter_row_blocks(path, "acc_vertical", block_windows)]
    values = {name: np.concatenate([part[name] for part in parts]) for name in OUTPUTS}
    return _quantifier_dataset(values, tau, m, settings), attrs


def model_windows(
    simulation: xr.Dataset, settings: Preprocessing, embedding: EmbeddingSettings, estimate_max_samples: int
) -> xr.Dataset:
    """Windows (ric × window × sample) of a model sweep's vertical acceleration, through the experiment's
    preprocessing, with τ and m per clearance (``fixed`` mode: the study's τ = 5, m = 5)."""
    fs = float(simulation.attrs["sensor_rate_hz"])
    cuts, taus, ms, methods = [], [], [], []
    for ric in simulation["ric"].values:
        cut, result = prepare_windows(simulation["acc_vertical"].sel(ric=ric).values, fs, settings, embedding,
                                      estimate_max_samples, curves=False)  # the model windows keep no curves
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
