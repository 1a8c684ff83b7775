#!/usr/bin/env python3
"""Closed-form reference curves for the seed copper (independent of mgdriver's code: plain Python,
formulas from notes/reference-data.md §5 as cited on each function).  Run from the repository root:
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


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    free_cycle(); heating_energy(); constrained(); hugoniot(); isentrope()
    # Spot checks against the worked numbers of notes/reference-data.md:
    assert abs(1 + g0 * 38500 / C0 ** 2 - 1.00495297) < 5e-9
    assert abs(Tinf - (Tinf - T0) * math.exp(-g0 ** 2 * 38500 / C0 ** 2) - 394.5860) < 5e-4
    assert abs(PH(0.1) * 1e-9 - 19.183067) < 5e-7
    print("wrote", sorted(os.listdir(OUT)))
