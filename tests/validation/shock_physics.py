#!/usr/bin/env python3
"""Shock physics checked against independent expectations (issue 12 item 2).  Python 3 standard library only;
shares no code with mgdriver.  Usage:
    shock_physics.py MGDRIVER SOURCE_DIR hydro   # RH shock, reshock and release isentrope, strengthless copper
    shock_physics.py MGDRIVER SOURCE_DIR marsh   # Us(up) of paths/copper_hugoniot.path against Marsh (1980)
Each prints what it measured and exits 1 when a check fails.

hydro: tests/validation/copper_hydro_reshock_release.path (seed copper with G = 0).  Model (SPEC §3.1-3.3,
§3.6): p = rho0 [f(J) + gamma0 U]; a jump a -> b satisfies U_b - U_a = (p_a + p_b)(J_a - J_b)/(2 rho0)
and (up_b - up_a)^2 = (p_b - p_a)(J_a - J_b)/rho0, Us = up_a + UL J_a with UL = sqrt((p_b - p_a)/(rho0 (J_a - J_b))).
Solved here by bisection on J_b (to round-off).  Temperature: with no strength, dT = -gamma0 T dJ + dq/Cv and
dU = -p dJ/rho0 + dq make T a function of state, T(J, U) = U/Cv + h(J) with h' + gamma0 h = f(J)/Cv,
h(1) = T0 (so the rise's path does not matter); h by Gauss-Legendre quadrature.  Release to sxx = 0:
the isentrope dU/dJ = -f(J) - gamma0 U, U(J) = e^(-gamma0 (J - J2)) [U2 - int_J2^J f(j) e^(gamma0 (j - J2)) dj],
T = T2 e^(-gamma0 (J - J2)), by the same quadrature at every release row's J.  Quadrature error estimated by
halving the panels (printed: <= 1e-9 of each scale).  Tolerances: the jump states 1e-8 of their scale (the
jump is closed to round-off; only the rise's T carries integration error, and T is a state function here);
the release 1e-7 of the scale (mgdriver's default rtol 1e-10 accumulates to about 6e-9 of U over the
release: measured 2.7e-3 J/kg of 4.4e5).  A 1e-3 relative change of gamma0 or S1 moves these states by
more than 1e-5 of their scale.

marsh: chi-square goodness of fit.  s^2 = the data's own residual variance about their least-squares line
(n - 2 degrees of freedom) over the scene's range of up; chi2 = sum (Us_i - Us_model(up_i))^2 / s^2 over
the n shots, with Us_model linear between the scene's shock points.  H0 "the model curve is the mean of
the data" is kept when chi2 < the chi-square(n) 99 % quantile (Wilson-Hilferty).  Also printed, not gated:
the mean residual and its standard error, and the nested-model F statistic of the data's best line
against the model curve (F(2, n - 2) 99 % quantile 4.77 for n = 143)."""
import csv, math, os, subprocess, sys, tempfile

rho0, C0, S1, g0, Cv, T0 = 8960.0, 3933.0, 1.5, 1.99, 385.0, 298.0


def f_cold(J):
    eta = 1.0 - J
    if eta > 0:
        return C0 * C0 * eta * (1 - g0 * eta / 2) / (1 - S1 * eta) ** 2
    return C0 * C0 * eta


def pres(J, U):
    return rho0 * (f_cold(J) + g0 * U)


GL = [(-0.9061798459386640, 0.2369268850561891), (-0.5384693101056831, 0.4786286704993665),
      (0.0, 0.5688888888888889), (0.5384693101056831, 0.4786286704993665), (0.9061798459386640, 0.2369268850561891)]


def quad(fun, a, b, panels):
    """Composite 5-point Gauss-Legendre; the panels do not straddle J = 1 (the EOS's branch point)."""
    if (a - 1.0) * (b - 1.0) < 0:
        return quad(fun, a, 1.0, panels) + quad(fun, 1.0, b, panels)
    h = (b - a) / panels
    s = 0.0
    for k in range(panels):
        c = a + (k + 0.5) * h
        s += sum(w * fun(c + 0.5 * h * x) for x, w in GL)
    return s * 0.5 * h


def h_of_J(J, panels=400):
    return math.exp(-g0 * (J - 1)) * (T0 + quad(lambda j: f_cold(j) * math.exp(g0 * (j - 1)), 1.0, J, panels) / Cv)


def T_state(J, U, panels=400):
    return U / Cv + h_of_J(J, panels)


