#!/usr/bin/env python3
"""The 30-curve sweep from Python against the same sweep in-process in C++, in one run.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_sweep.py build/bench/cornering_bench

The workload is BM_Sweep30's (bench_curves.cpp): the constant-speed curves u = 10, 11, ..., 39 m/s
of the bundled car, one tracer (jobs=1). The two are interleaved, round by round, so that a drift
of the machine's speed hits both alike; each side's time is the median over every repetition
(a repetition: Google Benchmark's mean over its iterations, the mean of 10 calls from Python).
What Python adds beyond the C++ (the arrays filled, made numpy objects, the thread hand-off) is
given per point: the cost of converting a curve to numpy arrays.
"""
import json
import statistics
import subprocess
import sys
import time

import cornering

ROUNDS = 5
REPETITIONS = 5  # per round and side
CALLS = 10  # per Python repetition: its time is their mean, as Google Benchmark's is of its iterations


def cpp_times_ms(bench):
    """BM_Sweep30's wall time per run [ms], one per repetition."""
    done = subprocess.run([bench, "--benchmark_filter=^BM_Sweep30$", f"--benchmark_repetitions={REPETITIONS}",
                           "--benchmark_format=json"], capture_output=True, text=True, check=True)
    runs = [b for b in json.loads(done.stdout)["benchmarks"] if b.get("run_type") == "iteration"]
    scale = {"ms": 1.0, "us": 1e-3, "ns": 1e-6, "s": 1e3}
    return [b["real_time"] * scale[b["time_unit"]] for b in runs], runs[0]["points/run"]


def main(argv):
    if len(argv) != 2:
        print(f"usage: {argv[0]} BUILD/bench/cornering_bench", file=sys.stderr)
        return 2
    car = cornering.Vehicle.builtin("compact_rwd")
    speeds = list(range(10, 40))
    cornering.sweep(car, speed=speeds, jobs=1)  # warm
    cpp, python = [], []
    for _ in range(ROUNDS):
        times, points = cpp_times_ms(argv[1])
        cpp += times
        for _ in range(REPETITIONS):
            start = time.perf_counter()
            for _ in range(CALLS):
                r = cornering.sweep(car, speed=speeds, jobs=1)
            python.append((time.perf_counter() - start) * 1e3 / CALLS)
    if r.rows != points:
        print(f"python_sweep: {r.rows} points from Python, {points:g} in C++: not the same work", file=sys.stderr)
        return 1
    c, p = statistics.median(cpp), statistics.median(python)
    print(f"30 curves, {r.rows} points, {len(cpp)} runs each, interleaved (median, min-max):")
    print(f"- C++ in-process (BM_Sweep30): {c:.2f} ms ({min(cpp):.2f}-{max(cpp):.2f})")
    print(f"- Python cornering.sweep(jobs=1): {p:.2f} ms ({min(python):.2f}-{max(python):.2f})")
    print(f"- ratio Python / C++: {p / c:.3f}")
    print(f"- what Python adds, per point: {(p - c) * 1e3 / r.rows:.3f} us "
          f"(C++ alone: {c * 1e3 / r.rows:.3f} us per point; {len(r)} columns per point)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
