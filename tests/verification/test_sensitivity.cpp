// Forward sensitivities (issue 13, run --sensitivity) against central finite differences of tight runs
// (the independent reference: two runs with the parameter moved by +-h = 1e-4 p, rtol 1e-12 or 1e-11), on scenes that
// exercise the pieces of the method: events with a state map (yield onset, JC's xi = alpha^n),
// stress control (free F components as states), a shock with its Rankine-Hugoniot solve and release,
// and the initial temperature (through the initial state and the law).  tools/sensitivity_check.py runs every shipped scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mgd/hugoniot.hpp"
#include "mgd/integrate/sensitivity.hpp"
#include "mgd/run/driver.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/diagnostics.hpp"
#include "mgd/io/material_parser.hpp"
#include "mgd/sweep.hpp"

namespace {

const std::string kPaths = MGD_SOURCE_DIR "/paths/";

mgd::RunResult runWith(const mgd::Scene& base, const std::string& param, double value, double rtol) {
  mgd::SweepParam p;
  p.name = param;
  p.values = {value};
  mgd::RunOptions opt;
  opt.rtol = rtol;
  opt.integratorGiven = true;
  return mgd::runScene(mgd::applySweepMember(base, {p}, {value}), opt).result;
}

/// Largest error over the columns of d(column)/d(param), each relative to the column's largest
/// |derivative| (the stress columns sxx..seq share the largest of theirs: a stress held at its target has a
/// derivative that is zero but for noise; columns whose derivative is zero to 1e-9 of their own scale over
/// |p| skipped).
/// relStep: the differences' step over |p|; byColumn (if given): every column's error.
double worstErrorOf(const mgd::Scene& scene, const std::string& param, double fdRtol, std::string& worstColumn,
                    double relStep = 1e-4, std::map<std::string, double>* byColumn = nullptr) {
  const double p = param == "Temperature" ? scene.path.T0 : *mgd::materialPropertyValue(scene.material(), param);
  const double h = relStep * std::abs(p);
  const mgd::RunResult plus = runWith(scene, param, p + h, fdRtol), minus = runWith(scene, param, p - h, fdRtol);
  mgd::RunOptions opt;
  opt.sensitivities = {param};
  const mgd::RunResult s = mgd::runScene(scene, opt).result;
  EXPECT_TRUE(plus.ok && minus.ok && s.ok) << s.failure;
  EXPECT_EQ(s.sensitivityParams, std::vector<std::string>{param});
  EXPECT_EQ(plus.rows.size(), s.rows.size());
  EXPECT_EQ(minus.rows.size(), s.rows.size());
  if (plus.rows.size() != s.rows.size() || minus.rows.size() != s.rows.size()) return 1.0;
  const auto names = mgd::csvColumns();
  constexpr std::size_t kFirstStress = 11, kLastStress = 18;  // sxx_MPa .. seq_MPa
  auto fdOf = [&](std::size_t c) {
    std::vector<double> fd;
    for (std::size_t i = 0; i < s.rows.size(); ++i)
      fd.push_back((mgd::csvValues(plus.rows[i])[c] - mgd::csvValues(minus.rows[i])[c]) / (2.0 * h));
    return fd;
  };
  auto maxAbs = [](const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
  };
  double stressScale = 0.0;
  for (std::size_t c = kFirstStress; c <= kLastStress; ++c) stressScale = std::max(stressScale, maxAbs(fdOf(c)));
  double worst = 0.0;
  for (std::size_t c = 1; c + 1 < names.size(); ++c) {  // t_s and segment have no derivative
    const std::vector<double> fd = fdOf(c);
    double colScale = 0.0, err = 0.0;
    for (const auto& r : plus.rows) colScale = std::max(colScale, std::abs(mgd::csvValues(r)[c]));
    const double own = maxAbs(fd);
    if (!(own > 1e-9 * colScale / std::abs(p))) continue;
    const double scale = c >= kFirstStress && c <= kLastStress ? stressScale : own;
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
      EXPECT_EQ(s.rows[i].sensitivities.size(), 1u);
      err = std::max(err, std::abs(s.rows[i].sensitivities[0][c] - fd[i]) / scale);
    }
    if (byColumn) (*byColumn)[names[c]] = err;
    if (err > worst) {
      worst = err;
      worstColumn = names[c];
    }
  }
  return worst;
}