def jump(a, up_target):
    """Hydrodynamic RH jump from state a = (J, U, p, up) to particle velocity up_target."""
    Ja, Ua, pa, upa = a

    def state(Jb):
        Ub = (Ua + 0.5 * (pa + rho0 * f_cold(Jb)) * (Ja - Jb) / rho0) / (1 - 0.5 * g0 * (Ja - Jb))
        pb = pres(Jb, Ub)
        UL = math.sqrt(max(pb - pa, 0.0) / (rho0 * (Ja - Jb)))
        return Ub, pb, upa + UL * (Ja - Jb), upa + UL * Ja
    lo, hi = Ja * (1 - 0.999 / S1), Ja * (1 - 1e-12)  # up(lo) > target > up(hi)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if state(mid)[2] > up_target:
            lo = mid
        else:
            hi = mid
    Jb = 0.5 * (lo + hi)
    Ub, pb, upb, Us = state(Jb)
    return (Jb, Ub, pb, upb), Us


def run_scene(mgd, path):
    d = tempfile.mkdtemp()
    out = os.path.join(d, "out.csv")
    subprocess.run([mgd, "run", path, "-o", out], check=True, stdout=subprocess.DEVNULL)
    with open(out) as fh:
        return list(csv.DictReader(fh))


def check(name, got, want, tol, fails):
    err = abs(got - want)
    ok = err <= tol
    print("  %-34s got %.12g  independent %.12g  |diff| %.2e  tol %.1e  %s" % (name, got, want, err, tol,
                                                                              "ok" if ok else "FAIL"))
    if not ok:
        fails.append(name)
    return err


def hydro(mgd, src):
    rows = run_scene(mgd, os.path.join(src, "tests", "validation", "copper_hydro_reshock_release.path"))
    fails = []
    shocks = [r for r in rows if r["Us_m_s"] != ""]
    # a repeated time keeps its first row: drop the duplicates of the shock rows
    seen, uniq = set(), []
    for r in shocks:
        if r["t_s"] not in seen:
            seen.add(r["t_s"])
            uniq.append(r)
    shocks = uniq
    assert len(shocks) == 2, "expected two shock rows, got %d" % len(shocks)
    s0 = (1.0, 0.0, 0.0, 0.0)
    s1, Us1 = jump(s0, 500.0)
    s2, Us2 = jump(s1, 1000.0)
    print("independent RH: shock to up 500: J %.15g  p %.10g MPa  Us %.10g m/s;  reshock to up 1000: J %.15g  "
          "p %.10g MPa  Us %.10g m/s" % (s1[0], s1[2] * 1e-6, Us1, s2[0], s2[2] * 1e-6, Us2))
    # principal Hugoniot cross-check (closed form, notes/reference-data.md §5a): Us = C0 + S1 up, U = up^2/2
    assert abs(Us1 - (C0 + S1 * 500.0)) < 1e-9 * Us1 and abs(s1[1] - 500.0 ** 2 / 2) < 1e-9 * s1[1]
    qerr = max(abs(T_state(s[0], s[1], 400) - T_state(s[0], s[1], 200)) for s in (s1, s2))
    print("quadrature error estimate of T(J, U) (400 vs 200 panels): %.1e K" % qerr)
    for r, (s, Us, what) in zip(shocks, ((s1, Us1, "shock"), (s2, Us2, "reshock"))):
        print(what + ":")
        check("J", float(r["J"]), s[0], 1e-10, fails)
        check("p_MPa", float(r["p_MPa"]), s[2] * 1e-6, 1e-8 * s[2] * 1e-6, fails)
        check("-sxx_MPa (= p, no strength)", -float(r["sxx_MPa"]), s[2] * 1e-6, 1e-8 * s[2] * 1e-6, fails)
        check("U_J_kg", float(r["U_J_kg"]), s[1], 1e-8 * s[1], fails)
        check("up_m_s", float(r["up_m_s"]), s[3], 1e-7, fails)
        check("Us_m_s", float(r["Us_m_s"]), Us, 1e-7, fails)
        check("T_K", float(r["T_K"]), T_state(s[0], s[1]), 1e-6 + 10 * qerr, fails)
    # release rows: segment 3 (rows after the reshock's time)
    t2 = float(shocks[1]["t_s"])
    rel = [r for r in rows if float(r["t_s"]) > t2 and r["Us_m_s"] == ""]
    J2, U2, T2 = s2[0], s2[1], T_state(s2[0], s2[1])

    def U_is(J, panels=200):
        return math.exp(-g0 * (J - J2)) * (U2 - quad(lambda j: f_cold(j) * math.exp(g0 * (j - J2)), J2, J, panels))
    e_u = e_p = e_t = e_ts = q_u = 0.0
    for r in rel:
        J = float(r["J"])
        U = U_is(J)
        q_u = max(q_u, abs(U - U_is(J, 100)))
        e_u = max(e_u, abs(float(r["U_J_kg"]) - U))
        e_p = max(e_p, abs(float(r["p_MPa"]) - pres(J, U) * 1e-6))
        e_t = max(e_t, abs(float(r["T_K"]) - T2 * math.exp(-g0 * (J - J2))))
        e_ts = max(e_ts, abs(T2 * math.exp(-g0 * (J - J2)) - T_state(J, U)))  # the two T formulas agree
    last = rel[-1]
    print("release (%d rows, J %.6f -> %.6f): quadrature error estimate of U %.1e J/kg; the isentrope's "
          "T = T2 exp(-gamma0 (J - J2)) and the state function T(J, U) differ by %.1e K" %
          (len(rel), J2, float(last["J"]), q_u, e_ts))
    for name, e, tol in (("release U_J_kg (max over rows)", e_u, 1e-7 * U2 + 10 * q_u),
                         ("release p_MPa (max over rows)", e_p, 1e-7 * s2[2] * 1e-6),
                         ("release T_K (max over rows)", e_t, 1e-7 * T2)):
        ok = e <= tol
        print("  %-34s |diff| %.2e  tol %.1e  %s" % (name, e, tol, "ok" if ok else "FAIL"))
        if not ok:
            fails.append(name)
    check("released sxx_MPa", float(last["sxx_MPa"]), 0.0, 1e-8 * s2[2] * 1e-6, fails)
    if fails:
        print("FAILED: " + ", ".join(fails))
        return 1
    return 0


