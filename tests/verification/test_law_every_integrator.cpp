// The test law (tests/unit/test_law.hpp: Voce saturation, power-law rate factor, thermal softening,
// pressure hardening), added to the HardeningLaw variant by one line, through every integrator of
// integratorTable() (issue 18 item 6).  It reaches the material file by its name like a shipped law.
// On three paths (uniaxial strain at 1e3 /s with a reversal; simple shear then a hold, where the
// viscoplastic stress relaxes; uniaxial stress under mixed control) against cvode-bdf at rtol 1e-12:
// every error-controlled integrator at its default tolerance within 1e-6, and `incremental` converging
// to it at first order (the error falls 3.5..4.5x as the steps quadruple).  Error measure: max over rows
// and over sxx, p, seq, T, alpha, U of |a - b| / max|b| (scaled_error.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "mgd/run/driver.hpp"
#include "mgd/io/scene.hpp"
#include "scaled_error.hpp"

namespace {

const char* kMaterial = R"(Material "voce","Voce test law on copper's EOS","MGEOSMaterial"
  C0 3933
  S1 1.5
  gamma0 1.99
  rho 8.96
  G 48000
  Cv 385
  hardening "VoceTest"
  voceY0 80
  voceQ 250
  voceB 6
  voceEp0 1
  voceM 0.015
  voceLambda 6e-4
  voceKappa 2e-5
Done
)";

struct LawPath {
  const char* name;
  const char* segments;
};
const LawPath kPaths[] = {
    {"uniaxial_strain_reversal", "  Ramp 1e-4 F11 0.9\n  Ramp 5e-5 F11 0.95\n"},
    {"shear_then_hold", "  Ramp 1e-3 F12 0.3\n  Hold 1e-3\n"},
    {"uniaxial_stress", "  Ramp 1e-4 F11 0.95 syy 0 szz 0\n"},
};

mgd::Scene scene(const LawPath& p) {
  const std::string text = std::string(kMaterial) + "Path \"voce\"\n  Temperature 298\n  Thermal adiabatic\n" +
                           "  Output rows 41\n" + p.segments + "Done\n";
  return mgd::parseScene(text, std::string(p.name) + ".path");
}

mgd::RunResult run(const mgd::Scene& s, std::string_view integrator, double rtol, double atol, long steps = 0) {
  mgd::RunOptions opt;
  opt.integrator = std::string(integrator);
  opt.integratorGiven = true;
  opt.rtol = rtol;
  opt.atol = atol;
  if (steps > 0) opt.steps = steps;
  return mgd::runScene(s, opt).result;
}

std::string sci(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", x);
  return b;
}

class TestLawEveryIntegrator : public ::testing::TestWithParam<int> {};

TEST_P(TestLawEveryIntegrator, AgreesWithTheTightReference) {
  const LawPath& p = kPaths[GetParam()];
  const mgd::Scene s = scene(p);
  ASSERT_EQ(mgd::hardeningName(s.material().hardening), "VoceTest");
  const mgd::RunResult ref = run(s, "cvode-bdf", 1e-12, 1e-13);
  ASSERT_TRUE(ref.ok) << ref.failure;
  // The law is exercised: it yields, hardens past its initial yield, and heats.
  EXPECT_GT(ref.rows.back().state.alpha, 0.02) << p.name;
  EXPECT_GT(ref.rows.back().state.T, 299.0) << p.name;
  int ran = 0;
  for (const mgd::IntegratorEntry& e : mgd::integratorTable()) {
    if (e.errorControlled) {
      const mgd::RunResult r = run(s, e.name, mgd::kDefaultRtol, -1.0);
      ASSERT_TRUE(r.ok) << e.name << ": " << r.failure;
      const double err = mgd::test::scaledError(r, ref);
      RecordProperty(std::string(e.name), sci(err));
      EXPECT_LT(err, 1e-6) << e.name << " on " << p.name;
    } else {
      const mgd::RunResult coarse = run(s, e.name, mgd::kDefaultRtol, -1.0, 10000);
      const mgd::RunResult fine = run(s, e.name, mgd::kDefaultRtol, -1.0, 40000);
      ASSERT_TRUE(coarse.ok) << e.name << ": " << coarse.failure;
      ASSERT_TRUE(fine.ok) << e.name << ": " << fine.failure;
      const double e1 = mgd::test::scaledError(coarse, ref), e4 = mgd::test::scaledError(fine, ref);
      RecordProperty(std::string(e.name) + "_10000", sci(e1));
      RecordProperty(std::string(e.name) + "_40000", sci(e4));
      EXPECT_LT(e1, 1e-2) << p.name;
      EXPECT_GT(e1 / e4, 3.5) << p.name << ": " << e1 << " -> " << e4;
      EXPECT_LT(e1 / e4, 4.5) << p.name << ": " << e1 << " -> " << e4;
    }
    ++ran;
  }
  EXPECT_EQ(ran, static_cast<int>(mgd::integratorNames().size()));
}

INSTANTIATE_TEST_SUITE_P(Paths, TestLawEveryIntegrator, ::testing::Range(0, 3),
                         [](const ::testing::TestParamInfo<int>& i) { return std::string(kPaths[i.param].name); });

// The law's values against the closed form evaluated by hand (python3: (80 + 250 (1 - exp(-6 x 0.2)))
// x (1e3)^0.015 x exp(-6e-4 x 100) x (1 + 2e-11 x 5e9) = 292.66206 MPa at alpha 0.2, rate 1e3 /s,
// T = Tref + 100 K, p = 5 GPa), and its material keywords in input units.
TEST(TestLaw, ClosedFormAndKeywords) {
  const mgd::Scene s = scene(kPaths[0]);
  mgd::HardeningLaw law = s.material().hardening;
  mgd::bindReferenceTemperature(law, 298.0);
  EXPECT_NEAR(mgd::flowStress(law, {0.2, 1e3, 398.0, 5e9, 0.9}) / 1e6, 292.66206, 1e-5);
  EXPECT_DOUBLE_EQ(mgd::flowStress(law, {0.0, 0.5, 298.0, 0.0, 1.0}), 80e6);  // below ep0: R = 1
  const auto& v = std::get<mgd::VoceTestHardening>(law);
  EXPECT_DOUBLE_EQ(v.kappa, 2e-11);  // 2e-5 /MPa
  EXPECT_DOUBLE_EQ(v.Q, 250e6);
}

}  // namespace
