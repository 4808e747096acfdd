#!/usr/bin/python3
"""benches/run_all's JSON → Markdown: env-steps/s and ratios (engine / scalar, engine / NumPy at its
best run count), the lane scan, thread efficiency, the K/H exponents of the time per policy update
with their fit errors, peak RSS and the performance targets (throughput against the scalar and NumPy
peers, thread scaling, lane count, memory), met or not.

The K/H fit is hmco.complexity_fit's, the one the reproduction report's complexity claim uses, so
the two quote the same exponents (imported with analysis/python on sys.path: run_all calls this
script without PYTHONPATH).

The machine is shared, so single-thread rates are given twice: per wall second (Google Benchmark's
items_per_second) and per CPU second of the process (items / process CPU time), which is far less
sensitive to other load. Targets are judged on the CPU-second rates for single-thread comparisons
and on wall seconds for the thread scaling (where wall time is the point)."""
import argparse
import json
import math
import pathlib
import re
import statistics
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "analysis" / "python"))
from hmco.complexity_fit import cpu_seconds_per_update, fit_power_law, thesis_regime  # noqa: E402


def load_gbench(path):
    """{run_name: {'wall_rate', 'cpu_rate', 'real_time', 'cpu_time', counters..., 'error'}} from medians."""
    data = json.loads(pathlib.Path(path).read_text())
    out = {}
    for b in data.get("benchmarks", []):
        name = b.get("run_name", b["name"])
        agg = b.get("aggregate_name")
        if agg not in (None, "median"):
            continue
        name = re.sub(r"/(min_time|min_warmup_time|real_time|process_time|iterations|repeats)[^/]*", "", name)
        entry = dict(b)
        if b.get("error_occurred"):
            entry["error"] = b.get("error_message", "error")
        rt, ct = b.get("real_time"), b.get("cpu_time")
        if "items_per_second" in b and rt and ct:
            entry["wall_rate"] = b["items_per_second"]
            entry["cpu_rate"] = b["items_per_second"] * rt / ct
        out[name] = entry
    return out, data.get("context", {})


def fmt_rate(x):
    return "—" if x is None or not math.isfinite(x) else f"{x / 1e6:.2f} M/s"


def fmt_ratio(x):
    return "—" if x is None or not math.isfinite(x) else f"{x:.2f}×"


