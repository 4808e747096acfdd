"""Statistics of SPEC §5a, computed from the per-update traces of a loaded result file.

Formulas (the C++ `hmco summarize` implements the same definitions):

* `wrap_deg(x)`: x − 360·ceil((x − 180)/360), in (−180, 180].
* `winding(theta, beta)`: k = round((θ − β)/2π) (radians; numpy's round-half-to-even).
* `wilson(k, n, z)`: p̂ = k/n; centre = (k + z²/2)/(n + z²);
  half = z/(n + z²)·sqrt(k(n − k)/n + z²/4); CI = [centre − half, centre + half]. n = 0 → NaN.
* `bootstrap_median_ci(x, B, seed)`: percentile bootstrap — B resamples of x with replacement
  (numpy default_rng(seed)), CI = 2.5% / 97.5% quantiles of the resampled medians; NaNs dropped.
* `t_mean_ci(x, level)`: mean ± t_{n−1, (1+level)/2} · s/√n, s the sample std (ddof = 1).
* `settle(ds, tol)`: per run, with trace rows u = 0..n_updates (row 0 = initial policy) and
  θ_final = theta_final: settle_update u* = the smallest u such that for every u' in u..n_updates,
  max_h |θ[u', h] − θ_final[h]| / tol_h ≤ 1 (rows after n_updates are NaN padding and ignored);
  settle_episodes = Σ n_loop_episodes[u] over u = 1..u* (0 when u* = 0; the episodes of skipped
  loops are not included). Default tol_h: 2° = π/90 rad for a parameter whose unit is rad (joystick
  angles); 0.05·|θ_final[h]| + 0.1 for any other parameter (seesaw gains), per run.
"""
from __future__ import annotations

import math

import numpy as np

from . import io

ANGLE_TOL_RAD = math.radians(2.0)


def wrap_deg(x):
    """Wrap degrees to (−180, 180]."""
    x = np.asarray(x, dtype=float)
    return x - 360.0 * np.ceil((x - 180.0) / 360.0)


def wrap_rad(x):
    """Wrap radians to (−π, π]."""
    x = np.asarray(x, dtype=float)
    return x - 2 * np.pi * np.ceil((x - np.pi) / (2 * np.pi))


def winding(theta_rad, beta_rad):
    """Winding number k = round((θ − β)/2π): which alias β + 2πk the angle θ is nearest."""
    return np.round((np.asarray(theta_rad, float) - np.asarray(beta_rad, float)) / (2 * np.pi))


def wilson(k, n, z=1.96):
    """(p̂, lo, hi): the share k/n with its Wilson score interval."""
    k = float(k)
    n = float(n)
    if n <= 0:
        return (math.nan, math.nan, math.nan)
    z2 = z * z
    centre = (k + z2 / 2) / (n + z2)
    half = z / (n + z2) * math.sqrt(max(k * (n - k) / n, 0.0) + z2 / 4)
    return (k / n, max(0.0, centre - half), min(1.0, centre + half))


def _finite(x):
    x = np.asarray(x, dtype=float).ravel()
    return x[np.isfinite(x)]


def bootstrap_median_ci(x, B=2000, seed=0, level=0.95):
    """(median, lo, hi): the sample median with a percentile-bootstrap CI (B resamples)."""
    x = _finite(x)
    if x.size == 0:
        return (math.nan, math.nan, math.nan)
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, x.size, size=(B, x.size))
    meds = np.median(x[idx], axis=1)
    a = (1 - level) / 2
    return (float(np.median(x)), float(np.quantile(meds, a)), float(np.quantile(meds, 1 - a)))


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


def t_mean_ci(x, level=0.95):
    """(mean, lo, hi): the mean with a Student-t CI; NaN bounds for fewer than 2 values."""
    from scipy import stats as sps

    x = _finite(x)
    if x.size == 0:
        return (math.nan, math.nan, math.nan)
    m = float(x.mean())
    if x.size < 2:
        return (m, math.nan, math.nan)
    half = float(sps.t.ppf((1 + level) / 2, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size))
    return (m, m - half, m + half)


