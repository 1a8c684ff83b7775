// Observed order of the incremental integrator (SPEC §5: first order): the error of T against the
// exact isentrope T = T0 exp(gamma0 eta) (tests/data/README.md §5b) as the step count doubles.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mgd/run/driver.hpp"
#include "mgd/io/scene.hpp"

namespace {

TEST(IncrementalOrder, FirstOrderOnTheIsentrope) {
  const std::string text =
      "Material \"cu\",\"Copper\",\"MGEOSMaterial\"\n C0 3933\n S1 1.5\n gamma0 1.99\n rho 8.96\n G 0\n Cv 385\nDone\n"
      "Path\n Output rows 2\n Ramp 1e-4 F11 0.8\nDone\n";
  const mgd::Scene scene = mgd::parseScene(text, "order.path");
  const double exact = 298.0 * std::exp(1.99 * 0.2);
  std::vector<double> err;
  for (long n : {200L, 400L, 800L, 1600L, 3200L}) {
    mgd::RunOptions opt;
    opt.integrator = "incremental";
    opt.steps = n;
    const auto rep = mgd::runScene(scene, opt);
    ASSERT_TRUE(rep.result.ok);
    err.push_back(std::abs(rep.result.rows.back().state.T - exact));
  }
  for (std::size_t i = 1; i < err.size(); ++i) {
    const double order = std::log2(err[i - 1] / err[i]);
    EXPECT_NEAR(order, 1.0, 0.05) << "between refinements " << i - 1 << " and " << i;
  }
  EXPECT_LT(err.back() / exact, 1e-3);
}

}  // namespace

namespace {

/// A physics-fuzz regression case's scene (tests/physics_fuzz/cases).
mgd::Scene fuzzCase(const std::string& file) {
  return mgd::loadScene(std::string(MGD_SOURCE_DIR) + "/tests/physics_fuzz/cases/" + file);
}
/// The scene's run: cvode-bdf at rtol 1e-8 (steps = 0), or incremental at that many steps.
mgd::RunResult runOf(const mgd::Scene& scene, long steps = 0) {
  mgd::RunOptions o;
  if (steps > 0) {
    o.integrator = "incremental";
    o.steps = steps;
  } else {
    o.rtol = 1e-8;
  }
  return mgd::runScene(scene, o).result;
}

TEST(IncrementalMixedControl, ReleaseFromAStrongCompressionConvergesAtFirstOrder) {
  // Physics-fuzz case 014: uniaxial strain to J = 0.4376 (p = 5.5e5 MPa), then syy = szz -> 0 while F11
  // returns to 0.7839.  A stress solve on the step's lagged pressure p(J1, U0) fed the step's work back into
  // the next step's pressure with a gain gamma0 p J / K > 1: F22 oscillated and grew until T < 0, at every
  // step count.  Expected: cvode-bdf's run (a different method), approached at first order (the error
  // halves as the steps double; measured 1.22e-4, 6.1e-5, 3.0e-5 in J).
  const mgd::Scene scene = fuzzCase("014_incremental_release_from_strong_compression_diverges.path");
  const auto ref = runOf(scene);
  ASSERT_TRUE(ref.ok) << ref.failure;
  const auto& y = ref.rows.back().state;
  std::vector<double> errJ, errU;
  for (long n : {10000L, 20000L, 40000L}) {
    const auto a = runOf(scene, n);
    ASSERT_TRUE(a.ok) << n << " steps: " << a.failure;
    const auto& x = a.rows.back().state;
    errJ.push_back(std::abs(x.J() - y.J()));
    errU.push_back(std::abs(x.U - y.U));
    // The end state meets the targets (syy = 0) to the stress solve's tolerance, 1e-2 Pa + 1e-13 |sigma|.
    EXPECT_NEAR(x.s(1, 1) - scene.material().eos.pressure(x.J(), x.U), 0.0, 2e-2);  // Pa
  }
  EXPECT_LE(errJ[0], 2e-4);
  for (std::size_t i = 1; i < errJ.size(); ++i) {
    EXPECT_NEAR(errJ[i - 1] / errJ[i], 2.0, 0.2) << i;
    EXPECT_NEAR(errU[i - 1] / errU[i], 2.0, 0.2) << i;
  }
}

TEST(IncrementalMixedControl, StressFreeHoldAfterPerfectlyPlasticCompressionConverges) {
  // Physics-fuzz case 013: HEMGEOS, perfectly plastic (yield 1 MPa), uniaxial strain to F11 = 0.7835, then
  // sxx, syy, szz ramped to 0.  The hold's first stress solve starts on the yield surface, where the
  // finite-difference Jacobian is one-sided: Newton went down the plastic-loading branch and stalled
  // (residual 2e4 Pa) at every step count; restarted from the elastic predictor it converges.  Expected:
  // the end state meets the targets (sxx = 0, with p = p(J, U)) and approaches cvode-bdf's (a different
  // method) as the steps double.
  const mgd::Scene scene = fuzzCase("013_incremental_stress_free_hold_after_compression_hemgeos.path");
  const auto ref = runOf(scene);
  ASSERT_TRUE(ref.ok) << ref.failure;
  std::vector<double> errJ;
  for (long n : {10000L, 20000L}) {
    const auto a = runOf(scene, n);
    ASSERT_TRUE(a.ok) << n << " steps: " << a.failure;
    const auto& x = a.rows.back().state;
    errJ.push_back(std::abs(x.J() - ref.rows.back().state.J()));
    EXPECT_NEAR(x.s(0, 0) - scene.material().eos.pressure(x.J(), x.U), 0.0, 2e-2);  // Pa
  }
  EXPECT_LT(errJ[1], errJ[0]);
}

}  // namespace

