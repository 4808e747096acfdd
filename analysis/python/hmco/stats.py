"""Statistics of engine/MODEL.md §5a, computed from the per-update traces of a loaded result file.

`cell_table` is the per-cell table `hmco summarize` prints (analysis/summary/summarize.hpp states
the definitions; both sides implement them with the same floating-point operations in the same
order, and tests/python/test_stats_agree.py requires equal numbers on every golden file):

* Runs: run r belongs to cell r // replicates; `runs` counts every run, pending ones included.
  Every statistic — θ_final, the error, the winding numbers, the share within the band, the settle
  times — is over the *kept* runs (`kept_runs`): the finished runs that did not diverge
  (converged, max_updates, budget; engine/MODEL.md §5a). A diverged run has no final policy (its
  trace stops at its last finite update) and is only counted; pending runs too. No data → NaN.
* Units: a parameter is an angle (`is_angle`) when the study is a joystick and its unit is "rad";
  angles are shown in degrees, x_deg = x_rad · DEG_PER_RAD (DEG_PER_RAD = 180/π).
* `wind_deg(d)`: k = ceil((d − 180)/360), wrap = d − 360k ∈ (−180, 180] — round(d/360) with half
  turns toward −∞ (d = 180 → k = 0, d = −180 → k = −1, d = 540 → k = 1), the one rounding for
  which d = wrap + 360k. `wrap_deg(x)` is its wrap, `winding(theta, beta)` its k. The joystick error
  is d = θ_final,deg − β [deg] with β = scenario.twist_deg (per cell; shifted by a task change, §6.5) for a uniform twist field;
  other fields have no analytic optimum (NaN). Several angle parameters: the run's error / k are
  those of the parameter with the largest |wrap| (the first of equals).
* Seesaw (`seesaw_kd_error`): K_p = k_ph + Σ_agents k_p, kd_other = k_dh + Σ fixed k_d of the agents
  that do not learn k_d, summed human first, then agents in file order; k_d* = 2√(max(K_p, 0)·J) −
  kd_other; error = Σ learned k_d − k_d*; within = |error| ≤ GAIN_TOL_REL·|k_d*|. optimum
  "critical_damping" (K_p fixed: k_d* from the config) or "critical_manifold" (an agent learns k_p).
* Any other scenario (a plugin's; its file needs no code of its own to be read): no optimum and no
  angles, and the generic statistics over the kept runs — `final_return` (return_mean at the run's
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
  SETTLE_GAIN_ABS for any other parameter (seesaw gains), per run. The reference is θ_final (see
  summarize.hpp: the seesaw's k_d does not go to k_d*, the duo has only a manifold).

Bands: ANGLE_TOL_DEG is data/thesis_reference.toml's `tol_deg` (every joystick claim, "§5a
settle/reach tolerance"), repeated here and in analysis/summary/summarize.hpp (kAngleToleranceDeg)
so that neither needs the repository at run time; tests/python/test_stats_agree.py checks all three
agree. GAIN_TOL_REL, SETTLE_GAIN_REL and SETTLE_GAIN_ABS have no claim in that file; they equal
summarize.hpp's kGainToleranceRel, kSettleGainRel and kSettleGainAbs (same test).
"""
from __future__ import annotations

import math

import numpy as np

from . import io

ANGLE_TOL_DEG = 2.0     # the joystick band and settle tolerance [deg] = thesis_reference.toml tol_deg
GAIN_TOL_REL = 0.10     # seesaw "within" band, fraction of |k_d*|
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
    """Per parameter: True for a joystick angle (unit rad in a joystick study)."""
    joystick = io.scenario_kind(ds) == "joystick"
    return np.array([joystick and str(u) == "rad" for u in ds["param_units"].values], dtype=bool)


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


# --------------------------------------------------------------------------------------------
# Joystick: twist and errors.

def _per_run_or(ds, key, default):
    """Per-run float values of a sweep axis / config key, `default` where the config has none."""
    try:
        return io.per_run(ds, key).astype(float)
    except KeyError:
        return np.full(ds.sizes["run"], float(default))


def twist_change_fraction(t, change_update, span):
    """Share of the task change Δβ in force after t policy updates: clamp((t − u + 1)/D, 0, 1)
    (engine/MODEL.md §6.5; the C++ twin is engine/scenarios/joystick/twist_schedule.hpp)."""
    t = np.asarray(t, dtype=float)
    u = np.asarray(change_update, dtype=float)
    d = np.maximum(np.asarray(span, dtype=float), 1.0)
    return np.clip((t - u + 1.0) / d, 0.0, 1.0)


