// The copper Hugoniot scene against experiment: Us(up) of paths/copper_hugoniot.path (seed copper,
// shocks from rest to up = 0.2 ... 3 km/s) must lie within the scatter of Marsh (1980)'s copper shots
// (reference/hugoniot/copper_marsh1980.csv, LASL Shock Hugoniot Data pp. 57-60).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mgd/run/driver.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/io/scene.hpp"

namespace {

TEST(HugoniotMarsh1980, UsUpWithinTheDataScatter) {
  const std::string src = MGD_SOURCE_DIR;
  const auto scene = mgd::loadScene(src + "/paths/copper_hugoniot.path");
  const auto rep = mgd::runScene(scene, mgd::RunOptions{});
  ASSERT_TRUE(rep.result.ok) << rep.result.failure;
  std::vector<double> up, Us;  // model, m/s
  for (const auto& r : rep.result.rows)
    if (r.shock) {
      up.push_back(r.up);
      Us.push_back(r.Us);
    }
  ASSERT_EQ(up.size(), 6u);

  const auto data = mgd::parseCsv(mgd::readTextFile(src + "/reference/hugoniot/copper_marsh1980.csv"), "marsh", true);
  const int iUp = data.columnIndex("Up_km_s"), iUs = data.columnIndex("Us_km_s");
  ASSERT_GE(iUp, 0);
  ASSERT_GE(iUs, 0);
  // Shots inside the scene's range of up; the model's Us(up) linear between its shock points.
  std::vector<double> x, y, res;
  for (const auto& row : data.rows) {
    const double u = row[static_cast<std::size_t>(iUp)] * 1e3, s = row[static_cast<std::size_t>(iUs)] * 1e3;
    if (u < up.front() || u > up.back()) continue;
    std::size_t j = 1;
    while (j + 1 < up.size() && up[j] < u) ++j;
    const double model = Us[j - 1] + (Us[j] - Us[j - 1]) * (u - up[j - 1]) / (up[j] - up[j - 1]);
    x.push_back(u);
    y.push_back(s);
    res.push_back(s - model);
  }
  ASSERT_GT(res.size(), 100u);
  // The data's own scatter: residuals about their least-squares line over the same range.
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), icpt = (sy - slope * sx) / n;
  double scatter = 0, rms = 0, mean = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    scatter += std::pow(y[i] - (icpt + slope * x[i]), 2);
    rms += res[i] * res[i];
    mean += res[i];
  }
  scatter = std::sqrt(scatter / n);
  rms = std::sqrt(rms / n);
  mean /= n;
  std::printf("Marsh 1980 copper, %zu shots with %.0f <= up <= %.0f m/s: data fit Us = %.1f + %.4f up (rms scatter "
              "%.1f m/s); model residual rms %.1f m/s, mean %.1f m/s\n",
              x.size(), up.front(), up.back(), icpt, slope, scatter, rms, mean);
  RecordProperty("rms_residual_m_s", std::to_string(rms));
  RecordProperty("data_scatter_m_s", std::to_string(scatter));
  // Within the scatter: the model's rms residual at most 25 % above the data's scatter about its own
  // best line, and no bias larger than the scatter.
  EXPECT_LE(rms, 1.25 * scatter);
  EXPECT_LE(std::abs(mean), scatter);
}

}  // namespace