double worstError(const std::string& sceneFile, const std::string& param, double fdRtol, std::string& worstColumn) {
  return worstErrorOf(mgd::loadScene(kPaths + sceneFile), param, fdRtol, worstColumn);
}

struct Case {
  const char* scene;
  const char* param;
  double fdRtol;  ///< of the difference's runs: its noise is about fdRtol / 1e-4 of a column's scale
};

class SensitivityVsFiniteDifferences : public ::testing::TestWithParam<Case> {};

TEST_P(SensitivityVsFiniteDifferences, AgreeTo1e5) {
  std::string column;
  const double e = worstError(GetParam().scene, GetParam().param, GetParam().fdRtol, column);
  EXPECT_LE(e, 1e-5) << GetParam().scene << " d/d" << GetParam().param << ": worst column " << column;
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, SensitivityVsFiniteDifferences,
    ::testing::Values(Case{"copper_uniaxial_strain_1e3.path", "Ajc", 1e-12},   // yield onset, xi = alpha^n
                      Case{"copper_uniaxial_strain_1e3.path", "S1", 1e-12},
                      Case{"pmma_uniaxial_stress_1e3.path", "yield", 1e-12},  // stress control
                      Case{"pmma_uniaxial_stress_1e3.path", "S1", 1e-12},     // 6.9e-5 with the 1e-6 step in unpack and events
                      Case{"copper_shock_release.path", "S1", 1e-11},         // shock, release (1e-12: 4x the time)
                      Case{"copper_shock_release.path", "Ajc", 1e-11},        // the jump's strength: implicitJumpSensitivity
                      Case{"copper_uniaxial_strain_1e3.path", "Temperature", 1e-12}),
    [](const auto& tp) {
      std::string n = std::string(tp.param.scene) + "_" + tp.param.param;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

// The implicit function theorem's other unknowns (jumpAt): an eta target (z = the Rayleigh line's end stress)
// and a stress target from a shocked state (z = J1, the line's end the target), the seed copper with strength.
TEST(SensitivityVsFiniteDifferencesShock, EtaAndStressTargets) {
  std::ifstream in(kPaths + "copper_shock_release.path");  // its material block, another path
  ASSERT_TRUE(in.good());
  std::stringstream whole;
  whole << in.rdbuf();
  std::string text = whole.str();
  text = text.substr(0, text.find("Path \"copper\""));
  text += "Path \"copper\"\n  Temperature 298\n  Output rows 5\n  Shock eta 0.03 single\n  Shock stress 20000\nDone\n";
  const mgd::Scene scene = mgd::parseScene(text, "eta_stress.path");
  for (const char* p : {"S1", "Ajc"}) {
    std::string column;
    EXPECT_LE(worstErrorOf(scene, p, 1e-12, column), 1e-5) << "d/d" << p << ": worst column " << column;
  }
}

// A review's path (issue 13): HEMGEOS Johnson-Cook copper in uniaxial stress, then every stress ramped to zero.
// Under stress control a parameter that moves the free F components little (gamma0: dF22/dgamma0 = 1.6e-4;
// Temperature: 3e-9 per K) had the stresses' derivatives off by 3.5e-5 (gamma0) and 2.2e-5 (Temperature): the
// rows' tangents and the segment's packed start were differenced along s_k with the parameter's step, which
// moved F by 3e-9 and rounded off (SegmentSensitivity::tangents, enter; docs/sensitivity/table.md).  What is
// left is the right-hand side's round-off, the same directional difference: about
// 1e-5 of these small stress derivatives (2e-5 here; its realisation moves with the step sequence: dsyy/dgamma0
// 2.0e-5 with the segments on the path's clock, 2.3e-5 on their own clocks with the augmented sensitivity
// system; the review's defect was 9e-4, then 3.5e-5), and 1e-4 - 1e-3 of the kinematic columns' (F, J, eta,
// alpha: 1e-7 per unit gamma0 in the unload, 1e-9 per K; README "Sensitivities", Accuracy).  The differences at
// h = 1e-3 p (at 1e-4 their own noise is 1.8e-5 here).
TEST(SensitivityVsFiniteDifferencesStressControl, UnloadMovesFLittle) {
  const mgd::Scene scene =
      mgd::loadScene(MGD_SOURCE_DIR "/tests/verification/sensitivity/jc_hemgeos_uniaxial_stress_unload.path");
  for (const char* p : {"gamma0", "Temperature"}) {
    std::string column;
    std::map<std::string, double> byColumn;
    worstErrorOf(scene, p, 1e-12, column, 1e-3, &byColumn);
    ASSERT_FALSE(byColumn.empty());
    for (const auto& [name, err] : byColumn) {
      const bool kinematic = name[0] == 'F' || name == "J" || name == "eta" || name == "alpha";
      const bool stress = name.size() > 4 && name.compare(name.size() - 4, 4, "_MPa") == 0;
      const double limit = kinematic ? 2e-3 : stress ? 3e-5 : 1e-5;
      EXPECT_LE(err, limit) << "d" << name << "/d" << p;
    }
  }
}

TEST(SensitivityInput, NeedsCvodeIntegrator) {
  const mgd::Scene scene = mgd::loadScene(kPaths + "copper_uniaxial_strain_1e3.path");
  mgd::RunOptions opt;
  opt.sensitivities = {"S1"};
  opt.integrator = "arkode-erk";
  try {
    mgd::runScene(scene, opt);
    FAIL() << "no error";
  } catch (const mgd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--sensitivity needs a CVODE integrator (cvode-bdf or cvode-adams), not arkode-erk"),
              std::string::npos)
        << e.what();
  }
}

TEST(SensitivityInput, UnknownParameterNamed) {
  const mgd::Scene scene = mgd::loadScene(kPaths + "copper_uniaxial_strain_1e3.path");
  mgd::RunOptions opt;
  opt.sensitivities = {"Ajcc"};
  try {
    mgd::runScene(scene, opt);
    FAIL() << "no error";
  } catch (const mgd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'Ajcc' is not a numeric property"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'Ajc'"), std::string::npos) << e.what();
  }
  opt.sensitivities = {"yield"};  // a Linear law's property, not Johnson-Cook's
  EXPECT_THROW(mgd::runScene(scene, opt), mgd::InputError);
}