def _twist_change(ds):
    """Per run (Δβ [deg], u, D) of the task change; Δβ = 0 for a stationary task (no such keys)."""
    return (_per_run_or(ds, "scenario.twist_change_deg", 0.0), _per_run_or(ds, "scenario.twist_change_update", 1.0),
            _per_run_or(ds, "scenario.twist_change_span", 1.0))


def joystick_beta_deg(ds, updates=None) -> np.ndarray:
    """Per-run twist β [deg] (scenario.twist_deg, sweep axis first) as the run's final policy faces it:
    shifted by the task change in force after the run's last update (engine/MODEL.md §6.5), or after
    `updates` updates (a number or one per run). Exactly as configured for a stationary task."""
    beta = io.per_run(ds, "scenario.twist_deg").astype(float)
    delta, u, d = _twist_change(ds)
    if not np.any(delta != 0):
        return beta
    t = ds["n_updates"].values if updates is None else updates
    return np.where(delta != 0, beta + delta * twist_change_fraction(t, u, d), beta)


def joystick_beta_traces_deg(ds, runs, updates: int) -> np.ndarray:
    """(len(runs) × updates) β [deg] in force after t = 0 … updates−1 policy updates of each of `runs`
    (engine/MODEL.md §6.5); the config is read once for all of them."""
    runs = np.asarray(runs, dtype=int)
    beta = io.per_run(ds, "scenario.twist_deg").astype(float)[runs][:, None]
    delta, u, d = (a[runs][:, None] for a in _twist_change(ds))
    return beta + delta * twist_change_fraction(np.arange(updates)[None, :], u, d)


def joystick_beta_trace_deg(ds, run: int, updates: int) -> np.ndarray:
    """β [deg] in force after t = 0 … updates−1 policy updates of `run` (engine/MODEL.md §6.5)."""
    return joystick_beta_traces_deg(ds, [run], updates)[0]


def joystick_beta_final_per_cell(ds) -> np.ndarray:
    """Per cell β [deg] after the whole task change (β + Δβ; β for a stationary task)."""
    beta = io.per_cell(ds, "scenario.twist_deg").astype(float)
    try:
        delta = io.per_cell(ds, "scenario.twist_change_deg").astype(float)
    except KeyError:
        return beta
    return np.where(delta != 0, beta + delta, beta)


def joystick_beta_rad(ds) -> np.ndarray:
    """Per-run true twist β [rad] (uniform twist field: scenario.twist_deg)."""
    return np.radians(joystick_beta_deg(ds))


def joystick_uniform_twist(ds) -> np.ndarray:
    """Per run: True where scenario.twist_field is "uniform" (the default), i.e. θ* = β is known."""
    try:
        field = io.per_run(ds, "scenario.twist_field")
    except KeyError:
        return np.ones(ds.sizes["run"], dtype=bool)
    return np.array([str(f) == "uniform" for f in field], dtype=bool)


def _joystick_deviations_deg(ds, params):
    """(runs × len(params)) θ_final[p]·DEG_PER_RAD − β_deg (+ x_final·DEG_PER_RAD with an adapting
    human), NaN where the twist field is not uniform; β, x and the field read once for all params."""
    d = ds["theta_final"].values[:, params] * DEG_PER_RAD - joystick_beta_deg(ds)[:, None]
    if "human_x_final" in ds:  # an adapting human holds x of the compensation (MODEL §6.4): θ + x − β
        x = ds["human_x_final"].values.astype(float)[:, None]
        d = np.where(np.isfinite(x), d + x * DEG_PER_RAD, d)
    return np.where(joystick_uniform_twist(ds)[:, None], d, np.nan)


def joystick_errors(ds, p=0):
    """(wrapped error [deg], winding number k) per run for parameter p against β (every run, whatever
    its status): d = θ_final[p]·DEG_PER_RAD − β_deg (+ x_final·DEG_PER_RAD with an adapting human,
    whose compensation x is part of the correction), (k, wrap) = wind_deg(d). NaN where the twist
    field is not uniform (no analytic optimum)."""
    k, err = wind_deg(_joystick_deviations_deg(ds, [p])[:, 0])
    return err, k


