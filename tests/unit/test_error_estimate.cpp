// run --estimate-error: the estimated global error (a second run at rtol/1000, atol/1000; incremental:
// 4x the steps with Richardson) is within a factor 10 of the true error, measured against an
// independent, much tighter solution (rtol 1e-13, atol 1e-16), on copper_uniaxial_strain_1e3.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "mgd/run/driver.hpp"
#include "mgd/run/error_estimate.hpp"
#include "mgd/io/scene.hpp"
#include "mgd/sweep.hpp"

namespace {

const std::string kScene = std::string(MGD_SOURCE_DIR) + "/paths/copper_uniaxial_strain_1e3.path";

mgd::RunReport runAt(const mgd::Scene& s, double rtol, double atol) {
  mgd::RunOptions o;
  o.rtol = rtol;
  o.atol = atol;
  mgd::RunReport r = mgd::runScene(s, o);
  EXPECT_TRUE(r.result.ok) << r.result.failure;
  return r;
}

double largest(const std::vector<std::pair<std::string, double>>& v) {
  double m = 0.0;
  for (const auto& [n, x] : v) m = std::max(m, x);
  return m;
}

void expectWithinFactor10(double rtol) {
  const mgd::Scene s = mgd::loadScene(kScene);
  const mgd::RunReport truth = runAt(s, 1e-13, 1e-16);
  const mgd::RunReport run = runAt(s, rtol, rtol * 1e-3);  // explicit atol: the default is about to change
  const mgd::ErrorEstimate e = mgd::estimateError(s, run.options, run);
  ASSERT_TRUE(e.ok) << e.note;
  const auto trueErr = mgd::scaledDifferences(s, run, truth);
  const double t = largest(trueErr);
  ASSERT_GT(t, 0.0);
  EXPECT_GT(e.overall, t / 10.0) << "rtol " << rtol << ": estimate " << e.overall << ", true " << t;
  EXPECT_LT(e.overall, t * 10.0) << "rtol " << rtol << ": estimate " << e.overall << ", true " << t;
  // Column by column, wherever the true error is above the truth's own error level (1e-3 of the worst).
  std::map<std::string, double> est(e.columns.begin(), e.columns.end());
  for (const auto& [name, te] : trueErr) {
    if (te < 1e-3 * t) continue;
    EXPECT_GT(est[name], te / 10.0) << name << " at rtol " << rtol;
    EXPECT_LT(est[name], te * 10.0) << name << " at rtol " << rtol;
  }
  std::printf("rtol %.0e: estimate %.3g (%s), true %.3g, ratio %.3g\n", rtol, e.overall, e.worstColumn.c_str(), t,
              e.overall / t);
}

TEST(ErrorEstimate, WithinFactor10OfTheTrueErrorAtRtol1e5) { expectWithinFactor10(1e-5); }
TEST(ErrorEstimate, WithinFactor10OfTheTrueErrorAtRtol1e8) { expectWithinFactor10(1e-8); }

TEST(ErrorEstimate, IncrementalRichardsonWithinFactor2) {
  // First order: the 1000-step run's error against the converged solution, and Richardson's estimate
  // (4/3)|a - b| from 4000 steps.
  const mgd::Scene s = mgd::loadScene(kScene);
  const mgd::RunReport truth = runAt(s, 1e-13, 1e-16);
  mgd::RunOptions o;
  o.integrator = "incremental";
  o.integratorGiven = true;
  o.steps = 1000;
  const mgd::RunReport run = mgd::runScene(s, o);
  ASSERT_TRUE(run.result.ok);
  const mgd::ErrorEstimate e = mgd::estimateError(s, run.options, run);
  ASSERT_TRUE(e.ok) << e.note;
  EXPECT_NE(e.method.find("4000 steps"), std::string::npos) << e.method;
  const double t = largest(mgd::scaledDifferences(s, run, truth));
  EXPECT_GT(e.overall, t / 2.0) << e.overall << " vs " << t;
  EXPECT_LT(e.overall, t * 2.0) << e.overall << " vs " << t;
}

TEST(ErrorEstimate, TighterOptions) {
  mgd::RunOptions o;
  o.rtol = 1e-6;
  o.atol = 1e-9;
  mgd::RunResult r;
  r.integrator = "arkode-erk";
  bool rich = true;
  const mgd::RunOptions t = mgd::refinedOptions(o, r, rich);
  EXPECT_FALSE(rich);
  EXPECT_DOUBLE_EQ(t.rtol, 1e-9);
  EXPECT_DOUBLE_EQ(t.atol, 1e-12);
  EXPECT_EQ(t.integrator, "arkode-erk");  // the same integrator
  o.rtol = 1e-12;
  EXPECT_DOUBLE_EQ(mgd::refinedOptions(o, r, rich).rtol, 1e-14);  // floored
}

TEST(ErrorEstimate, SweepSummaryHasTheColumn) {
  const mgd::Scene s = mgd::loadScene(kScene);
  const auto params = std::vector<mgd::SweepParam>{mgd::parseSweepParam("Ajc=80,100")};
  const auto members = mgd::sweepMembers(params, mgd::SweepSampling::Grid, 0, 0);
  mgd::SweepOptions so;
  so.jobs = 1;
  so.progress = false;
  so.run.rtol = 1e-6;
  so.run.atol = 1e-9;
  so.estimateError = true;
  const mgd::SweepSummary sum = mgd::runSweep(s, params, members, so, {});
  ASSERT_EQ(sum.header.substr(sum.header.rfind(',') + 1), "error_estimate");
  for (const auto& row : sum.rows) {
    const double e = std::stod(row.substr(row.rfind(',') + 1));
    EXPECT_GT(e, 1e-9) << row;  // rtol 1e-6: an error of order 1e-6..1e-4, not zero
    EXPECT_LT(e, 1e-2) << row;
  }
  so.estimateError = false;
  EXPECT_EQ(mgd::runSweep(s, params, members, so, {}).header.find("error_estimate"), std::string::npos);
}

}  // namespace
