"""Beyond the thesis (engine/MODEL.md §6.4): an error-and-effort adapting human on
the seesaw (Emken et al. 2007). Does the human slack — does k_ph fall while the machine learns its
damping — and where does the coupled system settle (k_ph, k_dm, ζ, settling time)?

The study sweeps `human.adapt` over "none" (the thesis' fixed human, the paired control) and an
adapting model. Per cell, over the kept runs: the median final k_ph, k_dm, total ζ = K_d/(2√(K_p J))
and the 2% settling time of the deterministic response from φ0 = 0.5 rad with the final gains, each
with the order-statistic CI of the median (base.median_and_ci), and the median learning settle episodes
(MODEL §5a). Verdict on
the hypothesis "the human slacks": reproduced when every adapting cell's median Δk_ph = k_ph,final −
k_ph,0 has a CI entirely below −min_drop (default 0); not reproduced when every such CI lies
entirely above −min_drop; partly when some cells slack and others surely do not; undecided when a CI
straddles −min_drop and its side would change that."""
from __future__ import annotations

import numpy as np

from .. import io, stats
from ..scenarios import seesaw
from .base import NOT, PARTLY, REPRODUCED, Result, Verdict, fmt, g, kept_cells, median_and_ci, unanimous


def settling_time(kp, kd, J=1.0, phi0=0.5, dt=1.0 / 60, horizon_s=20.0, band=0.02):
    """2% settling time [s] of the deterministic response with total gains; inf if never inside."""
    steps = int(round(horizon_s / dt))
    t, phi = seesaw.rollout(kp, kd, J=J, phi0=phi0, dt=dt, steps=steps)
    outside = np.flatnonzero(np.abs(phi) > band * abs(phi0))
    if outside.size == 0:
        return 0.0
    return float("inf") if outside[-1] == steps else float(t[outside[-1] + 1])


def final_state(ds):
    """Per run: (k_ph final, k_dm final, total ζ, settling time [s]). A fixed human's k_ph is its
    scenario.human_kp; k_dm is the machine's learned k_d (the last k_d parameter)."""
    names = [str(n) for n in ds["param_name"].values]
    kd_col = max(i for i, n in enumerate(names) if n.endswith("kd"))
    kdm = ds["theta_final"].values[:, kd_col]
    kp0 = io.per_run(ds, "scenario.human_kp").astype(float)
    kph = np.where(np.isfinite(ds["human_kp_final"].values), ds["human_kp_final"].values, kp0)
    kdh = io.per_run(ds, "scenario.human_kd").astype(float)
    J = seesaw.inertia(ds)
    zeta = seesaw.damping_ratio(kph, kdm + kdh, J)
    ts = np.array([settling_time(a, b, J=j) if np.isfinite(a) and np.isfinite(b) else np.nan
                   for a, b, j in zip(kph, kdm + kdh, J)])
    return kph, kdm, zeta, ts, kp0


def rule_slacking(files, rule):
    ds = files[0]
    kph, kdm, zeta, ts, kp0 = final_state(ds)
    _, settle_eps = stats.settle(ds)
    adapt = io.per_cell(ds, "human.adapt").astype(str)
    axes = io.sweep_axes(ds)
    label = lambda c: ", ".join(f"{a} = {fmt(ds[a].values[c])}" for a in axes) or "all runs"  # noqa: E731
    table = [["cell", "runs", "k_ph final (95% CI)", "Δk_ph (95% CI)", "k_dm final (95% CI)",
              "ζ final (95% CI)", "settling time [s] (95% CI)", "settle episodes (median)"]]
    verdicts, sentences = [], []
    for c, mask in kept_cells(ds):
        cell = lambda x: median_and_ci(x[mask])  # noqa: E731
        k, d, z, t = cell(kph), cell(kdm), cell(zeta), cell(ts)
        dk = cell(kph - kp0)
        ci = lambda m: f"{g(m[0])} [{g(m[1])}, {g(m[2])}]"  # noqa: E731
        table.append([label(c), int(mask.sum()), ci(k), ci(dk), ci(d), ci(z), ci(t),
                      g(float(np.nanmedian(settle_eps[mask])) if mask.any() else float("nan"))])
        sentences.append(f"{label(c)}: k_ph → {g(k[0])}, k_dm → {g(d[0])}, ζ → {g(z[0])}, "
                         f"settling {g(t[0])} s")
        if adapt[c] != "none":
            drop = rule.get("min_drop", 0.0)
            if dk[2] < -drop:
                verdicts.append(REPRODUCED)
                sentences.append(f"the adapting human slacks: median Δk_ph = {g(dk[0])} "
                                 f"(95% CI [{g(dk[1])}, {g(dk[2])}]) N m/rad")
            elif dk[1] > -drop:
                verdicts.append(NOT)
                sentences.append(f"no slacking: median Δk_ph = {g(dk[0])} (95% CI [{g(dk[1])}, {g(dk[2])}])")
            else:
                verdicts.append(Verdict(NOT, REPRODUCED))
                sentences.append(f"Δk_ph = {g(dk[0])}, CI [{g(dk[1])}, {g(dk[2])}] straddles −{g(drop)}: "
                                 "undecided at this replicate count")
    # Every adapting cell slacks → reproduced; none does, every CI above → not reproduced; else partly
    # (undecided as far as a straddling CI matters).
    verdict = unanimous(verdicts) if verdicts else PARTLY
    return Result(verdict=verdict, reason="; ".join(sentences) + ".", table=table)
