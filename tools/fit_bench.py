#!/usr/bin/env python3
"""Speed of `mgdriver fit` (issue 13 item 5), measured in one run.
    fit_bench.py MGDRIVER [REPEATS] [--jobs N]
The two fits of examples/fit/: the 2-parameter Marsh fit (C0, S1 of the strengthless seed copper, 143 shots) and
the 3-parameter Johnson-Cook fit (Ajc, Bjc, njc of HEMGEOSMaterial nairnCompat, NairnMPM HEAD's 201 rows: the
incremental update, so FD only) and the same 3 parameters of the seed copper on cvode-bdf against its converged
reference (201 rows), each
with `--jacobian fd` (forward differences), `--jacobian fd-central` (central differences, as accurate as the
sensitivities) and `--jacobian sensitivity`, interleaved, REPEATS times (default 3).  Prints each wall time and
CPU time (medians), iterations and model evaluations, the ratios fd / sensitivity and fd-central / sensitivity
where they ran, and the largest difference of the fitted values from the sensitivity fit's, in its standard
errors (the fits must agree).  A build without
forward sensitivities, or a fit whose runs cannot have them (nairnCompat: the incremental update), says so
(mgdriver exits 2 and its message is printed) instead of a time."""
import os, re, resource, statistics, subprocess, sys, tempfile, time

args = [a for a in sys.argv[1:]]
jobs = "2"
if "--jobs" in args:
    k = args.index("--jobs")
    jobs = args[k + 1]
    del args[k:k + 2]
mgd = args[0]
reps = int(args[1]) if len(args) > 1 else 3
src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
fits = [("Marsh C0,S1 (143 shots)", os.path.join(src, "examples", "fit", "copper_marsh.fit")),
        ("JC Ajc,Bjc,njc (201 rows)", os.path.join(src, "examples", "fit", "copper_nairnmpm_head.fit")),
        ("JC cvode (201 rows)", os.path.join(src, "examples", "fit", "copper_jc_converged.fit"))]
out = tempfile.mkdtemp()
JACOBIANS = ("fd", "fd-central", "sensitivity")
times = {}
fitted = {}  # (fit, jacobian) -> [(value, std error)] of the last repeat
cpus = {}  # CPU seconds of the process: what the wall time would be on idle cores, times the threads' share
info = {}
for r in range(reps):
    for name, f in fits:
        for jac in JACOBIANS:
            key = (name, jac)
            if info.get(key, "").startswith("exit 2"):
                continue
            c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            p = subprocess.run([mgd, "fit", f, "--jacobian", jac, "--jobs", jobs, "-o", os.path.join(out, "x")],
                               capture_output=True, text=True)
            wall = time.perf_counter() - t0
            c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (c1.ru_utime + c1.ru_stime) - (c0.ru_utime + c0.ru_stime)
            if p.returncode != 0:
                info[key] = "exit %d: %s" % (p.returncode, (p.stderr.strip().splitlines() or [""])[-1])
                continue
            fitted[key] = [(float(v), float(e)) for v, e in
                           re.findall(r"^  \S+\s+(\S+)\s+(\S+)\s+\S+\s+\S+:\S+$", p.stdout, re.M)]
            m = re.search(r"(\d+) iterations, (\d+) model evaluations", p.stdout)
            info[key] = "%s iterations, %s model evaluations" % (m.group(1), m.group(2)) if m else ""
            times.setdefault(key, []).append(wall)
            cpus.setdefault(key, []).append(cpu)
print("mgdriver fit, --jobs %s, median of %d (load average %.1f)" % (jobs, reps, os.getloadavg()[0]))
for name, _ in fits:
    med = {}
    for jac in JACOBIANS:
        key = (name, jac)
        if key in times:
            med[jac] = statistics.median(times[key])
            print("  %-28s --jacobian %-12s %7.3f s wall, %7.3f s CPU  (%s)" % (name, jac, med[jac],
                                                                       statistics.median(cpus[key]), info.get(key, "")))
        else:
            print("  %-28s --jacobian %-12s    not run: %s" % (name, jac, info.get(key, "")))
    if "sensitivity" in med:
        for jac in ("fd", "fd-central"):
            if jac in med:
                a, b = fitted.get((name, jac), []), fitted.get((name, "sensitivity"), [])
                dev = max((abs(x[0] - y[0]) / y[1] for x, y in zip(a, b) if y[1] > 0), default=float("nan"))
                rel = max((abs(x[0] - y[0]) / abs(y[0]) for x, y in zip(a, b) if y[0] != 0), default=float("nan"))
                print("  %-28s %s / sensitivity = %.2f  (fitted values differ by <= %.2g relative, %.2g standard "
                      "errors)" % (name, jac, med[jac] / med["sensitivity"], rel, dev))
