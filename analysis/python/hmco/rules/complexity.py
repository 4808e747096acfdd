"""Cost claim (complexity): T = O(M·N·max(K, H)), "H has no impact when K > H" (thesis §4.4.2),
judged on bench_policy_update's Google Benchmark JSON with the shared fit of hmco.complexity_fit."""
from __future__ import annotations

import glob
import math
import json
import os

from ..complexity_fit import cpu_seconds_per_update, exponent_text, fit_power_law, fit_thesis_regime, k_above_h
from .. import stats
from .base import NOT, PARTLY, PENDING, REPRODUCED, Result, ci_text, g, over_ci, unanimous

_RANK = {"median": 0, "mean": 1, None: 2}  # which entry of a (K, H) wins; stddev/cv never


def _entries(data):
    """The benchmark entries of one JSON file: Google Benchmark's top-level "benchmarks" list, or
    benches/run_all's summary, which keeps them under "raw"."""
    entries = data.get("benchmarks")
    if entries is None and isinstance(data.get("raw"), dict):
        entries = list(data["raw"].values())
    return [b for b in entries or [] if isinstance(b, dict)]


def read_policy_update_benchmarks(bench_dir, prefix="policy_update/", support=0):
    """[(K, H, CPU seconds per update)] of the rbf features with `support` (0 = dense; entries
    without a support field, from before it existed, are dense) from every *.json in bench_dir.

    Per (K, H) the median aggregate wins, then the mean, then the average of plain iterations;
    stddev/cv aggregates are ignored; between files of the same rank the newest wins (files are read
    newest first by name: run_all names them <date>-<cpu>). The time is complexity_fit.cpu_seconds_per_update, the one the
    benchmark summary fits too.
    """
    best = {}
    for path in sorted(glob.glob(os.path.join(bench_dir, "*.json")), reverse=True):
        try:
            with open(path) as f:
                data = json.load(f)
        except (OSError, json.JSONDecodeError):
            continue
        for b in _entries(data):
            name = b.get("run_name", b.get("name", ""))
            if not name.startswith(prefix):
                continue
            agg = b.get("aggregate_name") if b.get("run_type") == "aggregate" else None
            if agg not in _RANK:
                continue
            fields = dict(part.split(":", 1) for part in name[len(prefix):].split("/") if ":" in part)
            try:
                K, H = float(fields["K"]), float(fields["H"])
                if float(fields.get("support", 0)) != support:
                    continue
            except (KeyError, ValueError):
                continue
            t = cpu_seconds_per_update(b)
            if t is None:
                continue
            r = _RANK[agg]
            if (K, H) not in best or r < best[(K, H)][0]:
                best[(K, H)] = (r, [t])
            elif r == best[(K, H)][0] and r == 2:
                best[(K, H)][1].append(t)
    return [(K, H, sum(ts) / len(ts)) for (K, H), (_, ts) in sorted(best.items())]


def fit_complexity(points):
    """(a, b, c) of log T = a + b log K + c log H over points, or None if underdetermined."""
    fit = fit_power_law(points)
    return None if fit is None else fit.coef


def _judge(points, rule, label, predicted):
    """(verdict, table rows, sentence) of one feature family's points."""
    full, sub = fit_power_law(points), fit_thesis_regime(points)
    n_sub = len(k_above_h(points))
    rows = []
    for n, which, fit in ((len(points), "all", full), (n_sub, "K > H", sub)):
        if fit:
            a, b, c = fit.coef
            rows.append([label, n, which, g(a), exponent_text(b, fit.se[1]), exponent_text(c, fit.se[2])])
    fit = sub or full
    if fit is None:
        return PENDING, rows, f"{label}: {len(points)} timings do not determine a fit in K and H"
    lo, hi = exponent_ci(fit)
    nim, lin = rule["no_impact_max"], rule["linear_min"]
    v = over_ci(lo, hi, lambda c: REPRODUCED if abs(c) <= nim else NOT if c >= lin else PARTLY, (-nim, nim, lin))
    n_fit = n_sub if sub else len(points)
    return v, rows, (f"{label} ({predicted} predicted): {n_fit} of {len(points)} timings"
                     f"{' with K > H' if sub else ''}, T ∝ {fit.exponents()}, c {ci_text(fit.c, lo, hi, 2)} (95% t CI) → {v}")


def exponent_ci(fit):
    """(lo, hi): the 95% t interval c ± t_{n−3}·se(c) of the fitted exponent of H (NaN without a
    residual degree of freedom)."""
    dof = fit.n - 3
    if dof <= 0 or not math.isfinite(fit.se[2]):
        return (math.nan, math.nan)
    half = stats.t_quantile(0.5 + stats.LEVEL / 2, dof) * fit.se[2]
    return (fit.c - half, fit.c + half)


def rule_complexity(bench_dir, rule):
    """The exponent c of H fitted where K > H decides, per feature family (`families` of the rule:
    dense and compact rbf features, each from its `min_h` on; without it, dense only), by its 95% t CI:
    |c| ≤ no_impact_max → reproduced, c ≥ linear_min (cost ∝ H) → not reproduced, between → partly, each
    only when the whole CI is there (else undecided). Without K > H points the fit over
    all points stands in. Overall: the families' verdicts, unanimous (a family without timings is
    left out; none → pending)."""
    families = rule.get("families") or [{"label": "dense", "support": 0, "predicted": "O(K·H)"}]
    table = [["features", "points", "fit", "a", "b (exponent of K)", "c (exponent of H)"]]
    verdicts, sentences = [], []
    for fam in families:
        points = read_policy_update_benchmarks(bench_dir, rule["benchmark_prefix"], fam["support"]) if bench_dir else []
        points = [p for p in points if p[1] >= fam.get("min_h", 0)]
        if not points:
            sentences.append(f"{fam['label']}: no timings")
            continue
        v, rows, sentence = _judge(points, rule, fam["label"], fam["predicted"])
        table += rows
        sentences.append(sentence)
        if v != PENDING:
            verdicts.append(v)
    if not verdicts:
        return Result(verdict=PENDING, table=table,
                      reason=f"benchmark results not found or insufficient ({bench_dir}/*.json with "
                             f"{rule['benchmark_prefix']}K:…/H:… entries; " + "; ".join(sentences) +
                             "); run the benchmarks first.")
    reason = ("Fit of the time per update (CPU time where reported) log T = a + b log K + c log H; the thesis "
              "expects H^0 when K > H. " + "; ".join(sentences) + ".")
    return Result(verdict=unanimous(verdicts), reason=reason, table=table)
