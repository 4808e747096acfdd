"""Local-minimum claims: large twists leave θ stuck (joystick_stuck), and the twist sweep that asks
whether walls, the step size or aliasing explain it (twist_sweep).

A run "stuck" in the thesis' sense ends away from every alias β + 360°·k; a run on an alias k ≠ 0
reaches β modulo a turn, which a raw θ plot shows as stuck. Both are counted apart.
"""
from __future__ import annotations

import math

import numpy as np

from .. import io, stats
from .base import (DECIDED, NOT, PARTLY, REPRODUCED, Result, Verdict, bands_text, by_threshold_ci, ci_pct, fmt,
                   kept_cells, over_ci, pct, select, share_ci, span, worst)
from .reach import cell_counts, cell_shares, reach_numbers


def rule_joystick_stuck(files, rule):
    """Every cell must have at least stuck_reproduced of its kept runs away from every alias of β;
    partly if stuck_partly are, or alias_partly sit on an alias (the aliasing the thesis may have seen).
    Both shares are judged by their Wilson CIs: a CI straddling a threshold leaves the cell undecided
    where the side would change its verdict."""
    ds = files[0]
    tol = rule["tol_deg"]
    table = [["cell", "runs", "stuck (not within tol of any alias)", "95% CI", "on alias k≠0",
              "within tol, k = 0", "verdict"]]
    verdicts, sentences = [], []
    for c, m in kept_cells(ds):
        r = reach_numbers(ds, m, tol, True)
        stuck = stats.wilson(r["stuck"], r["n"])
        alias = stats.wilson(r["alias"], r["n"])
        if r["n"] == 0:
            v = Verdict(NOT)
        else:  # max(stuck's band, partly if on aliases): monotone in both shares, so span by span
            by_stuck = span(by_threshold_ci(stuck[1], stuck[2], rule["stuck_reproduced"], rule["stuck_partly"]))
            by_alias = span(over_ci(alias[1], alias[2], lambda x: PARTLY if x >= rule["alias_partly"] else NOT,
                                    (rule["alias_partly"],)))
            v = Verdict(*(max(a, b, key=DECIDED.index) for a, b in zip(by_stuck, by_alias)))
        verdicts.append(v)
        lab = io.cell_label(ds, c)
        s = (f"{lab + ': ' if lab else ''}β = {r['beta']:g}°: {pct(stuck[0])} of {r['n']} runs end more than "
             f"{tol:g}° from every alias of β")
        if r["n"]:
            s += (f" (stuck share {share_ci(*stuck)} "
                  f"{bands_text(stuck[1], stuck[2], rule['stuck_reproduced'], rule['stuck_partly'], pct)}, alias share "
                  f"{share_ci(*alias)} {bands_text(alias[1], alias[2], rule['alias_partly'], rule['alias_partly'], pct)})")
        if r["stuck"]:
            s += f", median |error| {r['stuck_err']:.0f}°"
        if r["alias"]:
            s += (f"; {r['alias']} reach β only modulo 360° (an alias {' or '.join(map(str, r['alias_turns']))} "
                  "turn away), which a raw θ plot shows as 'stuck'")
        sentences.append(s + f": {v}")
        table.append([lab or "all", r["n"], pct(stuck[0]), ci_pct(*stuck[1:]), r["alias"], r["k0"], v])
    return Result(verdict=worst(verdicts), reason=". ".join(sentences) + ".", table=table)


def _sweep_verdict(low_share, drop, rule):
    """The twist-sweep verdict of a point (small-β share, drop); non-decreasing in both."""
    if low_share >= rule["small_share_min"] and drop >= rule["drop_reproduced"]:
        return REPRODUCED
    return PARTLY if drop >= rule["drop_partly"] else NOT


def rule_twist_sweep(files, rule):
    """In the thesis slice the share within tol (mean over cells) must drop from small β to large β by
    drop_reproduced (with at least small_share_min at small β) — the thesis' local minima; the other
    slices (walls, step size, starts) and a wall-free screen say where the drop comes from.
    The small-β share and the drop are judged by their 95% CIs (hmco.intervals.wilson_mean_share, and
    newcombe_diff for the drop): the verdict is monotone in both, so the lower corner of the two CIs
    gives the weakest verdict and the upper corner the strongest."""
    ds = files[0]
    tol = rule["tol_deg"]
    within, alias = cell_shares(ds, tol)
    hits, _, n = cell_counts(ds, tol)
    beta = io.per_cell(ds, "scenario.twist_deg").astype(float)
    low, high = beta <= rule["low_max_deg"], beta >= rule["high_min_deg"]

    def mean_over(share, sel):  # over the cells that have a share (no empty-slice warning)
        x = share[sel]
        x = x[np.isfinite(x)]
        return float(np.mean(x)) if x.size else math.nan

    def drop(sel):
        return mean_over(within, sel & low), mean_over(within, sel & high)

    thesis = select(ds, rule["thesis_slice"])
    lo_s, hi_s = drop(thesis)
    d = lo_s - hi_s  # = d_ci[0]: the same cells' mean shares
    low_ci = stats.wilson_mean_share(hits[thesis & low], n[thesis & low])
    high_ci = stats.wilson_mean_share(hits[thesis & high], n[thesis & high])
    d_ci = stats.newcombe_diff(low_ci, high_ci)
    if not np.isfinite(d_ci[0]):
        v = Verdict(NOT)  # nothing to judge in the thesis slice
    else:
        v = Verdict(_sweep_verdict(low_ci[1], d_ci[1], rule), _sweep_verdict(low_ci[2], d_ci[2], rule))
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
    reason = (f"In the thesis setting ({desc}) {pct(lo_s)} {ci_pct(*low_ci[1:])} of runs reach β (mod 360°, {tol:g}°) for "
              f"β ≤ {rule['low_max_deg']:g}° (needed ≥ {pct(rule['small_share_min'])}: the CI "
              f"{bands_text(*low_ci[1:], rule['small_share_min'], rule['small_share_min'], pct)}) and "
              f"{pct(hi_s)} {ci_pct(*high_ci[1:])} for β ≥ {rule['high_min_deg']:g}°: drop {100 * d:.0f} points "
              f"{ci_pct(*d_ci[1:])} (95% CIs), "
              f"{bands_text(*d_ci[1:], rule['drop_reproduced'], rule['drop_partly'], lambda x: f'{100 * x:.0f}')} "
              f"(≥ {100 * rule['drop_reproduced']:.0f} reproduced, ≥ {100 * rule['drop_partly']:.0f} partly): {v}.")
    # Attribution hint: the same slice on a wall-free screen.
    other = dict(rule["thesis_slice"])
    if "screen" in other:
        other["screen"] = 1e6
        _, hi2 = drop(select(ds, other))
        if np.isfinite(hi2):
            reason += f" Without walls (screen 10⁶) the large-β share is {pct(hi2)}."
    return Result(verdict=v, reason=reason, table=table)
