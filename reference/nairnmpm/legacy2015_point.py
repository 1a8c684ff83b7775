#!/usr/bin/python3
"""The single-point update of NairnMPM 262e8c33 (2015) for MGEOSMaterial (its MGSCGLMaterial), transcribed
from the reading of its source (README.md here): an independent check of nairnCompat, sharing no code
with mgdriver or NairnMPM.

Per MPM step (USAVG, dt): two passes of dt/2, both with the grid velocity gradient L(t_n) of the step
start; per pass dF = I + L h + (L h)^2/2, F = dF (I + eps_e) (the 2015 F leaves the plastic strain out),
MG pressure P = J (K x + gamma0 e) with e the work so far, hypoelastic trial tau'/rho0 += 2G dev(Delta F),
yield on ||tau'|| against sqrt(2/3) K(alpha, rate 0) (JC: rate factor floored at 0.5), the safe Newton
of HardeningLawBase::SolveForLambdaBracketed (or Linear's closed form), dissipation
lambda tau':n - lambda sqrt(2/3) (K(alpha1) - K(0)); T: JC at the step-start T, thermoelastic
-gamma0 T J delV, and the heat of both the previous step's second pass and this step's first pass added
between the passes (the archive's T). Archived Cauchy stress = rho0/det(I + eps_e) (tau'/rho0 - P I).

Usage: legacy2015_point.py CASE   (CASE: copper_1e3, pmma_1e3, copper_1e5, copper_unload_1e4,
pmma_nonlinear_unload_1e4): prints max |this - 2015 archive| / range per column.
"""
import math, sys, csv
import numpy as np

R23 = math.sqrt(2/3)

class JC:
    def __init__(s, rho, A, B, n, C, ep0, Tm, m, Tref):
        s.yld = A*1e6/rho; s.B = B*1e6/rho; s.n = n; s.C = C; s.ep0 = ep0; s.Tm = Tm; s.m = m; s.Tref = Tref
        s.edotMin = math.exp(-0.5/C) if C != 0 else 1e-20
        s.eminTerm = 1 + C*math.log(s.edotMin)
        s.closed = False
    def props(s, T):
        h = (T - s.Tref)/(s.Tm - s.Tref)
        s.h = h
        s.Tt = 0. if h > 1 else (1 - h**s.m if h > 0 else 1.)
    def K(s, alp, dal, dt):
        if s.h >= 1: return 0.
        t1 = s.yld + s.B*alp**s.n
        ep = dal/(dt*s.ep0)
        t2 = 1 + s.C*math.log(ep) if ep > s.edotMin else s.eminTerm
        return t1*t2*s.Tt
    def Kp(s, alp, dal, dt):
        if s.h >= 1: return 0.
        ep = dal/(dt*s.ep0)
        if ep > s.edotMin:
            t1 = s.yld + s.B*alp**s.n; t2 = 1 + s.C*math.log(ep)
            return 2/3*s.Tt*(s.B*s.n*alp**(s.n-1)*t2 + s.C*t1/dal)
        return 2/3*s.Tt*s.B*s.n*alp**(s.n-1)*s.eminTerm
    def Kinc(s, alp, dal, dt):
        if s.h >= 1: return 0.
        ep = dal/(dt*s.ep0)
        t2 = 1 + s.C*math.log(ep) if ep > s.edotMin else s.eminTerm
        return s.B*alp**s.n*t2*s.Tt

class Nonlin:
    """yield (1 + Khard alpha)^nhard (NonlinearHardening), safe Newton as JC."""
    closed = False
    def __init__(s, rho, y, Kh, nh):
        s.yld = y*1e6/rho; s.b = Kh; s.n = nh
    def props(s, T): pass
    def K(s, alp, dal, dt): return s.yld*(1 + s.b*alp)**s.n
    def Kp(s, alp, dal, dt): return 2/3*s.yld*s.b*s.n*(1 + s.b*alp)**(s.n - 1)
    def Kinc(s, alp, dal, dt): return s.K(alp, dal, dt) - s.yld

class Lin:
    closed = True
    def __init__(s, rho, y, Ep):
        s.yld = y*1e6/rho; s.Ep = Ep*1e6/rho
    def props(s, T): pass
    def K(s, alp, dal, dt): return s.yld + s.Ep*alp
    def Kinc(s, alp, dal, dt): return s.Ep*alp

def lam_bracketed(law, strial, G, a0, dt):
    xl = (strial/(2*G))/R23; xh = 0.
    if xh > xl: return xh
    lam = 0.5*(xl+xh); dxold = abs(xh-xl); dx = dxold; step = 1
    while True:
        alp = a0 + R23*lam; dal = R23*lam
        g = strial - 2*G*lam - R23*law.K(alp, dal, dt)
        slope = -2*G - law.Kp(alp, dal, dt)
        if ((lam-xh)*slope-g)*((lam-xl)*slope-g) >= 0 or abs(2*g) > abs(dxold*slope):
            dxold = dx; dx = 0.5*(xh-xl); lam = xl+dx
            if xl == lam: break
        else:
            dxold = dx; dx = g/slope; tmp = lam; lam -= dx
            if tmp == lam: break
        if step > 20 or abs(dx/lam) < 1e-4: break
        step += 1
        if g < 0: xl = lam
        else: xh = lam
    return lam

