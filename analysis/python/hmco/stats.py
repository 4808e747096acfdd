"""Statistics of engine/MODEL.md §5a, computed from the per-update traces of a loaded result file.

`cell_table` is the per-cell table `hmco summarize` prints (analysis/summary/summarize.hpp states
the definitions; both sides implement them with the same floating-point operations in the same
order, and tests/python/test_stats_agree.py requires equal numbers on every golden file):

* Runs: run r belongs to cell r // replicates; `runs` counts every run, pending ones included.
  Every statistic — θ_final, the error, the winding numbers, the share within the band, the settle
  times — is over the *kept* runs (`kept_runs`): the finished runs that did not diverge
  (converged, max_updates, budget; engine/MODEL.md §5a). A diverged run has no final policy (its
  trace stops at its last finite update) and is only counted; pending runs too. No data → NaN.
* Per scenario: the module hmco.scenarios.<kind> of the file's scenario.kind (hmco/scenarios/
  __init__.py) may say that its "rad" parameters are angles (`is_angle`; shown in degrees, x_deg =
  x_rad · DEG_PER_RAD, DEG_PER_RAD = 180/π) and adds its optimum, the error against it and its
  columns (its `Table`, a `ScenarioTable`); its docstring states those definitions.
* `wind_deg(d)`: k = ceil((d − 180)/360), wrap = d − 360k ∈ (−180, 180] — round(d/360) with half
  turns toward −∞ (d = 180 → k = 0, d = −180 → k = −1, d = 540 → k = 1), the one rounding for
  which d = wrap + 360k. `wrap_deg(x)` is its wrap, `winding(theta, beta)` its k.
* A scenario without a module (a plugin's; its file needs no code of its own to be read): no optimum
  and no angles, and the generic statistics over the kept runs — `final_return` (return_mean at the run's
  last update n_updates; NaN without updates) and the run's environment steps n_steps.
* `quantile_sorted(x, q)` (type 7, NumPy's "linear"): h = q(n − 1), j = ⌊h⌋,
  x[j] + (h − j)(x[min(j + 1, n − 1)] − x[j]); the median is q = 0.5.
* `locate(x)`: mean = the values summed one by one in ascending order / n; sd = √(Σ(x − mean)²/(n − 1))
  in the same order; CI = mean ± t_{n−1}(0.5 + level/2)·sd/√n (n ≥ 2) with `t_quantile`.
* `wilson(k, n)`: z = Φ⁻¹(0.5 + level/2); centre = (k + z²/2)/(n + z²);
  half = z/(n + z²)·sqrt(k(n − k)/n + z²/4); CI = [centre − half, centre + half] ∩ [0, 1], exactly 0
  below when k = 0 and exactly 1 above when k = n. n = 0 → NaN.
* `bootstrap_median_ci(x, B, seed)`: percentile bootstrap — B resamples of x with replacement
  (numpy default_rng(seed)), CI = 2.5% / 97.5% quantiles of the resampled medians; NaNs dropped.
  (Python only: `hmco summarize` reports the median with its quartiles, not this CI.)
* `settle(ds, tol)`: per kept run, with trace rows u = 0..n_updates (row 0 = initial policy) and
  θ_final = theta_final: settle_update u* = the smallest u such that for every u' in u..n_updates
  and every parameter h, |θ[u', h] − θ_final[h]| ≤ tol_h (a NaN counts as outside; rows after
  n_updates are NaN padding and ignored); settle_episodes = Σ n_loop_episodes[u] over u = 1..u*
  (0 when u* = 0; the episodes of skipped loops are not included); NaN for runs that are not kept.
  Default tol_h: ANGLE_TOL_DEG / DEG_PER_RAD rad for an angle; SETTLE_GAIN_REL·|θ_final[h]| +
  SETTLE_GAIN_ABS for any other parameter (gains), per run. The reference is θ_final (see
  summarize.hpp: a learned gain need not go to its optimum, a duo has only a manifold).

Bands: ANGLE_TOL_DEG is data/thesis_reference.toml's `tol_deg` (every angle claim, "§5a
settle/reach tolerance"), repeated here and in analysis/summary/summarize.hpp (kAngleToleranceDeg)
so that neither needs the repository at run time; tests/python/test_stats_agree.py checks all three
agree. GAIN_TOL_REL, SETTLE_GAIN_REL and SETTLE_GAIN_ABS have no claim in that file; they equal
summarize.hpp's kGainToleranceRel, kSettleGainRel and kSettleGainAbs (same test).
"""
from __future__ import annotations

