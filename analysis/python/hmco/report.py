"""Reproduction report: `python -m hmco.report RESULTS_DIR -o report/`.

Reads the claims of data/thesis_reference.toml (engine/MODEL.md §8 as data), loads `<study>.h5` from
RESULTS_DIR for each claim, evaluates the claim's verdict rule (one function per `rule.kind` below;
thresholds come from the TOML), draws the figures into report/figures/, and writes
report/index.html (self-contained apart from those figure files, relative links) and
report/report.md. A claim whose study file is absent gets `pending` ("study X not run"); the
complexity claim reads Google Benchmark JSON (benches/results/*.json) and is pending without it.
"""
from __future__ import annotations

import argparse
import glob
import html
import json
import math
import os
import sys
import tomllib

import numpy as np

from . import io, stats

REPRODUCED, PARTLY, NOT, PENDING = "reproduced", "partly", "not reproduced", "pending"
_ORDER = {NOT: 0, PARTLY: 1, REPRODUCED: 2}
_REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
DEFAULT_REFERENCE = os.path.join(_REPO, "data", "thesis_reference.toml")
DEFAULT_BENCH_DIR = os.path.join(_REPO, "benches", "results")


class Result(dict):
    """verdict, reason, table (list of rows, first = header), figures (names) of one claim."""


def _worst(verdicts):
    return min(verdicts, key=lambda v: _ORDER[v]) if verdicts else PENDING


def _combine(flags):
    """All True → reproduced, none → not reproduced, else partly."""
    if all(flags):
        return REPRODUCED
    return NOT if not any(flags) else PARTLY


def _pct(p):
    return "n/a" if not np.isfinite(p) else f"{100 * p:.0f}%"


def _ci_pct(lo, hi):
    return f"[{100 * lo:.0f}, {100 * hi:.0f}]"


def _g(x, digits=3):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}g}"


# ------------------------------------------------------------------------------------------------
# Joystick rules

def _reach_numbers(ds, m, tol_deg, count_aliases):
    err, k = stats.joystick_errors(ds)
    err, k = err[m], k[m]
    fin = np.isfinite(err)
    within = (np.abs(err) <= tol_deg) & fin
    if not count_aliases:
        within &= k == 0
    n = int(fin.sum())
    share = stats.wilson(int(within.sum()), n)
    rest_alias = int(((np.abs(err) <= tol_deg) & (k != 0)).sum())
    stuck = fin & (np.abs(err) > tol_deg)
    return {"n": n, "share": share, "within": int(within.sum()), "k0": int((within & (k == 0)).sum()),
            "alias": rest_alias, "alias_turns": sorted({int(abs(v)) for v in k[(np.abs(err) <= tol_deg) & (k != 0)]}),
            "stuck": int(stuck.sum()),
            "stuck_err": float(np.median(np.abs(err[stuck]))) if stuck.any() else math.nan,
            "beta": float(np.degrees(stats.joystick_beta_rad(ds)[m][0])) if m.any() else math.nan}


def _reach_sentence(label, r, tol_deg):
    p, lo, hi = r["share"]
    s = f"{label}β = {r['beta']:g}°: {_pct(p)} of {r['n']} runs end within {tol_deg:g}° of β" \
        f" (mod 360°; 95% CI {_ci_pct(lo, hi)})"
    rest = []
    if r["alias"]:
        turns = " or ".join(str(t) for t in r["alias_turns"])
        rest.append(f"{r['alias']} of them on an alias {turns} turn{'s' if r['alias_turns'] != [1] else ''} away")
    if r["stuck"]:
        rest.append(f"{r['stuck']} end elsewhere (median |error| {r['stuck_err']:.0f}°)")
    return s + ("; " + ", ".join(rest) if rest else "")


def rule_joystick_reach(files, rule):
    ds = files[0]
    tol, alias = rule["tol_deg"], rule.get("count_aliases", True)
    table = [["cell", "runs", f"within {tol:g}° (mod 360°)", "95% CI", "on alias k≠0", "elsewhere",
              "median wrapped error [deg]"]]
    verdicts, sentences = [], []
    err, _ = stats.joystick_errors(ds)
    for c, m in _cells(ds):
        r = _reach_numbers(ds, m, tol, alias)
        p = r["share"][0]
        v = REPRODUCED if p >= rule["share_reproduced"] else PARTLY if p >= rule["share_partly"] else NOT
        verdicts.append(v)
        lab = io.cell_label(ds, c)
        sentences.append(_reach_sentence(f"{lab}: " if lab else "", r, tol))
        table.append([lab or "all", r["n"], _pct(p), _ci_pct(*r["share"][1:]), r["alias"], r["stuck"],
                      _g(float(np.median(err[m])) if m.any() else math.nan)])
    return Result(verdict=_worst(verdicts), reason=". ".join(sentences) + ".", table=table)


