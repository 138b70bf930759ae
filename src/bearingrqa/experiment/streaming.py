"""Streamed preprocessing [SPEC §6]: the chain of :func:`bearingrqa.experiment.signal.condition` (resample → z-score →
zero-phase low-pass → windows) over a recording fed in blocks, with memory bounded by the block and the
window, whatever the recording's length.

Equal to the whole-series chain to rounding (tests compare the two):

- resampling: scipy's ``resample_poly`` filter applied by ``upfirdn`` to overlapping blocks, with the same
  zero padding at both ends of the recording, relative to the first sample's value (``hold_level``: a DC
  offset leaves no edge transient, :func:`bearingrqa.experiment.resampling.resample`);
- low-pass: ``sosfiltfilt`` of each window on its own segment, extended by ``settle`` samples of the series
  on both sides (clipped at the recording's ends, where ``sosfiltfilt`` pads as it does for the whole
  series); ``settle`` is the number of samples in which the filter's slowest pole decays below 1e-18, so
  the segment's edge transients do not reach the window;
- z-score: μ and σ of the whole resampled series are only known at the end, so windows are filtered
  first and normalised afterwards (``normalise``). The order does not matter: a Butterworth low-pass has
  unit gain at DC and ``sosfiltfilt`` (odd padding, steady-state initial conditions) is linear, so
  lowpass((s − μ)/σ) = (lowpass(s) − μ)/σ.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from bearingrqa.experiment.resampling import AnyRatioResampler, PolyphaseResampler, make_resampler
from bearingrqa.experiment.signal import Preprocessing, lowpass_sos

SETTLE_TOLERANCE = 1e-18  # decay of the filter's slowest pole over the segment margin


def settle_samples(sos: np.ndarray, tolerance: float = SETTLE_TOLERANCE) -> int:
    """Samples after which the slowest pole of a stable SOS filter has decayed by ``tolerance``, plus
    ``sosfiltfilt``'s own padding length: the margin that makes a segment's filtering equal the series'."""
    from scipy import signal as sps

    _, poles, _ = sps.sos2zpk(sos)
    radius = float(np.max(np.abs(poles))) if len(poles) else 0.0
    if not radius < 1:
        raise ValueError("the low-pass filter is not stable")
    padlen = 3 * (2 * len(sos) + 1 - min((sos[:, 2] == 0).sum(), (sos[:, 5] == 0).sum()))
    decay = 0 if radius == 0 else math.ceil(math.log(tolerance) / math.log(radius))
    return decay + padlen


@dataclass
class _Moments:
    """Running count, mean and sum of squared deviations (Chan et al.'s pairwise update)."""

    count: int = 0
    mean: float = 0.0
    m2: float = 0.0

    def add(self, x: np.ndarray) -> None:
        if not len(x):
            return
        n_b, mean_b = len(x), float(np.mean(x))
        m2_b = float(np.sum((x - mean_b) ** 2))
        n = self.count + n_b
        delta = mean_b - self.mean
        self.mean += delta * n_b / n
        self.m2 += m2_b + delta * delta * self.count * n_b / n
        self.count = n

    @property
    def std(self) -> float:
        return math.sqrt(self.m2 / self.count) if self.count else float("nan")


@dataclass
class Segment:
    """A low-passed stretch [start, stop) of the analysis-rate series, not yet normalised."""

    start: int
    stop: int
    filtered: np.ndarray


