"""Preprocessing chain [SPEC §6]: polyphase resampling, z-score, zero-phase low-pass, windows."""

import numpy as np
import pytest

from bearingrqa.experiment import (
    Preprocessing,
    lowpass,
    n_windows,
    preprocess,
    resample,
    resample_ratio,
    windows,
    zscore,
)


def test_resample_ratio_is_exact_for_rig_rates():
    assert resample_ratio(20_000.0, 1562.5) == (5, 64)
    assert resample_ratio(1562.5, 1562.5) == (1, 1)
    assert resample_ratio(50_000.0, 1562.5) == (1, 32)


def test_resampling_keeps_in_band_tone_and_rejects_aliases():
    fs = 20_000.0
    t = np.arange(int(fs * 4)) / fs
    in_band = np.sin(2 * np.pi * 60.0 * t)
    # 1500 Hz lies above the 781.25 Hz Nyquist of 1562.5 Hz: decimation by dropping samples would alias it
    # to |1500 - 1562.5| = 62.5 Hz, a polyphase anti-aliasing resampler removes it.
    alias = np.sin(2 * np.pi * 1500.0 * t)
    out_in = resample(in_band, fs, 1562.5)
    out_alias = resample(alias, fs, 1562.5)
    assert len(out_in) == int(len(t) * 1562.5 / fs)
    core = slice(200, -200)
    assert np.std(out_in[core]) == pytest.approx(1 / np.sqrt(2), rel=0.01)
    assert np.std(out_alias[core]) < 0.01
    dropped = alias[:: 64][: len(out_alias)]  # naive decimation keeps the alias at full power
    assert np.std(dropped) > 0.5


def test_zscore_and_constant_series():
    z = zscore(np.array([1.0, 2.0, 3.0, 4.0]))
    assert z.mean() == pytest.approx(0.0) and z.std() == pytest.approx(1.0)
    with pytest.raises(ValueError, match="constant"):
        zscore(np.ones(10))


def test_lowpass_is_zero_phase_and_attenuates():
    fs = 1562.5
    t = np.arange(6000) / fs
    slow, fast = np.sin(2 * np.pi * 20 * t), np.sin(2 * np.pi * 300 * t)
    out = lowpass(slow + fast, fs, 100.0, 4)
    core = slice(500, -500)
    # zero phase: the 20 Hz tone passes without shift; 300 Hz is attenuated by > 35 dB (order 4, ~1.6 octaves)
    np.testing.assert_allclose(out[core], slow[core], atol=0.02)
    with pytest.raises(ValueError, match="cut-off"):
        lowpass(slow, fs, 800.0)


def test_windows_non_overlapping_and_step():
    s = np.arange(10_000.0)
    w = windows(s, 3000, 3000)
    assert w.shape == (3, 3000) and w[1, 0] == 3000 and w[2, -1] == 8999
    assert windows(s, 3000, 1000).shape == (8, 3000) == (n_windows(10_000, 3000, 1000), 3000)
    with pytest.raises(ValueError, match="shorter than one window"):
        windows(np.arange(2999.0), 3000, 3000)


def test_preprocess_shape():
    rng = np.random.default_rng(1)
    out = preprocess(rng.normal(size=12_000), 1562.5, Preprocessing())
    assert out.shape == (4, 3000) and np.all(np.isfinite(out))