TEST(SensitivityCsv, ColumnsNamedPerParameter) {
  const mgd::Scene scene = mgd::loadScene(kPaths + "copper_uniaxial_strain_1e3.path");
  mgd::RunOptions opt;
  opt.sensitivities = {"Ajc", "Temperature"};
  opt.columns = {"t_s", "sxx_MPa", "T_K"};
  const mgd::RunReport rep = mgd::runScene(scene, opt);
  ASSERT_TRUE(rep.result.ok) << rep.result.failure;
  const std::string csv = mgd::renderCsv(rep.result.rows, false, rep.physics.columns, rep.result.sensitivityParams);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t_s,sxx_MPa,T_K,dsxx_MPa/dAjc,dT_K/dAjc,dsxx_MPa/dTemperature,dT_K/dTemperature");
  // At t = 0 (at rest, T = Temperature): dT/dTemperature = 1, every other derivative 0.
  const auto& first = rep.result.rows.front().sensitivities;
  EXPECT_NEAR(first[1][20], 1.0, 1e-9);
  EXPECT_EQ(first[0][11], 0.0);
}

// The columns' derivatives along a state tangent (closed form) against central differences of csvValues
// along it, on a sheared, compressed, plastically loaded state with every column moving.
TEST(SensitivityCsv, ColumnDerivativesAreTheDifferencesOfTheColumns) {
  mgd::OutputRow row;
  mgd::PointState& s = row.state;
  s.t = 3e-5;
  s.F << 0.93, 0.04, -0.01, 0.02, 0.97, 0.03, 0.0, -0.02, 1.01;
  s.s << -120e6, 15e6, 4e6, 15e6, 70e6, -9e6, 4e6, -9e6, 50e6;
  s.p = 2.1e9;
  s.U = 4.2e4;
  s.T = 340.0;
  s.alpha = 0.031;
  s.phi = 1.9e3;
  s.q = 12.0;
  row.segment = 2;
  mgd::PointState d;
  d.F << 0.3, -0.2, 0.1, 0.05, -0.4, 0.2, 0.15, 0.1, 0.25;
  d.s << 3e8, -1e8, 2e7, -1e8, -2e8, 4e7, 2e7, 4e7, -1e8;
  d.p = -5e8;
  d.U = 7e3;
  d.T = 11.0;
  d.alpha = 0.002;
  d.phi = 30.0;
  d.q = -0.5;
  const std::vector<double> exact = mgd::csvDerivatives(row, d);
  const double h = 1e-6;
  mgd::OutputRow a = row, b = row;
  a.state = mgd::displacedState(s, mgd::flattenState(d), h);
  b.state = mgd::displacedState(s, mgd::flattenState(d), -h);
  const std::vector<double> va = mgd::csvValues(a), vb = mgd::csvValues(b), v = mgd::csvValues(row);
  ASSERT_EQ(exact.size(), v.size());
  for (std::size_t c = 0; c < v.size(); ++c) {
    const double fd = (va[c] - vb[c]) / (2.0 * h);
    EXPECT_NEAR(exact[c], fd, 1e-8 * std::abs(fd) + 1e-9 * std::abs(v[c]) / h) << mgd::csvColumns()[c];  // + rounding
  }
  EXPECT_EQ(exact.back(), 0.0);  // segment
  EXPECT_NE(exact[18], 0.0);     // seq moves
}

}  // namespace

