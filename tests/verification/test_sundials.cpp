// Verification of the error-controlled SUNDIALS integrators (SPEC §5: cvode-bdf, cvode-adams,
// arkode-erk, arkode-dirk) on whole runs against closed forms and independent references:
// row consistency p = p(J, U) (SPEC §3.1, §5), the isentrope (tests/data/README.md §5b), error against
// tolerance, free and constrained heating (§5c), the 2Y/3 offset and linear hardening in uniaxial strain
// (§5e), agreement with the Richardson-extrapolated `incremental` scheme, plastic-mode events, and the
// Rankine-Hugoniot conditions of a shock (§5a, SPEC §3.6).
//
// Every reference number is either quoted from tests/data/README.md or computed here from the
// closed form; none is taken from an mgdriver run.  Tolerances are stated at each check, with the
// errors measured on GCC 12 / SUNDIALS 6.4 they were set from.  The measured errors quoted are those of
// correct runs; where a check caught a defect, the comment says so.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "mgd/run/driver.hpp"
#include "mgd/io/scene.hpp"

namespace {

// ------------------------------------------------------------------ seed copper, written out here
constexpr double T0 = 298.0, gamma0 = 1.99, rho0 = 8960.0, C0 = 3933.0, S1 = 1.5, Cv = 385.0;
constexpr double Gshear = 48e9;

/// The seed EOS (SPEC §3.1) written independently of mgd::MieGruneisen: its cold and energy parts.
struct SeedPressure {
  double cold, thermal;
  double value() const { return cold + thermal; }
  double magnitude() const { return std::abs(cold) + std::abs(thermal); }  ///< scale for relative checks
};
SeedPressure seedPressure(double J, double U) {
  const double eta = 1.0 - J;
  const double cold = eta > 0.0 ? rho0 * C0 * C0 * eta * (1.0 - gamma0 * eta / 2.0) / std::pow(1.0 - S1 * eta, 2)
                                : rho0 * C0 * C0 * eta;
  return {cold, rho0 * gamma0 * U};
}

std::string copper(const std::string& G, const std::string& hardening) {
  return "Material \"cu\",\"Copper\",\"MGEOSMaterial\"\n C0 3933\n S1 1.5\n gamma0 1.99\n rho 8.96\n G " + G +
         "\n Cv 385\n" + hardening + "Done\n";
}
const std::string kJohnsonCook =
    " hardening \"JohnsonCook\"\n Ajc 90\n Bjc 292\n njc .31\n Cjc 0.025\n ep0jc 1\n Tmjc 1356\n mjc 1.09\n";
const std::string kSeedCopper = copper("48000", kJohnsonCook);
const std::string kJohnsonCookPathFile = MGD_SOURCE_DIR "/paths/copper_uniaxial_strain_1e3.path";

mgd::RunResult runScene(const mgd::Scene& scene, const std::string& integrator, double rtol, double atol) {
  mgd::RunOptions opt;
  opt.integrator = integrator;
  opt.rtol = rtol;
  opt.atol = atol;
  auto rep = mgd::runScene(scene, opt);
  EXPECT_TRUE(rep.result.ok) << integrator << ": " << rep.result.failure;
  EXPECT_FALSE(rep.result.rows.empty());
  return rep.result;
}
mgd::RunResult run(const std::string& text, const std::string& integrator, double rtol, double atol) {
  return runScene(mgd::parseScene(text, "sundials.path"), integrator, rtol, atol);
}
// The tight setting most checks use: atol = rtol/10 (scaled per component inside: OdeSystem::scales).
constexpr double kTight = 1e-10;
mgd::RunResult runTight(const std::string& text, const std::string& integrator) {
  return run(text, integrator, kTight, kTight / 10);
}

double sxx(const mgd::PointState& s) { return s.sigma()(0, 0); }

/// Every row of a run is a consistent state: p equals the seed EOS at the row's J and U (SPEC §3.1, §5:
/// the continuous form evaluates p(J, U) at every state).  1e-9 of the size of the EOS terms: the
/// two evaluations differ by round-off only (measured <= 4e-16 for all five integrators).
void expectConsistentRows(const mgd::RunResult& r) {
  for (const auto& row : r.rows) {
    const SeedPressure ref = seedPressure(row.state.J(), row.state.U);
    ASSERT_LE(std::abs(row.state.p - ref.value()), 1e-9 * ref.magnitude())
        << "t = " << row.state.t << ", segment " << row.segment + 1;
  }
}

// ------------------------------------------------------------------ the parameterised fixture
const std::vector<std::string> kIntegrators = {"cvode-bdf", "cvode-adams", "arkode-erk", "arkode-dirk"};
std::string paramName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

class SundialsConsistency : public ::testing::TestWithParam<std::string> {};
class SundialsIsentrope : public ::testing::TestWithParam<std::string> {};
class SundialsThermal : public ::testing::TestWithParam<std::string> {};
class SundialsPlasticity : public ::testing::TestWithParam<std::string> {};
class SundialsEvents : public ::testing::TestWithParam<std::string> {};
class SundialsShock : public ::testing::TestWithParam<std::string> {};

// ------------------------------------------------------------------ 1. consistency
TEST_P(SundialsConsistency, PlasticCopperUniaxialStrain) {
  // The shipped Johnson-Cook scene (F11: 1 -> 0.9 at 1e3 /s, 201 rows): elastic, rate-independent and
  // viscoplastic rows.
  const auto r = runScene(mgd::loadScene(kJohnsonCookPathFile), GetParam(), kTight, kTight / 10);
  ASSERT_EQ(r.rows.size(), 201u);
  expectConsistentRows(r);
  EXPECT_GT(r.rows.back().state.alpha, 0.0);
}

TEST_P(SundialsConsistency, MixedControlUniaxialStress) {
  // Uniaxial stress (syy = szz = 0 solved for F22, F33) on the seed copper to F11 = 0.95.
  const auto r = runTight(kSeedCopper + "Path\n Output rows 101\n Ramp 1e-4 F11 0.95 syy 0 szz 0\nDone\n", GetParam());
  expectConsistentRows(r);
  const auto& end = r.rows.back().state;
  EXPECT_GT(end.alpha, 0.0);
  // The lateral stresses follow their targets: F is controlled to rtol 1e-10 relative, i.e. p to
  // ~K0 1e-10 = 14 Pa; measured <= 19 Pa, except arkode-erk as committed, 860 Pa (9 Pa once it stops
  // at the segment end, see LinearHardeningEveryStepRows).  Bound 1e4 Pa (1e-4 of the axial stress).
  for (const auto& row : r.rows) {
    ASSERT_LT(std::abs(row.state.sigma()(1, 1)), 1e4) << "t = " << row.state.t;
    ASSERT_LT(std::abs(row.state.sigma()(2, 2)), 1e4) << "t = " << row.state.t;
  }
}

// ------------------------------------------------------------------ 2, 3. the isentrope
const std::string kIsentrope = copper("0", "") + "Path\n Output rows 11\n Ramp 1e-4 F11 0.9\nDone\n";

/// max over rows of |T / (T0 exp(gamma0 eta)) - 1|: G = 0 and adiabatic make the path reversible, so
/// T = T0 exp(gamma0 eta) exactly (tests/data/README.md §5b, §5d).
double isentropeTemperatureError(const mgd::RunResult& r) {
  double e = 0.0;
  for (const auto& row : r.rows)
    e = std::max(e, std::abs(row.state.T / (T0 * std::exp(gamma0 * (1.0 - row.state.J()))) - 1.0));
  return e;
}

TEST_P(SundialsIsentrope, ClosedFormAtTightTolerance) {
  const auto r = runTight(kIsentrope, GetParam());
  ASSERT_EQ(r.rows.size(), 11u);
  // High-order integrators at rtol 1e-10: T to 1e-8 relative (measured <= 5.6e-10).
  EXPECT_LT(isentropeTemperatureError(r), 1e-8);
  const auto& s = r.rows.back().state;
  EXPECT_NEAR(s.J(), 0.9, 1e-15);
  EXPECT_NEAR(s.T, 363.6142, 5e-5);  // tests/data/README.md §5d, 4 decimals
  // tests/data/README.md §5b (RK4 quadrature, 7-8 significant digits): U_s = 9.538203e4 J/kg, p_s = 18.975052 GPa at
  // eta = 0.1.  The table's rounding is 5e-8 (U) and 3e-8 (p) relative; measured errors <= 1.2e-7 (U,
  // cvode-bdf; the others <= 2e-8) and 6e-9 (p).  Bound 1e-6.
  EXPECT_NEAR(s.U / 9.538203e4, 1.0, 1e-6);
  EXPECT_NEAR(s.p / 18.975052e9, 1.0, 1e-6);
  EXPECT_EQ(s.alpha, 0.0);
}

TEST_P(SundialsIsentrope, ErrorTracksTolerance) {
  // The T error of the isentrope (exact reference) against rtol, atol = rtol/10, in half decades from
  // 1e-4 to 1e-8.  Measured error/rtol <= 4.8 (cvode-bdf), <= 0.97 (cvode-adams), <= 0.09
  // (arkode-erk), <= 0.59 (arkode-dirk); the
  // bound is error <= 100 rtol at every tolerance, and tightening must pay: error(1e-8) < error(1e-4).
  // arkode-imex (since removed from the CLI) failed it: at some tolerances (rtol 3e-8 and 1e-8 here; 1e-7 and 1e-10
  // with other versions) its T error is 2e-5 - 7e-5, up to 1.6e4 rtol: the Newton iteration of its
  // implicit stages accepts an unconverged first iterate (see the report).
  const std::vector<double> rtols = {1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8};
  const mgd::Scene scene = mgd::parseScene(kIsentrope, "isentrope.path");
  std::vector<double> err;
  for (double rtol : rtols) {
    const auto r = runScene(scene, GetParam(), rtol, rtol / 10);
    err.push_back(isentropeTemperatureError(r));
    EXPECT_LE(err.back(), 100.0 * rtol) << "rtol " << rtol;
  }
  EXPECT_LT(err.back(), err.front());
}

// ------------------------------------------------------------------ 4-6. thermal
// Stress-free heating of a strengthless point, exactly (tests/data/README.md §5c, SPEC §3.3): with q the heat per
// unit mass, p = 0 gives J = 1 + gamma0 q / C0^2, and T = Tinf - (Tinf - T0) exp(-gamma0^2 q / C0^2),
// i.e. q(T) = -(C0^2/gamma0^2) ln((Tinf - T)/(Tinf - T0)), Tinf = C0^2/(Cv gamma0^2) = 10146 K.
// The seed copper has strength, but an isotropic expansion has no deviator, so the same holds.
constexpr double Tinf = C0 * C0 / (Cv * gamma0 * gamma0);
double heatForTemperature(double T) { return -(C0 * C0 / (gamma0 * gamma0)) * std::log((Tinf - T) / (Tinf - T0)); }

TEST_P(SundialsThermal, FreeHeatingToTemperatureFollowsExactJ) {
  const auto r = runTight(kSeedCopper + "Path\n Output rows 101\n Hold 1e-3 sxx 0 syy 0 szz 0 thermal temperature 600\nDone\n",
                          GetParam());
  ASSERT_EQ(r.rows.size(), 101u);
  expectConsistentRows(r);
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    const double q = heatForTemperature(s.T);
    // J(T) to 1e-8 relative (measured <= 8.1e-10).
    ASSERT_NEAR(s.J() / (1.0 + gamma0 * q / (C0 * C0)), 1.0, 1e-8) << "t = " << s.t << ", T = " << s.T;
    // The heat supplied is q(T) and, with p = 0, no work is done: U = q.  3e-7 of q(600 K) = 1.2e5
    // J/kg (measured <= 2.7e-8 cvode-bdf, 7.8e-8 arkode-imex as committed, <= 1e-8 the others).
    ASSERT_NEAR(s.q, q, 3e-7 * heatForTemperature(600.0)) << "t = " << s.t;
    ASSERT_NEAR(s.U, q, 3e-7 * heatForTemperature(600.0)) << "t = " << s.t;
    // Stress free: F is controlled to rtol 1e-10, i.e. stresses to ~K0 1e-10 = 14 Pa; measured <= 56 Pa.
    // Bound 1e-3 MPa.
    ASSERT_LT(s.sigma().cwiseAbs().maxCoeff(), 1e-3 * 1e6) << "t = " << s.t;
  }
  EXPECT_NEAR(r.rows.back().state.T, 600.0, 600.0 * 1e-9);
}

