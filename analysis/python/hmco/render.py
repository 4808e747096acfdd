"""The report's pages: the evaluated claims as report/index.html and report/report.md.

Only presentation lives here — the verdicts, reasons and tables come from hmco.rules, the figures
from hmco.figures — so the two formats show the same content in the same order.
"""
from __future__ import annotations

import html
import os

from . import io
from .rules.base import VERDICTS, describe

_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
h1{font-size:1.6em} h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ccc;padding-bottom:.2em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em} td,th{border:1px solid #ccc;padding:.25em .5em;text-align:left}
th{background:#f3f3f3} .v{white-space:nowrap;font-weight:bold;padding:.1em .5em;border-radius:.3em;color:#fff}
img{max-width:100%;border:1px solid #eee;margin:.4em 0} .meta{color:#555;font-size:.9em}
"""


def _vclass(v):
    return v.replace(" ", "-")


def _css():
    """The page's style: the fixed rules and one badge colour per verdict (hmco.rules.base.VERDICTS)."""
    return _CSS + " ".join(f".{_vclass(v)}{{background:{colour}}}" for v, (colour, _) in VERDICTS.items()) + "\n"


def verdict_counts(results):
    """[(verdict, how many claims have it)] in VERDICTS order, verdicts no claim has left out."""
    have = [str(r["verdict"]) for _, r in results]
    return [(v, have.count(v)) for v in VERDICTS if have.count(v)]


def legend_rows():
    """The verdicts and what each means (hmco.rules.base.VERDICTS), header first."""
    return [["verdict", "meaning"]] + [[v, meaning] for v, (_, meaning) in VERDICTS.items()]


def html_table(rows):
    """rows (first = header) as an HTML table, every cell escaped; "" for no rows."""
    if not rows:
        return ""
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in rows[0])
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in rows[1:])
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def md_table(rows):
    """rows (first = header) as a Markdown table, "|" escaped; "" for no rows."""
    if not rows:
        return ""
    esc = lambda c: str(c).replace("|", "\\|")  # noqa: E731
    lines = ["| " + " | ".join(esc(c) for c in rows[0]) + " |", "|" + "---|" * len(rows[0])]
    lines += ["| " + " | ".join(esc(c) for c in r) + " |" for r in rows[1:]]
    return "\n".join(lines)


def claim_figures(claim, figs):
    """The figure records a claim lists, in its order, from the studies it is tested by."""
    chosen = []
    for study in claim["studies"]:
        by_name = {f["name"]: f for f in figs.get(study, [])}
        for name in claim.get("figures", []):
            if name in by_name:
                chosen.append(by_name[name])
    return chosen


def study_rows(studies):
    """Provenance table of the loaded study files [(study, ds)]."""
    rows = [["file", "study_name", "runs", "cells", "scenario", "hmco", "git commit", "created"]]
    for s, ds in studies:
        rows.append([f"{s}.h5", io.study_name(ds), ds.sizes["run"], io.n_cells(ds), io.scenario_kind(ds),
                     ds.attrs.get("hmco_version", ""), ds.attrs.get("git_commit", ""), ds.attrs.get("created_utc", "")])
    return rows


def pages(results, figs, errors, studies, results_dir, reference, out_dir):
    """(index.html text, report.md text) of the evaluated claims [(claim, Result)]; figure links are
    relative to out_dir so the folder can be moved."""
    rel = lambda p: os.path.relpath(p, out_dir).replace(os.sep, "/")  # noqa: E731
    provenance = study_rows(studies)
    summary = [["claim", "verdict", "source"]] + [[c["title"], r["verdict"], c["source"]] for c, r in results]

    h = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>hmco reproduction report</title>"
         f"<style>{_css()}</style></head><body>", "<h1>hmco — reproduction of the thesis' claims</h1>",
         f"<p class='meta'>Results folder: {html.escape(os.path.abspath(results_dir))}. Claims: "
         f"{html.escape(os.path.relpath(reference))}. Verdict rules: hmco.report, thresholds in the claims "
         "file.</p>"]
    md = ["# hmco — reproduction of the thesis' claims", "",
          f"Results folder: `{os.path.abspath(results_dir)}`. Claims: `{os.path.relpath(reference)}`.", ""]
    counts = ", ".join(f"{n} {v}" for v, n in verdict_counts(results))
    h.append(f"<h2>Summary</h2><p>{html.escape(counts)}.</p>"
             "<table><thead><tr><th>claim</th><th>verdict</th><th>source</th></tr></thead><tbody>")
    for c, r in results:
        h.append(f"<tr><td><a href='#{c['id']}'>{html.escape(c['title'])}</a></td><td><span class='v "
                 f"{_vclass(r['verdict'])}'>{r['verdict']}</span></td><td>{html.escape(c['source'])}</td></tr>")
    h.append("</tbody></table>")
    intervals = ("Every verdict compares the 95% confidence interval of its statistic with the claim's threshold, "
                 "never the point value; each cell's interval comes from its own kept runs.")
    h.append(f"<p class='meta'>{html.escape(intervals)}</p>"
             + "<table><thead><tr><th>verdict</th><th>meaning</th></tr></thead><tbody>"
             + "".join(f"<tr><td><span class='v {_vclass(v)}'>{html.escape(v)}</span></td><td>{html.escape(m)}</td></tr>"
                       for v, m in legend_rows()[1:]) + "</tbody></table>")
    md += ["## Summary", "", counts + ".", "", md_table(summary), "", intervals, "", md_table(legend_rows()), ""]
    if studies:
        h.append("<h2>Study files</h2>" + html_table(provenance))
        md += ["## Study files", "", md_table(provenance), ""]
    for s, e in errors.items():
        h.append(f"<p class='meta'>Unreadable: {html.escape(e)}</p>")
        md.append(f"Unreadable: {e}\n")

    beyond_started = False
    for c, r in results:
        if c.get("part") == "beyond" and not beyond_started:  # questions the thesis could not ask
            beyond_started = True
            intro = ("Questions the thesis could not ask (data/beyond_reference.toml): each claim is a "
                     "hypothesis; reproduced = the data support it, not reproduced = they refute it, "
                     "partly = true over part of the range, undecided = the intervals cannot tell yet.")
            h.append(f"<h1 id='beyond'>Beyond the thesis</h1><p class='meta'>{html.escape(intro)}</p>")
            md += ["# Beyond the thesis", "", intro, ""]
        h.append(f"<h2 id='{c['id']}'>{html.escape(c['title'])} <span class='v {_vclass(r['verdict'])}'>"
                 f"{r['verdict']}</span></h2>")
        h.append(f"<p><b>Thesis</b> ({html.escape(c['source'])}): {html.escape(c['statement'])} "
                 f"<i>Thesis value:</i> {html.escape(c['thesis_value'])}.</p>")
        h.append(f"<p><b>Verdict: {html.escape(describe(r['verdict']))}.</b> {html.escape(r['reason'])}</p>")
        studies_txt = ", ".join(c["studies"]) or "benchmarks"
        h.append(f"<p class='meta'>Tested by: {html.escape(studies_txt)} (rule {html.escape(c['rule']['kind'])}).</p>")
        h.append(html_table(r["table"]))
        md += [f"## {c['title']}", "", f"**Verdict: {describe(r['verdict'])}.** {r['reason']}", "",
               f"Thesis ({c['source']}): {c['statement']} Thesis value: {c['thesis_value']}.", "",
               f"Tested by: {studies_txt} (rule `{c['rule']['kind']}`).", ""]
        if r["table"]:
            md += [md_table(r["table"]), ""]
        for f in claim_figures(c, figs):
            h.append(f"<figure><a href='{rel(f['svg'])}'><img src='{rel(f['png'])}' alt='{html.escape(f['title'])}'>"
                     f"</a><figcaption class='meta'>{html.escape(f['title'])}</figcaption></figure>")
            md += [f"![{f['title']}]({rel(f['png'])})", ""]
    h.append("</body></html>")
    return "\n".join(h), "\n".join(md)
