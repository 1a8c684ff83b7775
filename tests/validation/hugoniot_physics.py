#!/usr/bin/env python3
"""Two-wave shocks and the `mgdriver hugoniot` command against independent expectations (issue 16).
Python 3 standard library only; shares no code with mgdriver (the hydrodynamic jump, the state function
T(J, U) and the quadrature come from tests/validation/shock_physics.py, itself independent).  Usage:
    hugoniot_physics.py MGDRIVER SOURCE_DIR twowave   # HEL and plastic wave of an elastic-perfectly plastic copper
    hugoniot_physics.py MGDRIVER SOURCE_DIR hydro     # strengthless Hugoniot, release, reshock, melt
    hugoniot_physics.py MGDRIVER SOURCE_DIR marsh     # seed copper Us(up) against Marsh (1980), split and single
Each prints what it measured and exits 1 when a check fails.

twowave: seed copper's EOS with G = 48 GPa and a rate- and temperature-independent yield Y = 120 MPa
(Linear hardening, Ep = 0).  Hypoelastic uniaxial strain (SPEC §3.5): s_xx = (4/3) G ln J, seq = 2 G |ln J|,
so the elastic range ends at J_H = exp(-Y / (2G)); at yield in compression s_xx = -(2/3) Y.  Each wave obeys
sigma_L1 - sigma_L0 = rho0 U_L^2 (J0 - J1), up1 - up0 = U_L (J0 - J1) and
U1 - U0 = (sigma_L0 + sigma_L1)(J0 - J1)/(2 rho0), with sigma_L = p(J, U) - s_xx: linear in U1, so each jump is
closed and J1 is found by bisection (to round-off).  The overdrive point: the up where the plastic wave from
the HEL is as fast as the precursor (U_L equal), by bisection.  Checked: the precursor (J, sigma_L, U, Us, up)
and the plastic state (J, sigma_L, p, U, Us) to 1e-8 of their scale; check's closed-form HEL
p(eta_HEL) + 2Y/3 with eta_HEL = Y/(2G) within eta_HEL (relative: it linearizes ln J and drops U);
the split flag on either side of the overdrive point; continuity there: the split and single descriptions
meet (their difference 2 m/s below the point is under 1e-5 of sigma_L, and linear extrapolation of the
split side across the point lands on the single side within 1e-6 of sigma_L).

hydro: `mgdriver hugoniot --strengthless --release --reshock 1.5` of the seed copper.  Closed form
(notes/reference-data.md §5a): Us = C0 + S1 up, U = up^2/2, p = rho0 Us up, eta = up/Us (1e-9).  T: the state
function T(J, U) (shock_physics.py).  Release to p = 0 along the isentrope dU/dJ = -p/rho0: J_r by bisection on
p(J, U_is(J)) = 0 with U_is by Gauss-Legendre quadrature; T_r = T_1 exp(-gamma0 (J_r - J_1)); the free-surface
velocity u_fs = up + integral_J1^Jr sqrt((-rho0 f'(J) + gamma0 p) / rho0) dJ (same quadrature).  Tolerances: end
state 1e-7, u_fs 1e-5 (mgdriver's midpoint sum over its release rows: second order, 400 rows).  Reshock to 1.5 up:
shock_physics.jump from the shocked state (1e-8).  Melt: the up where T(J, U) on the Hugoniot reaches Tmjc, by
bisection; mgdriver's melt flag must flip across it; the pressure there is printed.

marsh: the seed copper (Johnson-Cook) Hugoniot at 8 points up = 200 ... 3000 m/s (and 9 in 200 ... 600 m/s), with the split (default)
and with --single, against Marsh (1980) (reference/hugoniot/copper_marsh1980.csv): chi2 = sum res^2 / s^2 with s
the data's scatter about their own least-squares line (n - 2 dof) must stay below the chi-square(n) 99 % quantile
(Wilson-Hilferty), as in shock_physics.py marsh; printed, not gated: the rms of the residuals below the highest
split point with and without the split."""
import csv, math, os, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import shock_physics as sp  # noqa: E402  (independent hydrodynamic solver of issue 12)

