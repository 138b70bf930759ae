"""Delay embedding and the estimation of its delay τ and dimension m (SPEC §7).

τ: the first local minimum of the histogram mutual information I(τ) (Eq 7.6); fallback: the first zero of
the autocorrelation (Eq 7.5). m: false nearest neighbours (Kennel et al. 1992): the smallest m whose FNN
fraction is below ``fnn_fraction`` (1 %), searched up to ``max_dim``. The FNN curve is computed up to that m
(``fnn_curve = "to_m"``, the default: the dimensions above m cost ~45 % of the estimate and decide nothing)
or over every dimension up to ``max_dim`` (``"full"``); m is the same either way.
Embedded vectors x_i = (s_i, s_{i+τ}, …, s_{i+(m−1)τ}), i = 0 … N−1, N = n − (m−1)τ.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

FNN_CURVES = ("to_m", "full")
# the FNN's k-d tree: exact neighbours with any leaf size and split rule, so only the time changes. Over the 300
# recordings of the default run, 32 points a leaf split at the midpoint (balanced_tree=False) took 78 s against 88 s
# for 64 at the median, with the same curves, τ and m
FNN_LEAFSIZE = 32
FNN_BALANCED_TREE = False


@dataclass(frozen=True)
class EmbeddingSettings:
    """Parameters of config section ``embedding`` for one data source.

    ``mode`` is ``auto`` (estimate τ, m per recording) or ``fixed`` (use ``tau``, ``m``); ``fnn_curve`` is
    ``to_m`` (FNN fractions up to the first dimension below ``fnn_fraction``, NaN above) or ``full``.
    """

    mode: str = "auto"
    tau: int = 8
    m: int = 3
    mi_bins: int = 16
    max_tau: int = 50
    fnn_rtol: float = 10.0
    fnn_atol: float = 2.0
    fnn_fraction: float = 0.01
    max_dim: int = 10
    fnn_curve: str = "to_m"

    def __post_init__(self):
        if self.mode not in ("auto", "fixed"):
            raise ValueError(f"embedding mode must be 'auto' or 'fixed', not {self.mode!r}")
        if self.fnn_curve not in FNN_CURVES:
            raise ValueError(f"embedding fnn_curve must be one of {FNN_CURVES}, not {self.fnn_curve!r}")
        if self.tau < 1 or self.m < 1 or self.max_tau < 2 or self.max_dim < 1 or self.mi_bins < 2:
            raise ValueError("embedding: tau, m, max_dim >= 1, max_tau >= 2 and mi_bins >= 2 are required")

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any], source: str = "experiment") -> EmbeddingSettings:
        """From the whole config (or its ``embedding`` section); ``source`` = ``experiment`` or ``model``.

        The model uses ``model_mode``/``model_tau``/``model_m`` (the study fixed τ = 5, m = 5 there).
        """
        sec = cfg.get("embedding", cfg)
        if source not in ("experiment", "model"):
            raise ValueError(f"source must be 'experiment' or 'model', not {source!r}")
        pre = "model_" if source == "model" else ""
        return cls(
            mode=str(sec.get(pre + "mode", sec.get("mode", "auto"))),
            tau=int(sec.get(pre + "tau", sec.get("tau", 8))),
            m=int(sec.get(pre + "m", sec.get("m", 3))),
            mi_bins=int(sec.get("mi_bins", 16)),
            max_tau=int(sec.get("max_tau", 50)),
            fnn_rtol=float(sec.get("fnn_rtol", 10.0)),
            fnn_atol=float(sec.get("fnn_atol", 2.0)),
            fnn_fraction=float(sec.get("fnn_fraction", 0.01)),
            max_dim=int(sec.get("max_dim", 10)),
            fnn_curve=str(sec.get("fnn_curve", "to_m")),
        )


@dataclass(frozen=True)
class EmbeddingResult:
    """τ and m with the curves they were read from.

    ``mi_curve[t]`` = I(t) in nats for t = 0 … max_tau; ``fnn_curve[d-1]`` = FNN fraction at dimension d
    (d = 1 … max_dim, computed with the chosen τ; NaN where not computed: above m with ``fnn_curve = "to_m"``,
    or where the series is too short); ``method`` says how τ and m were found, e.g.
    ``"mi+fnn"``, ``"acf+fnn"``, ``"max_tau+fnn"``, ``"mi+max_dim"`` or ``"fixed"``.
    """

    tau: int
    m: int
    mi_curve: np.ndarray = field(repr=False)
    fnn_curve: np.ndarray = field(repr=False)
    method: str


def delay_embed(series: np.ndarray, m: int, tau: int) -> np.ndarray:
    """Delay vectors as rows: ``out[i, k] = s[i + k tau]``, shape (N, m), N = n − (m−1)τ."""
    s = np.asarray(series, dtype=float)
    if s.ndim != 1:
        raise ValueError("delay_embed expects a 1-D series")
    if m < 1 or tau < 1:
        raise ValueError("m and tau must be >= 1")
    N = s.size - (m - 1) * tau
    if N < 1:
        raise ValueError(f"series of {s.size} samples too short for m={m}, tau={tau}")
    return np.stack([s[k * tau : k * tau + N] for k in range(m)], axis=1)


def mutual_information(series: np.ndarray, max_tau: int = 50, bins: int = 16) -> np.ndarray:
    """Histogram mutual information I(τ) = Σ p_ij ln(p_ij / (p_i p_j)) for τ = 0 … max_tau (nats).

    ``bins`` equal-width bins over the series' range; p_i and p_j are the marginals of the joint histogram
    of (s_t, s_{t+τ}), t = 0 … n−τ−1, so I(τ) >= 0.
    """
    s = np.asarray(series, dtype=float)
    n = s.size
    max_tau = min(int(max_tau), n - 2)
    lo, hi = s.min(), s.max()
    if hi == lo:
        return np.zeros(max_tau + 1)
    idx = np.minimum(((s - lo) / (hi - lo) * bins).astype(np.int64), bins - 1)
    out = np.empty(max_tau + 1)
    for tau in range(max_tau + 1):
        joint = np.bincount(idx[: n - tau] * bins + idx[tau:], minlength=bins * bins).reshape(bins, bins)
        p = joint / joint.sum()
        pi = p.sum(axis=1)
        pj = p.sum(axis=0)
        nz = p > 0
        out[tau] = float(np.sum(p[nz] * np.log(p[nz] / np.outer(pi, pj)[nz])))
    return out


def first_local_minimum(curve: np.ndarray) -> int | None:
    """Smallest t >= 1 with curve[t−1] > curve[t] <= curve[t+1] (a plateau counts at its left end); None."""
    c = np.asarray(curve)
    for t in range(1, c.size - 1):
        if c[t - 1] > c[t] <= c[t + 1]:
            return t
    return None


def autocorrelation(series: np.ndarray, max_tau: int) -> np.ndarray:
    """c(τ) = Σ (s_t − s̄)(s_{t+τ} − s̄) / Σ (s_t − s̄)², τ = 0 … max_tau (Eq 7.5, biased estimator)."""
    s = np.asarray(series, dtype=float)
    s = s - s.mean()
    var = float(np.dot(s, s))
    max_tau = min(int(max_tau), s.size - 1)
    if var == 0.0:
        return np.zeros(max_tau + 1)
    return np.array([np.dot(s[: s.size - t], s[t:]) / var for t in range(max_tau + 1)])


def first_zero(curve: np.ndarray) -> int | None:
    """Smallest t >= 1 with curve[t] <= 0, or None."""
    hits = np.nonzero(np.asarray(curve)[1:] <= 0)[0]
    return int(hits[0]) + 1 if hits.size else None


def false_nearest_neighbours(series: np.ndarray, tau: int, max_dim: int = 10, rtol: float = 10.0,
                             atol: float = 2.0, stop_below: float | None = None) -> np.ndarray:
    """Kennel et al. (1992) FNN fraction for d = 1 … max_dim (Euclidean norm, cKDTree neighbours).

    For each state of the d-dimensional embedding that has a (d+1)-th coordinate (i < n − dτ), its nearest
    neighbour (itself excluded) is false if |s_{i+dτ} − s_{nn+dτ}| / R_d > rtol (criterion 1) or
    R_{d+1} / σ > atol (criterion 2, σ = the series' standard deviation). A zero R_d counts as false when
    the added coordinates differ; distances below 1e-9 σ count as zero (rounding noise of exact repeats).
    With ``stop_below``, the search ends at the first d whose fraction is below it (later entries NaN).
    """
    from scipy.spatial import cKDTree  # here: ~0.3 s that the RQA of windows with known τ, m never needs

    s = np.asarray(series, dtype=float)
    sigma = float(np.std(s))
    tiny = 1e-9 * sigma  # exact repeats (a sampled periodic signal) are true neighbours, not 0/0
    out = np.full(max_dim, np.nan)
    for d in range(1, max_dim + 1):
        n_pts = s.size - d * tau
        if n_pts < 3:
            break
        emb = np.stack([s[k * tau : k * tau + n_pts] for k in range(d)], axis=1)
        dist, nn = cKDTree(emb, leafsize=FNN_LEAFSIZE, balanced_tree=FNN_BALANCED_TREE).query(emb, k=2)
        # k=2 returns the point itself first unless it has exact duplicates; take the first other index
        self_first = nn[:, 0] == np.arange(n_pts)
        rd = np.where(self_first, dist[:, 1], dist[:, 0])
        j = np.where(self_first, nn[:, 1], nn[:, 0])
        extra = np.abs(s[np.arange(n_pts) + d * tau] - s[j + d * tau])
        with np.errstate(divide="ignore", invalid="ignore"):
            crit1 = np.where(rd > tiny, extra / rd, np.where(extra > tiny, np.inf, 0.0)) > rtol
        rd1 = np.sqrt(rd**2 + extra**2)
        crit2 = (rd1 / sigma > atol) if sigma > 0 else np.zeros(n_pts, bool)
        out[d - 1] = float(np.mean(crit1 | crit2))
        if stop_below is not None and out[d - 1] < stop_below:
            break
    return out


def estimate_embedding(series: np.ndarray, settings: EmbeddingSettings | None = None,
                       curves: bool = True) -> EmbeddingResult:
    """(τ, m) of a series with the MI and FNN curves used; ``fixed`` mode returns the configured pair.

    τ: first local minimum of I(τ) over 1 … max_tau, else the first zero of the autocorrelation, else
    max_tau. m: smallest d with FNN fraction < fnn_fraction, else max_dim. The curves are computed in both
    modes (fixed mode computes FNN at the fixed τ) so a report can plot them; in fixed mode ``curves=False``
    skips them (empty curves), since nothing depends on them there.
    """
    st = settings or EmbeddingSettings()
    s = np.asarray(series, dtype=float)
    if s.ndim != 1 or not np.all(np.isfinite(s)):
        raise ValueError("estimate_embedding expects a finite 1-D series")
    if st.mode == "fixed" and not curves:
        return EmbeddingResult(st.tau, st.m, np.empty(0), np.empty(0), "fixed")
    mi = mutual_information(s, st.max_tau, st.mi_bins)
    stop_below = st.fnn_fraction if st.fnn_curve == "to_m" else None
    if st.mode == "fixed":
        fnn = false_nearest_neighbours(s, st.tau, st.max_dim, st.fnn_rtol, st.fnn_atol, stop_below)
        return EmbeddingResult(st.tau, st.m, mi, fnn, "fixed")
    tau = first_local_minimum(mi)
    tau_method = "mi"
    if tau is None:
        tau = first_zero(autocorrelation(s, st.max_tau))
        tau_method = "acf"
    if tau is None:
        tau, tau_method = st.max_tau, "max_tau"
    fnn = false_nearest_neighbours(s, tau, st.max_dim, st.fnn_rtol, st.fnn_atol, stop_below)
    below = np.nonzero(fnn < st.fnn_fraction)[0]
    if below.size:
        m, m_method = int(below[0]) + 1, "fnn"
    else:
        m, m_method = st.max_dim, "max_dim"
    return EmbeddingResult(int(tau), m, mi, fnn, f"{tau_method}+{m_method}")
