// One value test per path feature (issue 12 item 3; tests/FEATURES.md maps every keyword to its test):
// each check below compares a run with an expectation that does not come from the library — a closed
// form written out here, an independent solve of the seed EOS in this file, or a symmetry — so a wrong
// sign, factor, frame or time in the feature changes a checked number.
//
// Material: the seed copper (tests/data/README.md §1: rho0 8960 kg/m^3, C0 3933 m/s, S1 1.5,
// gamma0 1.99, G 48 GPa, Cv 385 J/(kg K)), strengthless (G = 0) where the deviator would only blur the
// closed form.  Tolerances are stated at each check with what sets them; "rtol" is the default
// integrator's 1e-10 unless said otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "mgd/run/driver.hpp"
#include "mgd/io/scene.hpp"

namespace {

constexpr double T0 = 298.0, gamma0 = 1.99, rho0 = 8960.0, C0 = 3933.0, S1 = 1.5, Cv = 385.0;

/// The seed EOS (SPEC §3.1), written out here independently of mgd::MieGruneisen, Pa.
double seedPressure(double J, double U) {
  const double eta = 1.0 - J;
  const double cold = eta > 0.0 ? rho0 * C0 * C0 * eta * (1.0 - gamma0 * eta / 2.0) / std::pow(1.0 - S1 * eta, 2)
                                : rho0 * C0 * C0 * eta;
  return cold + rho0 * gamma0 * U;
}

/// The seed copper with shear modulus G (MPa) and the given extra lines (TaylorQuinney, a hardening law).
std::string copper(const std::string& G, const std::string& extra = "", const std::string& type = "MGEOSMaterial") {
  return "Material \"cu\",\"Copper\",\"" + type + "\"\n C0 3933\n S1 1.5\n gamma0 1.99\n rho 8.96\n G " + G +
         "\n Cv 385\n" + extra + "Done\n";
}

mgd::RunResult run(const std::string& text, const std::string& integrator = mgd::kDefaultIntegrator,
                   double rtol = mgd::kDefaultRtol) {
  mgd::RunOptions opt;
  opt.integrator = integrator;
  opt.rtol = rtol;
  auto rep = mgd::runScene(mgd::parseScene(text, "feature.path"), opt);
  EXPECT_TRUE(rep.result.ok) << integrator << ": " << rep.result.failure;
  EXPECT_FALSE(rep.result.rows.empty());
  return rep.result;
}

double seqOf(const mgd::PointState& s) { return mgd::vonMises(s.s); }

std::string fmt(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

const std::vector<std::string> kSundials = {"cvode-bdf", "cvode-adams", "arkode-erk", "arkode-dirk"};

// ------------------------------------------------------------------ ep0jc (Johnson-Cook reference rate)
// Johnson-Cook with B = 0 (sigma_y = A R Theta), held at the reference temperature (Thermal isothermal:
// T* = 0, Theta = 1), driven by a constant velocity gradient L11 = -1e4 /s.  In steady plastic flow
// the Jaumann rate of s vanishes (L is symmetric, no spin), so Dp = D' and the equivalent plastic rate
// is alpha-dot = sqrt(2/3 D':D') = (2/3)|L11| = 6666.7 /s.  Then seq = A [1 + C ln(alpha-dot/ep0)]
// above ep0 and A below it (SPEC §3.5).  The transient lasts about (A C/alpha-dot)/(3G) = 2.3e-9 s,
// 1/4000 of the path.  ep0 = 1, 1e3, 1e5 /s give R = 1.2203, 1.0474, 1.
/// The steady-flow check for ep0 = 1, 1e3, 1e5 /s with `integrator`, to relative tolerance `tol`.
void checkEp0Closedform(const std::string& integrator, double tol) {
  const double A = 90e6, C = 0.025, rate = 2.0 / 3.0 * 1e4;
  for (double ep0 : {1.0, 1e3, 1e5}) {
    const std::string jc = " hardening JohnsonCook\n Ajc 90\n Bjc 0\n njc 1\n Cjc 0.025\n ep0jc " + fmt(ep0) +
                           "\n Tmjc 1356\n mjc 1.09\n";
    const auto r = run(copper("48000", jc) + "Path\n Thermal isothermal\n Velgrad 1e-5 L11 -1e4\nDone\n", integrator);
    const double R = rate > ep0 ? 1.0 + C * std::log(rate / ep0) : 1.0;
    ASSERT_GE(r.rows.size(), 2u);
    const auto& s = r.rows.back().state;
    const auto& before = r.rows[r.rows.size() - 2].state;
    EXPECT_NEAR(seqOf(s) / (A * R), 1.0, tol) << integrator << ", ep0jc " << ep0;
    EXPECT_NEAR((s.alpha - before.alpha) / (s.t - before.t) / rate, 1.0, tol) << integrator << ", ep0jc " << ep0;
  }
}

// 1e-7: the flow stays on the surface to ~100 rtol (README "Error control"); the transient is gone.
TEST(FeatureJohnsonCook, Ep0jcSetsTheRateTermsReference) { checkEp0Closedform(mgd::kDefaultIntegrator, 1e-7); }

// ------------------------------------------------------------------ Velgrad
// F(t) = exp(L t) F0 (paths/README.md).  Segment 1: L = a e1(x)e1 + b e1(x)e2 from F0 = I, whose
// exponential is F11 = e^{at}, F12 = (b/a)(e^{at} - 1).  Segment 2: L = c e2(x)e1 (nilpotent):
// exp(L t) = I + c t e2(x)e1, so F = exp(L t) F0 adds c t times row 1 of F0 to row 2 (F0 exp(L t) would
// instead add to column 1).  Strengthless and adiabatic: T = T0 exp(gamma0 (1 - J)) exactly (§5d).
TEST(FeatureVelgrad, DeformationGradientIsTheExponentialLeftOfF0) {
  const double a = -1e3, b = 2e3, c = 5e2, d = 1e-4;
  const auto r = run(copper("0") + "Path\n Output rows 21\n Velgrad 1e-4 L11 " + fmt(a) + " L12 " + fmt(b) +
                     "\n Velgrad 1e-4 L21 " + fmt(c) + "\nDone\n");
  ASSERT_EQ(r.rows.size(), 21u);
  const double F11e = std::exp(a * d), F12e = b / a * (std::exp(a * d) - 1.0);
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    mgd::Mat3 F = mgd::Mat3::Identity();
    if (s.t <= d) {
      F(0, 0) = std::exp(a * s.t);
      F(0, 1) = b / a * (std::exp(a * s.t) - 1.0);
    } else {
      const double tau = s.t - d;
      F(0, 0) = F11e;
      F(0, 1) = F12e;
      F(1, 0) = c * tau * F11e;
      F(1, 1) = 1.0 + c * tau * F12e;
    }
    // 1e-12: F is integrated exactly (an exponential, not an ODE state).
    EXPECT_LT((s.F - F).cwiseAbs().maxCoeff(), 1e-12) << "t = " << s.t;
    EXPECT_NEAR(s.T / (T0 * std::exp(gamma0 * (1.0 - F.determinant()))), 1.0, 1e-9) << "t = " << s.t;
  }
}

// ------------------------------------------------------------------ Thermal isothermal, SUNDIALS
// Strengthless copper stretched isothermally in uniaxial strain to J = 1.01 (tension branch, p =
// rho0 (-C0^2 x + gamma0 U), x = J - 1).  T held at T0 needs Q-dot = gamma0 Cv T0 J-dot, so q = gamma0
// Cv T0 x, and dU/dx = -p/rho0 + gamma0 Cv T0 = C0^2 x - gamma0 U + gamma0 Cv T0, U(0) = 0:
//   U(x) = (C0^2/gamma0^2 - Cv T0)(e^{-gamma0 x} - 1) + (C0^2/gamma0) x.
class FeatureIsothermal : public ::testing::TestWithParam<std::string> {};

TEST_P(FeatureIsothermal, TensionClosedForm) {
  const auto r = run(copper("0") + "Path\n Thermal isothermal\n Output rows 11\n Ramp 1e-4 F11 1.01\nDone\n",
                     GetParam());
  const double Uscale = C0 * C0 / gamma0 * 0.01;  // the largest |U| term, J/kg
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    const double x = s.J() - 1.0;
    const double U = (C0 * C0 / (gamma0 * gamma0) - Cv * T0) * (std::exp(-gamma0 * x) - 1.0) + C0 * C0 / gamma0 * x;
    EXPECT_NEAR(s.T, T0, 1e-9 * T0) << "t = " << s.t;
    // 1e-7 of the scale: 1000 rtol, the bound of tests/verification/test_tolerance.cpp.
    EXPECT_NEAR(s.U, U, 1e-7 * Uscale) << "t = " << s.t;
    EXPECT_NEAR(s.q, gamma0 * Cv * T0 * x, 1e-7 * Uscale) << "t = " << s.t;
    EXPECT_NEAR(s.p, seedPressure(s.J(), U), 1e-7 * rho0 * C0 * C0 * 0.01) << "t = " << s.t;
  }
  EXPECT_NEAR(r.rows.back().state.J(), 1.01, 1e-14);
}