rho0, C0, S1, g0, Cv, T0 = sp.rho0, sp.C0, sp.S1, sp.g0, sp.Cv, sp.T0
G, Y = 48e9, 120e6
# cvode-bdf is slow on the perfectly plastic law's rises (seconds per shock); the incremental scheme's rise
# (10000 steps) reproduces the closed forms to TOL here: the end states are at yield (radial return exact) and
# the elastic precursor's deviator is integrated to second order.
INTEG = ["--integrator", "incremental"]
TOL = 1e-7

MAT = """Material "copper","Copper","MGEOSMaterial"
  C0 3933
  S1 1.5
  gamma0 1.99
  rho 8.96
  G %s
  Cv 385
  kCond 401
%s
Done
"""
EPP = MAT % ("48000", '  hardening "Linear"\n  yield 120\n  Ep 0')
JC = MAT % ("48000", '  hardening "JohnsonCook"\n  Ajc 90\n  Bjc 292\n  njc .31\n  Cjc 0.025\n  ep0jc 1\n  Tmjc 1356\n  mjc 1.09')


def f_cold(J):
    return sp.f_cold(J)


def dev_xx(J):  # s_xx of the uniaxial-strain state: elastic, then at yield in compression
    return max((4.0 / 3.0) * G * math.log(J), -(2.0 / 3.0) * Y)


def rh(a, Jb):
    """Jump from a = (J, U, sigL, up) to Jb with the deviator s_xx(Jb): (U, sigL, up, UL)."""
    Ja, Ua, sa, ua = a
    d = Ja - Jb
    Ub = (Ua + (sa + rho0 * f_cold(Jb) - dev_xx(Jb)) * d / (2 * rho0)) / (1 - g0 * d / 2)
    sb = rho0 * (f_cold(Jb) + g0 * Ub) - dev_xx(Jb)
    UL = math.sqrt((sb - sa) / (rho0 * d))
    return Ub, sb, ua + UL * d, UL


def jump_up(a, up, Jlo):
    lo, hi = Jlo, a[0] * (1 - 1e-13)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if rh(a, mid)[2] > up:
            lo = mid
        else:
            hi = mid
    Jb = 0.5 * (lo + hi)
    Ub, sb, ub, UL = rh(a, Jb)
    return (Jb, Ub, sb, ub), UL


