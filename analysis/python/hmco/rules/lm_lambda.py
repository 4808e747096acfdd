"""Beyond the thesis: over which λ of the LM rule (λ_t = λ0·decay^(t−1), engine/
MODEL.md §4) does "LM settles 3.20× faster than SGA" (thesis §6.3.1) hold? For every (λ0, decay) of
the study and every twist β, the lm_speedup test (hmco.rules.lm_speedup: each rule at its best α0,
the bootstrap CI of the SGA/LM ratio of median settle episodes judged whole, ratio_verdict) is
repeated on the cells of that λ. Per λ: unanimous over β (reproduced when every β is, not reproduced
when every β is, else partly; undecided when a β's CI leaves that open). Overall: unanimous over λ;
the reason names the λ where the claim holds, where it fails and where this replicate count cannot
tell."""
from __future__ import annotations

import numpy as np

from .. import io, stats
from .base import REPRODUCED, UNDECIDED, Result, g, unanimous
from .lm_speedup import _no_best, _ratio, best_alpha, ratio_verdict


def rule_lm_lambda(files, rule):
    ds = files[0]
    _, se = stats.settle(ds)
    kept = stats.kept_runs(ds)
    cells = ds["cell"].values.astype(int)
    beta = io.per_cell(ds, "scenario.twist_deg").astype(float)
    alpha = io.per_cell(ds, "learning.alpha0").astype(float)
    lam0 = io.per_cell(ds, "learning.lm_lambda0").astype(float)
    decay = io.per_cell(ds, "learning.lm_lambda_decay").astype(float)
    t = rule["thesis_ratio"]
    table = [["λ0", "decay", "β [deg]", f"best α0 {rule['slower']} / {rule['faster']}",
              "median settle episodes", "ratio (95% CI)", "verdict"]]
    groups = {REPRODUCED: [], UNDECIDED: [], "fails": []}
    per_lambda = []
    for l0 in sorted(set(lam0)):
        for d in sorted(set(decay)):
            lam_sel = np.isclose(lam0, l0) & np.isclose(decay, d)
            verdicts = []
            for b in sorted(set(beta)):
                sel = lam_sel & np.isclose(beta, b)
                slow = best_alpha(ds, rule, rule["slower"], sel, se)
                fast = best_alpha(ds, rule, rule["faster"], sel, se)
                if slow[0] is None or fast[0] is None:
                    v, _ = _no_best(rule, slow, fast, b)
                    verdicts.append(v)
                    table.append([g(l0), g(d), g(b), "none" if slow[0] is None else g(alpha[slow[0]]),
                                  "n/a", "n/a", v])
                    continue
                r, lo, hi = _ratio(ds, rule, se, (cells == slow[0]) & kept, (cells == fast[0]) & kept)
                v, _ = ratio_verdict(r, lo, hi, rule)
                verdicts.append(v)
                table.append([g(l0), g(d), g(b), f"{g(alpha[slow[0]])} / {g(alpha[fast[0]])}",
                              f"{slow[1]:.4g} / {fast[1]:.4g}", f"{r:.2f} [{lo:.2f}, {hi:.2f}]", v])
            v = unanimous(verdicts)
            per_lambda.append(v)
            groups[v if v in (REPRODUCED, UNDECIDED) else "fails"].append(f"(λ0 {g(l0)}, decay {g(d)}: {v})")
    verdict = unanimous(per_lambda)
    reason = (f"judged by the 95% bootstrap CI of each β's ratio, the {t:g}× claim holds (every β) for "
              f"{', '.join(groups[REPRODUCED]) or 'no λ'}; it does not for {', '.join(groups['fails']) or 'no λ'}"
              + (f"; this replicate count cannot tell for {', '.join(groups[UNDECIDED])} (a ratio CI straddles 1 or an "
                 f"edge of {t:g} ± {100 * rule['rel_tol']:.0f}%)" if groups[UNDECIDED] else "")
              + ". hmco's defaults are λ0 = 0.1, decay = 0.9.")
    return Result(verdict=verdict, reason=reason, table=table)