std::string integratorName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

INSTANTIATE_TEST_SUITE_P(Sundials, FeatureIsothermal, ::testing::ValuesIn(kSundials), integratorName);

// ------------------------------------------------------------------ TaylorQuinney, SUNDIALS
// Simple shear F12: 0 -> 0.3 keeps J = 1, so there is no thermoelastic term and T - T0 = phi/Cv.
// Linear hardening sigma_y = Y0 + H alpha with the stress on the surface while flowing:
//   Taylor-Quinney beta:  phi = beta int sigma_eq d alpha / rho0 = beta (Y0 alpha + H alpha^2/2)/rho0;
//   NairnMPM's rule:      phi = int sigma_y(alpha = 0) d alpha / rho0 = Y0 alpha / rho0 (SPEC §3.3).
using TqParam = std::tuple<std::string, std::string>;  // material type, integrator
class FeatureTaylorQuinney : public ::testing::TestWithParam<TqParam> {};

TEST_P(FeatureTaylorQuinney, DissipationIsBetaTimesPlasticWork) {
  const auto& [type, integrator] = GetParam();
  const double Y0 = 120e6, H = 1000e6, beta = 0.9;
  const std::string law = " hardening Linear\n yield 120\n Ep 1000\n", path = "Path\n Ramp 1e-4 F12 0.3\nDone\n";
  const auto tq = run(copper("48000", " TaylorQuinney 0.9\n" + law, type) + path, integrator);
  const auto nr = run(copper("48000", law, type) + path, integrator);
  const auto& a = tq.rows.back().state;
  const auto& b = nr.rows.back().state;
  ASSERT_GT(a.alpha, 0.1);  // well plastic
  EXPECT_NEAR(a.J(), 1.0, 1e-14);
  // 1e-7: phi and alpha are integrated together to ~rtol; seq sits on the surface to ~100 rtol.
  EXPECT_NEAR(a.phi / (beta * (Y0 * a.alpha + H * a.alpha * a.alpha / 2.0) / rho0), 1.0, 1e-7);
  EXPECT_NEAR((a.T - T0) / (a.phi / Cv), 1.0, 1e-7);
  EXPECT_NEAR(b.phi / (Y0 * b.alpha / rho0), 1.0, 1e-7);
  EXPECT_NEAR((b.T - T0) / (b.phi / Cv), 1.0, 1e-7);
  // The flow (alpha) does not depend on the dissipation rule: Linear hardening has no T dependence.
  EXPECT_NEAR(a.alpha / b.alpha, 1.0, 1e-7);
}

std::string tqName(const ::testing::TestParamInfo<TqParam>& info) {
  const std::string& type = std::get<0>(info.param);
  std::string n = type.substr(0, type.size() - 8) + "_" + std::get<1>(info.param);
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

INSTANTIATE_TEST_SUITE_P(BothMaterialsSundials, FeatureTaylorQuinney,
                         ::testing::Combine(::testing::Values(std::string("MGEOSMaterial"), std::string("HEMGEOSMaterial")),
                                            ::testing::ValuesIn(kSundials)),
                         tqName);

// ------------------------------------------------------------------ stress targets under Rotation
// Mixed control under a superposed rotation: the targets apply in the rotating frame of the path
// (paths/README.md), so R(t)^T sigma_lab R(t) must meet them — syy linear from 0 to -50 MPa, szz = 0 —
// and equal the unrotated run's stress (objectivity), about every axis.  Applied in the lab frame
// instead, the x-y (or y-z, z-x) mixing of a quarter turn and more would move them by ~100 MPa.
class FeatureRotation : public ::testing::TestWithParam<int> {};

TEST_P(FeatureRotation, StressTargetsApplyInTheRotatingFrame) {
  const int axis = GetParam();
  const std::string law = " hardening Linear\n yield 120\n Ep 1000\n";
  const std::string segs = " Output rows 11\n Ramp 1e-4 F11 0.99 syy -50 szz 0\nDone\n";
  const double rate = 2.0 * std::numbers::pi / 1e-4;  // one turn over the path
  const auto b = run(copper("48000", law) + "Path\n" + segs);
  const auto a = run(copper("48000", law) + "Path\n Rotation " + fmt(rate) + " axis " + "xyz"[axis] + "\n" + segs);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  const mgd::Vec3 n = mgd::Vec3::Unit(axis);
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    const auto& sa = a.rows[i].state;
    const auto& sb = b.rows[i].state;
    const mgd::Mat3 R = Eigen::AngleAxisd(rate * sa.t, n).toRotationMatrix();
    const mgd::Mat3 local = R.transpose() * sa.sigma() * R;
    // Targets: 1e-6 of the stress scale (the run's stress-target invariant); the scale here is p ~ 1 GPa.
    EXPECT_NEAR(local(1, 1), -50e6 * sa.t / 1e-4, 1e3) << "axis " << axis << ", t = " << sa.t;
    EXPECT_NEAR(local(2, 2), 0.0, 1e3) << "axis " << axis << ", t = " << sa.t;
    // Objectivity: 1e-6 of the stress scale (test_objectivity.cpp's one-turn bound).
    EXPECT_LT((local - sb.sigma()).cwiseAbs().maxCoeff(), 1e3) << "axis " << axis << ", t = " << sa.t;
    EXPECT_NEAR(sa.U, sb.U, 1e-6 * std::max(1.0, std::abs(sb.U))) << "axis " << axis;
  }
  EXPECT_GT(b.rows.back().state.alpha, 1e-3);  // plastic: the spin terms of the return matter
}

