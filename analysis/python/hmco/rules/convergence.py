"""Joystick convergence claims: θ → β from a start (joystick_reach), and which start accumulates
reward faster early on (joystick_reward_compare)."""
from __future__ import annotations

import numpy as np

from .. import io, stats
from .base import (NOT, REPRODUCED, UNDECIDED, Result, Verdict, bands_text, by_threshold_ci, ci_pct, g, kept_cells,
                   pct, pending, share_ci, worst)
from .reach import median_error, reach_numbers


def reach_sentence(label, r, tol_deg, judged=""):
    """One cell's reach numbers as a sentence of the reason (`judged`: the share against its thresholds)."""
    s = f"{label}β = {r['beta']:g}°: {pct(r['share'][0])} of {r['n']} runs end within {tol_deg:g}° of β (mod 360°)"
    rest = []
    if r["alias"]:
        turns = " or ".join(str(t) for t in r["alias_turns"])
        rest.append(f"{r['alias']} of them on an alias {turns} turn{'s' if r['alias_turns'] != [1] else ''} away")
    if r["stuck"]:
        rest.append(f"{r['stuck']} end elsewhere (median |error| {r['stuck_err']:.0f}°)")
    return s + ("; " + ", ".join(rest) if rest else "") + judged


def share_verdict(r, rule):
    """(Verdict, words) of one cell's Wilson share within tol against share_reproduced/share_partly:
    decided only where the whole CI is on one side of a threshold; a cell without a judged run fails."""
    p, lo, hi = r["share"]
    if r["n"] == 0:
        return Verdict(NOT), "no kept run to judge"
    rep, part = rule["share_reproduced"], rule["share_partly"]
    return by_threshold_ci(lo, hi, rep, part), f"share {share_ci(p, lo, hi)} {bands_text(lo, hi, rep, part, pct)}"


def rule_joystick_reach(files, rule):
    """Every cell must end within tol_deg of β (mod 360° unless count_aliases = false) in a share of
    its kept runs whose Wilson CI lies wholly at or above share_reproduced (at or above share_partly
    for partly); a CI straddling a threshold leaves the cell undecided."""
    ds = files[0]
    tol, alias = rule["tol_deg"], rule.get("count_aliases", True)
    table = [["cell", "runs", f"within {tol:g}° (mod 360°)", "95% CI", "on alias k≠0", "elsewhere",
              "median wrapped error [deg]", "verdict"]]
    verdicts, sentences = [], []
    for c, m in kept_cells(ds):
        r = reach_numbers(ds, m, tol, alias)
        p = r["share"][0]
        v, words = share_verdict(r, rule)
        verdicts.append(v)
        lab = io.cell_label(ds, c)
        sentences.append(reach_sentence(f"{lab}: " if lab else "", r, tol, f"; {words}: {v}"))
        table.append([lab or "all", r["n"], pct(p), ci_pct(*r["share"][1:]), r["alias"], r["stuck"],
                      g(median_error(ds, m)), v])
    return Result(verdict=worst(verdicts), reason=". ".join(sentences) + ".", table=table)


def _early_return(ds, updates):
    """Per run: the mean of the finite loop returns of updates 1..updates (NaN if none)."""
    ret = ds["return_mean"].values[:, 1:updates + 1]
    return np.array([np.mean(r[np.isfinite(r)]) if np.isfinite(r).any() else np.nan for r in ret])


def rule_joystick_reward_compare(files, rule):
    """The `faster` start must have a higher mean early return than the `slower` one: the Student-t
    CI of the mean paired difference (by replicate, on common random numbers; independent streams: the
    two means' t CIs must not overlap) above 0 → reproduced, below 0 → not reproduced, containing 0 →
    undecided (a difference this CI cannot tell from none). A t interval, not a percentile bootstrap:
    at a few replicates the bootstrap's interval is too narrow (5 pairs: it decided opposite
    verdicts for two seeds where the t interval decides neither)."""
    ds = files[0]
    axis = rule["axis"]
    vals = io.per_run(ds, axis)
    early = _early_return(ds, rule["early_updates"])
    kept = stats.kept_runs(ds)
    fast_m, slow_m = (vals == rule["faster"]) & kept, (vals == rule["slower"]) & kept
    if not fast_m.any() or not slow_m.any():
        return pending(f"study {io.study_name(ds)} has no kept runs in cells {axis} = "
                       f"{rule['faster']} and {rule['slower']}")
    rep = ds["replicate"].values
    a = dict(zip(rep[fast_m], early[fast_m]))
    b = dict(zip(rep[slow_m], early[slow_m]))
    common = sorted(set(a) & set(b))
    paired = str(ds.attrs.get("streams", "")) == "paired" and len(common) >= 2
    ma, mb = np.nanmean(early[fast_m]), np.nanmean(early[slow_m])
    if paired:  # the t interval of the mean paired difference
        d, lo, hi = stats.t_mean_ci(np.array([a[r] for r in common]) - np.array([b[r] for r in common]))
    else:  # the two t intervals must not overlap: [lo_a − hi_b, hi_a − lo_b] excludes 0 only then
        (_, la, ha), (_, lb, hb) = stats.t_mean_ci(early[fast_m]), stats.t_mean_ci(early[slow_m])
        d, lo, hi = ma - mb, la - hb, ha - lb
    if lo > 0:
        v, why = REPRODUCED, f"the CI lies above 0: the {rule['faster']} start is ahead"
    elif hi < 0:
        v, why = NOT, f"the CI lies below 0: the {rule['slower']} start is ahead instead"
    else:  # NaN bounds (one pair, one run) included
        n = len(common) if paired else min(int(fast_m.sum()), int(slow_m.sum()))
        v, why = UNDECIDED, (f"the CI contains 0: the two starts are indistinguishable at this replicate count "
                             f"({n} {'pairs' if paired else 'runs per start'})")
    reason = (f"Mean return over updates 1–{rule['early_updates']}: {rule['faster']} {ma:.3g}, "
              f"{rule['slower']} {mb:.3g}; {'paired ' if paired else ''}difference {d:+.3g} "
              f"(95% {'t CI' if paired else 'CI from the two t CIs'} [{lo:+.3g}, {hi:+.3g}]): {why}.")
    table = [["start", "runs", f"mean return, updates 1–{rule['early_updates']}"],
             [rule["faster"], int(fast_m.sum()), g(ma)], [rule["slower"], int(slow_m.sum()), g(mb)],
             ["difference (95% CI)", len(common) if paired else "", f"{d:+.3g} [{lo:+.3g}, {hi:+.3g}]"]]
    return Result(verdict=v, reason=reason, table=table)