TEST_P(SundialsThermal, FreeHeatingByEnergy) {
  // q = 38500 J/kg, stress free: tests/data/README.md §5c gives J = 1.00495297, T = 394.5860 K (not 398.0: 3.4 K of
  // Grueneisen cooling from the expansion).
  const auto r = runTight(kSeedCopper + "Path\n Output rows 101\n Hold 1e-3 sxx 0 syy 0 szz 0 thermal heating 38500\nDone\n",
                          GetParam());
  expectConsistentRows(r);
  const auto& s = r.rows.back().state;
  EXPECT_NEAR(s.J(), 1.00495297, 5e-9 + 1e-9);  // the table's rounding (8 decimals) + the run's error
  EXPECT_NEAR(s.T, 394.5860, 5e-5 + 1e-6);       // 4 decimals
  // Against the closed form itself: J to 1e-9 relative (measured <= 1.3e-11), T to 3e-9 relative
  // (measured <= 4.5e-10, cvode-bdf).
  const double q = 38500.0;
  EXPECT_NEAR(s.q, q, 1e-9 * q);
  EXPECT_NEAR(s.J() / (1.0 + gamma0 * q / (C0 * C0)), 1.0, 1e-9);
  EXPECT_NEAR(s.T / (Tinf - (Tinf - T0) * std::exp(-gamma0 * gamma0 * q / (C0 * C0))), 1.0, 3e-9);
  EXPECT_LT(s.sigma().cwiseAbs().maxCoeff(), 1e-3 * 1e6);
}

