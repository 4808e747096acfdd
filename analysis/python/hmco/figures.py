"""Thesis figures from hmco result files: `python -m hmco.figures FILE.h5... -o DIR`.

For each file, the figures that fit its scenario (PNG + SVG, matplotlib Agg backend):
joystick — θ traces of 10 runs (thesis Fig. 5.2), box plots of θ per update with the true β marked
(5.4, 5.5, 6.1, 6.2; wrapped to the alias of β nearest each run, and raw), expected long-term reward
per update per cell, e.g. fixed vs random start (5.3), gradient per update (5.6);
seesaw — reward per update (5.9, 5.15), ζ per update (5.10, 5.11, 5.16), learned gains per update
against critical damping, gradients (5.12, 5.17, 5.18), time responses from the median learned gains
(5.13, 5.19; the deterministic semi-implicit Euler rollout of hmco.stats.rollout);
any other scenario (a plugin's) — reward, learned parameters and gradients per update, from the
outputs every file has.
A study with more than `max_cells` cells (a sweep) gets summary figures over its sweep axes instead.
Per-update figures draw every run that has a trace (how a run diverged is part of what they show);
statistics of final values (median gains of the response, k_d*, the sweep summaries) are over the
kept runs (hmco.stats.kept_runs), like hmco.stats.cell_table and the report's rules.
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

from . import io, stats  # noqa: E402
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


# ------------------------------------------------------------------------------------------------
# Joystick

def _joystick_traces(ds, outdir, study, n_show=10):
    cells = _cells(ds)
    fig, axes = _grid(len(cells))
    beta = np.degrees(stats.joystick_beta_rad(ds))
    for ax, (c, m) in zip(axes, cells):
        idx = np.flatnonzero(m)[:n_show]
        U = _valid_updates(ds, m)
        for j, r in enumerate(idx):
            ax.plot(np.arange(U), np.degrees(ds["theta"].values[r, :U, 0]), lw=1,
                    label="runs" if j == 0 else None, color=plt.cm.viridis(j / max(len(idx) - 1, 1)))
        b = beta[idx[0]] if idx.size else np.nan
        trace = stats.joystick_beta_trace_deg(ds, int(idx[0]), U) if idx.size else np.full(U, np.nan)
        if np.all(trace == trace[0]):
            ax.axhline(b, color="k", ls="--", lw=1.2, label=f"true β = {b:g}°")
        else:  # a task that changes (engine/MODEL.md §6.5): β after each update
            ax.step(np.arange(U), trace, where="post", color="k", ls="--", lw=1.2,
                    label=f"true β: {trace[0]:g}° → {trace[-1]:g}°")
        ax.set_xlabel("policy update t")
        ax.set_ylabel("θ [deg]")
        ax.set_title(_cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=8, loc="best")
    title = f"{study}: θ of {min(n_show, int(max(m.sum() for _, m in cells)))} runs per cell " \
            f"({ds.sizes['run']} runs) — thesis Fig. 5.2"
    fig.suptitle(_wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return _save(fig, outdir, study, "theta_traces", title, "5.2")


def _joystick_box(ds, outdir, study, wrapped, every=5):
    cells = _cells(ds)
    fig, axes = _grid(len(cells), w=5.2)
    beta_all = stats.joystick_beta_rad(ds)
    for ax, (c, m) in zip(axes, cells):
        U = _valid_updates(ds, m)
        ups = np.arange(0, U, every)
        if ups[-1] != U - 1:
            ups = np.append(ups, U - 1)
        th = ds["theta"].values[m][:, :, 0]
        beta = beta_all[m][0] if m.any() else 0.0
        if wrapped:
            th = beta + stats.wrap_rad(th - beta)
        data = [np.degrees(th[:, u][np.isfinite(th[:, u])]) for u in ups]
        keep = [i for i, d in enumerate(data) if d.size]
        ax.boxplot([data[i] for i in keep], positions=ups[keep], widths=every * 0.6, manage_ticks=False,
                   flierprops=dict(marker=".", markersize=3))
        ax.axhline(np.degrees(beta), color="tab:red", ls="--", lw=1)
        ax.plot([ups[-1] + every], [np.degrees(beta)], "x", color="tab:red", ms=9, mew=2,
                label=f"true β = {np.degrees(beta):g}°")
        ax.set_xlim(-every, ups[-1] + 2 * every)
        ax.set_xlabel("policy update t (every %d-th shown)" % every)
        ax.set_ylabel("θ [deg]" + (" (nearest alias of β)" if wrapped else " (raw)"))
        ax.set_title(_cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=8, loc="best")
    how = "θ wrapped to the alias β + k·360° nearest each run" if wrapped else "raw θ (not wrapped)"
    title = f"{study}: θ per update, {how} ({ds.sizes['run']} runs) — thesis Figs. 5.4, 5.5, 6.1, 6.2"
    fig.suptitle(_wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return _save(fig, outdir, study, "theta_box_wrapped" if wrapped else "theta_box_raw", title,
                 "5.4 5.5 6.1 6.2")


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


# ------------------------------------------------------------------------------------------------
# Seesaw

def _seesaw_zeta(ds, outdir, study):
    cells = _cells(ds)
    fig, axes = _grid(len(cells))
    for ax, (c, m) in zip(axes, cells):
        U = _valid_updates(ds, m)
        x = np.arange(U)
        z = ds["zeta"].values[m][:, :U]
        for r in range(min(z.shape[0], 50)):
            ax.plot(x, z[r], color="0.6", lw=0.5, alpha=0.5, label="runs" if r == 0 else None)
        _median_band(ax, x, z, "C0", "median", "IQR")
        ax.axhline(1.0, color="tab:red", ls="--", lw=1, label="ζ = 1 (critical)")
        ax.set_xlabel("policy update t")
        ax.set_ylabel("damping ratio ζ of the loop [1]")
        ax.set_title(_cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=7)
    title = f"{study}: damping ratio ζ per update ({ds.sizes['run']} runs) — thesis Figs. 5.10, 5.11, 5.16"
    fig.suptitle(_wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return _save(fig, outdir, study, "zeta", title, "5.10 5.11 5.16")


def _seesaw_gains(ds, outdir, study):
    names = [str(n) for n in ds["param_name"].values]
    units = [str(u) for u in ds["param_units"].values]
    cells = _cells(ds)
    fig, axes = _grid(len(cells))
    try:
        kd_star = stats.critical_kd(ds)
    except KeyError:
        kd_star = None
    for ax, (c, m) in zip(axes, cells):
        U = _valid_updates(ds, m)
        x = np.arange(U)
        for p, name in enumerate(names):
            _median_band(ax, x, ds["theta"].values[m][:, :U, p], f"C{p}", f"{name} median [{units[p]}]")
        mk = m & stats.kept_runs(ds)  # k_d* from the final gains of the kept runs, as cell_table
        if kd_star is not None and np.isfinite(kd_star[mk]).any():
            ks = float(np.nanmedian(kd_star[mk]))
            ax.axhline(ks, color="tab:red", ls="--", lw=1, label=f"critical k_d* = {ks:.3g}")
        ax.set_xlabel("policy update t")
        ax.set_ylabel("learned gain (median, IQR band)")
        ax.set_title(_cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=7)
    title = f"{study}: learned gains per update vs critical damping ({ds.sizes['run']} runs)"
    fig.suptitle(_wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return _save(fig, outdir, study, "gains", title, "")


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


def _human_gains(ds, outdir, study):
    """Beyond the thesis (engine/MODEL.md §6.4): the adapting human's k_ph and the machine's k_dm per
    update, median and IQR band per cell (a fixed human's k_ph is flat at scenario.human_kp)."""
    names = [str(n) for n in ds["param_name"].values]
    kd_col = max(i for i, n in enumerate(names) if n.endswith("kd"))
    kp0 = io.per_run(ds, "scenario.human_kp").astype(float)
    human = ds["human_kp"].values
    human = np.where(np.isfinite(human) | ~np.isfinite(ds["theta"].values[:, :, kd_col]), human, kp0[:, None])
    fig, axes = _grid(len(_cells(ds)))
    for ax, (c, m) in zip(axes, _cells(ds)):
        U = _valid_updates(ds, m)
        x = np.arange(U)
        for i, (label, values) in enumerate((("human k_ph [N m/rad]", human[m][:, :U]),
                                             ("machine k_dm [N m s/rad]", ds["theta"].values[m][:, :U, kd_col]))):
            _median_band(ax, x, values, f"C{i}", f"{label} median")
        ax.set_xlabel("policy update t")
        ax.set_ylabel("gain (median, IQR band)")
        ax.set_title(_cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=7)
    title = f"{study}: human stiffness and machine damping per update ({ds.sizes['run']} runs)"
    fig.suptitle(_wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return _save(fig, outdir, study, "human_gains", title, "")


def _joystick_human(ds, outdir, study, max_panels=12):
    """Beyond the thesis (engine/MODEL.md §6.4): who carries the compensation. Per adapting cell the
    human's x, the machine's θ and their sum θ + x [deg] per update (median, IQR band), against β."""
    human = ds["human_x"].values * stats.DEG_PER_RAD
    theta = ds["theta"].values[:, :, 0] * stats.DEG_PER_RAD
    beta = stats.joystick_beta_deg(ds)
    cells = [(c, m) for c, m in _cells(ds) if m.any() and np.isfinite(human[m][:, 0]).any()][:max_panels]
    fig, axes = _grid(len(cells))
    for ax, (c, m) in zip(axes, cells):
        U = _valid_updates(ds, m)
        x = np.arange(U)
        for i, (label, values) in enumerate((("human x", human[m][:, :U]), ("machine θ", theta[m][:, :U]),
                                             ("θ + x", theta[m][:, :U] + human[m][:, :U]))):
            _median_band(ax, x, values, f"C{i}", f"{label} median", alpha=0.2)
        ax.axhline(beta[m][0], color="k", ls="--", lw=1.0, label=f"β = {beta[m][0]:g}°")
        ax.set_xlabel("policy update t")
        ax.set_ylabel("angle [deg] (median, IQR band)")
        ax.set_title(_wrap(_cell_title(ds, c, m), 60), fontsize=7)
        ax.legend(fontsize=7)
    title = f"{study}: the adapting human's x, the machine's θ and θ + x per update"
    fig.suptitle(_wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return _save(fig, outdir, study, "human_compensation", title, "")


def _tracking(ds, outdir, study, span=1):
    """Beyond the thesis (engine/MODEL.md §6.5): tracking after a change. One panel per (change update,
    Δβ) with steps (span 1): the median |wrap(θ_t − β_t)| [deg] per update of each α schedule × α0."""
    theta = ds["theta"].values[:, :, 0] * stats.DEG_PER_RAD
    cells = ds["cell"].values.astype(int)
    at = rules_per_cell(ds, "scenario.twist_change_update", 1.0).astype(float)
    size = rules_per_cell(ds, "scenario.twist_change_deg", 0.0).astype(float)
    spans = rules_per_cell(ds, "scenario.twist_change_span", 1.0).astype(float)
    sched = rules_per_cell(ds, "learning.alpha_schedule", "harmonic").astype(str)
    alpha0 = rules_per_cell(ds, "learning.alpha0", 0.9).astype(float)
    panels = sorted({(at[c], size[c]) for c in range(len(at)) if spans[c] == span and size[c] != 0})
    fig, axes = _grid(len(panels))
    for ax, (u, d) in zip(axes, panels):
        lines = [c for c in range(len(at)) if at[c] == u and size[c] == d and spans[c] == span]
        for i, c in enumerate(sorted(lines, key=lambda c: (sched[c], -alpha0[c]))):
            m = cells == c
            U = _valid_updates(ds, m)
            runs = np.flatnonzero(m)
            err = np.abs(stats.wrap_deg(theta[runs, :U] - stats.joystick_beta_traces_deg(ds, runs, U)))
            ax.plot(np.arange(U), _col_quantiles(err)[1], color=f"C{i}", lw=1.3,
                    label=f"{sched[c]}, α0 = {alpha0[c]:g}")
        ax.axvline(u, color="k", ls=":", lw=1.0)
        ax.set_yscale("symlog", linthresh=1.0)
        ax.set_ylim(bottom=0)
        ax.set_xlabel("policy update t")
        ax.set_ylabel("median |θ − β_t| [deg]")
        ax.set_title(f"Δβ = {d:g}° after update {u:g}", fontsize=9)
        ax.legend(fontsize=7)
    title = f"{study}: tracking after a step change of β (median wrapped error per update)"
    fig.suptitle(_wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return _save(fig, outdir, study, "tracking", title, "")


def _seesaw_response(ds, outdir, study, seconds=5.0):
    cfg = ds.attrs["config"]["scenario"]
    dt = float(cfg.get("dt", 1 / 60))
    phi0 = float(cfg.get("angle0_max", 0.5)) if cfg.get("start", "random") == "random" \
        else float(cfg.get("angle0", 0.5))
    kp, kd = stats.seesaw_gains(ds)
    J = stats.inertia(ds)
    fig, ax = plt.subplots(figsize=(7, 4.2), layout="constrained")
    steps = int(round(seconds / dt))
    kept = stats.kept_runs(ds)  # median final gains over the kept runs, as cell_table and the rules
    for i, (c, m) in enumerate(_cells(ds)):
        m = m & kept
        if not m.any():
            continue
        Kp, Kd, j = float(np.nanmedian(kp[m])), float(np.nanmedian(kd[m])), float(J[m][0])
        t, phi = stats.rollout(Kp, Kd, J=j, phi0=phi0, dt=dt, steps=steps)
        lab = io.cell_label(ds, c) or "median gains"
        ax.plot(t, phi, color=f"C{i}", lw=1.6,
                label=f"{lab}: K_p = {Kp:.3g}, K_d = {Kd:.3g}, ζ = {stats.damping_ratio(Kp, Kd, j):.2f}")
    m0 = _cells(ds)[0][1] & kept
    if m0.any():
        Kp = float(np.nanmedian(kp[m0]))
        j = float(J[m0][0])
        t, phi = stats.rollout(Kp, 2 * math.sqrt(max(Kp, 0) * j), J=j, phi0=phi0, dt=dt, steps=steps)
        ax.plot(t, phi, "k--", lw=1, label=f"critical damping at K_p = {Kp:.3g} (ζ = 1)")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("seesaw angle φ [rad]")
    ax.legend(fontsize=7)
    title = (f"{study}: time response from the median learned gains, φ0 = {phi0:g} rad "
             f"({ds.sizes['run']} runs) — thesis Figs. 5.13, 5.19")
    ax.set_title(_wrap(title, int(ax.figure.get_figwidth() * 12)), fontsize=9)
    return _save(fig, outdir, study, "response", title, "5.13 5.19")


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
    """{metric name: (per-cell values, per-cell (lo, hi) or None, y label, reference per cell or None)}."""
    rows = stats.cell_table(ds, B=400)
    name = str(ds["param_name"].values[0])
    out = {}
    kind = io.scenario_kind(ds)
    if kind == "joystick":
        w = np.array([r["params"][name]["within_2deg"] for r in rows])
        out["within_2deg"] = (100 * w[:, 0], 100 * w[:, 1:], "runs within 2° of β mod 360° [%]", None)
        winding_nonzero = np.array([sum(v for k, v in r["params"][name]["winding"].items() if k != 0)
                                    / max(r["runs"], 1) for r in rows])
        out["alias_share"] = (100 * winding_nonzero, None, "runs on an alias k ≠ 0 [%]", None)
        se = np.array([r["settle_episodes"]["median"] for r in rows])
        se_iqr = np.array([r["settle_episodes"]["iqr"] for r in rows])
        out["settle_episodes"] = (se, se_iqr, "settle episodes (median, IQR)", None)
    elif kind != "seesaw":  # a scenario without statistics of its own: final θ and return
        for n in (str(n) for n in ds["param_name"].values[:10]):
            med = np.array([r["params"][n]["median"] for r in rows])
            q = np.array([r["params"][n]["iqr"] for r in rows])
            out[f"final_{n}"] = (med, q, f"final {n} (median, IQR)", None)
        g = np.array([r["return_final"]["median"] for r in rows])
        gq = np.array([r["return_final"]["iqr"] for r in rows])
        out["return_final"] = (g, gq, "mean return of the last loop (median, IQR)", None)
    else:
        names = [str(n) for n in ds["param_name"].values]
        for n in names:
            med = np.array([r["params"][n]["median"] for r in rows])
            q = np.array([r["params"][n]["iqr"] for r in rows])
            ref = np.array([r["kd_star"] for r in rows]) if n.endswith(".kd") else None
            out[f"final_{n}"] = (med, q, f"final {n} (median, IQR)", ref)
        z = np.array([r["zeta_final"]["median"] for r in rows])
        zq = np.array([r["zeta_final"]["iqr"] for r in rows])
        out["zeta_final"] = (z, zq, "ζ of the final gains (median, IQR)", np.ones(len(rows)))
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
    kind = io.scenario_kind(ds)
    figs = []
    # Beyond the thesis: drawn whatever the number of cells (engine/MODEL.md §6.4, §6.5).
    if kind == "joystick" and "human_x" in ds.variables and np.isfinite(ds["human_x"].values).any():
        figs.append(_joystick_human(ds, outdir, study))
    if kind == "joystick" and np.any(rules_per_cell(ds, "scenario.twist_change_deg", 0.0).astype(float) != 0):
        figs.append(_tracking(ds, outdir, study))
    if io.n_cells(ds) > max_cells and io.sweep_axes(ds):
        figs += _sweep_figures(ds, outdir, study)
        return figs
    if kind == "joystick":
        figs.append(_joystick_traces(ds, outdir, study))
        figs.append(_joystick_box(ds, outdir, study, wrapped=True))
        figs.append(_joystick_box(ds, outdir, study, wrapped=False))
        figs.append(_reward(ds, outdir, study, "5.3"))
        figs.append(_grad(ds, outdir, study, "5.6"))
    elif kind != "seesaw":  # a scenario without figures of its own: what every file has
        figs.append(_reward(ds, outdir, study, ""))
        figs.append(_params_per_update(ds, outdir, study))
        figs.append(_grad(ds, outdir, study, ""))
    else:
        duo = len(ds["param_name"].values) > 1
        figs.append(_reward(ds, outdir, study, "5.15" if duo else "5.9"))
        figs.append(_seesaw_zeta(ds, outdir, study))
        figs.append(_seesaw_gains(ds, outdir, study))
        figs.append(_grad(ds, outdir, study, "5.17, 5.18" if duo else "5.12"))
        figs.append(_seesaw_response(ds, outdir, study))
        if "human_kp" in ds.variables and np.isfinite(ds["human_kp"].values).any():
            figs.append(_human_gains(ds, outdir, study))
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
