// The test elasticity kind (tests/unit/test_kind.hpp: hypoelasticity on the Kirchhoff deviator with the
// Jaumann rate), added to the Elasticity variant by one line (issue 18 item 6): the Material line names
// it by its nairnName, and it runs through every integrator of integratorTable().
//   - elastic uniaxial strain to F11 = 0.9 against the closed form s_xx = (4/3) G ln(F11) / F11 (the
//     shipped MGEOSMaterial kind on the same path: (4/3) G ln(F11), so the kind in use is the test kind);
//   - plastic uniaxial strain, and uniaxial stress under mixed control: every error-controlled integrator
//     at its default tolerance within 1e-6 of cvode-bdf at rtol 1e-12, `incremental` converging to it at
//     first order (the error falls 3.5..4.5x as the steps quadruple).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>

#include "mgd/io/scene.hpp"
#include "mgd/run/driver.hpp"
#include "scaled_error.hpp"

namespace {

constexpr double kG = 48e9;  // Pa (G 48000 MPa below)

std::string material(const char* type, const char* hardening) {
  return std::string("Material \"m\",\"copper's EOS\",\"") + type + "\"\n" +
         "  C0 3933\n  S1 1.5\n  gamma0 1.99\n  rho 8.96\n  G 48000\n  Cv 385\n" + hardening + "Done\n";
}
constexpr const char* kLinear = "  hardening \"Linear\"\n  yield 120\n  Ep 2000\n";

mgd::Scene scene(const std::string& mat, const char* segments) {
  return mgd::parseScene(mat + "Path \"m\"\n  Temperature 298\n  Thermal adiabatic\n  Output rows 21\n" + segments +
                             "Done\n",
                         "kind.path");
}

mgd::RunResult run(const mgd::Scene& s, std::string_view integrator, double rtol, long steps = 0) {
  mgd::RunOptions opt;
  opt.integrator = std::string(integrator);
  opt.integratorGiven = true;
  opt.rtol = rtol;
  if (rtol < 1e-11) opt.atol = 1e-13;
  if (steps > 0) opt.steps = steps;
  return mgd::runScene(s, opt).result;
}

TEST(TestKind, TheMaterialLineNamesIt) {
  const mgd::Scene s = scene(material("KirchhoffJaumannTest", ""), "  Ramp 1e-4 F11 0.9\n");
  EXPECT_EQ(s.material().type, mgd::MaterialType::of<mgd::KirchhoffJaumannTest>());
  EXPECT_EQ(mgd::materialTypeName(s.material().type), "KirchhoffJaumannTest");
  EXPECT_TRUE(std::holds_alternative<mgd::KirchhoffJaumannTest>(
      mgd::makeElasticity(s.material().type, s.material().nairnCompat)));
  // The parser's list of types is the variant's.
  try {
    (void)scene(material("KirchhoffJaumann", ""), "  Ramp 1e-4 F11 0.9\n");
    ADD_FAILURE() << "an unknown type was accepted";
  } catch (const mgd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("MGEOSMaterial or HEMGEOSMaterial or KirchhoffJaumannTest"), std::string::npos)
        << e.what();
  }
}

TEST(TestKind, ElasticUniaxialStrainMeetsTheClosedFormInEveryIntegrator) {
  const double lambda = 0.9;
  const double expected = 4.0 / 3.0 * kG * std::log(lambda) / lambda;  // Pa
  const mgd::Scene s = scene(material("KirchhoffJaumannTest", ""), "  Ramp 1e-4 F11 0.9\n");
  const mgd::Scene cauchy = scene(material("MGEOSMaterial", ""), "  Ramp 1e-4 F11 0.9\n");
  int ran = 0;
  for (const mgd::IntegratorEntry& e : mgd::integratorTable()) {
    const mgd::RunResult r = run(s, e.name, mgd::kDefaultRtol);
    ASSERT_TRUE(r.ok) << e.name << ": " << r.failure;
    EXPECT_NEAR(r.rows.back().state.s(0, 0) / expected, 1.0, 1e-7) << e.name;
    const mgd::RunResult c = run(cauchy, e.name, mgd::kDefaultRtol);
    ASSERT_TRUE(c.ok) << e.name << ": " << c.failure;
    EXPECT_NEAR(c.rows.back().state.s(0, 0) / (expected * lambda), 1.0, 1e-7) << e.name;
    ++ran;
  }
  EXPECT_EQ(ran, static_cast<int>(mgd::integratorNames().size()));
}

class TestKindPlastic : public ::testing::TestWithParam<const char*> {};

TEST_P(TestKindPlastic, AgreesWithTheTightReference) {
  const mgd::Scene s = scene(material("KirchhoffJaumannTest", kLinear), GetParam());
  const mgd::RunResult ref = run(s, "cvode-bdf", 1e-12);
  ASSERT_TRUE(ref.ok) << ref.failure;
  EXPECT_GT(ref.rows.back().state.alpha, 0.01);  // it yields
  for (const mgd::IntegratorEntry& e : mgd::integratorTable()) {
    if (e.errorControlled) {
      const mgd::RunResult r = run(s, e.name, mgd::kDefaultRtol);
      ASSERT_TRUE(r.ok) << e.name << ": " << r.failure;
      EXPECT_LT(mgd::test::scaledError(r, ref), 1e-6) << e.name;
    } else {
      const mgd::RunResult coarse = run(s, e.name, mgd::kDefaultRtol, 2000), fine = run(s, e.name, mgd::kDefaultRtol, 8000);
      ASSERT_TRUE(coarse.ok && fine.ok) << coarse.failure << fine.failure;
      const double e1 = mgd::test::scaledError(coarse, ref), e4 = mgd::test::scaledError(fine, ref);
      EXPECT_LT(e1, 1e-2);
      EXPECT_GT(e1 / e4, 3.5) << e1 << " -> " << e4;
      EXPECT_LT(e1 / e4, 4.5) << e1 << " -> " << e4;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Paths, TestKindPlastic,
                         ::testing::Values("  Ramp 1e-4 F11 0.9\n  Ramp 5e-5 F11 0.95\n",
                                           "  Ramp 1e-4 F11 0.95 syy 0 szz 0\n"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           return std::string(i.index == 0 ? "uniaxial_strain_reversal" : "uniaxial_stress");
                         });

}  // namespace
