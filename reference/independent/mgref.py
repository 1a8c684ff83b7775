#!/usr/bin/env python3
"""mgref: an independent single-point solver for the MGEOS / HEMGEOS model of SPEC.md section 3.

Written for issue 12 from SPEC.md and the formulas it cites (copied, with their sources, into
reference/independent/README.md); it shares no code with the library (include/mgd, src/): plain Python 3
standard library, its own tensors, EOS, hardening laws, return maps, kinematics, time stepping,
Rankine-Hugoniot solver and convergence check.

Method (deliberately unlike the library's default, which integrates the continuous equations with CVODE):
  * fixed steps, fully implicit (backward-Euler) update of every state at the step end: stress deviator
    (hypoelastic: Hughes-Winget rotation of s, then the elastic predictor 2 G dev(D) dt and a radial
    return; hyperelastic: Simo & Hughes, Computational Inelasticity (1998) Box 9.1: trial
    Be = fbar Be_n fbar^T, radial return of dev Be with mubar = G tr(Be)/3, det Be = 1 restored),
    energy, temperature and dissipation, iterated to a fixed point at each step;
  * the plastic increment solved on the flow stress at the step's rate d(alpha)/dt, to 1e-15;
  * mixed (stress) control solved by Newton on the free F components at every step end;
  * Richardson extrapolation over three step counts N, 2N, 4N (the scheme is first order): the
    reference is 2 y(4N) - y(2N) and its error estimate |(2 y(4N) - y(2N)) - (2 y(2N) - y(N))|.
Units inside: SI (Pa, J/kg, K, s)."""
import math

# ----------------------------------------------------------------------------------------------------
# 3x3 tensors as tuples of 3 rows
I3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
Z3 = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


def mm(A, B):
    return tuple(tuple(A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j] for j in range(3)) for i in range(3))


def tp(A):
    return tuple(tuple(A[j][i] for j in range(3)) for i in range(3))


def add(A, B, b=1.0):
    return tuple(tuple(A[i][j] + b * B[i][j] for j in range(3)) for i in range(3))


def scal(a, A):
    return tuple(tuple(a * A[i][j] for j in range(3)) for i in range(3))


def tr(A):
    return A[0][0] + A[1][1] + A[2][2]


def dev(A):
    m = tr(A) / 3.0
    return tuple(tuple(A[i][j] - (m if i == j else 0.0) for j in range(3)) for i in range(3))


def ddot(A, B):
    return sum(A[i][j] * B[i][j] for i in range(3) for j in range(3))


def det(A):
    return (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0])
            + A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]))


def inv(A):
    d = det(A)
    c = ((A[1][1] * A[2][2] - A[1][2] * A[2][1], A[0][2] * A[2][1] - A[0][1] * A[2][2], A[0][1] * A[1][2] - A[0][2] * A[1][1]),
         (A[1][2] * A[2][0] - A[1][0] * A[2][2], A[0][0] * A[2][2] - A[0][2] * A[2][0], A[0][2] * A[1][0] - A[0][0] * A[1][2]),
         (A[1][0] * A[2][1] - A[1][1] * A[2][0], A[0][1] * A[2][0] - A[0][0] * A[2][1], A[0][0] * A[1][1] - A[0][1] * A[1][0]))
    return scal(1.0 / d, c)


def sym(A):
    return tuple(tuple(0.5 * (A[i][j] + A[j][i]) for j in range(3)) for i in range(3))


def skw(A):
    return tuple(tuple(0.5 * (A[i][j] - A[j][i]) for j in range(3)) for i in range(3))


def von_mises(s):
    return math.sqrt(1.5 * ddot(s, s))


def rot_z(angle):
    c, s = math.cos(angle), math.sin(angle)
    return ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0))


