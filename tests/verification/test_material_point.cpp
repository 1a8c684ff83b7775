// Verification of whole runs of the incremental integrator against closed forms
// (tests/data/README.md §5b isentrope, §5d adiabatic heating, §5e uniaxial strain HEL, 2Y/3 offset
// and linear hardening), the isothermal mode against an independent RK4 quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mgd/run/driver.hpp"
#include "mgd/io/scene.hpp"

namespace {

// Seed copper EOS and G with a hardening block supplied by the test.
std::string copper(const std::string& G, const std::string& hardening) {
  return "Material \"cu\",\"Copper\",\"MGEOSMaterial\"\n C0 3933\n S1 1.5\n gamma0 1.99\n rho 8.96\n G " + G +
         "\n Cv 385\n" + hardening + "Done\n";
}

mgd::RunResult run(const std::string& text, long steps) {
  const mgd::Scene scene = mgd::parseScene(text, "test.path");
  mgd::RunOptions opt;
  opt.integrator = "incremental";
  opt.steps = steps;
  auto rep = mgd::runScene(scene, opt);
  EXPECT_TRUE(rep.result.ok) << rep.result.failure;
  return rep.result;
}

constexpr double T0 = 298.0, gamma0 = 1.99, rho0 = 8960.0;

TEST(Isentrope, StrengthlessUniaxialStrainToEta01) {
  // G = 0, adiabatic: reversible, so T = T0 exp(gamma0 eta) exactly (363.6142 K at eta = 0.1) and
  // U, p follow the isentrope of tests/data/README.md §5b: U_s = 9.538203e4 J/kg, p_s = 18.975052 GPa at eta = 0.1.
  // First-order scheme, 20000 steps: tolerance 1e-4 relative.
  const auto r = run(copper("0", "") + "Path\n Output rows 11\n Ramp 1e-4 F11 0.9\nDone\n", 20000);
  const auto& s = r.rows.back().state;
  EXPECT_NEAR(s.T / (T0 * std::exp(gamma0 * 0.1)), 1.0, 1e-4);
  EXPECT_NEAR(s.T, 363.6142, 0.04);
  EXPECT_NEAR(s.U / 9.538203e4, 1.0, 1e-4);
  EXPECT_NEAR(s.p / 18.975052e9, 1.0, 1e-4);
  EXPECT_DOUBLE_EQ(s.alpha, 0.0);
}

TEST(AdiabaticHeating, ElasticCompressionFollowsExponential) {
  // tests/data/README.md §5d: T = T0 exp(gamma0 (1 - J)) for any deviatoric part: J = 0.99 -> 303.9896 K.
  const auto r = run(copper("48000", "") + "Path\n Ramp 1e-5 F11 0.99\nDone\n", 10000);
  EXPECT_NEAR(r.rows.back().state.T, 303.9896, 2e-3);
}

TEST(UniaxialStrain, HELAndTwoThirdsYieldOffset) {
  // Elastic-perfectly plastic, Y = 120 MPa (tests/data/README.md §5e): yield at |eps| = Y/(2G) = 1.25e-3 with
  // |sigma_x| = 253.6823 MPa (MG pressure, U = 0); afterwards -sigma_x - p = 2Y/3 = 80 MPa exactly.
  const auto r = run(copper("48000", " hardening \"Linear\"\n yield 120\n") +
                         "Path\n Output every\n Ramp 1e-5 F11 0.99\nDone\n",
                     20000);
  double helElastic = 0.0;
  int plasticRows = 0;
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    const double sxx = s.sigma()(0, 0);
    if (s.alpha == 0.0) {
      helElastic = std::max(helElastic, -sxx);
    } else {
      ++plasticRows;
      EXPECT_NEAR(-sxx - s.p, 80e6, 1e-7 * 80e6) << "t = " << s.t;
    }
  }
  EXPECT_GT(plasticRows, 1000);
  // The last elastic row lies within one step (1e-6 strain, ~0.2 MPa) below the HEL; the closed form
  // neglects U (0.3 MPa) and uses small strain: 2e-3 relative.
  EXPECT_NEAR(helElastic / 253.6823e6, 1.0, 2e-3);
}

