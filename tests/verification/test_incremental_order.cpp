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
