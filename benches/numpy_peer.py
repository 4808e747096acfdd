#!/usr/bin/python3
"""The NumPy peer (a comparison point of DESIGN.md "Performance"): the engine's model and learning
rule written the way a NumPy user would, vectorised over runs. Same math as the engine and the scalar reference (engine/MODEL.md §6.1/§6.2,
Algorithm 3 with the §3 estimator and the SE stop rule, §4 LM update with harmonic α, §5 stop), same
settings as the throughput benchmarks (benches/bench_common.hpp): thesis joystick (screen 70,
Σ 0.1, γ 0.85, K 50, β 50°, M 2) and seesaw (k_ph 10, Σ 1, γ 0.95, K 120, k_d ∈ [1, 250], M 1),
loops of exactly 10 episodes (n_min = n_max = 10).

All runs start together and step in lockstep; finished runs keep being stepped (masked) until the
last one ends, and only active run-steps are counted, as in the engine. Random numbers: NumPy's
default Generator (PCG64), so results agree with the engine in distribution only.

Prints one JSON object: env-steps/s per scenario and run count (median of --repeats) and the mean
final parameter, which run_all records next to the engine's."""
import argparse
import json
import time

import numpy as np

N_MIN = N_MAX = 10
GRAD_REL_TOL = 0.1
ALPHA0, LM_LAMBDA0, LM_DECAY = 0.9, 0.1, 0.9
THETA_TOL, PATIENCE = 1e-3, 3
DT = 1.0 / 60.0


class Learner:
    """Per-run loop sums (engine/MODEL.md §3), LM update (Eq. 4.9) and run termination (§5) over R runs."""

    def __init__(self, theta0, runs, max_updates, lower=-np.inf, upper=np.inf):
        self.theta = np.full(runs, theta0, dtype=float)
        self.updates = np.zeros(runs, dtype=np.int64)
        self.calm = np.zeros(runs, dtype=np.int64)
        self.active = np.ones(runs, dtype=bool)
        self.sums = np.zeros((6, runs))  # n, Σz²G, Σz², ΣzG, Σz, Σz²G²
        self.max_updates, self.lower, self.upper = max_updates, lower, upper

    def end_episodes(self, idx, z, g_ret):
        """Folds the episodes that ended in runs `idx`; returns the runs whose update changed θ."""
        s = self.sums
        z2 = z * z
        s[0, idx] += 1
        s[1, idx] += z2 * g_ret
        s[2, idx] += z2
        s[3, idx] += z * g_ret
        s[4, idx] += z
        s[5, idx] += z2 * g_ret * g_ret
        n, z2g, z2s, zg, zs, z2g2 = s[:, idx]
        b = np.where(z2s > 0, z2g / np.where(z2s > 0, z2s, 1.0), 0.0)
        grad = (zg - b * zs) / n
        with np.errstate(invalid="ignore", divide="ignore"):
            var = np.maximum(0.0, (z2g2 - 2 * b * z2g + b * b * z2s - n * grad * grad) / (n - 1))
            se = np.where(n >= 2, np.sqrt(var / n), np.inf)
        loop_end = ((n >= N_MIN) & (se <= GRAD_REL_TOL * np.abs(grad))) | (n >= N_MAX)
        u = idx[loop_end]
        if u.size:
            t = self.updates[u] + 1
            step = ALPHA0 / t + LM_LAMBDA0 * LM_DECAY ** (t - 1)
            new = np.clip(self.theta[u] + step * grad[loop_end], self.lower, self.upper)
            self.calm[u] = np.where(np.abs(new - self.theta[u]) <= THETA_TOL, self.calm[u] + 1, 0)
            self.theta[u] = new
            self.updates[u] = t
            s[:, u] = 0.0
            done = (self.calm[u] >= PATIENCE) | (t >= self.max_updates) | ~np.isfinite(new)
            self.active[u[done]] = False
        return u