def rule_joystick_reward_compare(files, rule):
    ds = files[0]
    axis = rule["axis"]
    vals = io.per_run(ds, axis)
    ret = ds["return_mean"].values[:, 1:rule["early_updates"] + 1]
    early = np.array([np.mean(r[np.isfinite(r)]) if np.isfinite(r).any() else np.nan for r in ret])
    fast_m, slow_m = vals == rule["faster"], vals == rule["slower"]
    if not fast_m.any() or not slow_m.any():
        return Result(verdict=PENDING, reason=f"study {io.study_name(ds)} has no cells {axis} = "
                      f"{rule['faster']} and {rule['slower']}", table=[])
    rep = ds["replicate"].values
    a = dict(zip(rep[fast_m], early[fast_m]))
    b = dict(zip(rep[slow_m], early[slow_m]))
    common = sorted(set(a) & set(b))
    paired = str(ds.attrs.get("streams", "")) == "paired" and len(common) >= 2
    if paired:
        d, lo, hi = stats.bootstrap_mean_diff_ci([a[r] for r in common], [b[r] for r in common],
                                                 B=rule.get("B", 2000), paired=True)
    else:
        d, lo, hi = stats.bootstrap_mean_diff_ci(early[fast_m], early[slow_m], B=rule.get("B", 2000),
                                                 paired=False)
    ma, mb = np.nanmean(early[fast_m]), np.nanmean(early[slow_m])
    if lo > 0:
        v, why = REPRODUCED, f"the {rule['faster']} start is ahead"
    elif hi < 0:
        v, why = NOT, f"the {rule['slower']} start is ahead instead"
    else:
        v = PARTLY if abs(d) >= rule.get("partly_min_diff", 0.0) > 0 else NOT
        why = "no detectable difference"
    reason = (f"Mean return over updates 1–{rule['early_updates']}: {rule['faster']} {ma:.3g}, "
              f"{rule['slower']} {mb:.3g}; {'paired ' if paired else ''}difference {d:+.3g} "
              f"(95% bootstrap CI [{lo:+.3g}, {hi:+.3g}]): {why}.")
    table = [["start", "runs", f"mean return, updates 1–{rule['early_updates']}"],
             [rule["faster"], int(fast_m.sum()), _g(ma)], [rule["slower"], int(slow_m.sum()), _g(mb)],
             ["difference (95% CI)", len(common) if paired else "", f"{d:+.3g} [{lo:+.3g}, {hi:+.3g}]"]]
    return Result(verdict=v, reason=reason, table=table)


def rule_joystick_stuck(files, rule):
    ds = files[0]
    tol = rule["tol_deg"]
    table = [["cell", "runs", "stuck (not within tol of any alias)", "95% CI", "on alias k≠0",
              "within tol, k = 0"]]
    verdicts, sentences = [], []
    for c, m in _cells(ds):
        r = _reach_numbers(ds, m, tol, True)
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
        s = (f"{lab + ': ' if lab else ''}β = {r['beta']:g}°: {_pct(stuck[0])} of {r['n']} runs end more than "
             f"{tol:g}° from every alias of β (95% CI {_ci_pct(*stuck[1:])})")
        if r["stuck"]:
            s += f", median |error| {r['stuck_err']:.0f}°"
        if r["alias"]:
            s += (f"; {r['alias']} reach β only modulo 360° (an alias {' or '.join(map(str, r['alias_turns']))} "
                  "turn away), which a raw θ plot shows as 'stuck'")
        sentences.append(s)
        table.append([lab or "all", r["n"], _pct(stuck[0]), _ci_pct(*stuck[1:]), r["alias"], r["k0"]])
    return Result(verdict=_worst(verdicts), reason=". ".join(sentences) + ".", table=table)


def _select(ds, slice_):
    """Cells matching {axis or config key: value}; keys absent from the study are ignored."""
    ok = np.ones(io.n_cells(ds), bool)
    for key, want in slice_.items():
        try:
            vals = io.per_cell(ds, key)
        except KeyError:
            continue
        if isinstance(want, str):
            ok &= vals.astype(str) == want
        else:
            ok &= np.isclose(vals.astype(float), float(want))
    return ok


def _cell_shares(ds, tol):
    err, k = stats.joystick_errors(ds)
    cells = ds["cell"].values.astype(int)
    C = io.n_cells(ds)
    within = np.array([((np.abs(err[cells == c]) <= tol)).mean() if (cells == c).any() else np.nan
                       for c in range(C)])
    alias = np.array([((np.abs(err[cells == c]) <= tol) & (k[cells == c] != 0)).mean()
                      if (cells == c).any() else np.nan for c in range(C)])
    return within, alias


