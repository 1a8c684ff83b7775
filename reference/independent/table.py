#!/usr/bin/env python3
"""The per-scene agreement table of reference/README.md: runs each scene with mgdriver's default integrator
and prints, per column, max |mgdriver - reference| / range(reference) against the independent reference
(reference/independent) and against the converged run (reference/converged, a regression reference), with
mgref's own error estimate / range (errors.csv).  Run from the repository root:
    python3 reference/independent/table.py build/mgdriver > /tmp/table.md"""
import csv, math, os, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from agree import load  # noqa: E402

COLS = ["sxx_MPa", "syy_MPa", "sxy_MPa", "p_MPa", "seq_MPa", "U_J_kg", "T_K", "alpha", "J", "Us_m_s"]


def ratio(a, b, c):
    vals = [r[c] for r in b.values() if not math.isnan(r[c])]
    if not vals:
        return None
    rng = max(vals) - min(vals)
    if rng < 1e-9 * max(abs(v) for v in vals) or rng == 0.0:
        rng = max(abs(v) for v in vals)
    if rng == 0.0:
        return None
    e = 0.0
    for t, r in b.items():
        if t in a and not math.isnan(r[c]) and not math.isnan(a[t][c]):
            e = max(e, abs(a[t][c] - r[c]))
    return e / rng


def main():
    mgd = sys.argv[1]
    est = {}
    with open(os.path.join(HERE, "errors.csv")) as f:
        for row in csv.reader(f):
            est[(row[0], row[1])] = float(row[4]) if float(row[3]) > 0 else 0.0
    scenes = sorted({s for s, _ in est})
    print("| scene | column | vs independent | mgref error estimate | vs converged (regression) |")
    print("|---|---|---|---|---|")
    d = tempfile.mkdtemp()
    for s in scenes:
        path = os.path.join(ROOT, "paths", s + ".path")
        if not os.path.exists(path):
            path = os.path.join(ROOT, "tests", "validation", s + ".path")
        out = os.path.join(d, s + ".csv")
        subprocess.run([mgd, "run", path, "-o", out], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        _, a = load(out)
        hb, b = load(os.path.join(HERE, s + ".csv"))
        conv = os.path.join(ROOT, "reference", "converged", s + ".csv")
        c = load(conv)[1] if os.path.exists(conv) else None
        for col in COLS:
            if col not in hb:
                continue
            r = ratio(a, b, col)
            if r is None:
                continue
            rc = ratio(a, c, col) if c is not None and col in next(iter(c.values())) else None
            print("| %s | %s | %.1e | %.1e | %s |" % (s, col, r, est.get((s, col), 0.0),
                                                     "%.1e" % rc if rc is not None else "—"))


if __name__ == "__main__":
    main()
