// mgdriver verify (issue #8 item 3): every shipped scene's default run passes every check, and each
// check FAILS on a file corrupted in the way it guards against (p off by 1 %, alpha decreasing, seq
// above the yield surface, U missing one interval's work, a stress target off, a shock's energy or
// wave speed off), while the other checks still pass, so none is vacuous.  Bad input is an InputError
// naming the file and the column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "mgd/run/driver.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/diagnostics.hpp"
#include "mgd/io/scene.hpp"
#include "mgd/verify.hpp"

namespace {

std::string scenePath(const std::string& name) { return std::string(MGD_SOURCE_DIR) + "/paths/" + name + ".path"; }

struct SceneRun {
  mgd::Scene scene;
  mgd::CsvTable table;
  std::string integrator;
};

SceneRun runDefault(const std::string& name, const mgd::RunOptions& opt = {}) {
  SceneRun r{mgd::loadScene(scenePath(name)), {}, {}};
  const mgd::RunReport rep = mgd::runScene(r.scene, opt);
  EXPECT_TRUE(rep.result.ok) << name << ": " << rep.result.failure;
  r.table = mgd::parseCsv(mgd::renderCsv(rep.result.rows, r.scene.path.hasShocks(), rep.physics.columns), name + ".csv");
  r.integrator = rep.result.integrator;
  return r;
}

/// Seed copper (the shipped copper scene's material block) from 298 K along the test's own segments, 101
/// rows, at the defaults.
SceneRun runSeedCopper(const std::string& segments, const std::string& name) {
  const std::string text = mgd::readTextFile(scenePath("copper_uniaxial_strain_1e3"));
  const std::string scene =
      text.substr(0, text.find("Path")) + "Path \"copper\"\n  Temperature 298\n  Output rows 101\n" + segments + "Done\n";
  SceneRun r{mgd::parseScene(scene, name + ".path"), {}, {}};
  const mgd::RunReport rep = mgd::runScene(r.scene, {});
  EXPECT_TRUE(rep.result.ok) << name << ": " << rep.result.failure;
  r.table = mgd::parseCsv(mgd::renderCsv(rep.result.rows, false, rep.physics.columns), name + ".csv");
  r.integrator = rep.result.integrator;
  return r;
}

mgd::VerifyResult verify(const SceneRun& r, const mgd::VerifyOptions& opt = {}) {
  return mgd::verifyTable(r.scene, r.table, "run.csv", opt, r.integrator);
}

mgd::CheckStatus status(const mgd::VerifyResult& v, const std::string& name) {
  const mgd::CheckResult* c = v.find(name);
  EXPECT_NE(c, nullptr) << "no check " << name;
  return c ? c->status : mgd::CheckStatus::Skipped;
}

double& cell(mgd::CsvTable& t, std::size_t row, const std::string& col) {
  const int c = t.columnIndex(col);
  EXPECT_GE(c, 0) << col;
  return t.rows[row][static_cast<std::size_t>(c)];
}

/// The row's deviator (and seq) times f, p kept: the stress columns stay consistent with p and seq.
void scaleDeviator(mgd::CsvTable& t, std::size_t row, double f) {
  const double p = cell(t, row, "p_MPa");
  for (const char* c : {"sxx_MPa", "syy_MPa", "szz_MPa"}) cell(t, row, c) = f * (cell(t, row, c) + p) - p;
  for (const char* c : {"syz_MPa", "sxz_MPa", "sxy_MPa"}) cell(t, row, c) *= f;
  cell(t, row, "seq_MPa") *= f;
}

/// Every check but those in `except` passes (or is skipped for a documented reason).
void expectOthersPass(const mgd::VerifyResult& v, const std::vector<std::string>& except) {
  for (const auto& c : v.checks) {
    if (std::find(except.begin(), except.end(), c.name) != except.end()) continue;
    EXPECT_NE(c.status, mgd::CheckStatus::Fail) << c.name << "\n" << mgd::verifyReport(v);
  }
}
void expectOthersPass(const mgd::VerifyResult& v, const std::string& except) {
  expectOthersPass(v, std::vector<std::string>{except});
}

// ------------------------------------------------------------------ shipped scenes pass

class ShippedScene : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScene, DefaultRunPassesEveryCheck) {
  const SceneRun r = runDefault(GetParam());
  const auto v = verify(r);
  EXPECT_TRUE(v.pass()) << mgd::verifyReport(v);
  // The checks that always apply did run.
  for (const char* name : {"eos", "energy", "alpha-monotone", "phi-monotone", "temperature"})
    EXPECT_EQ(status(v, name), mgd::CheckStatus::Pass) << name << "\n" << mgd::verifyReport(v);
}

