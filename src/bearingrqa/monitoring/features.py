"""Classical vibration indicators of windows (SPEC §14), beside the RQA quantifiers of the same windows.

Every indicator is computed per window, vectorised over a (n_windows, n_samples) array, and for two signals
cut at the same window positions of the analysis-rate series:

- ``raw``: the acceleration in m/s² after resampling, before the z-score and the low-pass (the streamed chain of
  :func:`bearingrqa.experiment.condition_windows` with both turned off);
- ``cond``: the conditioned windows the RQA analyses (z-scored over the recording, low-passed), in z-scored units.

The z-score takes the recording's amplitude out of the conditioned windows, and a fixed recurrence rate is
scale-free too, so neither the RQA nor the conditioned indicators can see the vibration's level; the raw RMS can.

Indicators (SPEC §14): RMS, peak, peak-to-peak, crest, kurtosis (Pearson, m4/m2²), skewness, shape and impulse
factors; spectral centroid and entropy of the Welch PSD; PSD energy within ± a relative half-width of the shaft
frequency and of FTF, BPFO, BPFI, BSF (Table 6.7 per Hz × the recording's speed) and their harmonics; the
amplitude of the Hilbert envelope spectrum of a band-passed signal at the same frequencies.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from bearingrqa.bearing import BearingGeometry, characteristic_frequencies

SIGNALS = {"raw": "raw acceleration (m/s², before the z-score)", "cond": "conditioned series (z-scored, low-passed)"}
TIME_INDICATORS = ("rms", "peak", "peak_to_peak", "crest", "kurtosis", "skewness", "shape_factor", "impulse_factor")
SPECTRAL_INDICATORS = ("spectral_centroid", "spectral_entropy")
LINE_KINDS = ("band", "envelope")  # PSD energy in a band / envelope-spectrum amplitude, at each frequency line
#: Units of each indicator of the raw signal; the conditioned one is in z-scored units ("1").
RAW_UNITS = {"rms": "m/s²", "peak": "m/s²", "peak_to_peak": "m/s²", "crest": "1", "kurtosis": "1", "skewness": "1",
             "shape_factor": "1", "impulse_factor": "1", "spectral_centroid": "Hz", "spectral_entropy": "1",
             "band": "(m/s²)²", "envelope": "m/s²"}
SCALE_FREE = {"crest", "kurtosis", "skewness", "shape_factor", "impulse_factor", "spectral_centroid",
              "spectral_entropy"}


@dataclass(frozen=True)
class IndicatorSettings:
    """How the indicators of one signal are computed.

    ``fs_hz``: sampling rate of the windows (Hz); ``welch_segment_samples``: Welch segment length (Hann window,
    50 % overlap); ``band_halfwidth``: relative half-width of each frequency band (0.05 = ± 5 %), widened to half a
    frequency bin where narrower; ``lines``: (name, Hz per Hz of shaft speed) of the frequency lines, ``harmonics``
    of each; ``envelope_band_hz``: (low, high) Hz of the Butterworth band-pass before the Hilbert envelope, of
    order ``envelope_filter_order``; ``envelope_padding``: zero-padding factor of the envelope FFT (a peak between
    bins loses ≤ 1 % with 4).
    """

    fs_hz: float
    lines: tuple[tuple[str, float], ...]
    envelope_band_hz: tuple[float, float]
    welch_segment_samples: int = 1500
    band_halfwidth: float = 0.05
    harmonics: tuple[int, ...] = (1, 2)
    envelope_filter_order: int = 4
    envelope_padding: int = 4

    def __post_init__(self) -> None:
        low, high = self.envelope_band_hz
        if not 0 < low < high < self.fs_hz / 2:
            raise ValueError(f"envelope band {low:g}–{high:g} Hz must lie within (0, {self.fs_hz / 2:g}) Hz, "
                             "below the Nyquist frequency of the analysis rate")
        if not 0 < self.band_halfwidth < 1:
            raise ValueError(f"band half-width {self.band_halfwidth} must lie in (0, 1)")

    @classmethod
    def from_config(cls, config: dict[str, Any], signal: str) -> IndicatorSettings:
        """From the ``monitoring``, ``bearing`` and ``experiment`` config sections; ``signal``: raw | cond."""
        mon = config["monitoring"]
        key = "envelope_band_raw_hz" if signal == "raw" else "envelope_band_conditioned_hz"
        try:
            return cls(
                fs_hz=float(config["experiment"]["analysis_rate_hz"]),
                lines=characteristic_lines(config["bearing"]),
                envelope_band_hz=(float(mon[key][0]), float(mon[key][1])),
                welch_segment_samples=int(mon["welch_segment_samples"]),
                band_halfwidth=float(mon["band_halfwidth"]),
                harmonics=tuple(int(h) for h in mon["harmonics"]),
                envelope_filter_order=int(mon["envelope_filter_order"]),
            )
        except ValueError as err:
            raise ValueError(f"config key 'monitoring.{key}' = {mon[key]}: {err}") from None

    def line_frequencies(self, speed_hz: float) -> dict[str, float]:
        """``{"BPFO_h2": Hz, ...}``: every line × harmonic at the shaft speed ``speed_hz`` (Hz)."""
        return {f"{name}_h{h}": per_hz * speed_hz * h for name, per_hz in self.lines for h in self.harmonics}


def characteristic_lines(bearing_cfg: dict[str, Any]) -> tuple[tuple[str, float], ...]:
    """(name, Hz per Hz of shaft speed) of the shaft and of FTF, BPFO, BPFI, BSF as in Table 6.7 (the catalogue
    ball diameter, from which the study computed it)."""
    per_hz = characteristic_frequencies(BearingGeometry.from_config(bearing_cfg, catalogue=True), 1.0).as_dict()
    return (("shaft", 1.0), *per_hz.items())


def time_indicators(x: np.ndarray, centre: bool = False) -> dict[str, np.ndarray]:
    """Time-domain indicators of each row of ``x`` (n_windows, n_samples), in the units of ``x``.

    RMS = √mean(x²), peak = max|x|, peak-to-peak, crest = peak/RMS, kurtosis = m4/m2² (Pearson: normal 3, sine
    1.5), skewness = m3/m2^1.5 (central moments), shape factor = RMS/mean|x|, impulse factor = peak/mean|x|.
    ``centre``: take each window's mean off first (for the conditioned series).
    """
    x = np.atleast_2d(np.asarray(x, dtype=float))
    if centre:
        x = x - x.mean(axis=-1, keepdims=True)
    dev = x - x.mean(axis=-1, keepdims=True)
    m2 = np.mean(dev**2, axis=-1)
    rms = np.sqrt(np.mean(x**2, axis=-1))
    peak = np.max(np.abs(x), axis=-1)
    mean_abs = np.mean(np.abs(x), axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return {
            "rms": rms,
            "peak": peak,
            "peak_to_peak": np.ptp(x, axis=-1),
            "crest": peak / rms,
            "kurtosis": np.mean(dev**4, axis=-1) / m2**2,
            "skewness": np.mean(dev**3, axis=-1) / m2**1.5,
            "shape_factor": rms / mean_abs,
            "impulse_factor": peak / mean_abs,
        }


def welch_psd(x: np.ndarray, fs_hz: float, segment_samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Welch PSD of each row (Hann, 50 % overlap, mean removed per segment): frequencies (Hz) and PSD
    (units²/Hz), shape (n_windows, n_bins)."""
    from scipy import signal as sps

    x = np.atleast_2d(np.asarray(x, dtype=float))
    return sps.welch(x, fs=fs_hz, nperseg=min(segment_samples, x.shape[-1]), axis=-1)


