#!/usr/bin/env python3
"""Max |A - B| / range(B) per column of two CSVs with the same t_s rows (B the reference; rows matched by
time, a repeated time keeps its first row).  python3 agree.py A.csv B.csv [col ...]"""
import csv, math, sys


def load(fn):
    with open(fn) as f:
        r = csv.reader(f)
        h = next(r)
        rows = {}
        for row in r:
            t = float(row[0])
            if t not in rows:
                rows[t] = {k: (float(v) if v != "" else math.nan) for k, v in zip(h, row)}
    return h, rows


def main():
    ha, a = load(sys.argv[1])
    hb, b = load(sys.argv[2])
    cols = sys.argv[3:] or [c for c in hb if c in ha and c != "t_s"]
    for c in cols:
        vals = [r[c] for r in b.values() if not math.isnan(r[c])]
        rng = max(vals) - min(vals)
        err, tw = 0.0, None
        for t, r in b.items():
            if t in a and not math.isnan(r[c]) and not math.isnan(a[t][c]):
                e = abs(a[t][c] - r[c])
                if e > err:
                    err, tw = e, t
        missing = sum(1 for t in b if t not in a)
        print("%-10s max|a-b| %.3e  range %.6g  ratio %.2e  at t=%s%s" % (c, err, rng, err / rng if rng else 0, tw,
              "  (%d rows of B not in A)" % missing if missing else ""))


if __name__ == "__main__":
    main()
