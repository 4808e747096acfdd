"""The joystick's statistics and figures (engine/MODEL.md §6.1; its engine side is
engine/scenarios/joystick/, its C++ summary engine/scenarios/joystick/joystick_summary.cpp, whose
definitions these implement with the same floating-point operations; tests/python/test_stats_agree.py).

* Units: its parameters in "rad" are angles (`ANGLES`), shown in degrees.
* The error is d = θ_final,deg − β [deg] with β = scenario.twist_deg (per cell; shifted by a task
  change, §6.5) for a uniform twist field (+ x_final,deg of an adapting human, §6.4); other fields
  have no analytic optimum (NaN). (k, wrap) = hmco.stats.wind_deg(d). Several angle parameters: the
  run's error / k are those of the parameter with the largest |wrap| (the first of equals). Within =
  |wrap| ≤ ANGLE_TOL_DEG; optimum "twist", optimum_value β after the whole change.
* hmco.summary adds per angle parameter (over `param`, NaN for the others) error_deg_* (located),
  within_2deg_share/_low/_high and within_2deg_k0_* (Wilson, the latter on β itself, k = 0) and
  winding_nonzero (kept runs on an alias, k ≠ 0); per cell beta_deg; and the run's k for the
  winding counts of every summary.
Figures: θ traces (thesis Fig. 5.2), θ per update wrapped and raw (5.4, 5.5, 6.1, 6.2), reward
(5.3), gradient (5.6); beyond the thesis the adapting human's compensation (§6.4) and tracking after
a task change (§6.5).
"""
from __future__ import annotations

import math

import numpy as np
import xarray as xr

from .. import io, runs, stats
from ..stats import ANGLE_TOL_DEG

ANGLES = True


def twist_change_fraction(t, change_update, span):
    """Share of the task change Δβ in force after t policy updates: clamp((t − u + 1)/D, 0, 1)
    (engine/MODEL.md §6.5; the C++ twin is engine/scenarios/joystick/twist_schedule.hpp)."""
    t = np.asarray(t, dtype=float)
    u = np.asarray(change_update, dtype=float)
    d = np.maximum(np.asarray(span, dtype=float), 1.0)
    return np.clip((t - u + 1.0) / d, 0.0, 1.0)


def _twist_change(ds):
    """Per run (Δβ [deg], u, D) of the task change; Δβ = 0 for a stationary task (no such keys)."""
    return (runs.per_run_or(ds, "scenario.twist_change_deg", 0.0),
            runs.per_run_or(ds, "scenario.twist_change_update", 1.0),
            runs.per_run_or(ds, "scenario.twist_change_span", 1.0))


def joystick_beta_deg(ds, updates=None) -> np.ndarray:
    """Per-run twist β [deg] (scenario.twist_deg, sweep axis first) as the run's final policy faces it:
    shifted by the task change in force after the run's last update (engine/MODEL.md §6.5), or after
    `updates` updates (a number or one per run). Exactly as configured for a stationary task."""
    beta = io.per_run(ds, "scenario.twist_deg").astype(float)
    delta, u, d = _twist_change(ds)
    if not np.any(delta != 0):
        return beta
    t = ds["n_updates"].values if updates is None else updates
    return np.where(delta != 0, beta + delta * twist_change_fraction(t, u, d), beta)


def joystick_beta_traces_deg(ds, runs, updates: int) -> np.ndarray:
    """(len(runs) × updates) β [deg] in force after t = 0 … updates−1 policy updates of each of `runs`
    (engine/MODEL.md §6.5); the config is read once for all of them."""
    runs = np.asarray(runs, dtype=int)
    beta = io.per_run(ds, "scenario.twist_deg").astype(float)[runs][:, None]
    delta, u, d = (a[runs][:, None] for a in _twist_change(ds))
    return beta + delta * twist_change_fraction(np.arange(updates)[None, :], u, d)


def joystick_beta_trace_deg(ds, run: int, updates: int) -> np.ndarray:
    """β [deg] in force after t = 0 … updates−1 policy updates of `run` (engine/MODEL.md §6.5)."""
    return joystick_beta_traces_deg(ds, [run], updates)[0]


def joystick_beta_final_per_cell(ds) -> np.ndarray:
    """Per cell β [deg] after the whole task change (β + Δβ; β for a stationary task)."""
    beta = io.per_cell(ds, "scenario.twist_deg").astype(float)
    try:
        delta = io.per_cell(ds, "scenario.twist_change_deg").astype(float)
    except KeyError:
        return beta
    return np.where(delta != 0, beta + delta, beta)