def spectral_shape(freq_hz: np.ndarray, psd: np.ndarray) -> dict[str, np.ndarray]:
    """Spectral centroid Σ f P / Σ P (Hz) and spectral entropy −Σ p ln p / ln(#bins), p = P / Σ P (1), per row."""
    total = psd.sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = psd / total[:, None]
        plogp = np.where(p > 0, p * np.log(np.where(p > 0, p, 1.0)), 0.0)
        return {"spectral_centroid": (psd * freq_hz).sum(axis=-1) / total,
                "spectral_entropy": -plogp.sum(axis=-1) / np.log(psd.shape[-1])}


def line_bins(freq_hz: np.ndarray, centres_hz: Iterable[float], halfwidth: float, nyquist_hz: float) -> np.ndarray:
    """Boolean mask (n_lines, n_bins) of the bins within ± ``halfwidth`` · f of each centre f, widened to ± half a
    bin (so a band always holds its nearest bin). A band that reaches beyond ``nyquist_hz`` gets no bins."""
    centres = np.asarray(list(centres_hz), dtype=float)[:, None]
    step = float(freq_hz[1] - freq_hz[0])
    half = np.maximum(halfwidth * centres, step / 2)
    mask = np.abs(freq_hz[None, :] - centres) <= half
    mask[(centres[:, 0] * (1 + halfwidth) > nyquist_hz) | (centres[:, 0] <= 0)] = False
    return mask