std::string axisName(const ::testing::TestParamInfo<int>& info) { return std::string(1, "xyz"[info.param]); }

INSTANTIATE_TEST_SUITE_P(Axes, FeatureRotation, ::testing::Values(0, 1, 2), axisName);

// ------------------------------------------------------------------ Table F(t) and T(t)
// A table is piecewise linear in t between its rows (paths/README.md).  Rows (t, F11, F22, T):
// (0, 1, 1, 298), (1e-4, 0.98, 1, 400), (3e-4, 0.99, 1.01, 350); the output times fall between rows,
// where the interpolated values are written out below.  With a T column the temperature is
// prescribed; without one the run is adiabatic, and the elastic point's T is T0 exp(gamma0 (1 - J))
// exactly whatever its deviator (§5d).
std::string writeTable(const std::string& name, const std::string& text) {
  const std::string file = ::testing::TempDir() + name;
  std::FILE* f = std::fopen(file.c_str(), "w");
  EXPECT_NE(f, nullptr) << file;
  if (f) {
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  return file;
}

struct TableRow {
  double t, F11, F22, T;
};
const TableRow kTableExpected[] = {
    {0.0, 1.0, 1.0, 298.0},       {5e-5, 0.99, 1.0, 349.0},      {1e-4, 0.98, 1.0, 400.0},
    {2e-4, 0.985, 1.005, 375.0},  {2.5e-4, 0.9875, 1.0075, 362.5}, {3e-4, 0.99, 1.01, 350.0},
};

TEST(FeatureTable, FAndTemperatureAreLinearBetweenRows) {
  const std::string withT = writeTable("feature_table_T.csv", "t_s,F11,F22,T_K\n0,1,1,298\n1e-4,0.98,1,400\n3e-4,0.99,1.01,350\n");
  const std::string noT = writeTable("feature_table_F.csv", "t_s,F11,F22\n0,1,1\n1e-4,0.98,1\n3e-4,0.99,1.01\n");
  const std::string head = copper("48000") + "Path\n Output times 0 5e-5 1e-4 2e-4 2.5e-4 3e-4\n Table ";
  const auto a = run(head + withT + "\nDone\n");
  const auto b = run(head + noT + "\nDone\n");
  ASSERT_EQ(a.rows.size(), std::size(kTableExpected));
  ASSERT_EQ(b.rows.size(), std::size(kTableExpected));
  for (std::size_t i = 0; i < std::size(kTableExpected); ++i) {
    const TableRow& e = kTableExpected[i];
    for (const auto* r : {&a, &b}) {
      const auto& s = r->rows[i].state;
      EXPECT_NEAR(s.t, e.t, 1e-18);
      EXPECT_NEAR(s.F(0, 0), e.F11, 1e-14) << "t = " << e.t;
      EXPECT_NEAR(s.F(1, 1), e.F22, 1e-14) << "t = " << e.t;
      EXPECT_NEAR(s.F(2, 2), 1.0, 1e-15);
    }
    // Prescribed T: an ODE state driven at the prescribed rate, so its global error is a few rtol T
    // (1.7e-7 K = 4.7 rtol T measured): held to 1e-6 K = 25 rtol T, inside the 100 rtol contract.
    EXPECT_NEAR(a.rows[i].state.T, e.T, 1e-6) << "t = " << e.t;
    EXPECT_NEAR(b.rows[i].state.T / (T0 * std::exp(gamma0 * (1.0 - e.F11 * e.F22))), 1.0, 1e-9) << "t = " << e.t;
  }
}

// ------------------------------------------------------------------ thermal heatrate
// Heat supplied at W = 1e7 W/kg for 1e-3 s: q(t) = W t.  With F held (J = 1, no work) and G = 0:
// U = q, T = T0 + q/Cv, p = rho0 gamma0 q.  Stress free (sxx = syy = szz = 0) the exact solution of
// SPEC §3.3 / tests/data/README.md §5c: J = 1 + gamma0 q/C0^2, T = Tinf - (Tinf - T0) exp(-gamma0^2 q/C0^2),
// Tinf = C0^2/(Cv gamma0^2); at the end W = 3.85e7 gives q = 38500 J/kg, J = 1.00495297, T = 394.5860 K.
TEST(FeatureHeatrate, ConstrainedAndStressFreeHeating) {
  const auto c = run(copper("0") + "Path\n Output rows 11\n Hold 1e-3 thermal heatrate 1e7\nDone\n");
  for (const auto& row : c.rows) {
    const auto& s = row.state;
    const double q = 1e7 * s.t;
    EXPECT_NEAR(s.q, q, 1e-8 * 1e4) << "t = " << s.t;  // 1e-8 of the final q: rtol-level
    EXPECT_NEAR(s.U, q, 1e-8 * 1e4);
    EXPECT_NEAR(s.T, T0 + q / Cv, 1e-8 * 1e4 / Cv);
    EXPECT_NEAR(s.p, rho0 * gamma0 * q, 1e-8 * rho0 * gamma0 * 1e4);
  }
  const auto f = run(copper("0") + "Path\n Output rows 11\n Hold 1e-3 sxx 0 syy 0 szz 0 thermal heatrate 3.85e7\nDone\n");
  const double Tinf = C0 * C0 / (Cv * gamma0 * gamma0);
  for (const auto& row : f.rows) {
    const auto& s = row.state;
    const double q = 3.85e7 * s.t;
    EXPECT_NEAR(s.q, q, 1e-8 * 38500.0) << "t = " << s.t;
    EXPECT_NEAR(s.J(), 1.0 + gamma0 * q / (C0 * C0), 1e-10) << "t = " << s.t;
    EXPECT_NEAR(s.T, Tinf - (Tinf - T0) * std::exp(-gamma0 * gamma0 * q / (C0 * C0)), 1e-6) << "t = " << s.t;
  }
  // The worked numbers of tests/data/README.md §5c, to their printed digits.
  EXPECT_NEAR(f.rows.back().state.J(), 1.00495297, 5e-9);
  EXPECT_NEAR(f.rows.back().state.T, 394.5860, 5e-5);
}

// ------------------------------------------------------------------ Shock stress, and shocks from a shocked state
// The Hugoniot of the seed form from rest is that of the linear fit Us = C0 + S1 up (SPEC §3.1,
// tests/data/README.md §5a): P_H(eta) = rho0 C0^2 eta/(1 - S1 eta)^2, U_H = P_H eta/(2 rho0),
// Us = C0/(1 - S1 eta), up = eta Us.  For a stress target P_H = sigma, eta is the smaller root of
// sigma S1^2 eta^2 - (2 sigma S1 + K0) eta + sigma = 0.
double hugoniotEta(double sigma) {
  const double K0 = rho0 * C0 * C0, b = 2.0 * sigma * S1 + K0;
  return 2.0 * sigma / (b + std::sqrt(b * b - 4.0 * sigma * sigma * S1 * S1));  // the smaller root, stably
}

std::vector<mgd::OutputRow> shockRows(const mgd::RunResult& r) {
  std::vector<mgd::OutputRow> out;
  for (const auto& row : r.rows)
    if (row.shock) out.push_back(row);
  return out;
}

TEST(FeatureShock, StressTargetLandsOnTheHugoniot) {
  const double sigma = 20e9;
  const auto r = run(copper("0") + "Path\n Output rows 2\n Shock stress 20000\nDone\n");
  const auto sh = shockRows(r);
  ASSERT_EQ(sh.size(), 1u);
  const auto& s = sh[0].state;
  const double eta = hugoniotEta(sigma), Us = C0 / (1.0 - S1 * eta);
  // The target to 1e-9 (the jump is closed to round-off; J1 is bracketed to ~1e-12).
  EXPECT_NEAR(-s.sigma()(0, 0) / sigma, 1.0, 1e-9);
  EXPECT_NEAR(s.J(), 1.0 - eta, 1e-9);
  EXPECT_NEAR(s.U / (sigma * eta / (2.0 * rho0)), 1.0, 1e-8);
  EXPECT_NEAR(sh[0].Us / Us, 1.0, 1e-8);
  EXPECT_NEAR(sh[0].up / (eta * Us), 1.0, 1e-8);
}

TEST(FeatureShock, StressTargetWithStrengthIncludesTheDeviator) {
  // One jump (single: below overdrive the default is a precursor and a plastic wave, tests/validation/hugoniot_physics.py
  // twowave).  Perfectly plastic Y = 120 MPa: behind the shock s_xx = -2Y/3, so sigma_L = p + 2Y/3 with p from the
  // EOS at (J1, U1) and U1 = sigma_L (1 - J1)/(2 rho0).  J1 solved here by bisection on the seed EOS.
  const double sigma = 20e9, Y = 120e6;
  // rtol 1e-6: the end state is closed exactly whatever the rise's accuracy (0.1 s instead of 9 s at the
  // default 1e-10, where every trial jump of the stress-target search integrates a plastic rise).
  const auto r = run(copper("48000", " hardening Linear\n yield 120\n") + "Path\n Output rows 2\n Shock stress 20000 single\nDone\n",
                     mgd::kDefaultIntegrator, 1e-6);
  const auto sh = shockRows(r);
  ASSERT_EQ(sh.size(), 1u);
  double lo = 0.5, hi = 1.0;  // residual < 0 at J = 1 (no jump), > 0 at J = 0.5
  for (int it = 0; it < 200; ++it) {
    const double J = 0.5 * (lo + hi);
    (seedPressure(J, sigma * (1.0 - J) / (2.0 * rho0)) + 2.0 * Y / 3.0 > sigma ? lo : hi) = J;
  }
  const double J1 = 0.5 * (lo + hi);
  const auto& s = sh[0].state;
  EXPECT_NEAR(-s.sigma()(0, 0) / sigma, 1.0, 1e-9);
  EXPECT_NEAR(s.sigma()(1, 1) - s.sigma()(0, 0), Y, 1e-6 * Y);  // sigma_yy - sigma_xx = (3/2)(2Y/3) = Y
  EXPECT_NEAR(s.J(), J1, 1e-9);
  EXPECT_NEAR(s.U / (sigma * (1.0 - J1) / (2.0 * rho0)), 1.0, 1e-8);
}

TEST(FeatureShock, ReshocksFromAShockedStateSatisfyTheJumpConditionsRelativeToIt) {
  // Shock up 500 from rest, then to sigma_L = 40 GPa, then to eta = 0.3, strengthless.  Each later state
  // is solved here from the one before it computed here (never read from the run), with the seed EOS of
  // this file: energy U2 = U1 + (sigma1 + sigma2)(J1 - J2)/(2 rho0) and sigma2 = p(J2, U2); velocities
  // from mass and momentum in the Lagrangian frame, W = sqrt((sigma2 - sigma1)/(rho0 (J1 - J2))):
  // up2 = up1 + W (J1 - J2), Us2 (lab) = up1 + W J1.
  const auto r = run(copper("0") + "Path\n Output rows 2\n Shock up 500\n Shock stress 40000\n Shock eta 0.3\nDone\n");
  const auto sh = shockRows(r);
  ASSERT_EQ(sh.size(), 3u);
  // 1: from rest, the linear Us-up Hugoniot.
  const double up1 = 500.0, Us1 = C0 + S1 * up1, J1 = 1.0 - up1 / Us1, sig1 = rho0 * Us1 * up1, U1 = up1 * up1 / 2.0;
  // 2: bisection on J2 for sigma_L = 40 GPa.
  const double sig2 = 40e9;
  auto U2of = [&](double J) { return U1 + (sig1 + sig2) * (J1 - J) / (2.0 * rho0); };
  double lo = 0.4, hi = J1;
  for (int it = 0; it < 200; ++it) {
    const double J = 0.5 * (lo + hi);
    (seedPressure(J, U2of(J)) > sig2 ? lo : hi) = J;
  }
  const double J2 = 0.5 * (lo + hi), U2 = U2of(J2);
  const double W2 = std::sqrt((sig2 - sig1) / (rho0 * (J1 - J2)));
  const double up2 = up1 + W2 * (J1 - J2), Us2 = up1 + W2 * J1;
  // 3: J3 = 0.7; sigma3 = p(J3, U3) with U3 = U2 + (sig2 + sigma3)(J2 - J3)/(2 rho0) is linear in U3.
  const double J3 = 0.7, eta3 = 0.3, dJ = J2 - J3;
  const double cold3 = rho0 * C0 * C0 * eta3 * (1.0 - gamma0 * eta3 / 2.0) / std::pow(1.0 - S1 * eta3, 2);
  const double U3 = (U2 + (sig2 + cold3) * dJ / (2.0 * rho0)) / (1.0 - gamma0 * dJ / 2.0);
  const double sig3 = seedPressure(J3, U3);
  const double W3 = std::sqrt((sig3 - sig2) / (rho0 * dJ));
  const double up3 = up2 + W3 * dJ, Us3 = up2 + W3 * J2;
  struct Expected {
    double J, U, sigma, Us, up;
  };
  const Expected ex[] = {{J1, U1, sig1, Us1, up1}, {J2, U2, sig2, Us2, up2}, {J3, U3, sig3, Us3, up3}};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& s = sh[k].state;
    // 1e-9 in J and sigma (the jump closed to round-off, J bracketed to ~1e-12); 1e-8 in U, Us, up.
    EXPECT_NEAR(s.J(), ex[k].J, 1e-9) << "shock " << k + 1;
    EXPECT_NEAR(-s.sigma()(0, 0) / ex[k].sigma, 1.0, 1e-9) << "shock " << k + 1;
    EXPECT_NEAR(s.U / ex[k].U, 1.0, 1e-8) << "shock " << k + 1;
    EXPECT_NEAR(sh[k].Us / ex[k].Us, 1.0, 1e-8) << "shock " << k + 1;
    EXPECT_NEAR(sh[k].up / ex[k].up, 1.0, 1e-8) << "shock " << k + 1;
  }
}

