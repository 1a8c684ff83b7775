// SCGL and SL hardening (tests/data/README.md N3.5, N3.6; include/mgd/hardening/steinberg.hpp)
// against closed forms evaluated independently here, central finite differences and round trips.
// Parameters: the tungsten-like SCGL example of tests/data/README.md N6 (HypoTension.fmcmd: yield 2200, GPpG0 1e-5,
// GTpG0 -2.2e-4, yieldMax 4000, betahard 7.7, nhard .13) and, for SL, the same with the defaults
// C1SL .71e6, C2SL .012, Uk .31 and YP 1000 (or YP 3 from HETension.fmcmd).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mgd/hardening/hardening.hpp"
#include "mgd/hardening/steinberg.hpp"
#include "mgd/units.hpp"

namespace {

constexpr double kBoltzmann_eV = 8.617332478e-5;  // eV/K, the constant NairnMPM uses (tests/data/README.md N3.6)
constexpr double kInf = std::numeric_limits<double>::infinity();

template <class Law>
void setTungsten(Law& l) {
  l.yield = 2200e6;
  l.yieldMax = 4000e6;
  l.betahard = 7.7;
  l.nhard = 0.13;
  l.GPpG0 = 1e-5 * 1e-6;  // 1/MPa -> 1/Pa
  l.GTpG0 = -2.2e-4;
  l.Tref = 298.0;
}

mgd::SCGLHardening tungstenSCGL() {
  mgd::SCGLHardening l;
  setTungsten(l);
  return l;
}

mgd::SLHardening tungstenSL(double YP_MPa = 1000.0) {
  mgd::SLHardening l;
  setTungsten(l);
  l.UkOverk = 0.31 / kBoltzmann_eV;
  l.YP = YP_MPa * 1e6;
  l.C1 = 0.71e6;
  l.C2 = 0.012e6;
  return l;
}

// Independent closed forms (written out again here, not calling the law).
double shearRatioRef(const mgd::SteinbergCommon& l, double p, double T, double J) {
  // Steinberg-Cochran-Guinan: G/G0 = 1 + (G'_P/G0) p / eta^(1/3) + (G'_T/G0)(T - T0), eta = 1/J.
  const double eta = 1.0 / J;
  return std::max(0.0, 1.0 + l.GPpG0 * p / std::pow(eta, 1.0 / 3.0) + l.GTpG0 * (T - l.Tref));
}
double athermalRef(const mgd::SteinbergCommon& l, double alpha) {
  return std::min(l.yield * std::pow(1.0 + l.betahard * alpha, l.nhard), l.yieldMax);
}
double plasticRateRef(const mgd::SLHardening& l, double YT, double T) {
  // Steinberg-Lund: edot = 1/[(1/C1) exp((2 Uk/kT)(1 - Y_T/Y_P)^2) + C2/Y_T]
  const double UkOverkT = l.UkOverk / T;
  return 1.0 / (std::exp(2.0 * UkOverkT * std::pow(1.0 - YT / l.YP, 2)) / l.C1 + l.C2 / YT);
}

// The reference state of the flow-stress tests: alpha 0.05, T 400 K, p 10 GPa, J 0.9.
mgd::FlowArgs stateA(double rate = 0.0) { return {0.05, rate, 400.0, 1e10, 0.9}; }

::testing::AssertionResult relNear(double value, double expected, double rtol) {
  const double err = std::abs(value - expected);
  if (err <= rtol * std::abs(expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << value << " vs " << expected << ": relative error "
                                       << err / std::abs(expected) << " > " << rtol;
}

/// Central differences of f over each argument of a FlowArgs.
template <class F>
mgd::FlowSlopes centralDifferences(F f, const mgd::FlowArgs& a) {
  auto diff = [&](double mgd::FlowArgs::*m, double h) {
    mgd::FlowArgs up = a;
    mgd::FlowArgs dn = a;
    up.*m += h;
    dn.*m -= h;
    return (f(up) - f(dn)) / (2.0 * h);
  };
  mgd::FlowSlopes d;
  d.dAlpha = diff(&mgd::FlowArgs::alpha, 1e-6);
  d.dRate = a.alphaRate > 0.0 ? diff(&mgd::FlowArgs::alphaRate, 1e-5 * a.alphaRate) : 0.0;
  d.dT = diff(&mgd::FlowArgs::T, 1e-3);
  d.dP = diff(&mgd::FlowArgs::p, 1e5);
  d.dJ = diff(&mgd::FlowArgs::J, 1e-6);
  return d;
}

void expectSlopesMatch(const mgd::FlowSlopes& analytic, const mgd::FlowSlopes& fd, double rtol = 1e-6) {
  auto check = [&](double x, double y, const char* what) {
    if (y == 0.0) EXPECT_EQ(x, 0.0) << what;
    else EXPECT_TRUE(relNear(x, y, rtol)) << what;
  };
  check(analytic.dAlpha, fd.dAlpha, "dAlpha");
  check(analytic.dRate, fd.dRate, "dRate");
  check(analytic.dT, fd.dT, "dT");
  check(analytic.dP, fd.dP, "dP");
  check(analytic.dJ, fd.dJ, "dJ");
}

// ================================================================== SCGL

TEST(SCGL, ShearRatioTextbookForm) {
  // 1 + 1e-11/Pa * 1e10 Pa * 0.9^(1/3) - 2.2e-4/K * (400 - 298) K
  //   = 1 + 0.1 * 0.9654893846 - 0.02244 = 1.0741089385
  const auto l = tungstenSCGL();
  EXPECT_NEAR(l.shearRatio(stateA()), 1.0741089385, 1e-10);
  EXPECT_TRUE(relNear(l.shearRatio(stateA()), shearRatioRef(l, 1e10, 400.0, 0.9), 1e-15));
  // Not NairnMPM's J [1 + G'_P J p J^(1/3) + ...] (tests/data/README.md N7.5): that would be
  // 0.9 (1 + 0.1 * 0.9^(4/3) - 0.02244).
  EXPECT_GT(std::abs(l.shearRatio(stateA()) - 0.9 * (1.0 + 0.1 * std::pow(0.9, 4.0 / 3.0) - 0.02244)), 0.1);
  // Reference state: 1.
  EXPECT_DOUBLE_EQ(l.shearRatio({0.0, 0.0, 298.0, 0.0, 1.0}), 1.0);
}

TEST(SCGL, FlowStressClosedForm) {
  // sigma0 (1 + beta alpha)^n = 2200 MPa * (1 + 7.7 * 0.05)^0.13 = 2200 * 1.385^0.13 = 2200 * 1.0432501853
  //   = 2295.1504078 MPa (< yieldMax 4000), times G/G0 1.0741089385 -> 2465.2415681 MPa.
  const auto l = tungstenSCGL();
  const mgd::FlowArgs a = stateA();
  EXPECT_NEAR(l.flowStress(a) / 1e6, 2465.2415681, 1e-6);
  EXPECT_TRUE(relNear(l.flowStress(a), athermalRef(l, 0.05) * shearRatioRef(l, 1e10, 400.0, 0.9), 1e-14));
  EXPECT_DOUBLE_EQ(l.initialYield(), 2200e6);
  EXPECT_DOUBLE_EQ(l.flowStress({0.0, 0.0, 298.0, 0.0, 1.0}), l.initialYield());
  // Rate independent: the rate changes nothing.
  EXPECT_DOUBLE_EQ(l.flowStress(stateA(1e6)), l.flowStress(a));
  EXPECT_FALSE(l.rateDependent());
  EXPECT_TRUE(l.temperatureDependent());
  auto iso = l;
  iso.GTpG0 = 0.0;
  EXPECT_FALSE(iso.temperatureDependent());
}

TEST(SCGL, YieldMaxCap) {
  // 2200 (1 + 7.7 alpha)^0.13 = 4000 at alpha = ((4000/2200)^(1/0.13) - 1)/7.7 = 12.77398.
  const auto l = tungstenSCGL();
  const mgd::FlowArgs below{12.7, 0.0, 298.0, 0.0, 1.0};
  const mgd::FlowArgs above{12.9, 0.0, 298.0, 0.0, 1.0};
  // Below the cap (G/G0 = 1 at p = 0, T = Tref): the closed form 2200 (1 + 7.7 alpha)^0.13 MPa and its
  // slope 2200 * 0.13 * 7.7 (1 + 7.7 alpha)^(0.13 - 1), to round-off.
  EXPECT_NEAR(l.flowStress(below) / (2200e6 * std::pow(1.0 + 7.7 * 12.7, 0.13)), 1.0, 1e-14);
  EXPECT_LT(l.flowStress(below), 4000e6);
  EXPECT_NEAR(l.slopes(below).dAlpha / (2200e6 * 0.13 * 7.7 * std::pow(1.0 + 7.7 * 12.7, 0.13 - 1.0)), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(l.flowStress(above), 4000e6);
  EXPECT_DOUBLE_EQ(l.flowStress({20.0, 0.0, 400.0, 1e10, 0.9}), 4000e6 * 1.0741089384605629);
  EXPECT_EQ(l.slopes(above).dAlpha, 0.0);
  EXPECT_EQ(l.athermalSlope(20.0), 0.0);
}

TEST(SCGL, ShearRatioFlooredAtZero) {
  const auto l = tungstenSCGL();
  // 1 - 2.2e-4 * (5298 - 298) = 1 - 1.1 = -0.1 -> 0.
  const mgd::FlowArgs hot{0.05, 0.0, 5298.0, 0.0, 1.0};
  EXPECT_EQ(l.shearRatio(hot), 0.0);
  EXPECT_EQ(l.flowStress(hot), 0.0);
  const mgd::FlowSlopes d = l.slopes(hot);
  EXPECT_EQ(d.dAlpha, 0.0);
  EXPECT_EQ(d.dT, 0.0);
  EXPECT_EQ(d.dP, 0.0);
  EXPECT_EQ(d.dJ, 0.0);
  const mgd::FlowSlopes g = l.shearRatioSlopes(hot);
  EXPECT_EQ(g.dP, 0.0);
  EXPECT_EQ(g.dT, 0.0);
  EXPECT_EQ(g.dJ, 0.0);
  // Strong tension: 1 + 1e-11 * (-2e11) * 1.1^(1/3) < 0 -> 0.
  EXPECT_EQ(l.shearRatio({0.0, 0.0, 298.0, -2e11, 1.1}), 0.0);
}

TEST(SCGL, SlopesMatchFiniteDifferences) {
  const auto l = tungstenSCGL();
  const mgd::FlowArgs states[] = {stateA(), {0.3, 0.0, 250.0, -2e9, 1.05}, {0.0, 0.0, 600.0, 5e10, 0.7}};
  for (const mgd::FlowArgs& a : states) {
    SCOPED_TRACE(a.alpha);
    expectSlopesMatch(l.slopes(a), centralDifferences([&](const mgd::FlowArgs& b) { return l.flowStress(b); }, a));
    expectSlopesMatch(l.shearRatioSlopes(a),
                      centralDifferences([&](const mgd::FlowArgs& b) { return l.shearRatio(b); }, a));
  }
  // Closed forms: d(G/G0)/dp = G'_P J^(1/3), d/dT = G'_T, d/dJ = G'_P p J^(-2/3)/3.
  const mgd::FlowSlopes g = l.shearRatioSlopes(stateA());
  EXPECT_TRUE(relNear(g.dP, 1e-11 * std::cbrt(0.9), 1e-15));
  EXPECT_DOUBLE_EQ(g.dT, -2.2e-4);
  EXPECT_TRUE(relNear(g.dJ, 1e-11 * 1e10 / (3.0 * std::pow(0.9, 2.0 / 3.0)), 1e-14));
  EXPECT_EQ(l.slopes(stateA()).dRate, 0.0);
}

TEST(SCGL, ValidateYieldMax) {
  mgd::SCGLHardening l;  // NairnMPM's defaults: yield 2200, yieldMax 0 (tests/data/README.md N7.13)
  const std::string msg = l.validate();
  EXPECT_EQ(msg.rfind("yieldMax ", 0), 0u) << msg;
  EXPECT_NE(msg.find("less than the yield stress"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2200 MPa"), std::string::npos) << msg;
  l.yieldMax = 2200e6;  // equal is allowed (perfectly plastic once alpha > 0 when beta > 0)
  EXPECT_EQ(l.validate(), "");
  l.yieldMax = 4000e6;
  l.betahard = -1.0;
  EXPECT_EQ(l.validate().rfind("betahard must be >= 0", 0), 0u);
}

// ================================================================== SL

TEST(SL, PlasticRateClosedForm) {
  // T = 298 K: 2 Uk/(k T) = 2 * 0.31 / (8.617332478e-5 * 298) = 24.1436305036;
  // Y_T = 500 MPa: (1 - 0.5)^2 = 0.25, exp(6.0359076259) = 418.1781868, / 0.71e6 = 5.889833617e-4 s;
  // C2/Y_T = 0.012e6 Pa s / 500e6 Pa = 2.4e-5 s; edot = 1/(6.129833617e-4 s) = 1631.36565 /s.
  const auto l = tungstenSL();
  EXPECT_TRUE(relNear(l.plasticRate(500e6, 298.0), 1631.3656495570, 1e-12));
  EXPECT_TRUE(relNear(l.plasticRate(500e6, 298.0), plasticRateRef(l, 500e6, 298.0), 1e-14));
  EXPECT_TRUE(relNear(l.thermalStress(1631.3656495570, 298.0), 500e6, 1e-12));
  // The ends: edot(Y_Tmin = 0.01 MPa) = 1/(exp(24.14363 (1 - 1e-5)^2)/0.71e6 + 1.2) = 2.32279e-5 /s;
  // edot(Y_P) = 1/(1/0.71e6 + 0.012e6/1e9) = 74579.832 /s.
  const mgd::RateRange r = l.rateRange({0.0, 0.0, 298.0, 0.0, 1.0});
  EXPECT_TRUE(relNear(r.low, 2.3227926883e-5, 1e-9));
  EXPECT_TRUE(relNear(r.high, 74579.8319327731, 1e-12));
  EXPECT_DOUBLE_EQ(l.YTmin(), 1e4);
}

TEST(SL, FlowStressClosedForm) {
  const auto l = tungstenSL();
  const double rate = 1e3;
  const mgd::FlowArgs a = stateA(rate);
  const double YT = l.thermalStress(rate, 400.0);
  EXPECT_GT(YT, l.YTmin());
  EXPECT_LT(YT, l.YP);
  EXPECT_TRUE(relNear(plasticRateRef(l, YT, 400.0), rate, 1e-12));
  // [2295.1504078 MPa + Y_T] * 1.0741089385
  EXPECT_TRUE(relNear(l.flowStress(a), (athermalRef(l, 0.05) + YT) * shearRatioRef(l, 1e10, 400.0, 0.9), 1e-14));
  EXPECT_TRUE(relNear(l.flowStress(a), (2295.1504078e6 + YT) * 1.0741089385, 1e-10));
  // Rate 0 -> Y_Tmin; rate +inf -> Y_P.
  const double GA = shearRatioRef(l, 1e10, 400.0, 0.9);
  EXPECT_TRUE(relNear(l.flowStress(stateA(0.0)), (athermalRef(l, 0.05) + 1e4) * GA, 1e-14));
  EXPECT_TRUE(relNear(l.flowStress(stateA(kInf)), (athermalRef(l, 0.05) + 1e9) * GA, 1e-14));
  EXPECT_EQ(l.thermalStress(kInf, 400.0), l.YP);
  EXPECT_DOUBLE_EQ(l.initialYield(), 2200e6 + 1e4);
  EXPECT_DOUBLE_EQ(l.flowStress({0.0, 0.0, 298.0, 0.0, 1.0}), l.initialYield());
  EXPECT_TRUE(l.rateDependent());
  EXPECT_TRUE(l.temperatureDependent());
  // The cap applies to the athermal part only: alpha 20 -> 4000 MPa + Y_T.
  EXPECT_TRUE(relNear(l.flowStress({20.0, rate, 298.0, 0.0, 1.0}), 4000e6 + l.thermalStress(rate, 298.0), 1e-15));
}

TEST(SL, ThermalStressClampsOutsideTheRange) {
  const auto l = tungstenSL();
  for (double T : {150.0, 298.0, 1200.0}) {
    const mgd::RateRange r = l.rateRange({0.0, 0.0, T, 0.0, 1.0});
    EXPECT_EQ(l.thermalStress(0.0, T), l.YTmin());
    EXPECT_EQ(l.thermalStress(0.5 * r.low, T), l.YTmin());
    EXPECT_EQ(l.thermalStress(r.low, T), l.YTmin());
    EXPECT_EQ(l.thermalStress(r.high, T), l.YP);
    EXPECT_EQ(l.thermalStress(2.0 * r.high, T), l.YP);
    EXPECT_EQ(l.thermalStress(kInf, T), l.YP);
    // plasticRate clamps its argument, so it is constant outside [Y_Tmin, Y_P].
    EXPECT_EQ(l.plasticRate(1.0, T), r.low);
    EXPECT_EQ(l.plasticRate(2.0 * l.YP, T), r.high);
    // rate slope 0 outside the range; T slope only through G/G0 there.
    for (double rate : {0.5 * r.low, 2.0 * r.high}) {
      const mgd::FlowArgs a{0.05, rate, T, 0.0, 1.0};
      const mgd::FlowSlopes d = l.slopes(a);
      EXPECT_EQ(d.dRate, 0.0);
      EXPECT_TRUE(relNear(d.dT, (athermalRef(l, 0.05) + l.thermalStress(rate, T)) * l.GTpG0, 1e-14));
    }
  }
}

TEST(SL, RateInversionRoundTrips) {
  std::vector<mgd::SLHardening> laws = {tungstenSL(1000.0), tungstenSL(3.0)};
  laws.push_back(tungstenSL(1000.0));
  laws.back().C2 = 0.0;  // pure thermal activation: d edot/dY_T = 0 at Y_P
  int n = 0;
  for (const auto& l : laws) {
    for (double T : {150.0, 298.0, 600.0, 1200.0}) {
      const mgd::RateRange r = l.rateRange({0.0, 0.0, T, 0.0, 1.0});
      ASSERT_LT(r.low, r.high);
      // plasticRate(thermalStress(rate)) == rate, rates log-spaced strictly inside the range.
      const int kRates = 41;
      for (int i = 0; i < kRates; ++i) {
        const double f = (i + 0.5) / kRates;
        const double rate = std::exp(std::log(r.low) + f * (std::log(r.high) - std::log(r.low)));
        const double YT = l.thermalStress(rate, T);
        EXPECT_TRUE(relNear(l.plasticRate(YT, T), rate, 1e-12)) << "YP " << l.YP << " T " << T << " rate " << rate;
        ++n;
      }
      // thermalStress(plasticRate(Y)) == Y, Y log-spaced in (Y_Tmin, Y_P).  Near Y_Tmin the inverse is
      // ill-conditioned (d ln Y/d ln edot ~ 1/(2 a Y/Y_P) ~ 1e3), so the tolerance is 1e-10.
      for (int i = 1; i < 20; ++i) {
        const double Y = l.YTmin() * std::pow(1e5, i / 20.0);
        EXPECT_TRUE(relNear(l.thermalStress(l.plasticRate(Y, T), T), Y, 1e-10))
            << "YP " << l.YP << " T " << T << " Y " << Y;
      }
      // rateForStress(flowStress(a), a) == a.alphaRate, to the rounding of seq (a few ulps of a stress
      // dominated by the athermal 2.3 GPa) carried through d ln(rate)/d seq = 1/(rate d sigma_y/d rate).
      for (double f : {0.1, 0.5, 0.9}) {
        const double rate = std::exp(std::log(r.low) + f * (std::log(r.high) - std::log(r.low)));
        const mgd::FlowArgs a{0.05, rate, T, 3e9, 0.95};
        const double seq = l.flowStress(a);
        const double tol = 1e-12 + 16.0 * std::numeric_limits<double>::epsilon() * seq / (rate * l.slopes(a).dRate);
        EXPECT_TRUE(relNear(l.rateForStress(seq, a), rate, tol)) << "T " << T << " rate " << rate;
      }
    }
  }
  EXPECT_EQ(n, 3 * 4 * 41);
}

TEST(SL, RateForStressClampsAndMatchesTheRegistry) {
  const auto l = tungstenSL();
  const mgd::FlowArgs a = stateA(1e3);
  const mgd::RateRange r = l.rateRange(a);
  const double G = l.shearRatio(a);
  // Below the static surface -> the low end; above the capped one -> the high end.
  EXPECT_EQ(l.rateForStress(0.5 * athermalRef(l, a.alpha) * G, a), r.low);
  EXPECT_EQ(l.rateForStress((athermalRef(l, a.alpha) + 2.0 * l.YP) * G, a), r.high);
  // Closed form: Y_T = seq/G - athermal = 300 MPa -> edot(300 MPa, 400 K).
  const double seq = (athermalRef(l, a.alpha) + 300e6) * G;
  EXPECT_TRUE(relNear(l.rateForStress(seq, a), plasticRateRef(l, 300e6, 400.0), 1e-12));
  // Through the HardeningLaw free functions.
  const mgd::HardeningLaw law = l;
  EXPECT_TRUE(relNear(mgd::rateForStress(law, seq, a), plasticRateRef(l, 300e6, 400.0), 1e-12));
  EXPECT_EQ(mgd::rateRange(law, a).low, r.low);
  EXPECT_EQ(mgd::rateRange(law, a).high, r.high);
  EXPECT_EQ(mgd::shearRatio(law, a), G);
  EXPECT_EQ(mgd::shearRatioSlopes(law, a).dJ, l.shearRatioSlopes(a).dJ);
  EXPECT_TRUE(mgd::isRateDependent(law));
}

TEST(SL, SlopesMatchFiniteDifferences) {
  for (const auto& l : {tungstenSL(1000.0), tungstenSL(3.0)}) {
    for (double T : {200.0, 400.0, 900.0}) {
      const mgd::RateRange r = l.rateRange({0.0, 0.0, T, 0.0, 1.0});
      for (double f : {0.2, 0.6, 0.95}) {
        const double rate = std::exp(std::log(r.low) + f * (std::log(r.high) - std::log(r.low)));
        const mgd::FlowArgs a{0.05, rate, T, 1e10, 0.9};
        SCOPED_TRACE(testing::Message() << "YP " << l.YP << " T " << T << " rate " << rate);
        // The thermal part alone: dY_T/drate and dY_T/dT at fixed rate.
        double dYrate = 0.0;
        double dYT = 0.0;
        l.thermalStressSlopes(rate, T, dYrate, dYT);
        const double hr = 1e-5 * rate;
        const double fdRate = (l.thermalStress(rate + hr, T) - l.thermalStress(rate - hr, T)) / (2.0 * hr);
        EXPECT_TRUE(relNear(dYrate, fdRate, 1e-6));
        EXPECT_TRUE(relNear(dYT, (l.thermalStress(rate, T + 1e-3) - l.thermalStress(rate, T - 1e-3)) / 2e-3, 1e-6));
        EXPECT_GT(dYrate, 0.0);
        EXPECT_LT(dYT, 0.0);  // Y_T falls with T at fixed rate
        // The flow stress: sigma_y = (athermal + Y_T) G/G0.
        const mgd::FlowSlopes d = l.slopes(a);
        const double G = l.shearRatio(a);
        const double Y = athermalRef(l, a.alpha) + l.thermalStress(rate, T);
        EXPECT_TRUE(relNear(d.dRate, G * dYrate, 1e-14));
        EXPECT_TRUE(relNear(d.dT, G * dYT + Y * l.GTpG0, 1e-13));
        // Finite differences of sigma_y itself resolve its rate and T slopes only where Y_T is not
        // swamped by the 2.3 GPa athermal part (YP 1000 MPa; with YP 3 MPa the rounding of sigma_y is
        // 1e-4 of the difference), so there the check is on the other slopes.
        mgd::FlowSlopes fd = centralDifferences([&](const mgd::FlowArgs& b) { return l.flowStress(b); }, a);
        mgd::FlowSlopes an = d;
        if (l.YP < 100e6) {
          fd.dRate = an.dRate = 0.0;
          fd.dT = an.dT = 0.0;
        }
        expectSlopesMatch(an, fd);
        expectSlopesMatch(l.shearRatioSlopes(a),
                          centralDifferences([&](const mgd::FlowArgs& b) { return l.shearRatio(b); }, a));
      }
    }
  }
}

TEST(SL, Validate) {
  mgd::SLHardening l;
  EXPECT_EQ(l.validate().rfind("yieldMax ", 0), 0u);  // NairnMPM's yieldMax default 0 < yield
  l.yieldMax = 4000e6;
  EXPECT_EQ(l.validate(), "");
  auto bad = [&](auto edit, const std::string& start) {
    mgd::SLHardening m = l;
    edit(m);
    const std::string msg = m.validate();
    EXPECT_EQ(msg.rfind(start, 0), 0u) << msg;
  };
  bad([](mgd::SLHardening& m) { m.YP = 0.0; }, "YP must be > 0");
  bad([](mgd::SLHardening& m) { m.C1 = 0.0; }, "C1SL must be > 0");
  bad([](mgd::SLHardening& m) { m.C2 = -1.0; }, "C2SL must be >= 0");
  bad([](mgd::SLHardening& m) { m.UkOverk = 0.0; }, "Uk must be > 0");
  mgd::SLHardening zeroDrag = l;
  zeroDrag.C2 = 0.0;
  EXPECT_EQ(zeroDrag.validate(), "");
}

// ================================================================== registry and units

TEST(SteinbergRegistry, NamesNumbersAndDefaults) {
  for (const auto& h : mgd::hardeningNames()) EXPECT_TRUE(h.available) << h.name;
  mgd::HardeningLaw law;
  ASSERT_TRUE(mgd::makeHardening("scgl", law));
  EXPECT_EQ(mgd::hardeningName(law), "SCGL");
  ASSERT_TRUE(mgd::makeHardening("4", law));
  ASSERT_TRUE(std::holds_alternative<mgd::SCGLHardening>(law));
  const auto& scgl = std::get<mgd::SCGLHardening>(law);
  // NairnMPM defaults (tests/data/README.md N3.5) in SI.
  EXPECT_DOUBLE_EQ(scgl.yield, 2200e6);
  EXPECT_DOUBLE_EQ(scgl.yieldMax, 0.0);
  EXPECT_DOUBLE_EQ(scgl.betahard, 0.0);
  EXPECT_DOUBLE_EQ(scgl.nhard, 1.0);
  EXPECT_DOUBLE_EQ(scgl.GPpG0, 1e-11);
  EXPECT_DOUBLE_EQ(scgl.GTpG0, -2.2e-4);
  EXPECT_NE(mgd::validateHardening(law), "");
  ASSERT_TRUE(mgd::makeHardening("Sl", law));
  EXPECT_EQ(mgd::hardeningName(law), "SL");
  ASSERT_TRUE(mgd::makeHardening("5", law));
  ASSERT_TRUE(std::holds_alternative<mgd::SLHardening>(law));
  const auto& sl = std::get<mgd::SLHardening>(law);
  // tests/data/README.md N3.6: Uk 0.31 eV, YP 1000 MPa, C1SL 0.71e6 /s, C2SL 0.012 MPa s.
  EXPECT_DOUBLE_EQ(sl.UkOverk, 0.31 / kBoltzmann_eV);
  EXPECT_DOUBLE_EQ(sl.YP, 1000e6);
  EXPECT_DOUBLE_EQ(sl.C1, 0.71e6);
  EXPECT_DOUBLE_EQ(sl.C2, 0.012e6);
  // bindReferenceTemperature reaches the shared Tref.
  mgd::bindReferenceTemperature(law, 350.0);
  EXPECT_DOUBLE_EQ(std::get<mgd::SLHardening>(law).Tref, 350.0);
  EXPECT_DOUBLE_EQ(mgd::shearRatio(law, {0.0, 0.0, 360.0, 0.0, 1.0}), 1.0 - 2.2e-4 * 10.0);
}

TEST(SteinbergRegistry, PropertyUnitConversions) {
  mgd::HardeningLaw law;
  ASSERT_TRUE(mgd::makeHardening("SL", law));
  EXPECT_TRUE(mgd::setHardeningProperty(law, "yield", 2200));
  EXPECT_TRUE(mgd::setHardeningProperty(law, "YIELDMAX", 4000));
  EXPECT_TRUE(mgd::setHardeningProperty(law, "gppg0", 1e-5));   // 1/MPa -> 1/Pa
  EXPECT_TRUE(mgd::setHardeningProperty(law, "GTpG0", -2.2e-4));
  EXPECT_TRUE(mgd::setHardeningProperty(law, "betahard", 7.7));
  EXPECT_TRUE(mgd::setHardeningProperty(law, "nhard", 0.13));
  EXPECT_TRUE(mgd::setHardeningProperty(law, "YP", 3));          // MPa -> Pa
  EXPECT_TRUE(mgd::setHardeningProperty(law, "C1SL", 0.5e6));    // 1/s
  EXPECT_TRUE(mgd::setHardeningProperty(law, "C2SL", 0.02));     // MPa s -> Pa s
  EXPECT_TRUE(mgd::setHardeningProperty(law, "Uk", 0.25));       // eV -> K
  const auto& sl = std::get<mgd::SLHardening>(law);
  EXPECT_DOUBLE_EQ(sl.yield, 2200e6);
  EXPECT_DOUBLE_EQ(sl.yieldMax, 4000e6);
  EXPECT_DOUBLE_EQ(sl.GPpG0, 1e-11);
  EXPECT_DOUBLE_EQ(sl.GTpG0, -2.2e-4);
  EXPECT_DOUBLE_EQ(sl.YP, 3e6);
  EXPECT_DOUBLE_EQ(sl.C1, 0.5e6);
  EXPECT_DOUBLE_EQ(sl.C2, 0.02e6);
  EXPECT_DOUBLE_EQ(sl.UkOverk, 0.25 / kBoltzmann_eV);  // 2901.1 K
  EXPECT_NEAR(sl.UkOverk, 2901.1, 0.1);
  EXPECT_EQ(mgd::validateHardening(law), "");
  // C2SL sets C2 and leaves YP alone (NairnMPM writes it into YP: tests/data/README.md N7.9).
  EXPECT_TRUE(mgd::setHardeningProperty(law, "c2sl", 0.05));
  EXPECT_DOUBLE_EQ(std::get<mgd::SLHardening>(law).YP, 3e6);
  EXPECT_DOUBLE_EQ(std::get<mgd::SLHardening>(law).C2, 0.05e6);
  // UkOverk is the same parameter in K.
  EXPECT_TRUE(mgd::setHardeningProperty(law, "ukoverk", 3600));
  EXPECT_DOUBLE_EQ(std::get<mgd::SLHardening>(law).UkOverk, 3600.0);
  // SL-only keywords are not SCGL properties.
  ASSERT_TRUE(mgd::makeHardening("SCGL", law));
  EXPECT_TRUE(mgd::setHardeningProperty(law, "GPpG0", 2e-5));
  EXPECT_DOUBLE_EQ(std::get<mgd::SCGLHardening>(law).GPpG0, 2e-11);
  EXPECT_FALSE(mgd::setHardeningProperty(law, "C2SL", 0.012));
  EXPECT_FALSE(mgd::setHardeningProperty(law, "Uk", 0.31));
}

}  // namespace