def joystick_run_errors(ds):
    """(wrap [deg], k) per run over the angle parameters: those of the parameter with the largest
    |wrap| (the first of equals; the C++ summary's rule for several angles)."""
    angles = np.flatnonzero(is_angle(ds))
    R = ds.sizes["run"]
    if angles.size == 0:
        return np.full(R, np.nan), np.full(R, np.nan)
    ks, wraps = wind_deg(_joystick_deviations_deg(ds, angles))
    with np.errstate(invalid="ignore"):
        pick = np.argmax(np.abs(wraps), axis=1)
    rows = np.arange(R)
    err, k = wraps[rows, pick], ks[rows, pick]
    bad = ~np.isfinite(wraps).all(axis=1)
    err[bad] = np.nan
    k[bad] = np.nan
    return err, k


# --------------------------------------------------------------------------------------------
# Seesaw: gains and the analytic anchors of engine/MODEL.md §6.2 / §6.3.

def _agents(ds):
    return ds.attrs["config"].get("agents", [])


def seesaw_gains(ds, update=None):
    """Total gains (K_p, K_d), arrays over runs (update=None: θ_final) or (runs × updates) (update="all").

    K = human gain (scenario.human_kp/kd) + every agent's gain; a learned gain "<agent>.kp|kd" comes
    from θ, a fixed one from agents.<name>.init.kp|kd (per run, so sweeps of it are honoured).
    """
    names = [str(n) for n in ds["param_name"].values]
    if update == "all":
        theta = ds["theta"].values
    else:
        theta = ds["theta_final"].values[:, None, :]
    shape = theta.shape[:2]
    total = {}
    for g in ("kp", "kd"):
        t = np.broadcast_to(io.per_run(ds, f"scenario.human_{g}").astype(float)[:, None], shape).copy()
        for a in _agents(ds):
            name = f"{a['name']}.{g}"
            if name in names:
                t = t + theta[:, :, names.index(name)]
            else:
                t = t + io.per_run(ds, f"agents.{a['name']}.init.{g}").astype(float)[:, None]
        total[g] = t if update == "all" else t[:, 0]
    return total["kp"], total["kd"]


def inertia(ds) -> np.ndarray:
    return _per_run_or(ds, "scenario.inertia", 1.0)


def damping_ratio(kp, kd, J):
    """ζ = K_d / (2 sqrt(K_p J)), K_p floored at 1e-9 (engine/MODEL.md §6.2, Eq. 5.13)."""
    return np.asarray(kd, float) / (2 * np.sqrt(np.maximum(np.asarray(kp, float), 1e-9) * J))


def _seesaw_terms(ds):
    """Per run, in the C++ summary's order (human first, then agents in file order, k_p before k_d):
    K_p, the fixed k_d of the agents not learning it plus k_dh, the sum of the learned k_d, and for
    each learning agent its own learned k_d and the k_d of everyone else."""
    names = [str(n) for n in ds["param_name"].values]
    split = [n.partition(".") for n in names]
    theta = ds["theta_final"].values
    kp = _per_run_or(ds, "scenario.human_kp", 0.0)
    kd_other = _per_run_or(ds, "scenario.human_kd", 0.0)
    kd_learned = np.zeros(ds.sizes["run"])
    kd_parts = [("", kd_other)]  # (agent, k_d contribution), human first
    for agent in (str(a) for a in ds["agent_name"].values):
        for gain in ("kp", "kd"):
            idx = [h for h, (a, _, g) in enumerate(split) if a == agent and g == gain]
            learned = theta[:, idx[-1]] if idx else None
            fixed = _per_run_or(ds, f"agents.{agent}.init.{gain}", 0.0)
            if gain == "kp":
                kp = kp + (learned if learned is not None else fixed)
            elif learned is not None:
                kd_learned = kd_learned + learned
                kd_parts.append((agent, learned))
            else:
                kd_other = kd_other + fixed
                kd_parts.append((agent, fixed))
    return kp, kd_other, kd_learned, kd_parts


def seesaw_optimum(ds) -> str:
    """"critical_damping" (an agent learns k_d, none k_p), "critical_manifold" (some agent learns k_p
    too) or "none" (no agent learns k_d)."""
    gains = {str(n).partition(".")[2] for n in ds["param_name"].values}
    if "kd" not in gains:
        return "none"
    return "critical_manifold" if "kp" in gains else "critical_damping"


def seesaw_kd_error(ds):
    """(error, k_d*) per run: error = Σ learned k_d − k_d*, k_d* = 2√(max(K_p, 0)·J) − kd_other
    (module docstring). Every run, whatever its status."""
    kp, kd_other, kd_learned, _ = _seesaw_terms(ds)
    J = _per_run_or(ds, "scenario.inertia", 1.0)
    target = 2.0 * np.sqrt(np.maximum(0.0, kp) * J) - kd_other
    return kd_learned - target, target