std::vector<std::string> shippedScenes() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(std::string(MGD_SOURCE_DIR) + "/paths"))
    if (e.path().extension() == ".path") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Verify, ShippedScene, ::testing::ValuesIn(shippedScenes()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(Verify, ShippedScenesAreAllCovered) { EXPECT_GE(shippedScenes().size(), 21u); }

TEST(Verify, IncrementalRunPassesWithItsLaggedPressure) {
  mgd::RunOptions opt;
  opt.integrator = "incremental";
  const SceneRun r = runDefault("copper_uniaxial_strain_1e3", opt);
  const auto v = verify(r);  // the integrator name says the pressure lags
  EXPECT_TRUE(v.pass()) << mgd::verifyReport(v);
  // As consistent states the incremental rows fail the EOS: p is from U one step earlier.
  mgd::VerifyOptions strict;
  strict.laggedPressure = false;
  const auto s = verify(r, strict);
  EXPECT_EQ(status(s, "eos"), mgd::CheckStatus::Fail) << mgd::verifyReport(s);
}

TEST(Verify, CoarserRowsStillPassTheirWiderTolerance) {
  // Keep every 4th row: the trapezoid error grows ~16x and so must the tolerance derived from it.
  SceneRun r = runDefault("copper_uniaxial_strain_1e3");
  const auto fine = verify(r);
  mgd::CsvTable coarse{r.table.columns, {}};
  for (std::size_t i = 0; i < r.table.rows.size(); i += 4) coarse.rows.push_back(r.table.rows[i]);
  r.table = coarse;
  const auto v = verify(r);
  EXPECT_TRUE(v.pass()) << mgd::verifyReport(v);
  EXPECT_GT(v.find("energy")->tolerance, 4.0 * fine.find("energy")->tolerance);
}

TEST(Verify, YieldKinkInsideACoarseFirstIntervalPassesEnergy) {
  // Seed copper at 1e6 /s, 101 rows over 0.7 us: yield onset lies 7 % into the first 14 ns interval, a
  // kink in the stress power that the pair's Richardson estimate sees only as a whole (a review's case:
  // it failed, 63 J/kg against 30, at every rtol and integrator, with the estimate split half and half).
  SceneRun r = runSeedCopper("  Ramp erate 1e6 F11 0.8\n  Ramp erate 1e6 F11 1.01\n  Hold 1e-6\n", "kink");
  ASSERT_GT(cell(r.table, 1, "alpha"), 0.0);  // flowing at the first row after the start
  const auto v = verify(r);
  EXPECT_EQ(status(v, "energy"), mgd::CheckStatus::Pass) << mgd::verifyReport(v);
  EXPECT_TRUE(v.pass()) << mgd::verifyReport(v);
}

TEST(Verify, RowsNearJohnsonCookMeltAreAllowedTheDroppedDeviator) {
  // Seed copper heated through Tm = 1356 K while compressed (a review's path): the ODE integrators drop the
  // deviator at Theta = kMeltTheta, so the rows next to the band were 0.053 MPa (and at rtol 1e-12,
  // 8.9e-5 MPa) off the surface verify evaluates; seq 1 MPa on a melted row is still a failure.
  SceneRun r = runSeedCopper("  Ramp 1e-4 F11 0.95 thermal temperature 1500\n  Ramp 1e-4 F11 0.9 thermal temperature 400\n",
                             "melt");
  ASSERT_GT(cell(r.table, 47, "T_K"), 1356.0);
  const auto v = verify(r);
  EXPECT_TRUE(v.pass()) << mgd::verifyReport(v);
  EXPECT_NE(v.find("yield-bound")->note.find("near melt"), std::string::npos) << v.find("yield-bound")->note;
  cell(r.table, 47, "seq_MPa") = 1.0;
  const auto bad = verify(r);
  EXPECT_EQ(status(bad, "yield-bound"), mgd::CheckStatus::Fail) << mgd::verifyReport(bad);
  EXPECT_EQ(bad.find("yield-bound")->worstRow, 48u);  // 1-based
}

TEST(Verify, ARunIsAllowedWhatItsRtolPromisesAndNoMore) {
  // At rtol 1e-5 every column is promised within 100 rtol of its scale (issue 11 item 1): verify allows
  // that on the yield, energy and monotonicity checks; seq 50 % above the surface is far beyond it.
  mgd::RunOptions ro;
  ro.rtol = 1e-5;
  SceneRun r = runDefault("copper_uniaxial_strain_1e3", ro);
  mgd::VerifyOptions vo;
  vo.runRtol = 1e-5;
  const auto v = verify(r, vo);
  EXPECT_TRUE(v.pass()) << mgd::verifyReport(v);
  EXPECT_NE(v.find("yield-bound")->note.find("the run's rtol 1e-05"), std::string::npos) << v.find("yield-bound")->note;
  scaleDeviator(r.table, 150, 1.5);
  const auto bad = verify(r, vo);
  EXPECT_EQ(status(bad, "yield-bound"), mgd::CheckStatus::Fail) << mgd::verifyReport(bad);
}

// ------------------------------------------------------------------ each corruption fails its check

TEST(VerifyCorrupted, PressureOffByOnePercentFailsEos) {
  SceneRun r = runDefault("copper_uniaxial_strain_1e3");
  ASSERT_EQ(status(verify(r), "eos"), mgd::CheckStatus::Pass);
  const double dp = 0.01 * cell(r.table, 120, "p_MPa");
  cell(r.table, 120, "p_MPa") += dp;
  for (const char* c : {"sxx_MPa", "syy_MPa", "szz_MPa"}) cell(r.table, 120, c) -= dp;  // sigma = s - p I
  const auto v = verify(r);
  EXPECT_EQ(status(v, "eos"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  EXPECT_EQ(v.find("eos")->worstRow, 121u);
  EXPECT_NEAR(v.find("eos")->residual, 0.01, 1e-4);  // |1.01 p - p| / p
  expectOthersPass(v, "eos");
}

TEST(VerifyCorrupted, DecreasingAlphaFailsAlphaMonotone) {
  SceneRun r = runDefault("copper_uniaxial_strain_1e3");
  ASSERT_EQ(status(verify(r), "alpha-monotone"), mgd::CheckStatus::Pass);
  // Row 150 goes back below row 149 by one part in 1e6 of alpha (its yield is unchanged to 1e-7).
  cell(r.table, 150, "alpha") = cell(r.table, 149, "alpha") * (1.0 - 1e-6);
  const auto v = verify(r);
  EXPECT_EQ(status(v, "alpha-monotone"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  EXPECT_EQ(v.find("alpha-monotone")->worstRow, 151u);
}

TEST(VerifyCorrupted, NegativeDissipationFailsPhiMonotone) {
  SceneRun r = runDefault("copper_uniaxial_strain_1e3");
  cell(r.table, 150, "phi_J_kg") = cell(r.table, 149, "phi_J_kg") - 1e-3;
  const auto v = verify(r);
  EXPECT_EQ(status(v, "phi-monotone"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  expectOthersPass(v, std::vector<std::string>{"phi-monotone", "temperature"});  // Phi heats T
}

TEST(VerifyCorrupted, SeqAboveTheSurfaceFailsYield) {
  SceneRun r = runDefault("copper_uniaxial_strain_1e3");
  const auto clean = verify(r);
  ASSERT_EQ(status(clean, "yield-bound"), mgd::CheckStatus::Pass);
  ASSERT_EQ(status(clean, "yield-flow"), mgd::CheckStatus::Pass);
  scaleDeviator(r.table, 150, 1.01);  // steady flow at F11 = 0.925: 1 % above sigma_y
  const auto v = verify(r);
  EXPECT_EQ(status(v, "yield-bound"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  EXPECT_EQ(status(v, "yield-flow"), mgd::CheckStatus::Fail);
  EXPECT_EQ(v.find("yield-bound")->worstRow, 151u);
  expectOthersPass(v, std::vector<std::string>{"yield-bound", "yield-flow"});
}

TEST(VerifyCorrupted, SeqBelowTheSurfaceWhileFlowingFailsYieldFlowOnly) {
  SceneRun r = runDefault("pmma_uniaxial_strain_1e3");  // Linear: rate independent, sigma_y = 40 + 1500 alpha MPa
  scaleDeviator(r.table, 150, 0.99);
  const auto v = verify(r);
  EXPECT_EQ(status(v, "yield-flow"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  EXPECT_EQ(status(v, "yield-bound"), mgd::CheckStatus::Pass);
}

TEST(VerifyCorrupted, UMissingOneIntervalsWorkFailsEnergy) {
  SceneRun r = runDefault("copper_uniaxial_strain_1e3");
  ASSERT_EQ(status(verify(r), "energy"), mgd::CheckStatus::Pass);
  // From row 101 on, U lacks the work of the interval 100 -> 101; p and the normal stresses are kept
  // consistent with the lowered U (p = p(J, U), the deviator unchanged), so only the balance is off.
  const mgd::MieGruneisen& eos = r.scene.material().eos;
  const double dU = cell(r.table, 100, "U_J_kg") - cell(r.table, 99, "U_J_kg");
  ASSERT_GT(dU, 100.0);
  for (std::size_t i = 100; i < r.table.rows.size(); ++i) {
    const double J = cell(r.table, i, "J");
    const double U = cell(r.table, i, "U_J_kg") - dU;
    const double pOld = cell(r.table, i, "p_MPa"), pNew = eos.pressure(J, U) * 1e-6;
    cell(r.table, i, "U_J_kg") = U;
    cell(r.table, i, "p_MPa") = pNew;
    for (const char* s : {"sxx_MPa", "syy_MPa", "szz_MPa"}) cell(r.table, i, s) -= pNew - pOld;
  }
  const auto v = verify(r);
  EXPECT_EQ(status(v, "energy"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  EXPECT_NEAR(v.find("energy")->residual, dU, 0.01 * dU);
  EXPECT_EQ(v.find("energy")->worstRow, 101u);
  expectOthersPass(v, "energy");
}

TEST(VerifyCorrupted, StressTargetOffFailsStressTargets) {
  SceneRun r = runDefault("pmma_uniaxial_stress_1e3");  // syy = szz = 0 prescribed
  ASSERT_EQ(status(verify(r), "stress-targets"), mgd::CheckStatus::Pass);
  cell(r.table, 80, "szz_MPa") += 0.01;  // 1e-5 of the stress scale (~1000 MPa)
  const auto v = verify(r);
  EXPECT_EQ(status(v, "stress-targets"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  EXPECT_NEAR(v.find("stress-targets")->residual, 0.01, 1e-4);
  EXPECT_EQ(v.find("stress-targets")->worstRow, 81u);
}

TEST(VerifyCorrupted, ReleaseTargetOffFailsStressTargets) {
  SceneRun r = runDefault("copper_shock_release");  // Ramp 1e-7 sxx 0 from the shocked state
  ASSERT_EQ(status(verify(r), "stress-targets"), mgd::CheckStatus::Pass);
  cell(r.table, r.table.rows.size() - 1, "sxx_MPa") += 1.0;  // the end must be 0
  EXPECT_EQ(status(verify(r), "stress-targets"), mgd::CheckStatus::Fail);
}

TEST(VerifyCorrupted, ShockEnergyOffFailsEnergyAndWaveSpeedFailsRankineHugoniot) {
  SceneRun r = runDefault("copper_shock_release");  // Shock up 1000: row 2 is the jump from rest
  const auto clean = verify(r);
  ASSERT_EQ(status(clean, "energy"), mgd::CheckStatus::Pass) << mgd::verifyReport(clean);
  ASSERT_EQ(status(clean, "rankine-hugoniot"), mgd::CheckStatus::Pass);
  // The Rankine-Hugoniot energy of a jump from rest is up^2/2 = 5e5 J/kg exactly (SPEC §3.6).
  EXPECT_NEAR(cell(r.table, 1, "U_J_kg"), 0.5 * 1000.0 * 1000.0, 1e-3);
  SceneRun u = r;
  for (std::size_t i = 1; i < u.table.rows.size(); ++i) cell(u.table, i, "U_J_kg") += 100.0;  // +0.02 %
  const auto ve = verify(u);
  EXPECT_EQ(status(ve, "energy"), mgd::CheckStatus::Fail) << mgd::verifyReport(ve);
  SceneRun w = r;
  cell(w.table, 1, "Us_m_s") *= 1.001;
  const auto vw = verify(w);
  EXPECT_EQ(status(vw, "rankine-hugoniot"), mgd::CheckStatus::Fail) << mgd::verifyReport(vw);
  expectOthersPass(vw, "rankine-hugoniot");
}

TEST(VerifyCorrupted, NonFiniteCellsTruncatedRowsAndInconsistentStressColumnsFail) {
  // A review's cases: each had passed every check (the row dropped from the others, the file cut short,
  // the lateral stresses of uniaxial strain entering no check).
  const SceneRun clean = runDefault("copper_uniaxial_strain_1e3");
  for (const char* name : {"finite", "path-end", "stress-columns"})
    ASSERT_EQ(status(verify(clean), name), mgd::CheckStatus::Pass) << name;
  for (const char* col : {"seq_MPa", "T_K", "alpha"}) {
    SceneRun r = clean;
    cell(r.table, 100, col) = std::string(col) == "alpha" ? HUGE_VAL : std::nan("");
    const auto v = verify(r);
    EXPECT_EQ(status(v, "finite"), mgd::CheckStatus::Fail) << col << "\n" << mgd::verifyReport(v);
    EXPECT_NE(v.find("finite")->note.find(std::string(col) + " = "), std::string::npos) << v.find("finite")->note;
    EXPECT_NE(v.find("finite")->note.find("row 101"), std::string::npos) << v.find("finite")->note;
  }
  SceneRun cut = clean;
  cut.table.rows.resize(100);
  auto v = verify(cut);
  EXPECT_EQ(status(v, "path-end"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  expectOthersPass(v, "path-end");
  SceneRun lateral = clean;
  cell(lateral.table, 100, "syy_MPa") = -1e5;
  cell(lateral.table, 100, "szz_MPa") = -1e5;
  v = verify(lateral);
  EXPECT_EQ(status(v, "stress-columns"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  EXPECT_EQ(v.find("stress-columns")->worstRow, 101u);
}

TEST(VerifyCorrupted, RowsPastThePathEndAndJOffDetFFail) {
  // A review's cases (review3 D5, D6): every t_s x 1.5 passed (path-end caught only a file cut short), and
  // F11 x 0.999 on the second half of the rows with J unchanged passed every check.
  const SceneRun clean = runDefault("copper_uniaxial_strain_1e3");
  for (const char* name : {"path-end", "kinematics"})
    ASSERT_EQ(status(verify(clean), name), mgd::CheckStatus::Pass) << name;
  SceneRun late = clean;
  for (std::size_t i = 0; i < late.table.rows.size(); ++i) cell(late.table, i, "t_s") *= 1.5;
  auto v = verify(late);
  EXPECT_EQ(status(v, "path-end"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  SceneRun last = clean;  // only the last row past the end
  cell(last.table, last.table.rows.size() - 1, "t_s") *= 1.0 + 1e-9;
  v = verify(last);
  EXPECT_EQ(status(v, "path-end"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  SceneRun shifted = clean;
  for (std::size_t i = 100; i < shifted.table.rows.size(); ++i) cell(shifted.table, i, "F11") *= 1.0 + 1e-6;
  v = verify(shifted);
  EXPECT_EQ(status(v, "kinematics"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  EXPECT_GE(v.find("kinematics")->worstRow, 101u);  // a corrupted row
}

TEST(VerifyCorrupted, TemperatureOffByAHundredthOfAKelvinFailsTemperature) {
  // PMMA's Linear law does not depend on T, so T enters no other check: before the temperature law's
  // check, T + 10 K from mid-path on passed (a review).
  SceneRun r = runDefault("pmma_uniaxial_strain_1e3");
  ASSERT_EQ(status(verify(r), "temperature"), mgd::CheckStatus::Pass) << mgd::verifyReport(verify(r));
  for (std::size_t i = 100; i < r.table.rows.size(); ++i) cell(r.table, i, "T_K") += 0.01;
  const auto v = verify(r);
  EXPECT_EQ(status(v, "temperature"), mgd::CheckStatus::Fail) << mgd::verifyReport(v);
  EXPECT_EQ(v.find("temperature")->worstRow, 101u);
  EXPECT_NEAR(v.find("temperature")->residual, 0.01, 1e-3);
  expectOthersPass(v, "temperature");
}

TEST(VerifyCorrupted, TolScaleLoosensEveryTolerance) {
  SceneRun r = runDefault("copper_uniaxial_strain_1e3");
  cell(r.table, 120, "p_MPa") *= 1.0 + 1e-8;  // 10x the EOS tolerance
  EXPECT_EQ(status(verify(r), "eos"), mgd::CheckStatus::Fail);
  mgd::VerifyOptions loose;
  loose.tolScale = 100.0;
  EXPECT_EQ(status(verify(r, loose), "eos"), mgd::CheckStatus::Pass);
}

// ------------------------------------------------------------------ bad input, other codes' files

TEST(VerifyInput, MissingRequiredColumnNamesFileAndColumn) {
  SceneRun r = runDefault("pmma_uniaxial_strain_1e3");
  const int c = r.table.columnIndex("U_J_kg");
  r.table.columns[static_cast<std::size_t>(c)] = "energy";
  try {
    verify(r);
    FAIL() << "expected an InputError";
  } catch (const mgd::InputError& e) {
    EXPECT_EQ(e.keyword(), "U_J_kg");
    EXPECT_NE(std::string(e.what()).find("run.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("U_J_kg"), std::string::npos) << e.what();
  }
  // --allow-missing: the checks needing U are skipped and say so; the others run.
  mgd::VerifyOptions opt;
  opt.allowMissing = true;
  const auto v = verify(r, opt);
  EXPECT_EQ(status(v, "eos"), mgd::CheckStatus::Skipped);
  EXPECT_EQ(status(v, "energy"), mgd::CheckStatus::Skipped);
  EXPECT_EQ(status(v, "yield-bound"), mgd::CheckStatus::Pass);
  EXPECT_TRUE(v.pass());
  // --alias reads it from the renamed column: everything runs again.
  opt.allowMissing = false;
  opt.aliases["U_J_kg"] = "energy";
  EXPECT_EQ(status(verify(r, opt), "energy"), mgd::CheckStatus::Pass);
  opt.aliases["U_J_kg"] = "nope";
  EXPECT_THROW(verify(r, opt), mgd::InputError);
}

TEST(VerifyInput, DecreasingTimesAndForeignSegmentsAreInputErrors) {
  SceneRun r = runDefault("pmma_uniaxial_strain_1e3");
  SceneRun t = r;
  std::swap(t.table.rows[10], t.table.rows[11]);
  EXPECT_THROW(verify(t), mgd::InputError);
  SceneRun s = r;
  cell(s.table, 5, "segment") = 7;  // the path has one segment
  EXPECT_THROW(verify(s), mgd::InputError);
  SceneRun e = r;
  e.table.rows.clear();
  EXPECT_THROW(verify(e), mgd::InputError);
}

TEST(VerifyInput, NairnMpmHeadArchiveWithAliases) {
  // Another code's CSV: F11 only, no J, U or phi columns.  With the archive's energies as U and phi
  // and the lagged pressure of an explicit code, the PMMA (Linear) history passes every check.
  const mgd::Scene scene = mgd::loadScene(scenePath("pmma_uniaxial_strain_1e3"));
  const std::string file = std::string(MGD_SOURCE_DIR) + "/reference/nairnmpm/nairnmpm_head_pmma_uniaxial_strain_dt1e-8.csv";
  mgd::VerifyOptions opt;
  EXPECT_THROW(mgd::verifyFile(scene, file, opt), mgd::InputError);  // required columns missing
  opt.allowMissing = true;
  opt.aliases = {{"U_J_kg", "work_J_per_kg"}, {"phi_J_kg", "plastic_energy_J_per_kg"}};
  opt.laggedPressure = true;
  const auto v = mgd::verifyFile(scene, file, opt);
  EXPECT_TRUE(v.pass()) << mgd::verifyReport(v);
  EXPECT_EQ(status(v, "energy"), mgd::CheckStatus::Pass);
  // Its copper history is 1.0-1.6 % above the flow stress (NairnMPM's early-stopping JC return,
  // README "Agreement with the current code"): verify reports it.
  const mgd::Scene cu = mgd::loadScene(scenePath("copper_uniaxial_strain_1e3"));
  const auto vc = mgd::verifyFile(
      cu, std::string(MGD_SOURCE_DIR) + "/reference/nairnmpm/nairnmpm_head_copper_uniaxial_strain_dt1e-8.csv", opt);
  EXPECT_EQ(status(vc, "yield-bound"), mgd::CheckStatus::Fail) << mgd::verifyReport(vc);
  EXPECT_EQ(status(vc, "eos"), mgd::CheckStatus::Pass);
  EXPECT_EQ(status(vc, "energy"), mgd::CheckStatus::Pass);
}

}  // namespace
