"""Update-rule claim (lm_speedup): the thesis' LM update settles 3.20× faster than SGA (§6.3.1),
compared per twist β at each rule's best step size α0."""
from __future__ import annotations

import numpy as np

from .. import io, stats
from .base import NOT, PARTLY, REPRODUCED, Result, Verdict, g, median_ratio_ci, over_ci, pct, unanimous
from .reach import cell_wilson


def best_alpha(ds, rule, update, beta_sel, settle_episodes):
    """(cell, median settle episodes, undecided cells) of the α0 with fewest median settle episodes
    among the cells of `update` in beta_sel whose Wilson CI of the share reaching β lies wholly at or
    above min_share; cell None if none does. `undecided` lists the cells whose CI straddles
    min_share: with no qualifying cell they leave the choice (and so the comparison) undecided.
    Comparing at each rule's own best α0 keeps a badly chosen step size from deciding the claim."""
    shares = cell_wilson(ds, rule["tol_deg"])
    upd = io.per_cell(ds, "learning.update").astype(str)
    cells = ds["cell"].values.astype(int)
    best, undecided = None, []
    for c in np.flatnonzero(beta_sel & (upd == update)):
        _, lo, hi = shares[c]
        if not lo >= rule["min_share"]:  # NaN (no kept run) does not qualify
            if hi >= rule["min_share"]:
                undecided.append(int(c))
            continue
        med = float(np.nanmedian(settle_episodes[cells == c]))
        if best is None or med < best[1]:
            best = (int(c), med)
    return (None, None, undecided) if best is None else (*best, undecided)


def _ratio(ds, rule, se, a_runs, b_runs):
    """Bootstrap ratio of median settle episodes (base.median_ratio_ci)."""
    return median_ratio_ci(ds, se, a_runs, b_runs, B=rule.get("B", 2000))


def ratio_judge(x, rule):
    """The verdict of a ratio value x (slower/faster): within rel_tol of thesis_ratio → reproduced; the
    faster rule faster (x > 1) but not by that much → partly; not faster (x ≤ 1) → not reproduced."""
    t = rule["thesis_ratio"]
    return REPRODUCED if abs(x - t) <= rule["rel_tol"] * t else PARTLY if x > 1 else NOT


def ratio_verdict(r, lo, hi, rule):
    """(Verdict, words): ratio_judge over the whole bootstrap CI [lo, hi] of the ratio — decided only
    when every ratio in the CI gets the same verdict. A CI containing 1 cannot rank the two rules."""
    t, tol = rule["thesis_ratio"], rule["rel_tol"]
    band = (t * (1 - tol), t * (1 + tol))
    v = over_ci(lo, hi, lambda x: ratio_judge(x, rule), (1.0, *band))
    if not (np.isfinite(lo) and np.isfinite(hi)):
        words = "no CI (a median's 95% CI needs 6 runs in each cell)"
    elif lo <= 1 <= hi:
        words = (f"the CI contains 1: {rule['faster']} and {rule['slower']} are indistinguishable at this "
                 "replicate count")
    elif hi < 1:
        words = f"the CI lies below 1: {rule['slower']} is faster"
    elif band[0] <= lo and hi <= band[1]:
        words = f"the CI lies inside {g(t)} ± {pct(tol)} [{band[0]:.2f}, {band[1]:.2f}]"
    elif v == PARTLY:
        words = f"the CI lies above 1 and outside {g(t)} ± {pct(tol)} [{band[0]:.2f}, {band[1]:.2f}]"
    else:
        words = f"the CI straddles an edge of {g(t)} ± {pct(tol)} [{band[0]:.2f}, {band[1]:.2f}]"
    return v, words


def _no_best(rule, slow, fast, sel_beta):
    """(Verdict, sentence) of a β where a rule has no qualifying α0."""
    who = [(name, und) for name, (c, _, und) in ((rule["slower"], slow), (rule["faster"], fast)) if c is None]
    if any(und for _, und in who):
        names = ", ".join(name for name, und in who if und)
        return (Verdict(NOT, REPRODUCED),
                f"β = {sel_beta:g}°: no α0 of {names} surely reaches β in ≥ {pct(rule['min_share'])} of runs (the "
                "Wilson CI of the best candidates straddles it): undecided")
    return (Verdict(NOT), f"β = {sel_beta:g}°: no α0 of {who[0][0]} reaches β in ≥ {pct(rule['min_share'])} of runs "
                          "(every Wilson CI lies below): not reproduced")


def rule_lm_speedup(files, rule):
    """Per β: the slower/faster ratio of median settle episodes at each rule's best α0 (best_alpha),
    judged by its bootstrap CI (ratio_verdict): inside thesis_ratio ± rel_tol → reproduced, above 1
    and outside it → partly, below 1 → not reproduced, else undecided. Over β: unanimous."""
    ds = files[0]
    _, se = stats.settle(ds)  # NaN for runs that are not kept
    kept = stats.kept_runs(ds)
    cells = ds["cell"].values.astype(int)
    beta = io.per_cell(ds, "scenario.twist_deg").astype(float)
    alpha = io.per_cell(ds, "learning.alpha0").astype(float)
    table = [["β [deg]", f"best α0 {rule['slower']}", f"best α0 {rule['faster']}",
              f"median settle episodes {rule['slower']} / {rule['faster']}", "ratio (95% CI)", "thesis", "verdict"]]
    verdicts, sentences = [], []
    for b in sorted(set(beta)):
        sel = np.isclose(beta, b)
        slow = best_alpha(ds, rule, rule["slower"], sel, se)
        fast = best_alpha(ds, rule, rule["faster"], sel, se)
        if slow[0] is None or fast[0] is None:
            v, sentence = _no_best(rule, slow, fast, b)
            verdicts.append(v)
            sentences.append(sentence)
            table.append([g(b), "none" if slow[0] is None else g(alpha[slow[0]]),
                          "none" if fast[0] is None else g(alpha[fast[0]]), "n/a", "n/a", g(rule["thesis_ratio"]), v])
            continue
        a_runs, b_runs = (cells == slow[0]) & kept, (cells == fast[0]) & kept
        r, lo, hi = _ratio(ds, rule, se, a_runs, b_runs)
        v, words = ratio_verdict(r, lo, hi, rule)
        verdicts.append(v)
        sentences.append(f"β = {b:g}°: {rule['slower']}/{rule['faster']} settle-episode ratio {r:.2f} "
                         f"(95% CI [{lo:.2f}, {hi:.2f}], {int(a_runs.sum())} / {int(b_runs.sum())} runs) at best α0 "
                         f"{alpha[slow[0]]:g} / {alpha[fast[0]]:g}: {words}: {v}")
        table.append([g(b), g(alpha[slow[0]]), g(alpha[fast[0]]), f"{slow[1]:.4g} / {fast[1]:.4g}",
                      f"{r:.2f} [{lo:.2f}, {hi:.2f}]", g(rule["thesis_ratio"]), v])
    return Result(verdict=unanimous(verdicts), reason="; ".join(sentences) + f" (thesis {rule['thesis_ratio']:g}).",
                  table=table)
