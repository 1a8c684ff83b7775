// The error measure of the tests that run a law through the integrators (test_laws_integrators.cpp,
// test_law_every_integrator.cpp): max over rows and over the columns sxx, p, seq, T, alpha, U of
// |a - b| / max|b| (the measure of `mgdriver compare`'s "scaled"); the runs must have the same rows.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mgd/integrate/integrator.hpp"

namespace mgd::test {

inline double scaledError(const RunResult& a, const RunResult& b) {
  using Get = double (*)(const PointState&);
  const Get columns[] = {
      [](const PointState& s) { return s.sigma()(0, 0); }, [](const PointState& s) { return s.p; },
      [](const PointState& s) { return vonMises(s.s); }, [](const PointState& s) { return s.T; },
      [](const PointState& s) { return s.alpha; },          [](const PointState& s) { return s.U; }};
  EXPECT_EQ(a.rows.size(), b.rows.size());
  double worst = 0.0;
  for (Get f : columns) {
    double scale = 0.0, diff = 0.0;
    for (std::size_t i = 0; i < std::min(a.rows.size(), b.rows.size()); ++i) {
      scale = std::max(scale, std::abs(f(b.rows[i].state)));
      diff = std::max(diff, std::abs(f(a.rows[i].state) - f(b.rows[i].state)));
    }
    if (scale > 0.0) worst = std::max(worst, diff / scale);
  }
  return worst;
}

}  // namespace mgd::test