def run(mgd, args, text=None):
    d = tempfile.mkdtemp()
    out = os.path.join(d, "out.csv")
    if text is not None:
        src = os.path.join(d, "in.path")
        with open(src, "w") as fh:
            fh.write(text)
        args = [a if a != "IN" else src for a in args]
    p = subprocess.run([mgd] + args + ["-o", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        print(p.stdout + p.stderr)
        raise SystemExit(1)
    with open(out) as fh:
        return list(csv.DictReader(fh)), p.stdout


def check(name, got, want, tol, fails):
    err = abs(got - want)
    ok = err <= tol
    print("  %-36s got %.12g  independent %.12g  |diff| %.2e  tol %.1e  %s" % (name, got, want, err, tol,
                                                                                "ok" if ok else "FAIL"))
    if not ok:
        fails.append(name)


def twowave(mgd, src):
    fails = []
    JH = math.exp(-Y / (2 * G))
    rest = (1.0, 0.0, 0.0, 0.0)
    UH, sH, uH, ULH = rh(rest, JH)
    H = (JH, UH, sH, uH)
    print("independent HEL: J %.15g  sigma_L %.10g MPa  U %.10g J/kg  Us %.10g m/s  up %.10g m/s" %
          (JH, sH * 1e-6, UH, ULH, uH))
    # check's closed form
    d = tempfile.mkdtemp()
    pf = os.path.join(d, "epp.path")
    with open(pf, "w") as fh:
        fh.write(EPP + 'Path "copper"\n  Output rows 2\n  Shock up 300\nDone\n')
    chk = subprocess.run([mgd, "check", pf], stdout=subprocess.PIPE, text=True, check=True).stdout
    helMG = float([l for l in chk.splitlines() if "HEL, MG pressure" in l][0].split()[-2])
    etaHEL = Y / (2 * G)
    print("check's closed-form HEL p(eta_HEL) + 2Y/3 = %.6f MPa (eta_HEL = %.6g)" % (helMG, etaHEL))
    check("precursor sigma_L vs check (MPa)", sH * 1e-6, helMG, etaHEL * helMG, fails)
    rows, _ = run(mgd, ["run", pf] + INTEG)
    sh = [r for r in rows if r["Us_m_s"] != ""]
    if len(sh) != 2:
        print("FAILED: expected two shock rows (precursor and plastic), got %d" % len(sh))
        return 1
    pre, pl = sh
    print("precursor row:")
    check("J", float(pre["J"]), JH, 1e-12, fails)
    check("sigma_L = -sxx (MPa)", -float(pre["sxx_MPa"]), sH * 1e-6, 1e-8 * sH * 1e-6, fails)
    check("U_J_kg", float(pre["U_J_kg"]), UH, 1e-8 * UH + 1e-9, fails)
    check("Us_m_s (precursor speed)", float(pre["Us_m_s"]), ULH, 1e-8 * ULH, fails)
    check("up_m_s", float(pre["up_m_s"]), uH, 1e-8 * uH, fails)
    P, UL2 = jump_up(H, 300.0, JH * (1 - 0.6))
    Us2 = uH + UL2 * JH
    print("independent plastic wave from the HEL to up 300: J %.15g  sigma_L %.10g MPa  Us %.10g m/s" %
          (P[0], P[2] * 1e-6, Us2))
    print("plastic row:")
    check("J", float(pl["J"]), P[0], 1e-10, fails)
    check("sigma_L = -sxx (MPa)", -float(pl["sxx_MPa"]), P[2] * 1e-6, 1e-8 * P[2] * 1e-6, fails)
    check("p_MPa", float(pl["p_MPa"]), (P[2] + dev_xx(P[0])) * 1e-6, 1e-8 * P[2] * 1e-6, fails)
    check("U_J_kg", float(pl["U_J_kg"]), P[1], 1e-8 * P[1], fails)
    check("Us_m_s (plastic wave)", float(pl["Us_m_s"]), Us2, 1e-7 * Us2, fails)
    check("up_m_s", float(pl["up_m_s"]), 300.0, 1e-7, fails)
    # Overdrive point: UL of the plastic wave from the HEL equals the precursor's.
    lo, hi = 300.0, 3000.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if jump_up(H, mid, JH * 0.4)[1] < ULH:
            lo = mid
        else:
            hi = mid
    upc = 0.5 * (lo + hi)
    print("independent overdrive point: up %.6f m/s (plastic wave as fast as the precursor, %.6f m/s)" % (upc, ULH))
    ups = [upc - 4, upc - 2, upc, upc + 2, upc + 4]
    hf = os.path.join(d, "epp.mat")
    with open(hf, "w") as fh:
        fh.write(EPP)
    res = {}
    for mode in ("split", "single"):
        res[mode], _ = run(mgd, ["hugoniot", hf, "--up", "%.17g:%.17g:5" % (ups[0], ups[-1])] + INTEG +
                           (["--single"] if mode == "single" else []))
    flags = [int(r["split"]) for r in res["split"]]
    print("split flag at up_c - 4, - 2, 0, + 2, + 4 m/s: %s" % flags)
    if flags[:2] != [1, 1] or flags[3:] != [0, 0]:
        fails.append("split flag across the overdrive point")
    for k, (r, u) in enumerate(zip(res["split"], ups)):
        if k == 2:
            continue
        if k < 2:  # the plastic wave from the HEL
            Pu, ULu = jump_up(H, u, JH * 0.4)
            want_s, want_us = Pu[2], uH + ULu * JH
        else:      # one wave from rest
            Pu, ULu = jump_up(rest, u, 0.4)
            want_s, want_us = Pu[2], ULu
        check("sigma_L at up_c %+.0f (%s)" % (u - upc, "split" if k < 2 else "one wave"), float(r["sigL_MPa"]),
              want_s * 1e-6, TOL * want_s * 1e-6, fails)
        check("Us at up_c %+.0f" % (u - upc), float(r["Us_m_s"]), want_us, TOL * ULH, fails)
    s = [float(r["sigL_MPa"]) for r in res["split"]]
    g = [float(r["sigL_MPa"]) for r in res["single"]]
    gaps = [s[k] - g[k] for k in range(5)]
    print("  split - single sigma_L at up_c - 4, - 2, 0, + 2, + 4: %s MPa" % ", ".join("%.3e" % x for x in gaps))
    # Continuous: the difference vanishes linearly at the overdrive point (2 gap(-2) - gap(-4) -> 0) and is 0 above it.
    lim = 2 * gaps[1] - gaps[0]
    print("  its linear extrapolation to up_c: %.3e MPa (gap at up_c - 4: %.3e)" % (lim, gaps[0]))
    if not (abs(lim) <= 0.05 * abs(gaps[0]) + 1e-7 * s[2] and gaps[0] != 0 and gaps[1] != 0):
        fails.append("split and single do not meet at the overdrive point")
    if not (abs(gaps[3]) <= 1e-12 * s[3] and abs(gaps[4]) <= 1e-12 * s[4]):
        fails.append("above overdrive the default is not the single jump")
    Uss = [float(r["Us_m_s"]) for r in res["split"]]
    print("  Us at the five points: %s m/s" % ", ".join("%.4f" % x for x in Uss))
    if fails:
        print("FAILED: " + ", ".join(fails))
        return 1
    return 0


def hydro(mgd, src):
    fails = []
    d = tempfile.mkdtemp()
    hf = os.path.join(d, "cu.mat")
    with open(hf, "w") as fh:
        fh.write(JC)
    rows, out = run(mgd, ["hugoniot", hf, "--strengthless", "--up", "500:3000:6", "--release", "--reshock", "1.5"])
    print(out.strip())
    panels = 400
    for r in rows:
        up = float(r["up_m_s"])
        Us = C0 + S1 * up
        J1 = 1 - up / Us
        U1 = up * up / 2
        p1 = rho0 * Us * up
        print("up %.0f:" % up)
        check("Us_m_s = C0 + S1 up", float(r["Us_m_s"]), Us, 1e-9 * Us, fails)
        check("p_MPa = rho0 Us up", float(r["p_MPa"]), p1 * 1e-6, 1e-9 * p1 * 1e-6, fails)
        check("eta = up/Us", float(r["eta"]), up / Us, 1e-10, fails)
        check("U_J_kg = up^2/2", float(r["U_J_kg"]), U1, 1e-9 * U1, fails)
        T1 = sp.T_state(J1, U1, panels)
        check("T_K (state function)", float(r["T_K"]), T1, 1e-7 * T1, fails)

        def U_is(J):
            return math.exp(-g0 * (J - J1)) * (U1 - sp.quad(lambda j: f_cold(j) * math.exp(g0 * (j - J1)), J1, J, 60))
        lo, hi = J1, 1.2
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            if sp.pres(mid, U_is(mid)) > 0:
                lo = mid
            else:
                hi = mid
        Jr = 0.5 * (lo + hi)
        Tr = T1 * math.exp(-g0 * (Jr - J1))

        def fprime(J, h=1e-6):
            return (f_cold(J + h) - f_cold(J - h)) / (2 * h) if abs(J - 1) > h else (f_cold(J) - f_cold(J - h)) / h
        ufs = up + sp.quad(lambda J: math.sqrt(max(0.0, (-rho0 * fprime(J) + g0 * sp.pres(J, U_is(J))) / rho0)),
                           J1, Jr, 40)
        check("release eta (p = 0)", float(r["release_eta"]), 1 - Jr, 1e-7, fails)
        check("release T_K", float(r["release_T_K"]), Tr, 1e-7 * Tr, fails)
        check("ufs_m_s (quadrature)", float(r["ufs_m_s"]), ufs, 1e-5 * ufs, fails)
        print("    u_fs / (2 up) = %.5f" % float(r["ufs_over_2up"]))
        s1 = (J1, U1, p1, up)
        s2, Us2 = sp.jump(s1, 1.5 * up)
        check("reshock p_MPa", float(r["reshock_p_MPa"]), s2[2] * 1e-6, 1e-8 * s2[2] * 1e-6, fails)
        check("reshock Us_m_s", float(r["reshock_Us_m_s"]), Us2, 1e-7 * Us2, fails)
        check("reshock U_J_kg", float(r["reshock_U_J_kg"]), s2[1], 1e-8 * s2[1], fails)
        check("reshock T_K", float(r["reshock_T_K"]), sp.T_state(s2[0], s2[1], panels), 1e-7 * s2[1] / Cv, fails)
    # melt: T(J, U) along the principal Hugoniot reaches Tmjc = 1356 K
    Tm = 1356.0

    def TH(up):
        Us = C0 + S1 * up
        return sp.T_state(1 - up / Us, up * up / 2, panels)
    lo, hi = 500.0, 3000.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if TH(mid) < Tm:
            lo = mid
        else:
            hi = mid
    upm = 0.5 * (lo + hi)
    pm = rho0 * (C0 + S1 * upm) * upm
    print("independent melt on the strengthless Hugoniot: T = Tmjc = %.0f K at up %.3f m/s, p %.1f GPa" %
          (Tm, upm, pm * 1e-9))
    for r in rows:
        want = 1 if float(r["up_m_s"]) >= upm else 0
        if int(r["melt"]) != want:
            fails.append("melt flag at up %s" % r["up_m_s"])
    rows2, out2 = run(mgd, ["hugoniot", hf, "--strengthless", "--up", "%.6f:%.6f:2" % (upm - 1, upm + 1)])
    flags = [int(r["melt"]) for r in rows2]
    print("mgdriver melt flag at up_m -+ 1 m/s: %s" % flags)
    if flags != [0, 1]:
        fails.append("melt flag across the independent melt point")
    if fails:
        print("FAILED: " + ", ".join(fails))
        return 1
    return 0


def marsh(mgd, src):
    d = tempfile.mkdtemp()
    hf = os.path.join(d, "cu.mat")
    with open(hf, "w") as fh:
        fh.write(JC)
    data = os.path.join(src, "reference", "hugoniot", "copper_marsh1980.csv")
    with open(data) as fh:
        shots = [(float(r["Up_km_s"]) * 1e3, float(r["Us_km_s"]) * 1e3) for r in csv.DictReader(fh)]
    rc = 0
    curves, upc = {}, 0.0
    for mode in ("split", "single"):
        extra = ["--single"] if mode == "single" else []
        rows, out = run(mgd, ["hugoniot", hf, "--up", "200:3000:8", "--data", data] + extra)
        print(mode + ": " + out.strip().replace("\n", "\n  "))
        line = [l for l in out.splitlines() if l.startswith("data ")][0]
        chi2 = float(line.split("chi2 ")[1].split()[0])
        q99 = float(line.split("quantile ")[1].split(")")[0])
        if not chi2 < q99:
            print("FAILED (%s): chi2 %.1f >= the 99 %% quantile %.1f" % (mode, chi2, q99))
            rc = 1
        low, _ = run(mgd, ["hugoniot", hf, "--up", "200:600:9"] + extra)  # the split region, 50 m/s apart
        pts = sorted({(float(r["up_m_s"]), float(r["Us_m_s"])) for r in rows + low})
        curves[mode] = pts
        if mode == "split":
            upc = max(float(r["up_m_s"]) for r in low if r["split"] == "1")

    def model(pts, u):
        j = 1
        while j + 1 < len(pts) and pts[j][0] < u:
            j += 1
        (a, b), (c, e) = pts[j - 1], pts[j]
        return b + (e - b) * (u - a) / (c - a)
    # the data's scatter about their own line over the window
    print("Marsh (1980) copper against the seed copper's Hugoniot (residual = data - model, m/s); split up to %.0f m/s:" % upc)
    print("  %-22s %4s %9s %9s %10s %10s %9s" % ("window (up, m/s)", "n", "rms split", "rms one", "mean split",
                                                 "mean one", "scatter"))
    for lo, hi in ((200.0, upc), (200.0, 3000.0)):
        w = [(u, s) for u, s in shots if lo <= u <= hi]
        n = len(w)
        sx = sum(u for u, _ in w)
        sy = sum(s for _, s in w)
        sxx = sum(u * u for u, _ in w)
        sxy = sum(u * s for u, s in w)
        b = (n * sxy - sx * sy) / (n * sxx - sx * sx)
        a = (sy - b * sx) / n
        scat = math.sqrt(sum((s - a - b * u) ** 2 for u, s in w) / (n - 2))
        stats = []
        for mode in ("split", "single"):
            res = [s - model(curves[mode], u) for u, s in w]
            stats.append((math.sqrt(sum(r * r for r in res) / n), sum(res) / n))
        print("  %-22s %4d %9.2f %9.2f %10.2f %10.2f %9.2f" % ("%.0f - %.0f" % (lo, hi), n, stats[0][0], stats[1][0],
                                                             stats[0][1], stats[1][1], scat))
    return rc


if __name__ == "__main__":
    mgd, src, what = sys.argv[1:4]
    sys.exit({"twowave": twowave, "hydro": hydro, "marsh": marsh}[what](mgd, src))
