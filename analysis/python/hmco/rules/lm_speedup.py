"""Update-rule claim (lm_speedup): the thesis' LM update settles 3.20× faster than SGA (§6.3.1),
compared per twist β at each rule's best step size α0."""
from __future__ import annotations

import numpy as np

from .. import io, stats
from .base import NOT, PARTLY, REPRODUCED, Result, g, pct, unanimous
from .reach import cell_shares


def best_alpha(ds, rule, update, beta_sel, settle_episodes):
    """(cell, median settle episodes) of the α0 with fewest median settle episodes among the cells of
    `update` in beta_sel that reach β in at least min_share of their kept runs; None if none does.
    Comparing at each rule's own best α0 keeps a badly chosen step size from deciding the claim."""
    within, _ = cell_shares(ds, rule["tol_deg"])
    upd = io.per_cell(ds, "learning.update").astype(str)
    cells = ds["cell"].values.astype(int)
    best = None
    for c in np.flatnonzero(beta_sel & (upd == update)):
        if not within[c] >= rule["min_share"]:  # NaN (no kept run) does not qualify
            continue
        med = float(np.nanmedian(settle_episodes[cells == c]))
        if best is None or med < best[1]:
            best = (int(c), med)
    return best


def _ratio(ds, rule, se, a_runs, b_runs):
    """Bootstrap ratio of median settle episodes, paired by replicate on common random numbers."""
    if str(ds.attrs.get("streams", "")) == "paired":
        rep = ds["replicate"].values
        xa = dict(zip(rep[a_runs], se[a_runs]))
        xb = dict(zip(rep[b_runs], se[b_runs]))
        common = sorted(set(xa) & set(xb))
        return stats.bootstrap_ratio_of_medians_ci([xa[r] for r in common], [xb[r] for r in common],
                                                   B=rule.get("B", 2000), paired=True)
    return stats.bootstrap_ratio_of_medians_ci(se[a_runs], se[b_runs], B=rule.get("B", 2000))


def ratio_verdict(r, lo, hi, rule):
    """The thesis ratio inside the CI or within rel_tol of r → reproduced; a CI above 1 → partly."""
    t = rule["thesis_ratio"]
    if (lo <= t <= hi) or abs(r - t) <= rule["rel_tol"] * t:
        return REPRODUCED
    return PARTLY if lo > 1 else NOT


def rule_lm_speedup(files, rule):
    """Per β: the slower/faster ratio of median settle episodes at each rule's best α0 must contain
    thesis_ratio in its CI (or be within rel_tol of it); partly if the faster rule is faster at all."""
    ds = files[0]
    _, se = stats.settle(ds)  # NaN for runs that are not kept
    kept = stats.kept_runs(ds)
    cells = ds["cell"].values.astype(int)
    beta = io.per_cell(ds, "scenario.twist_deg").astype(float)
    alpha = io.per_cell(ds, "learning.alpha0").astype(float)
    table = [["β [deg]", f"best α0 {rule['slower']}", f"best α0 {rule['faster']}",
              f"median settle episodes {rule['slower']} / {rule['faster']}", "ratio (95% CI)", "thesis"]]
    verdicts, sentences = [], []
    for b in sorted(set(beta)):
        sel = np.isclose(beta, b)
        slow = best_alpha(ds, rule, rule["slower"], sel, se)
        fast = best_alpha(ds, rule, rule["faster"], sel, se)
        if slow is None or fast is None:
            verdicts.append(NOT)
            who = rule["slower"] if slow is None else rule["faster"]
            sentences.append(f"β = {b:g}°: no α0 of {who} reaches β in ≥ {pct(rule['min_share'])} of runs")
            table.append([g(b), "none" if slow is None else g(alpha[slow[0]]),
                          "none" if fast is None else g(alpha[fast[0]]), "n/a", "n/a", g(rule["thesis_ratio"])])
            continue
        r, lo, hi = _ratio(ds, rule, se, (cells == slow[0]) & kept, (cells == fast[0]) & kept)
        t = rule["thesis_ratio"]
        verdicts.append(ratio_verdict(r, lo, hi, rule))
        sentences.append(f"β = {b:g}°: {rule['slower']}/{rule['faster']} settle-episode ratio {r:.2f} "
                         f"(95% CI [{lo:.2f}, {hi:.2f}]) at best α0 {alpha[slow[0]]:g} / {alpha[fast[0]]:g}")
        table.append([g(b), g(alpha[slow[0]]), g(alpha[fast[0]]), f"{slow[1]:.4g} / {fast[1]:.4g}",
                      f"{r:.2f} [{lo:.2f}, {hi:.2f}]", g(t)])
    return Result(verdict=unanimous(verdicts), reason="; ".join(sentences) + f" (thesis {rule['thesis_ratio']:g}).",
                  table=table)
