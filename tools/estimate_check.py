#!/usr/bin/env python3
"""`run --estimate-error` against the true error (issue 11 item 4).

For each scene x rtol: `mgdriver run --estimate-error` (default atol) gives the overall estimate (the
provenance's "error_estimate"); the true error is the same measure against a reference run at rtol 1e-13,
atol 1e-16 of the same integrator: per column max |x - x_ref| / scale, the scale the column's max |x_ref|,
except that the stress columns (*_MPa) share the largest of them (at least 1e-3 K0), the energies
(U, phi, q) the largest energy, and F and J at least 1 (src/run/error_estimate.cpp's rules); eta is left
out (J's error again).  Prints estimate / true and their ratio; exit 1 if a ratio is outside [0.1, 10].

usage: estimate_check.py MGDRIVER PATHFILE... [--rtols 1e-4,1e-6,1e-8,1e-10] [--integrator cvode-bdf]
"""
import argparse, csv, json, math, os, re, subprocess, sys, tempfile


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = [c for c in rows[0] if c not in ("segment", "eta")]
    return {c: [float(r[c]) if r[c] != "" else math.nan for r in rows] for c in cols}


def k0_mpa(pathfile):
    """rho0 C0^2 of the path file's material (rho in g/cm^3, C0 in m/s), MPa."""
    text = open(pathfile).read()
    rho = float(re.search(r"^\s*rho\s+([0-9.eE+-]+)", text, re.M).group(1)) * 1000.0
    c0 = float(re.search(r"^\s*C0\s+([0-9.eE+-]+)", text, re.M).group(1))
    return rho * c0 * c0 * 1e-6


def group(name):
    if name.endswith("_MPa"):
        return 1
    if name in ("U_J_kg", "phi_J_kg", "q_J_kg"):
        return 2
    if name == "J" or (len(name) == 3 and name[0] == "F"):
        return 3
    return 0


def true_error(x, ref, k0):
    cols = [c for c in ref if c != "t_s" and c in x]
    if len(x["t_s"]) != len(ref["t_s"]):
        return math.inf
    gscale = [0.0, 1e-3 * k0, 0.0, 1.0]
    for c in cols:
        gscale[group(c)] = max(gscale[group(c)], max(abs(v) for v in ref[c] if math.isfinite(v)))
    worst = 0.0
    for c in cols:
        g = group(c)
        scale = max(abs(v) for v in ref[c] if math.isfinite(v)) if g == 0 else gscale[g]
        err = max(abs(a - b) for a, b in zip(x[c], ref[c]) if math.isfinite(a) and math.isfinite(b))
        worst = max(worst, err / scale if scale > 0 else err)
    return worst


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--rtols", default="1e-4,1e-6,1e-8,1e-10")
    ap.add_argument("--integrator", default="cvode-bdf")
    a = ap.parse_args()
    rtols = [float(r) for r in a.rtols.split(",")]
    bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        print("scene," + ",".join(f"rtol {r:g}" for r in rtols))
        for p in a.paths:
            name = os.path.splitext(os.path.basename(p))[0]
            ref = os.path.join(tmp, name + "_ref.csv")
            subprocess.run([a.exe, "run", p, "-o", ref, "--integrator", a.integrator, "--rtol", "1e-13", "--atol", "1e-16"],
                           check=True, capture_output=True)
            R, k0 = read(ref), k0_mpa(p)
            cells = []
            for r in rtols:
                out = os.path.join(tmp, f"{name}_{r:g}.csv")
                subprocess.run([a.exe, "run", p, "-o", out, "--integrator", a.integrator, "--rtol", repr(r), "--estimate-error"],
                               check=True, capture_output=True)
                est = json.load(open(out[:-4] + ".provenance.json"))["error_estimate"]["overall"]
                tru = true_error(read(out), R, k0)
                ratio = est / tru if tru > 0 else math.inf
                bad += not (0.1 <= ratio <= 10.0)
                cells.append(f"{est:.2g} / {tru:.2g}")
            print(name + "," + ",".join(cells), flush=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