def rule_twist_sweep(files, rule):
    ds = files[0]
    tol = rule["tol_deg"]
    within, alias = _cell_shares(ds, tol)
    beta = io.per_cell(ds, "scenario.twist_deg").astype(float)
    low, high = beta <= rule["low_max_deg"], beta >= rule["high_min_deg"]

    def drop(sel):
        lo_share = np.nanmean(within[sel & low]) if (sel & low).any() else math.nan
        hi_share = np.nanmean(within[sel & high]) if (sel & high).any() else math.nan
        return lo_share, hi_share

    thesis = _select(ds, rule["thesis_slice"])
    lo_s, hi_s = drop(thesis)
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
    combos = sorted({tuple(_fmt(ds[a].values[c]) for a in axes) for c in range(io.n_cells(ds))})
    for combo in combos:
        sel = np.ones(io.n_cells(ds), bool)
        for a, val in zip(axes, combo):
            sel &= np.array([_fmt(x) for x in ds[a].values]) == val
        l, h = drop(sel)
        al = np.nanmean(alias[sel & high]) if (sel & high).any() else math.nan
        table.append([", ".join(f"{a}={x}" for a, x in zip(axes, combo)), _pct(l), _pct(h), _pct(al)])
    desc = ", ".join(f"{k}={v_}" for k, v_ in rule["thesis_slice"].items())
    reason = (f"In the thesis setting ({desc}) {_pct(lo_s)} of runs reach β (mod 360°, {tol:g}°) for "
              f"β ≤ {rule['low_max_deg']:g}° and {_pct(hi_s)} for β ≥ {rule['high_min_deg']:g}° "
              f"(drop {100 * d:.0f} points).")
    # Attribution hints: compare the thesis slice with the same slice on a wall-free screen.
    other = dict(rule["thesis_slice"])
    if "screen" in other:
        other["screen"] = 1e6
        lo2, hi2 = drop(_select(ds, other))
        if np.isfinite(hi2):
            reason += f" Without walls (screen 10⁶) the large-β share is {_pct(hi2)}."
    return Result(verdict=v, reason=reason, table=table)


def _fmt(x):
    if isinstance(x, (float, np.floating)):
        return f"{float(x):g}"
    return str(x)


# ------------------------------------------------------------------------------------------------
# Config rules

def rule_config_match(files, rule):
    mismatches, runs_short = [], []
    table = [["study", "key", "thesis", "file"]]
    for ds in files:
        study = io.study_name(ds)
        for key, want in rule.get("expect", {}).items():
            try:
                vals = np.unique(io.per_run(ds, key).astype(float))
            except KeyError:
                mismatches.append(f"{study}: {key} missing")
                table.append([study, key, _g(want, 6), "missing"])
                continue
            ok = np.allclose(vals, want, rtol=rule.get("rel_tol", 1e-6))
            table.append([study, key, _g(want, 6), ", ".join(_g(v, 6) for v in vals) + ("" if ok else " ✗")])
            if not ok:
                mismatches.append(f"{study}: {key} = {', '.join(_g(v, 6) for v in vals)} (thesis {_g(want, 6)})")
        if "expect_sigma" in rule:
            sig = np.unique(ds["sigma"].values[:, 0, :])
            sig = sig[np.isfinite(sig)]
            ok = set(np.round(sig, 9)) == set(np.round(rule["expect_sigma"], 9))
            table.append([study, "Σ (initial)", ", ".join(_g(s) for s in rule["expect_sigma"]),
                          ", ".join(_g(s) for s in sig) + ("" if ok else " ✗")])
            if not ok:
                mismatches.append(f"{study}: Σ = {', '.join(_g(s) for s in sig)}")
        if "expect_sigma_pairs" in rule:
            pairs = _duo_sigma_pairs(ds)
            have = {tuple(np.round(p, 9)) for p in pairs}
            want = {tuple(np.round(p, 9)) for p in rule["expect_sigma_pairs"]}
            ok = want <= have  # extra pairs (e.g. (2, 2)) are allowed
            table.append([study, "(Σ_p, Σ_d) pairs", str(sorted(want)), str(sorted(have)) + ("" if ok else " ✗")])
            if not ok:
                mismatches.append(f"{study}: Σ pairs {sorted(have)}")
        n = int(io.config_value(ds.attrs["config"], rule["runs_key"]))
        table.append([study, "runs per cell", rule["runs"], n])
        if n != rule["runs"]:
            runs_short.append(f"{study}: {n} runs per cell (thesis {rule['runs']})")
    if mismatches:
        return Result(verdict=NOT, reason="Differs from the thesis: " + "; ".join(mismatches) + ".", table=table)
    if runs_short:
        return Result(verdict=PARTLY, reason="All hyper-parameters match the thesis, but " + "; ".join(runs_short)
                      + ".", table=table)
    return Result(verdict=REPRODUCED, reason="Every listed hyper-parameter and the run count match the thesis.",
                  table=table)


# ------------------------------------------------------------------------------------------------
# Seesaw rules

def _param_index(ds, suffix):
    names = [str(n) for n in ds["param_name"].values]
    idx = [i for i, n in enumerate(names) if n.endswith(suffix)]
    if not idx:
        raise KeyError(suffix)
    return idx[0], names[idx[0]]


def _agent_sigma(ds, param_name):
    """Initial Σ per run of the agent that owns `param_name` ("machine.kd" → agent "machine")."""
    agent = param_name.split(".")[0]
    agents = [str(a) for a in ds["agent_name"].values]
    return ds["sigma"].values[:, 0, agents.index(agent)]


