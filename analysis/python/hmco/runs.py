"""Per-run statistics of engine/MODEL.md §5a: which runs count, the bands, settle times.

* Kept runs (`kept_runs`): the finished runs that did not diverge (converged, max_updates, budget).
  Every statistic of a cell is over them; a diverged run has no final policy (its trace stops at its
  last finite update) and is only counted; pending runs too.
* Angles: the module hmco.scenarios.<kind> of the file's scenario.kind may say that its "rad"
  parameters are angles (`ANGLES`; `is_angle`), shown in degrees (hmco.angles).
* `final_return`: return_mean at the run's last update n_updates (NaN without updates) — with the
  run's environment steps n_steps the statistics of a scenario without a module.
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

import numpy as np

from . import io, scenarios
from .angles import DEG_PER_RAD

ANGLE_TOL_DEG = 2.0     # the band of a twist and settle tolerance of an angle [deg] = thesis_reference.toml tol_deg
GAIN_TOL_REL = 0.10     # the "within" band of critical damping, fraction of |k_d*|
SETTLE_GAIN_REL = 0.05  # settle tolerance of a gain: SETTLE_GAIN_REL·|θ_final| + SETTLE_GAIN_ABS
SETTLE_GAIN_ABS = 0.1
ANGLE_TOL_RAD = ANGLE_TOL_DEG / DEG_PER_RAD
KEPT_LABELS = ("converged", "max_updates", "budget")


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


def per_run_or(ds, key, default):
    """Per-run float values of a sweep axis / config key, `default` where the config has none."""
    try:
        return io.per_run(ds, key).astype(float)
    except KeyError:
        return np.full(ds.sizes["run"], float(default))
