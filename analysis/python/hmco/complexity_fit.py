"""The cost fit log T = a + b·log K + c·log H, the one the report's complexity claim and
benches/summarize_results.py both quote.

It lives here, once, so that the two cannot drift apart: the thesis claims T = O(M·N·max(K, H))
("H has no impact when K > H", engine/MODEL.md §8), which the fit tests as c ≈ 0 on the points with
K > H. The time is the CPU time per update (`cpu_seconds_per_update`): the benchmark machine is
shared, and CPU time is far less sensitive to other load than wall time.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

_UNIT_S = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


@dataclass(frozen=True)
class PowerLawFit:
    """Least-squares fit of log T on (1, log K, log H): T ∝ K^b · H^c.

    coef = (a, b, c); se = their standard errors from the residuals (NaN without a residual degree
    of freedom); r2 the coefficient of determination of log T (NaN when log T is constant); n the
    number of points.
    """

    coef: tuple
    se: tuple
    r2: float
    n: int

    @property
    def b(self):
        """Exponent of K."""
        return self.coef[1]

    @property
    def c(self):
        """Exponent of H."""
        return self.coef[2]

    def exponents(self):
        """"K^b±se · H^c±se": the text the report, the benchmark summary and the README quote."""
        return f"K^{exponent_text(self.b, self.se[1])} · H^{exponent_text(self.c, self.se[2])}"


def exponent_text(x, se):
    """x±se to two decimals, the one rounding of a fitted exponent everywhere it is shown (the ± is
    left out when the fit has no residual degree of freedom)."""
    return f"{x:.2f}±{se:.2f}" if math.isfinite(se) else f"{x:.2f}"


def fit_power_law(points):
    """PowerLawFit of [(K, H, T), ...], or None when the points do not determine a, b and c
    (fewer than 3, or K and H not varied independently)."""
    P = np.asarray(list(points), float).reshape(-1, 3)
    if len(P) < 3:
        return None
    X = np.column_stack([np.ones(len(P)), np.log(P[:, 0]), np.log(P[:, 1])])
    if np.linalg.matrix_rank(X) < 3:
        return None
    y = np.log(P[:, 2])
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    resid = y - X @ coef
    rss = float(resid @ resid)
    dof = len(y) - 3
    if dof > 0:
        se = tuple(float(s) for s in np.sqrt(np.diag(rss / dof * np.linalg.inv(X.T @ X))))
    else:
        se = (math.nan,) * 3
    tss = float(((y - y.mean()) ** 2).sum())
    r2 = 1.0 - rss / tss if tss > 0 else math.nan
    return PowerLawFit(coef=tuple(float(v) for v in coef), se=se, r2=r2, n=len(P))


def thesis_regime(K, H):
    """K > H: where the thesis says H has no impact on the cost."""
    return K > H


def k_above_h(points):
    """The points (K, H, T) in the thesis regime."""
    return [p for p in points if thesis_regime(p[0], p[1])]


def fit_thesis_regime(points):
    """The fit both the report and the benchmark summary quote: all points with K > H."""
    return fit_power_law(k_above_h(points))


def cpu_seconds_per_update(entry):
    """CPU seconds per policy update of one Google Benchmark entry, or None when it has no time.

    bench_policy_update's `seconds_per_update` counter is per wall second (UseRealTime); scaled by
    cpu_time / real_time it is per CPU second. Without the counter the entry's real_time (in its
    time_unit) is the time, scaled the same way when cpu_time is present.
    """
    try:
        if "seconds_per_update" in entry:
            t = float(entry["seconds_per_update"])
        else:
            t = float(entry["real_time"]) * _UNIT_S.get(entry.get("time_unit", "ns"), 1e-9)
        rt, ct = entry.get("real_time"), entry.get("cpu_time")
        if rt and ct is not None:
            t = t * float(ct) / float(rt)
    except (KeyError, TypeError, ValueError):
        return None
    return t
