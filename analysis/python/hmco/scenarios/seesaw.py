"""The seesaw's statistics and figures (engine/MODEL.md §6.2, §6.3; its engine side is
engine/scenarios/seesaw/, its C++ summary engine/scenarios/seesaw/seesaw_summary.cpp, whose
definitions these implement with the same floating-point operations; tests/python/test_stats_agree.py).

* `seesaw_kd_error`: K_p = k_ph + Σ_agents k_p, kd_other = k_dh + Σ fixed k_d of the agents that do
  not learn k_d, summed human first, then agents in file order; k_d* = 2√(max(K_p, 0)·J) − kd_other;
  error = Σ learned k_d − k_d*; within = |error| ≤ GAIN_TOL_REL·|k_d*|. optimum "critical_damping"
  (K_p fixed: k_d* from the config) or "critical_manifold" (an agent learns k_p).
* hmco.summary adds zeta_final_* (ζ of the final gains, located over the kept runs) and kd_star (k_d*
  for critical damping, else the median of the kept runs' per-run k_d*).
Figures: reward (5.9, 5.15), ζ per update (5.10, 5.11, 5.16), learned gains against critical damping,
gradients (5.12, 5.17, 5.18), time responses from the median learned gains (5.13, 5.19; `rollout`);
beyond the thesis the adapting human's k_ph (§6.4).
"""
from __future__ import annotations

import math

import numpy as np

from .. import io, runs, stats
from ..stats import GAIN_TOL_REL

EXPORTS = ("critical_kd", "rollout")


def _agents(ds):
    return io.config(ds).get("agents", [])


def seesaw_gains(ds, update=None):
    """Total gains (K_p, K_d), arrays over runs (update=None: θ_final) or (runs × updates) (update="all").

    K = human gain (scenario.human_kp/kd) + every agent's gain; a learned gain "<agent>.kp|kd" comes
    from θ, a fixed one from agents.<name>.init.kp|kd (per run, so sweeps of it are honoured).
    """
    names = [str(n) for n in ds["param_name"].values]
    if update == "all":
        theta = ds["theta"].values
    else:
        theta = ds["theta_final"].values[:, None, :]
    shape = theta.shape[:2]
    total = {}
    for g in ("kp", "kd"):
        t = np.broadcast_to(io.per_run(ds, f"scenario.human_{g}").astype(float)[:, None], shape).copy()
        for a in _agents(ds):
            name = f"{a['name']}.{g}"
            if name in names:
                t = t + theta[:, :, names.index(name)]
            else:
                t = t + io.per_run(ds, f"agents.{a['name']}.init.{g}").astype(float)[:, None]
        total[g] = t if update == "all" else t[:, 0]
    return total["kp"], total["kd"]


def inertia(ds) -> np.ndarray:
    return runs.per_run_or(ds, "scenario.inertia", 1.0)


def damping_ratio(kp, kd, J):
    """ζ = K_d / (2 sqrt(K_p J)), K_p floored at 1e-9 (engine/MODEL.md §6.2, Eq. 5.13)."""
    return np.asarray(kd, float) / (2 * np.sqrt(np.maximum(np.asarray(kp, float), 1e-9) * J))


def _seesaw_terms(ds):
    """Per run, in the C++ summary's order (human first, then agents in file order, k_p before k_d):
    K_p, the fixed k_d of the agents not learning it plus k_dh, the sum of the learned k_d, and for
    each learning agent its own learned k_d and the k_d of everyone else."""
    names = [str(n) for n in ds["param_name"].values]
    split = [n.partition(".") for n in names]
    theta = ds["theta_final"].values
    kp = runs.per_run_or(ds, "scenario.human_kp", 0.0)
    kd_other = runs.per_run_or(ds, "scenario.human_kd", 0.0)
    kd_learned = np.zeros(ds.sizes["run"])
    kd_parts = [("", kd_other)]  # (agent, k_d contribution), human first
    for agent in (str(a) for a in ds["agent_name"].values):
        for gain in ("kp", "kd"):
            idx = [h for h, (a, _, g) in enumerate(split) if a == agent and g == gain]
            learned = theta[:, idx[-1]] if idx else None
            fixed = runs.per_run_or(ds, f"agents.{agent}.init.{gain}", 0.0)
            if gain == "kp":
                kp = kp + (learned if learned is not None else fixed)
            elif learned is not None:
                kd_learned = kd_learned + learned
                kd_parts.append((agent, learned))
            else:
                kd_other = kd_other + fixed
                kd_parts.append((agent, fixed))
    return kp, kd_other, kd_learned, kd_parts