namespace {

TEST(SensitivitySweep, SummaryHasTheFinalDerivatives) {
  const mgd::Scene scene = mgd::loadScene(kPaths + "copper_uniaxial_strain_1e3.path");
  mgd::SweepOptions so;
  so.run.sensitivities = {"Ajc"};
  so.progress = false;
  so.jobs = 1;
  const auto p = mgd::parseSweepParam("S1=1.35");
  const mgd::SweepSummary sum = mgd::runSweep(scene, {p}, mgd::sweepMembers({p}, mgd::SweepSampling::Grid, 0, 1), so);
  ASSERT_EQ(sum.rows.size(), 1u);
  const mgd::CsvTable t = mgd::parseCsv(sum.header + "\n" + sum.rows[0] + "\n", "summary", true);
  const int c = t.columnIndex("dsxx_MPa/dAjc");
  ASSERT_GE(c, 0) << sum.header;
  mgd::RunOptions opt;
  opt.sensitivities = {"Ajc"};
  const mgd::RunResult r = mgd::runScene(mgd::applySweepMember(scene, {p}, {1.35}), opt).result;  // the member's scene
  EXPECT_DOUBLE_EQ(t.rows[0][static_cast<std::size_t>(c)], r.rows.back().sensitivities[0][11]);
}

}  // namespace

// A parameter set near zero (S2 = 1e-10): its steps are floored at SensitivityParameters::kScaleFloor, not
// taken in its round-off (the review found dsxx/dS2 = 0 exactly).  Against central differences of tight
// runs at S2 = 1e-10 +- 1e-3 (the pressure is a polynomial in S2's term, so the difference is exact to its
// runs' error).
TEST(SensitivityNearZero, SmallParameterValue) {
  const mgd::Scene scene = mgd::applySweepMember(mgd::loadScene(kPaths + "copper_uniaxial_strain_1e3.path"),
                                                 {mgd::SweepParam{"S2", {1e-10}}}, {1e-10});
  const double h = 1e-3;
  const mgd::RunResult plus = runWith(scene, "S2", 1e-10 + h, 1e-12), minus = runWith(scene, "S2", 1e-10 - h, 1e-12);
  mgd::RunOptions opt;
  opt.sensitivities = {"S2"};
  const mgd::RunResult s = mgd::runScene(scene, opt).result;
  ASSERT_TRUE(plus.ok && minus.ok && s.ok) << s.failure;
  const auto names = mgd::csvColumns();
  const std::size_t c = static_cast<std::size_t>(std::find(names.begin(), names.end(), "sxx_MPa") - names.begin());
  const double fd = (mgd::csvValues(plus.rows.back())[c] - mgd::csvValues(minus.rows.back())[c]) / (2.0 * h);
  const double se = s.rows.back().sensitivities[0][c];
  std::printf("dsxx_MPa/dS2 at the end: sensitivity %.10g, central difference %.10g\n", se, fd);
  EXPECT_LT(fd, -1.0);  // S2 stiffens the compression: sxx (negative) grows in size
  EXPECT_NEAR(se, fd, 1e-5 * std::abs(fd));
}

