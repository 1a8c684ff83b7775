// Typed checks of every hardening law (issue 18 item 6): one typed test per alternative of the
// HardeningLaw variant, so a law added to the variant is checked without touching this file.  Built into
// mgd_testlaw_tests, whose library has the test law of tests/unit/test_law.hpp in the variant too.
//
// Parameters: every shipped scene's material (paths/*.path, bound to the path's temperature as a run
// binds it) whose law is the alternative, and the law's example() if it has one; a law with neither
// fails (Samples).  For each parameter set, on a grid of inputs (alpha, alphaRate, T, p, J):
//  - values: sigma_y finite and >= 0, initialYield() = sigma_y(0, 0, Tref, 0, 1);
//  - slopes: every field of FlowSlopes against central differences of sigma_y in that input, and the
//    shear-modulus ratio's slopes (dP, dT, dJ) against differences of G/G0.  Where forward and backward
//    differences disagree the input sits on a kink of the law (a cap, a floor, a rate threshold): there
//    the analytic slope must lie between the one-sided ones;
//  - capabilities, where the law has them: xi = alpha^n (d sigma_y/d xi against differences in xi),
//    rateForStress the inverse of sigma_y in alphaRate over the rate range, melt (sigma_y scales by
//    Theta at meltOnset(Theta)).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "mgd/hardening/hardening.hpp"
#include "mgd/io/scene.hpp"

namespace {

template <class V>
struct VariantTypes;
template <class... L>
struct VariantTypes<std::variant<L...>> {
  using type = ::testing::Types<L...>;
};
struct LawName {
  template <class L>
  static std::string GetName(int) {
    return std::string(L::name);
  }
};

/// Every shipped scene's law, bound to its path's reference temperature.
const std::vector<mgd::HardeningLaw>& shippedLaws() {
  static const std::vector<mgd::HardeningLaw> laws = [] {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(std::string(MGD_SOURCE_DIR) + "/paths"))
      if (e.path().extension() == ".path") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    std::vector<mgd::HardeningLaw> v;
    for (const auto& f : files) {
      const mgd::Scene s = mgd::loadScene(f);
      mgd::HardeningLaw law = s.material().hardening;
      mgd::bindReferenceTemperature(law, s.path.T0);
      v.push_back(law);
    }
    return v;
  }();
  return laws;
}

template <class L>
std::vector<mgd::HardeningLaw> samples() {
  std::vector<mgd::HardeningLaw> out;
  if constexpr (requires { L::example(); }) out.emplace_back(L::example());
  for (const auto& law : shippedLaws())
    if (std::holds_alternative<L>(law) && out.size() < 3) out.push_back(law);
  return out;
}

double referenceTemperature(const mgd::HardeningLaw& law) {
  return std::visit([](const auto& l) -> double {
    if constexpr (requires { l.Tref; }) return l.Tref;
    else return 298.0;
  }, law);
}

/// The input grid: rates on both sides of the law's rate range where it has one.
std::vector<mgd::FlowArgs> grid(const mgd::HardeningLaw& law) {
  const double Tref = referenceTemperature(law);
  std::vector<mgd::FlowArgs> g;
  for (double alpha : {0.002, 0.04, 0.3, 1.2})
    for (double T : {Tref - 40.0, Tref + 60.0, Tref + 400.0})
      for (double p : {-2e8, 3e9, 4e10})
        for (double J : {0.8, 0.97, 1.02}) {
          const mgd::RateRange range = mgd::rateRange(law, {alpha, 0.0, T, p, J});
          std::vector<double> rates = {1e-3, 50.0, 1e5};
          if (std::isfinite(range.low) && range.low > 0.0) rates = {0.3 * range.low, 5.0 * range.low, 3e3 * range.low};
          for (double rate : rates) g.push_back({alpha, rate, T, p, J});
        }
  return g;
}