def joystick_beta_rad(ds) -> np.ndarray:
    """Per-run true twist β [rad] (uniform twist field: scenario.twist_deg)."""
    return np.radians(joystick_beta_deg(ds))


def joystick_uniform_twist(ds) -> np.ndarray:
    """Per run: True where scenario.twist_field is "uniform" (the default), i.e. θ* = β is known."""
    try:
        field = io.per_run(ds, "scenario.twist_field")
    except KeyError:
        return np.ones(ds.sizes["run"], dtype=bool)
    return np.array([str(f) == "uniform" for f in field], dtype=bool)


def _joystick_deviations_deg(ds, params):
    """(runs × len(params)) θ_final[p]·DEG_PER_RAD − β_deg (+ x_final·DEG_PER_RAD with an adapting
    human), NaN where the twist field is not uniform; β, x and the field read once for all params."""
    d = ds["theta_final"].values[:, params] * stats.DEG_PER_RAD - joystick_beta_deg(ds)[:, None]
    if "human_x_final" in ds:  # an adapting human holds x of the compensation (MODEL §6.4): θ + x − β
        x = ds["human_x_final"].values.astype(float)[:, None]
        d = np.where(np.isfinite(x), d + x * stats.DEG_PER_RAD, d)
    return np.where(joystick_uniform_twist(ds)[:, None], d, np.nan)


def joystick_errors(ds, p=0):
    """(wrapped error [deg], winding number k) per run for parameter p against β (every run, whatever
    its status): d = θ_final[p]·DEG_PER_RAD − β_deg (+ x_final·DEG_PER_RAD with an adapting human,
    whose compensation x is part of the correction), (k, wrap) = wind_deg(d). NaN where the twist
    field is not uniform (no analytic optimum)."""
    k, err = stats.wind_deg(_joystick_deviations_deg(ds, [p])[:, 0])
    return err, k


def joystick_run_errors(ds):
    """(wrap [deg], k) per run over the angle parameters: those of the parameter with the largest
    |wrap| (the first of equals; the C++ summary's rule for several angles)."""
    angles = np.flatnonzero(stats.is_angle(ds))
    R = ds.sizes["run"]
    if angles.size == 0:
        return np.full(R, np.nan), np.full(R, np.nan)
    ks, wraps = stats.wind_deg(_joystick_deviations_deg(ds, angles))
    with np.errstate(invalid="ignore"):
        pick = np.argmax(np.abs(wraps), axis=1)
    rows = np.arange(R)
    err, k = wraps[rows, pick], ks[rows, pick]
    bad = ~np.isfinite(wraps).all(axis=1)
    err[bad] = np.nan
    k[bad] = np.nan
    return err, k


class Table(stats.ScenarioTable):
    """The twist optimum and the angle columns of hmco.summary (module docstring)."""

    def optimum(self, groups):
        ds = self.ds
        optimum, optimum_value, tolerance, run_err, run_hit = super().optimum(groups)
        self.run_k = None
        if not self.angle.any():
            return optimum, optimum_value, tolerance, run_err, run_hit
        try:
            joystick_beta_deg(ds)
        except KeyError:
            return optimum, optimum_value, tolerance, run_err, run_hit
        run_err, self.run_k = joystick_run_errors(ds)
        # The twist field is a config key, one per cell: a cell without runs counts as uniform.
        uniform = groups.first(joystick_uniform_twist(ds), fill=True).values.astype(bool)
        optimum[uniform] = "twist"
        optimum_value[uniform] = joystick_beta_final_per_cell(ds).astype(float)[uniform]
        tolerance[uniform] = ANGLE_TOL_DEG
        run_hit = np.abs(run_err) <= ANGLE_TOL_DEG
        return optimum, optimum_value, tolerance, run_err, run_hit

    def run_winding(self):
        return self.run_k

    def columns(self, groups, optimum, optimum_value):
        ds = self.ds
        try:
            beta = joystick_beta_final_per_cell(ds)
        except KeyError:
            beta = np.full(groups.C, math.nan)
        out = xr.Dataset({"beta_deg": ("cell", np.asarray(beta, dtype=float))})
        angles = np.flatnonzero(self.angle)
        err = np.full((ds.sizes["run"], self.angle.size), math.nan)
        k = err.copy()
        for p in angles:
            err[:, p], k[:, p] = joystick_errors(ds, p)
        near = np.abs(err) <= ANGLE_TOL_DEG
        judged = groups.count(np.isfinite(err))
        angle = xr.DataArray(self.angle, dims="param")  # the per-parameter columns exist for angles only
        parts = [groups.locate(err, "error_deg"),
                 groups.wilson(groups.count(near), judged, "within_2deg"),
                 groups.wilson(groups.count(near & (k == 0)), judged, "within_2deg_k0"),
                 xr.Dataset({"winding_nonzero": groups.count(np.isfinite(k) & (k != 0)).where(angle)})]
        return out.merge(xr.merge(parts).where(angle))