TEST_P(SundialsThermal, ConstrainedHeatingThermalStress) {
  // F = I held, T: 298 -> 600 K.  No volume change, so no thermoelastic term and no work: U = q =
  // Cv (T - T0) and p = rho0 gamma0 U = 8960 * 1.99 * 385 * 302 Pa = 2.0731 GPa (SPEC §3.1-3.3), with
  // s = 0, i.e. sxx = syy = szz = -p.  1e-9 relative (measured <= 8e-16).
  const auto r = runTight(kSeedCopper + "Path\n Output rows 101\n Hold 1e-3 thermal temperature 600\nDone\n", GetParam());
  expectConsistentRows(r);
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    ASSERT_NEAR(s.U, Cv * (s.T - T0), 1e-9 * Cv * 302.0) << "t = " << s.t;
    ASSERT_NEAR(s.p, rho0 * gamma0 * Cv * (s.T - T0), 1e-9 * rho0 * gamma0 * Cv * 302.0) << "t = " << s.t;
  }
  const auto& s = r.rows.back().state;
  const double p = 8960.0 * 1.99 * 385.0 * 302.0;
  EXPECT_NEAR(s.T, 600.0, 600.0 * 1e-9);
  EXPECT_NEAR(s.p / p, 1.0, 1e-9);
  EXPECT_NEAR(s.U / (Cv * 302.0), 1.0, 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.sigma()(i, i) / -p, 1.0, 1e-9) << "component " << i;
  EXPECT_LE(s.s.cwiseAbs().maxCoeff(), 1e-9 * p);
  EXPECT_NEAR(s.J(), 1.0, 1e-15);
}