def _duo_sigma_pairs(ds):
    _, p_name = _param_index(ds, ".kp")
    _, d_name = _param_index(ds, ".kd")
    sp, sd = _agent_sigma(ds, p_name), _agent_sigma(ds, d_name)
    return sorted({(float(a), float(b)) for a, b in zip(sp, sd)})


def _response_oscillates(ds, m):
    kp, kd = stats.seesaw_gains(ds)
    cfg = ds.attrs["config"]["scenario"]
    dt = float(cfg.get("dt", 1 / 60))
    _, phi = stats.rollout(float(np.nanmean(kp[m])), float(np.nanmean(kd[m])), J=float(stats.inertia(ds)[m][0]),
                           phi0=float(cfg.get("angle0_max", 0.5)), dt=dt, steps=int(round(10 / dt)))
    return stats.oscillates(phi)


def _value_matches(x, want, rel_tol):
    mean, lo, hi = stats.t_mean_ci(x)
    ok = (np.isfinite(lo) and lo <= want <= hi) or abs(mean - want) <= rel_tol * abs(want)
    return ok, (mean, lo, hi)


def rule_seesaw_gain_values(files, rule):
    ds = files[0]
    p, name = _param_index(ds, rule["param_suffix"])
    sigma = _agent_sigma(ds, name)
    theta = ds["theta_final"].values[:, p]
    kd_star = stats.critical_kd(ds)
    flags, sentences = [], []
    table = [["Σ", "runs", f"mean {name} (95% t CI)", "thesis", "k_d*", "response oscillates", "thesis"]]
    for e in rule["expected"]:
        m = np.isclose(sigma, e["sigma"])
        if not m.any():
            flags += [False, False]
            sentences.append(f"Σ = {e['sigma']:g}: no runs in the file")
            table.append([_g(e["sigma"]), 0, "n/a", _g(e["value"]), "n/a", "n/a", e["oscillates"]])
            continue
        ok, (mean, lo, hi) = _value_matches(theta[m], e["value"], rule["rel_tol"])
        osc = _response_oscillates(ds, m)
        flags += [ok, osc == e["oscillates"]]
        sentences.append(f"Σ = {e['sigma']:g}: mean {name} = {mean:.3g} (95% CI [{lo:.3g}, {hi:.3g}], "
                         f"{int(m.sum())} runs) vs thesis {e['value']:g}; its response "
                         f"{'oscillates' if osc else 'does not oscillate'} (thesis: "
                         f"{'oscillates' if e['oscillates'] else 'does not'})")
        table.append([_g(e["sigma"]), int(m.sum()), f"{mean:.3g} [{lo:.3g}, {hi:.3g}]", _g(e["value"]),
                      _g(float(np.nanmedian(kd_star[m]))), "yes" if osc else "no",
                      "yes" if e["oscillates"] else "no"])
    return Result(verdict=_combine(flags), reason="; ".join(sentences) + ".", table=table)


def rule_duo(files, rule):
    ds = files[0]
    ip, p_name = _param_index(ds, ".kp")
    idd, d_name = _param_index(ds, ".kd")
    sp, sd = _agent_sigma(ds, p_name), _agent_sigma(ds, d_name)
    _, se = stats.settle(ds)
    pairs = _duo_sigma_pairs(ds)
    table = [["(Σ_p, Σ_d)", "runs", "settle episodes median [IQR]", f"mean {p_name} (95% CI)",
              f"mean {d_name} (95% CI)", "thesis (k_p, k_d)"]]
    medians = {}
    flags, sentences = [], []
    expected = {tuple(e["sigma"]): e for e in rule["expected"]}
    for pair in pairs:
        m = np.isclose(sp, pair[0]) & np.isclose(sd, pair[1])
        med = float(np.nanmedian(se[m]))
        medians[pair] = med
        q = stats.iqr(se[m])
        kp = stats.t_mean_ci(ds["theta_final"].values[m, ip])
        kd = stats.t_mean_ci(ds["theta_final"].values[m, idd])
        e = expected.get(pair)
        table.append([f"({pair[0]:g}, {pair[1]:g})", int(m.sum()), f"{med:.4g} [{q[0]:.4g}, {q[1]:.4g}]",
                      f"{kp[0]:.3g} [{kp[1]:.3g}, {kp[2]:.3g}]", f"{kd[0]:.3g} [{kd[1]:.3g}, {kd[2]:.3g}]",
                      f"({e['kp']:g}, {e['kd']:g})" if e else ""])
        if e:
            okp, _ = _value_matches(ds["theta_final"].values[m, ip], e["kp"], rule["rel_tol"])
            okd, _ = _value_matches(ds["theta_final"].values[m, idd], e["kd"], rule["rel_tol"])
            flags += [okp, okd]
            sentences.append(f"(Σ_p, Σ_d) = ({pair[0]:g}, {pair[1]:g}): (k_p, k_d) = ({kp[0]:.3g}, {kd[0]:.3g}) "
                             f"vs thesis ({e['kp']:g}, {e['kd']:g})")
    fastest = tuple(rule["fastest"])
    for pair in expected:
        if pair not in medians:
            flags += [False, False]
            sentences.append(f"(Σ_p, Σ_d) = {pair}: no runs in the file")
    if fastest in medians:
        low = min(medians.values())
        best = [p for p, v in medians.items() if v == low]
        if len(best) == 1:  # the claim needs the thesis' pair to be strictly fastest
            flags.append(best[0] == fastest)
            sentences.insert(0, f"median settle episodes are fewest for (Σ_p, Σ_d) = ({best[0][0]:g}, {best[0][1]:g}) "
                                f"({low:.4g}; thesis: ({fastest[0]:g}, {fastest[1]:g}))")
        else:
            flags.append(False)
            tied = ", ".join(f"({p[0]:g}, {p[1]:g})" for p in best)
            sentences.insert(0, f"median settle episodes tie at {low:.4g} for (Σ_p, Σ_d) = {tied}: no pair is "
                                f"fastest (thesis: ({fastest[0]:g}, {fastest[1]:g}))")
    else:
        flags.append(False)
        sentences.insert(0, f"no cell with (Σ_p, Σ_d) = {fastest}")
    reason = "; ".join(sentences) + "."
    return Result(verdict=_combine(flags), reason=reason[0].upper() + reason[1:], table=table)


