"""Machine–machine claim (duo): with two learners on the seesaw, equal exploration Σ settles fastest
and the gains end near the thesis' (k_p, k_d)."""
from __future__ import annotations

import math

import numpy as np

from .. import stats
from .base import Result, combine
from .seesaw_params import agent_sigma, duo_sigma_pairs, param_index, value_matches


def _fastest_flag(medians, fastest):
    """(flag, sentence): the thesis' pair must be strictly fastest by median settle episodes."""
    if fastest not in medians:
        return False, f"no cell with (Σ_p, Σ_d) = {fastest}"
    finite = {p: v for p, v in medians.items() if math.isfinite(v)}
    if not finite:
        return False, "no pair has a settle time (no kept runs)"
    low = min(finite.values())
    best = [p for p, v in finite.items() if v == low]
    if len(best) == 1:
        return (best[0] == fastest,
                f"median settle episodes are fewest for (Σ_p, Σ_d) = ({best[0][0]:g}, {best[0][1]:g}) "
                f"({low:.4g}; thesis: ({fastest[0]:g}, {fastest[1]:g}))")
    tied = ", ".join(f"({p[0]:g}, {p[1]:g})" for p in best)
    return False, (f"median settle episodes tie at {low:.4g} for (Σ_p, Σ_d) = {tied}: no pair is "
                   f"fastest (thesis: ({fastest[0]:g}, {fastest[1]:g}))")


def rule_duo(files, rule):
    """Per expected (Σ_p, Σ_d): mean final k_p and k_d must match the thesis (value_matches), and the
    `fastest` pair must have strictly the fewest median settle episodes; all flags combined."""
    ds = files[0]
    ip, p_name = param_index(ds, ".kp")
    idd, d_name = param_index(ds, ".kd")
    sp, sd = agent_sigma(ds, p_name), agent_sigma(ds, d_name)
    kept = stats.kept_runs(ds)
    _, se = stats.settle(ds)
    theta = ds["theta_final"].values
    table = [["(Σ_p, Σ_d)", "runs", "settle episodes median [IQR]", f"mean {p_name} (95% CI)",
              f"mean {d_name} (95% CI)", "thesis (k_p, k_d)"]]
    medians = {}
    flags, sentences = [], []
    expected = {tuple(e["sigma"]): e for e in rule["expected"]}
    for pair in duo_sigma_pairs(ds):
        m = np.isclose(sp, pair[0]) & np.isclose(sd, pair[1]) & kept
        fin = se[m][np.isfinite(se[m])]
        med = float(np.median(fin)) if fin.size else math.nan
        medians[pair] = med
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
            sentences.append(f"(Σ_p, Σ_d) = ({pair[0]:g}, {pair[1]:g}): (k_p, k_d) = ({kp[0]:.3g}, {kd[0]:.3g}) "
                             f"vs thesis ({e['kp']:g}, {e['kd']:g})")
    for pair in expected:
        if pair not in medians:
            flags += [False, False]
            sentences.append(f"(Σ_p, Σ_d) = {pair}: no runs in the file")
    flag, sentence = _fastest_flag(medians, tuple(rule["fastest"]))
    flags.append(flag)
    sentences.insert(0, sentence)
    reason = "; ".join(sentences) + "."
    return Result(verdict=combine(flags), reason=reason[0].upper() + reason[1:], table=table)
