// Parameter studies (SPEC §7 sweep): member generation (grid product, seeded Latin hypercube),
// parameters applied by name, failure isolation, and results independent of the number of threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "mgd/run/driver.hpp"
#include "mgd/io/scene.hpp"
#include "mgd/sweep.hpp"

namespace {

/// One CSV line split at the commas outside double quotes (the reason column is quoted).
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted)
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

/// The value of column `name` of a split row, given its split header (NaN if absent).
double column(const std::vector<std::string>& header, const std::vector<std::string>& row, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end() || static_cast<std::size_t>(it - header.begin()) >= row.size()) return std::nan("");
  return std::stod(row[static_cast<std::size_t>(it - header.begin())]);
}

const char* kScene =
    "Material \"cu\",\"Copper\",\"MGEOSMaterial\"\n C0 3933\n S1 1.5\n gamma0 1.99\n rho 8.96\n G 48000\n Cv 385\n"
    " hardening \"JohnsonCook\"\n Ajc 90\n Bjc 292\n njc .31\n Cjc 0.025\n ep0jc 1\n Tmjc 1356\n mjc 1.09\nDone\n"
    "Path\n Output rows 11\n Ramp 1e-5 F11 0.99\nDone\n";

TEST(SweepMembers, GridIsTheFullProduct) {
  const auto a = mgd::parseSweepParam("S1=1.4:1.6:5");
  const auto b = mgd::parseSweepParam("Ajc=80,90,100");
  ASSERT_EQ(a.values.size(), 5u);
  EXPECT_DOUBLE_EQ(a.values[0], 1.4);
  EXPECT_DOUBLE_EQ(a.values[4], 1.6);
  EXPECT_NEAR(a.values[2], 1.5, 1e-15);
  const auto m = mgd::sweepMembers({a, b}, mgd::SweepSampling::Grid, 0, 0);
  ASSERT_EQ(m.size(), 15u);
  std::set<std::pair<double, double>> seen;
  for (const auto& v : m) seen.insert({v[0], v[1]});
  EXPECT_EQ(seen.size(), 15u);                 // every combination once
  EXPECT_DOUBLE_EQ(m[1][1], 90.0);             // last parameter fastest
  EXPECT_DOUBLE_EQ(m[3][0], a.values[1]);
}

TEST(SweepMembers, LatinHypercubeStrataBoundsAndSeed) {
  const auto a = mgd::parseSweepParam("S1=1.0:2.0:2"), b = mgd::parseSweepParam("gamma0=1.5:2.5:2");
  const long N = 50;
  const auto m1 = mgd::sweepMembers({a, b}, mgd::SweepSampling::LatinHypercube, N, 42);
  const auto m2 = mgd::sweepMembers({a, b}, mgd::SweepSampling::LatinHypercube, N, 42);
  const auto m3 = mgd::sweepMembers({a, b}, mgd::SweepSampling::LatinHypercube, N, 43);
  ASSERT_EQ(m1.size(), static_cast<std::size_t>(N));
  EXPECT_EQ(m1, m2);  // same seed, same sample
  EXPECT_NE(m1, m3);
  for (std::size_t k = 0; k < 2; ++k) {
    const double lo = k == 0 ? 1.0 : 1.5;
    std::vector<int> perStratum(N, 0);
    for (const auto& v : m1) {
      ASSERT_GE(v[k], lo);
      ASSERT_LT(v[k], lo + 1.0);
      ++perStratum[static_cast<std::size_t>((v[k] - lo) * static_cast<double>(N))];
    }
    EXPECT_TRUE(std::all_of(perStratum.begin(), perStratum.end(), [](int c) { return c == 1; }));  // one per stratum
  }
}