// ------------------------------------------------------------------ Output times, Output every, Steps
// Output times: one row at each listed time, the state computed there: on a strengthless adiabatic
// ramp F11 = 1 - 0.1 t/1e-4 exactly and T = T0 exp(gamma0 (1 - F11)) (§5d), for both integrator kinds.
TEST(FeatureOutput, TimesAreComputedRowsAtThoseTimes) {
  const std::vector<double> times = {0.0, 1e-5, 3.5e-5, 8e-5, 1e-4};
  for (const std::string integrator : {"cvode-bdf", "incremental"}) {
    const auto r = run(copper("0") + "Path\n Output times 0 1e-5 3.5e-5 8e-5 1e-4\n Ramp 1e-4 F11 0.9\nDone\n",
                       integrator);
    ASSERT_EQ(r.rows.size(), times.size()) << integrator;
    for (std::size_t i = 0; i < times.size(); ++i) {
      const auto& s = r.rows[i].state;
      const double F11 = 1.0 - 0.1 * times[i] / 1e-4;
      EXPECT_NEAR(s.t, times[i], 1e-18) << integrator;
      EXPECT_NEAR(s.F(0, 0), F11, 1e-14) << integrator << ", t = " << times[i];
      // cvode: 1e-9 (rtol-level).  incremental (10000 steps, first order): 2e-5.
      EXPECT_NEAR(s.T / (T0 * std::exp(gamma0 * (1.0 - F11))), 1.0, integrator == "incremental" ? 2e-5 : 1e-9);
    }
  }
}