def rule_seesaw_sensitivity(files, rule):
    ds = files[0]
    rows = stats.cell_table(ds, B=200)
    z = np.array([r["zeta_final"]["median"] for r in rows])
    crit = np.abs(z - 1) <= rule["zeta_tol"]
    share = float(np.mean(crit)) if len(z) else math.nan
    v = REPRODUCED if share >= rule["share_reproduced"] else PARTLY if share >= rule["share_partly"] else NOT
    table = [["cell", "runs", "median ζ_final", "median final k_d", "k_d*"]]
    names = [str(n) for n in ds["param_name"].values]
    kd_name = [n for n in names if n.endswith(".kd")][0]
    for r in rows:
        lab = ", ".join(f"{a}={_fmt(x)}" for a, x in r["axes"].items())
        table.append([lab, r["runs"], _g(r["zeta_final"]["median"]), _g(r["params"][kd_name]["median"]),
                      _g(r["kd_star"])])
    # Which axis moves ζ most: range of the per-level mean of median ζ.
    effects = []
    for a in io.sweep_axes(ds):
        levels = {}
        for r, zz in zip(rows, z):
            levels.setdefault(_fmt(r["axes"][a]), []).append(zz)
        means = {k: float(np.nanmean(v_)) for k, v_ in levels.items()}
        effects.append((max(means.values()) - min(means.values()), a, means))
    effects.sort(reverse=True)
    reason = (f"{int(crit.sum())} of {len(z)} cells ({_pct(share)}) end with median ζ within ±{rule['zeta_tol']:g} "
              f"of 1 (median over cells {np.nanmedian(z):.2f}).")
    if effects:
        span, a, means = effects[0]
        reason += (f" ζ depends most on {a} (" + ", ".join(f"{k}: {x:.2f}" for k, x in means.items()) + ").")
    return Result(verdict=v, reason=reason, table=table)


# ------------------------------------------------------------------------------------------------
# LM vs SGA

def _best_alpha(ds, rule, update, beta_sel):
    """(cell, median settle episodes) of the α0 with fewest median settle episodes among qualifying cells."""
    _, se = stats.settle(ds)
    within, _ = _cell_shares(ds, rule["tol_deg"])
    upd = io.per_cell(ds, "learning.update").astype(str)
    cells = ds["cell"].values.astype(int)
    best = None
    for c in np.flatnonzero(beta_sel & (upd == update)):
        if within[c] < rule["min_share"]:
            continue
        med = float(np.nanmedian(se[cells == c]))
        if best is None or med < best[1]:
            best = (int(c), med)
    return best


