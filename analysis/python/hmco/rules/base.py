"""What every verdict rule shares: the verdict names, the Result record, how verdicts combine, the
number formats of the reasons and tables, and the cell masks.

A rule is judged on the *kept* runs of a cell (`stats.kept_runs`: finished and not diverged), the
runs `hmco summarize` and `hmco.summary` compute their statistics over, so that the report
and the per-cell table never disagree about the same cell.

Noise never decides a verdict. A rule compares the 95% CI of each statistic (hmco.intervals, from
each cell's own kept runs, so cells of any run count) with its threshold, never the point value: a
statistic is on one side of a threshold only when its whole CI is. What the CIs allow is a `Verdict`:
the weakest and the strongest decided verdict (not reproduced < partly < reproduced) consistent with
every CI; it reads as that verdict when both agree and as `undecided` when they do not. The
aggregations (worst, unanimous, combine) are monotone, so the claim's weakest verdict is the
aggregate of its cells' weakest ones and likewise the strongest: partly keeps its meaning (some cells
pass, some fail, each decided by its CI) and an undecided cell makes the claim undecided only when
its outcome would change the claim's verdict.
"""
from __future__ import annotations

import math

import numpy as np

from .. import io, stats

REPRODUCED, PARTLY, NOT, UNDECIDED, PENDING = "reproduced", "partly", "not reproduced", "undecided", "pending"
DECIDED = (NOT, PARTLY, REPRODUCED)  # weakest first
_ORDER = {v: i for i, v in enumerate(DECIDED)}

# The one list of the verdicts, in the report's order: name → (badge colour, what it means). The
# report's colours, legend and summary counts read it (hmco.render).
VERDICTS = {
    REPRODUCED: ("#2e7d32", "the data support the claim: every 95% CI it is judged on lies on the claim's side "
                            "of its threshold"),
    PARTLY: ("#ef6c00", "decided, and true in part: some cells or checks pass and others fail (each decided by "
                        "its CI), or a CI lies wholly in the rule's middle band"),
    NOT: ("#c62828", "the data refute the claim: the CIs lie on the other side of the thresholds"),
    UNDECIDED: ("#5e35b1", "a 95% CI straddles a threshold, or two compared CIs overlap, and the verdict "
                           "depends on which side: the noise at this replicate count cannot decide (more "
                           "replicates can)"),
    PENDING: ("#757575", "cannot be judged on what is there (study not run or unreadable)"),
}


class Verdict(str):
    """A verdict name that remembers the weakest and strongest decided verdicts the CIs allow:
    Verdict(PARTLY, REPRODUCED) == "undecided", Verdict(NOT, NOT) == "not reproduced"."""

    def __new__(cls, weakest, strongest=None):
        strongest = weakest if strongest is None else strongest
        if _ORDER[weakest] > _ORDER[strongest]:
            weakest, strongest = strongest, weakest
        self = super().__new__(cls, weakest if weakest == strongest else UNDECIDED)
        self.weakest, self.strongest = weakest, strongest
        return self

    def __reduce__(self):
        return (Verdict, (self.weakest, self.strongest))


def span(v):
    """(weakest, strongest) of a verdict: a Verdict's own; a plain decided name both; a plain
    "undecided" anything."""
    if isinstance(v, Verdict):
        return v.weakest, v.strongest
    if v == UNDECIDED:
        return NOT, REPRODUCED
    return v, v


def describe(v):
    """A verdict as the report states it: an undecided one with the span its CIs allow
    ("undecided (partly … reproduced)")."""
    if v == UNDECIDED:
        weakest, strongest = span(v)
        return f"{UNDECIDED} ({weakest} … {strongest})"
    return str(v)


def decided(v):
    """True for reproduced, partly and not reproduced."""
    return v in _ORDER


class Result(dict):
    """verdict, reason, table (list of rows, first = header), figures (names) of one claim."""


def pending(reason):
    """A claim that cannot be judged on what is there."""
    return Result(verdict=PENDING, reason=reason, table=[])


def _aggregate(fn, verdicts):
    spans = [span(v) for v in verdicts]
    return Verdict(fn([s[0] for s in spans]), fn([s[1] for s in spans]))


def worst(verdicts):
    """The weakest verdict: a claim holds only as far as its weakest cell (no cells → pending)."""
    if not verdicts:
        return PENDING
    return _aggregate(lambda vs: min(vs, key=_ORDER.get), verdicts)


def combine(flags):
    """All True → reproduced, none → not reproduced, else partly. A flag None is undecided (its CI
    straddles): it can go either way, and the result is undecided only if that matters."""
    def crisp(fs):
        return REPRODUCED if all(fs) else NOT if not any(fs) else PARTLY
    return Verdict(crisp([f is True for f in flags]), crisp([f is not False for f in flags]))


def unanimous(verdicts):
    """Every verdict reproduced → reproduced, every one not reproduced → not reproduced, else partly
    (undecided ones: as far as they matter)."""
    def crisp(vs):
        if all(v == REPRODUCED for v in vs):
            return REPRODUCED
        return NOT if all(v == NOT for v in vs) else PARTLY
    return _aggregate(crisp, verdicts)


def by_threshold(x, reproduced, partly):
    """reproduced if x ≥ reproduced, partly if x ≥ partly, else not reproduced (NaN → not)."""
    return REPRODUCED if x >= reproduced else PARTLY if x >= partly else NOT


