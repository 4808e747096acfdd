"""Beyond the thesis: which hyper-parameter the outcome is sensitive to (studies/beyond/hyperparameters.toml,
joystick, and hyperparameters_seesaw.toml). The thesis (§6–7) names "the sensitivity of the algorithm to
hyper-parameters (learning rate, discount factor) and initial conditions" as its main limitation but
varies one at a time. Each study is a Saltelli design; per study and factor the table gives the
first-order and total Sobol' indices S1, ST of the study's metric (rule.metric[study]: a column of
`hmco summarize`) with 95% bootstrap CIs (hmco.sensitivity). A factor *matters* when the CI of its ST
lies above rule.min_st, is *inert* when it lies below, else it is undecided.

Verdict on the thesis' statement — the outcome is sensitive to the learning rate α0, the discount
factor γ and the initial conditions (the agents' `init.*` keys): reproduced when each of these
factors matters in every study; not reproduced when each is inert in every study; partly when some
matter and others are inert; undecided when an undecided factor's side would change that.
The reason ranks each study's factors by ST and says which matter."""
from __future__ import annotations

from .base import NOT, PARTLY, REPRODUCED, UNDECIDED, Result, g, unanimous

THESIS_NAMED = ("learning.alpha0", "learning.gamma")  # and every agents.<name>.init.* key


def _named(key: str) -> bool:
    return key in THESIS_NAMED or (key.startswith("agents.") and ".init." in key)


def rule_hyperparameters(files, rule):
    from ..sensitivity import sensitivity

    min_st = rule.get("min_st", 0.05)
    metrics = rule.get("metric", {})
    table = [["study", "metric", "factor", "config key", "S1 (95% CI)", "ST (95% CI)", "matters?"]]
    named_outcomes, sentences = [], []
    for ds in files:
        study = str(ds.attrs.get("study_name", "?"))
        metric = metrics.get(study)
        s = sensitivity(ds, metric=metric)
        metric = str(s.attrs["metric"])
        ranked = []
        for i, factor in enumerate(s["factor"].values):
            f = str(factor)
            key = str(ds[f].attrs.get("config_key", f))
            lo, hi = float(s["ST_low"].values[i]), float(s["ST_high"].values[i])
            outcome = "matters" if lo > min_st else "inert" if hi < min_st else "undecided"
            if _named(key):
                named_outcomes.append(outcome)
            ranked.append((float(s["ST"].values[i]), f, outcome))
            table.append([study, metric, f, key,
                          f"{g(float(s['S1'].values[i]))} [{g(float(s['S1_low'].values[i]))}, {g(float(s['S1_high'].values[i]))}]",
                          f"{g(float(s['ST'].values[i]))} [{g(lo)}, {g(hi)}]", outcome])
        ranked.sort(reverse=True)
        sentences.append(f"{study} ({metric}, N = {int(s.attrs['samples'])}): by ST "
                         + ", ".join(f"{f} {g(st)} ({o})" for st, f, o in ranked))
    as_verdict = {"matters": REPRODUCED, "inert": NOT, "undecided": UNDECIDED}
    verdict = unanimous([as_verdict[o] for o in named_outcomes]) if named_outcomes else PARTLY
    reason = (f"a factor matters when the 95% CI of its total index ST lies above {g(min_st)}; the thesis names "
              "α0, γ and the initial gains. " + "; ".join(sentences) + ".")
    return Result(verdict=verdict, reason=reason, table=table)