TEST(FeatureOutput, EveryStepOfTheIncrementalStepsSharedByDuration) {
  // Steps 40 over segments of 1e-5 s and 3e-5 s: 10 and 30 steps, each a row (plus t = 0).
  const auto r = run(copper("0") + "Path\n Steps 40\n Output every\n Ramp 1e-5 F11 0.99\n Ramp 3e-5 F11 0.96\nDone\n",
                     "incremental");
  ASSERT_EQ(r.rows.size(), 41u);
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const double t = i <= 10 ? 1e-6 * static_cast<double>(i) : 1e-5 + 1e-6 * static_cast<double>(i - 10);
    EXPECT_NEAR(r.rows[i].state.t, t, 1e-18) << "row " << i;
    const double F11 = t <= 1e-5 ? 1.0 - 0.01 * t / 1e-5 : 0.99 - 0.03 * (t - 1e-5) / 3e-5;
    EXPECT_NEAR(r.rows[i].state.F(0, 0), F11, 1e-14) << "row " << i;
  }
}

// ------------------------------------------------------------------ Reset, Repeat
// Reset: a fresh sample at rest replaces the point (F = I, sigma = 0, U = 0, T = Temperature), so what
// follows is the same as from the start of a new run: the isentrope T = T0 exp(gamma0 eta) of the
// second ramp alone (eta = 0.03), not of the accumulated 0.05 + 0.03.
TEST(FeatureReset, FreshSampleReplacesThePoint) {
  const auto r = run(copper("0") + "Path\n Temperature 350\n Ramp 1e-5 F11 0.95\n Reset 1e-6\n Ramp 1e-5 F11 0.97\nDone\n");
  int inReset = 0;
  for (const auto& row : r.rows) {
    if (row.segment != 1) continue;  // the Reset's hold
    ++inReset;
    const auto& s = row.state;
    EXPECT_NEAR((s.F - mgd::Mat3::Identity()).cwiseAbs().maxCoeff(), 0.0, 1e-15) << "t = " << s.t;
    EXPECT_NEAR(s.U, 0.0, 1e-12);
    EXPECT_NEAR(s.T, 350.0, 1e-12);
    EXPECT_NEAR(s.p, 0.0, 1e-3);
  }
  EXPECT_GE(inReset, 3);
  const auto& e = r.rows.back().state;
  EXPECT_NEAR(e.F(0, 0), 0.97, 1e-15);
  EXPECT_NEAR(e.T / (350.0 * std::exp(gamma0 * 0.03)), 1.0, 1e-9);
}

// Repeat 3 of an elastic (Y = 1 GPa never reached) uniaxial-strain cycle 1 -> 0.99 -> 1: adiabatic
// elasticity is reversible, so each cycle ends at the start state (p = 0, U = 0, T = T0), and the
// path has 6 segments and lasts 6e-5 s.  Mid-cycle, T = T0 exp(gamma0 0.01) (§5d).
TEST(FeatureRepeat, SegmentsRunNTimes) {
  const auto r = run(copper("48000", " hardening Linear\n yield 1000\n") +
                     "Path\n Output rows 13\n Repeat 3\n Ramp 1e-5 F11 0.99\n Ramp 1e-5 F11 1\n End\nDone\n");
  ASSERT_EQ(r.rows.size(), 13u);
  EXPECT_NEAR(r.rows.back().state.t, 6e-5, 1e-18);
  EXPECT_EQ(r.rows.back().segment, 5u);
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const auto& s = r.rows[i].state;
    if (i % 4 == 0) {  // t = 0, 2e-5, 4e-5, 6e-5: a cycle's end
      EXPECT_NEAR(s.p, 0.0, 1e-3 * 1e6) << "t = " << s.t;  // 1 kPa of ~2 GPa: rtol-level
      EXPECT_NEAR(s.U, 0.0, 1e-4) << "t = " << s.t;
      EXPECT_NEAR(s.T, T0, 1e-8) << "t = " << s.t;
      EXPECT_EQ(r.rows[i].state.alpha, 0.0);
    } else if (i % 4 == 2) {  // t = 1e-5 + 2e-5 k: F11 = 0.99
      EXPECT_NEAR(s.F(0, 0), 0.99, 1e-14) << "t = " << s.t;
      EXPECT_NEAR(s.T / (T0 * std::exp(gamma0 * 0.01)), 1.0, 1e-9) << "t = " << s.t;
    }
  }
}

