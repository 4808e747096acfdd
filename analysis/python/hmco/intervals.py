"""Estimators and their intervals (engine/MODEL.md §5a), the ones `hmco summarize` computes with
the same floating-point operations in the same order (analysis/summary/statistics.hpp).

* `quantile_sorted(x, q)` (type 7, NumPy's "linear"): h = q(n − 1), j = ⌊h⌋,
  x[j] + (h − j)(x[min(j + 1, n − 1)] − x[j]); the median is q = 0.5.
* `locate(x)`: mean = the values summed one by one in ascending order / n; sd = √(Σ(x − mean)²/(n − 1))
  in the same order; CI = mean ± t_{n−1}(0.5 + level/2)·sd/√n (n ≥ 2) with `t_quantile`.
* `wilson(k, n)`: z = Φ⁻¹(0.5 + level/2); centre = (k + z²/2)/(n + z²);
  half = z/(n + z²)·sqrt(k(n − k)/n + z²/4); CI = [centre − half, centre + half] ∩ [0, 1], exactly 0
  below when k = 0 and exactly 1 above when k = n. n = 0 → NaN. The score interval keeps its
  coverage near the nominal level for small n and shares near 0 or 1, where the Wald interval fails.
* `median_ci(x)` (Python only; `hmco summarize` prints the median with its quartiles): the
  distribution-free order-statistic interval [x_(l), x_(n+1−l)] (1-based, ascending) with the largest
  l such that P(Bin(n, ½) ≤ l − 1) ≤ (1 − level)/2, so its coverage is ≥ level for any continuous
  distribution, exact in n and free of resampling and seeds. NaN when no such l exists (n < 6 at
  95 %: even [min, max] covers less). With ties (settle updates are integers) it is conservative.
* `bootstrap_median_ci(x, B, seed)`: percentile bootstrap — B resamples of x with replacement
  (numpy default_rng(seed)), CI = 2.5% / 97.5% quantiles of the resampled medians; NaNs dropped.
  The report's rules use it (and the ratio / difference bootstraps below) for their comparisons.
* `wilson_mean_share(hits, n)`: the mean of several cells' shares with a Wilson interval at the
  effective run count; `newcombe_diff(a, b)`: the difference of two such shares (Newcombe's hybrid
  score interval from the two Wilson intervals).
"""
from __future__ import annotations

import functools
import math

import numpy as np

LEVEL = 0.95            # confidence of every interval


@functools.lru_cache(maxsize=None)  # a summary asks for the same few levels in every cell
def normal_quantile(p):
    """Φ⁻¹(p) (scipy.stats.norm.ppf)."""
    from scipy import stats as sps

    return float(sps.norm.ppf(p))


@functools.lru_cache(maxsize=None)  # ... and the same few degrees of freedom
def t_quantile(p, dof):
    """Student-t quantile to ~1e-15 relative: scipy.stats.t.ppf (good to ~1e-9 only in scipy 1.10)
    polished by Newton steps on the tail I_{ν/(ν+t²)}(ν/2, 1/2)/2 (p ≥ 0.75) or the centre
    I_{t²/(ν+t²)}(1/2, ν/2)/2 (p < 0.75), as the C++ student_t_quantile solves them."""
    from scipy import special
    from scipy import stats as sps

    p = float(p)
    dof = float(dof)
    if p == 0.5:
        return 0.0
    if p < 0.5:
        return -t_quantile(1 - p, dof)
    t = float(sps.t.ppf(p, dof))
    if not math.isfinite(t):
        return t
    tail = p >= 0.75
    target = 1 - p if tail else p - 0.5
    for _ in range(8):
        t2 = t * t
        if tail:
            step = (0.5 * float(special.betainc(dof / 2, 0.5, dof / (dof + t2))) - target) / float(sps.t.pdf(t, dof))
        else:
            step = (target - 0.5 * float(special.betainc(0.5, dof / 2, t2 / (dof + t2)))) / float(sps.t.pdf(t, dof))
        nxt = t + step
        if nxt == t:
            break
        t = nxt
    return t


