"""Local-minimum claims: large twists leave θ stuck (joystick_stuck), and the twist sweep that asks
whether walls, the step size or aliasing explain it (twist_sweep).

A run "stuck" in the thesis' sense ends away from every alias β + 360°·k; a run on an alias k ≠ 0
reaches β modulo a turn, which a raw θ plot shows as stuck. Both are counted apart.
"""
from __future__ import annotations

import math

import numpy as np

from .. import io, stats
from .base import NOT, PARTLY, REPRODUCED, Result, ci_pct, fmt, kept_cells, pct, select, worst
from .reach import cell_shares, reach_numbers


def rule_joystick_stuck(files, rule):
    """Every cell must have at least stuck_reproduced of its kept runs away from every alias of β;
    partly if stuck_partly are, or alias_partly sit on an alias (the aliasing the thesis may have seen)."""
    ds = files[0]
    tol = rule["tol_deg"]
    table = [["cell", "runs", "stuck (not within tol of any alias)", "95% CI", "on alias k≠0",
              "within tol, k = 0"]]
    verdicts, sentences = [], []
    for c, m in kept_cells(ds):
        r = reach_numbers(ds, m, tol, True)
        stuck = stats.wilson(r["stuck"], r["n"])
        alias_share = r["alias"] / r["n"] if r["n"] else math.nan
        if stuck[0] >= rule["stuck_reproduced"]:
            v = REPRODUCED
        elif stuck[0] >= rule["stuck_partly"] or alias_share >= rule["alias_partly"]:
            v = PARTLY
        else:
            v = NOT
        verdicts.append(v)
        lab = io.cell_label(ds, c)
        s = (f"{lab + ': ' if lab else ''}β = {r['beta']:g}°: {pct(stuck[0])} of {r['n']} runs end more than "
             f"{tol:g}° from every alias of β (95% CI {ci_pct(*stuck[1:])})")
        if r["stuck"]:
            s += f", median |error| {r['stuck_err']:.0f}°"
        if r["alias"]:
            s += (f"; {r['alias']} reach β only modulo 360° (an alias {' or '.join(map(str, r['alias_turns']))} "
                  "turn away), which a raw θ plot shows as 'stuck'")
        sentences.append(s)
        table.append([lab or "all", r["n"], pct(stuck[0]), ci_pct(*stuck[1:]), r["alias"], r["k0"]])
    return Result(verdict=worst(verdicts), reason=". ".join(sentences) + ".", table=table)


def rule_twist_sweep(files, rule):
    """In the thesis slice the share within tol (mean over cells) must drop from small β to large β by
    drop_reproduced (with at least small_share_min at small β) — the thesis' local minima; the other
    slices (walls, step size, starts) and a wall-free screen say where the drop comes from."""
    ds = files[0]
    tol = rule["tol_deg"]
    within, alias = cell_shares(ds, tol)
    beta = io.per_cell(ds, "scenario.twist_deg").astype(float)
    low, high = beta <= rule["low_max_deg"], beta >= rule["high_min_deg"]

    def mean_over(share, sel):  # over the cells that have a share (no empty-slice warning)
        x = share[sel]
        x = x[np.isfinite(x)]
        return float(np.mean(x)) if x.size else math.nan

    def drop(sel):
        return mean_over(within, sel & low), mean_over(within, sel & high)

    lo_s, hi_s = drop(select(ds, rule["thesis_slice"]))
    d = lo_s - hi_s
    if lo_s >= rule["small_share_min"] and d >= rule["drop_reproduced"]:
        v = REPRODUCED
    elif d >= rule["drop_partly"]:
        v = PARTLY
    else:
        v = NOT
    table = [["slice", f"share within {tol:g}°, β ≤ {rule['low_max_deg']:g}°",
              f"share within {tol:g}°, β ≥ {rule['high_min_deg']:g}°", "on alias k≠0, β ≥ "
              f"{rule['high_min_deg']:g}°"]]
    axes = [a for a in io.sweep_axes(ds) if ds[a].attrs.get("config_key") != "scenario.twist_deg"]
    combos = sorted({tuple(fmt(ds[a].values[c]) for a in axes) for c in range(io.n_cells(ds))})
    for combo in combos:
        sel = np.ones(io.n_cells(ds), bool)
        for a, val in zip(axes, combo):
            sel &= np.array([fmt(x) == val for x in ds[a].values])
        lo_c, hi_c = drop(sel)
        table.append([", ".join(f"{a}={x}" for a, x in zip(axes, combo)), pct(lo_c), pct(hi_c),
                      pct(mean_over(alias, sel & high))])
    desc = ", ".join(f"{k}={v_}" for k, v_ in rule["thesis_slice"].items())
    reason = (f"In the thesis setting ({desc}) {pct(lo_s)} of runs reach β (mod 360°, {tol:g}°) for "
              f"β ≤ {rule['low_max_deg']:g}° and {pct(hi_s)} for β ≥ {rule['high_min_deg']:g}° "
              f"(drop {100 * d:.0f} points).")
    # Attribution hint: the same slice on a wall-free screen.
    other = dict(rule["thesis_slice"])
    if "screen" in other:
        other["screen"] = 1e6
        _, hi2 = drop(select(ds, other))
        if np.isfinite(hi2):
            reason += f" Without walls (screen 10⁶) the large-β share is {pct(hi2)}."
    return Result(verdict=v, reason=reason, table=table)
