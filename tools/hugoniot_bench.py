#!/usr/bin/env python3
"""Speed of `mgdriver hugoniot` against the path-per-point approach (issue 16 item 4), measured in one run.
    hugoniot_bench.py MGDRIVER [N_POINTS] [REPEATS]
The seed copper (Johnson-Cook, paths/copper_hugoniot.path's material), N points up = 200 ... 3000 m/s, each with
its release to zero longitudinal stress: (a) one path file with 'Shock up X' / 'Ramp 1e-7 sxx 0' / 'Reset 1e-8'
per point (the way paths/copper_hugoniot.path is written), run by `mgdriver run`; (b) `mgdriver hugoniot --up
200:3000:N --release` on all cores.  Same physics (both split below overdrive; both cvode-bdf at its default
tolerance).  Also (a') the same path with 'Shock ... single' (one jump per point, the cost before the split).
Prints each wall time (median of REPEATS, interleaved) and the ratios."""
import os, statistics, subprocess, sys, tempfile, time

mgd = sys.argv[1]
n = int(sys.argv[2]) if len(sys.argv) > 2 else 100
reps = int(sys.argv[3]) if len(sys.argv) > 3 else 3
src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
with open(os.path.join(src, "paths", "copper_hugoniot.path")) as fh:
    text = fh.read()
material = text[text.index("Material"):text.index("Done") + 4] + "\n"
d = tempfile.mkdtemp()
mat = os.path.join(d, "cu.mat")
with open(mat, "w") as fh:
    fh.write(material)
ups = [200 + (3000 - 200) * i / (n - 1) for i in range(n)]
body = "\n  Reset 1e-8\n".join("  Shock up %.17g\n  Ramp 1e-7 sxx 0" % u for u in ups)
pf = os.path.join(d, "per_point.path")
with open(pf, "w") as fh:
    fh.write(material + 'Path "copper"\n  Output rows %d\n%s\nDone\n' % (n * 402 + 1, body))
pf1 = os.path.join(d, "per_point_single.path")  # main's physics before the split: one jump per shock
with open(pf1, "w") as fh:
    fh.write(material + 'Path "copper"\n  Output rows %d\n%s\nDone\n' % (n * 402 + 1, body.replace(" sxx 0", " sxx 0").replace("\n  Ramp", " single\n  Ramp")))


def timed(cmd):
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t


a, a1, b = [], [], []
for _ in range(reps):
    a.append(timed([mgd, "run", pf, "-o", os.path.join(d, "pp.csv")]))
    a1.append(timed([mgd, "run", pf1, "-o", os.path.join(d, "pp1.csv")]))
    b.append(timed([mgd, "hugoniot", mat, "--up", "200:3000:%d" % n, "--release", "-o", os.path.join(d, "h.csv")]))
ma, ma1, mb = statistics.median(a), statistics.median(a1), statistics.median(b)
print("%d points with releases, %d cores, medians of %d: path per point (mgdriver run) %.3f s; the same with "
      "'Shock ... single' (one jump, the physics before the split) %.3f s; mgdriver hugoniot --release %.3f s" %
      (n, os.cpu_count(), reps, ma, ma1, mb))
print("ratio path-per-point / hugoniot: %.2f (split physics in both), %.2f (single-jump path per point)" % (ma / mb, ma1 / mb))
