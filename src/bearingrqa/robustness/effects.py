"""Bootstrap intervals and clearance effect sizes of the sensitivity analysis (SPEC §13).

Bootstrap: bearings drawn
with replacement and, nested, the windows of each drawn recording; 95 % percentile intervals. Effect size:
η² = SS_between clearances / SS_total of the windows of one (bearing, speed), averaged over the bearings; its null
permutes the windows across the clearances of that (bearing, speed) (permuting whole recordings would leave η²
unchanged). All arrays put the fit's
points on the last axis.
"""

from __future__ import annotations

import numpy as np

from bearingrqa.robustness.nulls import _chunk_size, _chunks, nanmean, table_array


def bootstrap_means(values: np.ndarray, n_windows: np.ndarray, n_boot: int, rng: np.random.Generator,
                    reduce=None):
    """Bootstrap replicates of the window means: bearings drawn with replacement, then each drawn recording's
    windows with replacement. values (bearing, ric, speed, quantifier, window), n_windows (bearing, ric, speed);
    yields (bearing indices (r, bearing), means (r, bearing, ric, speed, quantifier)) in chunks. ``reduce``: what
    replaces the mean, a function of the drawn windows (r, bearing, ric, speed, window, quantifier; NaN beyond a
    recording's count), e.g. the means and medians side by side (the specification curve)."""
    nb, nric, ns, nq, nw = values.shape
    nwin = np.asarray(n_windows, dtype=int)
    ric_i = np.arange(nric)[None, None, :, None, None]
    speed_i = np.arange(ns)[None, None, None, :, None]
    for r in _chunks(n_boot, _chunk_size(values.size)):
        bi = rng.integers(0, nb, (r, nb))
        count = nwin[bi][..., None]  # r, bearing, ric, speed, 1
        wi = np.minimum((rng.random((r, nb, nric, ns, nw)) * count).astype(int), nw - 1)
        drawn = values[bi[:, :, None, None, None], ric_i, speed_i, :, wi]  # r, bearing, ric, speed, window, q
        drawn = np.where((np.arange(nw) < count)[..., None], drawn, np.nan)
        yield bi, nanmean(drawn, -2) if reduce is None else reduce(drawn)


def eta_squared(values: np.ndarray) -> np.ndarray:
    """One-way η² = SS_between / SS_total over (..., clearance, window), groups = clearances; NaN without two
    groups with data, without spread, or with one window per group (η² = 1 then, whatever the data)."""
    ok = np.isfinite(values)
    v = np.where(ok, values, 0.0)
    n_g = ok.sum(-1)
    n = n_g.sum(-1)
    total = v.sum(-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        grand = total.sum(-1) / n
        mean_g = np.where(n_g > 0, total / np.maximum(n_g, 1), 0.0)
        ssb = (n_g * (mean_g - grand[..., None]) ** 2).sum(-1)
        sst = np.where(ok, (values - grand[..., None, None]) ** 2, 0.0).sum(-1).sum(-1)
        groups = (n_g > 0).sum(-1)
        good = (groups >= 2) & (n > groups) & (sst > 0)
        return np.where(good, ssb / np.where(good, sst, 1.0), np.nan)


def eta_squared_tables(values: np.ndarray) -> np.ndarray:
    """η² of values (..., bearing, ric, speed, quantifier, window) averaged over the bearings, in the Table 7.10
    layout (..., quantifier + 1, speed + 1)."""
    eta = eta_squared(np.moveaxis(values, -4, -2))  # (..., bearing, speed, quantifier)
    return table_array(nanmean(eta, -3).swapaxes(-1, -2))


def eta_squared_null(values: np.ndarray, n_perm: int, rng: np.random.Generator) -> np.ndarray:
    """:func:`eta_squared_tables` of ``n_perm`` permutations of the windows across the clearances within each
    (bearing, speed), all quantifiers alike: (n_perm, quantifier + 1, speed + 1)."""
    nb, nric, ns, nq, nw = values.shape
    slots = np.moveaxis(values, 1, 3).reshape(nb, ns, nq, nric * nw)  # bearing, speed, q, (ric, window)
    out = []
    for r in _chunks(n_perm, _chunk_size(values.size)):
        order = np.argsort(rng.random((r, nb, ns, nric * nw)), axis=-1)
        perm = np.take_along_axis(slots[None], order[..., None, :], axis=-1).reshape(r, nb, ns, nq, nric, nw)
        out.append(table_array(nanmean(eta_squared(perm), -3).swapaxes(-1, -2)))
    return np.concatenate(out)