def joystick(runs, rng, screen=70.0, sigma=0.1, gamma=0.85, horizon=50, twist_deg=50.0, max_updates=2):
    L, sd, reach2, beta = screen, np.sqrt(sigma), 1.0, np.deg2rad(twist_deg)
    learner = Learner(0.0, runs, max_updates)
    px = np.full(runs, L / 2)
    py = np.full(runs, L / 2)
    qx, qy = rng.uniform(0, L, runs), rng.uniform(0, L, runs)
    k = np.zeros(runs, dtype=np.int64)
    ret, disc, score = np.zeros(runs), np.ones(runs), np.zeros(runs)
    c, s = np.cos(beta - learner.theta), np.sin(beta - learner.theta)
    steps = 0
    while learner.active.any():
        dx, dy = qx - px, qy - py
        dist = np.sqrt(dx * dx + dy * dy)
        inv = np.divide(1.0, dist, out=np.zeros_like(dist), where=dist > 0)
        ux, uy = dx * inv, dy * inv                                   # Eq. 5.1
        ex, ey = rng.standard_normal(runs), rng.standard_normal(runs)
        ax = c * ux - s * uy + sd * ex                                # μ = R(ψ)d, Eq. 5.3
        ay = s * ux + c * uy + sd * ey
        nx = np.clip(px + DT * ax, 0.0, L)                            # Eq. 5.4
        ny = np.clip(py + DT * ay, 0.0, L)
        mx, my = nx - px, ny - py
        moved = np.sqrt(mx * mx + my * my)
        rx, ry = qx - nx, qy - ny
        nd2 = rx * rx + ry * ry
        pinned = moved <= 1e-12
        r = np.where(pinned, 0.0, 1.0 + (dist - np.sqrt(nd2)) / np.where(pinned, 1.0, moved))  # Eq. 5.5
        score += ((s * ux + c * uy) * ex + (-c * ux + s * uy) * ey) / sd
        ret += disc * r
        disc *= gamma
        px, py = nx, ny
        k += 1
        steps += int(np.count_nonzero(learner.active))
        ended = np.flatnonzero(learner.active & ((nd2 <= reach2) | (k >= horizon)))
        if ended.size:
            updated = learner.end_episodes(ended, score[ended], ret[ended])
            px[ended] = L / 2                                          # fixed start, new target
            py[ended] = L / 2
            qx[ended] = rng.uniform(0, L, ended.size)
            qy[ended] = rng.uniform(0, L, ended.size)
            k[ended] = 0
            ret[ended], disc[ended], score[ended] = 0.0, 1.0, 0.0
            if updated.size:
                c[updated] = np.cos(beta - learner.theta[updated])
                s[updated] = np.sin(beta - learner.theta[updated])
    return steps, float(learner.theta.mean())


def seesaw(runs, rng, sigma=1.0, gamma=0.95, horizon=120, human_kp=10.0, kd0=1.0, max_updates=1):
    sd, angle0_max = np.sqrt(sigma), 0.5
    learner = Learner(kd0, runs, max_updates, lower=1.0, upper=250.0)
    steps = 0
    while learner.active.any():
        # All episodes have K steps (no fall angle), so the runs stay in step: one episode at a time.
        phi = rng.uniform(-angle0_max, angle0_max, runs)
        omega = np.zeros(runs)
        kd = learner.theta.copy()
        zeta = kd / (2.0 * np.sqrt(human_kp))                         # Eq. 5.13, J = 1
        ret, disc, score = np.zeros(runs), np.ones(runs), np.zeros(runs)
        for _ in range(horizon):
            eps = rng.standard_normal(runs)
            score -= omega * eps / sd
            torque = -human_kp * phi - kd * omega + sd * eps          # Eqs. 5.10–5.11
            omega = omega + DT * torque                               # Eq. 5.8
            phi = phi + DT * omega
            ret += disc * (-(1.0 - zeta) ** 2 - phi * phi)            # Eq. 5.14
            disc *= gamma
        active = np.flatnonzero(learner.active)
        steps += horizon * active.size
        learner.end_episodes(active, score[active], ret[active])
    return steps, float(learner.theta.mean())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, nargs="+", default=[256, 1024, 4096])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--scenarios", nargs="+", default=["joystick", "seesaw"])
    args = ap.parse_args()
    out = {"numpy_version": np.__version__, "results": []}
    for name in args.scenarios:
        fn = joystick if name == "joystick" else seesaw
        for runs in args.runs:
            rates, means = [], []
            for rep in range(args.repeats):
                rng = np.random.default_rng(12345 + rep)
                t0 = time.perf_counter()
                c0 = time.process_time()
                steps, mean = fn(runs, rng)
                wall, cpu = time.perf_counter() - t0, time.process_time() - c0
                rates.append({"steps": steps, "wall_seconds": wall, "cpu_seconds": cpu})
                means.append(mean)
            wall_rates = sorted(r["steps"] / r["wall_seconds"] for r in rates)
            cpu_rates = sorted(r["steps"] / r["cpu_seconds"] for r in rates)
            out["results"].append({
                "scenario": name, "runs": runs, "repeats": rates,
                "env_steps_per_second_median": wall_rates[len(wall_rates) // 2],
                "env_steps_per_cpu_second_median": cpu_rates[len(cpu_rates) // 2],
                "mean_final_param": float(np.mean(means)),
            })
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
