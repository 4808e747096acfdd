"""Machine–machine claim (duo): with two learners on the seesaw, equal exploration Σ settles fastest
and the gains end near the thesis' (k_p, k_d). Both are judged by CIs: the gains by the t CI of their
means, "fastest" by the bootstrap CI of each other pair's ratio of median settle episodes."""
from __future__ import annotations

import math

import numpy as np

from .. import stats
from .base import Result, combine, median_ratio_ci
from .seesaw_params import agent_sigma, duo_sigma_pairs, match_words, param_index, value_matches


def _fastest_flag(ds, se, masks, fastest, B):
    """(flag, sentence): the thesis' pair must settle in fewer episodes (median) than every other
    pair, each comparison judged by the bootstrap CI of the ratio of medians other/thesis pair
    (base.median_ratio_ci, paired on common random numbers): True when every CI lies above 1, False
    when some pair's CI lies below 1 (that pair is faster) or the thesis pair has nothing to compare,
    None (undecided) otherwise — pairs whose CIs contain 1 are indistinguishable at this replicate count."""
    p = lambda q: f"({q[0]:g}, {q[1]:g})"  # noqa: E731
    if fastest not in masks:
        return False, f"no cell with (Σ_p, Σ_d) = {fastest}"
    if not np.isfinite(se[masks[fastest]]).any():
        return False, f"the thesis' fastest pair {p(fastest)} has no settle time (no kept runs)"
    slower, faster, same = [], [], []
    for q, m in masks.items():
        if q == fastest or not np.isfinite(se[m]).any():
            continue
        r, lo, hi = median_ratio_ci(ds, se, m, masks[fastest], B=B)
        words = f"{p(q)} {r:.2f} [{lo:.2f}, {hi:.2f}]" if np.isfinite(lo) else f"{p(q)} {r:.2f} (no CI: under 6 runs)"
        (slower if lo > 1 else faster if hi < 1 else same).append(words)
    parts = []
    if slower:
        parts.append("slower than it: " + ", ".join(slower))
    if faster:
        parts.append("faster than it: " + ", ".join(faster))
    if same:
        parts.append("indistinguishable from it at this replicate count (the CI contains 1 or there is none): "
                     + ", ".join(same))
    flag = False if faster else None if same else True
    head = {True: "is fastest", False: "is not fastest", None: "is not shown fastest (undecided)"}[flag]
    return flag, (f"the thesis' pair {p(fastest)} {head} — median settle episodes of each other pair over its, with "
                  f"95% bootstrap CI: " + ("; ".join(parts) or "no other pair to compare"))


def rule_duo(files, rule):
    """Per expected (Σ_p, Σ_d): mean final k_p and k_d must match the thesis (value_matches: the CI
    inside thesis ± rel_tol), and the `fastest` pair must settle in fewer median episodes than every
    other pair by the CI of the ratio (_fastest_flag); all flags combined (undecided ones as far as
    they matter)."""
    ds = files[0]
    ip, p_name = param_index(ds, ".kp")
    idd, d_name = param_index(ds, ".kd")
    sp, sd = agent_sigma(ds, p_name), agent_sigma(ds, d_name)
    kept = stats.kept_runs(ds)
    _, se = stats.settle(ds)
    theta = ds["theta_final"].values
    table = [["(Σ_p, Σ_d)", "runs", "settle episodes median [IQR]", f"mean {p_name} (95% CI)",
              f"mean {d_name} (95% CI)", "thesis (k_p, k_d)"]]
    masks = {}
    flags, sentences = [], []
    expected = {tuple(e["sigma"]): e for e in rule["expected"]}
    for pair in duo_sigma_pairs(ds):
        m = np.isclose(sp, pair[0]) & np.isclose(sd, pair[1]) & kept
        masks[pair] = m
        fin = se[m][np.isfinite(se[m])]
        med = float(np.median(fin)) if fin.size else math.nan
        q = stats.iqr(fin)
        kp = stats.t_mean_ci(theta[m, ip])
        kd = stats.t_mean_ci(theta[m, idd])
        e = expected.get(pair)
        table.append([f"({pair[0]:g}, {pair[1]:g})", int(m.sum()), f"{med:.4g} [{q[0]:.4g}, {q[1]:.4g}]",
                      f"{kp[0]:.3g} [{kp[1]:.3g}, {kp[2]:.3g}]", f"{kd[0]:.3g} [{kd[1]:.3g}, {kd[2]:.3g}]",
                      f"({e['kp']:g}, {e['kd']:g})" if e else ""])
        if e:
            okp, _ = value_matches(theta[m, ip], e["kp"], rule["rel_tol"])
            okd, _ = value_matches(theta[m, idd], e["kd"], rule["rel_tol"])
            flags += [okp, okd]
            sentences.append(f"(Σ_p, Σ_d) = ({pair[0]:g}, {pair[1]:g}): mean k_p {kp[0]:.3g} [{kp[1]:.3g}, {kp[2]:.3g}] "
                             f"{match_words(okp, e['kp'], rule['rel_tol'])}, mean k_d {kd[0]:.3g} "
                             f"[{kd[1]:.3g}, {kd[2]:.3g}] {match_words(okd, e['kd'], rule['rel_tol'])}")
    for pair in expected:
        if pair not in masks:
            flags += [False, False]
            sentences.append(f"(Σ_p, Σ_d) = {pair}: no runs in the file")
    flag, sentence = _fastest_flag(ds, se, masks, tuple(rule["fastest"]), rule.get("B", 2000))
    flags.append(flag)
    sentences.insert(0, sentence)
    reason = "; ".join(sentences) + "."
    return Result(verdict=combine(flags), reason=reason[0].upper() + reason[1:], table=table)