def seesaw_optimum(ds) -> str:
    """"critical_damping" (an agent learns k_d, none k_p), "critical_manifold" (some agent learns k_p
    too) or "none" (no agent learns k_d)."""
    gains = {str(n).partition(".")[2] for n in ds["param_name"].values}
    if "kd" not in gains:
        return "none"
    return "critical_manifold" if "kp" in gains else "critical_damping"


def seesaw_kd_error(ds):
    """(error, k_d*) per run: error = Σ learned k_d − k_d*, k_d* = 2√(max(K_p, 0)·J) − kd_other
    (module docstring). Every run, whatever its status."""
    kp, kd_other, kd_learned, _ = _seesaw_terms(ds)
    J = runs.per_run_or(ds, "scenario.inertia", 1.0)
    target = 2.0 * np.sqrt(np.maximum(0.0, kp) * J) - kd_other
    return kd_learned - target, target


def seesaw_cell_kd_star(ds) -> np.ndarray:
    """Per cell: k_d* from the config alone (meaningful when K_p is fixed, optimum critical_damping),
    summed in the same order as seesaw_kd_error so it equals every run's target."""
    C = io.n_cells(ds)

    def cell_or(key, default):
        try:
            return io.per_cell(ds, key).astype(float)
        except KeyError:
            return np.full(C, float(default))

    learns_kd = {str(n).partition(".")[0] for n in ds["param_name"].values if str(n).partition(".")[2] == "kd"}
    kp, kd_other = cell_or("scenario.human_kp", 0.0), cell_or("scenario.human_kd", 0.0)
    for agent in (str(a) for a in ds["agent_name"].values):
        kp = kp + cell_or(f"agents.{agent}.init.kp", 0.0)
        if agent not in learns_kd:
            kd_other = kd_other + cell_or(f"agents.{agent}.init.kd", 0.0)
    return 2.0 * np.sqrt(np.maximum(0.0, kp) * cell_or("scenario.inertia", 1.0)) - kd_other


def critical_kd(ds, agent=None) -> np.ndarray:
    """Per run: the k_d of the learner of k_d that makes the loop critically damped.

    k_d* = 2 sqrt(K_p J) − (K_d of everyone else); with a fixed human and a fixed machine k_p this is
    engine/MODEL.md §6.2's k_d* = 2 sqrt((k_ph + k_pm) J) − k_dh (= 6.3246 for k_ph = 10). For the duo
    (machine 1 learns k_p, machine 2 learns k_d) it is the critical manifold k_d = 2 sqrt(k_p J) at the
    learned k_p.
    With one learner of k_d it equals seesaw_kd_error's k_d* bit for bit.
    """
    names = [str(n) for n in ds["param_name"].values]
    kd_agents = [n.partition(".")[0] for n in names if n.partition(".")[2] == "kd"]
    if agent is None:
        if not kd_agents:
            raise KeyError("no agent learns kd")
        agent = kd_agents[0]
    elif agent not in kd_agents:
        raise KeyError(f"agent {agent} does not learn kd")
    kp, _, _, parts = _seesaw_terms(ds)
    others = np.zeros(ds.sizes["run"])
    first = True
    for who, value in parts:
        if who == agent:
            continue
        others = value.copy() if first else others + value
        first = False
    J = runs.per_run_or(ds, "scenario.inertia", 1.0)
    return 2.0 * np.sqrt(np.maximum(0.0, kp) * J) - others


def rollout(kp, kd, J=1.0, phi0=0.5, omega0=0.0, dt=1.0 / 60, steps=300):
    """Deterministic seesaw response from (φ0, ω0) with total gains: semi-implicit Euler (MODEL.md §6.2).

    u = −K_p φ − K_d ω;  ω' = ω + Δt·u/J;  φ' = φ + Δt·ω'. Returns (t [s], φ [rad]) of length steps+1.
    """
    phi = np.empty(steps + 1)
    phi[0] = phi0
    w = omega0
    for k in range(steps):
        u = -kp * phi[k] - kd * w
        w = w + dt * u / J
        phi[k + 1] = phi[k] + dt * w
    return np.arange(steps + 1) * dt, phi


def oscillates(phi, rel=0.01) -> bool:
    """True if the response overshoots: φ changes sign and then exceeds rel·|φ0| on the other side."""
    phi = np.asarray(phi, float)
    s = np.sign(phi[0])
    return bool(np.any(-s * phi > rel * abs(phi[0])))


