"""Resampling at any rate (SPEC §16, issue 23): an exact polyphase ratio where a small one exists (unchanged,
``resample_poly``), otherwise the any-ratio resampler, measured against analytic sines; streamed = whole."""

import numpy as np
import pytest
from scipy import signal as sps

from bearingrqa.experiment import (
    AnyRatioResampler,
    Preprocessing,
    condition,
    condition_windows,
    make_resampler,
    rational_ratio,
    resample,
    resampled_length,
    windows,
)
from bearingrqa.experiment.resampling import INTERP_HALF_TAPS, interpolation_kernel

FS_OUT = 1562.5


def random_blocks(x, rng, largest=7000):
    cuts = np.cumsum(rng.integers(1, largest, size=len(x)))
    return np.split(x, cuts[cuts < len(x)])


@pytest.mark.parametrize("fs_in, exact", [(20_000.0, (5, 64)), (12_000.0, (25, 192)), (64_000.0, (25, 1024)),
                                          (48_828.125, (4, 125)), (48_828.0, None), (25_600.3, None),
                                          (1000.3, None)])
def test_exact_ratio_where_a_small_one_exists(fs_in, exact):
    assert rational_ratio(fs_in, FS_OUT) == exact
    assert isinstance(make_resampler(fs_in, FS_OUT), AnyRatioResampler) == (exact is None)


def test_exact_ratio_is_resample_poly_bit_for_bit():
    x = np.random.default_rng(3).normal(size=40_001) + 2.0
    np.testing.assert_array_equal(resample(x, 20_000.0, FS_OUT), sps.resample_poly(x - x[0], 5, 64) + x[0])


def test_interpolation_kernel_reconstructs_band_limited_sines():
    """Stage 2 alone: a sine at ≤ 0.15 cycles per intermediate sample, interpolated at random instants."""
    rng = np.random.default_rng(0)
    u = rng.uniform(100, 900, size=5000)
    taps = np.floor(u).astype(int)[:, None] + np.arange(1 - INTERP_HALF_TAPS, INTERP_HALF_TAPS + 1)
    for cycles in (0.01, 0.05, 0.1, 0.125, 0.15):
        got = (interpolation_kernel(u[:, None] - taps) * np.sin(2 * np.pi * cycles * taps + 0.7)).sum(axis=1)
        assert np.abs(got - np.sin(2 * np.pi * cycles * u + 0.7)).max() < 1e-6, cycles


def sine_error(fs_in, f_hz, seconds=12.0):
    """Largest deviation of a resampled unit sine from the analytic one at the output instants (amplitude and
    phase in one number), away from the ends (which see the zero padding)."""
    t = np.arange(int(seconds * fs_in)) / fs_in
    y = resample(np.sin(2 * np.pi * f_hz * t + 0.3), fs_in, FS_OUT)
    assert len(y) == resampled_length(len(t), fs_in, FS_OUT)
    return np.abs(y - np.sin(2 * np.pi * f_hz * np.arange(len(y)) / FS_OUT + 0.3))[300:-300].max()


@pytest.mark.parametrize("fs_in, nearby_exact", [(48_828.0, 48_828.125), (25_600.3, 25_600.0), (5_000.7, 5_000.0),
                                                 (1_000.3, 1_000.0)])
def test_any_ratio_sine_error_is_that_of_the_exact_path(fs_in, nearby_exact):
    """Unit sines at 10–300 Hz: the any-ratio path is within 2e-3 of the analytic sine, and at most three times the
    exact path's error at a nearby rate with a small ratio (both are the Kaiser β = 5 filter's passband ripple:
    measured 0.6–2.1 × the exact path's, largest 1.6e-3 at 37 Hz from 1000.3 Hz)."""
    for f in (10.0, 37.0, 100.0, 300.0):
        if f >= 0.4 * min(fs_in, FS_OUT):
            continue
        error = sine_error(fs_in, f)
        assert error < 2e-3, (fs_in, f, error)
        assert error < max(3 * sine_error(nearby_exact, f), 1e-4), (fs_in, f, error)


def test_any_ratio_rejects_what_aliases():
    """900 Hz at 48 828 Hz lies above the output Nyquist rate (781.25 Hz): removed, not folded to 662.5 Hz."""
    fs_in = 48_828.0
    t = np.arange(int(10 * fs_in)) / fs_in
    y = resample(np.sin(2 * np.pi * 900.0 * t), fs_in, FS_OUT)
    assert np.abs(y[300:-300]).max() < 0.02


@pytest.mark.parametrize("fs_in", [48_828.0, 1_000.3])
@pytest.mark.parametrize("n", [1, 5, 977, 60_013])
@pytest.mark.parametrize("hold_level", [False, True])
def test_any_ratio_streamed_equals_whole_bit_for_bit(fs_in, n, hold_level):
    rng = np.random.default_rng(n)
    x = rng.normal(size=n) + 3.0
    whole = resample(x, fs_in, FS_OUT, hold_level)
    resampler = AnyRatioResampler(fs_in, FS_OUT, hold_level)
    got = np.concatenate([resampler.feed(b) for b in random_blocks(x, rng)] + [resampler.finish()])
    assert got.shape == whole.shape == (resampled_length(n, fs_in, FS_OUT),)
    np.testing.assert_array_equal(got, whole)


def test_any_ratio_holds_a_dc_offset():
    x = np.full(30_000, 9.81)
    np.testing.assert_allclose(resample(x, 48_828.0, FS_OUT), 9.81, rtol=0, atol=1e-12)


def test_streamed_windows_equal_whole_series_at_an_irrational_rate():
    fs = 48_828.0
    rng = np.random.default_rng(5)
    t = np.arange(int(20 * fs)) / fs
    x = 9.81 + 0.3 * np.sin(2 * np.pi * 37 * t) + 0.2 * rng.normal(size=t.size)
    settings = Preprocessing()
    expected = windows(condition(x, fs, settings), settings.window_samples, settings.window_step_samples)
    got, _ = condition_windows(random_blocks(x, rng, largest=int(2 * fs)), fs, settings)
    assert got.shape == expected.shape == (10, 3000)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-11)