@dataclass
class StreamConditioner:
    """Resample, low-pass and cut windows from blocks of a recording at ``fs_hz``.

    ``feed``/``finish`` return the windows now complete, in order, as :class:`Segment` s of filtered,
    not yet normalised samples; pass them through :meth:`normalise` once ``finish`` has run. The first
    ``head_samples`` of the series (filtered and unfiltered) are kept for the embedding estimate and the
    figures (:meth:`head`).
    """

    fs_hz: float
    settings: Preprocessing
    head_samples: int = 0
    _resampler: PolyphaseResampler | AnyRatioResampler = field(init=False)
    _sos: np.ndarray | None = field(init=False)
    _settle: int = field(init=False)
    _buffer: np.ndarray = field(init=False)
    _buffer_start: int = field(init=False, default=0)
    _available: int = field(init=False, default=0)
    _offset: float | None = field(init=False, default=None)
    _moments: _Moments = field(init=False, default_factory=_Moments)
    _next_window: int = field(init=False, default=0)
    _head: Segment | None = field(init=False, default=None)
    _head_raw: np.ndarray | None = field(init=False, default=None)
    _finished: bool = field(init=False, default=False)

    def __post_init__(self) -> None:
        s = self.settings
        self._resampler = make_resampler(self.fs_hz, s.analysis_rate_hz)
        if s.lowpass_hz:
            self._sos = lowpass_sos(s.analysis_rate_hz, s.lowpass_hz, s.filter_order)
            self._settle = settle_samples(self._sos)
        else:
            self._sos, self._settle = None, 0
        self._buffer = np.empty(0)

    # -- input -----------------------------------------------------------------------------------------
    def feed(self, block: np.ndarray) -> list[Segment]:
        """Take the next raw samples; return the windows now complete."""
        if self._finished:
            raise RuntimeError("feed after finish")
        return self._take(self._resampler.feed(block), final=False)

    def finish(self) -> list[Segment]:
        """End of the recording: return the remaining complete windows (the incomplete tail is dropped)."""
        segments = self._take(self._resampler.finish(), final=True)
        self._finished = True
        if self._available == 0:
            raise ValueError("empty series")
        return segments

    def _take(self, resampled: np.ndarray, final: bool) -> list[Segment]:
        if len(resampled):
            if self._offset is None:  # centre before filtering: keeps the filter's rounding at signal scale
                self._offset = float(np.mean(resampled))
            self._moments.add(resampled)
            self._buffer = np.concatenate((self._buffer, resampled))
            self._available += len(resampled)
        out = []
        if self.head_samples and self._head is None:
            stop = min(self.head_samples, self._available)
            if final or self.head_samples + self._settle <= self._available:
                self._head_raw = self._buffer[:stop - self._buffer_start].copy()
                self._head = self._filtered(0, stop, final)
        s = self.settings
        while True:
            start = self._next_window * s.window_step_samples
            stop = start + s.window_samples
            if stop > self._available or not (final or stop + self._settle <= self._available):
                break
            out.append(self._filtered(start, stop, final))
            self._next_window += 1
        keep_from = self._next_window * s.window_step_samples - self._settle
        if self.head_samples and self._head is None:
            keep_from = 0
        keep_from = min(max(keep_from, self._buffer_start), self._available)  # contiguous, even across gaps
        self._buffer = self._buffer[keep_from - self._buffer_start:]
        self._buffer_start = keep_from
        return out

    def _filtered(self, start: int, stop: int, final: bool) -> Segment:
        """sosfiltfilt of [start − settle, stop + settle] ∩ the series, cropped to [start, stop)."""
        from scipy import signal as sps

        lo = max(0, start - self._settle)
        hi = min(self._available, stop + self._settle)
        assert lo >= self._buffer_start and (final or hi == stop + self._settle)
        segment = self._buffer[lo - self._buffer_start: hi - self._buffer_start] - self._offset
        if self._sos is not None:
            segment = sps.sosfiltfilt(self._sos, segment)
        return Segment(start, stop, segment[start - lo: stop - lo].copy())

    # -- output ----------------------------------------------------------------------------------------
    @property
    def n_samples(self) -> int:
        """Samples of the analysis-rate series so far."""
        return self._available

    @property
    def mean(self) -> float:
        """Mean of the resampled series (after ``finish``)."""
        return self._moments.mean

    @property
    def std(self) -> float:
        """Standard deviation (ddof 0) of the resampled series (after ``finish``)."""
        return self._moments.std

    def normalise(self, filtered: np.ndarray) -> np.ndarray:
        """Filtered samples → the conditioned series: z-scored with the whole series' μ and σ (if set)."""
        if not self._finished:
            raise RuntimeError("normalise needs the whole series: call finish first")
        if not self.settings.zscore:
            return filtered + self._offset
        if not self.std > 0:
            raise ValueError("cannot normalise a constant series (standard deviation 0)")
        return (filtered - (self.mean - self._offset)) / self.std

    def head(self) -> tuple[np.ndarray, np.ndarray]:
        """(normalised, conditioned) first ``head_samples``: z-scored only, and z-scored + low-passed."""
        if self._head is None or self._head_raw is None:
            raise RuntimeError("no head kept: set head_samples and call finish first")
        raw = self._head_raw
        normalised = (raw - self.mean) / self.std if self.settings.zscore else raw.copy()
        return normalised, self.normalise(self._head.filtered)


def condition_windows(blocks: Iterable[np.ndarray], fs_hz: float, settings: Preprocessing,
                      head_samples: int = 0) -> tuple[np.ndarray, StreamConditioner]:
    """All windows (n_windows, window_samples) of a series given as blocks, in memory; and the conditioner
    (for its head and statistics). For series that fit in memory (model runs, tests)."""
    conditioner = StreamConditioner(fs_hz, settings, head_samples)
    segments = [seg for block in blocks for seg in conditioner.feed(block)]
    segments += conditioner.finish()
    if not segments:
        raise ValueError(f"series of {conditioner.n_samples} samples is shorter than one window of "
                         f"{settings.window_samples} samples")
    return np.stack([conditioner.normalise(s.filtered) for s in segments]), conditioner
