// Radial return (SPEC §3.5): the root of g(x) = seq_trial - 3G x - sigma_y(alpha_n + x, x/dt), and its
// exactness for linear hardening (tests/data/README.md §5f).
#include <gtest/gtest.h>

#include <cmath>

#include "mgd/material/mgeos.hpp"

namespace {

constexpr double G = 48e9;

/// Copper-like Johnson-Cook (A 90 MPa, C 0.025, Tm 1356 K, m 1.09) with the given hardening B, n.
mgd::JohnsonCookHardening copperJC(double B, double n) {
  mgd::JohnsonCookHardening jc;
  jc.A = 90e6;
  jc.B = B;
  jc.n = n;
  jc.C = 0.025;
  jc.Tm = 1356.0;
  jc.m = 1.09;
  return jc;
}

TEST(RadialReturn, LinearClosedForm) {
  mgd::LinearHardening lin;
  lin.yield = 120e6;
  lin.Ep = 1e9;
  const mgd::HardeningLaw law = lin;
  const double seqTrial = 500e6;
  const auto r = mgd::radialReturn(law, seqTrial, G, {0.01, 0.0, 298.0, 0.0, 1.0}, 1e-6);
  const double f = seqTrial - (120e6 + 1e9 * 0.01);
  EXPECT_DOUBLE_EQ(r.dAlpha, f / (3 * G + 1e9));
  // On the yield surface afterwards: seq = sigma_y(alpha_n + dAlpha).
  EXPECT_NEAR(seqTrial - 3 * G * r.dAlpha, 120e6 + 1e9 * (0.01 + r.dAlpha), 1e-6);
}

TEST(RadialReturn, JohnsonCookRateDependentRoot) {
  const mgd::JohnsonCookHardening jc = copperJC(292e6, 0.31);
  const mgd::HardeningLaw law = jc;
  for (double dt : {1e-9, 1e-6, 1e-3})
    for (double alphaN : {0.0, 0.05}) {
      const double seqTrial = 400e6;
      const mgd::FlowArgs start{alphaN, 0.0, 350.0, 0.0, 1.0};
      const auto r = mgd::radialReturn(law, seqTrial, G, start, dt);
      ASSERT_TRUE(r.converged);
      ASSERT_GT(r.dAlpha, 0.0);
      const mgd::FlowArgs end{alphaN + r.dAlpha, r.dAlpha / dt, 350.0, 0.0, 1.0};
      EXPECT_NEAR(seqTrial - 3 * G * r.dAlpha, jc.flowStress(end), 1e-9 * seqTrial)
          << "dt = " << dt << ", alpha_n = " << alphaN;
    }
}

TEST(RadialReturn, MeltRelaxesTheDeviator) {
  mgd::JohnsonCookHardening jc;
  jc.A = 90e6;
  jc.Tm = 1356.0;
  const mgd::HardeningLaw law = jc;
  const auto r = mgd::radialReturn(law, 300e6, G, {0.1, 0.0, 1400.0, 0.0, 1.0}, 1e-6);
  EXPECT_DOUBLE_EQ(r.dAlpha, 300e6 / (3 * G));
}

// The flow of a step that unloads a point from viscoplastic overstress (overstressRelaxation): for
// Johnson-Cook without hardening (B = 0) at T = Tref, sigma_y = A (1 + C ln(r/ep0)) above ep0, so with
// x = (seq - A)/(C A) the rate is r = ep0 e^x and d seq/dt = -3G (u + r) integrates in closed form
// (k = 3G/(C A)):  t(x) = [(x_n - x) - ln((u + ep0 e^x_n)/(u + ep0 e^x))]/(k u),
// alpha(x) = ln((u + ep0 e^x_n)/(u + ep0 e^x))/k, the relaxation ending at x = 0 (seq = A).
TEST(OverstressRelaxation, JohnsonCookClosedForm) {
  mgd::JohnsonCookHardening jc = copperJC(0.0, 1.0);
  jc.ep0 = 1.0;
  jc.Tref = 298.0;
  const mgd::HardeningLaw law = jc;
  const mgd::FlowArgs start{0.01, 0.0, 298.0, 0.0, 1.0};
  const double k = 3.0 * G / (jc.C * jc.A), rStart = 1e4, u = 100.0;
  const double xStart = std::log(rStart / jc.ep0), seqStart = jc.A * (1.0 + jc.C * xStart);
  auto timeTo = [&](double x) {
    return ((xStart - x) - std::log((u + jc.ep0 * std::exp(xStart)) / (u + jc.ep0 * std::exp(x)))) / (k * u);
  };
  auto alphaTo = [&](double x) { return std::log((u + jc.ep0 * std::exp(xStart)) / (u + jc.ep0 * std::exp(x))) / k; };
  // A step longer than the relaxation (t(0) = 7.2e-7 s): the whole of it, then elastic unloading.
  {
    const double dt = 1e-6;
    ASSERT_LT(timeTo(0.0), dt);
    const double dAlpha = mgd::overstressRelaxation(law, seqStart, seqStart - 3.0 * G * u * dt, G, start, dt);
    EXPECT_NEAR(dAlpha, alphaTo(0.0), 1e-6 * alphaTo(0.0));
  }
  // A step shorter than the relaxation: it ends at the x where t(x) = dt (bisection on the closed form).
  for (double dt : {2e-7, 1e-8, 1e-10}) {
    double lo = 0.0, hi = xStart;
    for (int i = 0; i < 200; ++i) (timeTo(0.5 * (lo + hi)) > dt ? lo : hi) = 0.5 * (lo + hi);
    const double expected = alphaTo(0.5 * (lo + hi));
    const double dAlpha = mgd::overstressRelaxation(law, seqStart, seqStart - 3.0 * G * u * dt, G, start, dt);
    EXPECT_NEAR(dAlpha, expected, 1e-6 * expected) << "dt = " << dt;
  }
  // Loading (the trial above the start) is not a relaxation.
  EXPECT_EQ(mgd::overstressRelaxation(law, seqStart, seqStart + 1e6, G, start, 1e-7), 0.0);
}

// Exactness for linear hardening, any step size: drive uniaxial strain F11: 1 -> 1 - 0.005 in N steps
// with G and H constant.  The closed form (tests/data/README.md §5e) is sigma_eq = Y0 + H (2G e - Y0)/(3G + H),
// alpha = (2G e - Y0)/(3G + H), with e the accumulated axial strain increment the scheme applies,
// e = sum (F_k - F_{k+1}) / ((F_k + F_{k+1})/2) (midpoint velocity gradient, SPEC kinematics).
TEST(RadialReturn, LinearHardeningExactForAnyStepCount) {
  mgd::MaterialSpec m;
  m.id = "cu";
  m.eos.rho0 = 8960.0;
  m.eos.C0 = 3933.0;
  m.eos.S1 = 1.5;
  m.eos.gamma0 = 1.99;
  m.G = G;
  m.Cv = 385.0;
  mgd::LinearHardening lin;
  lin.yield = 120e6;
  lin.Ep = 1e9;
  m.hardening = lin;
  const mgd::MGEOSModel model(m, 298.0);
  for (int N : {1, 7, 100, 1000}) {
    mgd::PointState s = model.initialState(), next;
    double e = 0.0;
    for (int k = 0; k < N; ++k) {
      const double Fa = 1.0 - 0.005 * k / N, Fb = 1.0 - 0.005 * (k + 1) / N;
      e += (Fa - Fb) / (0.5 * (Fa + Fb));
      mgd::Mat3 F = mgd::Mat3::Identity();
      F(0, 0) = Fb;
      ASSERT_TRUE(model.incrementalStep(s, F, 1e-6 / N, {}, next).ok());
      s = next;
    }
    const double H = 1e9, Y0 = 120e6;
    EXPECT_NEAR(s.alpha, (2 * G * e - Y0) / (3 * G + H), 1e-12) << "N = " << N;
    EXPECT_NEAR(mgd::vonMises(s.s) / (Y0 + H * (2 * G * e - Y0) / (3 * G + H)), 1.0, 1e-12) << "N = " << N;
  }
}

}  // namespace