def band_energy(freq_hz: np.ndarray, psd: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Σ P Δf over the bins of each band (units²), shape (n_windows, n_lines); NaN for a band without bins."""
    energy = psd @ mask.T.astype(float) * float(freq_hz[1] - freq_hz[0])
    return np.where(mask.any(axis=1), energy, np.nan)


def envelope_spectrum(x: np.ndarray, settings: IndicatorSettings) -> tuple[np.ndarray, np.ndarray]:
    """Amplitude spectrum of the Hilbert envelope of each row, band-passed to ``settings.envelope_band_hz``
    (Butterworth, zero-phase): |hilbert| with its mean removed, Hann-windowed, FFT zero-padded
    ``envelope_padding`` times, amplitude-corrected (a sinusoidal modulation of amplitude a gives a)."""
    from scipy import signal as sps

    x = np.atleast_2d(np.asarray(x, dtype=float))
    sos = sps.butter(settings.envelope_filter_order, settings.envelope_band_hz, btype="bandpass",
                     fs=settings.fs_hz, output="sos")
    envelope = np.abs(sps.hilbert(sps.sosfiltfilt(sos, x, axis=-1), axis=-1))
    envelope -= envelope.mean(axis=-1, keepdims=True)
    window = np.hanning(x.shape[-1])
    n_fft = settings.envelope_padding * x.shape[-1]
    amplitude = 2.0 * np.abs(np.fft.rfft(envelope * window, n=n_fft, axis=-1)) / window.sum()
    return np.fft.rfftfreq(n_fft, 1.0 / settings.fs_hz), amplitude


def window_indicators(x: np.ndarray, speed_hz: float, settings: IndicatorSettings,
                      centre: bool = False) -> dict[str, np.ndarray]:
    """Every indicator of SPEC §14 for each row of ``x`` (n_windows, n_samples) at shaft speed ``speed_hz`` (Hz):
    ``{name: (n_windows,)}`` with names such as ``rms``, ``spectral_entropy``, ``band_BPFO_h1``,
    ``envelope_BSF_h2``."""
    x = np.atleast_2d(np.asarray(x, dtype=float))
    out = time_indicators(x, centre=centre)
    freq, psd = welch_psd(x, settings.fs_hz, settings.welch_segment_samples)
    out.update(spectral_shape(freq, psd))
    lines = settings.line_frequencies(speed_hz)
    nyquist = settings.fs_hz / 2
    energy = band_energy(freq, psd, line_bins(freq, lines.values(), settings.band_halfwidth, nyquist))
    env_freq, env_amp = envelope_spectrum(x, settings)
    env_mask = line_bins(env_freq, lines.values(), settings.band_halfwidth, nyquist)
    for k, name in enumerate(lines):
        out[f"band_{name}"] = energy[:, k]
        out[f"envelope_{name}"] = line_peak(env_amp, env_mask[k])
    return out


def line_peak(amplitude: np.ndarray, bins: np.ndarray) -> np.ndarray:
    """Largest amplitude of each row within the bins ``bins`` (boolean mask); NaN if there are none."""
    if not bins.any():
        return np.full(amplitude.shape[0], np.nan)
    return amplitude[:, bins].max(axis=-1)


def indicator_units(name: str) -> str:
    """Unit of a prefixed indicator: ``raw_rms`` → m/s², ``raw_band_FTF_h1`` → (m/s²)², ``cond_rms`` → 1 (z-scored
    units), ``*_kurtosis`` → 1."""
    signal, _, indicator = name.partition("_")
    unit = RAW_UNITS[indicator if indicator in RAW_UNITS else indicator.split("_")[0]]
    if signal == "raw" or "m/s²" not in unit:
        return unit
    return "1 (z-scored units)"


def raw_windows(path: str | Path, fs_hz: float, preprocessing, chunk_rows: int | None = None) -> np.ndarray:
    """The windows (n_windows, window_samples) of a recording's ``acc_vertical`` in m/s² (``path``: a CSV or a
    ``bearingrqa.experiment.Source`` of any format), at the analysis rate,
    at the positions of its conditioned windows: the streamed chain with z-score and low-pass off. Holds the
    windows in memory (8 bytes per analysis-rate sample)."""
    from bearingrqa.experiment import condition_windows, recording_chunks

    kwargs = {} if chunk_rows is None else {"chunk_rows": chunk_rows}
    blocks = (chunk.columns["acc_vertical"] for chunk in recording_chunks(path, ["acc_vertical"], **kwargs))
    cut, _ = condition_windows(blocks, fs_hz, replace(preprocessing, zscore=False, lowpass_hz=None))
    return cut


def recording_indicators(raw: np.ndarray, conditioned: np.ndarray, speed_hz: float, raw_settings: IndicatorSettings,
                         cond_settings: IndicatorSettings) -> dict[str, np.ndarray]:
    """``{raw_*, cond_*: (n_windows,)}``: the indicators of a recording's raw and conditioned windows, which must
    be the same windows (same count and length)."""
    if raw.shape != conditioned.shape:
        raise ValueError(f"raw windows {raw.shape} and conditioned windows {conditioned.shape} differ: not the same "
                         "window positions")
    out = {f"raw_{k}": v for k, v in window_indicators(raw, speed_hz, raw_settings).items()}
    cond = window_indicators(conditioned, speed_hz, cond_settings, centre=True)
    return out | {f"cond_{k}": v for k, v in cond.items()}


# -- recordings → per-window features → the per-recording table ----------------------------------------------------

RQA_FEATURES = ("DET", "L", "L_max", "ENTR", "LAM", "TT", "V_max", "T1", "T2", "RPDE", "CLS", "TRANS")  # RR is fixed
RQA_IN_SAMPLES = {"L", "L_max", "TT", "V_max", "T1", "T2"}  # lengths and times, in samples of the analysis rate
GROUPS = {"rqa": "RQA quantifiers of the conditioned windows", "raw": SIGNALS["raw"], "cond": SIGNALS["cond"]}
STATISTICS = ("mean", "std")  # over a recording's windows (std: ddof 0)
BLOCK_WINDOWS = 256


def recording_features(recording_path: str | Path, windows_path: str | Path, rqa_path: str | Path, fs_hz: float,
                       speed_hz: float, preprocessing, raw_settings: IndicatorSettings,
                       cond_settings: IndicatorSettings) -> dict[str, np.ndarray]:
    """Per-window features of one recording: ``rqa_*`` (the 12 quantifiers of its RQA file), ``raw_*`` (the
    indicators of its CSV's acceleration in m/s², streamed without z-score and low-pass) and ``cond_*`` (of its
    windows file), each (n_windows,). The three must hold the same windows: count and length are checked, and
    the windows file's window settings must be ``preprocessing``'s."""
    import netCDF4  # not xarray: opening 2 files per recording through xarray cost a third of the job

    from bearingrqa.cube import iter_row_blocks

    with netCDF4.Dataset(windows_path) as nc:
        attrs, n_cond = {k: nc.getncattr(k) for k in nc.ncattrs()}, len(nc.dimensions["window"])
    for key in ("analysis_rate_hz", "window_samples", "window_step_samples"):
        if float(attrs[key]) != float(getattr(preprocessing, key)):
            raise ValueError(f"{windows_path}: {key} = {attrs[key]} but the preprocessing says "
                             f"{getattr(preprocessing, key)}: the windows were cut with other settings")
    raw = raw_windows(recording_path, fs_hz, preprocessing)
    if raw.shape[0] != n_cond:
        raise ValueError(f"{recording_path}: {raw.shape[0]} raw windows but {n_cond} in {windows_path}")
    parts = []
    for start, block in _blocks(iter_row_blocks(windows_path, "acc_vertical", BLOCK_WINDOWS)):
        parts.append(recording_indicators(raw[start:start + len(block)], block, speed_hz, raw_settings,
                                          cond_settings))
    out = {name: np.concatenate([p[name] for p in parts]) for name in parts[0]}
    with netCDF4.Dataset(rqa_path) as rqa:
        rqa.set_auto_mask(False)
        if len(rqa.dimensions["window"]) != n_cond:
            raise ValueError(f"{rqa_path}: {len(rqa.dimensions['window'])} RQA windows but {n_cond} in {windows_path}")
        out.update({f"rqa_{q}": np.asarray(rqa[q][:], dtype=float) for q in RQA_FEATURES})
    return out


def _blocks(blocks: Iterable[np.ndarray]):
    start = 0
    for block in blocks:
        yield start, np.asarray(block, dtype=float)
        start += len(block)


def feature_units(name: str) -> str:
    """Unit of a per-window feature (``rqa_TT`` → samples, ``raw_rms`` → m/s²)."""
    if name.startswith("rqa_"):
        return "samples" if name[4:] in RQA_IN_SAMPLES else "1"
    return indicator_units(name)


def features_dataset(records: dict[str, tuple[dict[str, Any], dict[str, np.ndarray]]],
                     attrs: dict[str, Any] | None = None):
    """The per-window features of a batch of recordings, ``{recording id: (summary, features)}``, as one dataset
    (recording × window; NaN past a recording's last window) with the summary's scalar fields (manifest columns,
    thermal state) as variables over ``recording``."""
    import xarray as xr

    ids = list(records)
    n_win = max(len(next(iter(f.values()))) for _, f in records.values())
    names = list(next(iter(records.values()))[1])
    data = {name: np.full((len(ids), n_win), np.nan) for name in names}
    for i, (_, features) in enumerate(records.values()):
        for name in names:
            data[name][i, :len(features[name])] = features[name]
    variables = {name: (("recording", "window"), values, {"units": feature_units(name)})
                 for name, values in data.items()}
    fields = [k for k, v in next(iter(records.values()))[0].items() if isinstance(v, (str, int, float, bool))]
    for field in fields:
        if field in ("id", "path", "n_windows"):  # the index; not carried; counted below
            continue
        values = [records[r][0].get(field) for r in ids]
        if all(isinstance(v, bool) for v in values):
            values = [int(v) for v in values]
        elif not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            values = [str(v) for v in values]
        variables[f"meta_{field}"] = (("recording",), np.asarray(values))
    variables["n_windows"] = (("recording",), np.array([len(next(iter(f.values()))) for _, f in records.values()]))
    ds = xr.Dataset(variables, coords={"recording": ids, "window": np.arange(n_win)})
    ds.attrs.update(attrs or {})
    return ds


def feature_table(datasets: Iterable):
    """One row per recording: the summary's fields (manifest columns, thermal state), ``n_windows`` and, for
    every per-window feature, its mean and std over the recording's windows (``raw_rms_mean`` …)."""
    import pandas as pd

    rows = []
    for ds in datasets:
        meta = [v for v in ds.data_vars if v.startswith("meta_")]
        features = [v for v in ds.data_vars if ds[v].dims == ("recording", "window")]
        frame = pd.DataFrame({m[len("meta_"):]: ds[m].values for m in meta}, index=ds["recording"].values)
        frame["n_windows"] = ds["n_windows"].values
        with np.errstate(invalid="ignore"):
            stats = {f"{f}_{s}": getattr(np, f"nan{s}")(ds[f].values, axis=1) for f in features for s in STATISTICS}
        rows.append(pd.concat([frame, pd.DataFrame(stats, index=frame.index)], axis=1))
    table = pd.concat(rows)
    table.index.name = "id"
    return table


def table_dataset(table, attrs: dict[str, Any] | None = None):
    """The feature table as a NetCDF-ready dataset over ``recording``, with units and long names."""
    import xarray as xr

    ds = xr.Dataset.from_dataframe(table.rename_axis("recording"))
    for name in ds.data_vars:
        base, _, stat = str(name).rpartition("_")
        if stat in STATISTICS and base.split("_")[0] in GROUPS:
            ds[name].attrs.update({"units": feature_units(base),
                                   "long_name": f"{stat} over the recording's windows of {base} "
                                                f"({GROUPS[base.split('_')[0]]})"})
    ds.attrs.update(attrs or {})
    return ds