TEST(UniaxialStrain, LinearHardeningClosedForm) {
  // tests/data/README.md §5e: sigma_eq = Y0 + H (2G|e| - Y0)/(3G + H), alpha = (2G|e| - Y0)/(3G + H), Y0 = 120 MPa,
  // H = 1 GPa; |e| = 0.005 -> 122.4828 MPa.  The scheme integrates D, so e = -ln F11 here.
  const auto r = run(copper("48000", " hardening \"Linear\"\n yield 120\n Ep 1000\n") +
                         "Path\n Ramp 1e-5 F11 0.995\nDone\n",
                     10000);
  const auto& s = r.rows.back().state;
  const double e = -std::log(0.995), G = 48e9, H = 1e9, Y0 = 120e6;
  EXPECT_NEAR(s.alpha / ((2 * G * e - Y0) / (3 * G + H)), 1.0, 1e-6);
  EXPECT_NEAR(mgd::vonMises(s.s) / (Y0 + H * (2 * G * e - Y0) / (3 * G + H)), 1.0, 1e-8);
  EXPECT_NEAR(mgd::vonMises(s.s) / 1e6, 122.4828, 0.01);  // small-strain number of tests/data/README.md §5e
}

TEST(Isothermal, EnergyFollowsIndependentQuadrature) {
  // Isothermal, strengthless: dU/deta = p(eta, U)/rho0 - Cv gamma0 T0 (the heat that keeps T = T0
  // leaves U).  Reference: RK4 with 4000 steps on the seed EOS written out here.
  const auto r = run(copper("0", "") + "Path\n Thermal isothermal\n Ramp 1e-4 F11 0.9\nDone\n", 20000);
  const double C0 = 3933.0, S1 = 1.5, Cv = 385.0;
  auto dUdeta = [&](double eta, double U) {
    const double p = rho0 * (C0 * C0 * eta * (1 - gamma0 * eta / 2) / std::pow(1 - S1 * eta, 2) + gamma0 * U);
    return p / rho0 - Cv * gamma0 * T0;
  };
  double U = 0.0, eta = 0.0;
  const int n = 4000;
  const double h = 0.1 / n;
  for (int i = 0; i < n; ++i, eta += h) {
    const double k1 = dUdeta(eta, U), k2 = dUdeta(eta + h / 2, U + h / 2 * k1);
    const double k3 = dUdeta(eta + h / 2, U + h / 2 * k2), k4 = dUdeta(eta + h, U + h * k3);
    U += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const auto& s = r.rows.back().state;
  EXPECT_DOUBLE_EQ(s.T, T0);
  EXPECT_NEAR(s.U / U, 1.0, 1e-4);
  EXPECT_NEAR(s.q, -Cv * gamma0 * T0 * 0.1, 1e-9 * Cv * gamma0 * T0);  // heat removed: Cv gamma0 T0 eta
}

TEST(Dissipation, DefaultRuleAndTaylorQuinney) {
  // Perfect plasticity: the NairnMPM rule dissipates sigma_y(0) d alpha per unit current volume, i.e.
  // phi = integral (J/rho0) Y d alpha; Taylor-Quinney beta = 1 dissipates sigma_eq d alpha, the same
  // here because sigma_eq = Y on the yield surface.  The temperature rise above the isentropic part is phi/Cv.
  const std::string path = "Path\n Ramp 1e-5 F11 0.99\nDone\n";
  const auto a = run(copper("48000", " hardening \"Linear\"\n yield 120\n") + path, 10000);
  const auto b = run(copper("48000", " TaylorQuinney 1\n hardening \"Linear\"\n yield 120\n") + path, 10000);
  const auto& sa = a.rows.back().state;
  const auto& sb = b.rows.back().state;
  EXPECT_GT(sa.phi, 0.0);
  // J varies by 1 % along the path: phi = Y/rho0 * integral J d alpha within [J_end, 1] * Y alpha / rho0.
  EXPECT_LE(sa.phi, 120e6 * sa.alpha / rho0 * (1 + 1e-12));
  EXPECT_GE(sa.phi, 120e6 * sa.alpha / rho0 * 0.99);
  EXPECT_NEAR(sb.phi / sa.phi, 1.0, 1e-6);
  // T = T0 exp(gamma0 eta) + heat: the dissipated part, first order, phi/Cv (within 2 % for this small rise).
  const double Tisentropic = T0 * std::exp(gamma0 * 0.01);
  EXPECT_NEAR((sa.T - Tisentropic) / (sa.phi / 385.0), 1.0, 0.02);
}

}  // namespace