// ------------------------------------------------------------------ 7. plasticity in uniaxial strain
TEST_P(SundialsPlasticity, PerfectPlasticityTwoThirdsYieldOffset) {
  // Elastic-perfectly plastic, Y = 120 MPa (tests/data/README.md §5e): in uniaxial strain
  // s = sxx' diag(1, -1/2, -1/2), so on the yield surface -sxx - p = -s_xx = 2Y/3 = 80 MPa exactly, whatever p.  1e-6 relative at
  // every plastic row (measured <= 7.5e-14: the consistency condition keeps seq on Y).
  const auto r = runTight(copper("48000", " hardening \"Linear\"\n yield 120\n") +
                              "Path\n Output rows 101\n Ramp 1e-5 F11 0.99\nDone\n",
                          GetParam());
  expectConsistentRows(r);
  int plasticRows = 0;
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    if (s.alpha > 0.0) {
      ++plasticRows;
      ASSERT_NEAR((-sxx(s) - s.p) / 80e6, 1.0, 1e-6) << "t = " << s.t;
    } else {
      // Elastic rows lie below the yield point: seq = 2G e <= Y (to the event's accuracy).
      ASSERT_LE(mgd::vonMises(s.s), 120e6 * (1.0 + 1e-8)) << "t = " << s.t;
    }
  }
  // Yield at e = Y/(2G) = 1.25e-3, i.e. 12.5 % into the path: 88 of the 101 rows are plastic.
  EXPECT_EQ(plasticRows, 88);
}

// Linear hardening, Y0 = 120 MPa, H = 1 GPa (tests/data/README.md §5e): sigma_eq = Y0 + H (2G e - Y0)/(3G + H),
// alpha = (2G e - Y0)/(3G + H) above e = Y0/(2G), and seq = 2G e below, with e = -ln F11: the
// continuous form integrates D = (dF11/dt / F11) e1 e1, so the closed form holds exactly at any strain.
struct LinearHardeningExact {
  double seq, alpha;
};
LinearHardeningExact linearHardening(double F11) {
  const double e = -std::log(F11), H = 1e9, Y0 = 120e6;
  if (2.0 * Gshear * e <= Y0) return {2.0 * Gshear * e, 0.0};
  const double a = (2.0 * Gshear * e - Y0) / (3.0 * Gshear + H);
  return {Y0 + H * a, a};
}
const std::string kLinearHardening = copper("48000", " hardening \"Linear\"\n yield 120\n Ep 1000\n");

