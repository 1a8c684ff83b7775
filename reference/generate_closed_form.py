#!/usr/bin/env python3
"""Closed-form reference curves for the seed copper and PMMA (independent of mgdriver's code: plain Python,
formulas from notes/reference-data.md §5 and the sources cited on each function).  Run from the repository root:
    python3 reference/generate_closed_form.py
Writes reference/closed_form/*.csv (columns named like mgdriver's CSV)."""
import math, os

rho0, C0, S1, g0, Cv, T0 = 8960.0, 3933.0, 1.5, 1.99, 385.0, 298.0
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "closed_form")


def write(name, cols, rows):
    with open(os.path.join(OUT, name), "w") as f:
        f.write(",".join(cols) + "\n")
        for r in rows:
            f.write(",".join("%.17g" % v for v in r) + "\n")


def PH(eta):  # Hugoniot pressure of the linear Us-up fit, §5a
    return rho0 * C0 * C0 * eta / (1.0 - S1 * eta) ** 2


def p_seed(eta, U):  # seed EOS, SPEC §3.1
    if eta > 0:
        return rho0 * (C0 * C0 * eta * (1 - g0 * eta / 2) / (1 - S1 * eta) ** 2 + g0 * U)
    return rho0 * (C0 * C0 * eta + g0 * U)


# Free (stress-free) heating, §5c: heat q at p = 0 gives J = 1 + g0 q/C0^2 and
# T = Tinf - (Tinf - T0) exp(-g0^2 q/C0^2), Tinf = C0^2/(Cv g0^2); inverted for q(T).
Tinf = C0 * C0 / (Cv * g0 * g0)


def q_of_T(T):
    return -(C0 * C0 / g0 ** 2) * math.log((Tinf - T) / (Tinf - T0))


def free_cycle():  # copper_thermal_cycle_free.path: T linear 298 -> 600 over 1e-3 s, back over 1e-3 s
    rows = []
    for i in range(201):
        t = 2e-3 * i / 200
        T = T0 + (600 - T0) * (t / 1e-3 if t <= 1e-3 else (2e-3 - t) / 1e-3)
        q = q_of_T(T)
        J = 1 + g0 * q / C0 ** 2
        rows.append((t, T, J, J ** (1.0 / 3.0), q, 0.0))
    write("copper_thermal_cycle_free.csv", ["t_s", "T_K", "J", "F11", "U_J_kg", "p_MPa"], rows)


def heating_energy():  # copper_heating_energy.path: q = 38500 t/1e-3 J/kg, stress free
    rows = []
    for i in range(101):
        t = 1e-3 * i / 100
        q = 38500.0 * t / 1e-3
        J = 1 + g0 * q / C0 ** 2
        T = Tinf - (Tinf - T0) * math.exp(-g0 ** 2 * q / C0 ** 2)
        rows.append((t, J, J ** (1.0 / 3.0), T, q, q))
    write("copper_heating_energy.csv", ["t_s", "J", "F11", "T_K", "U_J_kg", "q_J_kg"], rows)


def constrained():  # copper_thermal_constrained.path: F = I, T linear 298 -> 600 over 1e-3 s
    rows = []
    for i in range(101):
        t = 1e-3 * i / 100
        T = T0 + (600 - T0) * t / 1e-3
        U = Cv * (T - T0)          # J = 1: no thermoelastic term, dT = dq/Cv, U = q
        p = rho0 * g0 * U          # p = rho0 gamma0 U at J = 1
        rows.append((t, T, U, p * 1e-6, -p * 1e-6, -p * 1e-6, -p * 1e-6))
    write("copper_thermal_constrained.csv", ["t_s", "T_K", "U_J_kg", "p_MPa", "sxx_MPa", "syy_MPa", "szz_MPa"], rows)


def hugoniot():  # principal Hugoniot of the seed EOS (hydrodynamic), §5a: Us = C0 + S1 up exactly
    rows = []
    for i in range(1, 61):
        up = 50.0 * i
        Us = C0 + S1 * up
        eta = up / Us
        rows.append((up, Us, eta, 1 - eta, PH(eta) * 1e-6, up * up / 2))
    write("copper_hugoniot_hydrodynamic.csv", ["up_m_s", "Us_m_s", "eta", "J", "p_MPa", "U_J_kg"], rows)


def isentrope():  # §5b: dU/deta = p(eta, U)/rho0, U(0) = 0 (RK4, 20000 steps to eta 0.2); T = T0 exp(g0 eta)
    rows, U, eta, n, etaEnd = [], 0.0, 0.0, 20000, 0.2
    h = etaEnd / n
    f = lambda e, u: p_seed(e, u) / rho0
    rows.append((0.0, 1.0, 0.0, 0.0, T0))
    for i in range(1, n + 1):
        k1 = f(eta, U); k2 = f(eta + h / 2, U + h / 2 * k1); k3 = f(eta + h / 2, U + h / 2 * k2); k4 = f(eta + h, U + h * k3)
        U += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        eta = i * h
        if i % 100 == 0:
            rows.append((eta, 1 - eta, p_seed(eta, U) * 1e-6, U, T0 * math.exp(g0 * eta)))
    write("copper_isentrope.csv", ["eta", "J", "p_MPa", "U_J_kg", "T_K"], rows)


