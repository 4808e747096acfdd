"""Beyond the thesis (engine/MODEL.md §6.5): a task that changes. After update u the
twist β steps (span D = 1) or drifts over D updates to β + Δβ. Does each step-size schedule follow the
change, and how far off does it end?

Per cell (α schedule × α0 × change update × Δβ × span), over the kept runs: the share of runs whose
final wrapped error wrap(θ_final − β_final) is within tol_deg (Wilson CI), the median final wrapped
error and its IQR across runs, and the late jitter — the median over runs of the standard deviation of
the tracking error wrap(θ_t − β_t) over its last `jitter_updates` updates (what a schedule that keeps
its step size pays in final noise, and a drift's lag). A cell *tracks* when the within-share's CI lies above min_share, *fails* when it lies below,
else it is undecided.

Verdict on the hypothesis of engine/MODEL.md §6.5 ("with the harmonic step size late changes cannot
be followed; constant and power schedules can"), judged at the latest change time of the study:
reproduced when every harmonic cell there fails and, for every (Δβ, span), some constant and some
power cell (some α0) tracks; not reproduced when some harmonic cell there tracks, or neither constant
nor power tracks any; partly otherwise; undecided when the undecided cells could make it either
(resolved against the hypothesis and for it, the verdicts differ). The reason names, per schedule, the change times and sizes it
tracks and fails, and for the harmonic schedule the step budget left after each change time,
α0·(H_T − H_u) = Σ_{t=u+1}^{T} α0/t (T = learning.max_updates): what limits a late change is that
budget, a finite-horizon effect that more updates would close (engine/MODEL.md §6.5)."""
from __future__ import annotations

import numpy as np

from .. import stats
from ..scenarios import joystick
from .base import NOT, PARTLY, REPRODUCED, Result, Verdict, fmt, g, kept_cells, pct, per_cell_or

def late_jitter_deg(ds, mask, updates):
    """Median over the runs of `mask` of the std [deg] of the tracking error wrap(θ_t − β_t) over each
    run's last `updates` rows (β_t: the twist in force after update t)."""
    theta = ds["theta"].values[:, :, 0] * stats.DEG_PER_RAD
    n = ds["n_updates"].values
    runs = np.flatnonzero(mask)
    betas = joystick.joystick_beta_traces_deg(ds, runs, int(n[runs].max()) + 1) if runs.size else None
    out = []
    for i, r in enumerate(runs):
        rows = int(n[r]) + 1
        if rows >= 2:
            first = max(0, rows - updates)
            out.append(np.std(stats.wrap_deg(theta[r, first:rows] - betas[i, first:rows])))
    return float(np.median(out)) if out else float("nan")


def harmonic_budget(alpha0, after_update, max_updates):
    """Σ_{t=u+1}^{T} α0/t: the sum of the harmonic steps α_t = α0/t a run still takes after update u."""
    t = np.arange(int(after_update) + 1, int(max_updates) + 1, dtype=float)
    return float(alpha0 * np.sum(1.0 / t))


