"""Recurrence quantification analysis: RR and the 12 quantifiers of SPEC §9 from one recurrence matrix.

A = R with the Theiler band |i − j| < w removed; N_rec = ΣA. Diagonal lines are counted in both
triangles, vertical lines (and white vertical lines) in the columns of A. One numba pass over the
bit-packed rows of A yields every histogram and the recurrence times; (A³)_ii comes from popcounts of
row-bitset intersections, on the matrix of the states sorted along the attractor where each row's neighbours
then lie in one narrow band, else on A itself (never a dense A³; ``_engine.closed_walks``). See docs/rqa.md
for the definitions and the edge-case conventions:

* a fraction of recurrence points (DET, LAM) with N_rec = 0 is NaN;
* a statistic of an empty set of lines is 0 (L, TT, L_max, V_max, ENTR; SPEC: "L = 0 if none");
* T1, T2, RPDE, CLS, TRANS with a zero denominator (nothing to average) are NaN;
* a window containing NaN, or too short to embed, gives NaN for everything.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from bearingrqa.rqa import _kernels as K
from bearingrqa.rqa._engine import window_values
from bearingrqa.rqa.names import OUTPUTS, QUANTIFIERS
from bearingrqa.rqa.recurrence import NORMS, _check, n_pairs, pack_rows, theiler_mask

_ENTR = {"log_lines": K.ENTR_LOG_LINES, "none": K.ENTR_NONE}
_RPDE = {"t_max": K.RPDE_T_MAX, "n": K.RPDE_N}
_TRANS = {"triples": K.TRANS_TRIPLES, "a2": K.TRANS_A2}
_MEASURES = {"all": K.MEASURES_ALL, "lines": K.MEASURES_LINES}
THRESHOLDS = ("rate", "epsilon")
EPSILON_SCALES = ("absolute", "std")
NETWORK_QUANTIFIERS = ("CLS", "TRANS")


@dataclass(frozen=True)
class RQASettings:
    """Everything that defines the numbers: config sections ``recurrence`` and ``rqa``.

    ``entropy_normalisation``: ``log_lines`` (ENTR / ln(N − l_min + 1)) or ``none``;
    ``rpde_normalisation``: ``t_max`` (H / ln t_max, CRP Toolbox) or ``n`` (H / ln(N − 2), the longest
    white line a column can hold; Little et al. 2007); ``trans_denominator``: ``triples`` (Σ k(k − 1),
    Eq 4.38) or ``a2`` (Σ(A²) = Σ k², CRP Toolbox). ``threshold``: ``rate`` (ε from the fixed recurrence
    rate, the study's choice, SPEC §8) or ``epsilon`` (a fixed ε, in the units of the analysed series with
    ``epsilon_scale = "absolute"``, or a fraction of each window's standard deviation with ``"std"``).
    ``measures``: ``all`` (the 13 values) or ``lines`` (CLS and TRANS, the recurrence-network measures and the
    costliest part of a long window, are left NaN; the six measures of the RP_Speed_Test protocol and the
    other line and recurrence-time measures are computed as with ``all``).
    """

    rate: float = 0.05
    norm: str = "max"
    theiler: int = 1
    threshold: str = "rate"
    epsilon: float = 1.0
    epsilon_scale: str = "absolute"
    l_min: int = 2
    v_min: int = 2
    entropy_normalisation: str = "log_lines"
    rpde_normalisation: str = "t_max"
    trans_denominator: str = "triples"
    measures: str = "all"

    def __post_init__(self):
        _check(self.rate, self.norm, self.theiler)
        if self.threshold not in THRESHOLDS:
            raise ValueError(f"threshold must be one of {THRESHOLDS}, not {self.threshold!r}")
        if self.epsilon_scale not in EPSILON_SCALES:
            raise ValueError(f"epsilon_scale must be one of {EPSILON_SCALES}, not {self.epsilon_scale!r}")
        if not (np.isfinite(self.epsilon) and self.epsilon >= 0):
            raise ValueError(f"epsilon must be a finite number >= 0, not {self.epsilon}")
        if self.l_min < 1 or self.v_min < 1:
            raise ValueError("l_min and v_min must be >= 1")
        for name, allowed in (("entropy_normalisation", _ENTR), ("rpde_normalisation", _RPDE),
                              ("trans_denominator", _TRANS), ("measures", _MEASURES)):
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name} must be one of {sorted(allowed)}, not {getattr(self, name)!r}")

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any]) -> RQASettings:
        """From the whole config (sections ``recurrence`` and ``rqa``)."""
        rec = cfg.get("recurrence", {})
        rq = cfg.get("rqa", {})
        return cls(
            rate=float(rec.get("rate", 0.05)),
            norm=str(rec.get("norm", "max")),
            theiler=int(rec.get("theiler", 1)),
            threshold=str(rec.get("threshold", "rate")),
            epsilon=float(rec.get("epsilon", 1.0)),
            epsilon_scale=str(rec.get("epsilon_scale", "absolute")),
            l_min=int(rq.get("l_min", 2)),
            v_min=int(rq.get("v_min", 2)),
            entropy_normalisation=str(rq.get("entropy_normalisation", "log_lines")),
            rpde_normalisation=str(rq.get("rpde_normalisation", "t_max")),
            trans_denominator=str(rq.get("trans_denominator", "triples")),
            measures=str(rq.get("measures", "all")),
        )

    def _codes(self) -> tuple[int, int, int, int, int, int]:
        return (int(self.theiler), int(self.l_min), int(self.v_min), _ENTR[self.entropy_normalisation],
                _RPDE[self.rpde_normalisation], _TRANS[self.trans_denominator])

    def _window_args(self, tau: int, m: int) -> tuple:
        """The ``args`` of :func:`bearingrqa.rqa._engine.window_values` (kernel codes) for this (τ, m)."""
        return (int(tau), int(m), NORMS[self.norm], *self._threshold(), *self._codes(), _MEASURES[self.measures])

    def window_epsilon(self, window: np.ndarray) -> float | None:
        """The fixed ε of a window (``epsilon``, or ``epsilon`` × its standard deviation); None at fixed rate."""
        if self.threshold == "rate":
            return None
        return float(self.epsilon * np.std(window)) if self.epsilon_scale == "std" else float(self.epsilon)

    def threshold_label(self) -> str:
        """``RR = 0.05`` or ``fixed ε = 1.2`` (``× σ`` with the std scale), for captions."""
        if self.threshold == "rate":
            return f"RR = {self.rate:g}"
        return f"fixed ε = {self.epsilon:g}" + (" × σ" if self.epsilon_scale == "std" else "")

    def _threshold(self) -> tuple[int, float]:
        """(kernel threshold mode, rate or ε)."""
        if self.threshold == "rate":
            return K.THRESHOLD_RATE, float(self.rate)
        mode = K.THRESHOLD_EPSILON_STD if self.epsilon_scale == "std" else K.THRESHOLD_EPSILON
        return mode, float(self.epsilon)


def settings_attrs(settings: RQASettings) -> dict[str, Any]:
    """NetCDF-ready attributes recording the definitions used (prefix ``rqa_``)."""
    attrs = {f"rqa_{k}": v for k, v in asdict(settings).items()}
    if settings.threshold == "rate":
        for key in ("rqa_epsilon", "rqa_epsilon_scale"):  # not used: the cube says only what defines it
            attrs.pop(key)
        attrs["rqa_threshold_method"] = "fixed recurrence rate, k-th smallest of N_all ordered pairs (SPEC 8)"
    else:
        attrs.pop("rqa_rate")
        unit = ("x the window's standard deviation (ddof 0)" if settings.epsilon_scale == "std"
                else "in the units of the analysed series")
        attrs["rqa_threshold_method"] = f"fixed epsilon = {settings.epsilon:g} {unit}, R_ij = (d_ij <= epsilon)"
    attrs["rqa_quantifiers"] = " ".join(QUANTIFIERS if settings.measures == "all"
                                        else [q for q in QUANTIFIERS if q not in NETWORK_QUANTIFIERS])
    return attrs


def rqa_from_matrix(matrix: np.ndarray, settings: RQASettings | None = None) -> dict[str, float]:
    """The 13 values from a symmetric boolean recurrence matrix R (the Theiler band is removed here)."""
    st = settings or RQASettings()
    R = np.asarray(matrix, dtype=bool)
    if R.ndim != 2 or R.shape[0] != R.shape[1] or not np.array_equal(R, R.T):
        raise ValueError("rqa_from_matrix expects a square symmetric matrix")
    N = R.shape[0]
    w, l_min, v_min, entr, rpde, trans = st._codes()
    out = np.empty(K.N_OUT)
    n_all = n_pairs(N, w)
    if n_all == 0:
        out[:] = np.nan
    else:
        bits = pack_rows(R & theiler_mask(N, w))
        K.quantify(bits, N, n_all, w, l_min, v_min, entr, rpde, trans, out)
    return {name: float(out[i]) for i, name in enumerate(QUANTIFIERS)}


def _usable_threads(threads: int, n: int) -> int:
    return max(1, min(int(threads), os.cpu_count() or 1, n))


def rqa_window(series_1d: np.ndarray, settings: RQASettings, tau: int, m: int,
               threads: int = 1) -> dict[str, float]:
    """Embed (τ, m), threshold (fixed rate or fixed ε, ``settings.threshold``), and return the 13 values plus
    ``epsilon`` (the ε used). ``threads`` > 1 splits the window's distance and network passes over that many
    threads (the numbers do not change)."""
    s = np.ascontiguousarray(series_1d, dtype=float)
    if s.ndim != 1:
        raise ValueError("rqa_window expects a 1-D series")
    out = window_values(s, settings._window_args(tau, m), _usable_threads(threads, s.size))
    return {name: float(out[i]) for i, name in enumerate(OUTPUTS)}


def rqa_windows(windows_2d: np.ndarray, settings: RQASettings, tau: int, m: int,
                threads: int = 1) -> dict[str, np.ndarray]:
    """:func:`rqa_window` for every row of ``windows_2d``; name -> (n_windows,) array.

    Uses at most ``threads`` threads, so a Snakemake rule with ``threads: t`` never oversubscribes: with at
    least as many windows as threads, whole windows run side by side (the kernel releases the GIL); with
    fewer, each window uses the threads itself.
    Rows with NaN give NaN.
    """
    win = np.ascontiguousarray(windows_2d, dtype=float)
    if win.ndim != 2:
        raise ValueError("rqa_windows expects a 2-D array (window, sample)")
    args = settings._window_args(tau, m)
    threads = _usable_threads(threads, max(win.shape[0], win.shape[1]))
    if threads == 1 or win.shape[0] < threads:
        out = np.stack([window_values(w, args, threads) for w in win]) if len(win) else np.empty((0, K.N_OUT))
    else:
        with ThreadPoolExecutor(threads) as pool:
            out = np.stack(list(pool.map(lambda w: window_values(w, args, 1), win)))
    return {name: out[:, i].copy() for i, name in enumerate(OUTPUTS)}


def compile_kernels(settings: RQASettings) -> None:
    """Compile (or load from numba's cache) the RQA kernels ``settings`` uses, on one window of a seeded noisy sine
    (2000 samples, τ = 5, m = 3). The workflow runs it once before the jobs that quantify windows, so that
    concurrent jobs load one compiled set instead of each compiling it (~6 s on the reference machine)."""
    t = np.arange(2000)
    series = np.sin(2 * np.pi * t / 37.0) + 0.1 * np.random.default_rng(0).normal(size=t.size)
    rqa_window(series, settings, 5, 3)