import math

import numpy as np

from . import io, scenarios

ANGLE_TOL_DEG = 2.0     # the band of a twist and settle tolerance of an angle [deg] = thesis_reference.toml tol_deg
GAIN_TOL_REL = 0.10     # the "within" band of critical damping, fraction of |k_d*|
SETTLE_GAIN_REL = 0.05  # settle tolerance of a gain: SETTLE_GAIN_REL·|θ_final| + SETTLE_GAIN_ABS
SETTLE_GAIN_ABS = 0.1
LEVEL = 0.95            # confidence of every interval
DEG_PER_RAD = 180.0 / math.pi
ANGLE_TOL_RAD = ANGLE_TOL_DEG / DEG_PER_RAD
KEPT_LABELS = ("converged", "max_updates", "budget")


def wrap_deg(x):
    """Wrap degrees to (−180, 180]: x − 360·ceil((x − 180)/360) (see wind_deg)."""
    return wind_deg(x)[1]


def wind_deg(d):
    """(k, wrap) of an angle difference d [deg]: k = ceil((d − 180)/360), wrap = d − 360k ∈ (−180, 180]."""
    d = np.asarray(d, dtype=float)
    k = np.ceil((d - 180.0) / 360.0)
    return k, d - 360.0 * k


def wrap_rad(x):
    """Wrap radians to (−π, π]."""
    x = np.asarray(x, dtype=float)
    return x - 2 * np.pi * np.ceil((x - np.pi) / (2 * np.pi))


def winding(theta_rad, beta_rad):
    """Winding number k: which alias β + 2πk the angle θ is nearest, half turns toward −∞ (wind_deg)."""
    d = (np.asarray(theta_rad, float) - np.asarray(beta_rad, float)) * DEG_PER_RAD
    return wind_deg(d)[0]


def normal_quantile(p):
    """Φ⁻¹(p) (scipy.stats.norm.ppf)."""
    from scipy import stats as sps

    return float(sps.norm.ppf(p))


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


def t_mean_ci(x, level=LEVEL):
    """(mean, lo, hi): the mean with a Student-t CI (locate); NaN bounds for fewer than 2 values."""
    loc = locate(x, level)
    return (loc["mean"], loc["ci_low"], loc["ci_high"])


def iqr(x):
    """(q25, q75) of the finite values (type 7)."""
    return locate(x)["iqr"]


def is_angle(ds) -> np.ndarray:
    """Per parameter: True for an angle (unit rad in a study whose scenario module sets ANGLES)."""
    angles = bool(getattr(scenarios.module(io.scenario_kind(ds)), "ANGLES", False))
    return np.array([angles and str(u) == "rad" for u in ds["param_units"].values], dtype=bool)


def final_return(ds) -> np.ndarray:
    """Per run: return_mean of its last loop (row n_updates), NaN for a run without updates."""
    n = ds["n_updates"].values.astype(np.int64)
    rm = ds["return_mean"].values
    rows = np.clip(n, 0, rm.shape[1] - 1)
    g = rm[np.arange(rm.shape[0]), rows] if rm.shape[0] else np.zeros(0)
    return np.where((n >= 1) & (n < rm.shape[1]), g, np.nan)


def _status_code(ds, label):
    return next(k for k, v in io.status_labels(ds).items() if v == label)


def kept_runs(ds) -> np.ndarray:
    """Per run: finished and not diverged (converged, max_updates or budget)."""
    codes = [_status_code(ds, lab) for lab in KEPT_LABELS]
    return np.isin(ds["status"].values, codes)


