#!/usr/bin/python3
"""How long hmco.load takes, and how much memory it holds, on a 10^6-run result file (lazy by
default: the Dataset reads its arrays on access). Target: < 2 s and < 200 MB resident.

    PYTHONPATH=analysis/python /usr/bin/python3 benches/load_lazy.py [--runs N] [--updates U] [--json OUT]

The file is made once with `hmco run` (HMCO_EXE, else build/release/hmco) of the cheapest study
there is (one-step joystick episodes, n_max = 2 episodes per update) and cached under the system's
temporary directory (hmco-bench-load-lazy/), outside the repository. Each measurement runs in a
fresh interpreter, so its resident set is the load's alone: RSS after `import hmco` and after
hmco.load, the peak of that process, and the peak of the reader process that checked the file;
the CPU seconds of both, whose sum is what the target is judged by (on a machine shared with other
jobs the wall time is longer than them); and the first read of theta_final, whose values are
checked then (hmco.run_blocks).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STUDY = """[study]
name = "load_lazy"
replicates = {runs}
seed = 1

[scenario]
kind = "joystick"
twist_deg = 50
horizon = 1

[[agents]]
name = "machine"
policy = "rotation"
sigma = 0.1
init = {{ theta_deg = 0.0 }}

[learning]
n_min = 2
n_max = 2
max_updates = {updates}
"""

MEASURE = r"""
import json, resource, sys, time
def rss():
    with open("/proc/self/status") as f:
        return next(int(l.split()[1]) * 1024 for l in f if l.startswith("VmRSS:"))
import hmco, xarray
before = rss()
t = time.perf_counter()
cpu = resource.getrusage(resource.RUSAGE_SELF)
ds = hmco.load(sys.argv[1])
opened = time.perf_counter() - t
own = resource.getrusage(resource.RUSAGE_SELF)
child = resource.getrusage(resource.RUSAGE_CHILDREN)
after = rss()
def cpu_s():
    return sum(r.ru_utime + r.ru_stime for r in (resource.getrusage(resource.RUSAGE_SELF),
                                                 resource.getrusage(resource.RUSAGE_CHILDREN)))
t, c = time.perf_counter(), cpu_s()
mean = float(ds["theta_final"].mean())
first_access, first_access_cpu = time.perf_counter() - t, cpu_s() - c
open_cpu = own.ru_utime + own.ru_stime - cpu.ru_utime - cpu.ru_stime
print(json.dumps({"runs": ds.sizes["run"], "updates": ds.sizes["update"], "open_s": opened,
                  "open_cpu_s": open_cpu, "reader_process_cpu_s": child.ru_utime + child.ru_stime,
                  "open_total_cpu_s": open_cpu + child.ru_utime + child.ru_stime,
                  "rss_after_import_mb": before / 2**20, "rss_after_load_mb": after / 2**20,
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "reader_process_peak_rss_mb": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024,
                  "theta_final_mean_s": first_access, "theta_final_mean_cpu_s": first_access_cpu,
                  "rss_after_theta_final_mb": rss() / 2**20}))
"""


def result_file(runs: int, updates: int) -> Path:
    cache = Path(tempfile.gettempdir()) / "hmco-bench-load-lazy"
    cache.mkdir(exist_ok=True)
    out = cache / f"runs{runs}_updates{updates}.h5"
    if not out.exists():
        toml = cache / f"runs{runs}_updates{updates}.toml"
        toml.write_text(STUDY.format(runs=runs, updates=updates))
        exe = os.environ.get("HMCO_EXE", str(ROOT / "build" / "release" / "hmco"))
        subprocess.run([exe, "run", str(toml), "-o", str(out), "-q"], check=True)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=1_000_000)
    ap.add_argument("--updates", type=int, default=10, help="learning.max_updates (the file has one more row)")
    ap.add_argument("--json", help="also write the numbers here")
    args = ap.parse_args()
    path = result_file(args.runs, args.updates)
    env = dict(os.environ, PYTHONPATH=str(ROOT / "analysis" / "python"))
    done = subprocess.run([sys.executable, "-c", MEASURE, str(path)], check=True, capture_output=True, text=True,
                          env=env)
    numbers = json.loads(done.stdout.strip().splitlines()[-1])
    numbers["file_mb"] = path.stat().st_size / 2**20
    # CPU seconds, not wall: on a machine shared with other jobs the wall time says little
    numbers["ok"] = numbers["open_total_cpu_s"] < 2 and numbers["rss_after_load_mb"] < 200
    print(json.dumps(numbers, indent=1))
    if args.json:
        Path(args.json).write_text(json.dumps(numbers, indent=1) + "\n")
    return 0 if numbers["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
