"""Thesis figures from hmco result files: `python -m hmco.figures FILE.h5... -o DIR`.

For each file, the figures that fit its scenario (PNG + SVG, matplotlib Agg backend): those of its
module hmco.scenarios.<kind> (its docstring lists them; hmco/scenarios/__init__.py the hooks), or for
a scenario without one (a plugin's) reward, learned parameters and gradients per update, from the
outputs every file has. The helpers below (_grid, _cells, _save, _reward, _grad, ...) are the
scenario modules' too.
A study with more than `max_cells` cells (a sweep) gets summary figures over its sweep axes instead.
Per-update figures draw every run that has a trace (how a run diverged is part of what they show);
statistics of final values (median gains of the response, k_d*, the sweep summaries) are over the
kept runs (hmco.stats.kept_runs), like hmco.summary and the report's rules.
"""
from __future__ import annotations

import argparse
import itertools
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from . import design_figures, io, scenarios, stats  # noqa: E402
from .rules.base import per_cell_or as rules_per_cell  # noqa: E402

MAX_CELLS = 6


class Figure(dict):
    """{"name", "png", "svg", "title", "thesis"} of one written figure."""


def _wrap(title, width=110):
    return textwrap.fill(title, width)


def _col_quantiles(a, qs=(0.25, 0.5, 0.75)):
    """Per-column quantiles of the finite values (NaN where a column has none), no warnings."""
    a = np.asarray(a, float)
    out = np.full((len(qs), a.shape[1]), np.nan)
    for j in range(a.shape[1]):
        col = a[:, j][np.isfinite(a[:, j])]
        if col.size:
            out[:, j] = np.quantile(col, qs)
    return out


def _median_band(ax, x, values, color, label, band_label=None, alpha=0.25):
    """The per-update median of `values` (runs × updates) as a line and its IQR as a band."""
    q = _col_quantiles(values)
    ax.plot(x, q[1], color=color, lw=1.6, label=label)
    ax.fill_between(x, q[0], q[2], color=color, alpha=alpha, lw=0, label=band_label)


def _col_mean_ci(a):
    a = np.asarray(a, float)
    out = np.full((3, a.shape[1]), np.nan)
    for j in range(a.shape[1]):
        m, lo, hi = stats.t_mean_ci(a[:, j])
        out[:, j] = (m, lo, hi)
    return out


def _save(fig, outdir, study, key, title, thesis):
    os.makedirs(outdir, exist_ok=True)
    base = os.path.join(outdir, f"{study}_{key}")
    fig.savefig(base + ".png", dpi=100)
    fig.savefig(base + ".svg")
    plt.close(fig)
    return Figure(name=key, png=base + ".png", svg=base + ".svg", title=title, thesis=thesis)


def _grid(n, w=4.6, h=3.4):
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(w * cols, h * rows + 0.6), squeeze=False,
                             layout="constrained")
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    return fig, axes.ravel()[:n]


def _cells(ds):
    cells = ds["cell"].values.astype(int)
    return [(c, cells == c) for c in range(io.n_cells(ds))]


def _cell_title(ds, c, m):
    lab = io.cell_label(ds, c)
    return f"{lab + ' — ' if lab else ''}{int(m.sum())} runs"


def _valid_updates(ds, m):
    """Largest trace row any run of the mask uses, +1."""
    return int(ds["n_updates"].values[m].max()) + 1 if m.any() else 1


def _reward(ds, outdir, study, thesis):
    fig, ax = plt.subplots(figsize=(7, 4.2), layout="constrained")
    for i, (c, m) in enumerate(_cells(ds)):
        U = _valid_updates(ds, m)
        mean, lo, hi = _col_mean_ci(ds["return_mean"].values[m][:, :U])
        x = np.arange(U)
        lab = io.cell_label(ds, c) or "all runs"
        ax.plot(x, mean, lw=1.6, label=f"{lab} ({int(m.sum())} runs)", color=f"C{i}")
        ax.fill_between(x, lo, hi, alpha=0.2, color=f"C{i}", lw=0)
    ax.set_xlabel("policy update t")
    ax.set_ylabel("mean return G of the loop (expected long-term reward)")
    ax.legend(fontsize=8, title="mean, band = 95% t CI", title_fontsize=8)
    title = f"{study}: expected long-term reward per update ({ds.sizes['run']} runs)" + (f" — thesis Fig. {thesis}" if thesis else "")
    ax.set_title(_wrap(title, int(ax.figure.get_figwidth() * 12)), fontsize=9)
    return _save(fig, outdir, study, "reward", title, thesis)