def iqr(x):
    """(q25, q75) of the finite values."""
    x = _finite(x)
    if x.size == 0:
        return (math.nan, math.nan)
    return (float(np.quantile(x, 0.25)), float(np.quantile(x, 0.75)))


def is_angle(ds) -> np.ndarray:
    """Per parameter: True where the unit is rad."""
    return np.array([str(u) == "rad" for u in ds["param_units"].values])


def default_settle_tol(ds) -> np.ndarray:
    """(runs × params) tolerance: 2° for angles, 0.05·|θ_final| + 0.1 otherwise (see module doc)."""
    theta_final = ds["theta_final"].values
    return np.where(is_angle(ds)[None, :], ANGLE_TOL_RAD, 0.05 * np.abs(theta_final) + 0.1)


def settle(ds, tol=None):
    """(settle_update, settle_episodes), float arrays over runs; see the module docstring.

    tol: None (defaults above), a scalar, a per-parameter vector, or a (runs × params) array, in
    engine units. Runs with no finite θ_final give NaN.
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
        rel = np.abs(theta - theta_final[:, None, :]) / tol[:, None, :]
    rel = np.where(np.isnan(rel), np.inf, rel)  # a NaN inside the valid rows counts as outside
    dev = rel.max(axis=2) if theta.shape[2] else np.zeros((R, U))
    outside = valid & (dev > 1.0)
    any_outside = outside.any(axis=1)
    last_outside = np.where(any_outside, U - 1 - np.argmax(outside[:, ::-1], axis=1), -1)
    settle_update = (last_outside + 1).astype(float)
    episodes = np.nan_to_num(ds["n_loop_episodes"].values.astype(float), nan=0.0)
    episodes[:, 0] = 0.0
    cum = np.cumsum(episodes, axis=1)
    settle_episodes = cum[np.arange(R), np.clip(last_outside + 1, 0, U - 1)]
    bad = ~np.isfinite(theta_final).all(axis=1)
    settle_update[bad] = np.nan
    settle_episodes = settle_episodes.astype(float)
    settle_episodes[bad] = np.nan
    return settle_update, settle_episodes


# --------------------------------------------------------------------------------------------
# Joystick: twist and errors.

def joystick_beta_rad(ds) -> np.ndarray:
    """Per-run true twist β [rad] (uniform twist field: scenario.twist_deg)."""
    return np.radians(io.per_run(ds, "scenario.twist_deg").astype(float))


def joystick_errors(ds, p=0):
    """(wrapped error [deg], winding number k) per run for parameter p against β."""
    theta = ds["theta_final"].values[:, p]
    beta = joystick_beta_rad(ds)
    err = wrap_deg(np.degrees(theta - beta))
    return err, winding(theta, beta)


# --------------------------------------------------------------------------------------------
# Seesaw: gains and the analytic anchors of SPEC §6.2 / §6.3.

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
    return io.per_run(ds, "scenario.inertia").astype(float)


def damping_ratio(kp, kd, J):
    """ζ = K_d / (2 sqrt(K_p J)), K_p floored at 1e-9 (SPEC §6.2, Eq. 5.13)."""
    return np.asarray(kd, float) / (2 * np.sqrt(np.maximum(np.asarray(kp, float), 1e-9) * J))


def critical_kd(ds, agent=None) -> np.ndarray:
    """Per run: the k_d of the learner of k_d that makes the loop critically damped.

    k_d* = 2 sqrt(K_p J) − (K_d of everyone else); with a fixed human and a fixed machine k_p this is
    SPEC §6.2's k_d* = 2 sqrt((k_ph + k_pm) J) − k_dh (= 6.3246 for k_ph = 10). For the duo (machine 1
    learns k_p, machine 2 learns k_d) it is the critical manifold k_d = 2 sqrt(k_p J) at the learned k_p.
    """
    names = [str(n) for n in ds["param_name"].values]
    kd_names = [n for n in names if n.endswith(".kd")]
    if agent is None:
        if not kd_names:
            raise KeyError("no agent learns kd")
        name = kd_names[0]
    else:
        name = f"{agent}.kd"
    kp, kd = seesaw_gains(ds)
    own = ds["theta_final"].values[:, names.index(name)]
    return 2 * np.sqrt(np.maximum(kp, 0) * inertia(ds)) - (kd - own)


def rollout(kp, kd, J=1.0, phi0=0.5, omega0=0.0, dt=1.0 / 60, steps=300):
    """Deterministic seesaw response from (φ0, ω0) with total gains: semi-implicit Euler of SPEC §6.2.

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