TEST(SweepMembers, BadSpecsAreInputErrors) {
  EXPECT_THROW(mgd::parseSweepParam("S1"), mgd::InputError);
  EXPECT_THROW(mgd::parseSweepParam("S1=1:2"), mgd::InputError);
  EXPECT_THROW(mgd::parseSweepParam("S1=1:2:0"), mgd::InputError);
  EXPECT_THROW(mgd::parseSweepParam("S1=a,b"), mgd::InputError);
  const auto scene = mgd::parseScene(kScene, "s.path");
  EXPECT_THROW(mgd::applySweepMember(scene, {mgd::parseSweepParam("Ajcc=1")}, {1.0}), mgd::InputError);
  EXPECT_THROW(mgd::applySweepMember(scene, {mgd::parseSweepParam("seg9.duration=1")}, {1.0}), mgd::InputError);
}

TEST(SweepApply, MaterialAndPathQuantities) {
  const auto scene = mgd::parseScene(kScene, "s.path");
  const auto s = mgd::applySweepMember(
      scene, {mgd::parseSweepParam("Ajc=100"), mgd::parseSweepParam("seg1.F11=0.98"), mgd::parseSweepParam("S1=1.4")},
      {100.0, 0.98, 1.4});
  EXPECT_DOUBLE_EQ(std::get<mgd::JohnsonCookHardening>(s.material().hardening).A, 100e6);  // input units (MPa)
  EXPECT_DOUBLE_EQ(*s.path.segments[0].Ftarget[0], 0.98);
  EXPECT_DOUBLE_EQ(s.material().eos.S1, 1.4);
  EXPECT_DOUBLE_EQ(scene.material().eos.S1, 1.5);  // the base scene is unchanged
}

TEST(SweepRun, FailureIsolationAndThreadIndependence) {
  const auto scene = mgd::parseScene(kScene, "s.path");
  // Tmjc = 250 K is below the reference temperature: that member fails validation, the others run.
  const std::vector<mgd::SweepParam> params = {mgd::parseSweepParam("Tmjc=1356,250,1200,1000")};
  const auto members = mgd::sweepMembers(params, mgd::SweepSampling::Grid, 0, 0);
  mgd::SweepOptions o1;
  o1.jobs = 1;
  o1.progress = false;
  mgd::SweepOptions o2 = o1;
  o2.jobs = 2;
  const auto r1 = mgd::runSweep(scene, params, members, o1), r2 = mgd::runSweep(scene, params, members, o2);
  EXPECT_EQ(r1.failed, 1);
  ASSERT_EQ(r1.rows.size(), 4u);
  EXPECT_NE(r1.rows[1].find(",failed,"), std::string::npos);
  EXPECT_NE(r1.rows[1].find("Tmjc"), std::string::npos);  // the reason names the cause
  for (std::size_t i : {0u, 2u, 3u}) EXPECT_NE(r1.rows[i].find(",ok,"), std::string::npos);
  // Identical rows for 1 and 2 threads, but for the wall time (last column).
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_EQ(r1.rows[i].substr(0, r1.rows[i].rfind(',')), r2.rows[i].substr(0, r2.rows[i].rfind(',')));
  // Lower melt temperature, more thermal softening: lower final seq (member 3 vs 0).  On the yield
  // surface seq = (A + B alpha^n) R Theta(T), Theta = 1 - ((T - 298)/(Tm - 298))^m, so seq divided by
  // (A + B alpha^n) Theta at each member's own final alpha and T leaves the rate factor R, the same for
  // both (the same strain rate; R differs by C ln of the ratio of their plastic rates, < 1e-4 here).
  ASSERT_EQ(r1.header.substr(0, 12), "member,Tmjc,");
  const auto h = splitCsv(r1.header);
  const auto m0 = splitCsv(r1.rows[0]), m3 = splitCsv(r1.rows[3]);
  EXPECT_LT(column(h, m3, "seq_MPa"), column(h, m0, "seq_MPa"));
  auto rateFactor = [&](const std::vector<std::string>& m, double Tm) {
    const double theta = 1.0 - std::pow((column(h, m, "T_K") - 298.0) / (Tm - 298.0), 1.09);
    return column(h, m, "seq_MPa") / ((90.0 + 292.0 * std::pow(column(h, m, "alpha"), 0.31)) * theta);
  };
  EXPECT_NEAR(rateFactor(m3, 1000.0) / rateFactor(m0, 1356.0), 1.0, 1e-4);
}