def rule_lm_speedup(files, rule):
    ds = files[0]
    _, se = stats.settle(ds)
    cells = ds["cell"].values.astype(int)
    beta = io.per_cell(ds, "scenario.twist_deg").astype(float)
    alpha = io.per_cell(ds, "learning.alpha0").astype(float)
    rep = ds["replicate"].values
    paired = str(ds.attrs.get("streams", "")) == "paired"
    table = [["β [deg]", f"best α0 {rule['slower']}", f"best α0 {rule['faster']}",
              f"median settle episodes {rule['slower']} / {rule['faster']}", "ratio (95% CI)", "thesis"]]
    verdicts, sentences = [], []
    for b in sorted(set(beta)):
        sel = np.isclose(beta, b)
        slow = _best_alpha(ds, rule, rule["slower"], sel)
        fast = _best_alpha(ds, rule, rule["faster"], sel)
        if slow is None or fast is None:
            verdicts.append(NOT)
            who = rule["slower"] if slow is None else rule["faster"]
            sentences.append(f"β = {b:g}°: no α0 of {who} reaches β in ≥ {_pct(rule['min_share'])} of runs")
            table.append([_g(b), "none" if slow is None else _g(alpha[slow[0]]),
                          "none" if fast is None else _g(alpha[fast[0]]), "n/a", "n/a", _g(rule["thesis_ratio"])])
            continue
        a_runs, b_runs = cells == slow[0], cells == fast[0]
        if paired:
            xa = dict(zip(rep[a_runs], se[a_runs]))
            xb = dict(zip(rep[b_runs], se[b_runs]))
            common = sorted(set(xa) & set(xb))
            ratio = stats.bootstrap_ratio_of_medians_ci([xa[r] for r in common], [xb[r] for r in common],
                                                        B=rule.get("B", 2000), paired=True)
        else:
            ratio = stats.bootstrap_ratio_of_medians_ci(se[a_runs], se[b_runs], B=rule.get("B", 2000))
        r, lo, hi = ratio
        t = rule["thesis_ratio"]
        if (lo <= t <= hi) or abs(r - t) <= rule["rel_tol"] * t:
            v = REPRODUCED
        elif lo > 1:
            v = PARTLY
        else:
            v = NOT
        verdicts.append(v)
        sentences.append(f"β = {b:g}°: {rule['slower']}/{rule['faster']} settle-episode ratio {r:.2f} "
                         f"(95% CI [{lo:.2f}, {hi:.2f}]) at best α0 {alpha[slow[0]]:g} / {alpha[fast[0]]:g}")
        table.append([_g(b), _g(alpha[slow[0]]), _g(alpha[fast[0]]), f"{slow[1]:.4g} / {fast[1]:.4g}",
                      f"{r:.2f} [{lo:.2f}, {hi:.2f}]", _g(t)])
    if all(v == REPRODUCED for v in verdicts):
        verdict = REPRODUCED
    elif all(v == NOT for v in verdicts):
        verdict = NOT
    else:
        verdict = PARTLY
    return Result(verdict=verdict, reason="; ".join(sentences) + f" (thesis {rule['thesis_ratio']:g}).",
                  table=table)


# ------------------------------------------------------------------------------------------------
# Complexity (Google Benchmark JSON)

def read_policy_update_benchmarks(bench_dir, prefix="policy_update/"):
    """[(K, H, seconds per update)] from every *.json in bench_dir.

    Accepts Google Benchmark output (top-level "benchmarks" list) and benches/run_all's summary
    (Google Benchmark entries under "raw"). Per (K, H) the median aggregate wins, then the mean,
    then the average of plain iterations; stddev/cv aggregates are ignored. The time is the entry's
    `seconds_per_update` counter when present, else real_time in its time_unit.
    """
    unit_s = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    rank = {"median": 0, "mean": 1, None: 2}
    best = {}
    for path in sorted(glob.glob(os.path.join(bench_dir, "*.json"))):
        try:
            with open(path) as f:
                data = json.load(f)
        except (OSError, json.JSONDecodeError):
            continue
        entries = data.get("benchmarks")
        if entries is None and isinstance(data.get("raw"), dict):
            entries = list(data["raw"].values())
        for b in entries or []:
            if not isinstance(b, dict):
                continue
            name = b.get("run_name", b.get("name", ""))
            if not name.startswith(prefix):
                continue
            agg = b.get("aggregate_name") if b.get("run_type") == "aggregate" else None
            if agg not in rank:
                continue
            fields = dict(part.split(":", 1) for part in name[len(prefix):].split("/") if ":" in part)
            try:
                K, H = float(fields["K"]), float(fields["H"])
                t = float(b["seconds_per_update"]) if "seconds_per_update" in b else \
                    float(b["real_time"]) * unit_s.get(b.get("time_unit", "ns"), 1e-9)
            except (KeyError, ValueError):
                continue
            key = (K, H)
            r = rank[agg]
            if key not in best or r < best[key][0]:
                best[key] = (r, [t])
            elif r == best[key][0] and r == 2:
                best[key][1].append(t)
    return [(K, H, float(np.mean(ts))) for (K, H), (_, ts) in sorted(best.items())]


def fit_complexity(points):
    """Least squares log T = a + b log K + c log H; returns (a, b, c) or None if underdetermined."""
    if len(points) < 3:
        return None
    P = np.array(points, float)
    A = np.column_stack([np.ones(len(P)), np.log(P[:, 0]), np.log(P[:, 1])])
    if np.linalg.matrix_rank(A) < 3:
        return None
    coef, *_ = np.linalg.lstsq(A, np.log(P[:, 2]), rcond=None)
    return tuple(float(c) for c in coef)


