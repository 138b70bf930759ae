"""Streamed preprocessing against the whole-series chain (resample_poly → z-score → sosfiltfilt → windows)."""

import numpy as np
import pytest
from scipy import signal as sps

from bearingrqa.experiment import (
    PolyphaseResampler,
    Preprocessing,
    StreamConditioner,
    condition,
    condition_windows,
    resample,
    resample_ratio,
    resampled_length,
    settle_samples,
    windows,
)


def random_blocks(x, rng, largest=5000):
    cuts = np.cumsum(rng.integers(1, largest, size=len(x)))
    return np.split(x, cuts[cuts < len(x)])


def test_settle_margin_bounds_the_filter_tail():
    sos = sps.butter(4, 100.0, fs=1562.5, output="sos")
    settle = settle_samples(sos)
    impulse = sps.sosfilt(sos, np.r_[1.0, np.zeros(4 * settle)])
    assert np.abs(impulse[settle:]).max() < 1e-16 * np.abs(impulse).max()
    # a lower cut-off decays more slowly and needs a longer margin
    assert settle_samples(sps.butter(4, 10.0, fs=1562.5, output="sos")) > 5 * settle


@pytest.mark.parametrize("fs_in, fs_out", [(20_000.0, 1562.5), (3000.0, 2000.0), (1000.0, 1562.5),
                                           (1562.5, 1562.5)])
@pytest.mark.parametrize("n", [1, 2, 63, 4097, 38_411])
@pytest.mark.parametrize("hold_level", [False, True])
def test_resampler_equals_resample_poly(fs_in, fs_out, n, hold_level):
    rng = np.random.default_rng(n)
    x = rng.normal(size=n) + 3.0  # an offset: resample_poly pads with zeros, so the ends must match too
    resampler = PolyphaseResampler(fs_in, fs_out, hold_level=hold_level)
    out = [resampler.feed(block) for block in random_blocks(x, rng)] + [resampler.finish()]
    got = np.concatenate(out)
    up, down = resample_ratio(fs_in, fs_out)
    level = x[0] if hold_level else 0.0  # held: resample_poly relative to the first sample
    reference = sps.resample_poly(x - level, up, down) + level if up != down else x
    assert got.shape == reference.shape == (resampled_length(n, fs_in, fs_out),)
    np.testing.assert_allclose(got, reference, rtol=0, atol=1e-12)


def long_series(n, fs, rng):
    t = np.arange(n) / fs
    return 9.81 + 0.3 * np.sin(2 * np.pi * 37 * t) + 0.1 * np.cumsum(rng.normal(size=n)) / np.sqrt(n) \
        + 0.2 * rng.normal(size=n)


@pytest.mark.parametrize("settings", [
    Preprocessing(),
    Preprocessing(window_step_samples=1000),  # overlapping windows
    Preprocessing(window_step_samples=4500),  # gaps between windows
    Preprocessing(lowpass_hz=20.0, filter_order=6),
    Preprocessing(lowpass_hz=None),
    Preprocessing(zscore=False),
], ids=["default", "overlap", "gaps", "20Hz-order6", "no-lowpass", "no-zscore"])
@pytest.mark.parametrize("fs", [1562.5, 20_000.0])
def test_streamed_windows_equal_whole_series(settings, fs):
    rng = np.random.default_rng(7)
    n = int(40_000 * fs / 1562.5) + 123
    x = long_series(n, fs, rng)
    reference = condition(x, fs, settings)
    expected = windows(reference, settings.window_samples, settings.window_step_samples)
    got, conditioner = condition_windows(random_blocks(x, rng, largest=int(3 * fs)), fs, settings,
                                         head_samples=12_000)
    assert got.shape == expected.shape
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-11)
    normalised, conditioned = conditioner.head()
    np.testing.assert_allclose(conditioned, reference[:12_000], rtol=0, atol=1e-11)
    resampled = resample(x, fs, 1562.5)
    z = (resampled - resampled.mean()) / resampled.std() if settings.zscore else resampled
    np.testing.assert_allclose(normalised, z[:12_000], rtol=0, atol=1e-11)


def test_windows_are_emitted_as_they_complete_and_memory_stays_bounded():
    """The conditioner holds at most about a window, two margins and a block, never the series."""
    rng = np.random.default_rng(3)
    settings = Preprocessing()
    conditioner = StreamConditioner(1562.5, settings)
    emitted, largest_buffer = 0, 0
    for block in np.split(long_series(300_000, 1562.5, rng), 300):
        emitted += len(conditioner.feed(block))
        largest_buffer = max(largest_buffer, len(conditioner._buffer))
    emitted += len(conditioner.finish())
    assert emitted == 100
    assert largest_buffer <= settings.window_samples + 2 * conditioner._settle + 1000


def test_head_longer_than_the_series_is_the_whole_series():
    rng = np.random.default_rng(4)
    x = long_series(7000, 1562.5, rng)
    got, conditioner = condition_windows([x], 1562.5, Preprocessing(), head_samples=12_000)
    np.testing.assert_allclose(conditioner.head()[1], condition(x, 1562.5, Preprocessing()), atol=1e-11)
    assert got.shape == (2, 3000)


def test_short_or_constant_series_raise():
    with pytest.raises(ValueError, match="shorter than one window"):
        condition_windows([np.ones(2999)], 1562.5, Preprocessing())
    with pytest.raises(ValueError, match="constant series"):
        condition_windows([np.ones(6000)], 1562.5, Preprocessing())
    conditioner = StreamConditioner(1562.5, Preprocessing())
    conditioner.feed(np.arange(4000.0))
    with pytest.raises(RuntimeError, match="finish first"):
        conditioner.normalise(np.zeros(3))


@pytest.mark.parametrize("offset", [9.81, -250.0, 1e4])
def test_a_dc_offset_leaves_no_resampling_transient(offset):
    """A 20 kHz sine plus a large offset, resampled and conditioned (streamed, random blocks), equals the same
    sine without the offset in every window, edges included, to round-off (issue 17)."""
    rng = np.random.default_rng(17)
    fs = 20_000.0
    t = np.arange(int(4.1 * fs)) / fs
    sine = np.sin(2 * np.pi * 37.0 * t + 0.3)
    settings = Preprocessing()
    clean, _ = condition_windows(random_blocks(sine, rng, largest=60_000), fs, settings)
    shifted, _ = condition_windows(random_blocks(sine + offset, rng, largest=60_000), fs, settings)
    assert clean.shape == shifted.shape == (2, 3000)
    np.testing.assert_allclose(shifted, clean, rtol=0, atol=1e-9 * max(1.0, abs(offset)))
    # whole series: the offset passes unchanged, the edges hold only the sine's own (small) edge error
    held = resample(sine + offset, fs, 1562.5)
    np.testing.assert_allclose(held - offset, resample(sine, fs, 1562.5), rtol=0, atol=1e-9 * abs(offset))
    ideal = np.sin(2 * np.pi * 37.0 * np.arange(len(held)) / 1562.5 + 0.3) + offset
    assert np.abs(held[:20] - ideal[:20]).max() < 0.02
    zero_padded = resample(sine + offset, fs, 1562.5, hold_level=False)  # scipy's default: a step, ringing
    assert np.abs(zero_padded[:20] - ideal[:20]).max() > 0.05 * abs(offset)