def seesaw_cell_kd_star(ds) -> np.ndarray:
    """Per cell: k_d* from the config alone (meaningful when K_p is fixed, optimum critical_damping),
    summed in the same order as seesaw_kd_error so it equals every run's target."""
    C = io.n_cells(ds)

    def cell_or(key, default):
        try:
            return io.per_cell(ds, key).astype(float)
        except KeyError:
            return np.full(C, float(default))

    learns_kd = {str(n).partition(".")[0] for n in ds["param_name"].values if str(n).partition(".")[2] == "kd"}
    kp, kd_other = cell_or("scenario.human_kp", 0.0), cell_or("scenario.human_kd", 0.0)
    for agent in (str(a) for a in ds["agent_name"].values):
        kp = kp + cell_or(f"agents.{agent}.init.kp", 0.0)
        if agent not in learns_kd:
            kd_other = kd_other + cell_or(f"agents.{agent}.init.kd", 0.0)
    return 2.0 * np.sqrt(np.maximum(0.0, kp) * cell_or("scenario.inertia", 1.0)) - kd_other


def critical_kd(ds, agent=None) -> np.ndarray:
    """Per run: the k_d of the learner of k_d that makes the loop critically damped.

    k_d* = 2 sqrt(K_p J) − (K_d of everyone else); with a fixed human and a fixed machine k_p this is
    engine/MODEL.md §6.2's k_d* = 2 sqrt((k_ph + k_pm) J) − k_dh (= 6.3246 for k_ph = 10). For the duo
    (machine 1 learns k_p, machine 2 learns k_d) it is the critical manifold k_d = 2 sqrt(k_p J) at the
    learned k_p.
    With one learner of k_d it equals seesaw_kd_error's k_d* bit for bit.
    """
    names = [str(n) for n in ds["param_name"].values]
    kd_agents = [n.partition(".")[0] for n in names if n.partition(".")[2] == "kd"]
    if agent is None:
        if not kd_agents:
            raise KeyError("no agent learns kd")
        agent = kd_agents[0]
    elif agent not in kd_agents:
        raise KeyError(f"agent {agent} does not learn kd")
    kp, _, _, parts = _seesaw_terms(ds)
    others = np.zeros(ds.sizes["run"])
    first = True
    for who, value in parts:
        if who == agent:
            continue
        others = value.copy() if first else others + value
        first = False
    J = _per_run_or(ds, "scenario.inertia", 1.0)
    return 2.0 * np.sqrt(np.maximum(0.0, kp) * J) - others


def rollout(kp, kd, J=1.0, phi0=0.5, omega0=0.0, dt=1.0 / 60, steps=300):
    """Deterministic seesaw response from (φ0, ω0) with total gains: semi-implicit Euler (MODEL.md §6.2).

    u = −K_p φ − K_d ω;  ω' = ω + Δt·u/J;  φ' = φ + Δt·ω'. Returns (t [s], φ [rad]) of length steps+1.
    """
    phi = np.empty(steps + 1)
    phi[0] = phi0
    w = omega0
    for k in range(steps):
        u = -kp * phi[k] - kd * w
        w = w + dt * u / J
        phi[k + 1] = phi[k] + dt * w
    return np.arange(steps + 1) * dt, phi


def oscillates(phi, rel=0.01) -> bool:
    """True if the response overshoots: φ changes sign and then exceeds rel·|φ0| on the other side."""
    phi = np.asarray(phi, float)
    s = np.sign(phi[0])
    return bool(np.any(-s * phi > rel * abs(phi[0])))


# --------------------------------------------------------------------------------------------
# Per-cell summary (the table `hmco summarize` prints).