# ----------------------------------------------------------------------------------------------------
# root finding: Illinois regula falsi on a bracket [a, b] with f(a) > 0 > f(b) (or any sign change)
def root(f, a, b, fa=None, fb=None, xtol=0.0, rtol=4e-16, maxit=200):
    fa = f(a) if fa is None else fa
    fb = f(b) if fb is None else fb
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if (fa > 0) == (fb > 0):
        raise ValueError("root: no sign change on [%g, %g]: %g %g" % (a, b, fa, fb))
    side = 0
    for _ in range(maxit):
        x = (a * fb - b * fa) / (fb - fa)
        if not (min(a, b) < x < max(a, b)):
            x = 0.5 * (a + b)
        fx = f(x)
        if fx == 0.0 or abs(b - a) <= xtol + rtol * max(abs(a), abs(b)):
            return x
        if (fx > 0) == (fa > 0):
            a, fa = x, fx
            if side == -1:
                fb *= 0.5
            side = -1
        else:
            b, fb = x, fx
            if side == 1:
                fa *= 0.5
            side = 1
    return x


# ----------------------------------------------------------------------------------------------------
# Material (SPEC §1-§3, units converted here: MPa -> Pa, g/cm^3 -> kg/m^3)
BOLTZMANN_EV = 8.617333262e-5  # eV/K, CODATA 2018


class Material:
    def __init__(self, rho, C0, S1, gamma0, G, Cv, law=None, hyper=False, **k):
        self.rho0 = rho * 1000.0
        self.C0, self.S1, self.S2, self.S3 = C0, S1, k.get("S2", 0.0), k.get("S3", 0.0)
        self.g0 = gamma0
        self.G0 = G * 1e6
        self.Cv = Cv
        self.law = law
        self.hyper = hyper
        self.k = k
        self.Tref = None

    # SPEC §3.1: Cauchy pressure p = rho0 [f(eta) + gamma0 U]
    def cold(self, J):
        eta = 1.0 - J
        if eta > 0.0:
            d = 1.0 - self.S1 * eta - self.S2 * eta ** 2 - self.S3 * eta ** 3
            return self.C0 ** 2 * eta * (1.0 - self.g0 * eta / 2.0) / d ** 2
        return self.C0 ** 2 * eta

    def pressure(self, J, U):
        return self.rho0 * (self.cold(J) + self.g0 * U)

    # shear-modulus ratio G/G0 (SCGL/SL: Steinberg-Cochran-Guinan, README "The laws": p is the Cauchy
    # pressure, 1 + (G'p/G0) p J^(1/3) + (G'T/G0)(T - Tref), floored at 0); 1 for the other laws
    def gratio(self, p, T, J):
        if self.law in ("SCGL", "SL"):
            k = self.k
            return max(0.0, 1.0 + k["GPpG0"] * 1e-6 * p * J ** (1.0 / 3.0) + k["GTpG0"] * (T - self.Tref))
        return 1.0

    def athermal(self, a):  # SCGL/SL athermal part (Pa), before the G/G0 factor
        k = self.k
        return min(k["yield"] * 1e6 * (1.0 + k["betahard"] * a) ** k["nhard"], k["yieldMax"] * 1e6)

    def sl_YT(self, rate, T):
        """Steinberg-Lund thermal part Y_T (Pa): the inverse of rate(Y) = [exp(2Uk/kT (1 - Y/YP)^2)/C1 + C2/Y]^-1
        on [YP/1e5, YP] (notes §3.6; Steinberg & Lund, J. Appl. Phys. 65, 1528 (1989))."""
        k = self.k
        YP = k["YP"]  # MPa
        c = 2.0 * k["Uk"] / (BOLTZMANN_EV * T)

        def lnrate(Y):
            return -math.log(math.exp(c * (1.0 - Y / YP) ** 2) / k["C1SL"] + k["C2SL"] / Y)
        Ymin = YP * 1e-5
        if rate <= 0.0:
            return Ymin * 1e6
        lr = math.log(rate)
        lo, hi = lnrate(Ymin) - lr, lnrate(YP) - lr
        if lo >= 0.0:
            return Ymin * 1e6
        if hi <= 0.0:
            return YP * 1e6
        return root(lambda Y: lnrate(Y) - lr, YP, Ymin, hi, lo) * 1e6

    def flow(self, a, rate, T, p, J):
        """sigma_y (Pa) at plastic strain a, plastic rate `rate` (1/s), T, Cauchy p, J (SPEC §3.5, notes §3)."""
        k, law = self.k, self.law
        if law == "Linear":
            return (k["yield"] + k["Ep"] * a) * 1e6
        if law == "Nonlinear":
            return k["yield"] * 1e6 * (1.0 + k["Khard"] * a) ** k["nhard"]
        if law == "Nonlinear2":
            return k["yield"] * 1e6 * (1.0 + k["Khard"] * a ** k["nhard"])
        if law == "JohnsonCook":
            Ts = (T - self.Tref) / (k["Tmjc"] - self.Tref)
            if Ts >= 1.0:
                return 0.0
            theta = 1.0 - Ts ** k["mjc"] if Ts > 0.0 else 1.0
            r = rate / k["ep0jc"]
            R = 1.0 + k["Cjc"] * math.log(r) if r > 1.0 else 1.0
            return (k["Ajc"] + k["Bjc"] * a ** k["njc"]) * 1e6 * R * theta
        if law == "SCGL":
            return self.athermal(a) * self.gratio(p, T, J)
        if law == "SL":
            return (self.athermal(a) + self.sl_YT(rate, T)) * self.gratio(p, T, J)
        raise ValueError(law)


