// Objectivity (issue 5 item 4, SPEC §3.5): a superposed rigid rotation R(t) leaves the invariants p,
// seq, U, T, alpha unchanged and rotates the stress, sigma_rotated(t) = R(t) sigma(t) R(t)^T, for both
// materials and every hardening law, at any rotation rate (here 1 turn and 1000 turns over the path).
//
// The path: uniaxial strain F11 1 -> 0.95 together with a shear F12 0 -> 0.05 (the stress is not
// coaxial with the strain rate, so the spin terms matter), then a hold, 1.1e-3 s in all, adiabatic.
// The lab-frame F is R(t) F(t), with R about z at a constant rate.  Each rotated run is compared with
// the unrotated run of the same scene at every output row.  Exact for the equations (the Jaumann rate
// and the Lie derivative of Be_bar are objective).  The continuous integrators carry the state in the path
// frame and rotate it by R(t) in closed form (ode_system.hpp), so the bound is the run's promise, 100 rtol
// at the default rtol, relative to the unrotated run's largest value of each quantity, at any number of
// turns (measured <= 1.1e-10, HEMGEOS SL; the rest <= 1.1e-13).  When the state was integrated in the lab
// frame the integrator followed the rotation and its error grew with the turns: up to 2.5e-8 at one turn
// and 1.7e-5 at 1000.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <tuple>

#include "mgd/run/driver.hpp"
#include "mgd/io/scene.hpp"