def cell_table(ds, tol=None, B=2000, seed=0, level=LEVEL):
    """One dict per cell, the numbers of `hmco summarize` (module docstring, summarize.hpp):

    cell, axes {name: value}, runs, status {label: count} (pending included), and
      params {name: {unit, n, mean, median, q1, q3, iqr = (q1, q3), ci_low, ci_high (t), mean_ci,
              median_ci (bootstrap, B resamples, Python only); joystick angles also error_deg,
              winding {k: count}, within_2deg (p, lo, hi), within_2deg_k0 of that parameter}}
      optimum ("twist", "critical_damping", "critical_manifold", "none"), optimum_value (β [deg] or
      k_d*; NaN when none or per run), error (locate dict over kept runs), winding {"0", "+1", "-1",
      "other": counts over kept runs} (None unless optimum = twist and some run is kept),
      tolerance (the band: degrees or relative), within {hits, n, share, low, high} (over kept
      runs), settle_update / settle_episodes ({n, median, q1, q3,
      iqr = (q1, q3), ...} over kept runs), settle_tolerance (the bands used, None for a custom tol);
      joystick: beta_deg; seesaw: zeta_final (median/IQR over kept runs) and kd_star (k_d* for
      critical damping, else the median of the kept runs' per-run k_d*); any other scenario:
      return_final and steps (locate dicts over kept runs: final_return, n_steps).
    `tol` is passed to `settle`.
    """
    R = ds.sizes["run"]
    cells = io._run_cells(ds) if R else np.zeros(0, dtype=int)
    labels = io.status_labels(ds)
    status = ds["status"].values
    kept = kept_runs(ds)
    su, se = settle(ds, tol)
    kind = io.scenario_kind(ds)
    angle = is_angle(ds)
    names = [str(n) for n in ds["param_name"].values]
    units = [str(u) for u in ds["param_units"].values]
    theta_final = ds["theta_final"].values
    C = io.n_cells(ds)

    optimum = np.full(C, "none", dtype=object)
    optimum_value = np.full(C, np.nan)
    tolerance = np.full(C, np.nan)
    run_err = run_k = None
    if kind == "joystick" and angle.any():
        uniform = joystick_uniform_twist(ds)
        try:
            beta = joystick_beta_deg(ds)
        except KeyError:
            beta = None
        if beta is not None:
            run_err, run_k = joystick_run_errors(ds)
            for c in range(C):
                m = cells == c
                cell_uniform = bool(uniform[m][0]) if m.any() else True
                if cell_uniform:
                    optimum[c] = "twist"
                    optimum_value[c] = float(joystick_beta_final_per_cell(ds)[c])
                    tolerance[c] = ANGLE_TOL_DEG
            run_hit = np.abs(run_err) <= ANGLE_TOL_DEG
    elif kind == "seesaw" and seesaw_optimum(ds) != "none":
        which = seesaw_optimum(ds)
        optimum[:] = which
        tolerance[:] = GAIN_TOL_REL
        run_err, target = seesaw_kd_error(ds)
        run_hit = np.abs(run_err) <= GAIN_TOL_REL * np.abs(target)
        if which == "critical_damping":
            optimum_value[:] = seesaw_cell_kd_star(ds)
    if kind == "seesaw":
        kp, kd = seesaw_gains(ds)
        zeta = damping_ratio(kp, kd, inertia(ds))
        try:
            kd_star_run = critical_kd(ds)
        except KeyError:
            kd_star_run = np.full(R, np.nan)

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
            if kind == "joystick" and angle[p]:
                err, k = joystick_errors(ds, p)
                within = (np.abs(err) <= ANGLE_TOL_DEG) & kept
                judged = int((mk & np.isfinite(err)).sum())
                entry["error_deg"] = _median_iqr(err[mk])
                kk = k[mk]
                entry["winding"] = {int(v): int((kk == v).sum()) for v in np.unique(kk[np.isfinite(kk)])}
                entry["within_2deg"] = wilson(int((within & m).sum()), judged, level=level)
                entry["within_2deg_k0"] = wilson(int((within & m & (k == 0)).sum()), judged, level=level)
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
        if optimum[c] == "twist" and row["within"]["n"] > 0:
            kk = run_k[mk]
            kk = kk[np.isfinite(kk)]
            row["winding"] = {"0": int((kk == 0).sum()), "+1": int((kk == 1).sum()), "-1": int((kk == -1).sum()),
                              "other": int(((kk != 0) & (kk != 1) & (kk != -1)).sum())}
        else:
            row["winding"] = None
        if kind == "joystick":
            try:
                row["beta_deg"] = float(joystick_beta_final_per_cell(ds)[c])
            except KeyError:
                row["beta_deg"] = math.nan
        elif kind != "seesaw":  # a scenario without statistics of its own: the generic ones
            row["return_final"] = locate(final_return(ds)[mk], level)
            row["steps"] = locate(ds["n_steps"].values[mk].astype(float), level)
        else:
            row["zeta_final"] = _median_iqr(zeta[mk])
            if optimum[c] == "critical_damping":
                row["kd_star"] = float(optimum_value[c])
            else:
                ks = _finite(kd_star_run[mk])
                row["kd_star"] = quantile_sorted(np.sort(ks), 0.5)
        rows.append(row)
    return rows


def _median_iqr(x):
    loc = locate(x)
    return {"median": loc["median"], "iqr": loc["iqr"], "q1": loc["q1"], "q3": loc["q3"], "n": loc["n"]}


def _py(v):
    if isinstance(v, np.generic):
        return v.item()
    return v