def finished_runs(ds) -> np.ndarray:
    """Per run: not pending."""
    return ds["status"].values != _status_code(ds, "pending")


def diverged_runs(ds) -> np.ndarray:
    return ds["status"].values == _status_code(ds, "diverged")


def default_settle_tol(ds) -> np.ndarray:
    """(runs × params) tolerance: ANGLE_TOL_RAD for angles, SETTLE_GAIN_REL·|θ_final| + SETTLE_GAIN_ABS
    otherwise (see module doc)."""
    theta_final = ds["theta_final"].values
    return np.where(is_angle(ds)[None, :], ANGLE_TOL_RAD, SETTLE_GAIN_REL * np.abs(theta_final) + SETTLE_GAIN_ABS)


def settle(ds, tol=None):
    """(settle_update, settle_episodes), float arrays over runs; see the module docstring.

    tol: None (defaults above), a scalar, a per-parameter vector, or a (runs × params) array, in
    engine units. Runs that are not kept (diverged, pending) give NaN.
    """
    theta = ds["theta"].values  # (R, U, P)
    theta_final = ds["theta_final"].values  # (R, P)
    R, U, _ = theta.shape
    tol = default_settle_tol(ds) if tol is None else np.broadcast_to(np.asarray(tol, float),
                                                                      theta_final.shape)
    n_updates = ds["n_updates"].values.astype(int)
    rows = np.arange(U)[None, :]
    valid = rows <= n_updates[:, None]  # (R, U)
    with np.errstate(invalid="ignore"):
        inside = np.abs(theta - theta_final[:, None, :]) <= tol[:, None, :]  # NaN → outside
    outside = valid & ~inside.all(axis=2)
    any_outside = outside.any(axis=1)
    last_outside = np.where(any_outside, U - 1 - np.argmax(outside[:, ::-1], axis=1), -1)
    settle_update = (last_outside + 1).astype(float)
    episodes = np.nan_to_num(ds["n_loop_episodes"].values.astype(float), nan=0.0)
    episodes = np.maximum(episodes, 0.0)
    episodes[:, 0] = 0.0
    cum = np.cumsum(episodes, axis=1)
    settle_episodes = cum[np.arange(R), np.clip(last_outside + 1, 0, U - 1)].astype(float)
    bad = ~kept_runs(ds) | ~np.isfinite(theta_final).all(axis=1)
    settle_update[bad] = np.nan
    settle_episodes[bad] = np.nan
    return settle_update, settle_episodes


def _per_run_or(ds, key, default):
    """Per-run float values of a sweep axis / config key, `default` where the config has none."""
    try:
        return io.per_run(ds, key).astype(float)
    except KeyError:
        return np.full(ds.sizes["run"], float(default))


# --------------------------------------------------------------------------------------------
# Per-cell summary (the table `hmco summarize` prints).

class ScenarioTable:
    """What cell_table adds for a scenario: here the generic statistics of a scenario without a
    module (no optimum; return_final and steps). A scenario module's `Table` subclasses it."""

    def __init__(self, ds, level):
        self.ds = ds
        self.level = level
        self.angle = is_angle(ds)

    def optimum(self, cells, C):
        """(optimum name, optimum value, band) per cell and (error, within) per run (None: none)."""
        return np.full(C, "none", dtype=object), np.full(C, np.nan), np.full(C, np.nan), None, None

    def param_entry(self, p, m, mk, kept):
        """Further entries of parameter p's dict in the row of the cell of mask m (kept runs mk)."""
        return {}

    def winding(self, c, mk, row, optimum):
        """The row's winding counts, or None."""
        return None

    def extra(self, c, mk, optimum, optimum_value):
        """The row's last entries."""
        return {"return_final": locate(final_return(self.ds)[mk], self.level),
                "steps": locate(self.ds["n_steps"].values[mk].astype(float), self.level)}


def scenario_table(ds, level=LEVEL) -> ScenarioTable:
    """The ScenarioTable of the file's scenario: its module's Table, else the generic one."""
    return getattr(scenarios.module(io.scenario_kind(ds)), "Table", ScenarioTable)(ds, level)