def fit_exponents(rows, key):
    """hmco.complexity_fit.fit_power_law of rows' time `key` ("cpu" or "wall") as the summary's dict:
    a, b_K, c_H, their standard errors se_a/se_b/se_c, r2 (NaN throughout if the rows do not
    determine the fit)."""
    fit = fit_power_law([(r["K"], r["H"], r[key]) for r in rows])
    if fit is None:
        return dict.fromkeys(["a", "b_K", "c_H", "se_a", "se_b", "se_c", "r2"], math.nan)
    (a, b, c), (sa, sb, sc) = fit.coef, fit.se
    return {"a": a, "b_K": b, "c_H": c, "se_a": sa, "se_b": sb, "se_c": sc, "r2": fit.r2}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", required=True, help="folder with run_all's raw outputs")
    ap.add_argument("--out", required=True, help="output path without extension (.json and .md are written)")
    args = ap.parse_args()
    d = pathlib.Path(args.dir)
    g = {}
    context = {}
    for f in ["bench_env_step", "bench_scalar", "bench_study", "bench_policy_update", "bench_env_step_native",
              "bench_rbf", "bench_rbf_bound"]:
        p = d / f"{f}.json"
        if p.exists() and p.stat().st_size:
            runs, ctx = load_gbench(p)
            if f.endswith("native"):
                runs = {"native/" + k: v for k, v in runs.items()}
            g.update(runs)
            context = context or ctx
    numpy_res = json.loads((d / "numpy_peer.json").read_text()) if (d / "numpy_peer.json").exists() else {"results": []}
    memory = json.loads((d / "memory.json").read_text()) if (d / "memory.json").exists() else {}
    whole = json.loads((d / "whole_process.json").read_text()) if (d / "whole_process.json").exists() else {}
    whole_native = (json.loads((d / "whole_process_native.json").read_text())
                    if (d / "whole_process_native.json").exists() else {})
    rss_kib = None
    tv = d / "memory.time"
    if tv.exists():
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", tv.read_text())
        rss_kib = int(m.group(1)) if m else None
    cpu_model = (d / "cpu_model.txt").read_text().strip() if (d / "cpu_model.txt").exists() else "unknown"
    load = (d / "load.txt").read_text().strip() if (d / "load.txt").exists() else ""

    def rate(name, kind="cpu_rate"):
        e = g.get(name)
        return None if e is None or "error" in e else e.get(kind)

    lanes = [1, 8, 64, 512, 4096]
    summary = {"cpu_model": cpu_model, "load": load, "context": context, "scenarios": {}, "targets": {}}
    md = [f"# hmco benchmarks — {cpu_model}", "",
          f"Date: {context.get('date', '?')}; host CPUs: {context.get('num_cpus', '?')} @ "
          f"{context.get('mhz_per_cpu', '?')} MHz; Google Benchmark library: {context.get('library_build_type', '?')} build "
          f"(the Debian package's harness; hmco itself is Release); "
          f"load while running: {load}", "",
          "Rates are medians of 3 repetitions. *CPU* = env-steps per second of process CPU time (robust on "
          "this shared machine), *wall* = per wall-clock second. All single-thread comparisons are of one "
          "run of `benches/run_all`. Settings: `benches/bench_common.hpp` (thesis §8 settings, loops of "
          "exactly 10 episodes, joystick M = 2, seesaw M = 1; 8192 runs).", ""]

    # Throughput table.
    md += ["## Env-steps/s, one thread", "",
           "| scenario | engine best lanes (CPU) | engine 512 lanes (CPU / wall) | scalar (CPU / wall) | NumPy best (CPU / wall, runs) | engine/scalar (CPU) | engine/NumPy (CPU) | engine/scalar (wall) | engine/NumPy (wall) |",
           "|---|---|---|---|---|---|---|---|---|"]
    for sc in ["joystick", "seesaw"]:
        eng = {L: rate(f"env_step/{sc}/lanes:{L}") for L in lanes}
        engw = {L: rate(f"env_step/{sc}/lanes:{L}", "wall_rate") for L in lanes}
        valid = {L: v for L, v in eng.items() if v}
        best_l = max(valid, key=valid.get) if valid else None
        best = valid.get(best_l)
        best_w = max((v for v in engw.values() if v), default=None)
        sc_cpu, sc_wall = rate(f"scalar/{sc}"), rate(f"scalar/{sc}", "wall_rate")
        np_rows = [r for r in numpy_res["results"] if r["scenario"] == sc]
        np_best = max(np_rows, key=lambda r: r["env_steps_per_cpu_second_median"]) if np_rows else None
        np_cpu = np_best["env_steps_per_cpu_second_median"] if np_best else None
        np_wall = max((r["env_steps_per_second_median"] for r in np_rows), default=None)
        ratio = lambda a, b: a / b if a and b else None
        s = {"engine_cpu": eng, "engine_wall": engw, "best_lanes": best_l, "scalar_cpu": sc_cpu, "scalar_wall": sc_wall,
             "numpy_best_cpu": np_cpu, "numpy_best_wall": np_wall, "numpy_best_runs": np_best["runs"] if np_best else None,
             "engine_over_scalar_cpu": ratio(best, sc_cpu), "engine_over_numpy_cpu": ratio(best, np_cpu),
             "engine_over_scalar_wall": ratio(best_w, sc_wall), "engine_over_numpy_wall": ratio(best_w, np_wall)}
        summary["scenarios"][sc] = s
        md.append(f"| {sc} | {fmt_rate(best)} ({best_l}) | {fmt_rate(eng[512])} / {fmt_rate(engw[512])} | "
                  f"{fmt_rate(sc_cpu)} / {fmt_rate(sc_wall)} | {fmt_rate(np_cpu)} / {fmt_rate(np_wall)} "
                  f"({s['numpy_best_runs']}) | {fmt_ratio(s['engine_over_scalar_cpu'])} | "
                  f"{fmt_ratio(s['engine_over_numpy_cpu'])} | {fmt_ratio(s['engine_over_scalar_wall'])} | "
                  f"{fmt_ratio(s['engine_over_numpy_wall'])} |")
    md.append("")

    # Lane scan.
    md += ["## Lane scan (engine, one thread, CPU-second rate; relative to the best lane count)", "",
           "| scenario | " + " | ".join(f"lanes {L}" for L in lanes) + " |", "|---|" + "---|" * len(lanes)]
    for sc in ["joystick", "seesaw"]:
        eng = summary["scenarios"][sc]["engine_cpu"]
        best = max((v for v in eng.values() if v), default=None)
        md.append(f"| {sc} | " + " | ".join(f"{fmt_rate(eng[L])} ({eng[L] / best:.2f})" if eng[L] and best else "—"
                                             for L in lanes) + " |")
    md.append("")

    # NumPy detail.
    if numpy_res["results"]:
        md += [f"## NumPy peer (numpy {numpy_res.get('numpy_version', '?')}, one thread)", "",
               "| scenario | runs | CPU rate | wall rate | mean final param |", "|---|---|---|---|---|"]
        for r in numpy_res["results"]:
            md.append(f"| {r['scenario']} | {r['runs']} | {fmt_rate(r['env_steps_per_cpu_second_median'])} | "
                      f"{fmt_rate(r['env_steps_per_second_median'])} | {r['mean_final_param']:.3f} |")
        md.append("")

    # Cross-check.
    md += ["## Scalar reference vs engine (final-parameter distribution over 4000 runs each)", "",
           "| scenario | engine mean ± sd | scalar mean ± sd | z (mean) | z (log sd) | verdict |", "|---|---|---|---|---|---|"]
    for sc in ["joystick", "seesaw"]:
        e = g.get(f"scalar_check/{sc}")
        if not e:
            md.append(f"| {sc} | — | — | — | — | not run |")
            continue
        verdict = "FAIL: " + e["error"] if "error" in e else "agree (|z| ≤ 4)"
        md.append(f"| {sc} | {e.get('engine_mean', float('nan')):.4f} ± {e.get('engine_sd', float('nan')):.4f} | "
                  f"{e.get('scalar_mean', float('nan')):.4f} ± {e.get('scalar_sd', float('nan')):.4f} | "
                  f"{e.get('z_mean', float('nan')):.2f} | {e.get('z_sd', float('nan')):.2f} | {verdict} |")
        summary.setdefault("cross_check", {})[sc] = {k: e.get(k) for k in
                                                    ["engine_mean", "engine_sd", "scalar_mean", "scalar_sd", "z_mean", "z_sd", "error"]}
    md.append("")

    # Threads.
    t1, t2 = rate("study/threads:1", "wall_rate"), rate("study/threads:2", "wall_rate")
    c1, c2 = rate("study/threads:1"), rate("study/threads:2")
    speedup = t2 / t1 if t1 and t2 else None
    summary["threads"] = {"wall_rate_1": t1, "wall_rate_2": t2, "speedup_wall": speedup,
                          "cpu_rate_1": c1, "cpu_rate_2": c2}
    md += ["## Whole study (3-cell joystick sweep, 12288 runs, default lanes)", "",
           "| threads | wall rate | rate per process-CPU second |", "|---|---|---|",
           f"| 1 | {fmt_rate(t1)} | {fmt_rate(c1)} |", f"| 2 | {fmt_rate(t2)} | {fmt_rate(c2)} |", "",
           f"Speed-up 2 vs 1 thread (wall): {fmt_ratio(speedup)}, parallel efficiency "
           f"{(speedup / 2 * 100 if speedup else float('nan')):.0f}%. The CPU-second rates show the work per "
           "step; on a machine whose other load takes a core, wall-clock scaling cannot reach 2×.", ""]

    # Policy update fit.
    rows, compact = [], []  # dense features (support 0, or files from before the support axis); compact
    for name, e in g.items():
        m = re.match(r"policy_update/K:(\d+)/H:(\d+)(?:/support:(\d+))?$", name)
        if m and "error" not in e and "seconds_per_update" in e:
            row = {"K": int(m.group(1)), "H": int(m.group(2)), "wall": e["seconds_per_update"],
                   "cpu": cpu_seconds_per_update(e), "support": int(m.group(3) or 0)}
            (rows if row["support"] == 0 else compact).append(row)
    if len(rows) >= 4:
        fits = {key: fit_exponents(rows, key) for key in ["cpu", "wall"]}
        # The same fit restricted to H ≥ 16, where the O(H) per-step work dominates the fixed per-step cost.
        fits["cpu_H_ge_16"] = fit_exponents([r for r in rows if r["H"] >= 16], "cpu")
        # Where the thesis says H has no impact (K > H): the fit the report and the README quote.
        kh = [r for r in rows if thesis_regime(r["K"], r["H"])]
        fits["cpu_K_gt_H"] = fit_exponents(kh, "cpu")
        thesis_fit = fit_power_law([(r["K"], r["H"], r["cpu"]) for r in kh])
        # The dense-score model T = N·K·(t0 + t1·H): per-step fixed cost t0 and per-parameter cost t1.
        X = np.array([[20 * r["K"], 20 * r["K"] * r["H"]] for r in rows], float)
        y = np.array([r["cpu"] for r in rows])
        w = 1.0 / y  # relative errors
        lin, *_ = np.linalg.lstsq(X * w[:, None], y * w, rcond=None)
        res = (y - X @ lin) * w
        cov = float(res @ res) / (len(y) - 2) * np.linalg.inv((X * w[:, None]).T @ (X * w[:, None]))
        fits["linear_t0_t1"] = {"t0_ns_per_step": lin[0] * 1e9, "t1_ns_per_step_param": lin[1] * 1e9,
                                "se_t0": float(np.sqrt(cov[0, 0])) * 1e9, "se_t1": float(np.sqrt(cov[1, 1])) * 1e9,
                                "rms_rel_residual": float(np.sqrt(res @ res / len(y)))}
        summary["policy_update"] = {"grid": rows, "fits": fits}
        Ks = sorted({r["K"] for r in rows})
        Hs = sorted({r["H"] for r in rows})
        tab = {(r["K"], r["H"]): r["cpu"] for r in rows}
        md += ["## Time per policy update (joystick, rbf family, N = 20 episodes, CPU seconds)", "",
               "| K \\ H | " + " | ".join(str(h) for h in Hs) + " |", "|---|" + "---|" * len(Hs)]
        for k in Ks:
            md.append(f"| {k} | " + " | ".join(f"{tab[(k, h)] * 1e3:.3g} ms" if (k, h) in tab else "—" for h in Hs) + " |")
        f = fits["cpu"]
        fb = fits["cpu_H_ge_16"]
        fw = fits["wall"]
        md += ["", "Fit log T = a + b log K + c log H (least squares, standard errors from the residuals):", "",
               "| data | b (K exponent) | c (H exponent) | R² |", "|---|---|---|---|",
               f"| all {len(rows)} points, CPU time | {f['b_K']:.3f} ± {f['se_b']:.3f} | {f['c_H']:.3f} ± {f['se_c']:.3f} | {f['r2']:.4f} |",
               f"| H ≥ 16, CPU time | {fb['b_K']:.3f} ± {fb['se_b']:.3f} | {fb['c_H']:.3f} ± {fb['se_c']:.3f} | {fb['r2']:.4f} |",
               f"| K > H only ({len(kh)} points, where the thesis says H has no impact), CPU time | {fits['cpu_K_gt_H']['b_K']:.3f} ± {fits['cpu_K_gt_H']['se_b']:.3f} | {fits['cpu_K_gt_H']['c_H']:.3f} ± {fits['cpu_K_gt_H']['se_c']:.3f} | {fits['cpu_K_gt_H']['r2']:.4f} |",
               f"| all {len(rows)} points, wall time | {fw['b_K']:.3f} ± {fw['se_b']:.3f} | {fw['c_H']:.3f} ± {fw['se_c']:.3f} | {fw['r2']:.4f} |",
               "",
               "The number the reproduction report and the README quote (K > H, CPU time): T ∝ "
               + (thesis_fit.exponents() if thesis_fit else "— (too few points)") + ".",
               "",
               f"Dense-score model T = N·K·(t0 + t1·H), weighted least squares on relative error: "
               f"t0 = {fits['linear_t0_t1']['t0_ns_per_step']:.1f} ± {fits['linear_t0_t1']['se_t0']:.1f} ns per step, "
               f"t1 = {fits['linear_t0_t1']['t1_ns_per_step_param']:.2f} ± {fits['linear_t0_t1']['se_t1']:.2f} ns per step and parameter "
               f"(rms relative residual {fits['linear_t0_t1']['rms_rel_residual']:.2f}). "
               "The log-log H exponent is below 1 because t0 dominates at small H.",
               "",
               "Thesis claim T = O(M·N·max(K, H)) predicts, for K > H, b ≈ 1 and c ≈ 0 (\"H has no impact\"); "
               "a dense score predicts T = O(M·N·K·H), i.e. b ≈ 1 and c → 1 once the O(H) work dominates. "
               + ("The measured H exponent is clearly non-zero even where K > H, so the thesis' claim does not hold "
                  "for this implementation: the time is K × (fixed per-step cost + O(H))."
                  if fits["cpu_K_gt_H"]["c_H"] > 3 * fits["cpu_K_gt_H"]["se_c"] + 0.1 else
                  "The measured H exponent is compatible with 0: the thesis' claim holds here."), ""]

    # The same grid with compact features (a step touches at most (2R+1)² weights).
    if len(compact) >= 4:
        R = compact[0]["support"]
        # Below H = 64 the (2R + 1)² window covers the whole grid: compact is dense there (the report's
        # rule fits the same points, data/thesis_reference.toml min_h).
        wide = [r for r in compact if r["H"] >= 64]
        kh_c = [r for r in wide if thesis_regime(r["K"], r["H"])]
        fc, fc_kh = fit_exponents(wide, "cpu"), fit_exponents(kh_c, "cpu")
        summary["policy_update_compact"] = {"support": R, "grid": compact, "fits": {"cpu": fc, "cpu_K_gt_H": fc_kh}}
        Ks = sorted({r["K"] for r in compact})
        Hs = sorted({r["H"] for r in compact})
        tab = {(r["K"], r["H"]): r["cpu"] for r in compact}
        md += [f"## Time per policy update, compact features (rbf_support = {R}), CPU seconds", "",
               "| K \\ H | " + " | ".join(str(h) for h in Hs) + " |", "|---|" + "---|" * len(Hs)]
        for k in Ks:
            md.append(f"| {k} | " + " | ".join(f"{tab[(k, h)] * 1e3:.3g} ms" if (k, h) in tab else "—" for h in Hs) + " |")
        md += ["", "| data | b (K exponent) | c (H exponent) | R² |", "|---|---|---|---|",
               f"| all {len(wide)} points with H ≥ 64 | {fc['b_K']:.3f} ± {fc['se_b']:.3f} | {fc['c_H']:.3f} ± {fc['se_c']:.3f} | {fc['r2']:.4f} |",
               f"| K > H, H ≥ 64 ({len(kh_c)} points) | {fc_kh['b_K']:.3f} ± {fc_kh['se_b']:.3f} | {fc_kh['c_H']:.3f} ± {fc_kh['se_c']:.3f} | {fc_kh['r2']:.4f} |",
               "", "Compact features predict T = O(M·N·K + M·H): b ≈ 1 and c ≈ 0 where K > H, the thesis' claim.", ""]

    # Whole process (benches/whole_process.py): what a user measures with `hmco run --threads 1`.
    if whole.get("whole_process"):
        wp = whole["whole_process"]
        rot = next((r for r in wp if r["name"] == "rotation"), None)
        summary["whole_process"] = wp
        md += [f"## Whole process: `hmco run {whole.get('study', '')} --threads 1` "
               f"(medians of {whole.get('repeats')}, min–max)", "",
               "| policy | H | ns per env-step (CPU) | spread | ns per env-step (wall) | vs rotation (CPU) |",
               "|---|---|---|---|---|---|"]
        for r in wp:
            ratio = r["ns_per_step_cpu"] / rot["ns_per_step_cpu"] if rot else float("nan")
            md.append(f"| {r['name']} | {r['H']} | {r['ns_per_step_cpu']:.1f} | "
                      f"{r['cpu_spread'][0]:.1f}–{r['cpu_spread'][1]:.1f} | {r['ns_per_step_wall']:.1f} | {ratio:.2f}× |")
        md.append("")
        for label, w in [("default build", whole), ("HMCO_NATIVE=ON", whole_native)]:
            pairs = w.get("scalar_pairs")
            if pairs:
                q = sorted(p["ratio"] for p in pairs)
                summary.setdefault("whole_process_vs_scalar", {})[label] = {"pairs": pairs, "median": w["scalar_ratio_median"]}
                md.append(f"Rotation, {label}, against the scalar reference run right after it ({len(pairs)} pairs): "
                          f"median {w['scalar_ratio_median']:.2f}× (pairs {q[0]:.2f}–{q[-1]:.2f}×; rotation "
                          f"{statistics.median(p['rotation_cpu_rate'] for p in pairs) / 1e6:.1f} M/s, scalar "
                          f"{statistics.median(p['scalar_cpu_rate'] for p in pairs) / 1e6:.1f} M/s per CPU second).")
        md.append("")

    # Memory.
    if rss_kib:
        summary["memory"] = {"peak_rss_kib": rss_kib, "driver": memory}
        md += ["## Memory", "",
               f"Peak RSS of a joystick study of {memory.get('runs', '?')} runs, max_updates = {memory.get('max_updates', '?')} "
               f"(K = {memory.get('horizon')}, N = {memory.get('n_min')} so it finishes in seconds; records discarded), "
               f"{memory.get('threads')} threads, {memory.get('lanes')} lanes: **{rss_kib / 1024:.1f} MiB** "
               f"({memory.get('env_steps', 0):.3g} env steps in {memory.get('wall_seconds', 0):.1f} s).", ""]

    # Native build.
    nat = {sc: max((v.get("cpu_rate") or 0 for k, v in g.items() if k.startswith(f"native/env_step/{sc}/")), default=0) or None
           for sc in ["joystick", "seesaw"]}
    if any(nat.values()):
        summary["native"] = {sc: {"engine_cpu": nat[sc], "over_scalar": nat[sc] / summary["scenarios"][sc]["scalar_cpu"]
                                  if nat[sc] and summary["scenarios"][sc]["scalar_cpu"] else None} for sc in nat}
        md += ["## HMCO_NATIVE=ON (-march=native), best of lanes 64/512/4096, vs the portable scalar reference", "",
               "| scenario | engine native (CPU) | / scalar |", "|---|---|---|"]
        for sc in nat:
            md.append(f"| {sc} | {fmt_rate(nat[sc])} | {fmt_ratio(summary['native'][sc]['over_scalar'])} |")
        md.append("")

    # Targets.
    js, ss = summary["scenarios"]["joystick"], summary["scenarios"]["seesaw"]
    lane_ok = None
    for sc in ["joystick", "seesaw"]:
        eng = summary["scenarios"][sc]["engine_cpu"]
        best = max((v for v in eng.values() if v), default=None)
        if best and eng[512]:
            ok = eng[512] >= 0.9 * best
            lane_ok = ok if lane_ok is None else lane_ok and ok
    targets = [
        ("joystick 1 thread ≥ 4× scalar", js["engine_over_scalar_cpu"], 4.0),
        ("joystick 1 thread ≥ 4× NumPy (best run count)", js["engine_over_numpy_cpu"], 4.0),
        ("joystick HMCO_NATIVE=ON ≥ 8× scalar", summary.get("native", {}).get("joystick", {}).get("over_scalar"), 8.0),
        ("seesaw 1 thread ≥ 4× scalar", ss["engine_over_scalar_cpu"], 4.0),
        ("2 threads ≥ 1.8× 1 thread (wall)", speedup, 1.8),
    ]
    md += ["## Performance targets", "", "| target | measured | met |", "|---|---|---|"]
    for name, val, want in targets:
        met = val is not None and val >= want
        summary["targets"][name] = {"measured": val, "wanted": want, "met": met}
        md.append(f"| {name} | {fmt_ratio(val)} | {'yes' if met else 'NO'} |")
    # The whole-process targets (ratios from interleaved pairs; ns per env-step per CPU second).
    wp = {(r["name"], r["H"]): r["ns_per_step_cpu"] for r in whole.get("whole_process", [])}
    rot_ns = wp.get(("rotation", 1))
    d1, d16, d1024 = wp.get(("rbf dense", 1)), wp.get(("rbf dense", 16)), wp.get(("rbf dense", 1024))
    upper = [  # (name, measured, limit, unit): met when measured ≤ limit
        ("whole process: rbf_grid = 1 ≤ 1.5× rotation", d1 / rot_ns if d1 and rot_ns else None, 1.5, "×"),
        ("whole process: rbf dense H = 1024 ≤ 150 ns per env-step", d1024, 150.0, " ns"),
        ("whole process: marginal cost ≤ 0.15 ns per parameter ((H 1024 − H 16)/1008)",
         (d1024 - d16) / 1008 if d1024 and d16 else None, 0.15, " ns"),
    ]
    lower = [
        ("whole process: rotation ≥ 8× scalar (default build)", whole.get("scalar_ratio_median"), 8.0),
        ("whole process: rotation ≥ 10× scalar (HMCO_NATIVE=ON)", whole_native.get("scalar_ratio_median"), 10.0),
    ]
    for name, val, want in lower:
        met = val is not None and val >= want
        summary["targets"][name] = {"measured": val, "wanted": want, "met": met}
        md.append(f"| {name} | {fmt_ratio(val)} | {'yes' if met else 'NO'} |")
    for name, val, limit, unit in upper:
        met = val is not None and val <= limit
        summary["targets"][name] = {"measured": val, "limit": limit, "met": met}
        md.append(f"| {name} | {'—' if val is None else f'{val:.3g}{unit}'} | {'yes' if met else 'NO'} |")
    summary["targets"]["512 lanes within 10% of best"] = {"met": bool(lane_ok)}
    md.append(f"| 512 lanes within 10% of the best lane count (both scenarios) | see lane scan | {'yes' if lane_ok else 'NO'} |")
    rss_ok = rss_kib is not None and rss_kib < 1024 * 1024
    summary["targets"]["peak RSS < 1 GiB"] = {"measured_kib": rss_kib, "met": rss_ok}
    md.append(f"| peak RSS of 10⁶ runs < 1 GiB | {rss_kib / 1024 if rss_kib else float('nan'):.0f} MiB | {'yes' if rss_ok else 'NO'} |")
    md.append("")

    # The rbf rows (bench_rbf): ns per env-step per process-CPU second, and ratios within the run.
    rot = rate("env_step_rbf/rotation")
    if rot:
        md += ["## The rbf family (bench_rbf: one thread, 256 lanes, K = 50)", "",
               "ns per env-step (process CPU); 'reference' = the scalar per-lane path (HMCO_RBF_PATH=reference); "
               "ratios within this run.", "",
               "| H | dense, vector | dense, reference | reference / vector | compact R = 3, vector | dense vector / rotation |",
               "|---|---|---|---|---|---|"]
        summary["rbf"] = {"rotation_ns": 1e9 / rot, "rows": {}}
        for h in [1, 16, 256, 1024, 4096]:
            vec = rate(f"env_step_rbf/H:{h}/support:0/path:1")
            ref = rate(f"env_step_rbf/H:{h}/support:0/path:0")
            cmp_ = rate(f"env_step_rbf/H:{h}/support:3/path:1")
            ns = {k: (1e9 / v if v else None) for k, v in [("vector", vec), ("reference", ref), ("compact", cmp_)]}
            summary["rbf"]["rows"][h] = ns
            f = lambda x: f"{x:.1f}" if x else "—"
            r = lambda a, b: f"{a / b:.2f}×" if a and b else "—"
            md.append(f"| {h} | {f(ns['vector'])} | {f(ns['reference'])} | {r(ns['reference'], ns['vector'])} | "
                      f"{f(ns['compact'])} | {r(ns['vector'], 1e9 / rot)} |")
        md += ["", f"Rotation in the same process: {1e9 / rot:.1f} ns per env-step.", ""]

    # Compact features at H up to 4096 (bench_rbf env_step_rbf_window): loops of N = 10 and 100
    # episodes separate the step's cost from the update's, t(N) = t_step + c_update/(N·K), K = 50.
    window = {(h, e): rate(f"env_step_rbf_window/H:{h}/episodes:{e}") for h in (256, 1024, 4096) for e in (10, 100)}
    if all(window.values()):
        md += ["## Compact rbf (R = 3, 49 weights a step) up to H = 4096 (bench_rbf env_step_rbf_window: default lanes)", "",
               "ns per env-step (process CPU) with loops of N episodes (K = 50); the step's part "
               "t_step = (10·t(100) − t(10))/9, the update's c_update = (t(10) − t_step)·10·K (gradient, update, "
               "trace row of H values, and the block's O(lanes·H) set-up spread over the runs).", "",
               "| H | t(N = 10) | t(N = 100) | t_step | t_step / t_step(H 256) | c_update | c_update per parameter |",
               "|---|---|---|---|---|---|---|"]
        steps = {}
        for h in (256, 1024, 4096):
            t10, t100 = 1e9 / window[(h, 10)], 1e9 / window[(h, 100)]
            t_step = (10 * t100 - t10) / 9
            c_update = (t10 - t_step) * 10 * 50
            steps[h] = t_step
            md.append(f"| {h} | {t10:.1f} | {t100:.1f} | {t_step:.1f} | {t_step / steps[256]:.2f}× | "
                      f"{c_update / 1e3:.1f} µs | {c_update / h:.1f} ns |")
        summary["rbf_window"] = {"t_step_ns": steps}
        md.append("")
        for name, val, limit in [("compact rbf: step at H = 4096 ≤ 1.2× H = 256", steps[4096] / steps[256], 1.2),
                                 ("compact rbf: step ≤ 40 ns per env-step at every H", max(steps.values()), 40.0)]:
            summary["targets"][name] = {"measured": val, "limit": limit, "met": val <= limit}
            md.append(f"- {name}: {val:.3f} — {'met' if val <= limit else 'NOT met'}")
        md.append("")

    # The floor under the dense path (bench_rbf_bound): the arithmetic a dense step cannot avoid.
    parts = {0: "field θ(p)", 1: "score batch", 2: "field + score", 3: "2n exponentials"}
    lane_counts = (4, 16, 256)
    bound = {(p, h, L): rate(f"rbf_bound/part:{p}/H:{h}/lanes:{L}") for p in parts for h in (256, 1024)
             for L in lane_counts}
    if any(bound.values()):
        summary["rbf_bound_ns"] = {f"{parts[p]}/H:{h}/lanes:{L}": 1e9 / v for (p, h, L), v in bound.items() if v}
        md += ["## The floor under dense rbf (bench_rbf_bound: only the unavoidable arithmetic, ns per lane-step)", "",
               "The engine's own field, score and feature functions on its data layout, nothing else (no "
               "environment, sampling or estimator). 4 lanes keep W and z in L1/L2; 16 is the default block at "
               "H = 1024; 256 lanes stream W and z from L3.", "",
               "| part | " + " | ".join(f"H = {h}, {L} lanes" for h in (256, 1024) for L in lane_counts) + " |",
               "|---|" + "---|" * (2 * len(lane_counts))]
        for p, name in parts.items():
            cells = [f"{1e9 / bound[(p, h, L)]:.1f}" if bound[(p, h, L)] else "—" for h in (256, 1024) for L in lane_counts]
            md.append(f"| {name} | " + " | ".join(cells) + " |")
        floor = {L: (1e9 / bound[(2, 1024, L)] + 1e9 / bound[(3, 1024, L)]) if bound[(2, 1024, L)] and bound[(3, 1024, L)]
                 else None for L in lane_counts}
        if all(floor.values()):
            summary["rbf_bound_floor_1024_ns"] = floor
            md += ["", "Field + score + exponentials at H = 1024: " +
                   ", ".join(f"{floor[L]:.0f} ns at {L} lanes" for L in lane_counts) +
                   " per env-step — the least a dense step at this H can cost on this machine with this arithmetic."]
        md.append("")

    summary["raw"] = {k: {kk: vv for kk, vv in v.items() if not isinstance(vv, (dict, list))} for k, v in g.items()}
    summary["numpy"] = numpy_res
    out = pathlib.Path(args.out)
    out.with_suffix(".json").write_text(json.dumps(summary, indent=1, default=float))
    out.with_suffix(".md").write_text("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