/// One input of FlowArgs: its name, member, step and scale (slopes smaller than value/scale x 1e-7 are
/// below the differences' resolution).
struct Input {
  const char* name;
  double mgd::FlowArgs::*member;
  double mgd::FlowSlopes::*slope;
  std::function<double(double)> step;
  std::function<double(double)> scale;
};
const std::vector<Input>& inputs() {
  static const std::vector<Input> in = {
      {"alpha", &mgd::FlowArgs::alpha, &mgd::FlowSlopes::dAlpha, [](double x) { return 1e-6 * x; },
       [](double) { return 1.0; }},
      {"alphaRate", &mgd::FlowArgs::alphaRate, &mgd::FlowSlopes::dRate, [](double x) { return 1e-5 * x; },
       [](double x) { return x; }},
      {"T", &mgd::FlowArgs::T, &mgd::FlowSlopes::dT, [](double) { return 1e-3; }, [](double) { return 1e3; }},
      {"p", &mgd::FlowArgs::p, &mgd::FlowSlopes::dP, [](double x) { return 1e-6 * std::max(std::abs(x), 1e8); },
       [](double) { return 1e10; }},
      {"J", &mgd::FlowArgs::J, &mgd::FlowSlopes::dJ, [](double) { return 1e-7; }, [](double) { return 1.0; }},
  };
  return in;
}

struct SlopeTally {
  int smooth = 0, kinks = 0;
};

/// Compares `analytic` with differences of f in one input at a; returns whether the point was smooth.
void checkSlope(const std::function<double(const mgd::FlowArgs&)>& f, const mgd::FlowArgs& a, const Input& in,
                double analytic, const std::string& what, SlopeTally& tally) {
  const double x = a.*(in.member), h = in.step(x);
  mgd::FlowArgs lo = a, hi = a;
  lo.*(in.member) = x - h;
  hi.*(in.member) = x + h;
  const double f0 = f(a), fl = f(lo), fh = f(hi);
  const double forward = (fh - f0) / h, backward = (f0 - fl) / h, central = (fh - fl) / (2.0 * h);
  const double floor = 1e-7 * std::abs(f0) / in.scale(x);
  const std::string where = what + " d/d" + in.name + " at alpha " + std::to_string(a.alpha) + ", rate " +
                            std::to_string(a.alphaRate) + ", T " + std::to_string(a.T) + ", p " + std::to_string(a.p) +
                            ", J " + std::to_string(a.J);
  ASSERT_TRUE(std::isfinite(analytic)) << where;
  if (std::abs(forward - backward) <= 1e-3 * std::abs(central) + floor) {
    ++tally.smooth;
    EXPECT_NEAR(analytic, central, 1e-5 * std::abs(central) + floor) << where;
  } else {
    ++tally.kinks;
    const double slack = 1e-5 * std::max(std::abs(forward), std::abs(backward)) + floor;
    EXPECT_GE(analytic, std::min(forward, backward) - slack) << where << " (kink)";
    EXPECT_LE(analytic, std::max(forward, backward) + slack) << where << " (kink)";
  }
}

template <class L>
class EveryLaw : public ::testing::Test {};
TYPED_TEST_SUITE(EveryLaw, VariantTypes<mgd::HardeningLaw>::type, LawName);

TYPED_TEST(EveryLaw, HasParameters) {
  EXPECT_FALSE(samples<TypeParam>().empty())
      << TypeParam::name << ": no shipped scene uses this law and it has no example(): give it one";
}

TYPED_TEST(EveryLaw, ValuesAndInitialYield) {
  for (const mgd::HardeningLaw& law : samples<TypeParam>()) {
    const double Tref = referenceTemperature(law);
    EXPECT_EQ(mgd::initialYield(law), mgd::flowStress(law, {0.0, 0.0, Tref, 0.0, 1.0}));
    if (mgd::isElasticOnly(law)) continue;
    for (const mgd::FlowArgs& a : grid(law)) {
      const double s = mgd::flowStress(law, a);
      EXPECT_TRUE(std::isfinite(s) && s >= 0.0) << s << " at alpha " << a.alpha << ", T " << a.T;
    }
  }
}