def wilson(k, n, z=None, level=LEVEL):
    """(p̂, lo, hi): the share k/n with its Wilson score interval (z = Φ⁻¹(0.5 + level/2) unless given)."""
    k = float(k)
    n = float(n)
    if n <= 0:
        return (math.nan, math.nan, math.nan)
    if z is None:
        z = normal_quantile(0.5 + level / 2)
    z2 = z * z
    centre = (k + z2 / 2) / (n + z2)
    half = z / (n + z2) * math.sqrt(k * (n - k) / n + z2 / 4)
    lo = 0.0 if k == 0 else max(0.0, centre - half)
    hi = 1.0 if k == n else min(1.0, centre + half)
    return (k / n, lo, hi)


def _finite(x):
    x = np.asarray(x, dtype=float).ravel()
    return x[np.isfinite(x)]


def quantile_sorted(x, q):
    """Quantile q of the ascending sequence x (type 7, module docstring); NaN when empty."""
    n = len(x)
    if n == 0:
        return math.nan
    pos = q * float(n - 1)
    lo = int(math.floor(pos))
    hi = min(lo + 1, n - 1)
    frac = pos - float(lo)
    return float(x[lo]) + frac * (float(x[hi]) - float(x[lo]))


def locate(x, level=LEVEL):
    """{n, mean, median, q1, q3, iqr = (q1, q3), ci_low, ci_high} of the finite values of x
    (module docstring; the C++ summary::locate). Everything NaN without data; CI NaN for n < 2."""
    xs = sorted(float(v) for v in _finite(x))
    n = len(xs)
    if n == 0:
        nan = math.nan
        return {"n": 0, "mean": nan, "median": nan, "q1": nan, "q3": nan, "iqr": (nan, nan),
                "ci_low": nan, "ci_high": nan}
    total = 0.0
    for v in xs:  # ascending, one by one
        total += v
    mean = total / n
    q1, q3 = quantile_sorted(xs, 0.25), quantile_sorted(xs, 0.75)
    out = {"n": n, "mean": mean, "median": quantile_sorted(xs, 0.5), "q1": q1, "q3": q3, "iqr": (q1, q3),
           "ci_low": math.nan, "ci_high": math.nan}
    if n >= 2:
        ss = 0.0
        for v in xs:
            ss += (v - mean) * (v - mean)
        sd = math.sqrt(ss / (n - 1))
        half = t_quantile(0.5 + level / 2, n - 1) * sd / math.sqrt(n)
        out["ci_low"], out["ci_high"] = mean - half, mean + half
    return out


def bootstrap_median_ci(x, B=2000, seed=0, level=LEVEL):
    """(median, lo, hi): the sample median with a percentile-bootstrap CI (B resamples)."""
    x = _finite(x)
    if x.size == 0:
        return (math.nan, math.nan, math.nan)
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, x.size, size=(B, x.size))
    meds = np.median(x[idx], axis=1)
    a = (1 - level) / 2
    return (quantile_sorted(np.sort(x), 0.5), float(np.quantile(meds, a)), float(np.quantile(meds, 1 - a)))