TEST_P(SundialsPlasticity, LinearHardeningClosedForm) {
  // To F11 = 0.995 (e = 5.0125e-3; 122.4828 MPa in the small-strain numbers of tests/data/README.md
  // §5e): alpha and seq at the end to 1e-7 relative.  Measured: <= 3.1e-9 (cvode-bdf), 6.9e-10 (cvode-adams); the ARKODE
  // integrators measure <= 1e-13 once they stop at the segment end, but as committed they step past
  // it after the yield event and interpolate back (alpha off by 1.6e-8 - 8.6e-7 arkode-erk, 1.3e-7
  // arkode-dirk, 2.2e-8 arkode-imex, depending on the version; see the report).
  const auto r = runTight(kLinearHardening + "Path\n Output rows 101\n Ramp 1e-5 F11 0.995\nDone\n", GetParam());
  const auto& s = r.rows.back().state;
  const auto ref = linearHardening(s.F(0, 0));
  EXPECT_NEAR(s.F(0, 0), 0.995, 1e-15);
  EXPECT_NEAR(s.alpha / ref.alpha, 1.0, 1e-7);
  EXPECT_NEAR(mgd::vonMises(s.s) / ref.seq, 1.0, 1e-7);
  EXPECT_NEAR(mgd::vonMises(s.s) / 1e6, 122.4828, 0.01);  // the small-strain number of tests/data/README.md §5e
}

TEST_P(SundialsPlasticity, LinearHardeningEveryStepRows) {
  // `Output every`: each accepted internal step is a row, and each must be a state of the closed form
  // at its own F11: alpha to 1e-6 of its final value, seq to 1e-6 relative (measured <= 4.6e-9 and
  // 5.8e-8 for cvode-bdf, near the yield kink, <= 1e-9 for cvode-adams, <= 1e-11 for the ARKODE
  // integrators once they stop at the segment end).
  // This is where a step past the segment end shows: as committed, the ARKODE integrators' last row
  // has the end's F but s and alpha of a later time (alpha off by 4e-3 - 1.2e-1).
  const auto r = runTight(kLinearHardening + "Path\n Output every\n Ramp 1e-5 F11 0.995\nDone\n", GetParam());
  ASSERT_GT(r.rows.size(), 10u);
  const double alphaEnd = linearHardening(0.995).alpha;
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    const auto ref = linearHardening(s.F(0, 0));
    ASSERT_NEAR(s.alpha, ref.alpha, 1e-6 * alphaEnd) << "t = " << s.t << ", F11 = " << s.F(0, 0);
    ASSERT_NEAR(mgd::vonMises(s.s), ref.seq, 1e-6 * std::max(ref.seq, 1e6)) << "t = " << s.t;
  }
  EXPECT_NEAR(r.rows.back().state.t, 1e-5, 1e-5 * 1e-12);
  EXPECT_NEAR(r.rows.back().state.F(0, 0), 0.995, 1e-15);
}

// ------------------------------------------------------------------ 8. agreement with incremental
TEST(SundialsEnergyTolerance, InternalEnergyErrorStaysWellBelowRtol) {
  // U' is an integral (SPEC §3.3): its local errors add up over the steps, so cvode-bdf holds it to 1e-2
  // of rtol (sundials.cpp kEnergyRtolFactor).  The U error of copper 1e3 /s with the default atol,
  // max|U - U_tight| / max|U_tight| over the rows against a run at rtol 1e-11: with U at the path's rtol it
  // was 1.89, 0.85, 1.25 and 0.84 rtol at these tolerances (0.003 - 0.75 rtol at the other 16 of 20 from
  // 1e-6 to 3.2e-5); held tighter, 0.005, 0.053, 0.032, 0.035 rtol (at most 0.091 over the 20, both copper
  // scenes; those figures against a run at rtol 1e-12).  Bound 0.2 rtol.
  const mgd::Scene scene = mgd::loadScene(kJohnsonCookPathFile);
  auto runAt = [&](double rtol) { return runScene(scene, "cvode-bdf", rtol, -1.0).rows; };  // atol < 0: the default
  const auto tight = runAt(1e-11);
  double scale = 0.0;
  for (const auto& r : tight) scale = std::max(scale, std::abs(r.state.U));
  ASSERT_GT(scale, 0.0);
  for (double rtol : {1.73e-6, 2.98e-6, 5.13e-6, 1.27e-5}) {
    const auto rows = runAt(rtol);
    ASSERT_EQ(rows.size(), tight.size());
    double err = 0.0;
    for (std::size_t i = 0; i < rows.size(); ++i) err = std::max(err, std::abs(rows[i].state.U - tight[i].state.U) / scale);
    EXPECT_LE(err, 0.2 * rtol) << "rtol " << rtol;
  }
}

