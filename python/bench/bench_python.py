#!/usr/bin/env python3
"""Speed of the Python module against the library and the CLI, as ratios measured in one run (medians).

1. Per-call overhead of mgdriver.run on the copper 1e3 /s scene (paths/copper_uniaxial_strain_1e3.path):
   each call's wall time (run + Result's columns, final and stats read) less the time the library worked
   inside that same call with the GIL released (parse + integrate, recorded by the module), over the
   library's time; also the plain median of mgdriver.run against the library's own loop
   (_core.native_run_seconds: loadScene + runScene in C++, no Python), interleaved.  Target <= 5 %.
2. A 400-member sweep (S1 x Ajc, 20 x 20) from Python (mgdriver.sweep) against `mgdriver sweep` (the
   CLI, writing its SUMMARY.csv), the same threads, interleaved rounds.  Target within 10 %.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_python.py [--cli build/mgdriver] [--quick]
"""
import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import mgdriver
from mgdriver import _core

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description="mgdriver Python bench (ratios)")
    ap.add_argument("--cli", default=str(ROOT / "build" / "mgdriver"))
    ap.add_argument("--path", default=str(ROOT / "paths" / "copper_uniaxial_strain_1e3.path"))
    ap.add_argument("--calls", type=int, default=40)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="fewer calls and one sweep round")
    a = ap.parse_args()
    if a.quick:
        a.calls, a.rounds = 10, 1

    # ---------------------------------------------------------------- 1. per-call overhead
    mgdriver.run(a.path)
    inside, outside, py_total, native = [], [], [], []
    for _ in range(a.calls):
        native.append(_core.native_run_seconds(a.path, 1))
        t0 = time.perf_counter()
        r = mgdriver.run(a.path)
        _ = r.columns["sxx_MPa"], r.final, r.stats
        t = time.perf_counter() - t0
        n0, n1 = r._h.nogil_interval
        py_total.append(t)
        inside.append(n1 - n0)
        outside.append(t - (n1 - n0))
    lib = statistics.median(inside)
    over = statistics.median(outside)
    print("copper 1e3 /s run: library %.3g ms a call (median of %d)" % (lib * 1e3, a.calls))
    print("per-call overhead (in the same call): %.2f %% of the run  [target <= 5 %%]" % (100 * over / lib))
    h = r._h  # the Python side alone: a Result over a finished run, its columns, final and stats read
    py_side = []
    for _ in range(200):
        t0 = time.perf_counter()
        rr = mgdriver.Result(h)
        _ = rr.columns["sxx_MPa"], rr.final, rr.stats
        py_side.append(time.perf_counter() - t0)
    print("  of which the Python side (Result, columns, final, stats): %.2f %%; the rest is releasing and "
          "re-taking the GIL (thread scheduling: grows with the machine's load, %.1f now)"
          % (100 * statistics.median(py_side) / lib, os.getloadavg()[0]))
    print("mgdriver.run / library loop (medians, interleaved; noisy on a loaded machine): %.3f"
          % (statistics.median(py_total) / statistics.median(native)))

    # ---------------------------------------------------------------- 2. 400-member sweep
    params = {"S1": "1.4:1.6:20", "Ajc": "80:100:20"}
    cli_args = [a.cli, "sweep", a.path, "--param", "S1=1.4:1.6:20", "--param", "Ajc=80:100:20",
                "--jobs", str(a.jobs)]
    t_py, t_cli = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(a.rounds):
            t0 = time.perf_counter()
            cp = subprocess.run(cli_args + ["-o", os.path.join(tmp, "s.csv")], capture_output=True, text=True)
            t_cli.append(time.perf_counter() - t0)
            if cp.returncode != 0:
                sys.exit("CLI sweep failed: " + cp.stderr)
            t0 = time.perf_counter()
            s = mgdriver.sweep(a.path, params, jobs=a.jobs)
            t_py.append(time.perf_counter() - t0)
            assert len(s) == 400 and s.failed == 0
    ratio = statistics.median(t_py) / statistics.median(t_cli)
    print("400-member sweep, %d threads: Python / CLI = %.3f (medians of %d rounds)  [target <= 1.10]"
          % (a.jobs, ratio, a.rounds))
    return 0 if over / lib <= 0.05 and ratio <= 1.10 else 1


if __name__ == "__main__":
    sys.exit(main())