class Table(stats.ScenarioTable):
    """The critical-damping optimum and the gain columns of hmco.summary (module docstring)."""

    def __init__(self, ds, level):
        super().__init__(ds, level)
        kp, kd = seesaw_gains(ds)
        self.zeta = damping_ratio(kp, kd, inertia(ds))
        try:
            self.kd_star_run = critical_kd(ds)
        except KeyError:
            self.kd_star_run = np.full(ds.sizes["run"], np.nan)

    def optimum(self, groups):
        ds = self.ds
        optimum, optimum_value, tolerance, run_err, run_hit = super().optimum(groups)
        which = seesaw_optimum(ds)
        if which == "none":
            return optimum, optimum_value, tolerance, run_err, run_hit
        optimum[:] = which
        tolerance[:] = GAIN_TOL_REL
        run_err, target = seesaw_kd_error(ds)
        run_hit = np.abs(run_err) <= GAIN_TOL_REL * np.abs(target)
        if which == "critical_damping":
            optimum_value[:] = seesaw_cell_kd_star(ds)
        return optimum, optimum_value, tolerance, run_err, run_hit

    def columns(self, groups, optimum, optimum_value):
        out = groups.locate(self.zeta, "zeta_final")
        manifold = groups.locate(self.kd_star_run, "kd_star")["kd_star_median"].values
        out["kd_star"] = ("cell", np.where(optimum == "critical_damping", optimum_value, manifold))
        return out



_GAINS = (("kp", "N m/rad"), ("kd", "N m s/rad"))


def agent_params(agent, get):
    """An agent's learned parameters for hmco.study_match (analysis/results/FORMAT.md): the gains of
    `learns` in the order kp [N m/rad], kd [N m s/rad]. `get(agent, key, type)` reads its config."""
    learns = get(agent, "learns", list)
    return [(g, u) for g, u in _GAINS if g in learns]


# ------------------------------------------------------------------------------------------------
# Figures (hmco.figures draws them; its helpers are passed in as F).