# ----------------------------------------------------------------------------------------------------
class State:
    __slots__ = ("t", "F", "s", "Be", "U", "T", "alpha", "phi", "q", "up", "Us")

    def __init__(self, T0):
        self.t, self.F, self.s, self.Be = 0.0, I3, Z3, I3
        self.U, self.T, self.alpha, self.phi, self.q = 0.0, T0, 0.0, 0.0, 0.0
        self.up, self.Us = 0.0, None

    def copy(self):
        n = State(self.T)
        for a in State.__slots__:
            setattr(n, a, getattr(self, a))
        return n


def step(m, st, F1, dt, U_of_J=None):
    """One implicit step from state st to deformation gradient F1 over dt.  U_of_J: when given (a shock's
    rise on its Rayleigh line), U at the step end is prescribed as U_of_J(J1) and the difference from the
    mechanical work enters as heat."""
    F0 = st.F
    J0, J1 = det(F0), det(F1)
    dJ = J1 - J0
    Ldt = mm(add(F1, F0, -1.0), inv(scal(0.5, add(F0, F1))))  # L dt at the midpoint configuration
    Ddt = sym(Ldt)
    dDdt = dev(Ddt)
    rho0, g0, Cv = m.rho0, m.g0, m.Cv
    if m.hyper:
        f = mm(F1, inv(F0))
        fb = scal(det(f) ** (-1.0 / 3.0), f)
        Btr = mm(mm(fb, st.Be), tp(fb))
    else:
        Wdt = skw(Ldt)
        Q = mm(inv(add(I3, Wdt, -0.5)), add(I3, Wdt, 0.5))  # Hughes-Winget: exactly orthogonal
        s_rot = mm(mm(Q, st.s), tp(Q))
    U, T = st.U, st.T
    Texp = st.T * math.exp(-g0 * dJ)  # thermoelastic part: dT = -gamma0 T dJ, exact over the step
    for it in range(60):
        p = m.pressure(J1, U)
        G = m.G0 * m.gratio(p, T, J1)
        if m.hyper:
            s_tr = scal(G / J1, dev(Btr))
            Gr = G * tr(Btr) / 3.0 / J1  # mubar/J: the return's modulus on the Cauchy level
        else:
            s_tr = add(s_rot, dDdt, 2.0 * G)
            Gr = G
        qtr = von_mises(s_tr)
        da = 0.0
        if m.law is not None and G > 0.0 and qtr > m.flow(st.alpha, 0.0, T, p, J1):
            g = lambda x: qtr - 3.0 * Gr * x - m.flow(st.alpha + x, x / dt, T, p, J1)
            hi = qtr / (3.0 * Gr)
            da = root(g, 0.0, hi, None, g(hi) if m.flow(st.alpha + hi, hi / dt, T, p, J1) > 0 else -1e-300)
        s1 = scal(1.0 - 3.0 * Gr * da / qtr, s_tr) if da > 0.0 else s_tr
        wdev = J1 * ddot(s1, Ddt) / rho0
        if U_of_J is None:
            U1 = (st.U + wdev - m.cold(J1) * dJ) / (1.0 + g0 * dJ)  # U1 = U0 + wdev - (p1/rho0) dJ
            heat = 0.0
        else:
            U1 = U_of_J(J1)
            heat = U1 - st.U - (wdev - m.pressure(J1, U1) / rho0 * dJ)
        p1 = m.pressure(J1, U1)
        dphi = J1 / rho0 * m.flow(0.0, da / dt, T, p1, J1) * da if da > 0.0 else 0.0
        T1 = Texp + (dphi + heat) / Cv
        if abs(U1 - U) <= 1e-15 * (abs(U1) + m.C0 ** 2 * 1e-6) and abs(T1 - T) <= 1e-14 * T1:
            U, T = U1, T1
            break
        U, T = U1, T1
    else:
        raise RuntimeError("step fixed point did not converge")
    n = st.copy()
    n.t = st.t + dt
    n.F, n.U, n.T = F1, U, T
    n.alpha, n.phi, n.q = st.alpha + da, st.phi + dphi, st.q + heat
    n.s = s1
    if m.hyper:  # dev Be = J s/G after the return, det Be = 1 (Simo & Miehe's correction)
        b = scal(J1 / G, s1) if G > 0 else dev(Btr)
        ie = root(lambda x: det(add(b, I3, x)) - 1.0, 0.5, 2.0)
        n.Be = add(b, I3, ie)
    return n


