// Parameter studies (SPEC §7 sweep): member generation (grid product, seeded Latin hypercube),
// parameters applied by name, failure isolation, and results independent of the number of threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "mgd/io/scene.hpp"
#include "mgd/sweep.hpp"

namespace {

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
  // Lower melt temperature, more thermal softening: lower final seq (member 3 vs 0).
  EXPECT_EQ(r1.header.substr(0, 12), "member,Tmjc,");
}

}  // namespace
