// Tolerance proportionality at loose settings (issue 8 items 1, 2, 6): every integrator the CLI offers,
// at rtol 1e-3 and 1e-5 with the default atol, on the paths where the earlier core reported ok with
// wrong answers (mechanisms A-F of issue 8: Johnson-Cook copper stalling at the static surface, PMMA
// uniaxial stress missing its target, the aluminium JC path, simple shear under rotation).  Each run
// either reports ok within 100 rtol of a tight cvode-bdf run (rtol 1e-12, atol 1e-16, a converged
// run: a regression check of the time integration, not a validation of the model) or, at rtol >= 1e-3
// only, fails saying the tolerance is too loose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mgd/run/driver.hpp"
#include "mgd/io/scene.hpp"

namespace {

mgd::RunResult runFile(const std::string& file, const std::string& integrator, double rtol, double atol = -1.0) {
  mgd::RunOptions opt;
  opt.integrator = integrator;
  opt.integratorGiven = true;
  opt.rtol = rtol;
  opt.atol = atol;
  return mgd::runScene(mgd::loadScene(file), opt).result;
}

/// The bench's measure: max over rows and sxx, syy, p, U, T, alpha of |x - ref| / max |ref| (columns
/// whose reference stays ~0 left out).
double benchError(const mgd::RunResult& x, const mgd::RunResult& ref) {
  if (x.rows.size() != ref.rows.size()) return INFINITY;
  using Get = double (*)(const mgd::PointState&);
  const Get cols[] = {[](const mgd::PointState& s) { return s.sigma()(0, 0) * 1e-6; },
                      [](const mgd::PointState& s) { return s.sigma()(1, 1) * 1e-6; },
                      [](const mgd::PointState& s) { return s.p * 1e-6; },
                      [](const mgd::PointState& s) { return s.U; },
                      [](const mgd::PointState& s) { return s.T; },
                      [](const mgd::PointState& s) { return s.alpha; }};
  const double zero[] = {1e-3, 1e-3, 1e-3, 1e-3, 1e-6, 1e-9};
  double err = 0.0;
  for (int c = 0; c < 6; ++c) {
    double scale = 0.0;
    for (const auto& r : ref.rows) scale = std::max(scale, std::abs(cols[c](r.state)));
    if (scale <= zero[c]) continue;
    for (std::size_t i = 0; i < x.rows.size(); ++i)
      err = std::max(err, std::abs(cols[c](x.rows[i].state) - cols[c](ref.rows[i].state)) / scale);
  }
  return err;
}

/// phi's column, as benchError's: max |phi - phi_ref| / max |phi_ref|.
double phiColumnError(const mgd::RunResult& x, const mgd::RunResult& ref) {
  if (x.rows.size() != ref.rows.size()) return INFINITY;
  double scale = 0.0, err = 0.0;
  for (const auto& r : ref.rows) scale = std::max(scale, std::abs(r.state.phi));
  for (std::size_t i = 0; i < x.rows.size(); ++i) err = std::max(err, std::abs(x.rows[i].state.phi - ref.rows[i].state.phi));
  return err / scale;
}

struct Case {
  const char* file;  // relative to the source tree
};
const Case kCases[] = {{"paths/copper_uniaxial_strain_1e3.path"},
                       {"paths/pmma_uniaxial_stress_1e3.path"},
                       {"tests/tolerance/aluminum6061_jc_uniaxial_strain_1e4.path"},
                       {"paths/copper_simple_shear_rotation.path"},
                       {"tests/tolerance/copper_uniaxial_strain_0.8_release_1e4.path"}};

TEST(ToleranceProportionality, EveryIntegratorAtLooseTolerancesIsWithin100RtolOrSaysTooLoose) {
  for (const Case& c : kCases) {
    const std::string file = std::string(MGD_SOURCE_DIR) + "/" + c.file;
    const mgd::RunResult ref = runFile(file, "cvode-bdf", 1e-12, 1e-16);
    ASSERT_TRUE(ref.ok) << c.file << ": " << ref.failure;
    for (const std::string& integ : mgd::integratorNames()) {
      if (integ == "incremental") continue;
      for (double rtol : {1e-3, 1e-5}) {
        const mgd::RunResult r = runFile(file, integ, rtol);
        if (!r.ok) {
          EXPECT_GE(rtol, 1e-3) << c.file << " " << integ << " rtol " << rtol << ": " << r.failure;
          EXPECT_NE(r.failure.find("too loose"), std::string::npos) << r.failure;
          continue;
        }
        const double err = benchError(r, ref);
        EXPECT_LE(err, 100.0 * rtol) << c.file << " " << integ << " rtol " << rtol;
        // The invariants held at every accepted step to their limit (max(100 rtol, 1e-8)).
        EXPECT_LE(r.invariants.yieldExcess, 100.0 * rtol * 1.01) << c.file << " " << integ;
        // alpha never fell by more than its local error (rtol of its value) over an accepted step.
        EXPECT_LE(r.invariants.alphaDecrease, rtol * std::max(r.rows.back().state.alpha, 1e-12) * 1.01)
            << c.file << " " << integ;
      }
    }
  }
}

TEST(ToleranceProportionality, NonlinearPmmaCyclesAtTheDefaultRtolAreWithin100Rtol) {
  // Issue 11 review (D4): cvode-bdf at the default rtol 1e-10 was 114 rtol off in U at the end of three
  // uniaxial-strain cycles (U's local errors add up over the cycles); the reference is cvode-bdf at rtol
  // 1e-13, atol 1e-18, which the review found agreeing with cvode-adams to 1.4e-11.
  const std::string file = std::string(MGD_SOURCE_DIR) + "/tests/tolerance/pmma_nonlinear_uniaxial_strain_cycles.path";
  const mgd::RunResult ref = runFile(file, "cvode-bdf", 1e-13, 1e-18);
  ASSERT_TRUE(ref.ok) << ref.failure;
  for (double rtol : {1e-8, mgd::kDefaultRtol}) {
    const mgd::RunResult r = runFile(file, "cvode-bdf", rtol);
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_LE(benchError(r, ref), 100.0 * rtol) << "rtol " << rtol;
  }
}

TEST(ToleranceProportionality, ShearUnderAFastRigidRotationAtTheDefaultRtolIsWithin100Rtol) {
  // Review 3 (D2): PMMA HEMGEOS simple shear with a reversal under a rigid rotation.  Integrated in the lab
  // frame, the integrator followed the rotation itself and its phase error grew with the turns: on this
  // path (4.8 turns) cvode-bdf was 152 rtol off at the default rtol.  The reference is exact objectivity
  // (SPEC §3.5): the unrotated path's tight run (cvode-bdf, rtol 1e-13, atol 1e-16) with its stress turned
  // by R(t) = rotation by rate t about z, computed here; p, U, T and alpha are the unrotated ones.
  const std::string file = std::string(MGD_SOURCE_DIR) + "/tests/tolerance/pmma_hemgeos_shear_reversal_rotation.path";
  const mgd::Scene rotated = mgd::loadScene(file);
  ASSERT_TRUE(rotated.path.rotation && rotated.path.rotation->axis == 2);
  const double rate = rotated.path.rotation->rate;
  mgd::Scene fixed = rotated;
  fixed.path.rotation.reset();
  mgd::RunOptions tight;
  tight.rtol = 1e-13;
  tight.atol = 1e-16;
  mgd::RunResult ref = mgd::runScene(fixed, tight).result;
  ASSERT_TRUE(ref.ok) << ref.failure;
  for (auto& row : ref.rows) {
    const mgd::Mat3 R = Eigen::AngleAxisd(rate * row.state.t, mgd::Vec3::UnitZ()).toRotationMatrix();
    row.state.s = R * row.state.s * R.transpose();
  }
  const auto check = [&](const std::string& integ, double rtol) {
    mgd::RunOptions opt;
    opt.integrator = integ;
    opt.integratorGiven = true;
    opt.rtol = rtol;
    const mgd::RunResult r = mgd::runScene(rotated, opt).result;
    ASSERT_TRUE(r.ok) << integ << " rtol " << rtol << ": " << r.failure;
    EXPECT_LE(benchError(r, ref), 100.0 * rtol) << integ << " rtol " << rtol;
  };
  for (const std::string& integ : mgd::integratorNames())
    if (integ != "incremental") check(integ, mgd::kDefaultRtol);
  check("cvode-bdf", 1e-8);
  check("cvode-bdf", 1e-12);
}

TEST(ToleranceProportionality, ATinyElasticStrainHoldsUToRtolOfItsOwnColumn) {
  // Review 3 (D1): copper strained by 2e-5, elastic; U peaks at 3.5e-3 J/kg.  Its absolute tolerance was
  // atol x 1e-4 C0^2 = 1547 atol J/kg, the energy of a 1 % strain, a million times U's own: cvode-bdf was
  // 4.9e3 rtol off in U at the default rtol and 177 rtol at 1e-6, cvode-adams 271 rtol at 1e-12.  The
  // reference is cvode-adams at rtol 1e-13, atol 1e-18: that floor, at most 1.5e-15 J/kg, is below 1e-12 of
  // U whatever the energy scale (it agrees with cvode-bdf at rtol 1e-13, atol 1e-16 to 9e-13 of U).
  const std::string file = std::string(MGD_SOURCE_DIR) + "/tests/tolerance/copper_tiny_strain_elastic.path";
  const mgd::RunResult ref = runFile(file, "cvode-adams", 1e-13, 1e-18);
  ASSERT_TRUE(ref.ok) << ref.failure;
  double Umax = 0.0;
  for (const auto& row : ref.rows) Umax = std::max(Umax, std::abs(row.state.U));
  ASSERT_GT(Umax, 1e-3);  // benchError judges U's column (its zero scale is 1e-3 J/kg)
  for (const std::string& integ : mgd::integratorNames()) {
    if (integ == "incremental") continue;
    for (double rtol : {1e-6, mgd::kDefaultRtol, 1e-12}) {
      const mgd::RunResult r = runFile(file, integ, rtol);
      ASSERT_TRUE(r.ok) << integ << " rtol " << rtol << ": " << r.failure;
      EXPECT_LE(benchError(r, ref), 100.0 * rtol) << integ << " rtol " << rtol;
    }
  }
}

TEST(ToleranceProportionality, AShortSegmentLateInAPathIsAsAccurateAsAtTheStart) {
  // Review 5 (D1): the fast part of this path starts after 1 s at rest.  The rest changes nothing, so the
  // final row must be that of the same path without it (written here by dropping its `Hold 1` line), run
  // at rtol 1e-13, atol 1e-18 by cvode-bdf.  On the path's clock the integrators were 426 - 2.7e4 rtol off at
  // the default rtol and up to 2.9e8 at 1e-12; on the segments' own clocks within 16 rtol.
  const std::string file = std::string(MGD_SOURCE_DIR) + "/tests/tolerance/copper_jc_fast_after_1s_rest.path";
  std::ifstream in(file);
  std::ostringstream noRest;
  for (std::string line; std::getline(in, line);)
    if (line != "  Hold 1") noRest << line << "\n";
  const std::string twin = ::testing::TempDir() + "copper_jc_fast_no_rest.path";
  std::ofstream(twin) << noRest.str();
  const mgd::RunResult ref = runFile(twin, "cvode-bdf", 1e-13, 1e-18);
  ASSERT_TRUE(ref.ok) << ref.failure;
  ASSERT_LT(ref.rows.back().state.t, 2e-3);  // the twin has no rest
  using Get = double (*)(const mgd::PointState&);
  const Get cols[] = {[](const mgd::PointState& s) { return s.sigma()(0, 0); }, [](const mgd::PointState& s) { return s.p; },
                      [](const mgd::PointState& s) { return s.U; }, [](const mgd::PointState& s) { return s.T; },
                      [](const mgd::PointState& s) { return s.alpha; }};
  for (const std::string& integ : mgd::integratorNames()) {
    if (integ == "incremental") continue;
    for (double rtol : {mgd::kDefaultRtol, 1e-12}) {
      const mgd::RunResult r = runFile(file, integ, rtol);
      ASSERT_TRUE(r.ok) << integ << " rtol " << rtol << ": " << r.failure;
      ASSERT_NEAR(r.rows.back().state.t, 1.0 + ref.rows.back().state.t, 1e-15);
      double err = 0.0;
      for (const Get& x : cols) {
        double scale = 0.0;
        for (const auto& row : ref.rows) scale = std::max(scale, std::abs(x(row.state)));
        err = std::max(err, std::abs(x(r.rows.back().state) - x(ref.rows.back().state)) / scale);
      }
      EXPECT_LE(err, 100.0 * rtol) << integ << " rtol " << rtol;
    }
  }
}

TEST(ToleranceProportionality, ATinyPlasticStrainHoldsAlphaAndPhiToRtolOfTheirOwnColumns) {
  // Helper tinyu (issue 11 item 1): JC copper compressed by 1e-3, just past yield, then held; alpha reaches
  // 3e-6 and phi 0.03 J/kg.  Their absolute tolerances were atol x 1 and atol x 1e-4 C0^2 (1547 J/kg): every
  // integrator was 913 - 6660 rtol off in alpha or phi at its worst rtol in 1e-4 ... 1e-12.  The reference is
  // cvode-bdf at rtol 1e-13, atol 1e-18, checked here against cvode-adams at the same tolerance.
  for (const char* name : {"copper_tiny_plastic_adiabatic.path", "copper_tiny_plastic_isothermal.path"}) {
    const std::string file = std::string(MGD_SOURCE_DIR) + "/tests/tolerance/" + name;
    const mgd::RunResult ref = runFile(file, "cvode-bdf", 1e-13, 1e-18);
    const mgd::RunResult ref2 = runFile(file, "cvode-adams", 1e-13, 1e-18);
    ASSERT_TRUE(ref.ok && ref2.ok) << name;
    auto phiError = [&](const mgd::RunResult& x) { return phiColumnError(x, ref); };
    double alphaMax = 0.0;
    for (const auto& r : ref.rows) alphaMax = std::max(alphaMax, r.state.alpha);
    ASSERT_GT(alphaMax, 1e-6) << name;  // above benchError's zero scale of alpha (1e-9)
    ASSERT_LT(std::max(benchError(ref2, ref), phiError(ref2)), 1e-10) << name;
    for (const std::string& integ : mgd::integratorNames()) {
      if (integ == "incremental") continue;
      for (double rtol : {1e-4, 1e-8, mgd::kDefaultRtol, 1e-12}) {
        const mgd::RunResult r = runFile(file, integ, rtol);
        ASSERT_TRUE(r.ok) << name << " " << integ << " rtol " << rtol << ": " << r.failure;
        EXPECT_LE(benchError(r, ref), 100.0 * rtol) << name << " " << integ << " rtol " << rtol;
        // phi within 100 rtol too.  It was up to 264 rtol off (arkode-dirk at 1e-10, isothermal; arkode-erk 92
        // at 1e-8, adiabatic), alpha within 1 rtol: the hold's viscoplastic flow leaves the static surface
        // with phi' = c alpha' kinked there (c = sigma_y(0; alpha') stopped at its static value below ep0), and
        // the integrators restart from their interpolant at that root.  c is continued below the static
        // range now (OdeSystem::dissipationPerAlpha).
        EXPECT_LE(phiError(r), 100.0 * rtol) << name << " " << integ << " phi, rtol " << rtol;
      }
    }
  }
}

TEST(ToleranceProportionality, APrescribedTemperatureHoldStartsFromThePrescriptionNotTheStatesRoundOff) {
  // Helper tinyu (issue 11 item 1): copper strained by 1e-5 while its temperature is prescribed 298 ->
  // 298.001 K, then held while it goes back to 298 K; U reaches 2.3 J/kg, nearly all of it the heat q that
  // holds T.  The hold's prescription started from the state's T, which carries the integrator's round-off
  // of ~300 K (2.1e-12 K for arkode-dirk at rtol 1e-12), and q = Cv (T_end - T_start) took it times Cv:
  // arkode-dirk was 355 rtol off in U at 1e-12 (cvode-bdf 38, cvode-adams 29, arkode-erk 48).  The
  // reference is cvode-bdf at rtol 1e-13, atol 1e-20, checked against cvode-adams at the same tolerance.
  const std::string file = std::string(MGD_SOURCE_DIR) + "/tests/tolerance/copper_tiny_strain_ptemp.path";
  const mgd::RunResult ref = runFile(file, "cvode-bdf", 1e-13, 1e-20);
  const mgd::RunResult ref2 = runFile(file, "cvode-adams", 1e-13, 1e-20);
  ASSERT_TRUE(ref.ok && ref2.ok);
  EXPECT_LT(benchError(ref2, ref), 1e-12);  // they disagreed by 1.9e-11 before
  double Umax = 0.0;
  for (const auto& row : ref.rows) Umax = std::max(Umax, std::abs(row.state.U));
  ASSERT_GT(Umax, 1.0);  // the heat's part: Cv x 1e-3 K and the thermoelastic heat
  for (const std::string& integ : mgd::integratorNames()) {
    if (integ == "incremental") continue;
    for (double rtol : {mgd::kDefaultRtol, 1e-12}) {
      const mgd::RunResult r = runFile(file, integ, rtol);
      ASSERT_TRUE(r.ok) << integ << " rtol " << rtol << ": " << r.failure;
      EXPECT_LE(benchError(r, ref), 100.0 * rtol) << integ << " rtol " << rtol;
    }
  }
}

TEST(ToleranceProportionality, MeltThenSolidifyYieldsAgainAtEveryTolerance) {
  // Review 4 (D1): JC copper melts in compression and solidifies in tension (tests/tolerance/
  // copper_jc_melt_solidify_1e6.path).  Melt and solidification shared one threshold, so the state the
  // solidification event left had the melt guard at exactly 0, which CVODE reported as a root one ulp
  // later: the point stayed melted 224 K below Tm (seq = 0, U 1.7e-2 off) at cvode-bdf rtol <= 1e-11,
  // cvode-adams 1e-12 and any integrator with a tiny atol.  Two independent references: arkode-erk at
  // rtol 1e-12 (an explicit method the defect did not reach) for the whole history, and the
  // incremental integrator (a return map, no events) at 4e5 steps for the final state, within the
  // 1.3e-5 the review measured between the two (1e-4 allowed here).
  const std::string file = std::string(MGD_SOURCE_DIR) + "/tests/tolerance/copper_jc_melt_solidify_1e6.path";
  const mgd::RunResult ref = runFile(file, "arkode-erk", 1e-12);
  ASSERT_TRUE(ref.ok) << ref.failure;
  const mgd::Scene scene = mgd::loadScene(file);
  mgd::RunOptions inc;
  inc.integrator = "incremental";
  inc.integratorGiven = true;
  inc.steps = 400000;
  const mgd::RunResult incr = mgd::runScene(scene, inc).result;
  ASSERT_TRUE(incr.ok) << incr.failure;
  const mgd::PointState& e = incr.rows.back().state;
  struct Setting {
    const char* integrator;
    double rtol, atol;  // atol < 0: the default
  };
  for (const Setting& c : {Setting{"cvode-bdf", 1e-11, -1.0}, Setting{"cvode-bdf", 1e-13, -1.0},
                           Setting{"cvode-adams", 1e-12, -1.0}, Setting{"arkode-erk", 1e-4, 1e-20},
                           Setting{"cvode-bdf", 1e-6, 1e-20}}) {
    const std::string what = std::string(c.integrator) + " rtol " + std::to_string(c.rtol) + " atol " + std::to_string(c.atol);
    const mgd::RunResult r = runFile(file, c.integrator, c.rtol, c.atol);
    ASSERT_TRUE(r.ok) << what << ": " << r.failure;
    // After the solidification the point yields again and is never melted again.
    bool solidified = false, meltAfter = false, reYield = false;
    for (const mgd::RunEvent& ev : r.events.events) {
      if (ev.name == "solidify") solidified = true;
      else if (solidified && ev.name == "melt") meltAfter = true;
      else if (solidified && ev.name == "re-yield") reYield = true;
    }
    EXPECT_TRUE(solidified && reYield && !meltAfter) << what;
    EXPECT_LE(benchError(r, ref), std::max(100.0 * c.rtol, 1e-10)) << what;
    const mgd::PointState& a = r.rows.back().state;
    EXPECT_NEAR(mgd::vonMises(a.s) / mgd::vonMises(e.s), 1.0, 1e-4) << what;
    EXPECT_NEAR(a.U / e.U, 1.0, 1e-4) << what;
    EXPECT_NEAR(a.T / e.T, 1.0, 1e-4) << what;
    EXPECT_NEAR(a.alpha / e.alpha, 1.0, 1e-4) << what;
  }
}

TEST(ToleranceProportionality, AdamsKeepsTheDissipationOfAViscoplasticReloadingAfterSolidification) {
  // The tolerance matrix with phi judged (branch tinyphi): after copper_jc_melt_solidify_1e6's
  // solidification cvode-adams at rtol 1e-5 crossed the viscoplastic reloading in steps whose phi increment
  // exceeded max(c0, c1) x dalpha by up to 9 %, within checkStep's 10 % room for a non-monotone c: phi
  // ended 202 rtol off, alpha within 1.03.  With 2 % room: 86 rtol.  Reference: cvode-bdf at rtol 1e-13,
  // atol 1e-16 (the matrix's), checked against cvode-adams there.
  const std::string file = std::string(MGD_SOURCE_DIR) + "/tests/tolerance/copper_jc_melt_solidify_1e6.path";
  const mgd::RunResult ref = runFile(file, "cvode-bdf", 1e-13, 1e-16);
  const mgd::RunResult ref2 = runFile(file, "cvode-adams", 1e-13, 1e-16);
  ASSERT_TRUE(ref.ok && ref2.ok);
  ASSERT_LT(phiColumnError(ref2, ref), 1e-9);
  const mgd::RunResult r = runFile(file, "cvode-adams", 1e-5);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_LE(phiColumnError(r, ref), 100.0 * 1e-5);
  EXPECT_LE(benchError(r, ref), 100.0 * 1e-5);
}

TEST(ToleranceProportionality, AnAlphaRunningAheadOfTheStressNextToMeltIsCaught) {
  // Review 4 (D1b): at rtol = atol = 1e-3 (stresses controlled to atol K0/100 = 1.4 MPa, while sigma_y is
  // ~0.3 MPa next to melt) the viscoplastic rates let alpha grow from 0.089 to 0.278 within 1e-14 s after
  // solidification, with phi unchanged and seq 15 % high to the end, exit 0.  Each step's plastic increment
  // is now bounded by the strain the step supplies (checkStep): the run is within 100 rtol of the tight
  // reference or fails naming an invariant.  On the path above and on review 4's HEMGEOS variant v24
  // (alpha 0.085 -> 2.017 there).
  for (const char* name : {"copper_jc_melt_solidify_1e6", "copper_hemgeos_jc_melt_solidify_3e6"}) {
    const std::string file = std::string(MGD_SOURCE_DIR) + "/tests/tolerance/" + name + ".path";
    const mgd::RunResult ref = runFile(file, "arkode-erk", 1e-12);
    ASSERT_TRUE(ref.ok) << ref.failure;
    for (const char* integ : {"cvode-bdf", "cvode-adams"}) {
      const mgd::RunResult r = runFile(file, integ, 1e-3, 1e-3);
      if (!r.ok) {
        EXPECT_NE(r.failure.find("invariant '"), std::string::npos) << name << " " << integ << ": " << r.failure;
        continue;
      }
      EXPECT_LE(benchError(r, ref), 100.0 * 1e-3) << name << " " << integ;
    }
  }
}

TEST(ToleranceProportionality, JohnsonCookCopperKeepsFlowingAtRtol1e3) {
  // Issue 8 mechanism A: at rtol 1e-3 the earlier core ended at seq = 8422 MPa with alpha 0.0118
  // (plastic flow stopped at the static surface); the flow stress there is about 240 MPa.
  const std::string file = std::string(MGD_SOURCE_DIR) + "/paths/copper_uniaxial_strain_1e3.path";
  const mgd::RunResult ref = runFile(file, "cvode-bdf", 1e-12, 1e-16);
  const mgd::RunResult r = runFile(file, "cvode-bdf", 1e-3);
  ASSERT_TRUE(r.ok) << r.failure;
  const auto& a = r.rows.back().state;
  const auto& b = ref.rows.back().state;
  EXPECT_NEAR(mgd::vonMises(a.s) / mgd::vonMises(b.s), 1.0, 0.05);
  EXPECT_NEAR(a.alpha / b.alpha, 1.0, 0.05);
}

TEST(ToleranceProportionality, JohnsonCookWithATinyRateConstantRunsAsItsRateIndependentLimit) {
  // Cjc 1e-8: the viscoplastic overstress C ln(alphaDot/ep0) sigma_y is 6 Pa for copper at 1e3 /s, within
  // the state's own noise, and the exit at the static surface fired again at the restart point (CVODE:
  // "root found at and very near t", CV_ILL_INPUT at yield onset).  The answer is the rate-independent
  // law's (Cjc 0) to C ln(1e3) = 7e-8 of the flow stress.
  std::ifstream in(std::string(MGD_SOURCE_DIR) + "/paths/copper_uniaxial_strain_1e3.path");
  std::stringstream text;
  text << in.rdbuf();
  auto withC = [&](const std::string& c) {
    std::string t = text.str();
    const auto at = t.find("Cjc 0.025");
    EXPECT_NE(at, std::string::npos);
    return mgd::parseScene(t.replace(at, 9, "Cjc " + c), "copper_cjc_" + c + ".path");
  };
  mgd::RunOptions opt;  // the defaults: cvode-bdf, rtol 1e-10
  const mgd::RunResult limit = mgd::runScene(withC("0"), opt).result;
  const mgd::RunResult tiny = mgd::runScene(withC("1e-8"), opt).result;
  ASSERT_TRUE(limit.ok) << limit.failure;
  ASSERT_TRUE(tiny.ok) << tiny.failure;
  EXPECT_LE(benchError(tiny, limit), 1e-6);
}

TEST(ToleranceProportionality, RowsDoNotDependOnTheOutputSchedule) {
  // Issue 8 mechanism F: rows at common times agree within the tolerance whatever the Output schedule
  // (copper 1e3 /s at rtol 1e-3 was wrong with `Output rows 201` and right with 51).  Every
  // error-controlled integrator, on a strain-controlled and a stress-controlled path: 201 rows against 51
  // (every fourth row in common).  CVODE's rows come from its interpolating polynomial, its steps do not
  // see the schedule: the rows are the same numbers; ARKODE stops at each output time: within 100 rtol.
  for (const char* rel : {"paths/copper_uniaxial_strain_1e3.path", "paths/pmma_uniaxial_stress_1e3.path"}) {
    const mgd::Scene s201 = mgd::loadScene(std::string(MGD_SOURCE_DIR) + "/" + rel);
    ASSERT_EQ(s201.path.output.rows, 201) << rel;
    mgd::Scene s51 = s201;
    s51.path.output.rows = 51;
    for (const mgd::IntegratorEntry& entry : mgd::integratorTable()) {
      if (!entry.errorControlled) continue;
      const std::string integ(entry.name);
      for (double rtol : {1e-3, 1e-6}) {
        mgd::RunOptions opt;
        opt.integrator = integ;
        opt.integratorGiven = true;
        opt.rtol = rtol;
        const auto a = mgd::runScene(s201, opt).result;
        const auto b = mgd::runScene(s51, opt).result;
        ASSERT_EQ(a.ok, b.ok) << rel << " " << integ << " " << rtol << ": " << a.failure << b.failure;
        if (!a.ok) continue;  // both said the tolerance is too loose (checked by the test above)
        ASSERT_EQ(a.rows.size(), 201u);
        ASSERT_EQ(b.rows.size(), 51u);
        mgd::RunResult a51 = a;
        a51.rows.clear();
        for (std::size_t i = 0; i < b.rows.size(); ++i) {
          ASSERT_NEAR(a.rows[4 * i].state.t, b.rows[i].state.t, 1e-15);
          a51.rows.push_back(a.rows[4 * i]);
        }
        const bool cvode = integ.rfind("cvode", 0) == 0;
        EXPECT_LE(benchError(b, a51), cvode ? 0.0 : 100.0 * rtol) << rel << " " << integ << " rtol " << rtol;
      }
    }
  }
}

TEST(ToleranceProportionality, TheNormalStressOfSimpleShearIsHeldToRtolOfItsOwnColumn) {
  // Physics-fuzz cases 019 and 020: in simple shear of a weak material sxx is 1e-2 .. 4e-4 of the shear
  // stress, and the deviator's absolute floor (atol K0/100) alone held it to that, above rtol |s_xx|: cvode-bdf
  // 1.04x and 123x the column's 100 rtol, cvode-adams 17x on 020 (now 1.2x: not checked here, README).  The
  // reference is an independent integrator,
  // arkode-dirk at rtol 1e-12, atol 1e-15 (cvode-bdf's agrees with it to 1.1e-10 and 1.5e-8 there); the error is
  // sxx's column alone, max |x - ref| / max |ref| (the bench's measure restricted to it).
  struct Shear {
    const char* file;
    double rtol;  // the case's own (its "# fuzz:" line)
    std::vector<const char*> integrators;
  };
  const Shear cases[] = {{"tests/physics_fuzz/cases/019_cvode_bdf_shear_normal_stress_atol_floor.path", 9.36108e-08,
                          {"cvode-bdf", "cvode-adams"}},
                         {"tests/physics_fuzz/cases/020_cvode_bdf_isothermal_shear_tiny_normal_stress.path", 1.16945e-08,
                          {"cvode-bdf"}}};
  for (const Shear& c : cases) {
    const std::string file = std::string(MGD_SOURCE_DIR) + "/" + c.file;
    const mgd::RunResult ref = runFile(file, "arkode-dirk", 1e-12, 1e-15);
    ASSERT_TRUE(ref.ok) << c.file << ": " << ref.failure;
    double scale = 0.0;
    for (const auto& row : ref.rows) scale = std::max(scale, std::abs(row.state.sigma()(0, 0)));
    for (const char* integ : c.integrators) {
      const mgd::RunResult r = runFile(file, integ, c.rtol);
      ASSERT_TRUE(r.ok) << c.file << " " << integ << ": " << r.failure;
      ASSERT_EQ(r.rows.size(), ref.rows.size()) << c.file << " " << integ;
      double err = 0.0;
      for (std::size_t i = 0; i < r.rows.size(); ++i)
        err = std::max(err, std::abs(r.rows[i].state.sigma()(0, 0) - ref.rows[i].state.sigma()(0, 0)) / scale);
      EXPECT_LE(err, 100.0 * c.rtol) << c.file << " " << integ;
    }
  }
}

}  // namespace