# Elastic simple shear of the seed PMMA (no hardening line), F12 = gamma: 0 -> 5 over 5e-3 s, adiabatic.
# J = 1 throughout, so eta = 0 and p = rho0 gamma0 U (SPEC §3.1); D = gammadot sym(e1 e2), so the work
# rate per unit mass is sigma:D/rho0 = sxy gammadot/rho0 (the pressure and normal stresses do no work);
# T stays at T0 (no volume change, no dissipation).
pm_rho0, pm_g0, pm_G = 1180.0, 1.82, 1075e6          # kg/m^3, -, Pa (seed PMMA: rho 1.18, G 1075 MPa)
SHEAR_COLS = ["t_s", "F12", "sxx_MPa", "syy_MPa", "szz_MPa", "sxy_MPa", "p_MPa", "U_J_kg"]


def shear_rows(deviator):  # deviator(gamma) -> (s_xx, s_yy, s_zz, s_xy, U) in Pa and J/kg; 201 rows
    rows = []
    for i in range(201):
        t, g = 5e-3 * i / 200, 5.0 * i / 200
        dxx, dyy, dzz, dxy, U = deviator(g)
        p = pm_rho0 * pm_g0 * U
        rows.append((t, g, (dxx - p) * 1e-6, (dyy - p) * 1e-6, (dzz - p) * 1e-6, dxy * 1e-6, p * 1e-6, U))
    return rows


def jaumann_shear(g):
    # Hypoelastic, Jaumann rate (SPEC §3.5): s' = 2G D' + W s - s W with L12 = gammadot gives
    # ds_xy/dgamma = G - s_xx, ds_xx/dgamma = -ds_yy/dgamma = s_xy, s_zz' = 0, solved by
    # s_xy = G sin(gamma), s_xx = -s_yy = G (1 - cos(gamma)) (J. K. Dienes, "On the analysis of rotation and
    # stress rate in deforming bodies", Acta Mech. 32, 217 (1979); also Belytschko, Liu & Moran, Nonlinear
    # Finite Elements for Continua and Structures, Wiley 2000, ch. 5, objective rates in simple shear).
    # U = (1/rho0) int_0^gamma G sin = G (1 - cos(gamma))/rho0.
    c = pm_G * (1 - math.cos(g))
    return c, -c, 0.0, pm_G * math.sin(g), c / pm_rho0


def neo_hookean_shear(g):
    # Hyperelastic neo-Hookean deviator (SPEC §3.5, J = 1 so Be_bar = B = F F^T):
    # B = [[1+g^2, g, 0], [g, 1, 0], [0, 0, 1]], s = G dev(B): s_xy = G g, s_xx = (2/3) G g^2,
    # s_yy = s_zz = -(1/3) G g^2 (G. A. Holzapfel, Nonlinear Solid Mechanics, Wiley 2000, ch. 6: simple shear
    # of an incompressible neo-Hookean solid, up to its pressure). U = (1/rho0) int_0^gamma G g = G g^2/(2 rho0).
    return 2 * pm_G * g * g / 3, -pm_G * g * g / 3, -pm_G * g * g / 3, pm_G * g, pm_G * g * g / (2 * pm_rho0)


def simple_shear():  # simple_shear_gamma5_{mgeos,hemgeos}.path
    write("simple_shear_gamma5_mgeos.csv", SHEAR_COLS, shear_rows(jaumann_shear))
    write("simple_shear_gamma5_hemgeos.csv", SHEAR_COLS, shear_rows(neo_hookean_shear))


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    free_cycle(); heating_energy(); constrained(); hugoniot(); isentrope(); simple_shear()
    # Spot checks against the worked numbers of notes/reference-data.md:
    assert abs(1 + g0 * 38500 / C0 ** 2 - 1.00495297) < 5e-9
    assert abs(Tinf - (Tinf - T0) * math.exp(-g0 ** 2 * 38500 / C0 ** 2) - 394.5860) < 5e-4
    assert abs(PH(0.1) * 1e-9 - 19.183067) < 5e-7
    assert abs(jaumann_shear(5.0)[3] * 1e-6 - (-1030.8436)) < 5e-4      # G sin 5, MPa
    assert abs(neo_hookean_shear(5.0)[3] * 1e-6 - 5375.0) < 1e-9         # G gamma, MPa
    print("wrote", sorted(os.listdir(OUT)))
