#!/usr/bin/env python3
"""Independent references for the shipped scenes (issue 12 item 1), made by reference/independent/mgref.py
(shares no code with the library).  Run from the repository root (minutes per scene):
    python3 reference/independent/generate.py [SCENE ...] [--quick]
    python3 reference/independent/generate.py --check SCENE   # a 4x coarser run against the committed file
Writes reference/independent/SCENE.csv and appends the error estimate of each column to
reference/independent/errors.csv.  Each scene below restates its path file (paths/SCENE.path) by hand:
material constants in the input units, segments, row count."""
import math, os, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mgref  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

COPPER = dict(rho=8.96, C0=3933, S1=1.5, gamma0=1.99, G=48000, Cv=385, law="JohnsonCook",
              Ajc=90, Bjc=292, njc=0.31, Cjc=0.025, ep0jc=1, Tmjc=1356, mjc=1.09)
PMMA = dict(rho=1.18, C0=2300, S1=1.82, gamma0=1.82, G=1075, Cv=1466)
PMMA_LIN = dict(PMMA, law="Linear", **{"yield": 40, "Ep": 1500})
PMMA_NL = dict(PMMA, law="Nonlinear", **{"yield": 40, "Khard": 190, "nhard": 0.3})
PMMA_NL2 = dict(PMMA, law="Nonlinear2", **{"yield": 40, "Khard": 3, "nhard": 0.5})
CU_SCGL = dict(rho=8.93, C0=3940, S1=1.489, gamma0=2.02, Cv=383, G=47700, law="SCGL",
               betahard=36, nhard=0.45, GPpG0=2.83e-5, GTpG0=-3.77e-4, **{"yield": 120, "yieldMax": 640})
W_SL = dict(rho=19.3, C0=4030, S1=1.237, gamma0=1.67, Cv=129, G=160000, law="SL", betahard=24, nhard=0.19,
            GPpG0=9.38e-6, GTpG0=-1.38e-4, Uk=0.31, YP=1000, C1SL=0.71e6, C2SL=0.012,
            **{"yield": 2200, "yieldMax": 4000})

F11, F12, F22, F33 = (0, 0), (0, 1), (1, 1), (2, 2)


def ramp(d, F=None, sig=None):
    return {"kind": "ramp", "dur": d, "F": F or {}, "sig": sig or {}}


def hold(d):
    return {"kind": "hold", "dur": d}


def shock(up, rise=1e-9):
    return {"kind": "shock_up", "up": up, "rise": rise}


def reset(d):
    return {"kind": "reset", "dur": d}


HUGONIOT = []
for i, up in enumerate([200, 500, 1000, 1500, 2000, 3000]):
    if i:
        HUGONIOT.append(reset(1e-8))
    HUGONIOT += [shock(up), ramp(1e-7, sig={F11: 0.0})]

# name: (material, hyper, T0, rows, segments, rotation rate, base step h (s), rise steps)
SCENES = {
    "copper_uniaxial_strain_1e3": (COPPER, False, 298, 201, [ramp(1e-4, {F11: 0.9})], 0.0, 1e-4 / 4000, 0),
    "copper_uniaxial_strain_1e5": (COPPER, False, 298, 201, [ramp(1e-6, {F11: 0.9})], 0.0, 1e-6 / 4000, 0),
    "copper_hemgeos_uniaxial_strain_1e3": (COPPER, True, 298, 201, [ramp(1e-4, {F11: 0.9})], 0.0, 1e-4 / 4000, 0),
    "copper_isentrope_ramp": (COPPER, False, 298, 201, [ramp(1e-6, {F11: 0.8})], 0.0, 1e-6 / 4000, 0),
    "copper_cyclic_tension_compression": (COPPER, False, 298, 241,
                                          [ramp(1e-5, {F11: 1.01}), ramp(2e-5, {F11: 0.99}), ramp(1e-5, {F11: 1.0})] * 3,
                                          0.0, 1.2e-4 / 12000, 0),
    "copper_simple_shear_rotation": (COPPER, False, 298, 201, [ramp(1e-4, {F12: 1.0})], 1e4, 1e-4 / 4000, 0),
    "pmma_uniaxial_strain_1e3": (PMMA_LIN, False, 298, 201, [ramp(1e-4, {F11: 0.9})], 0.0, 1e-4 / 4000, 0),
    "pmma_uniaxial_stress_1e3": (PMMA_LIN, False, 298, 201, [ramp(1e-4, {F11: 0.9}, {F22: 0.0, F33: 0.0})],
                                 0.0, 1e-4 / 2000, 0),
    "pmma_nonlinear_uniaxial_strain_1e3": (PMMA_NL, False, 298, 201, [ramp(1e-4, {F11: 0.9})], 0.0, 1e-4 / 4000, 0),
    "pmma_nonlinear2_uniaxial_stress_1e3": (PMMA_NL2, False, 298, 201, [ramp(1e-4, {F11: 0.9}, {F22: 0.0, F33: 0.0})],
                                            0.0, 1e-4 / 2000, 0),
    "simple_shear_gamma5_plastic_mgeos": (PMMA_LIN, False, 298, 201, [ramp(5e-3, {F12: 5.0})], 0.0, 5e-3 / 4000, 0),
    "simple_shear_gamma5_plastic_hemgeos": (PMMA_LIN, True, 298, 201, [ramp(5e-3, {F12: 5.0})], 0.0, 5e-3 / 4000, 0),
    "copper_scgl_uniaxial_strain_1e5": (CU_SCGL, False, 300, 201, [ramp(2e-6, {F11: 0.8})], 0.0, 2e-6 / 4000, 0),
    "tungsten_sl_uniaxial_strain_1e4": (W_SL, False, 300, 201, [ramp(1e-5, {F11: 0.9}), hold(2e-6)], 0.0,
                                        1.2e-5 / 4000, 0),
    "copper_shock_release": (COPPER, False, 298, 101, [shock(1000), ramp(1e-7, sig={F11: 0.0})], 0.0,
                             1.01e-7 / 2000, 1000),
    # not a shipped scene: tests/validation/copper_reshock_release.path (issue 12 item 2: a reshock)
    "copper_reshock_release": (COPPER, False, 298, 101, [shock(500), shock(1000), ramp(1e-7, sig={F11: 0.0})], 0.0,
                               1.02e-7 / 2000, 1000),
    "copper_hugoniot": (COPPER, False, 298, 121, HUGONIOT, 0.0, 6.56e-7 / 6000, 1000),
}