def sigma(m, st):
    p = m.pressure(det(st.F), st.U)
    return add(st.s, I3, -p), p


# ----------------------------------------------------------------------------------------------------
# Path segments.  A scene is a list of segments, each a dict:
#   {"kind": "ramp", "dur": d, "F": {(i,j): value}, "sig": {(i,j): target MPa}}  (stress targets reached
#        linearly in time from their current values; the matching F component is free)
#   {"kind": "hold", "dur": d}
#   {"kind": "shock_up", "up": value m/s, "rise": r}
#   {"kind": "reset", "dur": d}
# plus the path's rotation rate about z (rad/s) and initial temperature.
STRESS_TO_F = {(0, 0): (0, 0), (1, 1): (1, 1), (2, 2): (2, 2), (1, 2): (1, 2), (0, 2): (0, 2), (0, 1): (0, 1)}


def ramp_steps(m, st, seg, t_seg0, times, omega, out):
    """Integrate a ramp/hold segment from state st, stopping at every time in `times` (increasing, the
    last is the segment end); append copies of the states at those times to out."""
    Fp0 = mm(tp(rot_z(omega * st.t)), st.F)  # the path-frame F at the segment start
    d = seg.get("dur")
    targets = seg.get("F", {})
    sig0 = None
    free = [STRESS_TO_F[c] for c in seg.get("sig", {})]
    if free:
        assert omega == 0.0, "mixed control with rotation is not needed by the shipped scenes"
        sg, _ = sigma(m, st)
        sig0 = {c: sg[c[0]][c[1]] for c in seg["sig"]}
    prev_free = [Fp0[c[0]][c[1]] for c in free]
    prev2 = None

    def Fpath(t, freevals):
        w = (t - t_seg0) / d
        F = [list(r) for r in Fp0]
        for (i, j), v in targets.items():
            F[i][j] = Fp0[i][j] + w * (v - Fp0[i][j])
        for (i, j), v in zip(free, freevals):
            F[i][j] = v
        return tuple(tuple(r) for r in F)

    for t1 in times:
        dt = t1 - st.t
        R = rot_z(omega * t1)
        if not free:
            st = step(m, st, mm(R, Fpath(t1, [])), dt)
        else:
            w = (t1 - t_seg0) / d
            goal = [sig0[c] + w * (seg["sig"][c] * 1e6 - sig0[c]) for c in seg["sig"]]
            x = [2 * a - b for a, b in zip(prev_free, prev2)] if prev2 else list(prev_free)

            def resid(xv):
                n = step(m, st, Fpath(t1, xv), dt)
                sg, _ = sigma(m, n)
                return [sg[c[0]][c[1]] - gl for c, gl in zip(seg["sig"], goal)], n
            r, n = resid(x)
            scale = m.rho0 * m.C0 ** 2
            for it in range(50):
                if max(abs(v) for v in r) <= 1e-14 * scale:
                    break
                h = 1e-7 * max(abs(dt * 1e4), 1e-9)
                Jm = []
                for j in range(len(x)):
                    xe = list(x)
                    xe[j] += h
                    re, _ = resid(xe)
                    Jm.append([(re[i] - r[i]) / h for i in range(len(x))])  # column j
                dx = solve_small([[Jm[j][i] for j in range(len(x))] for i in range(len(x))], [-v for v in r])
                x = [a + b for a, b in zip(x, dx)]
                r, n = resid(x)
            else:
                raise RuntimeError("mixed control did not converge at t = %g" % t1)
            prev2, prev_free = prev_free, x
            st = n
        st.t = t1
        out.append(st)
    return st