def _seesaw_zeta(F, ds, outdir, study):
    cells = F._cells(ds)
    fig, axes = F._grid(len(cells))
    for ax, (c, m) in zip(axes, cells):
        U = F._valid_updates(ds, m)
        x = np.arange(U)
        z = ds["zeta"].values[m][:, :U]
        for r in range(min(z.shape[0], 50)):
            ax.plot(x, z[r], color="0.6", lw=0.5, alpha=0.5, label="runs" if r == 0 else None)
        F._median_band(ax, x, z, "C0", "median", "IQR")
        ax.axhline(1.0, color="tab:red", ls="--", lw=1, label="ζ = 1 (critical)")
        ax.set_xlabel("policy update t")
        ax.set_ylabel("damping ratio ζ of the loop [1]")
        ax.set_title(F._cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=7)
    title = f"{study}: damping ratio ζ per update ({ds.sizes['run']} runs) — thesis Figs. 5.10, 5.11, 5.16"
    fig.suptitle(F._wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return F._save(fig, outdir, study, "zeta", title, "5.10 5.11 5.16")


def _seesaw_gains(F, ds, outdir, study):
    names = [str(n) for n in ds["param_name"].values]
    units = [str(u) for u in ds["param_units"].values]
    cells = F._cells(ds)
    fig, axes = F._grid(len(cells))
    try:
        kd_star = critical_kd(ds)
    except KeyError:
        kd_star = None
    for ax, (c, m) in zip(axes, cells):
        U = F._valid_updates(ds, m)
        x = np.arange(U)
        for p, name in enumerate(names):
            F._median_band(ax, x, ds["theta"].values[m][:, :U, p], f"C{p}", f"{name} median [{units[p]}]")
        mk = m & stats.kept_runs(ds)  # k_d* from the final gains of the kept runs, as hmco.summary
        if kd_star is not None and np.isfinite(kd_star[mk]).any():
            ks = float(np.nanmedian(kd_star[mk]))
            ax.axhline(ks, color="tab:red", ls="--", lw=1, label=f"critical k_d* = {ks:.3g}")
        ax.set_xlabel("policy update t")
        ax.set_ylabel("learned gain (median, IQR band)")
        ax.set_title(F._cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=7)
    title = f"{study}: learned gains per update vs critical damping ({ds.sizes['run']} runs)"
    fig.suptitle(F._wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return F._save(fig, outdir, study, "gains", title, "")


def _human_gains(F, ds, outdir, study):
    """Beyond the thesis (engine/MODEL.md §6.4): the adapting human's k_ph and the machine's k_dm per
    update, median and IQR band per cell (a fixed human's k_ph is flat at scenario.human_kp)."""
    names = [str(n) for n in ds["param_name"].values]
    kd_col = max(i for i, n in enumerate(names) if n.endswith("kd"))
    kp0 = io.per_run(ds, "scenario.human_kp").astype(float)
    human = ds["human_kp"].values
    human = np.where(np.isfinite(human) | ~np.isfinite(ds["theta"].values[:, :, kd_col]), human, kp0[:, None])
    fig, axes = F._grid(len(F._cells(ds)))
    for ax, (c, m) in zip(axes, F._cells(ds)):
        U = F._valid_updates(ds, m)
        x = np.arange(U)
        for i, (label, values) in enumerate((("human k_ph [N m/rad]", human[m][:, :U]),
                                             ("machine k_dm [N m s/rad]", ds["theta"].values[m][:, :U, kd_col]))):
            F._median_band(ax, x, values, f"C{i}", f"{label} median")
        ax.set_xlabel("policy update t")
        ax.set_ylabel("gain (median, IQR band)")
        ax.set_title(F._cell_title(ds, c, m), fontsize=9)
        ax.legend(fontsize=7)
    title = f"{study}: human stiffness and machine damping per update ({ds.sizes['run']} runs)"
    fig.suptitle(F._wrap(title, int(fig.get_figwidth() * 13)), fontsize=10)
    return F._save(fig, outdir, study, "human_gains", title, "")


def _seesaw_response(F, ds, outdir, study, seconds=5.0):
    cfg = io.config(ds)["scenario"]
    dt = float(cfg.get("dt", 1 / 60))
    phi0 = float(cfg.get("angle0_max", 0.5)) if cfg.get("start", "random") == "random" \
        else float(cfg.get("angle0", 0.5))
    kp, kd = seesaw_gains(ds)
    J = inertia(ds)
    fig, ax = F.plt.subplots(figsize=(7, 4.2), layout="constrained")
    steps = int(round(seconds / dt))
    kept = stats.kept_runs(ds)  # median final gains over the kept runs, as hmco.summary and the rules
    for i, (c, m) in enumerate(F._cells(ds)):
        m = m & kept
        if not m.any():
            continue
        Kp, Kd, j = float(np.nanmedian(kp[m])), float(np.nanmedian(kd[m])), float(J[m][0])
        t, phi = rollout(Kp, Kd, J=j, phi0=phi0, dt=dt, steps=steps)
        lab = io.cell_label(ds, c) or "median gains"
        ax.plot(t, phi, color=f"C{i}", lw=1.6,
                label=f"{lab}: K_p = {Kp:.3g}, K_d = {Kd:.3g}, ζ = {damping_ratio(Kp, Kd, j):.2f}")
    m0 = F._cells(ds)[0][1] & kept
    if m0.any():
        Kp = float(np.nanmedian(kp[m0]))
        j = float(J[m0][0])
        t, phi = rollout(Kp, 2 * math.sqrt(max(Kp, 0) * j), J=j, phi0=phi0, dt=dt, steps=steps)
        ax.plot(t, phi, "k--", lw=1, label=f"critical damping at K_p = {Kp:.3g} (ζ = 1)")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("seesaw angle φ [rad]")
    ax.legend(fontsize=7)
    title = (f"{study}: time response from the median learned gains, φ0 = {phi0:g} rad "
             f"({ds.sizes['run']} runs) — thesis Figs. 5.13, 5.19")
    ax.set_title(F._wrap(title, int(ax.figure.get_figwidth() * 12)), fontsize=9)
    return F._save(fig, outdir, study, "response", title, "5.13 5.19")


def cell_figures(ds, outdir, study):
    from .. import figures as F
    duo = len(ds["param_name"].values) > 1
    figs = [F._reward(ds, outdir, study, "5.15" if duo else "5.9"), _seesaw_zeta(F, ds, outdir, study),
            _seesaw_gains(F, ds, outdir, study), F._grad(ds, outdir, study, "5.17, 5.18" if duo else "5.12"),
            _seesaw_response(F, ds, outdir, study)]
    if "human_kp" in ds.variables and np.isfinite(ds["human_kp"].values).any():
        figs.append(_human_gains(F, ds, outdir, study))
    return figs


def sweep_metrics(ds, s):
    """The sweep figures' metrics from the summary s (hmco.figures._sweep_metrics): every final gain
    and ζ, median and IQR band, against critical damping."""
    def band(t, name):
        return np.column_stack([t[f"{name}_q1"].values, t[f"{name}_q3"].values])

    out = {}
    for p, n in enumerate(str(n) for n in s["param_name"].values):
        t = s.isel(param=p)
        out[f"final_{n}"] = (t["theta_final_median"].values, band(t, "theta_final"), f"final {n} (median, IQR)",
                             s["kd_star"].values if n.endswith(".kd") else None)
    out["zeta_final"] = (s["zeta_final_median"].values, band(s, "zeta_final"), "ζ of the final gains (median, IQR)",
                         np.ones(s.sizes["cell"]))
    return out