// ------------------------------------------------------------------ HEMGEOS UJOption and Kmax
// The EOS a HEMGEOSMaterial block builds (README "Writing a material"), against the formulas written
// out here (tests/data/README.md N4.1, N4.2), K0 = rho0 C0^2, x = 1 - J:
//   UJOption 0: p_c = -(K0/2)(J - 1/J); 1: -K0 (J - 1); 2: -K0 ln(J)/J (tension, plus rho0 gamma0 U);
//   Kmax k: K/K0 = (1 - x) f'(x), f = x (1 - g0 x/2)/D^2, reaches k at x_cap; beyond it
//   p_c = K0 f(x_cap) + k K0 ln(J_cap/J) (K = k K0 exactly).
mgd::MieGruneisen hemgeosEos(const std::string& extra) {
  const auto scene = mgd::parseScene(copper("48000", extra, "HEMGEOSMaterial") + "Path\n Ramp 1e-4 F11 0.9\nDone\n",
                                     "hemgeos.path");
  return scene.material().eos;
}

TEST(FeatureHemgeos, UJOptionSelectsTheTensionBranch) {
  const double K0 = rho0 * C0 * C0, U = 1e4;
  const mgd::MieGruneisen e0 = hemgeosEos(" UJOption 0\n"), e1 = hemgeosEos(" UJOption 1\n"),
                          e2 = hemgeosEos(" UJOption 2\n");
  for (double J : {1.001, 1.05, 1.3}) {
    const double thermal = rho0 * gamma0 * U;
    EXPECT_NEAR(e0.pressure(J, U) / (-K0 / 2.0 * (J - 1.0 / J) + thermal), 1.0, 1e-13) << "J = " << J;
    EXPECT_NEAR(e1.pressure(J, U) / (-K0 * (J - 1.0) + thermal), 1.0, 1e-13) << "J = " << J;
    EXPECT_NEAR(e2.pressure(J, U) / (-K0 * std::log(J) / J + thermal), 1.0, 1e-13) << "J = " << J;
  }
  // Compression is the seed branch whatever the option.
  EXPECT_NEAR(e0.pressure(0.9, U) / seedPressure(0.9, U), 1.0, 1e-13);
  EXPECT_NEAR(e2.pressure(0.9, U) / seedPressure(0.9, U), 1.0, 1e-13);
}

TEST(FeatureHemgeos, KmaxCapsTheColdBulkModulus) {
  const double K0 = rho0 * C0 * C0, k = 4.0;
  const mgd::MieGruneisen e = hemgeosEos(" Kmax 4\n");
  auto D = [](double x) { return 1.0 - S1 * x; };
  auto f = [&](double x) { return x * (1.0 - gamma0 * x / 2.0) / (D(x) * D(x)); };
  auto Kratio = [&](double x) {
    const double df = (1.0 - gamma0 * x) / (D(x) * D(x)) + 2.0 * S1 * x * (1.0 - gamma0 * x / 2.0) / std::pow(D(x), 3);
    return (1.0 - x) * df;
  };
  double lo = 0.0, hi = 0.6;  // K/K0 = 1 at x = 0, -> infinity at 1/S1
  for (int it = 0; it < 200; ++it) (Kratio(0.5 * (lo + hi)) < k ? lo : hi) = 0.5 * (lo + hi);
  const double xcap = 0.5 * (lo + hi), Jcap = 1.0 - xcap;
  EXPECT_NEAR(e.etaCap, xcap, 1e-9);
  EXPECT_TRUE(std::isinf(e.etaMax()));  // no compression limit with the cap
  for (double x : {0.5 * xcap, 0.99 * xcap})  // below the cap: the seed branch
    EXPECT_NEAR(e.pressure(1.0 - x, 0.0) / (K0 * f(x)), 1.0, 1e-12) << "x = " << x;
  for (double J : {Jcap - 0.01, Jcap - 0.1, 0.3})
    EXPECT_NEAR(e.pressure(J, 0.0) / (K0 * f(xcap) + k * K0 * std::log(Jcap / J)), 1.0, 1e-9) << "J = " << J;
}

// ------------------------------------------------------------------ every stress target component
// Mixed control of each Cauchy component in turn (paths/README.md: sxx->F11, syy->F22, szz->F33,
// syz->F23, sxz->F13, sxy->F12): the component follows its target linearly in time from 0, while
// another F component is ramped (F22 when sxx is controlled, else F11).  Elastic seed copper.
TEST(FeatureMixedControl, EveryComponentFollowsItsTarget) {
  const char* names[] = {"sxx", "syy", "szz", "syz", "sxz", "sxy"};
  const int voigt[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
  for (int c = 0; c < 6; ++c) {
    const double target = c < 3 ? -30e6 : 20e6;
    const auto r = run(copper("48000") + "Path\n Output rows 11\n Ramp 1e-5 " + (c == 0 ? "F22" : "F11") + " 0.999 " +
                       names[c] + " " + fmt(target * 1e-6) + "\nDone\n");
    for (const auto& row : r.rows) {
      const auto& s = row.state;
      // 1e-6 of the stress scale (the stress-target invariant; scale ~ 200 MPa here): 200 Pa, and 1e-3 MPa
      // leaves room for the rows' own error.
      EXPECT_NEAR(s.sigma()(voigt[c][0], voigt[c][1]), target * s.t / 1e-5, 1e3) << names[c] << ", t = " << s.t;
    }
    EXPECT_GT(std::abs(r.rows.back().state.p), 50e6) << names[c];  // the ramped component did compress
  }
}

// ------------------------------------------------------------------ --no-skip, ignored keywords
// The skip rules (README "Skipping what a scene does not need") and the keywords accepted and ignored
// with a warning (E, nu, alpha, ArtificialVisc, avA1, avA2; kCond, stored but unused at a point) must
// not change a result: the shipped copper scene with every part integrated, and with those keywords
// added, against the plain run — 1e-9 of each quantity's scale for --no-skip (the same equations, other
// states integrated alongside), exactly for the ignored keywords (the same scene in SI).
TEST(FeatureNoSkip, SameResultWithEveryPartIntegrated) {
  const auto scene = mgd::loadScene(MGD_SOURCE_DIR "/paths/copper_uniaxial_strain_1e3.path");
  mgd::RunOptions opt;
  const auto a = mgd::runScene(scene, opt).result;
  opt.noSkip = true;
  const auto b = mgd::runScene(scene, opt).result;
  ASSERT_TRUE(a.ok && b.ok);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  const auto& sa = a.rows.back().state;
  const auto& sb = b.rows.back().state;
  EXPECT_NEAR(sb.p / sa.p, 1.0, 1e-9);
  EXPECT_NEAR(seqOf(sb) / seqOf(sa), 1.0, 1e-9);
  EXPECT_NEAR(sb.T / sa.T, 1.0, 1e-9);
  EXPECT_NEAR(sb.alpha / sa.alpha, 1.0, 1e-9);
}

TEST(FeatureIgnoredKeywords, DoNotChangeTheRun) {
  const std::string law = " hardening Linear\n yield 120\n Ep 1000\n", path = "Path\n Ramp 1e-5 F11 0.99\nDone\n";
  const auto a = run(copper("48000", law) + path);
  const auto b = run(
      copper("48000", " E 130000\n nu 0.3\n alpha 17\n ArtificialVisc 1\n avA1 0.2\n avA2 2\n kCond 401\n" + law) + path);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].state.p, b.rows[i].state.p);
    EXPECT_EQ(a.rows[i].state.T, b.rows[i].state.T);
    EXPECT_EQ(a.rows[i].state.alpha, b.rows[i].state.alpha);
  }
}

