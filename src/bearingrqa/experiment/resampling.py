"""Resampling to the analysis rate [SPEC §6]: the checks of a pair of rates, the plan of the resamplers, the
block-wise resamplers (exact polyphase, and any-ratio for rates without a small exact ratio) and the
whole-series :func:`resample`; the whole-series and the streamed chains (:mod:`bearingrqa.experiment.signal`,
:mod:`bearingrqa.experiment.streaming`) both resample here."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

# scipy is imported inside the functions that filter: it costs ~0.5 s, and the many small validation jobs only
# need the rate checks and resampled_length.

MAX_RATIO_DENOMINATOR = 10_000  # an "exact polyphase ratio": up/down with down ≤ this
ANY_RATIO_OVERSAMPLING = 4  # any-ratio resampling: intermediate rate ≥ 4 × the output rate
MAX_RATE_RATIO = 10_000.0  # rates more than this apart (either way) are refused


def rational_ratio(fs_in_hz: float, fs_out_hz: float, max_denominator: int = MAX_RATIO_DENOMINATOR
                   ) -> tuple[int, int] | None:
    """(up, down) integers with fs_out/fs_in = up/down (to 1e-9), down ≤ ``max_denominator``, e.g.
    1562.5/20000 = 5/64; None where no such small ratio exists (48 828 Hz → 1562.5 Hz is 3125/97656)."""
    if not (math.isfinite(fs_in_hz) and math.isfinite(fs_out_hz) and fs_in_hz > 0 and fs_out_hz > 0):
        raise ValueError(f"sampling rates must be positive and finite, got {fs_in_hz} Hz -> {fs_out_hz} Hz")
    ratio = Fraction(fs_out_hz / fs_in_hz).limit_denominator(max_denominator)
    if abs(float(ratio) * fs_in_hz - fs_out_hz) > 1e-9 * fs_out_hz:
        return None
    return ratio.numerator, ratio.denominator


def resample_ratio(fs_in_hz: float, fs_out_hz: float, max_denominator: int = MAX_RATIO_DENOMINATOR) -> tuple[int, int]:
    """(up, down) of :func:`rational_ratio`; raises where the rates have no small exact ratio."""
    ratio = rational_ratio(fs_in_hz, fs_out_hz, max_denominator)
    if ratio is None:
        raise ValueError(f"cannot resample {fs_in_hz} Hz to {fs_out_hz} Hz by a small rational factor "
                         f"(denominator ≤ {max_denominator}); use the any-ratio resampler")
    return ratio


def check_rate(fs_in_hz: float, fs_out_hz: float) -> None:
    """Refuse a rate the resamplers cannot take: not positive and finite, or more than MAX_RATE_RATIO away."""
    rational_ratio(fs_in_hz, fs_out_hz)  # positive and finite
    if not 1.0 / MAX_RATE_RATIO <= fs_in_hz / fs_out_hz <= MAX_RATE_RATIO:
        raise ValueError(f"sampling rate {fs_in_hz:g} Hz is more than {MAX_RATE_RATIO:g} times away from the "
                         f"analysis rate {fs_out_hz:g} Hz")


def any_ratio_plan(fs_in_hz: float, fs_out_hz: float) -> tuple[int, int, float]:
    """Stage 1 of the any-ratio resampler: (up, down, cutoff). One of up, down is 1 and the other ≥ 2, so the
    intermediate rate fs_in·up/down lies at or above ANY_RATIO_OVERSAMPLING × fs_out; ``cutoff`` puts the
    anti-aliasing FIR at min(fs_in, fs_out)/2 (as a fraction of the upsampled Nyquist rate fs_in·up/2)."""
    check_rate(fs_in_hz, fs_out_hz)
    factor = fs_in_hz / (ANY_RATIO_OVERSAMPLING * fs_out_hz)
    if factor >= 2:
        up, down = 1, math.floor(factor)
    else:
        up, down = max(2, math.ceil(1.0 / factor)), 1
    return up, down, min(fs_in_hz, fs_out_hz) / (fs_in_hz * up)


def resampled_length(n_samples: int, fs_in_hz: float, fs_out_hz: float) -> int:
    """Samples after resampling ``n_samples``: ``ceil(n·fs_out/fs_in)`` (``resample_poly``'s ceil(n·up/down)
    for an exact ratio; the rates' exact binary fractions otherwise)."""
    ratio = rational_ratio(fs_in_hz, fs_out_hz)
    if ratio is None:
        return math.ceil(n_samples * Fraction(fs_out_hz) / Fraction(fs_in_hz))
    up, down = ratio
    return -((-n_samples * up) // down)


def _ceil_div(a: int, b: int) -> int:
    return -((-a) // b)


class PolyphaseResampler:
    """Block-wise ``scipy.signal.resample_poly`` (Kaiser β = 5 FIR, zero padding at the recording's ends).

    ``feed`` returns the output samples that the inputs so far determine; ``finish`` the rest. Their
    concatenation equals ``resample_poly`` of the whole series (``ceil(n_in·up/down)`` samples); with
    ``hold_level`` (default) ``resample_poly(x − x₀) + x₀``, x₀ the first sample, so a DC offset leaves no
    step at the ends (:func:`resample`). ``ratio`` (up, down) and ``cutoff`` (of
    the FIR, as a fraction of the upsampled Nyquist rate) replace the exact ratio of the two rates and
    ``resample_poly``'s cut-off 1/max(up, down): the first stage of :class:`AnyRatioResampler`.
    """

    def __init__(self, fs_in_hz: float, fs_out_hz: float, hold_level: bool = True,
                 ratio: tuple[int, int] | None = None, cutoff: float | None = None):
        from scipy import signal as sps

        self.fs_in_hz, self.fs_out_hz = float(fs_in_hz), float(fs_out_hz)
        self.up, self.down = ratio or resample_ratio(fs_in_hz, fs_out_hz)
        self.identity = self.up == self.down and cutoff is None
        self.hold_level = hold_level
        self.level: float | None = None if hold_level else 0.0  # x₀, subtracted before the FIR, added after
        self.n_in = 0  # inputs fed so far
        self.n_next = 0  # next output index
        if self.identity:
            return
        max_rate = max(self.up, self.down) if cutoff is None else math.ceil(1.0 / cutoff)
        half_len = 10 * max_rate  # scipy's choice in resample_poly
        h = sps.firwin(2 * half_len + 1, cutoff or 1.0 / max_rate, window=("kaiser", 5.0)) * self.up
        pre_pad = self.down - half_len % self.down
        self.h = np.concatenate((np.zeros(pre_pad), h))
        self.delay = (half_len + pre_pad) // self.down  # output samples upfirdn runs ahead
        self.buffer = np.empty(0)
        self.start = 0  # input index of buffer[0], a multiple of ``down``

    @property
    def n_out(self) -> int:
        """Output samples of the inputs fed so far, once finished: ``ceil(n_in·up/down)``."""
        return -((-self.n_in * self.up) // self.down)

    def _first_input(self, n: int) -> int:
        """Lowest input index that output ``n`` depends on."""
        return _ceil_div((n + self.delay) * self.down - (len(self.h) - 1), self.up)

    def _emit(self, stop: int) -> np.ndarray:
        from scipy import signal as sps

        if stop <= self.n_next:
            return np.empty(0)
        z = sps.upfirdn(self.h, self.buffer, self.up, self.down)
        shift = self.delay - self.start * self.up // self.down
        out = z[self.n_next + shift: stop + shift] + self.level
        assert len(out) == stop - self.n_next, "resampler buffer too short"
        self.n_next = stop
        keep_from = max(0, self._first_input(self.n_next)) // self.down * self.down
        self.buffer = self.buffer[keep_from - self.start:]
        self.start = keep_from
        return out

    def feed(self, block: np.ndarray) -> np.ndarray:
        """Take the next input samples; return the output samples now complete."""
        block = np.asarray(block, dtype=float)
        self.n_in += len(block)
        if self.identity:
            self.n_next = self.n_in
            return block.copy()
        if self.level is None and len(block):
            self.level = float(block[0])
        self.buffer = np.concatenate((self.buffer, block - (self.level or 0.0)))
        complete = (self.n_in * self.up - 1) // self.down - self.delay + 1  # outputs whose inputs all arrived
        return self._emit(max(complete, self.n_next))

    def finish(self) -> np.ndarray:
        """The remaining output samples (the recording's end padded with zeros, as resample_poly does)."""
        n_out = self.n_out
        if self.identity:
            return np.empty(0)
        last_input = ((n_out - 1 + self.delay) * self.down) // self.up
        zeros = max(0, last_input + 1 - (self.start + len(self.buffer)))
        self.buffer = np.concatenate((self.buffer, np.zeros(zeros)))
        return self._emit(n_out)


class AnyRatioResampler:
    """Resampling by any ratio, block-wise, for rates without a small exact ratio (e.g. 48 828 Hz → 1562.5 Hz).

    Two stages (:func:`any_ratio_plan`):

    1. polyphase by a small integer factor (up U or down D) to an intermediate rate f_mid ≥ 4·f_out, with
       ``resample_poly``'s Kaiser β = 5 anti-aliasing FIR placed at the *output* Nyquist rate
       min(f_in, f_out)/2 (the exact path's filter for the same pair of rates);
    2. band-limited interpolation at the output instants t_k = k/f_out: a Kaiser-windowed sinc (β = 14,
       2·10 taps at f_mid). The signal now fills at most 1/8 of the f_mid band, where the interpolation of a
       sine is off by less than 10⁻⁶ of its amplitude; the accuracy of the whole is that of the stage-1 filter,
       as for an exact ratio (``tests/test_resample.py`` measures both on sines).

    Zero padding relative to the first sample at both ends (``hold_level``), ``ceil(n_in·f_out/f_in)``
    outputs, and the same outputs whatever the block sizes (each output is a fixed dot product of 20 samples).
    """

    def __init__(self, fs_in_hz: float, fs_out_hz: float, hold_level: bool = True):
        self.fs_in_hz, self.fs_out_hz = float(fs_in_hz), float(fs_out_hz)
        up, down, cutoff = any_ratio_plan(fs_in_hz, fs_out_hz)
        self.stage1 = PolyphaseResampler(fs_in_hz, fs_in_hz * up / down, hold_level=False, ratio=(up, down),
                                         cutoff=cutoff)
        self.step = fs_in_hz * up / down / fs_out_hz  # intermediate samples per output sample
        self.hold_level = hold_level
        self.level: float | None = None if hold_level else 0.0
        self.n_in = 0
        self.n_next = 0  # next output index
        self.buffer = np.empty(0)  # intermediate samples from index ``start``
        self.start = 0

    def _emit(self, stop: int, n_mid: int) -> np.ndarray:
        """Outputs [n_next, stop) from the intermediate samples buffered (zero beyond ``n_mid``)."""
        if stop <= self.n_next:
            return np.empty(0)
        k = np.arange(self.n_next, stop)
        u = k * self.step  # output instants in intermediate samples
        base = np.floor(u).astype(np.int64)
        taps = base[:, None] + np.arange(1 - INTERP_HALF_TAPS, INTERP_HALF_TAPS + 1)
        weights = interpolation_kernel(u[:, None] - taps)
        inside = (taps >= 0) & (taps < n_mid)
        assert (taps[inside] >= self.start).all(), "interpolation buffer trimmed too early"
        samples = np.zeros(taps.shape)
        samples[inside] = self.buffer[taps[inside] - self.start]
        out = np.einsum("ij,ij->i", weights, samples) + self.level
        self.n_next = stop
        keep_from = max(self.start, math.floor(stop * self.step) + 1 - INTERP_HALF_TAPS)
        keep_from = min(keep_from, self.start + len(self.buffer))
        self.buffer = self.buffer[keep_from - self.start:]
        self.start = keep_from
        return out

    def _take(self, mid: np.ndarray) -> None:
        self.buffer = np.concatenate((self.buffer, mid))

    def feed(self, block: np.ndarray) -> np.ndarray:
        """Take the next input samples; return the output samples now complete."""
        block = np.asarray(block, dtype=float)
        if self.level is None and len(block):
            self.level = float(block[0])
        self.n_in += len(block)
        self._take(self.stage1.feed(block - (self.level or 0.0)))
        n_mid = self.start + len(self.buffer)
        # output k is complete once its last tap floor(k·step) + half has arrived
        last = self.n_out
        complete = min(last, max(self.n_next, math.floor((n_mid - INTERP_HALF_TAPS) / self.step) + 1))
        while complete > self.n_next and math.floor((complete - 1) * self.step) + INTERP_HALF_TAPS >= n_mid:
            complete -= 1
        while complete < last and math.floor(complete * self.step) + INTERP_HALF_TAPS < n_mid:
            complete += 1
        return self._emit(complete, n_mid)

    @property
    def n_out(self) -> int:
        """Output samples of the inputs fed so far, once finished: ``ceil(n_in·f_out/f_in)``."""
        return resampled_length(self.n_in, self.fs_in_hz, self.fs_out_hz)

    def finish(self) -> np.ndarray:
        """The remaining output samples (both stages pad the recording's end with zeros)."""
        self._take(self.stage1.finish())
        return self._emit(self.n_out, self.start + len(self.buffer))


INTERP_HALF_TAPS = 10  # windowed-sinc interpolation of AnyRatioResampler: 2·10 taps at the intermediate rate
INTERP_KAISER_BETA = 14.0  # sine error ≤ 3.1e-7 of the amplitude up to 0.15 of the intermediate rate (measured)


def interpolation_kernel(t: np.ndarray) -> np.ndarray:
    """Kaiser-windowed sinc at offsets ``t`` (intermediate samples), zero outside ±INTERP_HALF_TAPS."""
    from scipy.special import i0

    r = np.clip(t / INTERP_HALF_TAPS, -1.0, 1.0)
    window = i0(INTERP_KAISER_BETA * np.sqrt(1.0 - r * r)) / i0(INTERP_KAISER_BETA)
    return np.where(np.abs(t) < INTERP_HALF_TAPS, np.sinc(t) * window, 0.0)


def make_resampler(fs_in_hz: float, fs_out_hz: float, hold_level: bool = True
                   ) -> PolyphaseResampler | AnyRatioResampler:
    """The block-wise resampler of :func:`resample`: exact polyphase where the two rates have a small ratio
    (:func:`rational_ratio`), else any-ratio."""
    if rational_ratio(fs_in_hz, fs_out_hz) is not None:
        return PolyphaseResampler(fs_in_hz, fs_out_hz, hold_level)
    return AnyRatioResampler(fs_in_hz, fs_out_hz, hold_level)


def resample(series: np.ndarray, fs_in_hz: float, fs_out_hz: float, hold_level: bool = True) -> np.ndarray:
    """Resample to ``fs_out_hz`` with scipy's polyphase anti-aliasing resampler (no sample dropping).

    ``resample_poly`` pads both ends with zeros, so a DC offset (sensor bias, gravity on a MEMS sensor) becomes
    a step there and its filter rings for about ten output samples. With ``hold_level`` the first sample's
    value is subtracted before and added back after, ``resample_poly(x − x₀) + x₀``: a constant offset passes
    with no edge transient, and the result needs no more than the first sample to stream (chunk borders do
    not change it). Rates without a small exact ratio (:func:`rational_ratio`) go through the any-ratio
    resampler (:class:`AnyRatioResampler`: the same anti-aliasing filter, then windowed-sinc interpolation)."""
    from scipy import signal as sps

    s = np.asarray(series, dtype=float)
    ratio = rational_ratio(fs_in_hz, fs_out_hz)
    if ratio is None:
        resampler = AnyRatioResampler(fs_in_hz, fs_out_hz, hold_level)
        return np.concatenate((resampler.feed(s), resampler.finish()))
    up, down = ratio
    if up == down:
        return s
    level = float(s[0]) if hold_level and len(s) else 0.0
    return sps.resample_poly(s - level, up, down) + level