def chi2_quantile(n, z):  # Wilson-Hilferty
    return n * (1 - 2 / (9 * n) + z * math.sqrt(2 / (9 * n))) ** 3


def marsh(mgd, src):
    rows = run_scene(mgd, os.path.join(src, "paths", "copper_hugoniot.path"))
    pts = sorted({(float(r["up_m_s"]), float(r["Us_m_s"])) for r in rows if r["Us_m_s"] != ""})
    up = [a for a, _ in pts]
    Us = [b for _, b in pts]
    assert len(up) == 6

    def model(u):
        j = 1
        while j + 1 < len(up) and up[j] < u:
            j += 1
        return Us[j - 1] + (Us[j] - Us[j - 1]) * (u - up[j - 1]) / (up[j] - up[j - 1])
    with open(os.path.join(src, "reference", "hugoniot", "copper_marsh1980.csv")) as fh:
        data = [(float(r["Up_km_s"]) * 1e3, float(r["Us_km_s"]) * 1e3) for r in csv.DictReader(fh)]
    d = [(u, s) for u, s in data if up[0] <= u <= up[-1]]
    n = len(d)
    sx = sum(u for u, _ in d)
    sy = sum(s for _, s in d)
    sxx = sum(u * u for u, _ in d)
    sxy = sum(u * s for u, s in d)
    b = (n * sxy - sx * sy) / (n * sxx - sx * sx)
    a = (sy - b * sx) / n
    sse_fit = sum((s - a - b * u) ** 2 for u, s in d)
    s2 = sse_fit / (n - 2)
    res = [s - model(u) for u, s in d]
    sse_model = sum(r * r for r in res)
    chi2 = sse_model / s2
    q99 = chi2_quantile(n, 2.3263)
    q95 = chi2_quantile(n, 1.6449)
    mean = sum(res) / n
    F = ((sse_model - sse_fit) / 2) / s2
    print("Marsh (1980) copper, %d shots with %.0f <= up <= %.0f m/s; data line Us = %.1f + %.4f up, scatter s = "
          "%.2f m/s (n - 2 dof)" % (n, up[0], up[-1], a, b, math.sqrt(s2)))
    print("model (paths/copper_hugoniot.path) Us at up = %s: %s" % (
        ", ".join("%.0f" % u for u in up), ", ".join("%.1f" % s for s in Us)))
    print("residual rms %.2f m/s; chi2 = %.1f with %d dof: 95 %% quantile %.1f, 99 %% quantile %.1f" %
          (math.sqrt(sse_model / n), chi2, n, q95, q99))
    print("not gated: mean residual (data - model) %.1f +- %.1f m/s (1 sigma); F(2, %d) of the data line against "
          "the model = %.1f (99 %% quantile about 4.77)" % (mean, math.sqrt(s2 / n), n - 2, F))
    if not chi2 < q99:
        print("FAILED: chi2 %.1f >= the 99 %% quantile %.1f: the model curve is outside the data scatter" % (chi2, q99))
        return 1
    return 0


if __name__ == "__main__":
    mgd, src, what = sys.argv[1:4]
    sys.exit({"hydro": hydro, "marsh": marsh}[what](mgd, src))