def cell_table(ds, tol=None, B=2000, seed=0, level=LEVEL):
    """One dict per cell, the numbers of `hmco summarize` (module docstring, summarize.hpp):

    cell, axes {name: value}, runs, status {label: count} (pending included), and
      params {name: {unit, n, mean, median, q1, q3, iqr = (q1, q3), ci_low, ci_high (t), mean_ci,
              median_ci (bootstrap, B resamples, Python only), and what the scenario adds}}
      optimum (the scenario's name of it, or "none"), optimum_value (NaN when none or per run),
      error (locate dict over kept runs), winding (the scenario's counts over kept runs, or None),
      tolerance (the band), within {hits, n, share, low, high} (over kept runs), settle_update /
      settle_episodes ({n, median, q1, q3, iqr = (q1, q3), ...} over kept runs), settle_tolerance
      (the bands used, None for a custom tol); then the scenario's own entries (hmco.scenarios.<kind>),
      or for a scenario without a module return_final and steps (locate dicts over kept runs:
      final_return, n_steps).
    `tol` is passed to `settle`.
    """
    R = ds.sizes["run"]
    cells = io._run_cells(ds) if R else np.zeros(0, dtype=int)
    labels = io.status_labels(ds)
    status = ds["status"].values
    kept = kept_runs(ds)
    su, se = settle(ds, tol)
    table = scenario_table(ds, level)
    angle = table.angle
    names = [str(n) for n in ds["param_name"].values]
    units = [str(u) for u in ds["param_units"].values]
    theta_final = ds["theta_final"].values
    C = io.n_cells(ds)
    optimum, optimum_value, tolerance, run_err, run_hit = table.optimum(cells, C)

    rows = []
    for c in range(C):
        m = cells == c
        mk = m & kept
        row = {
            "cell": c,
            "axes": {a: _py(ds[a].values[c]) for a in io.sweep_axes(ds)},
            "runs": int(m.sum()),
            "status": {labels[k]: int((status[m] == k).sum()) for k in sorted(labels)},
            "params": {},
            "optimum": str(optimum[c]),
            "optimum_value": float(optimum_value[c]),
            "tolerance": float(tolerance[c]),
            "settle_update": _median_iqr(su[mk]),
            "settle_episodes": _median_iqr(se[mk]),
            "settle_tolerance": None if tol is not None else
            {"angle_deg": ANGLE_TOL_DEG, "gain_rel": SETTLE_GAIN_REL, "gain_abs": SETTLE_GAIN_ABS},
        }
        for p, name in enumerate(names):
            x = theta_final[mk, p] * (DEG_PER_RAD if angle[p] else 1.0)
            loc = locate(x, level)
            med = bootstrap_median_ci(x, B=B, seed=seed, level=level)
            entry = {"unit": "deg" if angle[p] else units[p], **loc,
                     "mean_ci": (loc["ci_low"], loc["ci_high"]), "median_ci": med[1:]}
            entry.update(table.param_entry(p, m, mk, kept))
            row["params"][name] = entry
        if optimum[c] != "none":
            e = run_err[mk]
            fin_e = np.isfinite(e)
            hits = int((run_hit[mk] & fin_e).sum())
            n = int(fin_e.sum())
            row["error"] = locate(e, level)
            share = wilson(hits, n, level=level)
            row["within"] = {"hits": hits, "n": n, "share": share[0], "low": share[1], "high": share[2]}
        else:
            row["error"] = locate([], level)
            row["within"] = {"hits": 0, "n": 0, "share": math.nan, "low": math.nan, "high": math.nan}
        row["winding"] = table.winding(c, mk, row, optimum[c])
        row.update(table.extra(c, mk, optimum[c], optimum_value[c]))
        rows.append(row)
    return rows


def _median_iqr(x):
    loc = locate(x)
    return {"median": loc["median"], "iqr": loc["iqr"], "q1": loc["q1"], "q3": loc["q3"], "n": loc["n"]}


def _py(v):
    if isinstance(v, np.generic):
        return v.item()
    return v
