// Everyday use (issue 15): the suggestion of a column written without its unit, the sweep parameter
// forms of grid and Latin hypercube, durations from rates, and the domain warnings on rows made here.
// Expected values are computed in the test from the inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mgd/check.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/scene.hpp"
#include "mgd/sweep.hpp"

namespace {

const std::string kCopper =
    "Material \"copper\",\"Copper\",\"MGEOSMaterial\"\n C0 3933\n S1 1.5\n gamma0 1.99\n rho 8.96\n G 48000\n"
    " Cv 385\n hardening \"JohnsonCook\"\n Ajc 90\n Bjc 292\n njc .31\n Cjc 0.025\n ep0jc 1\n Tmjc 1356\n"
    " mjc 1.09\nDone\n";

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(Everyday, ColumnWithoutItsUnitSuggestsIt) {
  const auto cols = mgd::csvColumns(true);
  EXPECT_EQ(mgd::nearestWord("sxx", cols), "sxx_MPa");
  EXPECT_EQ(mgd::nearestWord("p", cols), "p_MPa");
  EXPECT_EQ(mgd::nearestWord("T", cols), "T_K");
  EXPECT_EQ(mgd::nearestWord("Us", cols), "Us_m_s");
  EXPECT_EQ(mgd::nearestWord("F11", cols), "F11");  // exact names are unchanged
}

TEST(Everyday, SweepGridValuesAreTheDecimalsMeant) {
  const auto p = mgd::parseSweepParam("S1=1.3:1.4:6");
  ASSERT_EQ(p.values.size(), 6u);
  const std::vector<double> want = {1.3, 1.32, 1.34, 1.36, 1.38, 1.4};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(p.values[i], want[i]) << i;  // the same double
}

TEST(Everyday, LatinHypercubeTakesRangesOnly) {
  const auto lhs = mgd::SweepSampling::LatinHypercube;
  const auto r = mgd::parseSweepParam("S1=1.2:1.6", lhs);
  EXPECT_EQ(r.lo, 1.2);
  EXPECT_EQ(r.hi, 1.6);
  EXPECT_THROW(mgd::parseSweepParam("S1=1.2:1.6:5", lhs), mgd::InputError);  // a COUNT would be ignored
  EXPECT_THROW(mgd::parseSweepParam("S1=1.2,1.4,1.6", lhs), mgd::InputError);  // a list is not a range
  EXPECT_THROW(mgd::parseSweepParam("S1=1.6:1.2", lhs), mgd::InputError);
  EXPECT_THROW(mgd::parseSweepParam("S1=1.2:1.6"), mgd::InputError);  // grid: START:STOP:COUNT
}

TEST(Everyday, RampDurationFromATrueOrEngineeringRate) {
  const auto scene = mgd::parseScene(kCopper + "Path\n Ramp 1e-5 F11 0.9\n Ramp rate 1e4 F11 0.8\n"
                                               " Ramp erate 1e3 F11 0.85\n Velgrad until F11 0.7 L11 -2e3\nDone\n",
                                     "rates.path");
  const auto& seg = scene.path.segments;
  ASSERT_EQ(seg.size(), 4u);
  EXPECT_NEAR(seg[1].duration, std::log(0.9 / 0.8) / 1e4, 1e-15 * seg[1].duration);
  EXPECT_NEAR(seg[2].duration, 0.05 / 1e3, 1e-13 * seg[2].duration);
  EXPECT_NEAR(seg[3].duration, std::log(0.85 / 0.7) / 2e3, 1e-13 * seg[3].duration);
  // A sweep of the target recomputes the duration.
  const auto swept = mgd::applySweepMember(scene, {mgd::parseSweepParam("seg2.F11=0.82")}, {0.82});
  EXPECT_NEAR(swept.path.segments[1].duration, std::log(0.9 / 0.82) / 1e4, 1e-15);
  EXPECT_NEAR(swept.path.segments[2].duration, 0.03 / 1e3, 1e-13);
}

TEST(Everyday, DomainWarningsAtTheFirstRowPastEachLevel) {
  const auto scene = mgd::parseScene(kCopper + "Path\n Ramp 1e-4 F11 0.9\nDone\n", "dom.path");
  const double K0 = 8960.0 * 3933.0 * 3933.0, pFit = K0 * 2.5, etaMax = 1.0 / 1.5;
  EXPECT_NEAR(mgd::fitPressureLimit(scene.material()), pFit, 1e-9 * pFit);
  EXPECT_NEAR(mgd::tensionPressureLimit(scene.material()), -K0 / 100, 1e-9 * K0);
  std::vector<mgd::OutputRow> rows(5);
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].state.t = 1e-6 * static_cast<double>(i);
  rows[1].state.T = 1356.0;                       // at Tmjc: melt
  rows[2].state.p = 1.01 * pFit;                  // beyond the fit
  rows[3].state.F(0, 0) = 1.0 - 0.91 * etaMax;    // past 0.9 eta_max: eta = 0.6067
  rows[4].state.p = -0.011 * K0;                  // tension
  rows[4].state.T = 1400.0;                       // a second melt row: one warning only
  const auto w = mgd::resultDomainWarnings(scene, rows);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_TRUE(contains(w[0].message, "at t = 1e-06 s T = 1356 K is past the melt temperature")) << w[0].message;
  EXPECT_TRUE(contains(w[1].message, "at t = 2e-06 s p = ")) << w[1].message;
  EXPECT_TRUE(contains(w[2].message, "at t = 3e-06 s eta = 0.6067 is within 10 % of the compression limit")) << w[2].message;
  EXPECT_TRUE(contains(w[3].message, "at t = 4e-06 s p = ")) << w[3].message;
  EXPECT_TRUE(contains(w[3].message, "below -K0/100")) << w[3].message;
  // Just below every level: no warning.
  std::vector<mgd::OutputRow> calm(1);
  calm[0].state.T = 1355.9;
  calm[0].state.p = 0.99 * pFit;
  calm[0].state.F(0, 0) = 1.0 - 0.89 * etaMax;
  EXPECT_TRUE(mgd::resultDomainWarnings(scene, calm).empty());
  calm[0].state.p = -0.0099 * K0;
  EXPECT_TRUE(mgd::resultDomainWarnings(scene, calm).empty());
}