TEST(SundialsStressControl, ExplicitMethodHoldsASmallControlledStressToItsOwnTolerance) {
  // Physics-fuzz case 018: after elastic shear to F12 = -0.0076, sxx, syy, szz ramp to 0 from their
  // 0.15 MPa (the normal stresses of shear; K0 = 5.3e5 MPa).  arkode-erk steps at the stability limit of
  // the stress control's relaxation, where it is not damped: with the free F components held to
  // rtol |F| + atol, sxx was 0.116 of its column off at rtol 1e-6 and 4.1e-3 at 2.6e-8 (the bound 100 rtol);
  // held to the strain that moves the controlled stresses by their tolerance, 4.0e-8 at 2.6e-8.
  // Expected: cvode-bdf at rtol 1e-12 (it damps the relaxation).
  const mgd::Scene scene = mgd::loadScene(std::string(MGD_SOURCE_DIR) +
                                          "/tests/physics_fuzz/cases/018_arkode_erk_stress_ramp_after_elastic_shear.path");
  const auto ref = runScene(scene, "cvode-bdf", 1e-12, 1e-15).rows;
  double scale = 0.0;
  for (const auto& r : ref) scale = std::max(scale, std::abs(r.state.sigma()(0, 0)));
  ASSERT_GT(scale, 1e5);  // Pa
  for (double rtol : {1e-6, 2.64279e-8}) {
    const auto rows = runScene(scene, "arkode-erk", rtol, -1.0).rows;
    ASSERT_EQ(rows.size(), ref.size());
    double err = 0.0;
    for (std::size_t i = 0; i < rows.size(); ++i)
      err = std::max(err, std::abs(rows[i].state.sigma()(0, 0) - ref[i].state.sigma()(0, 0)) / scale);
    EXPECT_LE(err, 100.0 * rtol) << "rtol " << rtol;
  }
}

TEST(ShockPrecursor, NoneFromAStateAtYieldToTheTolerance) {
  // Physics-fuzz case 022: a second shock from the first one's plastic end state.  arkode-erk at rtol 5e-4
  // left that state 1.6e-3 MPa (in sigma_L) inside the yield surface and split off a precursor of that size,
  // an extra row 1e-15 s after the first shock.  Expected: the rows of cvode-bdf at rtol 1e-12 (one wave),
  // at the same times.
  const mgd::Scene scene = mgd::loadScene(std::string(MGD_SOURCE_DIR) +
                                          "/tests/physics_fuzz/cases/022_arkode_erk_double_shock_extra_row.path");
  const auto ref = runScene(scene, "cvode-bdf", 1e-12, 1e-15).rows;
  const auto rows = runScene(scene, "arkode-erk", 5.02354e-4, -1.0).rows;
  ASSERT_EQ(rows.size(), ref.size());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_NEAR(rows[i].state.t, ref[i].state.t, 1e-12 * ref.back().state.t) << i;
}

TEST(SundialsAgreement, RichardsonExtrapolatedIncrementalMatchesErrorControlled) {
  // The seed Johnson-Cook scene.  `incremental` converges at first order (test_incremental_order.cpp),
  // so x_inf = (4 x(40000) - x(10000))/3 removes the O(h) term.  Measured |x(cvode-bdf, rtol 1e-10) /
  // x_inf - 1|: sxx 3.5e-9, p 3.5e-9, T 6.7e-11, alpha 2.9e-10, while the raw 40000-step run is off by
  // 5.4e-6, 5.5e-6, 5.1e-7, 4.1e-8.  The other integrators at rtol 1e-10 lie within 8.2e-9 (sxx, p;
  // arkode-dirk as committed), 2.1e-11 (T) and 1.7e-9 (alpha; arkode-imex as committed) of x_inf
  // (5e-10, 3e-12, 2e-11 once the ARKODE defects are fixed).  Tolerances: stresses 3e-8, T 1e-9,
  // alpha 1e-8: for cvode-bdf 8x, 15x, 35x the measured; for the others >= 3.7x.
  const mgd::Scene scene = mgd::loadScene(kJohnsonCookPathFile);
  auto finalState = [&](const std::string& integrator, long steps) {
    mgd::RunOptions opt;
    opt.integrator = integrator;
    if (steps > 0) opt.steps = steps;
    opt.rtol = kTight;
    opt.atol = kTight / 10;
    const auto rep = mgd::runScene(scene, opt);
    EXPECT_TRUE(rep.result.ok) << integrator << ": " << rep.result.failure;
    const auto& s = rep.result.rows.back().state;
    return std::array<double, 4>{sxx(s), s.p, s.T, s.alpha};
  };
  const auto coarse = finalState("incremental", 10000), fine = finalState("incremental", 40000);
  std::array<double, 4> xinf{};
  for (std::size_t i = 0; i < 4; ++i) xinf[i] = (4.0 * fine[i] - coarse[i]) / 3.0;
  const std::array<const char*, 4> names = {"sxx", "p", "T", "alpha"};
  const std::array<double, 4> tol = {3e-8, 3e-8, 1e-9, 1e-8};
  // The extrapolation does its job: x_inf is > 20x closer to the converged answer than the finer run
  // (measured: 1500x for sxx and p, 7600x for T, 140x for alpha).
  const auto bdf = finalState("cvode-bdf", 0);
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE(names[i]);
    EXPECT_NEAR(xinf[i] / bdf[i], 1.0, tol[i]);
    EXPECT_LT(std::abs(xinf[i] - bdf[i]), 0.05 * std::abs(fine[i] - bdf[i]));
  }
  for (const auto& integrator : kIntegrators) {
    if (integrator == "cvode-bdf") continue;
    SCOPED_TRACE(integrator);
    const auto x = finalState(integrator, 0);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(x[i] / xinf[i], 1.0, tol[i]) << names[i];
  }
}