def solve_small(A, b):
    n = len(b)
    M = [list(A[i]) + [b[i]] for i in range(n)]
    for c in range(n):
        piv = max(range(c, n), key=lambda r: abs(M[r][c]))
        M[c], M[piv] = M[piv], M[c]
        for r in range(c + 1, n):
            f = M[r][c] / M[c][c]
            for k in range(c, n + 1):
                M[r][k] -= f * M[c][k]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (M[r][n] - sum(M[r][k] * x[k] for k in range(r + 1, n))) / M[r][r]
    return x


# ----------------------------------------------------------------------------------------------------
# Rankine-Hugoniot jump in uniaxial strain along x (SPEC §3.6): the end state (J1, U1, s1, alpha1, T1)
# satisfies U1 - U0 = (sigL0 + sigL1)(J0 - J1)/(2 rho0) with sigL = -sxx; the deviator comes from driving
# the point along the Rayleigh line sigL(J) = sigL0 + (sigL1 - sigL0)(J0 - J)/(J0 - J1) over the rise
# (F11 linear in time), with U on that line.  Mass and momentum: Lagrangian speed
# UL = sqrt((sigL1 - sigL0)/(rho0 (J0 - J1))), up = up0 + UL (J0 - J1), Us = up0 + UL J0.
def rise(m, st0, J1, sigL1, dur, nsteps):
    J0 = det(st0.F)
    sg0, _ = sigma(m, st0)
    sigL0 = -sg0[0][0]

    def U_of_J(J):
        c = J0 - J
        return st0.U + (sigL0 * c + 0.5 * (sigL1 - sigL0) * c * c / (J0 - J1)) / m.rho0
    st = st0
    for j in range(1, nsteps + 1):
        Jb = J0 - (J0 - J1) * j / nsteps
        F = [list(r) for r in st0.F]
        F[0][0] = st0.F[0][0] * Jb / J0
        st = step(m, st, tuple(tuple(r) for r in F), dur / nsteps, U_of_J)
    return st


def jump_to_J(m, st0, J1, dur, nsteps, guess=None):
    """The end state of the jump from st0 to J1: sigL1 solved so that sigL(end) = sigL1 (secant)."""
    J0 = det(st0.F)
    sg0, _ = sigma(m, st0)
    sigL0 = -sg0[0][0]

    def g(x):
        e = rise(m, st0, J1, x, dur, nsteps)
        sg, _ = sigma(m, e)
        return -sg[0][0] - x, e
    if guess is None:  # hydrodynamic Hugoniot estimate from the state ahead
        guess = sigL0 + m.rho0 * m.C0 ** 2 * (1 - J1 / J0) / (1 - m.S1 * (1 - J1 / J0)) ** 2
    xa = guess
    ga, e = g(xa)
    xb = xa + ga
    for it in range(60):
        gb, e = g(xb)
        if abs(gb) <= 1e-13 * abs(xb):
            break
        xa, ga, xb = xb, gb, xb - gb * (xb - xa) / (gb - ga)
    else:
        raise RuntimeError("Rayleigh-line iteration did not converge")
    UL = math.sqrt((xb - sigL0) / (m.rho0 * (J0 - J1)))
    e.up = st0.up + UL * (J0 - J1)
    e.Us = st0.up + UL * J0
    return e, xb


