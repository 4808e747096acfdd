"""Beyond the thesis (engine/MODEL.md §6.4): a joystick human who adapts to the
twist by the two-state model (Smith et al. 2006) next to the learning machine. The optimum is the set
θ + x = β + 2πk; the rule asks, per cell, over the kept runs:

* reach: the share of runs whose final wrapped error wrap(θ_final + x_final − β) is within tol_deg
  (Wilson CI);
* who carries the compensation: the median x/β after updates 1, 10, 50, 100 (bootstrap CI);
* the end: the median share held by the human, x_final/β, and by the machine, (θ_final − 360°k)/β
  with k the winding of θ + x − β (bootstrap CIs);
* speed: settle episodes, the episodes until |wrap(θ + x − β)| ≤ tol_deg holds for every later row;
  a run that never gets there counts with all its episodes (a lower bound, so "slower" is safe). A
  co-adapting cell is compared, run by run (paired streams), with the machine alone (the cell with
  human.adapt = "none" and the same α0) and with the human alone (the cell whose machine is frozen,
  recognised from the data: θ never leaves its initial value, with the same human): the median paired
  difference of settle episodes with its order-statistic CI (none under 6 pairs), faster when it
  lies below 0, slower above, else undecided.

Verdict on the claim "co-adaptation reaches β": reproduced when in every co-adapting cell (adapting
human, learning machine) the within-share's CI lies above min_share; not reproduced when it lies
below in every such cell; partly when it lies above in some and below in others; undecided when a CI
straddles min_share and its side would change that. The answers to the other questions are in the reason and
the table."""
from __future__ import annotations

import numpy as np

from .. import io, stats
from .base import NOT, PARTLY, REPRODUCED, Result, Verdict, fmt, g, kept_cells, median_and_ci, per_cell_or, unanimous

_HUMAN_KEYS = ("human.adapt", "human.retention_fast", "human.rate_fast", "human.retention_slow", "human.rate_slow",
               "human.x0_deg")


def human_x(ds):
    """(runs × update) the human's compensation x [rad] (hmco.load's human_x, engine/MODEL.md §6.4); 0
    for a fixed human; NaN after n_updates."""
    x = ds["human_x"].values.astype(float)
    fixed = ~np.isfinite(x).any(axis=1)
    x[fixed] = 0.0
    rows = np.arange(x.shape[1])[None, :]
    x[rows > ds["n_updates"].values[:, None]] = np.nan
    return x


def errors_deg(ds):
    """(runs × update) wrap(θ + x − β) [deg], and the per-run β [deg]."""
    beta = io.per_run(ds, "scenario.twist_deg").astype(float)
    total = (ds["theta"].values[:, :, 0] + human_x(ds)) * stats.DEG_PER_RAD
    return stats.wrap_deg(total - beta[:, None]), beta


def settle_episodes(ds, tol):
    """Per run: episodes until |wrap(θ + x − β)| ≤ tol for every later row; never: all its episodes."""
    err, _ = errors_deg(ds)
    n = ds["n_updates"].values.astype(int)
    R, U = err.shape
    valid = np.arange(U)[None, :] <= n[:, None]
    with np.errstate(invalid="ignore"):
        outside = valid & ~(np.abs(err) <= tol)
    last = np.where(outside.any(axis=1), U - 1 - np.argmax(outside[:, ::-1], axis=1), -1)
    eps = np.maximum(np.nan_to_num(ds["n_loop_episodes"].values.astype(float), nan=0.0), 0.0)
    eps[:, 0] = 0.0
    cum = np.cumsum(eps, axis=1)
    out = cum[np.arange(R), np.clip(last + 1, 0, U - 1)]
    never = last >= n
    out[never] = cum[np.arange(R), np.clip(n, 0, U - 1)][never]
    return out, never


def _frozen_cells(ds):
    theta = ds["theta"].values[:, :, 0]
    cells = ds["cell"].values.astype(int)
    same = np.all((theta == theta[:, :1]) | ~np.isfinite(theta), axis=1)
    return np.array([bool(same[cells == c].all()) for c in range(io.n_cells(ds))])


def _paired_diff(ds, a, b, settle):
    """Median paired difference settle[a] − settle[b] over replicates kept in both, with its
    order-statistic CI (base.median_and_ci; none under 6 pairs, then the comparison is undecided)."""
    rep, cells, kept = ds["replicate"].values, ds["cell"].values.astype(int), stats.kept_runs(ds)
    ia = {int(r): i for i, r in enumerate(rep) if cells[i] == a and kept[i]}
    ib = {int(r): i for i, r in enumerate(rep) if cells[i] == b and kept[i]}
    d = np.array([settle[ia[r]] - settle[ib[r]] for r in sorted(set(ia) & set(ib))])
    return median_and_ci(d)


