// Every hardening law in both integrator families (issue 5 item 1): the shipped scene of each law
// (Nonlinear, Nonlinear2 under mixed control, SCGL, SL, and JohnsonCook on HEMGEOSMaterial) run with
// `incremental` at N and 4N steps converges at first order to the error-controlled solution: the
// error against cvode-bdf at rtol 1e-12 falls 4x (3.5..4.5) as the steps quadruple, and the default
// integrator agrees with it to 1e-6.  Error measure: max over rows and over the columns sxx, p, seq,
// T, alpha, U of |a - b| / max|b| (the measure of `mgdriver compare`'s "scaled", scaled_error.hpp).
// Measured (N = 10000 -> 40000): SCGL 4.8e-5 -> 1.2e-5, SL 2.3e-4 -> 5.9e-5, Nonlinear 2.1e-5 ->
// 5.2e-6, Nonlinear2 1.6e-6 -> 4.0e-7, HEMGEOS + JC 3.6e-5 -> 8.8e-6; default integrator <= 1.5e-7.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <string>

#include "mgd/integrate/integrator.hpp"
#include "mgd/run/driver.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/io/scene.hpp"
#include "scaled_error.hpp"

namespace {

mgd::RunResult run(const std::string& scene, const std::string& integrator, long steps = 0, double rtol = mgd::kDefaultRtol,
                   double atol = -1.0) {  // < 0: the default, 1e-3 rtol
  mgd::RunOptions opt;
  if (!integrator.empty()) {
    opt.integrator = integrator;
    opt.integratorGiven = true;
  }
  if (steps > 0) opt.steps = steps;
  opt.rtol = rtol;
  opt.atol = atol;
  const std::string file = std::string(MGD_SOURCE_DIR) + "/paths/" + scene + ".path";
  return mgd::runScene(mgd::loadScene(file), opt).result;
}

class LawIntegrators : public ::testing::TestWithParam<std::string> {};

TEST_P(LawIntegrators, IncrementalConvergesToTheErrorControlledSolution) {
  const std::string scene = GetParam();
  const mgd::RunResult ref = run(scene, "cvode-bdf", 0, 1e-12, 1e-13);
  ASSERT_TRUE(ref.ok) << ref.failure;
  const mgd::RunResult deflt = run(scene, "");
  ASSERT_TRUE(deflt.ok) << deflt.failure;
  const double eDefault = mgd::test::scaledError(deflt, ref);
  const mgd::RunResult coarse = run(scene, "incremental", 10000);
  const mgd::RunResult fine = run(scene, "incremental", 40000);
  ASSERT_TRUE(coarse.ok) << coarse.failure;
  ASSERT_TRUE(fine.ok) << fine.failure;
  const double e1 = mgd::test::scaledError(coarse, ref), e4 = mgd::test::scaledError(fine, ref);
  RecordProperty("error_default", std::to_string(eDefault));
  RecordProperty("error_incremental_10000", std::to_string(e1));
  RecordProperty("error_incremental_40000", std::to_string(e4));
  EXPECT_LT(eDefault, 1e-6);
  EXPECT_LT(e1, 1e-3);
  EXPECT_GT(e1 / e4, 3.5) << e1 << " -> " << e4;
  EXPECT_LT(e1 / e4, 4.5) << e1 << " -> " << e4;
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, LawIntegrators,
                         ::testing::Values("copper_scgl_uniaxial_strain_1e5", "tungsten_sl_uniaxial_strain_1e4",
                                           "pmma_nonlinear_uniaxial_strain_1e3", "pmma_nonlinear2_uniaxial_stress_1e3",
                                           "copper_hemgeos_uniaxial_strain_1e3"));

}  // namespace