def duration(segs):
    return sum(s["dur"] if "dur" in s else s["rise"] for s in segs)


def row_times(segs, rows):
    """Evenly spaced rows over the path (both ends), less those inside a shock's rise (the shock's end
    state is a row of its own: mgref.run adds it)."""
    T = duration(segs)
    times = [T * k / (rows - 1) for k in range(rows)]
    rises, t = [], 0.0
    for s in segs:
        d = s["dur"] if "dur" in s else s["rise"]
        if s["kind"] == "shock_up":
            rises.append((t, t + d))
        t += d
    return [x for x in times if not any(a < x <= b for a, b in rises)]


def solve(name, refine, quick=False):
    mat, hyper, T0, rows, segs, omega, h, rise_steps = SCENES[name]
    m = mgref.Material(hyper=hyper, **mat)
    if quick:
        h, rise_steps = h * 4, max(rise_steps // 4, 1)
    states = mgref.run(m, T0, segs, row_times(segs, rows), omega, {"ramp": h, "rise_steps": rise_steps}, refine)
    shocky = any(s["kind"] == "shock_up" for s in segs)
    out = []
    for st in states:
        v = mgref.row_values(m, st)
        if shocky:
            v += [st.Us if st.Us is not None else float("nan"), st.up if st.Us is not None else float("nan")]
        out.append(v)
    return out, shocky


def richardson(name, quick=False):
    """The scene at N, 2N, 4N steps: (columns, reference rows 2 y(4N) - y(2N), per-row error estimates)."""
    lv = [solve(name, r, quick) for r in (1, 2, 4)]
    cols = mgref.COLUMNS + (["Us_m_s", "up_m_s"] if lv[0][1] else [])
    y1, y2, y4 = (x[0] for x in lv)
    assert len(y1) == len(y2) == len(y4)
    ref, est = [], []
    for a, b, c in zip(y1, y2, y4):
        r2 = [2 * cc - bb for bb, cc in zip(b, c)]
        r1 = [2 * bb - aa for aa, bb in zip(a, b)]
        ref.append([c[0]] + r2[1:])
        est.append([0.0] + [abs(x - y) if not math.isnan(x) else 0.0 for x, y in zip(r2[1:], r1[1:])])
    return cols, ref, est


def check(name):
    """Re-run at a 4x coarser step and compare with the committed reference: every value within 3x the
    coarse run's error estimate plus 1e-9 of the column's range (exit 1 otherwise)."""
    cols, ref, est = richardson(name, quick=True)
    import csv
    with open(os.path.join(HERE, name + ".csv")) as f:
        com = [[float(v) if v != "" else math.nan for v in row] for row in list(csv.reader(f))[1:]]
    assert len(com) == len(ref), "row count differs"
    worst, bad = 0.0, []
    for j, c in enumerate(cols[1:], 1):
        vals = [r[j] for r in com if not math.isnan(r[j])]
        rng = max(vals) - min(vals)
        emax = max(e[j] for e in est)
        d = max(abs(a[j] - b[j]) for a, b in zip(ref, com) if not math.isnan(b[j]))
        allowed = 3 * emax + 1e-9 * rng
        print("%-9s |coarse - committed| %.2e  coarse error estimate %.2e  allowed %.2e" % (c, d, emax, allowed))
        if d > allowed:
            bad.append(c)
    if bad:
        print("FAILED: " + ", ".join(bad))
        return 1
    return 0


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    quick = "--quick" in sys.argv
    if "--check" in sys.argv:
        return max(check(n) for n in args)
    names = args or list(SCENES)
    for name in names:
        t0 = time.time()
        cols, ref, est = richardson(name, quick)
        fn = os.path.join(HERE, name + ".csv")
        with open(fn, "w") as f:
            f.write(",".join(cols) + "\n")
            for r in ref:
                f.write(",".join("" if math.isnan(v) else "%.17g" % v for v in r) + "\n")
        # per column: max error estimate, range of the column, ratio
        summ = []
        for j, c in enumerate(cols):
            if j == 0:
                continue
            vals = [r[j] for r in ref if not math.isnan(r[j])]
            rng = max(vals) - min(vals) if vals else 0.0
            e = max(r[j] for r in est)
            summ.append((c, e, rng))
        with open(os.path.join(HERE, "errors.csv"), "a") as f:
            for c, e, rng in summ:
                f.write("%s,%s,%.3e,%.6g,%.3e\n" % (name, c, e, rng, e / rng if rng > 0 else 0.0))
        worst = max((e / rng if rng > 0 else 0.0, c) for c, e, rng in summ)
        print("%s: %d rows, %.0f s, largest error estimate / range %.2e (%s)" %
              (name, len(ref), time.time() - t0, worst[0], worst[1]), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