// ------------------------------------------------------------------ 9. events
TEST_P(SundialsEvents, JohnsonCookYieldsThroughEvents) {
  // Seed copper at 1e3 /s: yield onset (seq reaches A = 90 MPa) and, the consistency rate being ~660 /s
  // > ep0 = 1 /s, the switch to the viscoplastic mode: at least two events.  Yield starts at
  // e = A/(2G) = 9.375e-4 (tests/data/README.md §5e), so the end (e = 0.105) is well plastic.
  mgd::RunOptions opt;
  opt.integrator = GetParam();
  const auto rep = mgd::runScene(mgd::loadScene(kJohnsonCookPathFile), opt);
  ASSERT_TRUE(rep.result.ok) << rep.result.failure;
  EXPECT_GE(rep.result.stats.events, 2);
  EXPECT_GT(rep.result.rows.back().state.alpha, 0.0);
  EXPECT_GT(rep.result.rows.back().state.phi, 0.0);
  // The first row past e = A/(2G) is plastic, the rows before it elastic.
  for (const auto& row : rep.result.rows) {
    const double e = -std::log(row.state.F(0, 0));
    if (e < 0.99 * 90e6 / (2.0 * Gshear)) {
      EXPECT_EQ(row.state.alpha, 0.0) << "t = " << row.state.t;
    } else if (e > 1.01 * 90e6 / (2.0 * Gshear)) {
      EXPECT_GT(row.state.alpha, 0.0) << "t = " << row.state.t;
    }
  }
}

TEST_P(SundialsEvents, StrengthlessMaterialNeverYields) {
  // G = 0 with the Johnson-Cook block (SPEC §2: hydrodynamic): no deviator, no plastic strain, no
  // dissipation, on the same path.
  const auto r = runTight(copper("0", kJohnsonCook) + "Path\n Output rows 21\n Ramp 1e-4 F11 0.9\nDone\n", GetParam());
  for (const auto& row : r.rows) {
    ASSERT_EQ(row.state.alpha, 0.0) << "t = " << row.state.t;
    ASSERT_EQ(row.state.phi, 0.0) << "t = " << row.state.t;
    ASSERT_EQ(mgd::vonMises(row.state.s), 0.0) << "t = " << row.state.t;
  }
  EXPECT_LT(isentropeTemperatureError(r), 1e-8);  // and it is the isentrope
}

// ------------------------------------------------------------------ 10. shock
TEST_P(SundialsShock, RankineHugoniotFromRest) {
  // Seed copper shocked from rest to up = 500 m/s (default rise 1e-9 s, default tolerances).  The jump
  // conditions (tests/data/README.md §5a, SPEC §3.6) hold to round-off on the shock row whatever the rise's accuracy:
  // sigma_L = -sxx = rho0 Us up and J = 1 - up/Us to 1e-12 relative, U = up^2/2 to 1e-10 relative
  // (measured <= 3.3e-16 for all five).
  const auto r = run(kSeedCopper + "Path\n Shock up 500 single\nDone\n", GetParam(), 1e-6, 1e-9);  // one jump (below overdrive the default splits)
  expectConsistentRows(r);
  int shocks = 0;
  for (const auto& row : r.rows) {
    if (!row.shock) continue;
    ++shocks;
    const auto& s = row.state;
    EXPECT_NEAR(row.up / 500.0, 1.0, 1e-8);  // the target velocity (measured <= 1.5e-11)
    EXPECT_NEAR(-sxx(s) / (rho0 * row.Us * row.up), 1.0, 1e-12);
    EXPECT_NEAR(s.J() / (1.0 - row.up / row.Us), 1.0, 1e-12);
    EXPECT_NEAR(s.U / (row.up * row.up / 2.0), 1.0, 1e-10);
    // Uniaxial strain along x, and a plastic shock: the JC flow stress has been reached.
    EXPECT_NEAR(s.F(1, 1), 1.0, 1e-15);
    EXPECT_NEAR(s.F(2, 2), 1.0, 1e-15);
    EXPECT_GT(s.alpha, 0.0);
    // Strength stiffens the hydrodynamic Hugoniot Us = C0 + S1 up = 4683.5 m/s slightly (measured
    // 4703.5 m/s): within 1 %.
    EXPECT_GT(row.Us, C0 + S1 * 500.0);
    EXPECT_LT(row.Us, 1.01 * (C0 + S1 * 500.0));
  }
  EXPECT_EQ(shocks, 1);
}

