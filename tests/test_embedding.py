"""Delay embedding, mutual information, autocorrelation and false nearest neighbours (SPEC §7)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bearingrqa.rqa import (
    EmbeddingSettings,
    autocorrelation,
    delay_embed,
    estimate_embedding,
    false_nearest_neighbours,
    first_local_minimum,
    first_zero,
    mutual_information,
)


def test_delay_embed():
    s = np.arange(20.0)
    e = delay_embed(s, 3, 4)
    assert e.shape == (20 - 2 * 4, 3)
    np.testing.assert_array_equal(e[5], [5.0, 9.0, 13.0])
    with pytest.raises(ValueError):
        delay_embed(s, 5, 5)


def test_mi_sine_quarter_period():
    # the histogram MI of a sine has a shallow plateau around P/4, so its first minimum is "near" P/4
    P = 40
    s = np.sin(2 * np.pi * np.arange(3000) / P) + 0.1 * np.random.default_rng(0).standard_normal(3000)
    r = estimate_embedding(s, EmbeddingSettings(mode="auto"))
    assert r.method.startswith("mi+")
    assert abs(r.tau - P / 4) <= P / 10
    assert r.mi_curve.shape == (51,) and np.all(r.mi_curve >= 0)
    assert 2 <= r.m <= 5  # a noisy circle: noise adds false neighbours
    assert r.fnn_curve.shape == (10,)


def test_mi_is_entropy_at_lag_zero():
    s = np.random.default_rng(1).standard_normal(5000)
    mi = mutual_information(s, 5, 16)
    counts = np.histogram(s, bins=16)[0]
    p = counts[counts > 0] / counts.sum()
    assert mi[0] == pytest.approx(-(p * np.log(p)).sum(), rel=1e-12)
    assert np.all(mi[1:] < 0.04)  # independent samples: only the bias (B - 1)^2 / 2n = 0.0225


def test_autocorrelation_fallback():
    P = 36
    s = np.sin(2 * np.pi * np.arange(2000) / P)
    assert first_zero(autocorrelation(s, 40)) == P // 4 + 1 or first_zero(autocorrelation(s, 40)) == P // 4
    # a monotone MI curve has no local minimum: tau falls back to the autocorrelation zero
    assert first_local_minimum(np.linspace(1, 0, 10)) is None
    s = np.cumsum(np.random.default_rng(2).standard_normal(3000))  # random walk
    r = estimate_embedding(s, EmbeddingSettings(max_tau=5))
    assert r.method.split("+")[0] in ("mi", "acf", "max_tau")


def test_fnn_henon_m2():
    x, y = 0.1, 0.0
    out = np.empty(3000)
    for i in range(3100):
        x, y = 1 - 1.4 * x * x + y, 0.3 * x
        if i >= 100:
            out[i - 100] = x
    fnn = false_nearest_neighbours(out, 1, 6)
    assert fnn[0] > 0.3 and fnn[1] < 0.01  # m = 2
    r = estimate_embedding(out, EmbeddingSettings(mode="fixed", tau=1, m=2))
    assert (r.tau, r.m, r.method) == (1, 2, "fixed")
    assert int(np.argmax(r.fnn_curve < 0.01)) + 1 == 2


def test_fnn_lorenz_m3():
    def lorenz(t, u):
        return [10 * (u[1] - u[0]), u[0] * (28 - u[2]) - u[1], u[0] * u[1] - 8 / 3 * u[2]]

    sol = solve_ivp(lorenz, (0, 80), [1, 1, 1], t_eval=np.arange(0, 80, 0.02), rtol=1e-9, atol=1e-9)
    r = estimate_embedding(sol.y[0][1000:], EmbeddingSettings())
    assert r.m == 3 and r.method == "mi+fnn"
    assert 5 <= r.tau <= 12


def test_settings_from_config():
    cfg = {"embedding": {"mode": "auto", "tau": 8, "m": 3, "model_mode": "fixed", "model_tau": 5,
                         "model_m": 5, "mi_bins": 16, "max_tau": 50, "fnn_rtol": 10.0, "fnn_atol": 2.0,
                         "fnn_fraction": 0.01, "max_dim": 10}}
    exp = EmbeddingSettings.from_config(cfg)
    mod = EmbeddingSettings.from_config(cfg, source="model")
    assert (exp.mode, exp.tau, exp.m) == ("auto", 8, 3)
    assert (mod.mode, mod.tau, mod.m) == ("fixed", 5, 5)
    with pytest.raises(ValueError):
        EmbeddingSettings(mode="guess")


def test_fixed_mode_without_curves_gives_the_same_pair_and_skips_the_work():
    s = np.sin(np.arange(4000) * 0.05) + 0.01 * np.random.default_rng(1).normal(size=4000)
    st = EmbeddingSettings(mode="fixed", tau=5, m=5)
    full, bare = estimate_embedding(s, st), estimate_embedding(s, st, curves=False)
    assert (full.tau, full.m, full.method) == (bare.tau, bare.m, bare.method) == (5, 5, "fixed")
    assert full.fnn_curve.size == st.max_dim and bare.fnn_curve.size == bare.mi_curve.size == 0
    auto = EmbeddingSettings(mode="auto")
    assert estimate_embedding(s, auto, curves=False).fnn_curve.size == auto.max_dim  # auto needs its curves


def test_fnn_curve_to_m_stops_at_m_and_changes_nothing_below():
    # a noisy Lorenz x: m = 3, and the full curve continues to 10 dimensions
    def lorenz(t, u):
        return [10 * (u[1] - u[0]), u[0] * (28 - u[2]) - u[1], u[0] * u[1] - 8 / 3 * u[2]]

    sol = solve_ivp(lorenz, (0, 60), [1, 1, 1], t_eval=np.arange(0, 60, 0.02), rtol=1e-9, atol=1e-9)
    s = sol.y[0][500:]
    short = estimate_embedding(s, EmbeddingSettings(fnn_curve="to_m"))
    full = estimate_embedding(s, EmbeddingSettings(fnn_curve="full"))
    assert (short.tau, short.m, short.method) == (full.tau, full.m, full.method) == (short.tau, 3, "mi+fnn")
    np.testing.assert_array_equal(short.fnn_curve[:3], full.fnn_curve[:3])
    assert np.all(np.isnan(short.fnn_curve[3:])) and np.all(np.isfinite(full.fnn_curve))
    assert short.fnn_curve[2] < 0.01 <= short.fnn_curve[1]
    # no dimension below the fraction: both search to max_dim and agree everywhere
    noise = np.random.default_rng(3).standard_normal(1500)
    a = estimate_embedding(noise, EmbeddingSettings(max_dim=4, fnn_curve="to_m"))
    b = estimate_embedding(noise, EmbeddingSettings(max_dim=4, fnn_curve="full"))
    assert a.m == b.m == 4 and a.method.endswith("max_dim")
    np.testing.assert_array_equal(a.fnn_curve, b.fnn_curve)
    assert EmbeddingSettings.from_config({"embedding": {"fnn_curve": "full"}}).fnn_curve == "full"
    with pytest.raises(ValueError, match="fnn_curve"):
        EmbeddingSettings(fnn_curve="all")