def rule_twist_change(files, rule):
    ds = files[0]
    tol = rule.get("tol_deg", 5.0)
    min_share = rule.get("min_share", 0.5)
    jitter_updates = rule.get("jitter_updates", 20)
    err, _ = joystick.joystick_errors(ds)  # against β after each run's last update
    sched = per_cell_or(ds, "learning.alpha_schedule", "harmonic").astype(str)
    alpha0 = per_cell_or(ds, "learning.alpha0", 0.9).astype(float)
    at = per_cell_or(ds, "scenario.twist_change_update", 1.0).astype(float)
    size = per_cell_or(ds, "scenario.twist_change_deg", 0.0).astype(float)
    span = per_cell_or(ds, "scenario.twist_change_span", 1.0).astype(float)
    max_updates = per_cell_or(ds, "learning.max_updates", 100).astype(int)
    table = [["α schedule", "α0", "change after update", "Δβ [deg]", "span [updates]", "runs",
              f"within {g(tol)}° (95% CI)", "median error [deg] (IQR)", f"late jitter [deg] (last {jitter_updates})",
              "tracks?"]]
    outcome = {}
    for c, mask in kept_cells(ds):
        e = err[mask]
        e = e[np.isfinite(e)]
        p, lo, hi = stats.wilson(int((np.abs(e) <= tol).sum()), e.size)
        verdict = "tracks" if lo > min_share else "fails" if hi < min_share else "undecided"
        outcome[c] = verdict
        q1, med, q3 = (np.percentile(e, [25, 50, 75]) if e.size else (np.nan,) * 3)
        table.append([sched[c], fmt(alpha0[c]), fmt(int(at[c])), fmt(size[c]), fmt(int(span[c])), int(e.size),
                      f"{100 * p:.0f}% [{100 * lo:.0f}, {100 * hi:.0f}]" if e.size else "n/a",
                      f"{g(med)} ({g(q3 - q1)})", g(late_jitter_deg(ds, mask, jitter_updates)), verdict])
    cells = list(outcome)
    if not cells or not np.any(size != 0):
        return Result(verdict=PARTLY, reason="the study has no task change (scenario.twist_change_deg = 0)",
                      table=table)
    latest = max(at[c] for c in cells if size[c] != 0)
    late = [c for c in cells if at[c] == latest and size[c] != 0]
    changes = sorted({(size[c], span[c]) for c in late})
    others = [s for s in ("constant", "power") if any(sched[c] == s for c in late)]

    def verdict_of(out):  # out: cell → tracks / fails, every cell decided
        harmonic_late = [out[c] for c in late if sched[c] == "harmonic"]

        def tracks_every_change(name):
            return all(any(out[c] == "tracks" for c in late if sched[c] == name and (size[c], span[c]) == ch)
                       for ch in changes)

        def tracks_any(name):
            return any(out[c] == "tracks" for c in late if sched[c] == name)

        if "tracks" in harmonic_late or (others and not any(tracks_any(s) for s in others)):
            return NOT
        if harmonic_late and all(v == "fails" for v in harmonic_late) and others and all(
                tracks_every_change(s) for s in others):
            return REPRODUCED
        return PARTLY

    # The verdict only rises as a harmonic cell fails or another schedule's cell tracks (monotone), so
    # the undecided cells resolved against the hypothesis give the weakest verdict, resolved for it the
    # strongest.
    def resolved(favour):
        good = lambda c: "fails" if sched[c] == "harmonic" else "tracks"  # noqa: E731
        bad = lambda c: "tracks" if sched[c] == "harmonic" else "fails"  # noqa: E731
        return {c: (v if v != "undecided" else (good(c) if favour else bad(c))) for c, v in outcome.items()}

    verdict = Verdict(verdict_of(resolved(False)), verdict_of(resolved(True)))
    sentences = []
    for s in sorted(set(sched[c] for c in cells)):
        parts = []
        for u in sorted(set(at[c] for c in cells if sched[c] == s and size[c] != 0)):
            group = [c for c in cells if sched[c] == s and at[c] == u and size[c] != 0]
            n_track = sum(outcome[c] == "tracks" for c in group)
            n_fail = sum(outcome[c] == "fails" for c in group)
            n_und = len(group) - n_track - n_fail
            parts.append(f"after update {fmt(int(u))} tracks {n_track}/{len(group)}, fails {n_fail}/{len(group)}"
                         + (f", undecided {n_und}/{len(group)} (CI straddles {pct(min_share)})" if n_und else ""))
        sentences.append(f"{s}: " + ", ".join(parts))
    budgets = sorted({(alpha0[c], at[c], max_updates[c]) for c in cells if sched[c] == "harmonic" and size[c] != 0})
    if budgets:
        sentences.append("harmonic step budget left after the change, α0·(H_T − H_u): " + ", ".join(
            f"{g(harmonic_budget(a, u, t))} (α0 = {fmt(a)}, u = {fmt(int(u))}, T = {fmt(int(t))})" for a, u, t in budgets)
            + " — a late change fails for want of step budget, a finite-horizon effect more updates would close")
    reason = (f"judged at the latest change (after update {fmt(int(latest))}), within {g(tol)}° of the final β; "
              + "; ".join(sentences) + ".")
    return Result(verdict=verdict, reason=reason, table=table)