TYPED_TEST(EveryLaw, SlopesInEveryInputMatchDifferences) {
  for (const mgd::HardeningLaw& law : samples<TypeParam>()) {
    if (mgd::isElasticOnly(law)) continue;  // sigma_y = +inf
    const auto sigma = [&](const mgd::FlowArgs& a) { return mgd::flowStress(law, a); };
    const auto ratio = [&](const mgd::FlowArgs& a) { return mgd::shearRatio(law, a); };
    for (const Input& in : inputs()) {
      SlopeTally flow, shear;
      for (const mgd::FlowArgs& a : grid(law)) {
        checkSlope(sigma, a, in, mgd::flowSlopes(law, a).*(in.slope), "sigma_y", flow);
        if (in.slope != &mgd::FlowSlopes::dAlpha && in.slope != &mgd::FlowSlopes::dRate)
          checkSlope(ratio, a, in, mgd::shearRatioSlopes(law, a).*(in.slope), "G/G0", shear);
      }
      // The grid avoids the kinks but for a few points: most must be checked against central differences.
      EXPECT_GT(flow.smooth, 3 * flow.kinks) << TypeParam::name << " in " << in.name;
    }
  }
}

TYPED_TEST(EveryLaw, CapabilitiesAreConsistent) {
  for (const mgd::HardeningLaw& law : samples<TypeParam>()) {
    const TypeParam& l = std::get<TypeParam>(law);
    const double Tref = referenceTemperature(law);
    // xi = alpha^n: d sigma_y / d xi.
    if constexpr (requires { l.xiExponent(); l.dFlowStress_dXi(mgd::FlowArgs{}); }) {
      if (const double n = l.xiExponent(); n > 0.0)
        for (double alpha : {0.01, 0.2, 0.9}) {
          const mgd::FlowArgs a{alpha, 0.0, Tref + 60.0, 1e9, 0.97};
          const double xi = std::pow(alpha, n), h = 1e-6 * xi;
          mgd::FlowArgs lo = a, hi = a;
          lo.alpha = std::pow(xi - h, 1.0 / n);
          hi.alpha = std::pow(xi + h, 1.0 / n);
          const double fd = (l.flowStress(hi) - l.flowStress(lo)) / (2.0 * h);
          EXPECT_NEAR(l.dFlowStress_dXi(a), fd, 1e-6 * std::abs(fd)) << "alpha " << alpha;
        }
    }
    // rateForStress inverts sigma_y in the rate over the rate range.
    if (mgd::isRateDependent(law)) {
      int inverted = 0;
      for (const mgd::FlowArgs& g : grid(law)) {
        const mgd::RateRange range = mgd::rateRange(law, g);
        for (double rate : {2.0 * range.low, 1e3 * range.low}) {
          if (!(rate < range.high)) continue;
          mgd::FlowArgs a = g;
          a.alphaRate = rate;
          const double back = mgd::rateForStress(law, mgd::flowStress(law, a), g);
          EXPECT_NEAR(back, rate, 1e-7 * rate) << "T " << g.T << ", alpha " << g.alpha;
          ++inverted;
        }
      }
      EXPECT_GT(inverted, 0);
    }
    // Melt: sigma_y scales by Theta at the temperature meltOnset(Theta) gives, and vanishes at Theta = 0.
    if constexpr (requires { l.temperatureAtThermalFactor(0.5); }) {
      const mgd::FlowArgs cold{0.1, 0.0, Tref, 0.0, 1.0};
      for (double Theta : {0.7, 0.2, 1e-3}) {
        mgd::FlowArgs hot = cold;
        hot.T = *mgd::meltOnset(law, Theta);
        EXPECT_NEAR(mgd::flowStress(law, hot) / mgd::flowStress(law, cold), Theta, 1e-12) << Theta;
      }
      mgd::FlowArgs melted = cold;
      melted.T = *mgd::meltOnset(law, 0.0);
      EXPECT_EQ(mgd::flowStress(law, melted), 0.0);
    } else {
      EXPECT_FALSE(mgd::meltOnset(law, 0.5).has_value());
    }
  }
}

}  // namespace