INSTANTIATE_TEST_SUITE_P(, SundialsConsistency, ::testing::ValuesIn(kIntegrators), paramName);
INSTANTIATE_TEST_SUITE_P(, SundialsIsentrope, ::testing::ValuesIn(kIntegrators), paramName);
INSTANTIATE_TEST_SUITE_P(, SundialsThermal, ::testing::ValuesIn(kIntegrators), paramName);
INSTANTIATE_TEST_SUITE_P(, SundialsPlasticity, ::testing::ValuesIn(kIntegrators), paramName);
INSTANTIATE_TEST_SUITE_P(, SundialsEvents, ::testing::ValuesIn(kIntegrators), paramName);
INSTANTIATE_TEST_SUITE_P(, SundialsShock, ::testing::ValuesIn(kIntegrators), paramName);

}  // namespace

// ------------------------------------------------------------------ a singular point of the flow stress in T
/// Physics fuzz --seed 400 --case 111, reduced (tests/physics_fuzz/open/031): Johnson-Cook with mjc < 1 has
/// Theta = 1 - T*^m with an infinite slope at T* = 0+ (T = Tref, the path's initial T).  Adiabatic tension and
/// back: T returns to Tref in rate-independent flow 6.7e-13 s before the end, where sigma_y falls by
/// (ulp(Tref)/(Tm - Tref))^m = 2.3e-10 of itself at the first double above Tref.
std::string heldTemperatureScene(const std::string& mjc) {
  return "Material \"m\",\"fuzz\",\"MGEOSMaterial\"\n rho 4.09364\n C0 2770.42\n S1 1.9136\n gamma0 2.00719\n"
         " G 6213.25\n Cv 393.043\n TaylorQuinney 0.0118161\n hardening \"JohnsonCook\"\n Ajc 6.30589\n Bjc 17.9074\n"
         " njc 0.870377\n Cjc 0\n ep0jc 1\n Tmjc 3092.2\n mjc " + mjc + "\nDone\n"
         "Path \"m\"\n Temperature 409.44\n Output rows 23\n Ramp 9.10092e-09 F11 1.0115\n Ramp 9.10092e-09 F11 1\nDone\n";
}
mgd::RunReport runHeld(const std::string& mjc, const std::string& integrator, double rtol) {
  mgd::RunOptions opt;
  opt.integrator = integrator;
  opt.rtol = rtol;
  return mgd::runScene(mgd::parseScene(heldTemperatureScene(mjc), "held.path"), opt);
}

TEST(SundialsThermalSingularity, TemperatureHeldAtJohnsonCookTrefFailsAtOnceSayingWhy) {
  // cvode-bdf at rtol 1e-12: every step that moves T by one rounding fails the error test, the shorter ones
  // leave T unchanged.  Before the check: 2,000,000 steps of 1e-23 s (a minute), then the step limit.
  const mgd::RunReport bdf = runHeld("0.577559", "cvode-bdf", 1e-12);
  EXPECT_FALSE(bdf.result.ok);
  EXPECT_NE(bdf.result.failure.find("infinite slope in T at T = 409.44"), std::string::npos) << bdf.result.failure;
  EXPECT_LT(bdf.result.stats.steps, 20000);
  // At rtol 1e-11 cvode-bdf steps over it; its end state agrees with arkode-erk's at 1e-12, a different method
  // (measured: seq 7.4e-11, alpha 2.3e-10 relative).
  const mgd::RunReport loose = runHeld("0.577559", "cvode-bdf", 1e-11);
  const mgd::RunReport erk = runHeld("0.577559", "arkode-erk", 1e-12);
  ASSERT_TRUE(loose.result.ok) << loose.result.failure;
  ASSERT_TRUE(erk.result.ok) << erk.result.failure;
  const mgd::PointState& a = loose.result.rows.back().state;
  const mgd::PointState& b = erk.result.rows.back().state;
  EXPECT_NEAR(mgd::vonMises(a.s), mgd::vonMises(b.s), 1e-8 * mgd::vonMises(b.s));
  EXPECT_NEAR(a.alpha, b.alpha, 1e-8 * b.alpha);
  // mjc > 1: Theta is smooth at Tref (slope 0), nothing is held and the reference setting runs.
  const mgd::RunReport smooth = runHeld("1.09", "cvode-bdf", 1e-12);
  EXPECT_TRUE(smooth.result.ok) << smooth.result.failure;
}