namespace {

/// Seed copper EOS and shear modulus, with each law's properties (input units).  JC: the seed page.
/// SCGL: Steinberg, Cochran & Guinan, J. Appl. Phys. 51, 1498 (1980), copper (Y0 0.12 GPa, Ymax 0.64
/// GPa, beta 36, n 0.45, G'_P/G0 = 2.83e-5 /MPa, G'_T/G0 = -3.77e-4 /K).  SL: the same athermal part
/// with NairnMPM's default thermal constants (tests/data/README.md N3.6) and a Peierls stress of 200 MPa.
struct Law {
  const char* name;
  const char* block;
};
const Law kLaws[] = {
    {"elastic", ""},
    {"Linear", " hardening Linear\n yield 90\n Ep 1500\n"},
    {"Nonlinear", " hardening Nonlinear\n yield 90\n Khard 50\n nhard 0.3\n"},
    {"Nonlinear2", " hardening 6\n yield 90\n Khard 3\n nhard 0.31\n"},
    {"JohnsonCook",
     " hardening JohnsonCook\n Ajc 90\n Bjc 292\n njc .31\n Cjc 0.025\n ep0jc 1\n Tmjc 1356\n mjc 1.09\n"},
    {"SCGL", " hardening SCGL\n yield 120\n yieldMax 640\n betahard 36\n nhard 0.45\n GPpG0 2.83e-5\n GTpG0 -3.77e-4\n"},
    {"SL",
     " hardening SL\n yield 120\n yieldMax 640\n betahard 36\n nhard 0.45\n GPpG0 2.83e-5\n GTpG0 -3.77e-4\n"
     " Uk 0.31\n YP 200\n C1SL 0.71e6\n C2SL 0.012\n"},
};

std::string scene(const std::string& type, const Law& law, double turns) {
  std::string s = "Material \"cu\",\"Copper\",\"" + type + "\"\n C0 3933\n S1 1.5\n gamma0 1.99\n rho 8.96\n" +
                  " G 48000\n Cv 385\n" + law.block + "Done\nPath \"cu\"\n Temperature 298\n";
  if (turns > 0.0) {
    char b[64];
    std::snprintf(b, sizeof b, " Rotation %.17g axis z\n", 2.0 * std::numbers::pi * turns / 1.1e-3);
    s += b;
  }
  s += " Output rows 56\n Ramp 1e-4 F11 0.95 F12 0.05\n Hold 1e-3\nDone\n";
  return s;
}

mgd::RunResult run(const std::string& text) {
  mgd::RunOptions opt;  // the default integrator and tolerances
  return mgd::runScene(mgd::parseScene(text, "objectivity.path"), opt).result;
}

double seqOf(const mgd::PointState& s) { return mgd::vonMises(s.s); }

using Param = std::tuple<std::string, int>;  // material type, law index

class Objectivity : public ::testing::TestWithParam<Param> {};

TEST_P(Objectivity, RigidRotationLeavesInvariantsAndRotatesStress) {
  const auto& [type, lawIndex] = GetParam();
  const Law& law = kLaws[lawIndex];
  const mgd::RunResult b = run(scene(type, law, 0.0));
  ASSERT_TRUE(b.ok) << b.failure;
  // Scales: the largest value of each invariant on the unrotated path.
  double pMax = 0, seqMax = 0, UMax = 0, dTMax = 0, aMax = 0;
  for (const auto& row : b.rows) {
    const auto& s = row.state;
    pMax = std::max(pMax, std::abs(s.p));
    seqMax = std::max(seqMax, seqOf(s));
    UMax = std::max(UMax, std::abs(s.U));
    dTMax = std::max(dTMax, std::abs(s.T - 298.0));
    aMax = std::max(aMax, s.alpha);
  }
  ASSERT_GT(seqMax, 0.0);
  if (lawIndex > 0) {
    ASSERT_GT(aMax, 1e-3) << law.name << ": the path must be plastic";
  }
  for (double turns : {1.0, 1000.0}) {
    const mgd::RunResult a = run(scene(type, law, turns));
    ASSERT_TRUE(a.ok) << turns << " turns: " << a.failure;
    ASSERT_EQ(a.rows.size(), b.rows.size());
    const double bound = 100.0 * mgd::kDefaultRtol;
    double dp = 0, dseq = 0, dU = 0, dT = 0, dA = 0, dSigma = 0;
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      const auto& sa = a.rows[i].state;
      const auto& sb = b.rows[i].state;
      ASSERT_DOUBLE_EQ(sa.t, sb.t);
      dp = std::max(dp, std::abs(sa.p - sb.p));
      dseq = std::max(dseq, std::abs(seqOf(sa) - seqOf(sb)));
      dU = std::max(dU, std::abs(sa.U - sb.U));
      dT = std::max(dT, std::abs(sa.T - sb.T));
      dA = std::max(dA, std::abs(sa.alpha - sb.alpha));
      // The lab stress is the unrotated one turned by R(t) (angle = rate t about z).
      const double angle = 2.0 * std::numbers::pi * turns / 1.1e-3 * sa.t;
      const mgd::Mat3 R = Eigen::AngleAxisd(angle, mgd::Vec3::UnitZ()).toRotationMatrix();
      const mgd::Mat3 expected = R * sb.sigma() * R.transpose();
      dSigma = std::max(dSigma, (sa.sigma() - expected).cwiseAbs().maxCoeff());
      // And the lab F is R F.
      ASSERT_LT((sa.F - R * sb.F).cwiseAbs().maxCoeff(), 1e-12) << "t = " << sa.t;
    }
    const std::string what = type + " " + law.name + ", " + std::to_string(static_cast<int>(turns)) + " turns";
    const double worst = std::max({dp / pMax, dseq / seqMax, dU / UMax, dT / std::max(dTMax, 1.0),
                                   dA / std::max(aMax, 1e-3), dSigma / (pMax + seqMax)});
    RecordProperty(std::string(law.name) + "_" + std::to_string(static_cast<int>(turns)), std::to_string(worst));
    EXPECT_LE(dp, bound * pMax) << what;
    EXPECT_LE(dseq, bound * seqMax) << what;
    EXPECT_LE(dU, bound * UMax) << what;
    EXPECT_LE(dT, bound * std::max(dTMax, 1.0)) << what;
    EXPECT_LE(dA, bound * std::max(aMax, 1e-3)) << what;
    // sigma includes p (~1e4 MPa): its rotated components follow to the same relative bound.
    EXPECT_LE(dSigma, bound * (pMax + seqMax)) << what;
  }
}

std::string paramName(const ::testing::TestParamInfo<Param>& info) {
  return std::get<0>(info.param).substr(0, std::get<0>(info.param).size() - 8) + "_" +
         kLaws[std::get<1>(info.param)].name;
}

INSTANTIATE_TEST_SUITE_P(AllMaterialsAllLaws, Objectivity,
                         ::testing::Combine(::testing::Values(std::string("MGEOSMaterial"), std::string("HEMGEOSMaterial")),
                                            ::testing::Range(0, static_cast<int>(std::size(kLaws)))),
                         paramName);

}  // namespace
