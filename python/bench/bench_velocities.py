#!/usr/bin/env python3
"""FourierWind.velocities on 256 points from Python against the C++ batch
(docs/benchmarks.md#python-bindings).

Runs, alternately in the same process tree and on the same machine, the C++
Google Benchmark BM_WindBatch/256 (bench/bench_wind.cpp: N = 64, seed 42,
256 random points in the box) and the same call through the bindings
(soaring.FourierWind.velocities on a (256, 3) array, the same field and
point count), and reports the median nanoseconds per point of each and their
ratio. Both run with the same OMP_NUM_THREADS (default 1).

    PYTHONPATH=build/release/python python3 python/bench/bench_velocities.py \\
        --cxx-bench build/release/bench/soaring_bench [--rounds 5] [--threads 1]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time


def cxx_median_ns(bench, repetitions, env):
    out = subprocess.run(
        [bench, "--benchmark_filter=^BM_WindBatch/256$", f"--benchmark_repetitions={repetitions}",
         "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
        capture_output=True, text=True, check=True, env=env).stdout
    data = json.loads(out)
    for b in data["benchmarks"]:
        if b.get("aggregate_name") == "median":
            assert b["time_unit"] == "us", b["time_unit"]
            return b["real_time"] * 1e3 / 256.0
    raise RuntimeError("no median in the benchmark output")


def python_median_ns(calls):
    import numpy as np
    import soaring

    wind = soaring.FourierWind(soaring.WindParams(n=64, seed=42))
    rng = np.random.default_rng(2)
    pts = rng.uniform(0.0, wind.box_length, size=(256, 3))
    wind.velocities(pts)  # warm the thread-local scratch
    times = []
    for _ in range(calls):
        t = time.perf_counter()
        wind.velocities(pts)
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1e9 / 256.0


def cpu_model():
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name:"):
                return line.split(":", 1)[1].strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    return "unknown CPU"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cxx-bench", required=True, help="path of soaring_bench (Google Benchmark)")
    ap.add_argument("--rounds", type=int, default=5, help="alternating C++ / Python rounds")
    ap.add_argument("--repetitions", type=int, default=5, help="Google Benchmark repetitions per round")
    ap.add_argument("--calls", type=int, default=30, help="Python calls per round")
    ap.add_argument("--threads", type=int, default=1, help="OMP_NUM_THREADS of both")
    o = ap.parse_args()
    os.environ["OMP_NUM_THREADS"] = str(o.threads)  # before the module is loaded
    env = dict(os.environ)
    cxx, py = [], []
    for r in range(o.rounds):
        cxx.append(cxx_median_ns(o.cxx_bench, o.repetitions, env))
        py.append(python_median_ns(o.calls))
        print(f"round {r + 1}: C++ {cxx[-1] / 1e3:.1f} us/point, Python {py[-1] / 1e3:.1f} us/point",
              file=sys.stderr)
    c, p = statistics.median(cxx), statistics.median(py)
    print(f"FourierWind.velocities, N = 64, 256 points, OMP_NUM_THREADS={o.threads}, {cpu_model()}")
    print(f"  C++ batch (BM_WindBatch/256): median {c / 1e3:.2f} us per point")
    print(f"  Python (soaring.FourierWind.velocities): median {p / 1e3:.2f} us per point")
    print(f"  ratio Python / C++: {p / c:.3f}")
    return 0 if p / c <= 1.1 else 1


if __name__ == "__main__":
    sys.exit(main())