// ------------------------------------------------------------------ per-segment thermal override
// Segment 1 isothermal (T stays T0 while compressing to J = 0.99), segment 2 adiabatic by the path's
// default (strengthless: dT/T = -gamma0 dJ, so expanding back to J = 1 cools to T0 exp(-0.01 gamma0)).
TEST(FeatureThermalOverride, PerSegmentModeReplacesThePathsForThatSegment) {
  const auto r = run(copper("0") + "Path\n Ramp 1e-5 F11 0.99 thermal isothermal\n Ramp 1e-5 F11 1\nDone\n");
  for (const auto& row : r.rows) {
    if (row.segment == 0) {
      EXPECT_NEAR(row.state.T, T0, 1e-9 * T0) << "t = " << row.state.t;
    }
  }
  EXPECT_NEAR(r.rows.back().state.T / (T0 * std::exp(-0.01 * gamma0)), 1.0, 1e-9);
}

// ------------------------------------------------------------------ found by mutation testing
// The tests below kill mutants of tools/mutation/mutants.json that the rest of the suite let live
// (tools/mutation/README.md): each checks a closed form or a symmetry the mutated line would break.

// ep0jc under `incremental`: its return map evaluates sigma_y at the step's rate through the
// Johnson-Cook rate factor (the continuous integrators invert the law with rateForStress instead, so
// the test above cannot see a wrong rate factor).  Same steady flow and closed form as above:
// seq = A [1 + C ln(alpha-dot/ep0)], alpha-dot = (2/3)|L11|.  Kills jc-ep0-dropped.
// 1e-6: in steady flow the implicit return holds seq = A R(d alpha/dt) a step; the midpoint strain
// increment 2 tanh(L dt/2) differs from L dt by (L dt)^2/12 ~ 1e-9.
TEST(FeatureJohnsonCook, Ep0jcSetsTheRateTermsReferenceIncremental) { checkEp0Closedform("incremental", 1e-6); }

// Stress targets under Rotation with a shear stress in the path frame: the frame terms of
// d/dt (R^T sigma R) are R^T [sigma, Omega] R, zero on the diagonal while the base stress is diagonal
// (FeatureRotation above), but 2 omega sxy on syy here.  Simple shear F12 with syy = szz = 0 held, one
// turn about z (and x, y): the rotated run must meet the targets in the rotating frame and equal the
// unrotated run there (objectivity).  Kills ode-sigma-base-frame.
TEST(FeatureRotation, ShearStressTargetsApplyInTheRotatingFrame) {
  const std::string law = " hardening Linear\n yield 120\n Ep 1000\n";
  const std::string segs = " Output rows 11\n Ramp 1e-4 F12 0.02 syy 0 szz 0\nDone\n";
  const double rate = 2.0 * std::numbers::pi / 1e-4;
  const auto b = run(copper("48000", law) + "Path\n" + segs);
  EXPECT_GT(std::abs(b.rows.back().state.s(0, 1)), 50e6);  // the shear stress the frame terms carry
  for (int axis = 0; axis < 3; ++axis) {
    const auto a = run(copper("48000", law) + "Path\n Rotation " + fmt(rate) + " axis " + "xyz"[axis] + "\n" + segs);
    ASSERT_EQ(a.rows.size(), b.rows.size());
    const mgd::Vec3 n = mgd::Vec3::Unit(axis);
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      const auto& sa = a.rows[i].state;
      const mgd::Mat3 R = Eigen::AngleAxisd(rate * sa.t, n).toRotationMatrix();
      const mgd::Mat3 local = R.transpose() * sa.sigma() * R;
      // 1e3 Pa: 1e-6 of the stress scale, as in FeatureRotation.
      EXPECT_NEAR(local(1, 1), 0.0, 1e3) << "axis " << axis << ", t = " << sa.t;
      EXPECT_NEAR(local(2, 2), 0.0, 1e3) << "axis " << axis << ", t = " << sa.t;
      EXPECT_LT((local - b.rows[i].state.sigma()).cwiseAbs().maxCoeff(), 1e3) << "axis " << axis << ", t = " << sa.t;
    }
  }
}