def cell_table(ds, tol=None, B=2000, seed=0):
    """One dict per cell: sweep values, run count, status counts, per-parameter θ_final statistics
    (mean with t CI, median with bootstrap CI, IQR), joystick wrapped error / winding / share within
    2° (Wilson), seesaw ζ_final and k_d*, settle update and episodes (median, IQR).
    """
    cells = ds["cell"].values.astype(int)
    labels = io.status_labels(ds)
    su, se = settle(ds, tol)
    kind = io.scenario_kind(ds)
    angle = is_angle(ds)
    names = [str(n) for n in ds["param_name"].values]
    theta_final = ds["theta_final"].values
    if kind == "joystick":
        errs, ks = zip(*(joystick_errors(ds, p) for p in range(len(names)))) if names else ((), ())
    else:
        kp, kd = seesaw_gains(ds)
        zeta = damping_ratio(kp, kd, inertia(ds))
        try:
            kd_star = critical_kd(ds)
        except KeyError:
            kd_star = np.full(len(cells), np.nan)
    rows = []
    for c in range(io.n_cells(ds)):
        m = cells == c
        status = ds["status"].values[m]
        row = {
            "cell": c,
            "axes": {a: _py(ds[a].values[c]) for a in io.sweep_axes(ds)},
            "runs": int(m.sum()),
            "status": {labels[k]: int((status == k).sum()) for k in sorted(labels) if k >= 0},
            "params": {},
            "settle_update": _median_iqr(su[m]),
            "settle_episodes": _median_iqr(se[m]),
        }
        for p, name in enumerate(names):
            x = theta_final[m, p]
            scale = 180 / np.pi if angle[p] else 1.0
            q25, q75 = iqr(x * scale)
            mean = t_mean_ci(x * scale)
            med = bootstrap_median_ci(x * scale, B=B, seed=seed)
            entry = {"unit": "deg" if angle[p] else str(ds["param_units"].values[p]),
                     "mean": mean[0], "mean_ci": mean[1:], "median": med[0], "median_ci": med[1:],
                     "iqr": (q25, q75)}
            if kind == "joystick":
                err, k = errs[p][m], ks[p][m]
                fin = np.isfinite(err)
                within = np.abs(err) <= 2.0
                entry["error_deg"] = _median_iqr(err)
                entry["winding"] = {int(v): int((k == v).sum()) for v in np.unique(k[np.isfinite(k)])}
                entry["within_2deg"] = wilson(int(within.sum()), int(fin.sum()))
                entry["within_2deg_k0"] = wilson(int((within & (k == 0)).sum()), int(fin.sum()))
            rows_p = entry
            row["params"][name] = rows_p
        if kind == "joystick":
            row["beta_deg"] = float(np.degrees(joystick_beta_rad(ds)[m][0])) if m.any() else math.nan
        else:
            row["zeta_final"] = _median_iqr(zeta[m])
            row["kd_star"] = float(np.nanmedian(kd_star[m])) if m.any() else math.nan
        rows.append(row)
    return rows


def _median_iqr(x):
    x = _finite(x)
    if x.size == 0:
        return {"median": math.nan, "iqr": (math.nan, math.nan), "n": 0}
    return {"median": float(np.median(x)), "iqr": iqr(x), "n": int(x.size)}


def _py(v):
    if isinstance(v, np.generic):
        return v.item()
    return v
