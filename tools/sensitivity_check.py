#!/usr/bin/env python3
"""Forward sensitivities (run --sensitivity) against central finite differences of tight runs.

For every scene (default: paths/*.path) and 2-3 of its parameters (S1; the strength law's first of Ajc,
yield, else G; the initial Temperature), the tool runs

  * mgdriver run SCENE --sensitivity P            (CVODES forward sensitivities, default tolerances)
  * mgdriver sweep SCENE --param P=p-2h,p-h,p+h,p+2h --rtol 1e-12 --each DIR   (h = 1e-4 |p|)

and compares every d(column)/dP with the central difference D1 = (f(p+h) - f(p-h))/2h row by row. The
error of a column is max|S - D1| / max|D1| over the rows (the stress columns share one scale, the largest
max|D1| among them; columns whose derivative is zero to 1e-8 of the column's own scale over |p| are
skipped, and so are those the differences do not resolve: Richardson's estimate above 1e-2 of the
scale, a derivative that is zero but for the runs' noise); the scene's figure is the largest over the columns. The
difference's own error is estimated by Richardson: |D1 - (4 D1 - D2)/3| with D2 the 2h difference, in the
same measure. Prints a table (markdown with --markdown) and exits 1 if a smooth case exceeds --limit.

  tools/sensitivity_check.py [--mgdriver build/mgdriver] [--scenes paths/a.path ...] [--markdown] [--fd-dir DIR]

--fd-dir keeps the difference runs in DIR and reuses those already there (they do not depend on the
sensitivities: comparing two builds of the sensitivity code, or re-running one scene, needs them once).
"""
import argparse
import csv
import glob
import json
import math
import os
import subprocess
import sys
import tempfile

CANDIDATE_STRENGTH = ["Ajc", "yield", "G"]


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    cols = {h: [] for h in header}
    for r in rows[1:]:
        for h, v in zip(header, r):
            cols[h].append(float(v) if v != "" else math.nan)
    return header, cols


def run(cmd):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def sensitivity_run(mg, scene, param, out):
    r = run([mg, "run", scene, "--sensitivity", param, "-o", out])
    if r.returncode != 0:
        return None, r.stderr.strip()
    with open(out[:-4] + ".provenance.json") as f:
        prov = json.load(f)
    return prov["sensitivity_values"][0], ""


def fd_runs(mg, scene, param, value, h, folder):
    vals = [value - 2 * h, value - h, value + h, value + 2 * h]
    members = [os.path.join(folder, "member_%06d.csv" % i) for i in range(4)]
    if all(os.path.exists(m) for m in members):  # --fd-dir: made by an earlier call
        return [read_csv(m)[1] for m in members], ""
    spec = param + "=" + ",".join(repr(v) for v in vals)
    os.makedirs(folder, exist_ok=True)  # sweep -o writes into an existing folder only
    r = run([mg, "sweep", scene, "--param", spec, "--rtol", "1e-12", "--jobs", "2", "-o",
             os.path.join(folder, "summary.csv"), "--each", folder])
    if r.returncode != 0:
        return None, r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "sweep failed"
    return [read_csv(m)[1] for m in members], ""


STRESSES = ["sxx_MPa", "syy_MPa", "szz_MPa", "syz_MPa", "sxz_MPa", "sxy_MPa", "p_MPa", "seq_MPa"]


def central(fd, col, h, k):
    return [(b - a) / (2 * k * h) for a, b in zip(fd[2 - k][col], fd[1 + k][col])]


