"""Reproduction report: `python -m hmco.report RESULTS_DIR -o report/`.

Reads the claims of data/thesis_reference.toml (engine/MODEL.md §8 as data), loads `<study>.h5` from
RESULTS_DIR for each claim, evaluates the claim's verdict rule (hmco.rules, one function per
`rule.kind`; thresholds come from the TOML), draws the figures into report/figures/ (hmco.figures),
and writes report/index.html (self-contained apart from those figure files, relative links) and
report/report.md (hmco.render). A claim whose study file is absent gets `pending` ("study X not
run"); the complexity claim reads Google Benchmark JSON (benches/results/*.json) and is pending
without it.

This module is the driver only; the names the rules and tests use (RULES, Result, the verdict
names, rule_complexity, read_policy_update_benchmarks, fit_complexity) are re-exported so that
`hmco.report.X` keeps working.
"""
from __future__ import annotations

import argparse
import os
import sys
import tomllib

from . import io, render
from .rules import (NOT, PARTLY, PENDING, REPRODUCED, RULES, UNDECIDED, VERDICTS, Result, fit_complexity,
                    read_policy_update_benchmarks, rule_complexity)
from .rules.base import pending

__all__ = ["DEFAULT_BENCH_DIR", "DEFAULT_REFERENCE", "NOT", "PARTLY", "PENDING", "REPRODUCED", "RULES", "Result",
           "UNDECIDED", "VERDICTS",
           "evaluate", "fit_complexity", "load_reference", "main", "read_policy_update_benchmarks", "rule_complexity",
           "write_report"]

_REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
DEFAULT_REFERENCE = os.path.join(_REPO, "data", "thesis_reference.toml")
DEFAULT_BENCH_DIR = os.path.join(_REPO, "benches", "results")
# The "Beyond the thesis" part (README "Beyond the thesis"): claims of the same form, judged after the thesis' claims.
DEFAULT_BEYOND = os.path.join(_REPO, "data", "beyond_reference.toml")


def load_reference(path=DEFAULT_REFERENCE):
    """The [[claim]] tables of the claims file."""
    with open(path, "rb") as f:
        ref = tomllib.load(f)
    return ref["claim"]


def _judge(claim, get, errors, bench_dir):
    """The Result of one claim; a claim that cannot be evaluated is pending with the reason why."""
    rule = claim["rule"]
    if rule["kind"] == "complexity":
        return rule_complexity(bench_dir, rule)
    files = [get(s) for s in claim["studies"]]
    missing = [s for s, ds in zip(claim["studies"], files) if ds is None]
    if missing:
        why = [f"study {s} not run" if s not in errors else f"study {s} unreadable ({errors[s]})"
               for s in missing]
        return pending("; ".join(why) + ".")
    try:
        return RULES[rule["kind"]](files, rule)
    except (KeyError, ValueError, IndexError) as e:
        return pending(f"cannot evaluate on these files ({type(e).__name__}: {e}); check that the studies "
                       "match the claim.")


def evaluate(results_dir, reference=DEFAULT_REFERENCE, bench_dir=DEFAULT_BENCH_DIR, figures_dir=None,
             beyond=DEFAULT_BEYOND):
    """Evaluate every claim (those of `beyond`, if it exists, after the thesis' ones, each marked
    claim["part"] = "beyond"); returns ([(claim, Result)], {study: figure records}, {study: error},
    {study: dataset or None})."""
    from . import figures as figmod

    cache, figs, errors = {}, {}, {}

    def get(study):  # each study file is loaded (and drawn) once, however many claims use it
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
    claims = list(load_reference(reference))
    if beyond and os.path.exists(beyond):
        claims += [dict(c, part="beyond") for c in load_reference(beyond)]
    for claim in claims:
        res = _judge(claim, get, errors, bench_dir)
        res.setdefault("table", [])
        out.append((claim, res))
    return out, figs, errors, cache


def write_report(results_dir, out_dir, reference=DEFAULT_REFERENCE, bench_dir=DEFAULT_BENCH_DIR,
                 draw_figures=True):
    """Write out_dir/index.html, out_dir/report.md and out_dir/figures/; returns the evaluated claims."""
    fig_dir = os.path.join(out_dir, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    results, figs, errors, cache = evaluate(results_dir, reference, bench_dir,
                                            fig_dir if draw_figures else None)
    studies = [(s, ds) for s, ds in cache.items() if ds is not None]
    page_html, page_md = render.pages(results, figs, errors, studies, results_dir, reference, out_dir)
    with open(os.path.join(out_dir, "index.html"), "w", encoding="utf-8") as f:
        f.write(page_html)
    with open(os.path.join(out_dir, "report.md"), "w", encoding="utf-8") as f:
        f.write(page_md)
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