def over_ci(lo, hi, judge, cuts):
    """The Verdict of every value in [lo, hi]: `judge(x)` is a decided verdict, constant between the
    `cuts` (its thresholds); evaluated at the bounds, at the cuts inside and between them. A NaN
    bound (no CI: too few runs) allows anything."""
    if math.isnan(lo) or math.isnan(hi):
        return Verdict(NOT, REPRODUCED)
    pts = sorted({lo, hi, *(c for c in cuts if lo < c < hi)})
    pts += [_between(a, b) for a, b in zip(pts, pts[1:])]
    found = [judge(x) for x in pts]
    return Verdict(min(found, key=_ORDER.get), max(found, key=_ORDER.get))


def _between(a, b):
    """A point strictly inside (a, b), a < b, either possibly infinite."""
    if math.isinf(a) and math.isinf(b):
        return 0.0
    if math.isinf(a):
        return b - 1 - abs(b)
    if math.isinf(b):
        return a + 1 + abs(a)
    return (a + b) / 2


def by_threshold_ci(lo, hi, reproduced, partly):
    """by_threshold over the CI [lo, hi]: decided only when the whole CI is on one side of each
    threshold."""
    return over_ci(lo, hi, lambda x: by_threshold(x, reproduced, partly), (reproduced, partly))


def side(lo, hi, threshold, fmt_=None):
    """"≥ t", "< t" or "straddles t": where the CI [lo, hi] lies against a threshold (for reasons)."""
    fmt_ = fmt_ or g
    t = fmt_(threshold)
    if lo >= threshold:
        return f"≥ {t}"
    if hi < threshold:
        return f"< {t}"
    return f"straddles {t}"


def bands_text(lo, hi, reproduced, partly, fmt_=None):
    """Where the CI [lo, hi] lies against by_threshold's two thresholds: "≥ r", "in [p, r)", "< p", or
    "straddles r" / "straddles p" / "straddles p and r" (for reasons)."""
    fmt_ = fmt_ or g
    if lo >= reproduced:
        return f"≥ {fmt_(reproduced)}"
    if hi < partly:
        return f"< {fmt_(partly)}"
    if lo >= partly and hi < reproduced:
        return f"in [{fmt_(partly)}, {fmt_(reproduced)})"
    inside = [fmt_(t) for t in sorted({partly, reproduced}) if lo < t <= hi]
    return "straddles " + " and ".join(inside)


def median_and_ci(x):
    """(median, lo, hi) of the finite values of x with the order-statistic 95% CI (stats.median_ci:
    coverage ≥ 95% for any continuous distribution; NaN under 6 values) — the interval a rule judges
    a median by."""
    return (stats.locate(x)["median"], *stats.median_ci(x))


def median_ratio_ci(ds, x, a_runs, b_runs, B=2000):
    """(median(x[a]) / median(x[b]), lo, hi): the bootstrap ratio of medians of two cells' runs,
    paired by replicate (the replicates kept in both) when the study's streams are "paired". The CI
    is NaN (undecided) when either side has fewer finite values than a median's 95% CI needs
    (stats.median_ci, 6): a percentile bootstrap of the median of a few values is far too narrow."""
    paired = str(ds.attrs.get("streams", "")) == "paired"
    xa, xb = np.asarray(x[a_runs], float), np.asarray(x[b_runs], float)
    if paired:
        rep = ds["replicate"].values
        da, db = dict(zip(rep[a_runs], xa)), dict(zip(rep[b_runs], xb))
        common = sorted(set(da) & set(db))
        xa, xb = np.array([da[r] for r in common], float), np.array([db[r] for r in common], float)
        keep = np.isfinite(xa) & np.isfinite(xb)
        xa, xb = xa[keep], xb[keep]
    r, lo, hi = stats.bootstrap_ratio_of_medians_ci(xa, xb, B=B, paired=paired)
    if math.isnan(stats.median_ci(xa)[0]) or math.isnan(stats.median_ci(xb)[0]):
        return (r, math.nan, math.nan)
    return (r, lo, hi)


def pct(p):
    return "n/a" if not np.isfinite(p) else f"{100 * p:.0f}%"


def ci_pct(lo, hi):
    return f"[{100 * lo:.0f}, {100 * hi:.0f}]"


def share_ci(p, lo, hi):
    """"93% [90, 95]": a share with its CI, as every reason states it."""
    return f"{pct(p)} {ci_pct(lo, hi)}" if np.isfinite(p) else "n/a"


def ci_text(est, lo, hi, digits=3):
    """"1.23 [1.01, 1.45]": an estimate with its CI."""
    return f"{g(est, digits)} [{g(lo, digits)}, {g(hi, digits)}]"


def g(x, digits=3):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}g}"


def fmt(x):
    """A sweep value as the tables show it (floats in %g)."""
    if isinstance(x, (float, np.floating)):
        return f"{float(x):g}"
    return str(x)


def per_cell_or(ds, key, default):
    """Per-cell values of a sweep axis / config key, `default` in every cell where the study has none."""
    try:
        return io.per_cell(ds, key)
    except KeyError:
        return np.full(io.n_cells(ds), default)


def kept_cells(ds):
    """[(cell, mask of its kept runs)] for every cell of the study."""
    cells = ds["cell"].values.astype(int)
    kept = stats.kept_runs(ds)
    return [(c, (cells == c) & kept) for c in range(io.n_cells(ds))]


def select(ds, slice_):
    """Cells matching {axis or config key: value}; keys absent from the study are ignored."""
    ok = np.ones(io.n_cells(ds), bool)
    for key, want in slice_.items():
        try:
            vals = io.per_cell(ds, key)
        except KeyError:
            continue
        if isinstance(want, str):
            ok &= vals.astype(str) == want
        else:
            ok &= np.isclose(vals.astype(float), float(want))
    return ok
