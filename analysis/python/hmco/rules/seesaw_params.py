"""Seesaw helpers the gain, duo and config rules share: which parameter is a gain, the initial Σ of
its agent per run, the duo's (Σ_p, Σ_d) pairs, and when a mean matches a thesis value."""
from __future__ import annotations

import numpy as np

from .. import stats


def param_index(ds, suffix):
    """(index, name) of the first parameter whose name ends in suffix (".kd"); KeyError if none."""
    names = [str(n) for n in ds["param_name"].values]
    idx = [i for i, n in enumerate(names) if n.endswith(suffix)]
    if not idx:
        raise KeyError(suffix)
    return idx[0], names[idx[0]]


def agent_sigma(ds, param_name):
    """Initial Σ per run of the agent that owns `param_name` ("machine.kd" → agent "machine")."""
    agent = param_name.split(".")[0]
    agents = [str(a) for a in ds["agent_name"].values]
    return ds["sigma"].values[:, 0, agents.index(agent)]


def duo_sigma_pairs(ds):
    """The sorted distinct (Σ of the k_p learner, Σ of the k_d learner) of the study's runs."""
    _, p_name = param_index(ds, ".kp")
    _, d_name = param_index(ds, ".kd")
    sp, sd = agent_sigma(ds, p_name), agent_sigma(ds, d_name)
    return sorted({(float(a), float(b)) for a, b in zip(sp, sd)})


def value_matches(x, want, rel_tol):
    """(ok, (mean, lo, hi)): does the mean match `want` to within rel_tol·|want|? Judged by the 95% t CI
    of the mean against that band: True when the whole CI lies inside it, False when the whole CI lies
    outside, None (undecided) when it straddles an edge or there is no CI (fewer than 2 runs)."""
    mean, lo, hi = stats.t_mean_ci(x)
    a, b = want - rel_tol * abs(want), want + rel_tol * abs(want)
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return None, (mean, lo, hi)
    if a <= lo and hi <= b:
        return True, (mean, lo, hi)
    return (False if hi < a or lo > b else None), (mean, lo, hi)


def match_words(ok, want, rel_tol):
    """The reason's words for a value_matches outcome."""
    band = f"{want:g} ± {100 * rel_tol:.0f}%"
    return {True: f"inside {band}", False: f"outside {band}", None: f"straddles an edge of {band}"}[ok]
