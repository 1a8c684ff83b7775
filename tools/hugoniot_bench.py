#!/usr/bin/env python3
"""Speed of `mgdriver hugoniot` against the path-per-point approach (issue 16 item 4), measured in one run.
    hugoniot_bench.py MGDRIVER [N_POINTS] [REPEATS]
The seed copper (Johnson-Cook, paths/copper_hugoniot.path's material), N points up = 200 ... 3000 m/s, each with
its release to zero longitudinal stress: (a) one path file with 'Shock up X' / 'Ramp 1e-7 sxx 0' / 'Reset 1e-8'
per point (the way paths/copper_hugoniot.path is written), run by `mgdriver run`; (b) `mgdriver hugoniot --up
200:3000:N --release` on all cores.  Same physics (both split below overdrive; both cvode-bdf at its default
tolerance).  Also (a') the same path with 'Shock ... single' (one jump per point, the cost before the split).
Prints each wall time and CPU time (user + system; medians of REPEATS, interleaved) and the ratios.  On a
machine shared with other jobs the CPU time is the steadier measure: wall on an idle machine is about
CPU / cores for the threaded hugoniot command.
    hugoniot_bench.py MGDRIVER N REPEATS --baseline OTHER_MGDRIVER
also times (a) and (b) with another build (e.g. main's) in the same run, interleaved."""
import os, resource, statistics, subprocess, sys, tempfile, time

args = [a for a in sys.argv[1:]]
baseline = None
if "--baseline" in args:
    k = args.index("--baseline")
    baseline = args[k + 1]
    del args[k:k + 2]
mgd = args[0]
n = int(args[1]) if len(args) > 1 else 100
reps = int(args[2]) if len(args) > 2 else 3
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
    """(wall, CPU) seconds of one run of cmd (CPU: user + system of the child)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def runs(exe):
    return {"a": [exe, "run", pf, "-o", os.path.join(d, "pp.csv")],
            "a1": [exe, "run", pf1, "-o", os.path.join(d, "pp1.csv")],
            "b": [exe, "hugoniot", mat, "--up", "200:3000:%d" % n, "--release", "-o", os.path.join(d, "h.csv")]}


builds = [("", mgd)] + ([("baseline ", baseline)] if baseline else [])
times = {(tag, k): [] for tag, _ in builds for k in ("a", "a1", "b")}
for _ in range(reps):
    for tag, exe in builds:
        for k, cmd in runs(exe).items():
            times[(tag, k)].append(timed(cmd))


def med(tag, k, i):
    return statistics.median(x[i] for x in times[(tag, k)])


for tag, exe in builds:
    ma, ma1, mb = (med(tag, k, 0) for k in ("a", "a1", "b"))
    ca, ca1, cb = (med(tag, k, 1) for k in ("a", "a1", "b"))
    print("%s%s: %d points with releases, %d cores, medians of %d: path per point (mgdriver run) %.3f s (CPU %.3f s); "
          "the same with 'Shock ... single' (one jump, the physics before the split) %.3f s (CPU %.3f s); "
          "mgdriver hugoniot --release %.3f s (CPU %.3f s)" % (tag, exe, n, os.cpu_count(), reps, ma, ca, ma1, ca1, mb, cb))
    print("%sratio path-per-point / hugoniot: %.2f (split physics in both), %.2f (single-jump path per point)" %
          (tag, ma / mb, ma1 / mb))
if baseline:
    print("ratio baseline path-per-point / hugoniot: %.2f wall, %.2f CPU; baseline hugoniot / hugoniot: %.2f wall, %.2f CPU" %
          (med("baseline ", "a", 0) / med("", "b", 0), med("baseline ", "a", 1) / med("", "b", 1),
           med("baseline ", "b", 0) / med("", "b", 0), med("baseline ", "b", 1) / med("", "b", 1)))
