#!/usr/bin/env python3
"""Tolerance proportionality of the error-controlled integrators (issue 8 item 1).

For each scene (path file) x integrator x rtol: run `mgdriver run` with the default atol, and compare
the rows with a reference of the same scene made by cvode-bdf at rtol 1e-13, atol 1e-16 (checked against
cvode-adams at the same tolerance: the reference's own uncertainty is printed).  Error = the bench's
measure: max over rows and the columns sxx, syy, p, U, T, alpha, and phi of |x - x_ref| / max|x_ref| (a
column whose reference stays below its zero scale is left out).  A cell passes if the run exits 0 with error
<= C * rtol, or (rtol >= 1e-3 only) exits 1 saying the tolerance is too loose.

usage: tolerance_matrix.py MGDRIVER PATHFILE... [--integrators a,b] [--rtols 1e-3,...] [--C 100]
       [--jobs N] [--out table.csv]
Exit 1 if a cell fails.
"""
import argparse, csv, math, os, subprocess, sys, tempfile
from concurrent.futures import ThreadPoolExecutor

TIMEOUT = 300  # seconds per run (--timeout)
COLS = ["sxx_MPa", "syy_MPa", "p_MPa", "U_J_kg", "T_K", "alpha", "phi_J_kg"]
ZERO = {"sxx_MPa": 1e-3, "syy_MPa": 1e-3, "p_MPa": 1e-3, "U_J_kg": 1e-3, "T_K": 1e-6, "alpha": 1e-9, "phi_J_kg": 1e-6}


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {c: [float(r[c]) for r in rows] for c in COLS + ["t_s"]}


def run(exe, pathfile, integ, rtol, atol, out):
    cmd = [exe, "run", pathfile, "-o", out, "--integrator", integ, "--rtol", repr(rtol)]
    if atol is not None:
        cmd += ["--atol", repr(atol)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return 124, f"timed out after {TIMEOUT} s"
    lines = [l for l in p.stderr.splitlines() if "run failed" in l] or p.stderr.strip().splitlines()[-1:]
    return p.returncode, lines[0] if lines else ""


def error(x, ref):
    if len(x["t_s"]) != len(ref["t_s"]):
        return math.inf
    e = 0.0
    for c in COLS:
        scale = max(abs(v) for v in ref[c])
        if scale <= ZERO[c]:
            continue
        for a, b in zip(x[c], ref[c]):
            d = abs(a - b) / scale
            if not math.isfinite(d):
                return math.inf
            e = max(e, d)
    return e


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--integrators", default="cvode-bdf,cvode-adams,arkode-erk,arkode-dirk")
    ap.add_argument("--rtols", default=",".join(f"1e-{k}" for k in range(3, 13)))
    ap.add_argument("--C", type=float, default=100.0)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--out")
    ap.add_argument("--timeout", type=float, default=300.0)
    a = ap.parse_args()
    global TIMEOUT
    TIMEOUT = a.timeout
    integs = a.integrators.split(",")
    rtols = [float(r) for r in a.rtols.split(",")]
    tmp = tempfile.mkdtemp(prefix="tolmat-")
    refs = {}

    def make_ref(p):
        name = os.path.splitext(os.path.basename(p))[0]
        r1 = os.path.join(tmp, name + ".ref.csv")
        r2 = os.path.join(tmp, name + ".ref2.csv")
        c1, m1 = run(a.exe, p, "cvode-bdf", 1e-13, 1e-16, r1)
        c2, m2 = run(a.exe, p, "cvode-adams", 1e-13, 1e-16, r2)
        if c1 != 0:
            sys.exit(f"{name}: the reference run failed: {m1}")
        unc = error(read(r2), read(r1)) if c2 == 0 else math.nan
        return name, r1, unc

    with ThreadPoolExecutor(a.jobs) as ex:
        for name, r, unc in ex.map(make_ref, a.paths):
            refs[name] = (read(r), unc)
            print(f"reference {name}: cvode-adams vs cvode-bdf at rtol 1e-13: {unc:.2e}", flush=True)

    cells = [(p, i, r) for p in a.paths for i in integs for r in rtols]

    def cell(c):
        p, integ, rtol = c
        name = os.path.splitext(os.path.basename(p))[0]
        out = os.path.join(tmp, f"{name}.{integ}.{rtol:g}.csv")
        code, msg = run(a.exe, p, integ, rtol, None, out)
        err = error(read(out), refs[name][0]) if code == 0 else math.nan
        if code == 0:
            ok = err <= a.C * rtol
        else:
            ok = code == 1 and rtol >= 1e-3 and "too loose" in msg
        return name, integ, rtol, code, err, ok, msg

    fails = 0
    rows = []
    with ThreadPoolExecutor(a.jobs) as ex:
        for name, integ, rtol, code, err, ok, msg in ex.map(cell, cells):
            rows.append((name, integ, rtol, code, err, ok))
            if not ok:
                fails += 1
                print(f"FAIL {name} {integ} rtol {rtol:g}: exit {code}, error {err:.3g} ({err / rtol:.3g} rtol) {msg[:160]}",
                      flush=True)
    by = {}
    for name, integ, rtol, code, err, ok in rows:
        d = by.setdefault(integ, [0, 0, 0.0])
        d[0] += ok
        d[1] += 1
        if code == 0 and math.isfinite(err):
            d[2] = max(d[2], err / rtol)
    for integ in integs:
        d = by[integ]
        print(f"{integ}: {d[0]}/{d[1]} cells pass; largest error/rtol of a run that exited 0: {d[2]:.3g}")
    if a.out:
        with open(a.out, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["scene", "integrator", "rtol", "exit", "error", "error_over_rtol", "pass"])
            for name, integ, rtol, code, err, ok in rows:
                w.writerow([name, integ, rtol, code, f"{err:.4g}", f"{err / rtol:.4g}", int(ok)])
    print(f"{len(rows) - fails} passed, {fails} failed")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
