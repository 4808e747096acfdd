"""Do the report's verdicts survive a change of seed? `python3 -m hmco.seed_agreement DIR1 DIR2 [DIR3 ...]`

Each DIR is a results folder of the same studies run with a different `study.seed` (the files
`.ci/reproduce` writes to results/). Every claim of data/thesis_reference.toml and
data/beyond_reference.toml is judged in every folder by the report's own rules (hmco.report.evaluate,
no figures), and a table of claim × folder says per claim:

* `agree`: the same verdict in every folder;
* `agree, with caveat: ...`: the decided verdicts (reproduced, partly, not reproduced) are the same,
  but some folders leave the claim undecided (a CI straddles a threshold; the span of verdicts it
  allows is shown) or pending — the seeds do not contradict each other, they differ in what they can
  tell;
* `DISAGREE`: two folders decide the claim differently — a verdict the noise of one seed decided.

Exit status: 0 when no claim disagrees, 1 when one does, 2 for bad usage (fewer than two folders, a
folder that does not exist).
"""
from __future__ import annotations

import argparse
import os
import sys

from . import render, report
from .rules.base import PENDING, UNDECIDED, decided, describe

AGREE, CAVEAT, DISAGREE = "agree", "agree, with caveat", "DISAGREE"


def agreement(verdicts, labels):
    """(AGREE | CAVEAT | DISAGREE, the table's words) of one claim's verdicts, one per folder."""
    names = [str(v) for v in verdicts]
    if len(set(names)) == 1:
        return AGREE, AGREE
    firm = {n for n in names if decided(n)}
    if len(firm) > 1:
        return DISAGREE, f"{DISAGREE}: " + " vs ".join(sorted(firm))
    open_ = [lab for lab, n in zip(labels, names) if not decided(n)]
    kinds = sorted({n for n in names if not decided(n)}, key=[UNDECIDED, PENDING].index)
    what = " or ".join(kinds)
    if firm:
        return CAVEAT, f"{CAVEAT}: {what} in {', '.join(open_)}, {next(iter(firm))} elsewhere"
    return CAVEAT, f"{CAVEAT}: {what} everywhere, decided nowhere"


def judge_all(dirs, reference, bench_dir, beyond):
    """{claim id: [verdict per folder]} and the claims in report order."""
    per_dir = [report.evaluate(d, reference, bench_dir, None, beyond)[0] for d in dirs]
    claims = [c for c, _ in per_dir[0]]
    verdicts = {c["id"]: [] for c in claims}
    for results in per_dir:
        for c, r in results:
            verdicts.setdefault(c["id"], []).append(r["verdict"])
    return claims, verdicts


def table(dirs, claims, verdicts):
    """(rows for render.md_table, whether any claim disagrees)."""
    labels = [os.path.normpath(d) for d in dirs]
    rows = [["claim", *labels, "seeds"]]
    bad = False
    for c in claims:
        vs = verdicts[c["id"]]
        status, words = agreement(vs, labels)
        bad |= status == DISAGREE
        rows.append([c["id"], *(describe(v) for v in vs), words])
    return rows, bad


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m hmco.seed_agreement", description=__doc__.split("\n")[0])
    ap.add_argument("results_dirs", nargs="+", metavar="RESULTS_DIR",
                    help="results folders of the same studies with different seeds (at least two)")
    ap.add_argument("--reference", default=report.DEFAULT_REFERENCE, help="claims file (default %(default)s)")
    ap.add_argument("--beyond", default=report.DEFAULT_BEYOND,
                    help="beyond-the-thesis claims file, '' for none (default %(default)s)")
    ap.add_argument("--bench-dir", default=report.DEFAULT_BENCH_DIR,
                    help="Google Benchmark JSON folder for the complexity claim (default %(default)s)")
    args = ap.parse_args(argv)
    if len(args.results_dirs) < 2:
        print("hmco.seed_agreement: RESULTS_DIR: give at least two folders (one per seed)", file=sys.stderr)
        return 2
    for d in args.results_dirs:
        if not os.path.isdir(d):
            print(f"hmco.seed_agreement: {d}: not a folder", file=sys.stderr)
            return 2
    for path in (args.reference, args.beyond):
        if path and not os.path.isfile(path):
            print(f"hmco.seed_agreement: {path}: no such claims file", file=sys.stderr)
            return 2
    claims, verdicts = judge_all(args.results_dirs, args.reference, args.bench_dir, args.beyond or None)
    rows, bad = table(args.results_dirs, claims, verdicts)
    print(render.md_table(rows))
    n_bad = sum(r[-1].startswith(DISAGREE) for r in rows[1:])
    n_caveat = sum(r[-1].startswith(CAVEAT) for r in rows[1:])
    print(f"\n{len(claims)} claims over {len(args.results_dirs)} seeds: {n_bad} disagree, {n_caveat} agree with a "
          "caveat (undecided or pending in some seeds), the rest agree.")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
