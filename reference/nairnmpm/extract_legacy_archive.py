#!/usr/bin/env python3
"""Single-point history from the binary archives of NairnMPM 262e8c33 (2015, legacy units).

Usage: extract_legacy_archive.py ARCHIVE_DIR ROOT DT_S OUT.csv [--rate R] [--x0 MM]

Reads every ARCHIVE_DIR/ROOT<step> file (one 3D material point, archive order
"iYYYYYNYYYNNY?NYNN" as in the input_legacy_262e8c33_*.xml files) and writes one CSV row per
archive with the columns of nairnmpm_legacy_262e8c33_*.csv (README.md here, "CSV columns").

The record layout was read from the 2015 source (trunk/NairnMPM/src/System/ArchiveData.cpp,
ArchiveData::ArchiveResults): a 64-byte header ("ver6", the two order strings, '3', the grid flag,
a float time in ms), then per point: int element, double mass (g), short material, 2 pad bytes,
3 angles, position (3), original position (3), velocity (3, mm/s), stress (xx yy zz xy xz yz,
Cauchy, Pa), strain (6, elastic, engineering shear), plastic strain (6), work, temperature,
plastic energy, strain energy (mass * energy per mass, J), history 1-4, heat energy (J).  This
script shares no code with NairnMPM; it only knows the byte layout.

F11_imposed = 1 - rate*t for a compression at constant nominal rate (--rate, 1/s, default 1000);
for other paths pass --imposed FILE with lines "t F11" to interpolate, or leave it as F11.
"""
import csv
import math
import os
import re
import struct
import sys

ORDER = "iYYYYYNYYYNNY?NYNN"
HEADER = 64


def read_record(path):
    with open(path, "rb") as f:
        b = f.read()
    if not b.startswith(b"ver6"):
        raise SystemExit(f"{path}: not a NairnMPM ver6 archive")
    order = b[5:5 + b[4]].decode()
    if order != ORDER:
        raise SystemExit(f"{path}: archive order {order!r}, expected {ORDER!r}")
    o = HEADER
    elem, = struct.unpack_from("<i", b, o); o += 4
    mass, = struct.unpack_from("<d", b, o); o += 8
    o += 2 + 2  # material id, padding
    o += 3 * 8  # angles
    vals = struct.unpack_from("<" + "d" * (3 + 3 + 3 + 6 + 6 + 6 + 4 + 4 + 1), b, o)
    names = (["x", "y", "z", "x0", "y0", "z0", "vx", "vy", "vz"] +
             ["s" + c for c in ("xx", "yy", "zz", "xy", "xz", "yz")] +
             ["e" + c for c in ("xx", "yy", "zz", "xy", "xz", "yz")] +
             ["pe" + c for c in ("xx", "yy", "zz", "xy", "xz", "yz")] +
             ["work", "T", "plastic", "strain_energy", "h1", "h2", "h3", "h4", "heat"])
    r = dict(zip(names, vals))
    r["mass"] = mass
    return r


def main(argv):
    args = list(argv)
    rate, imposed = 1000.0, None
    if "--rate" in args:
        k = args.index("--rate"); rate = float(args[k + 1]); del args[k:k + 2]
    if "--imposed" in args:
        k = args.index("--imposed")
        imposed = [tuple(map(float, l.split())) for l in open(args[k + 1]) if l.strip() and not l.startswith("#")]
        del args[k:k + 2]
    if len(args) != 4:
        raise SystemExit(__doc__)
    adir, root, dt, out = args[0], args[1], float(args[2]), args[3]
    pat = re.compile(re.escape(root) + r"(\d+)$")
    steps = sorted(int(m.group(1)) for f in os.listdir(adir) if (m := pat.match(f)))

    def f_imposed(t):
        if imposed is None:
            return 1.0 - rate * t
        for (t0, f0), (t1, f1) in zip(imposed, imposed[1:]):
            if t0 <= t <= t1:
                return f0 + (f1 - f0) * (t - t0) / (t1 - t0)
        return float("nan")

    cols = ["step", "t_s", "F11", "F11_imposed", "F11_source", "F11_from_position", "x_mm", "vx_m_s",
            "sxx_MPa", "syy_MPa", "szz_MPa", "sxy_MPa", "sxz_MPa", "syz_MPa", "p_MPa", "seq_MPa", "T_K",
            "alpha", "J_hist", "Jres_hist", "hist4", "exx", "eyy", "ezz", "exy", "exz", "eyz",
            "pexx", "peyy", "pezz", "pexy", "work_J", "strain_energy_J", "plastic_energy_J", "heat_energy_J",
            "mass_g", "work_J_per_kg", "strain_energy_J_per_kg", "plastic_energy_J_per_kg",
            "heat_energy_J_per_kg"]
    with open(out, "w", newline="") as fo:
        w = csv.writer(fo, lineterminator="\n")
        w.writerow(cols)
        for st in steps:
            r = read_record(os.path.join(adir, f"{root}{st}"))
            t = st * dt
            F = r["x"] / r["x0"]
            s = [r["s" + c] * 1e-6 for c in ("xx", "yy", "zz", "xy", "xz", "yz")]
            p = -(s[0] + s[1] + s[2]) / 3
            d = [s[0] + p, s[1] + p, s[2] + p]
            seq = math.sqrt(1.5 * (d[0] ** 2 + d[1] ** 2 + d[2] ** 2 + 2 * (s[3] ** 2 + s[4] ** 2 + s[5] ** 2)))
            m = r["mass"]
            kg = m * 1e-3
            w.writerow([st, repr(t), repr(F), repr(f_imposed(t)), "x_p/x_p0", repr(F), repr(r["x"]),
                        repr(r["vx"] * 1e-3)] + [repr(v) for v in s] +
                       [repr(p), repr(seq), repr(r["T"]), repr(r["h1"]), repr(r["h2"]), repr(r["h3"]),
                        repr(r["h4"])] +
                       [repr(r["e" + c]) for c in ("xx", "yy", "zz", "xy", "xz", "yz")] +
                       [repr(r["pe" + c]) for c in ("xx", "yy", "zz", "xy")] +
                       [repr(r["work"]), repr(r["strain_energy"]), repr(r["plastic"]), repr(r["heat"]), repr(m),
                        repr(r["work"] / kg), repr(r["strain_energy"] / kg), repr(r["plastic"] / kg),
                        repr(r["heat"] / kg)])


if __name__ == "__main__":
    main(sys.argv[1:])
