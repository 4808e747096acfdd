"""Seesaw sensitivity claim (seesaw_sensitivity): across the sweep (Σ, initial k_d, exploration,
return), does k_d end at critical damping, ζ = 1?"""
from __future__ import annotations

import math

import numpy as np

from .. import io, stats
from .base import Result, by_threshold, fmt, g, pct


def rule_seesaw_sensitivity(files, rule):
    """A cell is critical when its median final ζ (over kept runs, stats.cell_table) is within
    zeta_tol of 1; the share of critical cells decides. The reason names the axis that moves ζ most."""
    ds = files[0]
    rows = stats.cell_table(ds, B=200)
    z = np.array([r["zeta_final"]["median"] for r in rows])
    crit = np.abs(z - 1) <= rule["zeta_tol"]
    share = float(np.mean(crit)) if len(z) else math.nan
    v = by_threshold(share, rule["share_reproduced"], rule["share_partly"])
    table = [["cell", "runs", "median ζ_final", "median final k_d", "k_d*"]]
    names = [str(n) for n in ds["param_name"].values]
    kd_name = [n for n in names if n.endswith(".kd")][0]
    for r in rows:
        lab = ", ".join(f"{a}={fmt(x)}" for a, x in r["axes"].items())
        table.append([lab, r["runs"], g(r["zeta_final"]["median"]), g(r["params"][kd_name]["median"]),
                      g(r["kd_star"])])
    # Which axis moves ζ most: range of the per-level mean of median ζ.
    effects = []
    for a in io.sweep_axes(ds):
        levels = {}
        for r, zz in zip(rows, z):
            levels.setdefault(fmt(r["axes"][a]), []).append(zz)
        means = {k: float(np.nanmean(v_)) for k, v_ in levels.items()}
        effects.append((max(means.values()) - min(means.values()), a, means))
    effects.sort(reverse=True)
    reason = (f"{int(crit.sum())} of {len(z)} cells ({pct(share)}) end with median ζ within ±{rule['zeta_tol']:g} "
              f"of 1 (median over cells {np.nanmedian(z):.2f}).")
    if effects:
        _, a, means = effects[0]
        reason += (f" ζ depends most on {a} (" + ", ".join(f"{k}: {x:.2f}" for k, x in means.items()) + ").")
    return Result(verdict=v, reason=reason, table=table)