namespace {

// ---------------------------------------------------------------- the fit's shock speeds
// RunOptions::shockSpeedSensitivitiesOnly (the fit's shock data): d(Us)/dp of a strengthless jump, an algebraic
// function of J1, by the implicit function theorem at the solution instead of differences of moved solves.
// Against (a) the closed form: from rest the cold curve (mie_gruneisen.hpp) makes the principal Hugoniot the
// line Us = C0 + S1 up, so at a given up dUs/dC0 = 1, dUs/dS1 = up, dUs/dgamma0 = dUs/drho = 0; and (b) central
// differences of two tight solves (rtol 1e-12, h = 1e-4 p) at a stress target, where C0, S1 and rho all move Us.
mgd::HugoniotPoint strengthlessPoint(const mgd::Scene& sc, mgd::ShockTarget by, double target,
                                     const std::vector<std::string>& sens, double rtol) {
  mgd::HugoniotOptions o;
  o.by = by;
  o.from = o.to = target;
  o.count = 1;
  o.jobs = 1;
  o.strengthless = true;
  o.run.rtol = rtol;
  o.run.sensitivities = sens;
  o.run.shockSpeedSensitivitiesOnly = true;
  const auto pts = mgd::computeHugoniot(sc, o);
  EXPECT_EQ(pts.size(), 1u);
  EXPECT_TRUE(pts.at(0).ok) << pts.at(0).message;
  return pts.at(0);
}

TEST(ShockSpeedSensitivity, AlgebraicJumpMatchesTheLinearHugoniot) {
  const mgd::Scene sc = mgd::hugoniotScene(MGD_SOURCE_DIR "/materials/copper.mat", "");
  const double up = 1500.0;
  const std::vector<std::string> names{"C0", "S1", "gamma0", "rho"};
  const mgd::HugoniotPoint pt = strengthlessPoint(sc, mgd::ShockTarget::ParticleVelocity, up, names, 1e-10);
  ASSERT_EQ(pt.dUs.size(), names.size());
  const double expected[] = {1.0, up, 0.0, 0.0};
  const double scale[] = {1.0, up, pt.shock.Us / 2.0, pt.shock.Us / 9.0};  // Us per unit of each parameter
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::printf("dUs/d%s = %.12g (closed form %.12g)\n", names[k].c_str(), pt.dUs[k], expected[k]);
    EXPECT_NEAR(pt.dUs[k], expected[k], 1e-7 * scale[k]) << names[k];
  }
}

TEST(ShockSpeedSensitivity, AlgebraicJumpMatchesDifferencesOfTightSolves) {
  const mgd::Scene sc = mgd::hugoniotScene(MGD_SOURCE_DIR "/materials/copper.mat", "");
  const double sigma = 40e9;  // Pa
  const std::vector<std::string> names{"C0", "S1", "rho"};
  const mgd::HugoniotPoint pt = strengthlessPoint(sc, mgd::ShockTarget::LongitudinalStress, sigma, names, 1e-10);
  ASSERT_EQ(pt.dUs.size(), names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double p = *mgd::materialPropertyValue(sc.material(), names[k]), h = 1e-4 * p;
    mgd::SweepParam sp;
    sp.name = names[k];
    auto Us = [&](double v) {
      return strengthlessPoint(mgd::applySweepMember(sc, {sp}, {v}), mgd::ShockTarget::LongitudinalStress, sigma, {}, 1e-12)
          .shock.Us;
    };
    const double fd = (Us(p + h) - Us(p - h)) / (2.0 * h);
    std::printf("dUs/d%s = %.12g, central difference %.12g\n", names[k].c_str(), pt.dUs[k], fd);
    EXPECT_NEAR(pt.dUs[k], fd, 1e-6 * std::abs(fd)) << names[k];
  }
}

}  // namespace