def rule_complexity(bench_dir, rule):
    points = read_policy_update_benchmarks(bench_dir, rule["benchmark_prefix"]) if bench_dir else []
    if not points:
        return Result(verdict=PENDING, reason=f"benchmark results not found ({bench_dir}/*.json with "
                      f"{rule['benchmark_prefix']}K:…/H:… entries); run the benchmarks first.", table=[])
    full = fit_complexity(points)
    sub = fit_complexity([p for p in points if p[0] > p[1]])
    table = [["points", "fit", "a", "b (exponent of K)", "c (exponent of H)"]]
    if full:
        table.append([len(points), "all", _g(full[0]), _g(full[1]), _g(full[2])])
    if sub:
        table.append([sum(p[0] > p[1] for p in points), "K > H", _g(sub[0]), _g(sub[1]), _g(sub[2])])
    fit = sub or full
    if fit is None:
        return Result(verdict=PENDING, reason=f"{len(points)} benchmark points do not determine a fit in K and H.",
                      table=table)
    c = fit[2]
    v = REPRODUCED if abs(c) <= rule["no_impact_max"] else NOT if c >= rule["linear_min"] else PARTLY
    n_fit = sum(p[0] > p[1] for p in points) if sub else len(points)
    reason = (f"Fit of {n_fit} of {len(points)} policy-update timings{' (those with K > H)' if sub else ''}: "
              f"T ∝ K^{fit[1]:.2f} "
              f"H^{c:.2f}; the thesis expects H^0 when K > H, a dense H-parameter policy predicts H^1.")
    return Result(verdict=v, reason=reason, table=table)


RULES = {
    "joystick_reach": rule_joystick_reach,
    "joystick_reward_compare": rule_joystick_reward_compare,
    "joystick_stuck": rule_joystick_stuck,
    "twist_sweep": rule_twist_sweep,
    "config_match": rule_config_match,
    "seesaw_gain_values": rule_seesaw_gain_values,
    "duo": rule_duo,
    "lm_speedup": rule_lm_speedup,
    "seesaw_sensitivity": rule_seesaw_sensitivity,
}


def _cells(ds):
    cells = ds["cell"].values.astype(int)
    return [(c, cells == c) for c in range(io.n_cells(ds))]


# ------------------------------------------------------------------------------------------------

def load_reference(path=DEFAULT_REFERENCE):
    with open(path, "rb") as f:
        ref = tomllib.load(f)
    return ref["claim"]


def evaluate(results_dir, reference=DEFAULT_REFERENCE, bench_dir=DEFAULT_BENCH_DIR, figures_dir=None):
    """Evaluate every claim; returns (claims with their Result, {study: figure records}, {study: error})."""
    from . import figures as figmod

    claims = load_reference(reference)
    cache, figs, errors = {}, {}, {}

    def get(study):
        if study in cache:
            return cache[study]
        path = os.path.join(results_dir, f"{study}.h5")
        ds = None
        if os.path.exists(path):
            try:
                ds = io.load(path)
            except io.FormatError as e:
                errors[study] = str(e)
        cache[study] = ds
        if ds is not None and figures_dir is not None:
            figs[study] = figmod.figures_for(ds, figures_dir)
        return ds

    out = []
    for claim in claims:
        rule = claim["rule"]
        if rule["kind"] == "complexity":
            res = rule_complexity(bench_dir, rule)
        else:
            files = [get(s) for s in claim["studies"]]
            missing = [s for s, ds in zip(claim["studies"], files) if ds is None]
            if missing:
                why = [f"study {s} not run" if s not in errors else f"study {s} unreadable ({errors[s]})"
                       for s in missing]
                res = Result(verdict=PENDING, reason="; ".join(why) + ".", table=[])
            else:
                try:
                    res = RULES[rule["kind"]](files, rule)
                except (KeyError, ValueError, IndexError) as e:
                    res = Result(verdict=PENDING, reason=f"cannot evaluate on these files ({type(e).__name__}: "
                                 f"{e}); check that the studies match the claim.", table=[])
        res.setdefault("table", [])
        out.append((claim, res))
    return out, figs, errors, cache


def _claim_figures(claim, figs):
    chosen = []
    for study in claim["studies"]:
        by_name = {f["name"]: f for f in figs.get(study, [])}
        for name in claim.get("figures", []):
            if name in by_name:
                chosen.append(by_name[name])
    return chosen