def _grad(ds, outdir, study, thesis):
    names = [str(n) for n in ds["param_name"].values]
    units = [str(u) for u in ds["param_units"].values]
    cells = _cells(ds)
    fig, axes = _grid(len(cells))
    for ax, (c, m) in zip(axes, cells):
        U = _valid_updates(ds, m)
        x = np.arange(U)
        for p, name in enumerate(names):
            g = ds["grad"].values[m][:, :U, p]
            if len(names) == 1:
                for r in range(min(g.shape[0], 100)):
                    ax.plot(x, g[r], color="0.6", lw=0.5, alpha=0.5, label="runs" if r == 0 else None)
            _median_band(ax, x, g, f"C{p}", f"{name}: median", f"{name}: IQR")
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xlabel("policy update t")
        unit = units[0] if len(set(units)) == 1 else "param unit"
        ax.set_ylabel(f"gradient estimate g [return per {unit}]")
        ax.set_title(_cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=7)
    title = f"{study}: policy-gradient estimate per update ({ds.sizes['run']} runs)" + (f" — thesis Fig. {thesis}" if thesis else "")
    fig.suptitle(_wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return _save(fig, outdir, study, "gradient", title, thesis)


def _params_per_update(ds, outdir, study):
    """Any scenario: each learned parameter per update, median and IQR band per cell."""
    names = [str(n) for n in ds["param_name"].values]
    units = [str(u) for u in ds["param_units"].values]
    cells = _cells(ds)
    fig, axes = _grid(len(cells))
    for ax, (c, m) in zip(axes, cells):
        U = _valid_updates(ds, m)
        x = np.arange(U)
        for p, name in enumerate(names[:10]):
            _median_band(ax, x, ds["theta"].values[m][:, :U, p], f"C{p}", f"{name} median [{units[p]}]")
        ax.set_xlabel("policy update t")
        ax.set_ylabel("learned parameter (median, IQR band)")
        ax.set_title(_cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=7)
    title = f"{study}: learned parameters per update ({ds.sizes['run']} runs)"
    fig.suptitle(_wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return _save(fig, outdir, study, "params", title, "")


# ------------------------------------------------------------------------------------------------
# Sweeps (many cells): metric against one numeric axis, panels and series over the others.

def _axis_layout(ds):
    axes = io.sweep_axes(ds)
    distinct = {a: list(dict.fromkeys(ds[a].values.tolist())) for a in axes}
    numeric = [a for a in axes if np.issubdtype(ds[a].dtype, np.number)]
    x = max(numeric or axes, key=lambda a: len(distinct[a]))
    rest = [a for a in axes if a != x]
    small = [a for a in rest if len(distinct[a]) <= 5]
    panel = max(small, key=lambda a: len(distinct[a])) if small else None
    series = [a for a in rest if a != panel]
    return x, panel, series, distinct


def _sweep_metrics(ds):
    """{metric name: (per-cell values, per-cell (lo, hi) or None, y label, reference per cell or None)}:
    the scenario module's sweep_metrics of hmco.summary(ds), else final θ and return."""
    s = stats.summary(ds)
    mod = scenarios.module(io.scenario_kind(ds))
    if hasattr(mod, "sweep_metrics"):
        return mod.sweep_metrics(ds, s)

    def median_iqr(t, name):
        return t[f"{name}_median"].values, np.column_stack([t[f"{name}_q1"].values, t[f"{name}_q3"].values])

    out = {}
    for p, n in enumerate(str(n) for n in s["param_name"].values[:10]):
        out[f"final_{n}"] = (*median_iqr(s.isel(param=p), "theta_final"), f"final {n} (median, IQR)", None)
    out["return_final"] = (*median_iqr(s, "return_final"), "mean return of the last loop (median, IQR)", None)
    return out


def _sweep_figures(ds, outdir, study):
    x, panel, series, distinct = _axis_layout(ds)
    metrics = _sweep_metrics(ds)
    xs = ds[x].values
    panels = distinct[panel] if panel else [None]
    combos = list(itertools.product(*[distinct[a] for a in series])) if series else [()]
    figs = []
    for key, (val, band, ylabel, ref) in metrics.items():
        fig, axes = _grid(len(panels), w=5.0, h=3.6)
        for ax, pv in zip(axes, panels):
            for i, combo in enumerate(combos):
                sel = np.ones(len(xs), bool)
                if panel:
                    sel &= ds[panel].values == pv
                for a, v in zip(series, combo):
                    sel &= ds[a].values == v
                idx = np.flatnonzero(sel)
                if not idx.size:
                    continue
                order = idx[np.argsort(xs[idx], kind="stable")]
                lab = ", ".join(f"{a}={v:g}" if isinstance(v, float) else f"{a}={v}"
                                for a, v in zip(series, combo)) or "all"
                xv = xs[order].astype(float) if np.issubdtype(xs.dtype, np.number) else xs[order]
                if band is not None:
                    yerr = np.abs(np.vstack([val[order] - band[order, 0], band[order, 1] - val[order]]))
                    ax.errorbar(xv, val[order], yerr=yerr, marker="o", ms=3, lw=1.2, capsize=2,
                                color=f"C{i % 10}", label=lab)
                else:
                    ax.plot(xv, val[order], marker="o", ms=3, lw=1.2, color=f"C{i % 10}", label=lab)
                if ref is not None and i == 0:
                    ax.plot(xv, ref[order], "k--", lw=1, label="critical damping")
            if np.issubdtype(xs.dtype, np.number):
                positive = xs.astype(float) > 0
                if positive.all() and xs.astype(float).max() / xs.astype(float).min() >= 100:
                    ax.set_xscale("log")
                    # Plain tick labels: log axes otherwise use mathtext ("10^k"), whose parser
                    # emits pyparsing warnings on first use with Debian's pyparsing.
                    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
                    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            unit = " [deg]" if x.endswith("_deg") else ""
            ax.set_xlabel(f"{x}{unit}")
            ax.set_ylabel(ylabel)
            ax.set_title(f"{panel} = {pv}" if panel else study, fontsize=9)
            ax.legend(fontsize=6)
        title = f"{study}: {ylabel} per cell ({io.n_cells(ds)} cells, {ds.sizes['run']} runs)"
        fig.suptitle(_wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
        figs.append(_save(fig, outdir, study, f"sweep_{key}", title, ""))
    return figs


# ------------------------------------------------------------------------------------------------

def figures_for(ds, outdir, max_cells=MAX_CELLS):
    """Draw the figures that fit the dataset's scenario into outdir; returns the Figure records."""
    study = io.study_name(ds)
    mod = scenarios.module(io.scenario_kind(ds))
    figs = []
    if hasattr(mod, "extra_figures"):  # drawn whatever the number of cells
        figs += mod.extra_figures(ds, outdir, study)
    if "design_method" in ds.attrs:  # design points are not a grid: no per-cell or sweep figures
        if design_figures.has_indices(ds):
            figs += design_figures.sensitivity_figure(ds, outdir, study, _save, _grid)
        return figs
    if io.n_cells(ds) > max_cells and io.sweep_axes(ds):
        figs += _sweep_figures(ds, outdir, study)
        return figs
    if hasattr(mod, "cell_figures"):
        figs += mod.cell_figures(ds, outdir, study)
    else:  # a scenario without figures of its own: what every file has
        figs += [_reward(ds, outdir, study, ""), _params_per_update(ds, outdir, study), _grad(ds, outdir, study, "")]
    return figs


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m hmco.figures", description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="+", help="hmco result files (.h5)")
    ap.add_argument("-o", "--out", required=True, help="output folder")
    ap.add_argument("--max-cells", type=int, default=MAX_CELLS,
                    help="studies with more cells get sweep summary figures (default %(default)s)")
    args = ap.parse_args(argv)
    status = 0
    for f in args.files:
        try:
            ds = io.load(f)
        except io.FormatError as e:
            print(f"hmco.figures: {e}", file=sys.stderr)
            status = 2
            continue
        for fig in figures_for(ds, args.out, args.max_cells):
            print(fig["png"])
    return status


if __name__ == "__main__":
    sys.exit(main())