def shock_up(m, st0, up_target, dur, nsteps):
    """The jump from st0 to particle velocity up_target: J1 by the secant method on up(J1)."""
    J0 = det(st0.F)
    dup = up_target - st0.up
    eta = dup / (m.C0 + m.S1 * dup)
    cache = {}

    def f(J):
        e, sl = jump_to_J(m, st0, J, dur, nsteps, cache.get("sl"))
        cache["sl"] = sl
        return e.up - up_target, e
    Ja = J0 * (1 - eta)
    fa, e = f(Ja)
    Jb = Ja * (1 - 1e-3 * (1 if fa < 0 else -1))
    for it in range(60):
        fb, e = f(Jb)
        if abs(fb) <= 1e-13 * up_target:
            break
        Ja, fa, Jb = Jb, fb, Jb - fb * (Jb - Ja) / (fb - fa)
    else:
        raise RuntimeError("shock: J1 search did not converge")
    return e


# ----------------------------------------------------------------------------------------------------
def run(m, T0, segments, row_times, omega=0.0, h=None, refine=1):
    """Run the path; return the states at row_times (plus each shock's end state, flagged by Us).
    h: base step (s) per segment kind: {"ramp": h, "rise_steps": n}; refine multiplies the step counts."""
    m.Tref = T0
    st = State(T0)
    rows = []
    t = 0.0
    if row_times and row_times[0] == 0.0:
        rows.append(st.copy())
    after_shock = False
    for seg in segments:
        if seg["kind"] == "shock_up":
            e = shock_up(m, st, seg["up"], seg["rise"], h["rise_steps"] * refine)
            e.t = t + seg["rise"]
            t = e.t
            st = e
            rows.append(st.copy())
            st.Us = None
            after_shock = True
            continue
        if seg["kind"] == "reset":
            st = State(T0)
            st.t = t
        t_end = t + seg["dur"]
        inner = [x for x in row_times if t < x < t_end * (1 - 1e-14)]
        marks = inner + [t_end]
        stops = []
        a = t
        for b in marks:  # steps of at most h within each interval between rows
            n = max(1, int(math.ceil((b - a) / h["ramp"] - 1e-9))) * refine
            if after_shock:  # the viscoplastic relaxation at a release's start: finer steps
                n *= 100 if a - t < 0.01 * seg["dur"] else 20 if a - t < 0.1 * seg["dur"] else 1
            stops += [a + (b - a) * k / n for k in range(1, n)] + [b]
            a = b
        out = []
        st = ramp_steps(m, st, seg, t, stops, omega, out)
        by_time = {s.t: s for s in out}
        rows += [by_time[x].copy() for x in inner]
        if any(abs(t_end - x) <= 1e-12 * t_end for x in row_times):
            rows.append(out[-1].copy())
        t = t_end
        after_shock = False
    return rows


COLUMNS = ["t_s", "F11", "F12", "F13", "F21", "F22", "F23", "F31", "F32", "F33", "J", "sxx_MPa", "syy_MPa",
           "szz_MPa", "syz_MPa", "sxz_MPa", "sxy_MPa", "p_MPa", "seq_MPa", "U_J_kg", "T_K", "alpha", "phi_J_kg"]


def row_values(m, st):
    sg, p = sigma(m, st)
    F = st.F
    v = [st.t] + [F[i][j] for i in range(3) for j in range(3)] + [det(F)]
    v += [sg[0][0] * 1e-6, sg[1][1] * 1e-6, sg[2][2] * 1e-6, sg[1][2] * 1e-6, sg[0][2] * 1e-6, sg[0][1] * 1e-6]
    v += [p * 1e-6, von_mises(st.s) * 1e-6, st.U, st.T, st.alpha, st.phi]
    return v