def bootstrap_ratio_of_medians_ci(a, b, B=2000, seed=0, level=0.95, paired=False):
    """(median(a)/median(b), lo, hi) with a percentile-bootstrap CI.

    paired=True resamples index pairs jointly (a[i], b[i]) — for cells on common random numbers
    (streams = "paired", replicate i in both); otherwise a and b are resampled independently.
    """
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    rng = np.random.default_rng(seed)
    if paired:
        keep = np.isfinite(a) & np.isfinite(b)
        a, b = a[keep], b[keep]
        if a.size == 0:
            return (math.nan, math.nan, math.nan)
        idx = rng.integers(0, a.size, size=(B, a.size))
        ra, rb = np.median(a[idx], axis=1), np.median(b[idx], axis=1)
    else:
        a, b = _finite(a), _finite(b)
        if a.size == 0 or b.size == 0:
            return (math.nan, math.nan, math.nan)
        ra = np.median(a[rng.integers(0, a.size, size=(B, a.size))], axis=1)
        rb = np.median(b[rng.integers(0, b.size, size=(B, b.size))], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = ra / rb
        point = float(np.median(a) / np.median(b)) if np.median(b) != 0 else math.inf
    ratios = ratios[~np.isnan(ratios)]
    q = (1 - level) / 2
    return (point, float(np.quantile(ratios, q)), float(np.quantile(ratios, 1 - q)))


def bootstrap_mean_diff_ci(a, b, B=2000, seed=0, level=0.95, paired=True):
    """(mean(a − b), lo, hi): paired (or independent) difference of means, percentile bootstrap."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    rng = np.random.default_rng(seed)
    if paired:
        d = a - b
        d = d[np.isfinite(d)]
        if d.size == 0:
            return (math.nan, math.nan, math.nan)
        boots = d[rng.integers(0, d.size, size=(B, d.size))].mean(axis=1)
        point = float(d.mean())
    else:
        a, b = _finite(a), _finite(b)
        boots = (a[rng.integers(0, a.size, size=(B, a.size))].mean(axis=1)
                 - b[rng.integers(0, b.size, size=(B, b.size))].mean(axis=1))
        point = float(a.mean() - b.mean())
    q = (1 - level) / 2
    return (point, float(np.quantile(boots, q)), float(np.quantile(boots, 1 - q)))


def wilson_mean_share(hits, n, level=LEVEL):
    """(p̄, lo, hi): the unweighted mean over cells of the shares hits/n (cells with n = 0 left out)
    with a Wilson interval at the effective run count n_eff = C²/Σ(1/n_c) — the n whose binomial
    variance p̄(1 − p̄)/n_eff equals that of the mean, Σ p(1 − p)/(C² n_c), at a common p. With equal
    run counts this is the Wilson interval of the pooled runs; with ragged cells it weights each cell
    equally, as the mean does. Cells that differ in p make it conservative. NaN without a cell."""
    hits = np.asarray(hits, float).ravel()
    n = np.asarray(n, float).ravel()
    keep = n > 0
    if not keep.any():
        return (math.nan, math.nan, math.nan)
    share = float(np.mean(hits[keep] / n[keep]))
    n_eff = keep.sum() ** 2 / float(np.sum(1.0 / n[keep]))
    _, lo, hi = wilson(share * n_eff, n_eff, level=level)
    return (share, lo, hi)


def newcombe_diff(a, b):
    """(pa − pb, lo, hi) of two independent shares given as their (p, lo, hi) Wilson triples:
    Newcombe's hybrid score interval (Stat Med 1998, method 10), which keeps the Wilson interval's
    coverage at shares near 0 and 1. NaN if either is."""
    pa, la, ua = a
    pb, lb, ub = b
    d = pa - pb
    return (d, d - math.sqrt((pa - la) ** 2 + (ub - pb) ** 2), d + math.sqrt((ua - pa) ** 2 + (pb - lb) ** 2))


def t_mean_ci(x, level=LEVEL):
    """(mean, lo, hi): the mean with a Student-t CI (locate); NaN bounds for fewer than 2 values."""
    loc = locate(x, level)
    return (loc["mean"], loc["ci_low"], loc["ci_high"])


def iqr(x):
    """(q25, q75) of the finite values (type 7)."""
    return locate(x)["iqr"]


def median_ci(x, level=LEVEL):
    """(lo, hi): the order-statistic interval for the median of the finite values of x (module
    docstring); NaN for fewer values than the level needs."""
    xs = np.sort(_finite(x))
    j = _median_rank(xs.size, float(level))
    if j < 0:
        return (math.nan, math.nan)
    return (float(xs[j]), float(xs[xs.size - 1 - j]))


@functools.lru_cache(maxsize=None)
def _median_rank(n, level):
    """l − 1 of median_ci: the largest j with P(B ≤ j) ≤ (1 − level)/2, B ~ Bin(n, ½); −1 when none
    (j ≥ 0 needs P(B ≤ 0) = 2⁻ⁿ ≤ (1 − level)/2)."""
    if n == 0:
        return -1
    from scipy import stats as sps

    alpha = (1 - level) / 2
    j = int(sps.binom.ppf(alpha, n, 0.5))
    while j >= 0 and sps.binom.cdf(j, n, 0.5) > alpha:
        j -= 1
    return j