def run(mat, Lfun, dt, nsteps, every=1, out=None):
    rho = mat['rho']*1000.
    C0sq = mat['C0']**2; g0 = mat['gamma0']; S1 = mat['S1']; G = mat['G']*1e6/rho; Cv = mat['Cv']
    law = mat['law']
    ep = np.zeros((3,3)); sp = np.zeros((3,3)); P = 0.; work = 0.; plast = 0.
    T = 298.; Tprev = 298.; alpha = 0.; disp = 0.
    rows = []
    def record(k):
        Je = np.linalg.det(np.eye(3)+ep)
        sig = rho/Je*(sp - P*np.eye(3))*1e-6
        p = -np.trace(sig)/3; d = sig + p*np.eye(3)
        seq = math.sqrt(1.5*np.sum(d*d))
        rows.append(dict(step=k, t_s=k*dt, sxx_MPa=sig[0,0], syy_MPa=sig[1,1], p_MPa=p, seq_MPa=seq, T_K=T,
                         alpha=alpha, exx=ep[0,0], eyy=ep[1,1], work_J_per_kg=work, plastic_energy_J_per_kg=plast))
    record(0)
    for k in range(nsteps):
        t0 = k*dt
        for ps, tL in ((0, t0), (1, t0)):
            h = dt/2
            # props (JC temperature from pPreviousTemperature before the update)
            law.props(Tprev)
            # UpdateStrain: res.dT, pPrev = pT
            Tprev = T
            du = Lfun(tL)*h
            dF = np.eye(3) + du + du@du/2
            pF = np.eye(3) + ep   # elastic-only F (uniaxial: no rotation)
            F = dF@pF
            du = F - pF
            detdF = np.linalg.det(dF); delV = 1 - 1/detdF; J = np.linalg.det(F)
            delVlow = np.trace(du)
            x = 1 - J
            Kred = C0sq*(1 - 0.5*g0*x)/(1 - S1*x)**2 if x > 0 else C0sq
            e = work
            P0 = P; P = J*(Kred*x + g0*e)
            dTq0 = -g0*Tprev*J*delV
            work += -0.5*(P0+P)*delV
            disp += Cv*dTq0
            delV = delVlow
            de = 0.5*(du + du.T)
            dsig = 2*G*(de - delV/3*np.eye(3))
            st0 = sp.copy()
            stk = sp + dsig
            strial = math.sqrt(np.sum(stk*stk))
            ftrial = strial - R23*law.K(alpha, 0., h)
            # engineering work: sum over ij of 0.5(st0+sp)_ij*du_sym_ij*(1 or 2) == full double contraction with de
            if ftrial < 0:
                ep += de; sp = stk
                work += 0.5*np.sum((st0+sp)*de)
            else:
                if law.closed:
                    lam = (strial - R23*law.K(alpha, 0, h))/(2*(G + law.Ep/3))
                else:
                    lam = lam_bracketed(law, strial, G, alpha, h)
                n = stk/strial
                dep = lam*n
                ep += de - dep
                sp = stk - 2*G*dep
                work += 0.5*np.sum((st0+sp)*de)
                dal = R23*lam; anew = alpha + dal
                pe = lam*np.sum(sp*n)
                q = lam*R23*law.Kinc(anew, dal, h)
                disp += pe - q; plast += pe - q
                alpha = anew
            if ps == 0:
                T += disp/Cv; disp = 0.
        if (k+1) % every == 0: record(k+1)
    return rows

COPPER = dict(rho=8.96, G=48000, C0=3933, S1=1.5, gamma0=1.99, Cv=385)
PMMA = dict(rho=1.18, G=1075, C0=2300, S1=1.82, gamma0=1.82, Cv=1466)

def compare(rows, ref, cols=("p_MPa","seq_MPa","sxx_MPa","T_K","alpha","work_J_per_kg")):
    byk = {r['step']: r for r in rows}
    rr = list(csv.DictReader(open(ref)))
    for c in cols:
        v = [float(r[c]) for r in rr]
        rng = max(v) - min(v)
        worst = max((abs(byk[int(r['step'])][c] - float(r[c])), int(r['step'])) for r in rr if int(r['step']) in byk)
        print(f"{c:14s} max|d|/range {worst[0]/rng:.2e} at step {worst[1]}")


def Lkink(r, tk, Fmin):
    """F11 = 1 - r t to Fmin at tk, then Fmin + r (t - tk); the step starting at tk unloads."""
    def L(t):
        if t < tk - 5e-9: return np.diag([-r/(1-r*t), 0, 0])
        return np.diag([r/(Fmin + r*(t-tk)), 0, 0])
    return L

def ramp(r):
    return lambda t: np.diag([-r/(1-r*t), 0, 0])

if __name__ == "__main__":
    import os
    here = os.path.dirname(os.path.abspath(__file__))
    cu = lambda: dict(COPPER, law=JC(8960, 90, 292, 0.31, 0.025, 1, 1356, 1.09, 298))
    cases = {
        "copper_1e3": (cu, ramp(1e3), 10001, "copper_uniaxial_strain_dt1e-8"),
        "pmma_1e3": (lambda: dict(PMMA, law=Lin(1180, 40, 1500)), ramp(1e3), 10001, "pmma_uniaxial_strain_dt1e-8"),
        "copper_1e5": (cu, ramp(1e5), 101, "copper_uniaxial_strain_1e5_dt1e-8"),
        "copper_unload_1e4": (cu, Lkink(1e4, 1e-5, 0.9), 1201, "copper_unload_1e4_dt1e-8"),
        "pmma_nonlinear_unload_1e4": (lambda: dict(PMMA, law=Nonlin(1180, 40, 190, 0.3)), Lkink(1e4, 1e-5, 0.9), 1501,
                                      "pmma_nonlinear_unload_1e4_dt1e-8"),
    }
    if len(sys.argv) != 2 or sys.argv[1] not in cases:
        raise SystemExit(__doc__)
    mat, L, n, ref = cases[sys.argv[1]]
    rows = run(mat(), L, 1e-8, n)
    compare(rows, os.path.join(here, f"nairnmpm_legacy_262e8c33_{ref}.csv"))
