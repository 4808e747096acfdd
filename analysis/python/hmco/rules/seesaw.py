"""Seesaw gain claim (seesaw_gain_values): the learned k_d per exploration Σ, and whether the loop
with those gains oscillates, against the thesis' values."""
from __future__ import annotations

import numpy as np

from .. import io, stats
from ..scenarios import seesaw
from .base import Result, combine, g
from .seesaw_params import agent_sigma, match_words, param_index, value_matches


def response_oscillates(ds, m, kd=None):
    """Does the deterministic response with the mean final gains of the runs in m overshoot? (From
    φ0 = angle0_max, the largest random start, for 10 s; `kd` replaces the mean total K_d.)"""
    kp, kd_runs = seesaw.seesaw_gains(ds)
    cfg = io.config(ds)["scenario"]
    dt = float(cfg.get("dt", 1 / 60))
    kd = float(np.nanmean(kd_runs[m])) if kd is None else kd
    _, phi = seesaw.rollout(float(np.nanmean(kp[m])), kd, J=float(seesaw.inertia(ds)[m][0]),
                           phi0=float(cfg.get("angle0_max", 0.5)), dt=dt, steps=int(round(10 / dt)))
    return seesaw.oscillates(phi)


def oscillation_ci(ds, m):
    """True / False when the response oscillates / does not at both ends of the 95% t CI of the mean
    total K_d (overshoot only falls as damping grows), None when the ends differ or there is no CI."""
    _, kd = seesaw.seesaw_gains(ds)
    _, lo, hi = stats.t_mean_ci(kd[m])
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return None
    at_lo, at_hi = response_oscillates(ds, m, lo), response_oscillates(ds, m, hi)
    return at_lo if at_lo == at_hi else None


def _missing(n_runs):
    return "no runs in the file" if n_runs == 0 else f"none of its {n_runs} runs kept (diverged or pending)"


def rule_seesaw_gain_values(files, rule):
    """Per expected Σ: the mean final gain must match the thesis value (value_matches: its CI inside
    thesis ± rel_tol) and the response must oscillate as the thesis says at both ends of the CI of the
    mean K_d (oscillation_ci); two flags per Σ, combined (an undecided flag counts as far as it matters)."""
    ds = files[0]
    p, name = param_index(ds, rule["param_suffix"])
    sigma = agent_sigma(ds, name)
    kept = stats.kept_runs(ds)
    theta = ds["theta_final"].values[:, p]
    kd_star = seesaw.critical_kd(ds)
    flags, sentences = [], []
    table = [["Σ", "runs", f"mean {name} (95% t CI)", "thesis", "k_d*", "response oscillates", "thesis"]]
    for e in rule["expected"]:
        of_sigma = np.isclose(sigma, e["sigma"])
        m = of_sigma & kept
        if not m.any():
            flags += [False, False]
            sentences.append(f"Σ = {e['sigma']:g}: {_missing(int(of_sigma.sum()))}")
            table.append([g(e["sigma"]), 0, "n/a", g(e["value"]), "n/a", "n/a", e["oscillates"]])
            continue
        ok, (mean, lo, hi) = value_matches(theta[m], e["value"], rule["rel_tol"])
        osc = oscillation_ci(ds, m)
        flags += [ok, None if osc is None else osc == e["oscillates"]]
        osc_words = {True: "oscillates", False: "does not oscillate",
                     None: "oscillates at one end of the CI of the mean K_d and not at the other (undecided)"}[osc]
        sentences.append(f"Σ = {e['sigma']:g}: mean {name} = {mean:.3g} (95% CI [{lo:.3g}, {hi:.3g}], "
                         f"{int(m.sum())} runs) vs thesis {e['value']:g}: the CI {match_words(ok, e['value'], rule['rel_tol'])}; "
                         f"its response {osc_words} (thesis: {'oscillates' if e['oscillates'] else 'does not'})")
        table.append([g(e["sigma"]), int(m.sum()), f"{mean:.3g} [{lo:.3g}, {hi:.3g}]", g(e["value"]),
                      g(float(np.nanmedian(kd_star[m]))), {True: "yes", False: "no", None: "undecided"}[osc],
                      "yes" if e["oscillates"] else "no"])
    return Result(verdict=combine(flags), reason="; ".join(sentences) + ".", table=table)