_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
h1{font-size:1.6em} h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ccc;padding-bottom:.2em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em} td,th{border:1px solid #ccc;padding:.25em .5em;text-align:left}
th{background:#f3f3f3} .v{white-space:nowrap;font-weight:bold;padding:.1em .5em;border-radius:.3em;color:#fff}
.reproduced{background:#2e7d32} .partly{background:#ef6c00} .not-reproduced{background:#c62828} .pending{background:#757575}
img{max-width:100%;border:1px solid #eee;margin:.4em 0} .meta{color:#555;font-size:.9em}
"""


def _vclass(v):
    return v.replace(" ", "-")


def _html_table(rows):
    if not rows:
        return ""
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in rows[0])
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in rows[1:])
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _md_table(rows):
    if not rows:
        return ""
    esc = lambda c: str(c).replace("|", "\\|")  # noqa: E731
    lines = ["| " + " | ".join(esc(c) for c in rows[0]) + " |", "|" + "---|" * len(rows[0])]
    lines += ["| " + " | ".join(esc(c) for c in r) + " |" for r in rows[1:]]
    return "\n".join(lines)


def write_report(results_dir, out_dir, reference=DEFAULT_REFERENCE, bench_dir=DEFAULT_BENCH_DIR,
                 draw_figures=True):
    """Write out_dir/index.html, out_dir/report.md and out_dir/figures/; returns the evaluated claims."""
    fig_dir = os.path.join(out_dir, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    results, figs, errors, cache = evaluate(results_dir, reference, bench_dir,
                                            fig_dir if draw_figures else None)
    rel = lambda p: os.path.relpath(p, out_dir).replace(os.sep, "/")  # noqa: E731

    studies = [(s, ds) for s, ds in cache.items() if ds is not None]
    study_rows = [["file", "study_name", "runs", "cells", "scenario", "hmco", "git commit", "created"]]
    for s, ds in studies:
        study_rows.append([f"{s}.h5", io.study_name(ds), ds.sizes["run"], io.n_cells(ds), io.scenario_kind(ds), ds.attrs.get("hmco_version", ""),
                           ds.attrs.get("git_commit", ""), ds.attrs.get("created_utc", "")])
    summary = [["claim", "verdict", "source"]] + [[c["title"], r["verdict"], c["source"]] for c, r in results]

    h = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>hmco reproduction report</title>"
         f"<style>{_CSS}</style></head><body>", "<h1>hmco — reproduction of the thesis' claims</h1>",
         f"<p class='meta'>Results folder: {html.escape(os.path.abspath(results_dir))}. Claims: "
         f"{html.escape(os.path.relpath(reference))}. Verdict rules: hmco.report, thresholds in the claims "
         "file.</p>"]
    md = ["# hmco — reproduction of the thesis' claims", "",
          f"Results folder: `{os.path.abspath(results_dir)}`. Claims: `{os.path.relpath(reference)}`.", ""]
    h.append("<h2>Summary</h2><table><thead><tr><th>claim</th><th>verdict</th><th>source</th></tr></thead><tbody>")
    for c, r in results:
        h.append(f"<tr><td><a href='#{c['id']}'>{html.escape(c['title'])}</a></td><td><span class='v "
                 f"{_vclass(r['verdict'])}'>{r['verdict']}</span></td><td>{html.escape(c['source'])}</td></tr>")
    h.append("</tbody></table>")
    md += ["## Summary", "", _md_table(summary), ""]
    if studies:
        h.append("<h2>Study files</h2>" + _html_table(study_rows))
        md += ["## Study files", "", _md_table(study_rows), ""]
    for s, e in errors.items():
        h.append(f"<p class='meta'>Unreadable: {html.escape(e)}</p>")
        md.append(f"Unreadable: {e}\n")

    for c, r in results:
        h.append(f"<h2 id='{c['id']}'>{html.escape(c['title'])} <span class='v {_vclass(r['verdict'])}'>"
                 f"{r['verdict']}</span></h2>")
        h.append(f"<p><b>Thesis</b> ({html.escape(c['source'])}): {html.escape(c['statement'])} "
                 f"<i>Thesis value:</i> {html.escape(c['thesis_value'])}.</p>")
        h.append(f"<p><b>Verdict: {r['verdict']}.</b> {html.escape(r['reason'])}</p>")
        studies_txt = ", ".join(c["studies"]) or "benchmarks"
        h.append(f"<p class='meta'>Tested by: {html.escape(studies_txt)} (rule {html.escape(c['rule']['kind'])}).</p>")
        h.append(_html_table(r["table"]))
        md += [f"## {c['title']}", "", f"**Verdict: {r['verdict']}.** {r['reason']}", "",
               f"Thesis ({c['source']}): {c['statement']} Thesis value: {c['thesis_value']}.", "",
               f"Tested by: {studies_txt} (rule `{c['rule']['kind']}`).", ""]
        if r["table"]:
            md += [_md_table(r["table"]), ""]
        for f in _claim_figures(c, figs):
            h.append(f"<figure><a href='{rel(f['svg'])}'><img src='{rel(f['png'])}' alt='{html.escape(f['title'])}'>"
                     f"</a><figcaption class='meta'>{html.escape(f['title'])}</figcaption></figure>")
            md += [f"![{f['title']}]({rel(f['png'])})", ""]
    h.append("</body></html>")
    with open(os.path.join(out_dir, "index.html"), "w", encoding="utf-8") as f:
        f.write("\n".join(h))
    with open(os.path.join(out_dir, "report.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(md))
    return results


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m hmco.report", description=__doc__.split("\n")[0])
    ap.add_argument("results_dir", help="folder with <study name>.h5 files")
    ap.add_argument("-o", "--out", default="report", help="output folder (default %(default)s)")
    ap.add_argument("--reference", default=DEFAULT_REFERENCE, help="claims file (default %(default)s)")
    ap.add_argument("--bench-dir", default=DEFAULT_BENCH_DIR,
                    help="Google Benchmark JSON folder for the complexity claim (default %(default)s)")
    ap.add_argument("--no-figures", action="store_true", help="verdicts and tables only")
    args = ap.parse_args(argv)
    if not os.path.isdir(args.results_dir):
        print(f"hmco.report: {args.results_dir}: not a folder", file=sys.stderr)
        return 2
    results = write_report(args.results_dir, args.out, args.reference, args.bench_dir,
                           draw_figures=not args.no_figures)
    for c, r in results:
        print(f"{r['verdict']:>15}  {c['id']}")
    print(os.path.join(args.out, "index.html"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