def _speed_word(ci):
    return "faster" if ci[2] < 0 else "slower" if ci[1] > 0 else "undecided"


def rule_adapting_human(files, rule):
    ds = files[0]
    B, tol, min_share = rule.get("B", 2000), rule.get("tol_deg", 2.0), rule.get("min_share", 0.8)
    at_updates = rule.get("updates", [1, 10, 50, 100])
    err, beta = errors_deg(ds)
    x_deg = human_x(ds) * stats.DEG_PER_RAD
    n = ds["n_updates"].values.astype(int)
    R = err.shape[0]
    final_err = err[np.arange(R), n]
    x_final = x_deg[np.arange(R), n]
    theta_final = ds["theta_final"].values[:, 0] * stats.DEG_PER_RAD
    k = np.round((theta_final + x_final - beta - final_err) / 360.0)
    machine_share = (theta_final - 360.0 * k) / beta
    human_share = x_final / beta
    settle, never = settle_episodes(ds, tol)
    adapt = per_cell_or(ds, "human.adapt", "none").astype(str)
    frozen = _frozen_cells(ds)
    alpha0 = per_cell_or(ds, "learning.alpha0", np.nan)
    human_of = [tuple(str(v) for v in vals) for vals in zip(*[per_cell_or(ds, key, "") for key in _HUMAN_KEYS])]
    axes = io.sweep_axes(ds)
    label = lambda c: ", ".join(f"{a} = {fmt(ds[a].values[c])}" for a in axes) or "all runs"  # noqa: E731
    ci = lambda m: f"{g(m[0])} [{g(m[1])}, {g(m[2])}]"  # noqa: E731
    table = [["cell", "runs", f"within {g(tol)}° (95% CI)"] + [f"x/β after update {u} (95% CI)" for u in at_updates]
             + ["human x/β final (95% CI)", "machine θ/β final (95% CI)", "settle episodes (median; never)",
                "vs machine alone: Δ settle episodes (95% CI)", "vs human alone: Δ settle episodes (95% CI)"]]
    verdicts, sentences = [], []
    for c, mask in kept_cells(ds):
        e = final_err[mask]
        e = e[np.isfinite(e)]
        p, lo, hi = stats.wilson(int((np.abs(e) <= tol).sum()), e.size)
        carry = []
        for u in at_updates:
            carry.append(ci(stats.bootstrap_median_ci(x_deg[mask, u] / beta[mask], B=B)) if u < x_deg.shape[1]
                         else "n/a")
        hs, ms = stats.bootstrap_median_ci(human_share[mask], B=B), stats.bootstrap_median_ci(machine_share[mask], B=B)
        vs_m = vs_h = "—"
        coadapt = adapt[c] != "none" and not frozen[c]
        if coadapt:
            machine_alone = [d for d in range(io.n_cells(ds)) if adapt[d] == "none" and not frozen[d]
                             and alpha0[d] == alpha0[c]]
            human_alone = [d for d in range(io.n_cells(ds)) if frozen[d] and human_of[d] == human_of[c]]
            words = []
            for partners, who in ((machine_alone, "the machine alone"), (human_alone, "the human alone")):
                if not partners:
                    continue
                dci = _paired_diff(ds, c, partners[0], settle)
                words.append(f"{_speed_word(dci)} than {who} (Δ = {g(dci[0])} episodes, CI [{g(dci[1])}, {g(dci[2])}])")
                if who == "the machine alone":
                    vs_m = ci(dci)
                else:
                    vs_h = ci(dci)
            reached = lo > min_share
            v = Verdict(REPRODUCED) if reached else Verdict(NOT) if hi < min_share else Verdict(NOT, REPRODUCED)
            verdicts.append(v)
            how = ("reaches" if reached else "does not reach" if hi < min_share
                   else f"may or may not reach (the CI straddles {100 * min_share:.0f}%)")
            sentences.append(f"{label(c)}: θ + x {how} β "
                             f"({100 * p:.0f}% within {g(tol)}°, CI [{100 * lo:.0f}, {100 * hi:.0f}]); x/β "
                             + " → ".join(s.split(" ")[0] for s in carry) + f" at updates {at_updates}; "
                             f"at the end the human holds {g(hs[0])} and the machine {g(ms[0])} of β; "
                             + "; ".join(words))
        table.append([label(c), int(mask.sum()), f"{100 * p:.0f}% [{100 * lo:.0f}, {100 * hi:.0f}]" if e.size else "n/a"]
                     + carry + [ci(hs), ci(ms), f"{g(float(np.median(settle[mask])))}; {int(never[mask].sum())}",
                                vs_m, vs_h])
    verdict = unanimous(verdicts) if verdicts else PARTLY
    return Result(verdict=verdict, reason="; ".join(sentences) + ".", table=table)