namespace {

// A reversal of a rate-dependent law (physics-fuzz cases 021, 024, reduced): Johnson-Cook without
// hardening (A 100 MPa, C 0.05, ep0 1 /s), isothermal uniaxial strain at 1e3 /s to F11 = 0.99 and back
// to 0.995.  At the reversal the overstress (C A ln(1e3) = 35 MPa) keeps the point flowing until seq
// falls to A, for about 2.9e-7 s (cvode-bdf: the elastic-unloading event 2.88e-7 s after the
// reversal) with an alpha of 2.3e-5; the flow stops once seq is below the static surface.  A
// backward-Euler return judged on the step's end state misses that flow at every step longer than
// it (alpha 3.7e-5 off at 100 steps, 1.4e-5 at 400: the missed flow doubles through the re-yield);
// `incremental` integrates the relaxation over the step (overstressRelaxation) and converges at
// first order through it.  Measured: alpha 1.1e-9 and 7.9e-11 off at 100 and 400 steps.
TEST(IncrementalOrder, RateDependentReversalConverges) {
  const std::string text =
      "Material \"m\",\"JC reversal\",\"MGEOSMaterial\"\n  rho 8\n  C0 4000\n  S1 1.5\n  gamma0 2\n  Cv 400\n"
      "  G 50000\n  hardening JohnsonCook\n  Ajc 100\n  Bjc 0\n  njc 1\n  Cjc 0.05\n  ep0jc 1\n  Tmjc 2000\n"
      "  mjc 1\nDone\n"
      "Path \"m\"\n  Temperature 300\n  Thermal isothermal\n  Output rows 7\n  Ramp 1e-5 F11 0.99\n"
      "  Ramp 5e-6 F11 0.995\nDone\n";
  const mgd::Scene scene = mgd::parseScene(text, "jc_reversal.path");
  mgd::RunOptions tight;
  tight.integrator = "cvode-bdf";
  tight.integratorGiven = true;
  tight.rtol = 1e-12;
  tight.atol = 1e-15;
  const auto ref = mgd::runScene(scene, tight);
  ASSERT_TRUE(ref.result.ok) << ref.result.failure;
  std::vector<double> err;
  for (long n : {100L, 400L}) {
    mgd::RunOptions opt;
    opt.integrator = "incremental";
    opt.steps = n;
    const auto rep = mgd::runScene(scene, opt);
    ASSERT_TRUE(rep.result.ok) << rep.result.failure;
    err.push_back(std::abs(rep.result.rows.back().state.alpha - ref.result.rows.back().state.alpha));
  }
  EXPECT_LT(err[0], 1e-8) << "alpha after the reversal, 100 steps";
  EXPECT_GT(err[0] / err[1], 3.0) << err[0] << " -> " << err[1];
}

}  // namespace