namespace {

// Steinberg-Lund across its rate regimes (issue 5 item 1): the shipped tungsten scene with the ramp and
// hold shortened to total strain rates 1e2, 1e6 and 1e8 /s.  At 1e2 /s the plastic rate is inside SL's
// rate range (viscoplastic mode), at 1e8 /s it exceeds edot(Y_P) (about 7.5e4 /s for these constants:
// 1/(1/C1 + C2/Y_P)), where Y_T is capped at Y_P (the RateCapped mode of the continuous integrators).
// The error-controlled run and `incremental` (40000 steps) agree in every regime.  Measured scaled
// differences: <= 2e-5.
TEST(LawIntegratorsSL, RateRegimesAgree) {
  const std::string base = mgd::readTextFile(std::string(MGD_SOURCE_DIR) + "/paths/tungsten_sl_uniaxial_strain_1e4.path");
  for (double rate : {1e2, 1e6, 1e8}) {
    std::string text = base;
    char ramp[64], hold[64];
    std::snprintf(ramp, sizeof ramp, "  Ramp %.17g F11 0.9", 0.1 / rate);
    std::snprintf(hold, sizeof hold, "  Hold %.17g", 0.1 / rate);
    text.replace(text.find("  Ramp 1e-5 F11 0.9"), std::string("  Ramp 1e-5 F11 0.9").size(), ramp);
    text.replace(text.find("  Hold 2e-6"), std::string("  Hold 2e-6").size(), hold);
    const mgd::Scene scene = mgd::parseScene(text, "sl_rate.path");
    mgd::RunOptions a;
    const mgd::RunResult ra = mgd::runScene(scene, a).result;
    mgd::RunOptions b;
    b.integrator = "incremental";
    b.integratorGiven = true;
    b.steps = 40000;
    const mgd::RunResult rb = mgd::runScene(scene, b).result;
    ASSERT_TRUE(ra.ok) << rate << ": " << ra.failure;
    ASSERT_TRUE(rb.ok) << rate << ": " << rb.failure;
    const double e = mgd::test::scaledError(rb, ra);
    RecordProperty("difference_rate_" + std::to_string(static_cast<long>(rate)), std::to_string(e));
    EXPECT_LT(e, 1e-4) << "total strain rate " << rate << " /s";
    EXPECT_GT(ra.rows.back().state.alpha, 0.05) << rate;
  }
}

}  // namespace

namespace {

// Steinberg-Lund in uniaxial stress above the cap's rate (physics-fuzz case 023, reduced).  With
// betahard = 0 (sigma_y's athermal part Y0), G'_P = G'_T = 0 (G/G0 = 1) and a plastic rate above
// edot(Y_P) = 1/(1/C1 + C2/Y_P) = 9901 /s, Y_T is capped at Y_P and the flow stress is Y0 + Y_P = 300 MPa
// whatever the temperature (SPEC §3.5, notes §3.6): in steady uniaxial-stress flow the stress is constant,
// so the plastic rate is the axial strain rate, here 1.05e4 .. 1.07e4 /s.  The rate lies in the window
// edot(Y_P) < edot < edot(Y_P) (3K + G)/(3K) (K = rho C0^2 = 128 GPa, G = 60 GPa: up to 11450 /s) where the
// elastic predictor's consistency rate, 3K/(3K + G) of the flowing one (the free F22, F33 take up the
// plastic flow), is below the cap's rate: the SUNDIALS integrators judged the hand-over to the capped
// surface on it, stayed viscoplastic with the rate clamped at edot(Y_P), and seq rose to 476.5 MPa
// (cvode-bdf, rtol 1e-10; `incremental` 300.0).  Every integrator must end on the capped surface and
// never exceed it.
TEST(LawIntegratorsSL, UniaxialStressAboveTheCapFlowsOnTheCappedSurface) {
  const std::string text =
      "Material \"m\",\"SL uniaxial stress above the cap\",\"MGEOSMaterial\"\n"
      "  rho 8\n  C0 4000\n  S1 1.5\n  gamma0 2\n  Cv 400\n  G 60000\n"
      "  hardening SL\n  yield 100\n  yieldMax 100\n  betahard 0\n  nhard 1\n  GPpG0 0\n  GTpG0 0\n"
      "  Uk 0.31\n  YP 200\n  C1SL 1e6\n  C2SL 0.02\n"
      "Done\n"
      "Path \"m\"\n  Temperature 300\n  Output rows 11\n  Ramp 1.905e-6 F11 0.98 syy 0 szz 0\nDone\n";
  const mgd::Scene scene = mgd::parseScene(text, "sl_uniaxial_stress_cap.path");
  const double Y0 = 100e6, YP = 200e6, C1 = 1e6, C2 = 0.02e6;
  const double capRate = 1.0 / (1.0 / C1 + C2 / YP);
  const double capped = Y0 + YP;
  for (const auto& e : mgd::integratorTable()) {
    mgd::RunOptions opt;
    opt.integrator = std::string(e.name);
    opt.integratorGiven = true;
    opt.rtol = 1e-8;
    const mgd::RunResult r = mgd::runScene(scene, opt).result;
    ASSERT_TRUE(r.ok) << e.name << ": " << r.failure;
    const double tol = e.errorControlled ? 1e-6 : 1e-4;  // incremental: first order in its 10000 steps
    for (const auto& row : r.rows)
      EXPECT_LE(mgd::vonMises(row.state.s), capped * (1.0 + tol)) << e.name << " at t = " << row.state.t;
    const auto& last = r.rows.back().state;
    const auto& before = r.rows[r.rows.size() - 2].state;
    EXPECT_GT((last.alpha - before.alpha) / (last.t - before.t), capRate) << e.name << ": not above the cap's rate";
    EXPECT_NEAR(mgd::vonMises(last.s), capped, tol * capped) << e.name;
  }
}

}  // namespace
