"""Seesaw sensitivity claim (seesaw_sensitivity): across the sweep (Σ, initial k_d, exploration,
return), does k_d end at critical damping, ζ = 1?"""
from __future__ import annotations

import math

import numpy as np

from .. import io, stats
from .base import Result, by_threshold, fmt, g, pct


def rule_seesaw_sensitivity(files, rule):
    """A cell is critical when its median final ζ (over kept runs, hmco.summary) is within
    zeta_tol of 1; the share of critical cells decides. The reason names the axis that moves ζ most."""
    ds = files[0]
    s = stats.summary(ds)
    z = s["zeta_final_median"]
    crit = np.abs(z - 1) <= rule["zeta_tol"]
    share = float(crit.mean()) if z.size else math.nan
    v = by_threshold(share, rule["share_reproduced"], rule["share_partly"])
    table = [["cell", "runs", "median ζ_final", "median final k_d", "k_d*"]]
    kd = s["theta_final_median"].isel(param=[str(n).endswith(".kd") for n in s["param_name"].values].index(True))
    axes = io.sweep_axes(ds)
    for c in range(s.sizes["cell"]):
        lab = ", ".join(f"{a}={fmt(s[a].values[c])}" for a in axes)
        table.append([lab, int(s["runs"][c]), g(float(z[c])), g(float(kd[c])), g(float(s["kd_star"][c]))])
    # Which axis moves ζ most: range over its levels of the mean of the cells' median ζ.
    effects = []
    for a in axes:
        by_level = z.groupby(a).mean()
        means = {fmt(x): float(by_level.sel({a: x})) for x in dict.fromkeys(s[a].values.tolist())}  # sweep order
        effects.append((max(means.values()) - min(means.values()), a, means))
    effects.sort(reverse=True)
    reason = (f"{int(crit.sum())} of {z.size} cells ({pct(share)}) end with median ζ within ±{rule['zeta_tol']:g} "
              f"of 1 (median over cells {float(np.nanmedian(z)):.2f}).")
    if effects:
        _, a, means = effects[0]
        reason += (f" ζ depends most on {a} (" + ", ".join(f"{k}: {x:.2f}" for k, x in means.items()) + ").")
    return Result(verdict=v, reason=reason, table=table)