// Objectivity of `incremental` (Hughes-Winget rotation of the deviator, SPEC §3.5): a uniaxial
// compression under one turn about z must give, in the rotating frame, the unrotated run's deviator;
// a wrong-sense rotation mixes sxx and syy by twice the turn (~100 MPa).  What is left is the step's
// first-order error (the strain and spin increments of a rotating F are taken at the midpoint): 0.044
// MPa at 10000 steps here, so the checks are < 1e-3 of the yield stress and a 4x smaller difference at
// 4x the steps.  Kills mg-jaumann-frame.
TEST(FeatureRotation, IncrementalIsObjective) {
  const std::string material = copper("48000", " hardening Linear\n yield 120\n Ep 1000\n");
  const std::string segs = " Output rows 11\n Ramp 1e-4 F11 0.97\nDone\n";
  const double rate = 2.0 * std::numbers::pi / 1e-4, Y = 120e6;
  double worst[2] = {0.0, 0.0};
  for (int k = 0; k < 2; ++k) {
    mgd::RunOptions opt;
    opt.integrator = "incremental";
    opt.steps = k == 0 ? 10000 : 40000;
    const auto b = mgd::runScene(mgd::parseScene(material + "Path\n" + segs, "b.path"), opt).result;
    const auto a =
        mgd::runScene(mgd::parseScene(material + "Path\n Rotation " + fmt(rate) + " axis z\n" + segs, "a.path"), opt).result;
    ASSERT_TRUE(a.ok && b.ok);
    ASSERT_EQ(a.rows.size(), b.rows.size());
    EXPECT_GT(b.rows.back().state.alpha, 1e-3);
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      const auto& sa = a.rows[i].state;
      const mgd::Mat3 R = Eigen::AngleAxisd(rate * sa.t, mgd::Vec3::UnitZ()).toRotationMatrix();
      worst[k] = std::max(worst[k], (R.transpose() * sa.s * R - b.rows[i].state.s).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst[0], 1e-3 * Y);
  EXPECT_NEAR(worst[0] / worst[1], 4.0, 0.5);  // first order in the step
}

// HEMGEOS plastic strain (the CSV's ep columns): the Hencky measure eps_p = (ln B_bar - ln Be_bar)/2,
// built here from the row's F and deviator alone.  Uniaxial strain keeps everything diagonal:
// ln B_bar = ln(J^(-2/3) F_ii^2); Be_bar = J s/G + x I with det Be_bar = 1 (s = G dev(Be_bar)/J), x by
// Newton on the cubic.  Also, for this proportional loading, sqrt(2/3 eps_p:eps_p) = alpha to the
// order of the elastic strain times the plastic strain (< 1 %).  Kills he-hencky-half.
TEST(FeatureHemgeos, PlasticStrainIsHalfTheLogOfBbarOverBeBar) {
  const double G = 48e9;
  const auto r = run(copper("48000", " hardening Linear\n yield 120\n Ep 1000\n", "HEMGEOSMaterial") +
                     "Path\n Output rows 6\n Ramp 1e-4 F11 0.95\nDone\n");
  const auto& s = r.rows.back().state;
  ASSERT_GT(s.alpha, 0.01);
  const double J = s.F.determinant();
  double d[3], x = 1.0;
  for (int i = 0; i < 3; ++i) d[i] = J * s.s(i, i) / G;
  for (int k = 0; k < 50; ++k) {
    const double g = (d[0] + x) * (d[1] + x) * (d[2] + x) - 1.0;
    const double dg = (d[1] + x) * (d[2] + x) + (d[0] + x) * (d[2] + x) + (d[0] + x) * (d[1] + x);
    x -= g / dg;
  }
  double norm2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double Bbar = std::pow(J, -2.0 / 3.0) * s.F(i, i) * s.F(i, i);
    const double ep = 0.5 * (std::log(Bbar) - std::log(d[i] + x));
    EXPECT_NEAR(s.plasticStrain(i, i), ep, 1e-9) << "component " << i;
    norm2 += ep * ep;
  }
  EXPECT_NEAR(std::sqrt(2.0 / 3.0 * norm2) / s.alpha, 1.0, 1e-2);
}

}  // namespace

// ------------------------------------------------------------------ the run's events (issue 15 item 5)
// Ideal plasticity (Linear, Ep = 0, no rate or T dependence) in uniaxial strain, hypoelastic Jaumann with
// W = 0: s11 = (4/3) G ln F11 while elastic, so seq = 2G |ln F11| (closed form).  Loading F11: 1 -> 0.99 in
// 1e-4 s, then back to 1 in 1e-4 s:
//   yield onset at |ln F11| = Y/(2G):           t_y = (1 - exp(-Y/(2G))) / 100 /s
//   unloading where the rate reverses:           t = 1e-4 s
//   re-yield in reverse after Delta ln F11 = Y/G: t_r = 1e-4 + 0.99 (exp(Y/G) - 1) / 100 /s
TEST(FeatureEvents, YieldUnloadReyieldAtClosedFormTimes) {
  const double Y = 100e6, G = 48000e6;
  const double ty = (1.0 - std::exp(-Y / (2.0 * G))) / 100.0;
  const double tr = 1e-4 + 0.99 * (std::exp(Y / G) - 1.0) / 100.0;
  const std::string text = copper("48000", " hardening \"Linear\"\n yield 100\n Ep 0\n") +
                           "Path\n Output rows 11\n Ramp 1e-4 F11 0.99\n Ramp 1e-4 F11 1\nDone\n";
  for (const std::string integ : {"cvode-bdf", "cvode-adams", "arkode-erk", "arkode-dirk", "incremental"}) {
    const auto r = run(text, integ);
    std::vector<std::string> names;
    for (const auto& e : r.events.events) names.push_back(e.name);
    const std::vector<std::string> want = {"yield onset", "segment end", "unloading", "re-yield", "segment end"};
    ASSERT_EQ(names, want) << integ;
    // incremental: at the end of the step it happens in (2e-4 s / 10000 steps); SUNDIALS: a located root.
    const double tol = integ == "incremental" ? 2.1e-8 : 1e-11;
    EXPECT_NEAR(r.events.events[0].t, ty, tol) << integ;
    EXPECT_EQ(r.events.events[0].segment, 0u);
    EXPECT_NEAR(r.events.events[1].t, 1e-4, 1e-18) << integ;
    EXPECT_NEAR(r.events.events[2].t, 1e-4, integ == "incremental" ? 2.1e-8 : 1e-18) << integ;
    EXPECT_EQ(r.events.events[2].segment, 1u);
    EXPECT_NEAR(r.events.events[3].t, tr, tol) << integ;
    EXPECT_NEAR(r.events.events[4].t, 2e-4, 1e-18) << integ;
  }
}

// A shock is an event at its row's time; the material yields in it (the jump exceeds the HEL).  Up = 200 m/s
// is below overdrive: the shock splits, and the precursor is an event at its own row's time before it.
TEST(FeatureEvents, ShockAndYieldInTheJump) {
  const auto r = run(copper("48000", " hardening \"Linear\"\n yield 100\n Ep 0\n") +
                     "Path\n Output rows 11\n Shock up 200\n Hold 1e-6\nDone\n");
  ASSERT_GE(r.events.events.size(), 4u);
  std::vector<double> shockTimes;
  for (const auto& row : r.rows)
    if (row.shock) shockTimes.push_back(row.state.t);
  ASSERT_EQ(shockTimes.size(), 2u);
  EXPECT_EQ(r.events.events[0].name, "shock precursor");
  EXPECT_EQ(r.events.events[0].t, shockTimes[0]);
  EXPECT_EQ(r.events.events[1].name, "shock");
  EXPECT_EQ(r.events.events[1].t, shockTimes[1]);
  EXPECT_EQ(r.events.events[2].name, "yield onset");
  EXPECT_EQ(r.events.events[3].name, "segment end");
}