def agent_params(agent, get):
    """An agent's learned parameters for hmco.study_match (analysis/results/FORMAT.md): [(name,
    units)], `theta` [rad] for the rotation policy, or ("w", H) for an rbf field of H = rbf_grid²
    weights `w0` … (named only once H is known to match the file). `get(agent, key, type)` reads the
    agent's config."""
    if get(agent, "policy", str) == "rotation":
        return [("theta", "rad")]
    return ("w", max(0, get(agent, "rbf_grid", int)) ** 2)


# ------------------------------------------------------------------------------------------------
# Figures (hmco.figures draws them; its helpers are passed in as F).

def _joystick_traces(F, ds, outdir, study, n_show=10):
    cells = F._cells(ds)
    fig, axes = F._grid(len(cells))
    beta = np.degrees(joystick_beta_rad(ds))
    for ax, (c, m) in zip(axes, cells):
        idx = np.flatnonzero(m)[:n_show]
        U = F._valid_updates(ds, m)
        for j, r in enumerate(idx):
            ax.plot(np.arange(U), np.degrees(ds["theta"].values[r, :U, 0]), lw=1,
                    label="runs" if j == 0 else None, color=F.plt.cm.viridis(j / max(len(idx) - 1, 1)))
        b = beta[idx[0]] if idx.size else np.nan
        trace = joystick_beta_trace_deg(ds, int(idx[0]), U) if idx.size else np.full(U, np.nan)
        if np.all(trace == trace[0]):
            ax.axhline(b, color="k", ls="--", lw=1.2, label=f"true β = {b:g}°")
        else:  # a task that changes (engine/MODEL.md §6.5): β after each update
            ax.step(np.arange(U), trace, where="post", color="k", ls="--", lw=1.2,
                    label=f"true β: {trace[0]:g}° → {trace[-1]:g}°")
        ax.set_xlabel("policy update t")
        ax.set_ylabel("θ [deg]")
        ax.set_title(F._cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=8, loc="best")
    title = f"{study}: θ of {min(n_show, int(max(m.sum() for _, m in cells)))} runs per cell " \
            f"({ds.sizes['run']} runs) — thesis Fig. 5.2"
    fig.suptitle(F._wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return F._save(fig, outdir, study, "theta_traces", title, "5.2")


def _joystick_box(F, ds, outdir, study, wrapped, every=5):
    cells = F._cells(ds)
    fig, axes = F._grid(len(cells), w=5.2)
    beta_all = joystick_beta_rad(ds)
    for ax, (c, m) in zip(axes, cells):
        U = F._valid_updates(ds, m)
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
        ax.set_title(F._cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=8, loc="best")
    how = "θ wrapped to the alias β + k·360° nearest each run" if wrapped else "raw θ (not wrapped)"
    title = f"{study}: θ per update, {how} ({ds.sizes['run']} runs) — thesis Figs. 5.4, 5.5, 6.1, 6.2"
    fig.suptitle(F._wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return F._save(fig, outdir, study, "theta_box_wrapped" if wrapped else "theta_box_raw", title,
                 "5.4 5.5 6.1 6.2")


def _joystick_human(F, ds, outdir, study, max_panels=12):
    """Beyond the thesis (engine/MODEL.md §6.4): who carries the compensation. Per adapting cell the
    human's x, the machine's θ and their sum θ + x [deg] per update (median, IQR band), against β."""
    human = ds["human_x"].values * stats.DEG_PER_RAD
    theta = ds["theta"].values[:, :, 0] * stats.DEG_PER_RAD
    beta = joystick_beta_deg(ds)
    cells = [(c, m) for c, m in F._cells(ds) if m.any() and np.isfinite(human[m][:, 0]).any()][:max_panels]
    fig, axes = F._grid(len(cells))
    for ax, (c, m) in zip(axes, cells):
        U = F._valid_updates(ds, m)
        x = np.arange(U)
        for i, (label, values) in enumerate((("human x", human[m][:, :U]), ("machine θ", theta[m][:, :U]),
                                             ("θ + x", theta[m][:, :U] + human[m][:, :U]))):
            F._median_band(ax, x, values, f"C{i}", f"{label} median", alpha=0.2)
        ax.axhline(beta[m][0], color="k", ls="--", lw=1.0, label=f"β = {beta[m][0]:g}°")
        ax.set_xlabel("policy update t")
        ax.set_ylabel("angle [deg] (median, IQR band)")
        ax.set_title(F._wrap(F._cell_title(ds, c, m), 60), fontsize=7)
        ax.legend(fontsize=7)
    title = f"{study}: the adapting human's x, the machine's θ and θ + x per update"
    fig.suptitle(F._wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return F._save(fig, outdir, study, "human_compensation", title, "")


def _tracking(F, ds, outdir, study, span=1):
    """Beyond the thesis (engine/MODEL.md §6.5): tracking after a change. One panel per (change update,
    Δβ) with steps (span 1): the median |wrap(θ_t − β_t)| [deg] per update of each α schedule × α0."""
    theta = ds["theta"].values[:, :, 0] * stats.DEG_PER_RAD
    cells = ds["cell"].values.astype(int)
    at = F.rules_per_cell(ds, "scenario.twist_change_update", 1.0).astype(float)
    size = F.rules_per_cell(ds, "scenario.twist_change_deg", 0.0).astype(float)
    spans = F.rules_per_cell(ds, "scenario.twist_change_span", 1.0).astype(float)
    sched = F.rules_per_cell(ds, "learning.alpha_schedule", "harmonic").astype(str)
    alpha0 = F.rules_per_cell(ds, "learning.alpha0", 0.9).astype(float)
    panels = sorted({(at[c], size[c]) for c in range(len(at)) if spans[c] == span and size[c] != 0})
    fig, axes = F._grid(len(panels))
    for ax, (u, d) in zip(axes, panels):
        lines = [c for c in range(len(at)) if at[c] == u and size[c] == d and spans[c] == span]
        for i, c in enumerate(sorted(lines, key=lambda c: (sched[c], -alpha0[c]))):
            m = cells == c
            U = F._valid_updates(ds, m)
            runs = np.flatnonzero(m)
            err = np.abs(stats.wrap_deg(theta[runs, :U] - joystick_beta_traces_deg(ds, runs, U)))
            ax.plot(np.arange(U), F._col_quantiles(err)[1], color=f"C{i}", lw=1.3,
                    label=f"{sched[c]}, α0 = {alpha0[c]:g}")
        ax.axvline(u, color="k", ls=":", lw=1.0)
        ax.set_yscale("symlog", linthresh=1.0)
        ax.set_ylim(bottom=0)
        ax.set_xlabel("policy update t")
        ax.set_ylabel("median |θ − β_t| [deg]")
        ax.set_title(f"Δβ = {d:g}° after update {u:g}", fontsize=9)
        ax.legend(fontsize=7)
    title = f"{study}: tracking after a step change of β (median wrapped error per update)"
    fig.suptitle(F._wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return F._save(fig, outdir, study, "tracking", title, "")


def extra_figures(ds, outdir, study):
    """Beyond the thesis, whatever the number of cells (engine/MODEL.md §6.4, §6.5)."""
    from .. import figures as F
    figs = []
    if "human_x" in ds.variables and np.isfinite(ds["human_x"].values).any():
        figs.append(_joystick_human(F, ds, outdir, study))
    if np.any(F.rules_per_cell(ds, "scenario.twist_change_deg", 0.0).astype(float) != 0):
        figs.append(_tracking(F, ds, outdir, study))
    return figs


def cell_figures(ds, outdir, study):
    from .. import figures as F
    return [_joystick_traces(F, ds, outdir, study), _joystick_box(F, ds, outdir, study, wrapped=True),
            _joystick_box(F, ds, outdir, study, wrapped=False), F._reward(ds, outdir, study, "5.3"),
            F._grad(ds, outdir, study, "5.6")]


def sweep_metrics(ds, s):
    """The sweep figures' metrics from the summary s (hmco.figures._sweep_metrics) of the first parameter."""
    first = s.isel(param=0)
    band = lambda lo, hi: np.column_stack([lo.values, hi.values])  # noqa: E731
    return {"within_2deg": (100 * first["within_2deg_share"].values,
                            100 * band(first["within_2deg_low"], first["within_2deg_high"]),
                            "runs within 2° of β mod 360° [%]", None),
            "alias_share": (100 * (first["winding_nonzero"] / s["runs"].clip(min=1)).values, None,
                            "runs on an alias k ≠ 0 [%]", None),
            "settle_episodes": (s["settle_episodes_median"].values,
                                band(s["settle_episodes_q1"], s["settle_episodes_q3"]),
                                "settle episodes (median, IQR)", None)}
