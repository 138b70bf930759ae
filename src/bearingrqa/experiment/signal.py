"""Preprocessing of acceleration series [SPEC §6, thesis §7.3.1 Fig 7.15]: the settings and the whole-series
chain, resampling (:mod:`bearingrqa.experiment.resampling`), z-score, low-pass, windows. Model and experiment
series take the same path."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from bearingrqa.experiment.resampling import resample

# scipy.signal is imported inside the functions that filter: it costs ~0.5 s, and the many small
# validation jobs only need n_windows.


@dataclass(frozen=True)
class Preprocessing:
    """Settings of the preprocessing chain (Hz, samples)."""

    analysis_rate_hz: float = 1562.5
    zscore: bool = True
    lowpass_hz: float | None = 100.0
    filter_order: int = 4
    window_samples: int = 3000
    window_step_samples: int = 3000

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> Preprocessing:
        pre = config["preprocessing"]
        return cls(
            analysis_rate_hz=float(config["experiment"]["analysis_rate_hz"]),
            zscore=bool(pre["zscore"]),
            lowpass_hz=pre["lowpass_hz"],
            filter_order=int(pre["filter_order"]),
            window_samples=int(pre["window_samples"]),
            window_step_samples=int(pre["window_step_samples"]),
        )


def zscore(series: np.ndarray) -> np.ndarray:
    """(s − mean) / std; a constant series raises, since it carries no vibration."""
    s = np.asarray(series, dtype=float)
    sd = s.std()
    if not sd > 0:
        raise ValueError("cannot normalise a constant series (standard deviation 0)")
    return (s - s.mean()) / sd


def lowpass_sos(fs_hz: float, cutoff_hz: float, order: int = 4) -> np.ndarray:
    """Butterworth low-pass as second-order sections; the cut-off must lie in (0, fs/2) Hz."""
    from scipy import signal as sps

    if not 0 < cutoff_hz < fs_hz / 2:
        raise ValueError(f"low-pass cut-off {cutoff_hz} Hz must lie in (0, {fs_hz / 2}) Hz")
    return sps.butter(order, cutoff_hz, btype="lowpass", fs=fs_hz, output="sos")


def lowpass(series: np.ndarray, fs_hz: float, cutoff_hz: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass (second-order sections, ``sosfiltfilt``)."""
    from scipy import signal as sps

    return sps.sosfiltfilt(lowpass_sos(fs_hz, cutoff_hz, order), np.asarray(series, dtype=float))


def n_windows(n_samples: int, window: int, step: int) -> int:
    """Number of complete windows of ``window`` samples every ``step`` samples."""
    return 0 if n_samples < window else 1 + (n_samples - window) // step


def windows(series: np.ndarray, window: int, step: int) -> np.ndarray:
    """Complete windows as a (n_windows, window) array (a copy); the incomplete tail is dropped."""
    s = np.asarray(series, dtype=float)
    count = n_windows(len(s), window, step)
    if count == 0:
        raise ValueError(f"series of {len(s)} samples is shorter than one window of {window} samples")
    view = np.lib.stride_tricks.sliding_window_view(s, window)[::step]
    return np.ascontiguousarray(view[:count])


def condition(series: np.ndarray, fs_hz: float, settings: Preprocessing) -> np.ndarray:
    """Resample to the analysis rate, z-score and low-pass: the continuous series the windows are cut from."""
    s = resample(series, fs_hz, settings.analysis_rate_hz)
    if settings.zscore:
        s = zscore(s)
    if settings.lowpass_hz:
        s = lowpass(s, settings.analysis_rate_hz, settings.lowpass_hz, settings.filter_order)
    return s


def preprocess(series: np.ndarray, fs_hz: float, settings: Preprocessing) -> np.ndarray:
    """:func:`condition`, then cut into windows: (n_windows, window_samples)."""
    return windows(condition(series, fs_hz, settings), settings.window_samples, settings.window_step_samples)
