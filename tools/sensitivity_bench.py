#!/usr/bin/env python3
"""Cost of forward sensitivities: one run against runs with Np = 1, 2, 3 parameters (issue 13's budget:
at most (1 + 0.6 Np) x one run). Times are the provenance's wall_s (the integration, without writing
the CSV), the median of --repeats runs, all taken in one call, interleaved so drifts of a shared machine
fall on every case alike.

With --instructions, each case runs once under valgrind's callgrind instead and the table gives the
instructions of the integration (drivePath, inclusive): deterministic, where the wall times of these
2-20 ms runs on shared cores are not (README, "Sensitivities", Cost).

  tools/sensitivity_bench.py [--mgdriver build/mgdriver] [--repeats 7] [--instructions] [--scenes a.path ...]

The parameters are the scene's strength parameter (Ajc, else yield), S1 and Temperature, in that order.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

SCENES = ["paths/copper_uniaxial_strain_1e3.path", "paths/copper_uniaxial_strain_1e5.path",
          "paths/pmma_uniaxial_stress_1e3.path", "paths/copper_shock_release.path", "paths/copper_hugoniot.path"]


def params_of(scene):
    with open(scene) as f:
        words = {line.split()[0].lower() for line in f if line.split()}
    return ["Ajc" if "ajc" in words else "yield", "S1", "Temperature"]


def wall(mg, scene, params, out):
    cmd = [mg, "run", scene, "-o", out]
    if params:
        cmd += ["--sensitivity", ",".join(params)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(out[:-4] + ".provenance.json") as f:
        return json.load(f)["wall_s"]


def instructions(mg, scene, params, out):
    """Instructions of drivePath (inclusive) in one run under callgrind."""
    prof = out[:-4] + ".callgrind"
    cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=" + prof, mg, "run", scene, "-o", out]
    if params:
        cmd += ["--sensitivity", ",".join(params)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", prof], check=True, capture_output=True,
                         text=True).stdout
    for line in ann.splitlines():
        if "mgd::drivePath(" in line:
            return float(line.split()[0].replace(",", ""))
    raise RuntimeError("no drivePath in the profile of " + " ".join(cmd))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mgdriver", default="build/mgdriver")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--instructions", action="store_true", help="callgrind instruction counts instead of wall_s")
    ap.add_argument("--scenes", nargs="*", default=SCENES)
    a = ap.parse_args()
    measure = instructions if a.instructions else wall
    if a.instructions:
        a.repeats = 1
    print("| scene | Np | %s | ratio to Np = 0 | budget 1 + 0.6 Np |" %
          ("instructions (drivePath)" if a.instructions else "median wall_s"))
    print("|---|---|---|---|---|")
    worst = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run.csv")
        for scene in a.scenes:
            params = params_of(scene)
            times = {n: [] for n in range(4)}
            for _ in range(a.repeats):
                for n in range(4):
                    times[n].append(measure(a.mgdriver, scene, params[:n], out))
            base = statistics.median(times[0])
            for n in range(4):
                m = statistics.median(times[n])
                ratio = m / base
                if n:
                    worst = max(worst, ratio / (1 + 0.6 * n))
                shown = "%.1f M" % (m / 1e6) if a.instructions else "%.4f" % m
                print("| %s | %d | %s | %.2f | %.1f |" % (os.path.basename(scene), n, shown, ratio, 1 + 0.6 * n))
    print("largest ratio / budget: %.2f" % worst)
    return 0


if __name__ == "__main__":
    sys.exit(main())
