"""Seesaw sensitivity claim (seesaw_sensitivity): across the sweep (Σ, initial k_d, exploration,
return), does k_d end at critical damping, ζ = 1?"""
from __future__ import annotations

import math

import numpy as np

from .. import io, stats
from .base import NOT, Result, Verdict, bands_text, by_threshold_ci, ci_text, fmt, g, pct


def rule_seesaw_sensitivity(files, rule):
    """A cell is critical when its median final ζ (over kept runs, hmco.summary) is within zeta_tol
    of 1 — judged by the median's order-statistic 95% CI (hmco.intervals.median_ci): critical when the
    whole CI lies inside 1 ± zeta_tol, not critical when it lies wholly outside, else undecided. The
    share of critical cells (of the study's fixed grid, so exact once each cell is decided) decides:
    undecided cells give it a range, and the verdict is decided when the whole range is on one side
    of each threshold. The reason names the axis that moves ζ most."""
    ds = files[0]
    s = stats.summary(ds)
    z = s["zeta_final_median"]
    zlo, zhi = s["zeta_final_median_ci_low"].values, s["zeta_final_median_ci_high"].values
    tol = rule["zeta_tol"]
    with np.errstate(invalid="ignore"):
        crit = (zlo >= 1 - tol) & (zhi <= 1 + tol)
        far = (zhi < 1 - tol) | (zlo > 1 + tol)
    status = np.where(crit, "critical", np.where(far, "not critical", "undecided"))
    C = int(z.size)
    share = float(crit.sum() / C) if C else math.nan
    share_hi = float((C - far.sum()) / C) if C else math.nan
    v = by_threshold_ci(share, share_hi, rule["share_reproduced"], rule["share_partly"]) if C else Verdict(NOT)
    table = [["cell", "runs", "median ζ_final (95% CI)", "median final k_d", "k_d*", f"ζ within 1 ± {tol:g}"]]
    kd = s["theta_final_median"].isel(param=[str(n).endswith(".kd") for n in s["param_name"].values].index(True))
    axes = io.sweep_axes(ds)
    for c in range(s.sizes["cell"]):
        lab = ", ".join(f"{a}={fmt(s[a].values[c])}" for a in axes)
        table.append([lab, int(s["runs"][c]), ci_text(float(z[c]), zlo[c], zhi[c]), g(float(kd[c])),
                      g(float(s["kd_star"][c])), status[c]])
    # Which axis moves ζ most: range over its levels of the mean of the cells' median ζ.
    effects = []
    for a in axes:
        by_level = z.groupby(a).mean()
        means = {fmt(x): float(by_level.sel({a: x})) for x in dict.fromkeys(s[a].values.tolist())}  # sweep order
        effects.append((max(means.values()) - min(means.values()), a, means))
    effects.sort(reverse=True)
    undecided = C - int(crit.sum()) - int(far.sum())
    reason = (f"{int(crit.sum())} of {C} cells end with median ζ surely within ±{tol:g} of 1 (its 95% CI inside), "
              f"{int(far.sum())} surely outside, {undecided} undecided (the CI straddles an edge or, under 6 runs, "
              f"does not exist): the share of critical cells lies in [{pct(share)}, {pct(share_hi)}], "
              f"{bands_text(share, share_hi, rule['share_reproduced'], rule['share_partly'], pct)} "
              f"(≥ {pct(rule['share_reproduced'])} reproduced, ≥ {pct(rule['share_partly'])} partly); "
              f"median over cells {float(np.nanmedian(z)):.2f}.")
    if effects:
        _, a, means = effects[0]
        reason += (f" ζ depends most on {a} (" + ", ".join(f"{k}: {x:.2f}" for k, x in means.items()) + ").")
    return Result(verdict=v, reason=reason, table=table)
