#!/usr/bin/env python3
"""Speed and memory of `mgdriver compare` on a big run, against a plain Python csv loop (issue 17 item 6).

    tools/compare_bench.py build/mgdriver [--rows 1000000] [--work DIR]

1. `mgdriver run` of copper_uniaxial_strain_1e3 with `Output every` and incremental at ROWS steps: the
   wall time measured here against the one the run prints, and the write rate of the CSV (MB/s);
2. `mgdriver compare` of that run against the shipped 201-row reference (peak memory and wall time,
   from /usr/bin/time -v), and of the run against itself (ROWS vs ROWS);
3. the same file streamed by Python's csv module (every cell converted to float, the least a
   comparison needs), also under /usr/bin/time -v.
Prints each figure and the ratios; exit 0 always (a measurement, not a test).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY_LOOP = r"""
import csv, sys
with open(sys.argv[1], newline='') as f:
    r = csv.reader(f)
    header = next(r)
    top = [0.0] * len(header)
    for row in r:
        for i, cell in enumerate(row):
            if cell:
                v = abs(float(cell))
                if v > top[i]:
                    top[i] = v
print(len(header), max(top))
"""


def timed(cmd):
    """(wall seconds, peak RSS MB, stdout) of cmd under /usr/bin/time -v."""
    p = subprocess.run(["/usr/bin/time", "-v"] + cmd, capture_output=True, text=True)
    wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", p.stderr)
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr)
    if not wall or not rss:
        sys.exit("cannot read /usr/bin/time's output:\n" + p.stderr)
    h = float(wall.group(1) or 0)
    seconds = 3600 * h + 60 * float(wall.group(2)) + float(wall.group(3))
    return seconds, int(rss.group(1)) / 1024.0, p.stdout, p.returncode


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mgdriver")
    ap.add_argument("--rows", type=int, default=1000000)
    ap.add_argument("--work", default=None, help="folder for the big files (default: a temporary one)")
    args = ap.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="mgd-compare-bench-")
    scene = os.path.join(SRC, "paths", "copper_uniaxial_strain_1e3.path")
    ref = os.path.join(SRC, "reference", "converged", "copper_uniaxial_strain_1e3.csv")
    path = os.path.join(work, "big.path")
    with open(scene) as f:
        text = f.read().replace("Output rows 201", "Output every")
    with open(path, "w") as f:
        f.write(text)
    run = os.path.join(work, "big.csv")

    wall, rss, out, rc = timed([args.mgdriver, "run", path, "--steps", str(args.rows), "-o", run])
    printed = re.search(r"\(([\d.e+-]+) s(?:,| wall|\))", out)
    size_mb = os.path.getsize(run) / 1e6
    print(f"run: {args.rows} steps, {size_mb:.0f} MB CSV, exit {rc}: wall {wall:.2f} s measured here; "
          f"the run printed: {out.splitlines()[0] if out else '(nothing)'}")
    write = re.search(r"CSV write ([\d.e+-]+) s", out)
    if write:
        print(f"run: CSV written in {float(write.group(1)):.2f} s = {size_mb / float(write.group(1)):.0f} MB/s")
    if printed:
        print(f"run: printed time / measured wall = {float(printed.group(1)) / wall:.2f}")

    cw, crss, cout, crc = timed([args.mgdriver, "compare", run, ref, "--quiet"])
    print(f"compare {args.rows} rows vs 201-row reference: {cw:.2f} s, {crss:.1f} MB peak, exit {crc}")
    sw, srss, _, src = timed([args.mgdriver, "compare", run, run, "--quiet"])
    print(f"compare {args.rows} rows vs itself: {sw:.2f} s, {srss:.1f} MB peak, exit {src}")
    pw, prss, _, _ = timed([sys.executable, "-c", PY_LOOP, run])
    print(f"python csv loop over the run: {pw:.2f} s, {prss:.1f} MB peak")
    print(f"ratios: compare/python time {cw / pw:.2f} (<= 1: at least as fast), compare peak memory {crss:.1f} MB "
          f"(target <= 50 MB), self-compare/python time {sw / pw:.2f}")
    if not args.work:
        for name in os.listdir(work):
            os.remove(os.path.join(work, name))
        os.rmdir(work)


if __name__ == "__main__":
    main()