// The summary row and the --each CSV of every member against a direct run of the same scene written
// with the member's values in its text (not through applySweepMember): the final state, the peak
// columns (max over the direct run's rows) and the member file's last row, to the 17 digits written.
TEST(SweepRun, SummaryAndEachMatchDirectRuns) {
  const auto scene = mgd::parseScene(kScene, "s.path");
  const std::vector<mgd::SweepParam> params = {mgd::parseSweepParam("Ajc=80,100"),
                                               mgd::parseSweepParam("seg1.F11=0.98,0.99")};
  const auto members = mgd::sweepMembers(params, mgd::SweepSampling::Grid, 0, 0);
  mgd::SweepOptions opt;
  opt.jobs = 2;
  opt.progress = false;
  opt.eachDir = ::testing::TempDir() + "sweep_each";
  const auto sum = mgd::runSweep(scene, params, members, opt);
  ASSERT_EQ(sum.failed, 0);
  const auto h = splitCsv(sum.header);
  for (std::size_t i = 0; i < members.size(); ++i) {
    std::string text = kScene;
    text.replace(text.find("Ajc 90"), 6, "Ajc " + std::to_string(static_cast<int>(members[i][0])));
    text.replace(text.find("F11 0.99"), 8, members[i][1] == 0.98 ? "F11 0.98" : "F11 0.99");
    const auto direct = mgd::runScene(mgd::parseScene(text, "direct.path"), mgd::RunOptions{}).result;
    ASSERT_TRUE(direct.ok) << direct.failure;
    const auto row = splitCsv(sum.rows[i]);
    const auto& e = direct.rows.back().state;
    const double tight = 1e-14;  // the same run: identical but for the last digit of %.17g
    EXPECT_NEAR(column(h, row, "Ajc"), members[i][0], 0.0);
    EXPECT_NEAR(column(h, row, "F11"), e.F(0, 0), tight);
    EXPECT_NEAR(column(h, row, "sxx_MPa"), e.sigma()(0, 0) * 1e-6, tight * std::abs(e.sigma()(0, 0)) * 1e-6);
    EXPECT_NEAR(column(h, row, "seq_MPa"), mgd::vonMises(e.s) * 1e-6, tight * mgd::vonMises(e.s) * 1e-6);
    EXPECT_NEAR(column(h, row, "T_K"), e.T, tight * e.T);
    EXPECT_NEAR(column(h, row, "alpha"), e.alpha, tight);
    EXPECT_NEAR(column(h, row, "final_alpha"), e.alpha, tight);
    double peakSxx = 0, peakP = -1e300, peakT = 0;
    for (const auto& r : direct.rows) {
      peakSxx = std::max(peakSxx, std::abs(r.state.sigma()(0, 0)) * 1e-6);
      peakP = std::max(peakP, r.state.p * 1e-6);
      peakT = std::max(peakT, r.state.T);
    }
    EXPECT_NEAR(column(h, row, "peak_abs_sxx_MPa"), peakSxx, tight * peakSxx);
    EXPECT_NEAR(column(h, row, "peak_p_MPa"), peakP, tight * peakP);
    EXPECT_NEAR(column(h, row, "peak_T_K"), peakT, tight * peakT);
    // The member's own CSV: as many rows as the direct run, and its last row the same state.
    char name[64];
    std::snprintf(name, sizeof name, "/member_%06zu.csv", i);
    std::ifstream in(opt.eachDir + name);
    ASSERT_TRUE(in.good()) << opt.eachDir + name;
    std::string line, header, last;
    std::getline(in, header);
    std::size_t n = 0;
    while (std::getline(in, line)) last = line, ++n;
    EXPECT_EQ(n, direct.rows.size());
    const auto fh = splitCsv(header), fl = splitCsv(last);
    EXPECT_NEAR(column(fh, fl, "sxx_MPa"), e.sigma()(0, 0) * 1e-6, tight * std::abs(e.sigma()(0, 0)) * 1e-6);
    EXPECT_NEAR(column(fh, fl, "U_J_kg"), e.U, tight * e.U);
    EXPECT_NEAR(column(fh, fl, "t_s"), e.t, 0.0);
  }
}

}  // namespace
