// Hardening laws (SPEC §3.5, tests/data/README.md N3) against closed forms and the
// worked Johnson-Cook numbers of tests/data/README.md §5g (seed copper JC parameters).
#include <gtest/gtest.h>

#include <cmath>

#include "mgd/hardening/hardening.hpp"

namespace {

mgd::JohnsonCookHardening seedCopperJC() {
  mgd::JohnsonCookHardening jc;
  jc.A = 90e6;
  jc.B = 292e6;
  jc.n = 0.31;
  jc.C = 0.025;
  jc.ep0 = 1.0;
  jc.Tm = 1356.0;
  jc.m = 1.09;
  jc.Tref = 298.0;
  return jc;
}

mgd::FlowArgs at(double alpha, double rate, double T) { return {alpha, rate, T, 0.0, 1.0}; }

TEST(JohnsonCook, FlowStressWithoutRateOrSoftening) {
  // tests/data/README.md §5g: sigma = A + B eps^n at R = 1, Theta = 1: 233.015, 325.539, 382.000 MPa.
  const auto jc = seedCopperJC();
  EXPECT_NEAR(jc.flowStress(at(0.1, 1.0, 298.0)) / 1e6, 233.015, 5e-4);
  EXPECT_NEAR(jc.flowStress(at(0.5, 1.0, 298.0)) / 1e6, 325.539, 5e-4);
  EXPECT_NEAR(jc.flowStress(at(1.0, 1.0, 298.0)) / 1e6, 382.000, 5e-4);
  EXPECT_DOUBLE_EQ(jc.flowStress(at(0.0, 0.0, 298.0)), 90e6);
}

TEST(JohnsonCook, FlowStressWithSofteningAndRate) {
  // tests/data/README.md §5g, m = 1.09: (eps 0.5, T 332.7866 K) -> 317.6680 MPa; (1.0, 377.2919 K) -> 359.3257 MPa;
  // at 1000/s (R = 1.17269): (0.5, 338.7039 K) -> 370.8033 MPa.  Values carry 7 digits.
  const auto jc = seedCopperJC();
  EXPECT_NEAR(jc.flowStress(at(0.5, 1.0, 332.7866)) / 1e6, 317.6680, 2e-4);
  EXPECT_NEAR(jc.flowStress(at(1.0, 1.0, 377.2919)) / 1e6, 359.3257, 2e-4);
  EXPECT_NEAR(jc.rateFactor(1000.0), 1.17269, 5e-6);
  EXPECT_NEAR(jc.flowStress(at(0.5, 1000.0, 338.7039)) / 1e6, 370.8033, 2e-4);
}

TEST(JohnsonCook, RateConventions) {
  // SPEC §3.5: R = 1 below ep0.  NairnMPM (tests/data/README.md N3.4, N7.6): 1 + C ln(rate/ep0), floored at 0.5.
  auto jc = seedCopperJC();
  EXPECT_DOUBLE_EQ(jc.rateFactor(0.0), 1.0);
  EXPECT_DOUBLE_EQ(jc.rateFactor(0.5), 1.0);
  EXPECT_DOUBLE_EQ(jc.rateFactor(10.0), 1.0 + 0.025 * std::log(10.0));
  jc.nairnRateFloor = true;
  EXPECT_DOUBLE_EQ(jc.rateFactor(0.0), 0.5);
  EXPECT_DOUBLE_EQ(jc.rateFactor(1e-12), 0.5);  // 0.025 ln(1e-12) = -0.69 < -0.5: floor
  EXPECT_NEAR(jc.rateFactor(0.5), 1.0 + 0.025 * std::log(0.5), 1e-15);
  EXPECT_DOUBLE_EQ(jc.rateFactor(10.0), 1.0 + 0.025 * std::log(10.0));
}

TEST(JohnsonCook, ThermalFactorAndMelt) {
  const auto jc = seedCopperJC();
  EXPECT_DOUBLE_EQ(jc.thermalFactor(250.0), 1.0);  // T* < 0: no strengthening below Tref
  EXPECT_DOUBLE_EQ(jc.thermalFactor(298.0), 1.0);
  const double Ts = (827.0 - 298.0) / (1356.0 - 298.0);
  EXPECT_NEAR(jc.thermalFactor(827.0), 1.0 - std::pow(Ts, 1.09), 1e-15);
  EXPECT_DOUBLE_EQ(jc.flowStress(at(0.3, 100.0, 1356.0)), 0.0);  // T* = 1: melt
  EXPECT_DOUBLE_EQ(jc.flowStress(at(0.3, 100.0, 2000.0)), 0.0);
}

TEST(JohnsonCook, SlopesAgainstFiniteDifferences) {
  const auto jc = seedCopperJC();
  for (double alpha : {0.01, 0.2, 1.0})
    for (double rate : {5.0, 1e3, 1e6}) {
      const auto a = at(alpha, rate, 400.0);
      const auto d = jc.slopes(a);
      const double h = 1e-6 * alpha, hr = 1e-6 * rate;
      const double fdA = (jc.flowStress(at(alpha + h, rate, 400.0)) - jc.flowStress(at(alpha - h, rate, 400.0))) / (2 * h);
      const double fdR = (jc.flowStress(at(alpha, rate + hr, 400.0)) - jc.flowStress(at(alpha, rate - hr, 400.0))) / (2 * hr);
      EXPECT_NEAR(d.dAlpha / fdA, 1.0, 1e-6);
      EXPECT_NEAR(d.dRate / fdR, 1.0, 1e-6);
    }
  EXPECT_TRUE(std::isinf(jc.slopes(at(0.0, 0.0, 298.0)).dAlpha));  // n < 1: infinite at alpha = 0
}

TEST(LinearHardening, ClosedForm) {
  mgd::LinearHardening lin;
  lin.yield = 40e6;
  lin.Ep = 1500e6;
  EXPECT_DOUBLE_EQ(lin.flowStress(at(0.04, 0.0, 0.0)), 40e6 + 1500e6 * 0.04);
  EXPECT_DOUBLE_EQ(lin.slopes(at(0.04, 0.0, 0.0)).dAlpha, 1500e6);
  mgd::LinearHardening k;  // Khard form: yield (1 + Khard alpha)
  k.yield = 100e6;
  k.Khard = 2.0;
  EXPECT_DOUBLE_EQ(k.flowStress(at(0.5, 0.0, 0.0)), 200e6);
  k.Khard = -2.0;  // softening floored at yieldMin
  k.yieldMin = 20e6;
  EXPECT_DOUBLE_EQ(k.flowStress(at(0.45, 0.0, 0.0)), 20e6);
  EXPECT_DOUBLE_EQ(k.slopes(at(0.45, 0.0, 0.0)).dAlpha, 0.0);
}

TEST(NonlinearHardening, ClosedFormsAndSlopes) {
  mgd::NonlinearHardening nl;  // yield (1 + K alpha)^n
  nl.yield = 100e6;
  nl.Khard = 10.0;
  nl.nhard = 0.5;
  EXPECT_NEAR(nl.flowStress(at(0.3, 0, 0)), 100e6 * std::sqrt(4.0), 1e-6);
  const double h = 1e-7;
  EXPECT_NEAR(nl.slopes(at(0.3, 0, 0)).dAlpha,
              (nl.flowStress(at(0.3 + h, 0, 0)) - nl.flowStress(at(0.3 - h, 0, 0))) / (2 * h), 1e-3 * 1e8);
  mgd::Nonlinear2Hardening n2;  // yield (1 + K alpha^n)
  n2.yield = 100e6;
  n2.Khard = 10.0;
  n2.nhard = 0.5;
  EXPECT_NEAR(n2.flowStress(at(0.25, 0, 0)), 100e6 * (1.0 + 10.0 * 0.5), 1e-6);
  EXPECT_NEAR(n2.slopes(at(0.25, 0, 0)).dAlpha / ((n2.flowStress(at(0.25 + h, 0, 0)) - n2.flowStress(at(0.25 - h, 0, 0))) / (2 * h)),
              1.0, 1e-6);
  EXPECT_TRUE(std::isinf(n2.slopes(at(0.0, 0, 0)).dAlpha));
}

TEST(HardeningRegistry, NamesAndNumbers) {
  mgd::HardeningLaw law;
  ASSERT_TRUE(mgd::makeHardening("johnsoncook", law));
  EXPECT_EQ(mgd::hardeningName(law), "JohnsonCook");
  ASSERT_TRUE(mgd::makeHardening("1", law));
  EXPECT_EQ(mgd::hardeningName(law), "Linear");
  ASSERT_TRUE(mgd::makeHardening("6", law));
  EXPECT_EQ(mgd::hardeningName(law), "Nonlinear2");
  EXPECT_FALSE(mgd::makeHardening("JohnsonCok", law));
  ASSERT_TRUE(mgd::makeHardening("JohnsonCook", law));
  EXPECT_TRUE(mgd::setHardeningProperty(law, "AJC", 90.0));
  EXPECT_DOUBLE_EQ(std::get<mgd::JohnsonCookHardening>(law).A, 90e6);  // MPa -> Pa
  EXPECT_FALSE(mgd::setHardeningProperty(law, "yield", 90.0));
}

}  // namespace
