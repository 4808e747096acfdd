"""Hyper-parameter claims (config_match): the presets use the thesis' values and run count."""
from __future__ import annotations

import numpy as np

from .. import io
from .base import NOT, PARTLY, REPRODUCED, Result, g
from .seesaw_params import duo_sigma_pairs


def rule_config_match(files, rule):
    """Every key of `expect` (and the initial Σ, or the duo's Σ pairs) must equal the thesis' value
    in every file: a mismatch → not reproduced; all equal but fewer runs per cell → partly."""
    mismatches, runs_short = [], []
    table = [["study", "key", "thesis", "file"]]
    for ds in files:
        study = io.study_name(ds)
        for key, want in rule.get("expect", {}).items():
            try:
                vals = np.unique(io.per_run(ds, key).astype(float))
            except KeyError:
                mismatches.append(f"{study}: {key} missing")
                table.append([study, key, g(want, 6), "missing"])
                continue
            ok = np.allclose(vals, want, rtol=rule.get("rel_tol", 1e-6))
            table.append([study, key, g(want, 6), ", ".join(g(v, 6) for v in vals) + ("" if ok else " ✗")])
            if not ok:
                mismatches.append(f"{study}: {key} = {', '.join(g(v, 6) for v in vals)} (thesis {g(want, 6)})")
        if "expect_sigma" in rule:
            sig = np.unique(ds["sigma"].values[:, 0, :])
            sig = sig[np.isfinite(sig)]
            ok = set(np.round(sig, 9)) == set(np.round(rule["expect_sigma"], 9))
            table.append([study, "Σ (initial)", ", ".join(g(s) for s in rule["expect_sigma"]),
                          ", ".join(g(s) for s in sig) + ("" if ok else " ✗")])
            if not ok:
                mismatches.append(f"{study}: Σ = {', '.join(g(s) for s in sig)}")
        if "expect_sigma_pairs" in rule:
            have = {tuple(np.round(p, 9)) for p in duo_sigma_pairs(ds)}
            want = {tuple(np.round(p, 9)) for p in rule["expect_sigma_pairs"]}
            ok = want <= have  # extra pairs (e.g. (2, 2)) are allowed
            table.append([study, "(Σ_p, Σ_d) pairs", str(sorted(want)), str(sorted(have)) + ("" if ok else " ✗")])
            if not ok:
                mismatches.append(f"{study}: Σ pairs {sorted(have)}")
        n = int(io.config_value(io.config(ds), rule["runs_key"]))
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