def compare(sens_cols, fd, param, value, h):
    worst, worst_col, rich = 0.0, "", 0.0
    # The stress columns share one scale, the largest |derivative| of any of them (as --estimate-error's
    # stress scale): a stress held at its target has a derivative that is zero but for noise.
    stress_scale = max(max((abs(x) for x in central(fd, c, h, 1) if not math.isnan(x)), default=0.0)
                       for c in STRESSES if c in fd[0])
    for name, s in sens_cols.items():
        if not name.startswith("d") or not name.endswith("/d" + param):
            continue
        col = name[1:-len("/d" + param)]
        if col not in fd[0]:
            continue
        m2, m1, p1, p2 = (fd[i][col] for i in range(4))
        d1 = [(b - a) / (2 * h) for a, b in zip(m1, p1)]
        d2 = [(b - a) / (4 * h) for a, b in zip(m2, p2)]
        finite = [i for i in range(len(d1)) if not math.isnan(d1[i]) and not math.isnan(s[i])]
        if not finite:
            continue
        scale = stress_scale if col in STRESSES else max(abs(d1[i]) for i in finite)
        colscale = max(abs(fd[1][col][i]) for i in finite)
        # Zero but for the differences' noise floor: the runs' own error (rtol 1e-12 of the column's scale)
        # over the 2h difference (h 1e-4 |p|) is 5e-9 of the column's scale over |p| (pmma_uniaxial_strain_1e3:
        # dseq/dTemperature is 0, its differences 6e-10 MPa/K at the last row).
        if scale <= 1e-8 * colscale / max(abs(value), 1e-300) or scale == 0.0:
            continue
        err = max(abs(s[i] - d1[i]) for i in finite) / scale
        r = max(abs(d1[i] - (4 * d1[i] - d2[i]) / 3) for i in finite) / scale
        if r > 1e-2:  # the difference does not resolve this derivative (zero but for the runs' noise)
            continue
        rich = max(rich, r)
        if err > worst:
            worst, worst_col = err, col
    return worst, worst_col, rich


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mgdriver", default="build/mgdriver")
    ap.add_argument("--scenes", nargs="*")
    ap.add_argument("--step", type=float, default=1e-4, help="relative finite-difference step")
    ap.add_argument("--limit", type=float, default=1e-5)
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--fd-dir", help="keep the difference runs here and reuse those already there")
    a = ap.parse_args()
    scenes = a.scenes or sorted(glob.glob("paths/*.path"))
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            name = os.path.splitext(os.path.basename(scene))[0]
            params = ["S1"]
            for p in CANDIDATE_STRENGTH:
                if run([a.mgdriver, "run", scene, "--sensitivity", p, "--columns", "t_s", "-o",
                        os.path.join(tmp, "probe.csv")]).returncode == 0:
                    params.append(p)
                    break
            params.append("Temperature")
            for p in params:
                out = os.path.join(tmp, name + "." + p + ".csv")
                value, why = sensitivity_run(a.mgdriver, scene, p, out)
                if value is None:
                    results.append((name, p, None, "", None, why))
                    continue
                h = a.step * (abs(value) if value != 0 else 1.0)
                folder = os.path.join(a.fd_dir or tmp, "%s.%s.%g" % (name, p, a.step))
                fd, why = fd_runs(a.mgdriver, scene, p, value, h, folder)
                if fd is None:
                    results.append((name, p, None, "", None, why))
                    continue
                _, sens = read_csv(out)
                err, col, rich = compare(sens, fd, p, value, h)
                results.append((name, p, err, col, rich, ""))
                print("%-42s %-12s %.2e  (%s; FD Richardson %.1e)" % (name, p, err, col, rich), file=sys.stderr)
    bad = 0
    if a.markdown:
        print("| scene | parameter | max rel. error | worst column | FD error (Richardson) |")
        print("|---|---|---|---|---|")
    for name, p, err, col, rich, why in results:
        if err is None:
            line = ("| %s | %s | failed: %s | | |" % (name, p, why)) if a.markdown else "%-42s %-12s failed: %s" % (name, p, why)
        else:
            line = ("| %s | %s | %.1e | %s | %.1e |" % (name, p, err, col, rich)) if a.markdown else \
                "%-42s %-12s %.2e  %-10s %.1e" % (name, p, err, col, rich)
            if err > a.limit and err > 10 * rich:
                bad += 1
        print(line)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
