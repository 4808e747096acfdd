"""Whole-process rate of `hmco run`, one thread, as a user measures it: env-steps (the file's
`env_steps` attribute) per wall second and per CPU second of the child, for the rotation family and
the rbf family at H ∈ {1, 16, 256, 1024}, dense and compact (rbf_support = 3) features (compact also at 4096), on
studies/thesis/joystick_beta10.toml (K = 50). Large H runs fewer replicates (the rate per step is
what is compared), but never fewer than its default lanes per thread (16 at H = 1024, 48 at H = 256:
engine/runner.hpp), so every row runs full blocks as a large study would. Prints JSON: {"whole_process": [rows], "study": ..., "repeats": n}; each row has
the medians and the min–max spread of `repeats` runs, interleaved so load drifts hit every row alike.

With --scalar BENCH_SCALAR, every repeat also runs the scalar reference's joystick benchmark right
after the rows, so the whole process' rotation rate and the scalar rate of each pair are measured in
the same minute (JSON "scalar_pairs": per pair the two rates and their ratio).

Usage: whole_process.py HMCO [--repeats 3] [--study PATH] [--rows NAME ...] [--scalar BENCH_SCALAR]"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import h5py

ROWS = [  # (name, H, support, --set overrides)
    ("rotation", 1, None, ["study.replicates=100"]),
    ("rbf dense", 1, 0, ["study.replicates=100", 'agents.machine.policy="rbf"', "agents.machine.rbf_grid=1"]),
    ("rbf dense", 16, 0, ["study.replicates=40", 'agents.machine.policy="rbf"', "agents.machine.rbf_grid=4"]),
    ("rbf dense", 256, 0, ["study.replicates=48", 'agents.machine.policy="rbf"', "agents.machine.rbf_grid=16"]),
    ("rbf dense", 1024, 0, ["study.replicates=16", 'agents.machine.policy="rbf"', "agents.machine.rbf_grid=32"]),
    ("rbf compact", 256, 3, ["study.replicates=48", 'agents.machine.policy="rbf"', "agents.machine.rbf_grid=16",
                             "agents.machine.rbf_support=3"]),
    ("rbf compact", 1024, 3, ["study.replicates=16", 'agents.machine.policy="rbf"', "agents.machine.rbf_grid=32",
                              "agents.machine.rbf_support=3"]),
    ("rbf compact", 4096, 3, ["study.replicates=16", 'agents.machine.policy="rbf"', "agents.machine.rbf_grid=64",
                              "agents.machine.rbf_support=3"]),
]


def one_run(exe, study, sets, out):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    cmd = [exe, "run", study, "-o", out, "--overwrite", "-q", "--threads", "1"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with h5py.File(out, "r") as f:
        steps = int(f.attrs["env_steps"])
    return steps, wall, cpu


def scalar_rate(bench_scalar):
    """The scalar reference's joystick env-steps per process-CPU second (one Google Benchmark run)."""
    out = subprocess.run([bench_scalar, "--benchmark_filter=^scalar/joystick/", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    b = json.loads(out)["benchmarks"][0]
    return b["items_per_second"] * b["real_time"] / b["cpu_time"]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("hmco")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--scalar", metavar="BENCH_SCALAR", help="interleave the scalar reference (bench_scalar)")
    p.add_argument("--rows", nargs="+", metavar="NAME", help="only the rows of these names, e.g. rotation")
    p.add_argument("--study", default=os.path.join(os.path.dirname(__file__), "..", "studies", "thesis",
                                                   "joystick_beta10.toml"))
    a = p.parse_args()
    rows_run = [r for r in ROWS if not a.rows or r[0] in a.rows]
    if not rows_run:
        p.error(f"--rows: no row named {a.rows}; the rows are {sorted({r[0] for r in ROWS})}")
    samples = {i: [] for i in range(len(rows_run))}
    scalar = []
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "w.h5")
        for _ in range(a.repeats):
            for i, (_, _, _, sets) in enumerate(rows_run):
                samples[i].append(one_run(a.hmco, a.study, sets, out))
            if a.scalar:
                scalar.append(scalar_rate(a.scalar))
    rows = []
    for i, (name, h, support, sets) in enumerate(rows_run):
        wall = [w / s * 1e9 for s, w, _ in samples[i]]
        cpu = [c / s * 1e9 for s, _, c in samples[i]]
        rows.append({"name": name, "H": h, "support": support, "set": sets, "env_steps": samples[i][0][0],
                     "ns_per_step_wall": statistics.median(wall), "wall_spread": [min(wall), max(wall)],
                     "ns_per_step_cpu": statistics.median(cpu), "cpu_spread": [min(cpu), max(cpu)]})
    result = {"whole_process": rows, "study": os.path.relpath(a.study), "repeats": a.repeats}
    rot = next((i for i, r in enumerate(rows_run) if r[0] == "rotation"), None)
    if scalar and rot is not None:
        pairs = []
        for (steps, _, cpu), sc in zip(samples[rot], scalar):
            engine = steps / cpu
            pairs.append({"rotation_cpu_rate": engine, "scalar_cpu_rate": sc, "ratio": engine / sc})
        result["scalar_pairs"] = pairs
        result["scalar_ratio_median"] = statistics.median(p["ratio"] for p in pairs)
    json.dump(result, sys.stdout, indent=1)


if __name__ == "__main__":
    main()
