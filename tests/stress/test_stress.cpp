// Numerical stress suite (issue "Robustness" item 3).  Every case drives the point somewhere the
// numerics are under strain — next to the compression limit, through a whole path in one explicit
// step, at strain rates from 1e-3 to 1e9 /s, through 10^4 cycles or 1000 rigid turns, through melt and
// back, to J = 2, with extreme parameters — and asserts either a bound on the error against a closed
// form (or an unrotated / converged run), or a clean failure: RunResult.ok == false with a message
// naming the cause.  Never NaN: every field of every output row is checked finite.  Never a hang:
// each test takes at most a few seconds (2.5 s; 16 s under ASan+UBSan), and ctest's TIMEOUT 60 turns a
// hang into a failure.
//
// Closed forms used (SPEC §3.1-3.6, tests/data/README.md §5):
//   isentrope (G = 0, adiabatic, reversible):  T = T0 exp(gamma0 eta), and U(eta) from
//     dU/deta = p_c(eta)/rho0 + gamma0 U (p = p_c + rho0 gamma0 U, dU = -p dJ/rho0), i.e.
//     U = exp(gamma0 eta) int_0^eta p_c/rho0 exp(-gamma0 e) de  (quadrature below; closed form in tension);
//   shock from rest: sigma_L = rho0 Us up, J = 1 - up/Us, U = up^2/2, and for G = 0 Us = C0 + S1 up;
//   uniaxial strain, elastic, continuous form: seq = 2G |ln F11|;
//   constrained heating (F fixed): p = rho0 gamma0 U, U = Cv (T - T0) plus the (tiny) stored shear energy.
// Measured numbers quoted in the comments are from GCC 12 / SUNDIALS 6.4 at the default tolerances
// (rtol 1e-10, atol 1e-11) unless stated; bounds are set a few times above them.  Set
// MGD_STRESS_VERBOSE=1 to print the measured values (they are also recorded as test properties).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "mgd/eos/mie_gruneisen.hpp"
#include "mgd/run/driver.hpp"
#include "mgd/io/scene.hpp"

namespace {

// ------------------------------------------------------------------ seed copper, written out here
constexpr double T0 = 298.0, gamma0 = 1.99, rho0 = 8960.0, C0 = 3933.0, S1 = 1.5, Cv = 385.0;
constexpr double Gshear = 48e9;
// Johnson-Cook constants of the seed (SI).
constexpr double Ajc = 90e6, Bjc = 292e6, njc = 0.31, Cjc = 0.025, ep0jc = 1.0, Tmjc = 1356.0, mjc = 1.09;

struct Props {
  double C0 = 3933, S1 = 1.5, S2 = 0, S3 = 0, gamma0 = 1.99, G = 48000, Cv = 385;  // input units (MPa)
  std::string hardening;  ///< lines after the isotropic properties
};
const std::string kJohnsonCook =
    " hardening \"JohnsonCook\"\n Ajc 90\n Bjc 292\n njc .31\n Cjc 0.025\n ep0jc 1\n Tmjc 1356\n mjc 1.09\n";

std::string num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::string material(const Props& p) {
  std::ostringstream o;
  o << "Material \"cu\",\"Copper\",\"MGEOSMaterial\"\n C0 " << num(p.C0) << "\n S1 " << num(p.S1) << "\n";
  if (p.S2 != 0.0) o << " S2 " << num(p.S2) << "\n";
  if (p.S3 != 0.0) o << " S3 " << num(p.S3) << "\n";
  o << " gamma0 " << num(p.gamma0) << "\n rho 8.96\n G " << num(p.G) << "\n Cv " << num(p.Cv) << "\n"
    << p.hardening << "Done\n";
  return o.str();
}
Props hydro() {  // strengthless seed copper
  Props p;
  p.G = 0;
  return p;
}
Props elastic() { return Props{}; }  // seed copper without a hardening line: elastic
Props seed() {
  Props p;
  p.hardening = kJohnsonCook;
  return p;
}

mgd::MieGruneisen eosOf(const Props& m) {
  mgd::MieGruneisen e;
  e.rho0 = rho0;
  e.C0 = m.C0;
  e.gamma0 = m.gamma0;
  e.S1 = m.S1;
  e.S2 = m.S2;
  e.S3 = m.S3;
  return e;
}
/// The compression limit as the library computes it (2/3 to round-off for the seed copper).
double etaMaxOf(const Props& p) { return eosOf(p).etaMax(); }

// ------------------------------------------------------------------ running and checking
mgd::RunResult runText(const std::string& text, const std::string& integrator, std::optional<long> steps = {},
                       double rtol = mgd::kDefaultRtol, double atol = -1.0) {  // atol < 0: the default, 1e-3 rtol
  mgd::RunOptions opt;
  opt.integrator = integrator;
  opt.integratorGiven = true;
  opt.steps = steps;
  opt.rtol = rtol;
  opt.atol = atol;
  return mgd::runScene(mgd::parseScene(text, "stress.path"), opt).result;
}

bool verbose() {
  static const bool v = std::getenv("MGD_STRESS_VERBOSE") != nullptr;
  return v;
}
/// Record a measured number (test property; printed with MGD_STRESS_VERBOSE).
void measured(const std::string& key, double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  ::testing::Test::RecordProperty(key, b);
  if (verbose()) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::printf("[measured] %s.%s %s = %s\n", info->test_suite_name(), info->name(), key.c_str(), b);
  }
}

bool finiteMat(const mgd::Mat3& m) { return m.allFinite(); }
/// Every field of every row is finite (and shock rows' Us, up).
void expectFiniteRows(const mgd::RunResult& r) {
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    const bool ok = std::isfinite(s.t) && finiteMat(s.F) && finiteMat(s.s) && std::isfinite(s.p) &&
                    std::isfinite(s.U) && std::isfinite(s.T) && std::isfinite(s.alpha) &&
                    std::isfinite(s.alphaRate) && finiteMat(s.plasticStrain) && std::isfinite(s.phi) &&
                    std::isfinite(s.q) && std::isfinite(row.Us) && std::isfinite(row.up);
    ASSERT_TRUE(ok) << "non-finite field in the row at t = " << s.t << " (segment " << row.segment + 1 << ")";
    ASSERT_GT(s.T, 0.0) << "t = " << s.t;
    ASSERT_GT(s.J(), 0.0) << "t = " << s.t;
  }
}
/// A run that must succeed: ok, rows, every row finite.
void expectGoodRun(const mgd::RunResult& r, const std::string& what) {
  ASSERT_TRUE(r.ok) << what << ": " << r.failure;
  ASSERT_FALSE(r.rows.empty()) << what;
  expectFiniteRows(r);
}
/// A run that must stop cleanly: ok == false, a message containing `cause`, finite rows until then.
#define ASSERT_GOOD_RUN(r, what) ASSERT_NO_FATAL_FAILURE(expectGoodRun((r), (what)))
void expectCleanFailure(const mgd::RunResult& r, const std::string& cause, const std::string& what) {
  EXPECT_FALSE(r.ok) << what << " should have failed";
  EXPECT_NE(r.failure.find(cause), std::string::npos) << what << ": the message should name '" << cause
                                                      << "': " << r.failure;
  expectFiniteRows(r);
}

double isentropeT(double eta) { return T0 * std::exp(gamma0 * eta); }

/// U on the isentrope of a G = 0 point with S2 = S3 = 0 (compression: Simpson in x = -ln(1 - S1 eta),
/// which makes the integrand smooth up to the limit; tension: closed form).
double isentropeU(const Props& m, double eta) {
  const double c2 = m.C0 * m.C0, g = m.gamma0;
  if (eta <= 0.0) return c2 * (-(eta / g + 1.0 / (g * g)) + std::exp(g * eta) / (g * g));
  if (m.S1 == 0.0) {  // D = 1: Simpson in eta
    const int n = 20000;
    const double h = eta / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double e = h * i;
      const double f = c2 * e * (1.0 - 0.5 * g * e) * std::exp(-g * e);
      sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * f;
    }
    return std::exp(g * eta) * sum * h / 3.0;
  }
  const double xEnd = -std::log(1.0 - m.S1 * eta);
  const int n = 20000;
  const double h = xEnd / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double x = h * i;
    const double e = (1.0 - std::exp(-x)) / m.S1;
    // p_c/rho0 = c2 e (1 - g e/2) / D^2 with D = exp(-x); de = exp(-x)/S1 dx.
    const double f = c2 * e * (1.0 - 0.5 * g * e) * std::exp(-g * e) * std::exp(x) / m.S1;
    sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * f;
  }
  return std::exp(g * eta) * sum * h / 3.0;
}

const std::vector<std::string> kSundials = {"cvode-bdf", "cvode-adams", "arkode-erk", "arkode-dirk"};
std::vector<std::string> allIntegrators() {
  std::vector<std::string> v = kSundials;
  v.push_back("incremental");
  return v;
}
std::string paramName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}
bool isIncremental(const std::string& integrator) { return integrator == "incremental"; }

const std::vector<double> kLimitFractions = {0.5, 0.9, 0.99, 0.999};

class StressCompressionLimit : public ::testing::TestWithParam<std::string> {};
class StressShock : public ::testing::TestWithParam<std::string> {};
class StressTension : public ::testing::TestWithParam<std::string> {};
class StressMelt : public ::testing::TestWithParam<std::string> {};

// ================================================================== 1. the compression limit
TEST_P(StressCompressionLimit, SlowRampFollowsTheIsentrope) {
  // G = 0 copper, uniaxial strain F11 = 1 - f eta_max over 1e-4 s for f = 0.5 ... 0.999 (eta_max = 2/3:
  // the pressure grows like 1/(1 - S1 eta)^2, 3.1e10 MPa at f = 0.999).  T against T0 exp(gamma0 eta)
  // and U against the quadrature of the isentrope, at every row.
  // Measured max relative T error (the same at every f): cvode-bdf 1.41e-10, cvode-adams 3.8e-11,
  // arkode-erk 8.4e-12, arkode-dirk 7.7e-11, arkode-imex 2.6e-10 — bound 1e-8; incremental (10000 steps)
  // 2.2e-5 (f = 0.5) to 8.8e-5 (f = 0.999) — bound 3e-4 (first order: see StressIncrementalSteps).
  // U, relative where eta >= 0.1 / absolute below (U is small there and atol on U is 1.5e-4 J/kg):
  // SUNDIALS <= 4.9e-8 / 5.8e-3 J/kg (cvode-bdf) — bounds 2e-7 / 0.05 J/kg; incremental 8e-5 (f = 0.5)
  // to 1.5e-3 (f = 0.999) / 13.4 J/kg — bounds 5e-3 / 100 J/kg.  SUNDIALS rows: p = p(J, U) to 1e-12.
  const std::string integ = GetParam();
  const Props m = hydro();
  const double etaMax = etaMaxOf(m);
  EXPECT_NEAR(etaMax, 2.0 / 3.0, 1e-15);
  const auto eos = eosOf(m);
  for (double f : kLimitFractions) {
    const double F11 = 1.0 - f * etaMax;
    const auto r = runText(material(m) + "Path\n Output rows 21\n Ramp 1e-4 F11 " + num(F11) + "\nDone\n", integ);
    ASSERT_GOOD_RUN(r, "f = " + num(f));
    ASSERT_EQ(r.rows.size(), 21u);
    double errT = 0.0, errU = 0.0, errUabs = 0.0, errP = 0.0;
    for (const auto& row : r.rows) {
      const auto& s = row.state;
      const double eta = 1.0 - s.J();
      errT = std::max(errT, std::abs(s.T / isentropeT(eta) - 1.0));
      const double dU = std::abs(s.U - isentropeU(m, eta));
      if (eta >= 0.1) errU = std::max(errU, dU / isentropeU(m, eta));
      else errUabs = std::max(errUabs, dU);
      // SUNDIALS rows are consistent states: p = p(J, U) to round-off of the EOS terms.
      const double scale = std::abs(eos.coldPressure(s.J())) + std::abs(eos.dPressure_dU() * s.U);
      if (!isIncremental(integ)) errP = std::max(errP, std::abs(s.p - eos.pressure(s.J(), s.U)) / scale);
    }
    EXPECT_NEAR(r.rows.back().state.J(), F11, 1e-15);
    measured("Terr_f" + num(f), errT);
    measured("Uerr_f" + num(f), errU);
    measured("Uabs_f" + num(f), errUabs);
    if (isIncremental(integ)) {
      EXPECT_LT(errT, 3e-4) << "f = " << f;
      EXPECT_LT(errU, 5e-3) << "f = " << f;
      EXPECT_LT(errUabs, 100.0) << "f = " << f;
    } else {
      EXPECT_LT(errT, 1e-8) << "f = " << f;
      EXPECT_LT(errU, 2e-7) << "f = " << f;
      EXPECT_LT(errUabs, 0.05) << "f = " << f;
      EXPECT_LT(errP, 1e-12) << "f = " << f;
    }
  }
}

TEST_P(StressCompressionLimit, SlowRampSeedCopper) {
  // The seed (Johnson-Cook) copper along the same ramps (1e3 /s ... 6.7e3 /s): plastic throughout,
  // heated above the isentrope by dissipation (never below: phi >= 0), below melt (T = 1144 K at f =
  // 0.999), seq within the Johnson-Cook bound (A + B alpha^n)(1 + C ln(rate/ep0)) Theta(T).
  const std::string integ = GetParam();
  const Props m = seed();
  const double etaMax = etaMaxOf(m);
  for (double f : kLimitFractions) {
    const double F11 = 1.0 - f * etaMax;
    const auto r = runText(material(m) + "Path\n Output rows 21\n Ramp 1e-4 F11 " + num(F11) + "\nDone\n", integ);
    ASSERT_GOOD_RUN(r, "f = " + num(f));
    const double rate = f * etaMax / 1e-4 / F11;  // the largest true strain rate along the ramp
    for (const auto& row : r.rows) {
      const auto& s = row.state;
      ASSERT_GE(s.T, isentropeT(1.0 - s.J()) * (1.0 - 1e-9)) << "t = " << s.t;
      const double Ts = (s.T - T0) / (Tmjc - T0);
      ASSERT_LT(Ts, 1.0);
      const double bound = (Ajc + Bjc * std::pow(s.alpha, njc)) * (1.0 + Cjc * std::log(rate / ep0jc)) *
                           (1.0 - std::pow(std::max(Ts, 0.0), mjc));
      ASSERT_LE(mgd::vonMises(s.s), bound * (1.0 + 1e-4)) << "t = " << s.t;
    }
    EXPECT_GT(r.rows.back().state.alpha, 0.2);
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, StressCompressionLimit, ::testing::ValuesIn(allIntegrators()), paramName);

TEST_P(StressShock, RankineHugoniotNearTheLimit) {
  // Shock eta = f eta_max from rest, f = 0.5 ... 0.999 (up = 2.6 km/s ... 2.6e6 m/s: far outside
  // physics, inside the numerics).  The end state satisfies the jump conditions to round-off:
  //   sigma_L = rho0 Us up, J = 1 - up/Us, U = up^2/2;  and for G = 0: Us = C0 + S1 up exactly.
  // Measured: every relative residual <= 3e-16 (both materials, both integrators); bound 1e-12.  The
  // seed copper melts in all four shocks (seq = 0 behind them), so its Us(up) is linear too.
  const std::string integ = GetParam();
  for (const Props& m : {hydro(), seed()}) {
    const double etaMax = etaMaxOf(m);
    for (double f : kLimitFractions) {
      const double eta = f * 2.0 / 3.0;
      ASSERT_LT(eta, etaMax);
      const auto r = runText(material(m) + "Path\n Output rows 2\n Shock eta " + num(eta) + "\nDone\n", integ);
      ASSERT_GOOD_RUN(r, "f = " + num(f));
      const auto it = std::find_if(r.rows.begin(), r.rows.end(), [](const mgd::OutputRow& o) { return o.shock; });
      ASSERT_NE(it, r.rows.end());
      const auto& s = it->state;
      const double Us = it->Us, up = it->up, sigL = -s.sigma()(0, 0);
      EXPECT_NEAR(s.J(), 1.0 - eta, 1e-15);
      const double res = std::max({std::abs(sigL / (rho0 * Us * up) - 1.0), std::abs(s.J() - (1.0 - up / Us)),
                                   std::abs(s.U / (0.5 * up * up) - 1.0)});
      measured(std::string(m.G == 0.0 ? "G0" : "seed") + "_RH_f" + num(f), res);
      if (m.G == 0.0) measured("G0_UsLinear_f" + num(f), std::abs(Us / (C0 + S1 * up) - 1.0));
      EXPECT_NEAR(sigL / (rho0 * Us * up), 1.0, 1e-12) << "f = " << f;
      EXPECT_NEAR(s.J(), 1.0 - up / Us, 1e-12) << "f = " << f;
      EXPECT_NEAR(s.U / (0.5 * up * up), 1.0, 1e-12) << "f = " << f;
      if (m.G == 0.0 || mgd::vonMises(s.s) == 0.0) {
        EXPECT_NEAR(Us / (C0 + S1 * up), 1.0, 1e-12) << "f = " << f;
      }
      if (m.G == 0.0) {
        EXPECT_EQ(mgd::vonMises(s.s), 0.0);
      }
    }
  }
}

TEST_P(StressShock, ParticleVelocityAndStressTargetsNearAndBeyondTheLimit) {
  // up = 1e6 m/s is eta = 0.99744 eta_max: reached, the target to 1e-8 (measured 1.9e-14), Us = C0 + S1 up
  // (G = 0) to 1e-12 (measured 0).  up = 3e6 m/s and sigma_L = 1e13 MPa need more than 0.999 eta_max,
  // where the shock search stops (shock.cpp never visits extreme compressions): a clean failure naming
  // the compression limit.  (Reachable in principle: up -> infinity as eta -> eta_max; the search
  // rejects up above 2.62e6 m/s, the value at 0.999 eta_max.)
  const std::string integ = GetParam();
  const Props m = hydro();
  {
    const auto r = runText(material(m) + "Path\n Output rows 2\n Shock up 1e6\nDone\n", integ);
    ASSERT_GOOD_RUN(r, "up 1e6");
    const auto& row = r.rows.back();
    ASSERT_TRUE(row.shock);
    EXPECT_NEAR(row.up / 1e6, 1.0, 1e-8);
    EXPECT_NEAR(row.Us / (C0 + S1 * row.up), 1.0, 1e-12);
    EXPECT_NEAR(-row.state.sigma()(0, 0) / (rho0 * row.Us * row.up), 1.0, 1e-12);
    EXPECT_GT(1.0 - row.state.J(), 0.997 * 2.0 / 3.0);
  }
  for (const std::string target : {"up 3e6", "stress 1e13"}) {
    const auto r = runText(material(m) + "Path\n Output rows 2\n Shock " + target + "\nDone\n", integ);
    expectCleanFailure(r, "compression limit", target);
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, StressShock, ::testing::Values("cvode-bdf", "incremental"), paramName);

TEST(StressCompressionLimitInput, BeyondLimitTargetsAreInputErrors) {
  // A prescribed F or a shock eta at or beyond eta_max is rejected by parseScene (exit 2) with a message
  // naming the compression limit; a nearer limit from S2 or S3 (eta_max = 0.5, below) likewise.
  const Props m = hydro();
  const double etaMax = etaMaxOf(m);
  auto expectInputError = [](const std::string& text, const std::string& what) {
    try {
      (void)mgd::parseScene(text, "limit.path");
      ADD_FAILURE() << what << ": accepted";
    } catch (const mgd::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("compression limit"), std::string::npos) << what << ": " << e.what();
    }
  };
  for (double f : {1.0, 1.0001, 1.2}) {
    expectInputError(material(m) + "Path\n Ramp 1e-4 F11 " + num(1.0 - f * etaMax) + "\nDone\n", "Ramp f = " + num(f));
    expectInputError(material(m) + "Path\n Shock eta " + num(f * etaMax) + "\nDone\n", "Shock f = " + num(f));
  }
  expectInputError(material(m) + "Path\n Shock eta 0.66666666666666663\nDone\n", "Shock eta = 2/3");
  expectInputError(material(m) + "Path\n Ramp 1e-4 F11 0.3333333333333333\nDone\n", "Ramp F11 = 1/3");
  // The limit along a segment, not only at its end: a ramp through eta_max and back out of it.
  // F12 1.8 -> 0 while F21 0 -> 1.8: det F = 1 at both ends, 1 - 1.8^2 t (1 - t) >= 0.19 between (eta 0.81).
  expectInputError(material(m) + "Path\n Ramp 1e-4 F12 1.8\n Ramp 1e-4 F12 0 F21 1.8\nDone\n", "through the limit");
  // eta_max = 0.5 from S2 (1 - 1.5 eta - eta^2) and from S3 (1 - 1.5 eta - 2 eta^3).
  Props s2 = hydro(), s3 = hydro();
  s2.S2 = 1.0;
  s3.S3 = 2.0;
  for (const Props& p : {s2, s3}) {
    expectInputError(material(p) + "Path\n Ramp 1e-4 F11 0.49\nDone\n", "S2/S3 ramp");
    expectInputError(material(p) + "Path\n Shock eta 0.5\nDone\n", "S2/S3 shock");
    EXPECT_NO_THROW((void)mgd::parseScene(material(p) + "Path\n Ramp 1e-4 F11 0.51\nDone\n", "limit.path"));
  }
  // Just inside is accepted.
  EXPECT_NO_THROW((void)mgd::parseScene(material(m) + "Path\n Ramp 1e-4 F11 " + num(1.0 - 0.9999 * etaMax) + "\nDone\n",
                                        "limit.path"));
}

TEST(StressCompressionLimitRun, LimitReachedDuringTheRunIsACleanFailure) {
  // After a stress-controlled segment F is not known before the run, so the limit is checked during
  // it: a stress-free hold (F stays I), then F11 -> 0.3 (eta = 0.7 > 2/3), elastic copper.  Both
  // integrators stop with "compression limit reached" and the rows until then are finite.
  const std::string text =
      material(elastic()) + "Path\n Output rows 11\n Hold 1e-6 sxx 0 syy 0 szz 0\n Ramp 1e-4 F11 0.3\nDone\n";
  ASSERT_NO_THROW((void)mgd::parseScene(text, "limit.path"));
  for (const std::string integ : {"cvode-bdf", "incremental"}) {
    const auto r = runText(text, integ);
    expectCleanFailure(r, "compression limit reached", integ);
    if (!r.rows.empty()) {
      EXPECT_LT(1.0 - r.rows.back().state.J(), 2.0 / 3.0);
    }
  }
}

TEST(StressRunaway, PrescribedStressesHeatedTowardsMeltFailCleanlyOnEveryIntegrator) {
  // A review's case (review3 D4): a Johnson-Cook HEMGEOS copper hold at prescribed normal stresses, heated
  // towards melt: sigma_y -> 0 under a 40 MPa prescribed deviator, so the plastic rate grows without bound
  // (alpha 0.38 -> 1.8 in 0.4 us).  Before, arkode-erk and arkode-dirk ran for minutes and the others failed
  // on a stress-target invariant saying "tighten --rtol".  Every error-controlled integrator now stops where
  // the rate would take a plastic strain of 100 over the segment (one moment: at most 1 % of the hold apart).
  const std::string text =
      "Material \"cu\",\"Copper\",\"HEMGEOSMaterial\"\n C0 3933\n S1 1.5\n gamma0 1.99\n rho 8.96\n G 48000\n"
      " Cv 385\n hardening \"JohnsonCook\"\n Ajc 90\n Bjc 292\n njc .31\n Cjc 0.025\n ep0jc 1\n Tmjc 1356\n mjc 1.09\n"
      "Done\nPath \"cu\"\n Output rows 101\n Ramp 1e-5 F11 0.97\n"
      " Hold 1e-5 sxx -2000 syy -2000 szz -2000 thermal heating 500000\n Ramp 1e-5 F11 0.9\nDone\n";
  std::vector<double> stops;
  for (const mgd::IntegratorEntry& e : mgd::integratorTable()) {
    if (!e.errorControlled) continue;
    for (double rtol : {1e-3, 1e-6, 1e-10}) {
      const std::string what = std::string(e.name) + " rtol " + num(rtol);
      mgd::RunOptions opt;
      opt.integrator = std::string(e.name);
      opt.integratorGiven = true;
      opt.rtol = rtol;
      const auto r = mgd::runScene(mgd::parseScene(text, "runaway.path"), opt).result;
      expectCleanFailure(r, "the plastic flow ran away under the prescribed stresses", what);
      EXPECT_NE(r.failure.find("segment 2"), std::string::npos) << what << ": " << r.failure;
      if (!r.rows.empty()) stops.push_back(r.rows.back().state.t);
    }
  }
  ASSERT_FALSE(stops.empty());
  const auto [lo, hi] = std::minmax_element(stops.begin(), stops.end());
  EXPECT_LE(*hi - *lo, 0.01 * 1e-5);
}

// ================================================================== 2. the explicit scheme, step by step
TEST(StressIncrementalSteps, WholePathInOneStepThenMore) {
  // G = 0 copper to eta = 0.2 (F11 0.8) and to 0.9 eta_max (F11 0.4), in N = 1, 10, ..., 1e5 steps.
  // One step is the explicit Euler step of dT/dJ = -gamma0 T: T = T0 (1 + gamma0 eta) exactly (416.60 K
  // vs 443.68 K exact at eta = 0.2, -6.1 %; 653.81 K vs 983.48 K at 0.6, -33.5 %): accuracy lost, no
  // failure (nothing to detect: it is what the scheme does).  From N = 10 on the error falls ~10x per
  // decade of N (first order).  Measured relative T error, eta 0.2: 6.10e-2, 7.69e-3, 7.90e-4, 7.92e-5,
  // 7.92e-6, 7.92e-7; eta 0.6: 3.35e-1, 6.39e-2, 7.05e-3, 7.12e-4, 7.13e-5, 7.13e-6.  Ratios for
  // N >= 10: 9.1 to 10.0; bound [8, 12].
  const Props m = hydro();
  for (double F11 : {0.8, 0.4}) {
    const double eta = 1.0 - F11;
    const std::string text = material(m) + "Path\n Output rows 2\n Ramp 1e-4 F11 " + num(F11) + "\nDone\n";
    std::vector<double> err;
    for (long n : {1L, 10L, 100L, 1000L, 10000L, 100000L}) {
      const auto r = runText(text, "incremental", n);
      ASSERT_GOOD_RUN(r, "N = " + std::to_string(n));
      const auto& s = r.rows.back().state;
      err.push_back(std::abs(s.T / isentropeT(eta) - 1.0));
      measured("Terr_eta" + num(eta) + "_N" + std::to_string(n), err.back());
      if (n == 1) {
        EXPECT_NEAR(s.T, T0 * (1.0 + gamma0 * eta), 1e-12 * T0);
      }
    }
    for (std::size_t i = 2; i < err.size(); ++i) {
      EXPECT_GT(err[i - 1] / err[i], 8.0) << "F11 " << F11 << ", refinement " << i;
      EXPECT_LT(err[i - 1] / err[i], 12.0) << "F11 " << F11 << ", refinement " << i;
    }
    EXPECT_LT(err.back(), 1e-5);
  }
}

TEST(StressIncrementalSteps, BigTensionStepFailsCleanly) {
  // G = 0 copper to F11 = 2 (J = 2; exact T = T0 exp(-gamma0) = 40.735 K).  The explicit temperature
  // step multiplies T by (1 - gamma0 dJ): one step (dJ = 1) would give -295.02 K, and the run stops with
  // "temperature would become -295.02 K (<= 0)" instead of returning it.  Two steps (dJ = 0.5, just
  // below 1/gamma0 = 0.5025) give T0 (1 - gamma0/2)^2 = 7.45e-3 K: positive, accepted, 99.98 % wrong —
  // the scheme has no error estimate.  From N = 10 the error falls ~10x per decade (measured 2.05e-1,
  // 1.99e-2, 1.98e-3, 1.98e-4).
  const std::string text = material(hydro()) + "Path\n Output rows 2\n Ramp 1e-4 F11 2\nDone\n";
  {
    const auto r = runText(text, "incremental", 1L);
    expectCleanFailure(r, "temperature would become", "one step");
    EXPECT_NE(r.failure.find("<= 0"), std::string::npos) << r.failure;
  }
  {
    const auto r = runText(text, "incremental", 2L);
    ASSERT_GOOD_RUN(r, "two steps");
    EXPECT_NEAR(r.rows.back().state.T, T0 * std::pow(1.0 - gamma0 / 2.0, 2), 1e-12);
  }
  std::vector<double> err;
  for (long n : {10L, 100L, 1000L, 10000L}) {
    const auto r = runText(text, "incremental", n);
    ASSERT_GOOD_RUN(r, "N = " + std::to_string(n));
    err.push_back(std::abs(r.rows.back().state.T / isentropeT(-1.0) - 1.0));
    measured("Terr_N" + std::to_string(n), err.back());
  }
  for (std::size_t i = 1; i < err.size(); ++i) {
    EXPECT_GT(err[i - 1] / err[i], 8.0);
    EXPECT_LT(err[i - 1] / err[i], 12.0);
  }
}

TEST(StressIncrementalSteps, SeedCopperConvergesToTheContinuousRun) {
  // The shipped scene (seed copper, F11 -> 0.9 at 1e3 /s) in N = 1 ... 1e5 steps against cvode-bdf at
  // rtol 1e-12: final seq, p, T, alpha.  Measured relative errors (seq, p, T, alpha): N = 1: 5.0e-2,
  // 9.1e-2, 1.8e-2, 2.2e-3 (one step, finite, no failure); N = 10: 6.6e-3, 2.0e-2, 2.0e-3, 1.7e-4; then
  // exactly 10x per decade: N = 1e5: 6.8e-7, 2.2e-6, 2.0e-7, 1.7e-8.  Bounds: ratio [5, 15] from N = 100,
  // largest error at 1e5 steps < 1e-4.
  const std::string text = material(seed()) + "Path\n Output rows 2\n Ramp 1e-4 F11 0.9\nDone\n";
  const auto ref = runText(text, "cvode-bdf", std::nullopt, 1e-12, 1e-13);
  ASSERT_GOOD_RUN(ref, "reference");
  const auto& e = ref.rows.back().state;
  std::vector<double> err;
  for (long n : {1L, 10L, 100L, 1000L, 10000L, 100000L}) {
    const auto r = runText(text, "incremental", n);
    ASSERT_GOOD_RUN(r, "N = " + std::to_string(n));
    const auto& s = r.rows.back().state;
    const double eSeq = std::abs(mgd::vonMises(s.s) / mgd::vonMises(e.s) - 1.0);
    const double eP = std::abs(s.p / e.p - 1.0), eT = std::abs(s.T / e.T - 1.0), eA = std::abs(s.alpha / e.alpha - 1.0);
    err.push_back(std::max({eSeq, eP, eT, eA}));
    measured("seq_N" + std::to_string(n), eSeq);
    measured("p_N" + std::to_string(n), eP);
    measured("T_N" + std::to_string(n), eT);
    measured("alpha_N" + std::to_string(n), eA);
  }
  for (std::size_t i = 3; i < err.size(); ++i) {
    EXPECT_GT(err[i - 1] / err[i], 5.0) << "refinement " << i;
    EXPECT_LT(err[i - 1] / err[i], 15.0) << "refinement " << i;
  }
  EXPECT_LT(err.back(), 1e-4);
}

// ================================================================== 3. strain rates 1e-3 ... 1e9 /s
TEST(StressStrainRate, JohnsonCookFromNegligibleToDominant) {
  // The seed copper in uniaxial strain to F11 = 0.9 at nominal rates 0.1/duration = 1e-3 ... 1e9 /s
  // (C ln(rate/ep0) from 0 below ep0 to 0.52 at 1e9 /s).  Every row: seq <= (A + B alpha^n)
  // max(1, 1 + C ln(rate/ep0)) Theta(T) (1 + 1e-4): the plastic rate in uniaxial strain is about
  // (2/3) rate/F11 < rate.  Measured worst (seq - bound)/bound: cvode-bdf -1.1e-12 (rate <= ep0: seq on
  // the static surface) and <= -5.0e-3 above; incremental +6.3e-6 (it yields at the step's start T,
  // the row holds the end T: O(dt)).  Final seq monotone in rate (206.547 MPa up to 1 /s, 216.82 at 10,
  // 240.44 at 1e3, 311.15 at 1e9), and at 1e9 /s 1.506 times the quasi-static value.  Also fine at
  // 1e10 ... 1e15 /s (the single point has no inertia: only ln(rate) matters).
  for (const std::string integ : {"cvode-bdf", "incremental"}) {
    std::vector<double> finalSeq;
    for (int k = -3; k <= 9; ++k) {
      const double rate = std::pow(10.0, k);
      const std::string text =
          material(seed()) + "Path\n Output rows 51\n Ramp " + num(0.1 / rate) + " F11 0.9\nDone\n";
      const auto r = runText(text, integ);
      ASSERT_GOOD_RUN(r, integ + " at " + num(rate));
      const double R = std::max(1.0, 1.0 + Cjc * std::log(rate / ep0jc));
      double worst = -1.0;
      for (const auto& row : r.rows) {
        const auto& s = row.state;
        const double Ts = (s.T - T0) / (Tmjc - T0);
        ASSERT_LT(Ts, 1.0);
        const double bound = (Ajc + Bjc * std::pow(s.alpha, njc)) * R * (1.0 - std::pow(std::max(Ts, 0.0), mjc));
        const double seq = mgd::vonMises(s.s);
        worst = std::max(worst, (seq - bound) / bound);
        ASSERT_LE(seq, bound * (1.0 + 1e-4)) << integ << ", rate " << rate << ", t = " << s.t;
      }
      measured(integ + "_worst_rate1e" + std::to_string(k), worst);
      finalSeq.push_back(mgd::vonMises(r.rows.back().state.s));
    }
    for (std::size_t i = 1; i < finalSeq.size(); ++i)
      EXPECT_GE(finalSeq[i], finalSeq[i - 1] * (1.0 - 1e-8))  // 100 rtol: the accuracy the default promises
          << integ << ": not monotone at 1e" << static_cast<int>(i) - 3;
    EXPECT_NEAR(finalSeq[0] / finalSeq[3], 1.0, 1e-8) << integ << ": rates below ep0 differ";
    const double gain = finalSeq.back() / finalSeq.front();
    measured(integ + "_gain_1e9", gain);
    EXPECT_GT(gain, 1.45);
    EXPECT_LT(gain, 1.53);
  }
}

TEST(StressStrainRate, ExtremeRatesOnEveryIntegrator) {
  // 1e-3 and 1e9 /s on the other SUNDIALS integrators: they agree with cvode-bdf on the final seq and T
  // to 1e-6 (measured <= 6.4e-9 seq, 5.3e-10 T).
  for (double rate : {1e-3, 1e9}) {
    const std::string text = material(seed()) + "Path\n Output rows 11\n Ramp " + num(0.1 / rate) + " F11 0.9\nDone\n";
    const auto ref = runText(text, "cvode-bdf");
    ASSERT_GOOD_RUN(ref, "cvode-bdf");
    for (const auto& integ : kSundials) {
      const auto r = runText(text, integ);
      ASSERT_GOOD_RUN(r, integ);
      const auto &a = r.rows.back().state, &b = ref.rows.back().state;
      measured(integ + "_seq_" + num(rate), mgd::vonMises(a.s) / mgd::vonMises(b.s) - 1.0);
      measured(integ + "_T_" + num(rate), a.T / b.T - 1.0);
      EXPECT_NEAR(mgd::vonMises(a.s) / mgd::vonMises(b.s), 1.0, 1e-6) << integ << " at " << rate;
      EXPECT_NEAR(a.T / b.T, 1.0, 1e-6) << integ << " at " << rate;
    }
  }
}

// ================================================================== 4. cycles and rotations
// 10^4 elastic tension-compression cycles F11: 1 -> 1.001, then 10^4 times 1.001 -> 0.999 -> 1.001,
// then back to 1: 20002 segments, returning to F = I.  Exactly, the point returns to its start
// (elastic, adiabatic, reversible): U = 0, T = T0, s = 0, p = 0.  One cycle's amplitude: |p| <= 139
// MPa, seq <= 64 MPa, U <= 11.3 J/kg, |T - T0| <= 0.6 K.
std::string cycles(int n) {
  return material(elastic()) + "Path\n Output rows 2\n Ramp 5e-7 F11 1.001\n Repeat " + std::to_string(n) +
         "\n  Ramp 1e-6 F11 0.999\n  Ramp 1e-6 F11 1.001\n End\n Ramp 5e-7 F11 1\nDone\n";
}

TEST(StressCycles, TenThousandElasticCyclesContinuous) {
  // cvode-bdf (1.7 s).  The drift is the accumulated local error of ~15 steps per segment (each segment
  // restarts the solver at order 1), set by atol (1e-11 of K0 = 1.4 Pa per step on stresses, of C0^2 =
  // 1.5e-4 J/kg on U): it scales with atol and with the number of cycles (3-segment cycles 1 -> 1.001
  // -> 0.999 -> 1, measured: 1000 cycles U = 1.47 J/kg, 10^4 cycles 16.8 J/kg; 1000 cycles at atol
  // 1e-13: 6e-3 J/kg).  Measured here after 10^4 cycles: U = -3.96 J/kg, T - T0 = 3.1e-4 K, p = -0.071
  // MPa, seq = 0.025 MPa; bounds 20 J/kg, 2e-3 K, 0.5 MPa, 0.15 MPa.
  const auto r = runText(cycles(10000), "cvode-bdf");
  ASSERT_GOOD_RUN(r, "cycles");
  const auto& s = r.rows.back().state;
  EXPECT_NEAR(s.J(), 1.0, 1e-15);
  measured("U", s.U);
  measured("dT", s.T - T0);
  measured("p_MPa", s.p * 1e-6);
  measured("seq_MPa", mgd::vonMises(s.s) * 1e-6);
  EXPECT_LT(std::abs(s.U), 20.0);
  EXPECT_LT(std::abs(s.T - T0), 2e-3);
  EXPECT_LT(std::abs(s.p), 0.5e6);
  EXPECT_LT(mgd::vonMises(s.s), 0.15e6);
}

TEST(StressCycles, TenThousandElasticCyclesIncremental) {
  // incremental with 1 step per segment (what the default 10000 steps give 20002 segments) and 10.  The
  // explicit thermoelastic step T <- T (1 - gamma0 dJ) is not reversible: a ramp of k steps of
  // dJ = +-0.002/k and its return multiply T by (1 - (gamma0 0.002/k)^2)^k, so T drifts down: with h
  // steps in each half ramp, T_end = T0 ((1 - a)(1 + a))^h (1 - (gamma0 0.002/k)^2)^(k n) exactly (a =
  // gamma0 0.001/h): measured 43.66 K below T0 after 10^4 cycles with k = 1, 4.68 K with k = 10 (O(dt^2)
  // per cycle: 10x less per decade of steps), both equal to the formula to 3e-12 (bound 1e-9).  No failure, no NaN;
  // U and the deviator do return (measured |U| <= 2e-3 J/kg, seq <= 5e-11 MPa: the symmetric midpoint
  // strain increments cancel).
  for (long k : {1L, 10L}) {
    const auto r = runText(cycles(10000), "incremental", 20002L * k);
    ASSERT_GOOD_RUN(r, "cycles");
    const long h = k == 1 ? 1 : k / 2;  // steps of each half ramp (steps are shared by duration)
    ASSERT_EQ(r.stepsUsed, 20000L * k + 2 * h);
    const auto& s = r.rows.back().state;
    EXPECT_NEAR(s.J(), 1.0, 1e-15);
    const double kk = static_cast<double>(k), hh = static_cast<double>(h);
    const double a = gamma0 * 0.001 / hh, c = gamma0 * 0.002 / kk;
    const double Texpected = T0 * std::pow((1.0 - a) * (1.0 + a), hh) * std::pow(1.0 - c * c, kk * 1e4);
    measured("dT_" + std::to_string(k), s.T - T0);
    measured("U_" + std::to_string(k), s.U);
    measured("seq_MPa_" + std::to_string(k), mgd::vonMises(s.s) * 1e-6);
    measured("T_vs_formula_" + std::to_string(k), s.T / Texpected - 1.0);
    EXPECT_NEAR(s.T / Texpected, 1.0, 1e-9) << "k = " << k;
    EXPECT_LT(std::abs(s.U), 0.1);
    EXPECT_LT(mgd::vonMises(s.s), 1.0);  // Pa
  }
}

double maxInvariantDifference(const mgd::RunResult& a, const mgd::RunResult& b, double (*f)(const mgd::PointState&)) {
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(a.rows.size(), b.rows.size()); ++i)
    d = std::max(d, std::abs(f(a.rows[i].state) - f(b.rows[i].state)));
  return d;
}
double invP(const mgd::PointState& s) { return s.p; }
double invSeq(const mgd::PointState& s) { return mgd::vonMises(s.s); }
double invU(const mgd::PointState& s) { return s.U; }
double invT(const mgd::PointState& s) { return s.T; }
double invAlpha(const mgd::PointState& s) { return s.alpha; }

struct RotationCase {
  Props m;
  std::string name;
};
std::string rotationPath(const Props& m, bool rotate) {
  // Uniaxial strain to F11 = 0.95 over 1e-4 s, then a 1e-3 s hold: 1000 turns over the 1.1e-3 s path.
  const double rate = 2.0 * std::numbers::pi * 1000.0 / 1.1e-3;
  return material(m) + "Path\n" + (rotate ? " Rotation " + num(rate) + " axis z\n" : std::string()) +
         " Output rows 111\n Ramp 1e-4 F11 0.95\n Hold 1e-3\nDone\n";
}

TEST(StressRotation, ThousandTurnsLeaveTheInvariants) {
  // 1000 superposed turns (5.7e6 rad/s) on an elastic and on the seed (plastic) copper, cvode-bdf:
  // p, seq, U, T, alpha at every row against the unrotated run.  The errors come from integrating the
  // Jaumann terms W s - s W over ~290 steps per turn: BDF damps the rotating deviator by ~2e-7 of seq
  // per turn during the hold (seq drifts linearly; p and U stay put), and tightening rtol/atol 100x
  // shrinks every difference ~100x.  Measured (elastic | plastic): p 4.2e-3 | 1.2e-5 MPa, seq 1.13 |
  // 0.029 MPa (2.3e-4 | 1.4e-4 of seq), U 0.23 | 7e-4 J/kg, T 3.5e-8 | 2.2e-6 K, alpha 0 | 7.1e-8.
  for (const RotationCase& c : {RotationCase{elastic(), "elastic"}, RotationCase{seed(), "plastic"}}) {
    const auto a = runText(rotationPath(c.m, true), "cvode-bdf");
    const auto b = runText(rotationPath(c.m, false), "cvode-bdf");
    ASSERT_GOOD_RUN(a, c.name + " rotated");
    ASSERT_GOOD_RUN(b, c.name + " unrotated");
    ASSERT_EQ(a.rows.size(), b.rows.size());
    const double dp = maxInvariantDifference(a, b, invP), dseq = maxInvariantDifference(a, b, invSeq);
    const double dU = maxInvariantDifference(a, b, invU), dT = maxInvariantDifference(a, b, invT);
    const double dA = maxInvariantDifference(a, b, invAlpha);
    measured(c.name + "_p_MPa", dp * 1e-6);
    measured(c.name + "_seq_MPa", dseq * 1e-6);
    measured(c.name + "_U", dU);
    measured(c.name + "_T", dT);
    measured(c.name + "_alpha", dA);
    const double seqScale = mgd::vonMises(b.rows.back().state.s);
    EXPECT_LT(dp, 0.05e6) << c.name;
    EXPECT_LT(dseq, 1e-3 * seqScale) << c.name;
    EXPECT_LT(dU, 1.0) << c.name;
    EXPECT_LT(dT, 1e-5) << c.name;
    EXPECT_LT(dA, 1e-6) << c.name;
  }
}

TEST(StressRotation, ThousandTurnsIncrementalConverges) {
  // The same with `incremental`: Hughes-Winget rotates exactly, but with ~10 steps per turn (10^4 steps)
  // the stress frame lags the strain increments during the ramp and seq is 10 % off (516 MPa, elastic).
  // The difference falls ~100x per decade of steps (second order in the rotation angle per step):
  // measured seq 516 -> 4.86 -> 0.0486 MPa for 1e4, 1e5, 1e6 steps (elastic; 1e6 left out here for
  // time).  The hold adds nothing.
  std::vector<double> d;
  for (long n : {10000L, 100000L}) {
    const auto b = runText(rotationPath(elastic(), false), "incremental", n);
    const auto a = runText(rotationPath(elastic(), true), "incremental", n);
    ASSERT_GOOD_RUN(a, "rotated");
    d.push_back(maxInvariantDifference(a, b, invSeq));
    measured("seq_MPa_N" + std::to_string(n), d.back() * 1e-6);
  }
  EXPECT_GT(d[0] / d[1], 50.0);
  EXPECT_LT(d[0], 2000e6);
  EXPECT_LT(d[1], 20e6);
}

// ================================================================== 5. melt, tension, parameters
TEST_P(StressMelt, ConstrainedShearHeatedThroughMeltAndCooled) {
  // Seed copper: simple shear F12 0 -> 0.001 (elastic, seq = sqrt(3) G 0.001 = 83.1 MPa < A = 90), F
  // held while T is prescribed 298 -> 1400 K (> Tmjc = 1356 K) and back to 298 K, then more shear
  // F12 0.001 -> 0.002.  Thermal softening makes the deviator flow away as T rises; at melt it is zero
  // and stays zero while F is held on cooling (no strain, no stress); the solid then takes shear
  // again: sxy = G 0.001 = 48 MPa (elastic), seq = 83.1 MPa.  p at 1400 K is the constrained thermal
  // stress rho0 gamma0 Cv (T - T0) = 7564.9 MPa (plus the dissipation and stored shear energy, < 1e-5
  // of it).  Measured: p(1400 K) / closed form - 1 = 1.09e-6 (SUNDIALS; bound 1e-5), -2.19e-4
  // (incremental: p lags U by one of its 4545 heating steps; bound 5e-4); final sxy relative error
  // -1.7e-7 (bound 1e-5); seq = 0 exactly while hot and on cooling.
  const std::string integ = GetParam();
  const std::string text = material(seed()) +
                           "Path\n Output rows 401\n Ramp 1e-4 F12 0.001\n Hold 1e-3 thermal temperature 1400\n"
                           " Hold 1e-3 thermal temperature 298\n Ramp 1e-4 F12 0.002\nDone\n";
  const auto r = runText(text, integ);
  ASSERT_GOOD_RUN(r, integ);
  ASSERT_EQ(r.rows.size(), 401u);
  const double pMelt = rho0 * gamma0 * Cv * (1400.0 - T0);
  double seqMaxHot = 0.0;
  for (const auto& row : r.rows) {
    const auto& s = row.state;
    if (row.segment == 1 && s.T >= Tmjc) seqMaxHot = std::max(seqMaxHot, mgd::vonMises(s.s));
    if (row.segment == 2) {
      ASSERT_EQ(mgd::vonMises(s.s), 0.0) << "cooling, t = " << s.t;
    }
  }
  EXPECT_EQ(seqMaxHot, 0.0);
  const auto& hot = r.rows[200].state;
  EXPECT_NEAR(hot.T, 1400.0, 1e-9 * 1400.0);
  measured("p_at_1400K_rel", hot.p / pMelt - 1.0);
  EXPECT_NEAR(hot.p / pMelt, 1.0, isIncremental(integ) ? 5e-4 : 1e-5);
  const auto& end = r.rows.back().state;
  EXPECT_NEAR(end.T, T0, 1e-9 * T0);
  measured("sxy_end_rel", end.s(0, 1) / (Gshear * 0.001) - 1.0);
  EXPECT_NEAR(end.s(0, 1) / (Gshear * 0.001), 1.0, 1e-5);
  EXPECT_NEAR(mgd::vonMises(end.s) / (std::sqrt(3.0) * Gshear * 0.001), 1.0, 1e-5);
  // The plastic strain of the relaxation: the whole shear, gamma/sqrt(3) = 5.7735e-4 (incremental,
  // melting at T* = 1); the continuous integrators melt at Theta = 1e-3 and drop the deviator left
  // there without booking its plastic strain: 5.7652e-4 (README "Integrators").
  measured("alpha_end", end.alpha);
  EXPECT_NEAR(end.alpha, 0.001 / std::sqrt(3.0), 5e-3 * 0.001 / std::sqrt(3.0));
}

TEST(StressMeltFree, StressFreeThermalCycleThroughMeltIncremental) {
  // Stress-free heating 298 -> 1400 K (> Tmjc) and back (sxx = syy = szz = 0) of the seed copper: an
  // isotropic expansion has no deviator, so melt changes nothing and the cycle is reversible: J -> 1,
  // U -> 0 at the end, and at 1400 K J = 1 + gamma0 q/C0^2 with q(T) the closed form (tests/data/README.md §5c).
  // incremental only: once melted the point has no shear stiffness, the SUNDIALS integrators' mixed-
  // control system for the three free F rates is singular and they crawl (cvode-bdf: CV_TOO_MUCH_WORK
  // after ~20 s just past melt; a known defect, to be covered here once fixed).
  // First order: measured with 1e4 | 1e5 steps: J(1400 K) relative error -1.31e-5 | -1.3e-6, J_end - 1
  // 1.33e-5 | 1.3e-6, U_end 15.76 | 1.576 J/kg.
  const std::string text = material(seed()) +
                           "Path\n Output rows 201\n Hold 1e-3 sxx 0 syy 0 szz 0 thermal temperature 1400\n"
                           " Hold 1e-3 sxx 0 syy 0 szz 0 thermal temperature 298\nDone\n";
  const double Tinf = C0 * C0 / (Cv * gamma0 * gamma0);
  const double q1400 = -(C0 * C0 / (gamma0 * gamma0)) * std::log((Tinf - 1400.0) / (Tinf - T0));
  std::vector<double> Uend;
  for (long n : {10000L, 100000L}) {
    const auto r = runText(text, "incremental", n);
    ASSERT_GOOD_RUN(r, "incremental");
    ASSERT_EQ(r.rows.size(), 201u);
    const auto& hot = r.rows[100].state;
    EXPECT_NEAR(hot.T, 1400.0, 1e-9 * 1400.0);
    const double jRel = hot.J() / (1.0 + gamma0 * q1400 / (C0 * C0)) - 1.0;
    const auto& end = r.rows.back().state;
    measured("J_hot_rel_N" + std::to_string(n), jRel);
    measured("J_end_minus_1_N" + std::to_string(n), end.J() - 1.0);
    measured("U_end_N" + std::to_string(n), end.U);
    const double scale = 1e4 / static_cast<double>(n);
    EXPECT_LT(std::abs(jRel), 5e-5 * scale);
    EXPECT_LT(std::abs(end.J() - 1.0), 5e-5 * scale);
    EXPECT_LT(std::abs(end.U), 50.0 * scale);
    Uend.push_back(end.U);
    for (const auto& row : r.rows) ASSERT_EQ(mgd::vonMises(row.state.s), 0.0);
  }
  EXPECT_NEAR(Uend[0] / Uend[1], 10.0, 1.0);
}

// The continuous integrators on the same cycle, and on a strengthless (G = 0) material: once there is no
// shear stiffness the three free F rates are fixed only through the volume rate (a rank-1 system),
// solved with the minimum-norm solution (regression: a pivoting LU made cvode-bdf take 1.5e6 steps per
// kelvin, or fail with CV_TOO_MUCH_WORK just past melt).  Closed form J(T) of tests/data/README.md §5c; measured
// cvode-bdf: 62 steps (G = 0), 142 steps (through melt), J errors < 1e-9.
TEST_P(StressMelt, StressFreeThermalCycleContinuous) {
  const std::string integ = GetParam();
  if (integ == "incremental") return;  // covered by StressMeltFree above
  const double Tinf = C0 * C0 / (Cv * gamma0 * gamma0);
  for (const Props& m : {seed(), hydro()}) {
    const std::string text = material(m) +
                             "Path\n Output rows 201\n Hold 1e-3 sxx 0 syy 0 szz 0 thermal temperature 1400\n"
                             " Hold 1e-3 sxx 0 syy 0 szz 0 thermal temperature 298\nDone\n";
    const auto r = runText(text, integ);
    ASSERT_GOOD_RUN(r, integ);
    EXPECT_LT(r.stats.steps, 20000) << integ;  // no crawling
    for (const auto& row : r.rows) {
      const double q = -(C0 * C0 / (gamma0 * gamma0)) * std::log((Tinf - row.state.T) / (Tinf - T0));
      EXPECT_NEAR(row.state.J(), 1.0 + gamma0 * q / (C0 * C0), 1e-8) << integ << " t = " << row.state.t;
    }
    EXPECT_NEAR(r.rows.back().state.J(), 1.0, 1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, StressMelt, ::testing::ValuesIn(allIntegrators()), paramName);

TEST_P(StressTension, UniaxialStrainToJTwo) {
  // F11: 1 -> 2 over 1e-4 s (the tension branch p = rho0 (C0^2 eta + gamma0 U), no spall model).
  //   G = 0: T = T0 exp(-gamma0) = 40.735 K, U = C0^2 (1/g - 1/g^2 + exp(-g)/g^2) = 4.40097e6 J/kg
  //     (g = gamma0), p = rho0 (-C0^2 + gamma0 U) = -60126.6 MPa;
  //   elastic: the same T, seq = 2 G ln 2 = 66542.1 MPa;
  //   seed copper: runs and stays finite (plastic, T = 49.8 K, seq 384 MPa).
  // Measured relative errors: SUNDIALS T <= 9.3e-10, U <= 1.1e-10, seq <= 5.6e-10 (bounds 1e-8);
  // incremental T 1.98e-4, U 1.04e-4 (bounds 5e-4), seq 4.5e-10 (bound 1e-6).
  const std::string integ = GetParam();
  const double tolT = isIncremental(integ) ? 5e-4 : 1e-8, tolU = isIncremental(integ) ? 5e-4 : 1e-8;
  {
    const auto r = runText(material(hydro()) + "Path\n Output rows 11\n Ramp 1e-4 F11 2\nDone\n", integ);
    ASSERT_GOOD_RUN(r, "G = 0");
    const auto& s = r.rows.back().state;
    EXPECT_NEAR(s.J(), 2.0, 1e-15);
    measured("G0_Terr", s.T / isentropeT(-1.0) - 1.0);
    measured("G0_Uerr", s.U / isentropeU(hydro(), -1.0) - 1.0);
    EXPECT_NEAR(s.T / isentropeT(-1.0), 1.0, tolT);
    EXPECT_NEAR(s.U / isentropeU(hydro(), -1.0), 1.0, tolU);
    EXPECT_NEAR(s.p / (rho0 * (-C0 * C0 + gamma0 * isentropeU(hydro(), -1.0))), 1.0, tolU);
  }
  {
    const auto r = runText(material(elastic()) + "Path\n Output rows 11\n Ramp 1e-4 F11 2\nDone\n", integ);
    ASSERT_GOOD_RUN(r, "elastic");
    const auto& s = r.rows.back().state;
    measured("elastic_seq_err", mgd::vonMises(s.s) / (2.0 * Gshear * std::log(2.0)) - 1.0);
    EXPECT_NEAR(mgd::vonMises(s.s) / (2.0 * Gshear * std::log(2.0)), 1.0, isIncremental(integ) ? 1e-6 : 1e-8);
    EXPECT_NEAR(s.T / isentropeT(-1.0), 1.0, tolT);
  }
  {
    const auto r = runText(material(seed()) + "Path\n Output rows 11\n Ramp 1e-4 F11 2\nDone\n", integ);
    ASSERT_GOOD_RUN(r, "seed copper");
    EXPECT_GT(r.rows.back().state.alpha, 0.4);
    EXPECT_LT(r.rows.back().state.p, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, StressTension, ::testing::ValuesIn(allIntegrators()), paramName);

TEST(StressParameters, ShearModulusTinyAndHuge) {
  // F11 -> 0.8.  G = 1e-6 MPa on the seed copper: never yields (seq = 2G ln 1.25 = 4.46e-7 MPa), T on the
  // isentrope.  G = 1e9 MPa: elastic, seq = 2G ln 1.25 = 4.46e8 MPa (bound 1e-8 SUNDIALS, 1e-6
  // incremental; measured 2.2e-10, 4.2e-11); with Johnson-Cook it yields at once and runs (seq 262.8 MPa).
  for (const std::string integ : {"cvode-bdf", "incremental"}) {
    Props tiny = seed(), huge = elastic(), hugeJC = seed();
    tiny.G = 1e-6;
    huge.G = 1e9;
    hugeJC.G = 1e9;
    const std::string path = "Path\n Output rows 11\n Ramp 1e-4 F11 0.8\nDone\n";
    const auto a = runText(material(tiny) + path, integ);
    ASSERT_GOOD_RUN(a, "G tiny");
    EXPECT_EQ(a.rows.back().state.alpha, 0.0);
    EXPECT_NEAR(mgd::vonMises(a.rows.back().state.s) / (2.0 * 1.0 * std::log(1.25)), 1.0, 1e-6);
    EXPECT_NEAR(a.rows.back().state.T / isentropeT(0.2), 1.0, isIncremental(integ) ? 1e-4 : 1e-8);
    const auto b = runText(material(huge) + path, integ);
    ASSERT_GOOD_RUN(b, "G huge");
    measured(integ + "_Ghuge_seq_err", mgd::vonMises(b.rows.back().state.s) / (2.0 * 1e15 * std::log(1.25)) - 1.0);
    EXPECT_NEAR(mgd::vonMises(b.rows.back().state.s) / (2.0 * 1e15 * std::log(1.25)), 1.0,
                isIncremental(integ) ? 1e-6 : 1e-8);
    const auto c = runText(material(hugeJC) + path, integ);
    ASSERT_GOOD_RUN(c, "G huge, Johnson-Cook");
    EXPECT_GT(c.rows.back().state.alpha, 0.14);
    measured(integ + "_GhugeJC_seq_MPa", mgd::vonMises(c.rows.back().state.s) * 1e-6);
  }
}

TEST(StressParameters, HeatCapacityHuge) {
  // Cv = 1e9 J/(kg K) on the seed copper (plastic): dissipation heats nothing, so T stays on the
  // isentrope T0 exp(gamma0 eta) although the point flows (alpha = 0.147).  Measured relative error:
  // cvode-bdf 4.2e-9 (the 1e-5 K of dissipative heating and the solver error), incremental 7.9e-6.
  for (const std::string integ : {"cvode-bdf", "incremental"}) {
    Props m = seed();
    m.Cv = 1e9;
    const auto r = runText(material(m) + "Path\n Output rows 11\n Ramp 1e-4 F11 0.8\nDone\n", integ);
    ASSERT_GOOD_RUN(r, integ);
    const auto& s = r.rows.back().state;
    EXPECT_GT(s.alpha, 0.14);
    measured(integ + "_Terr", s.T / isentropeT(0.2) - 1.0);
    EXPECT_NEAR(s.T / isentropeT(0.2), 1.0, isIncremental(integ) ? 3e-5 : 5e-8);
  }
}

TEST(StressParameters, HeatCapacityTinyContinuous) {
  // Cv = 1e-3 J/(kg K): the first plastic strain (~1e-4) heats the point to melt, after which it
  // follows the isentrope from there: T_end = T_melt exp(gamma0 (0.2 - eta_melt)), eta_melt about the
  // HEL strain 1.4e-3.  So T_end lies in [1355 exp(gamma0 0.1985), 1356 exp(gamma0 0.2)] = [2008.6,
  // 2021.8] K; measured cvode-bdf 2012.96 K (2013.09 at rtol 1e-8, 2012.94 at 1e-12).  (The incremental
  // scheme does not converge here — 3137, 3656, 2861, 2977 K for 1e3 ... 1e6 steps: the dissipation of
  // a step uses the flow stress at the step's start T and overshoots melt by ~650 K whatever the step;
  // a known defect — so it is only checked to run and stay finite.)
  Props m = seed();
  m.Cv = 1e-3;
  const auto r = runText(material(m) + "Path\n Output rows 11\n Ramp 1e-4 F11 0.8\nDone\n", "cvode-bdf");
  ASSERT_GOOD_RUN(r, "cvode-bdf");
  const auto& s = r.rows.back().state;
  measured("T_end", s.T);
  EXPECT_GT(s.T, 1355.0 * std::exp(gamma0 * 0.1985));
  EXPECT_LT(s.T, Tmjc * std::exp(gamma0 * 0.2));
  EXPECT_EQ(mgd::vonMises(s.s), 0.0);
  // incremental: runs and stays finite (its T is not checked: above).
  const auto inc = runText(material(m) + "Path\n Output rows 11\n Ramp 1e-4 F11 0.8\nDone\n", "incremental");
  ASSERT_GOOD_RUN(inc, "incremental");
}

TEST(StressParameters, NoCompressionLimit) {
  // S1 = 0 (S2 = S3 = 0): eta_max = infinity, the EOS is finite up to J -> 0.  G = 0 copper to F11 =
  // 0.01 and the seed copper to F11 = 0.001 (eta = 0.999; it melts on the way, T = 2221 K): they run;
  // G = 0 follows the isentrope (measured T error 3.4e-9 cvode-bdf, 1.9e-4 incremental) and its U the
  // quadrature (3.9e-10, 4.3e-4).
  Props m = hydro();
  m.S1 = 0.0;
  EXPECT_TRUE(std::isinf(etaMaxOf(m)));
  for (const std::string integ : {"cvode-bdf", "incremental"}) {
    const auto r = runText(material(m) + "Path\n Output rows 11\n Ramp 1e-4 F11 0.01\nDone\n", integ);
    ASSERT_GOOD_RUN(r, integ);
    const auto& s = r.rows.back().state;
    measured(integ + "_Terr", s.T / isentropeT(0.99) - 1.0);
    measured(integ + "_Uerr", s.U / isentropeU(m, 0.99) - 1.0);
    EXPECT_NEAR(s.T / isentropeT(0.99), 1.0, isIncremental(integ) ? 1e-3 : 1e-7);
    EXPECT_NEAR(s.U / isentropeU(m, 0.99), 1.0, isIncremental(integ) ? 1e-3 : 1e-7);
    Props j = seed();
    j.S1 = 0.0;
    const auto q = runText(material(j) + "Path\n Output rows 11\n Ramp 1e-4 F11 0.001\nDone\n", integ);
    ASSERT_GOOD_RUN(q, integ + ", seed copper");
    EXPECT_GT(q.rows.back().state.T, Tmjc);
  }
}

/// Smallest positive root of 1 - S1 x - S2 x^2 - S3 x^3 by dense sampling and bisection, written
/// independently of MieGruneisen::etaMax (a sign change on a 1e6-point grid of (0, 1]).
double polynomialRoot(double s1, double s2, double s3) {
  auto D = [&](double x) { return 1.0 - s1 * x - s2 * x * x - s3 * x * x * x; };
  const int n = 1000000;
  for (int i = 1; i <= n; ++i) {
    const double b = static_cast<double>(i) / n, a = static_cast<double>(i - 1) / n;
    if (D(b) <= 0.0) {
      double lo = a, hi = b;
      for (int k = 0; k < 100; ++k) {
        const double mid = 0.5 * (lo + hi);
        (D(mid) > 0.0 ? lo : hi) = mid;
      }
      return lo;
    }
  }
  return std::numeric_limits<double>::infinity();
}

TEST(StressParameters, NearerCompressionLimitFromS2S3) {
  // eta_max against the polynomial's root: closed forms (S1 1.5, S2 1: (sqrt(6.25) - 1.5)/2 = 0.5;
  // S1 1.5, S3 2: 0.5; S1 1.5, S2 -0.5: (1 - x)(1 - x/2), root 1 = J 0) and an independent root search
  // for a few more, to 1e-14; S1 2, S2 -1.5 has no root (eta_max = infinity).  Then a G = 0 ramp to
  // 0.999 of each limit below 1 runs, finite, on the isentrope (the T law does not depend on the EOS):
  // measured T error <= 3.5e-10 cvode-bdf, 1.1e-4 incremental.
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  struct C {
    double s1, s2, s3, exact;
  };
  const std::vector<C> cases = {{1.5, 1.0, 0.0, 0.5},   {1.5, 0.0, 2.0, 0.5}, {1.5, -0.5, 0.0, 1.0},
                                {1.35, 0.0, 0.0, 1.0 / 1.35}, {1.5, 2.0, 3.0, kNaN}, {0.5, 0.0, 4.0, kNaN},
                                {2.0, -1.5, 0.0, kNaN}};
  for (const C& c : cases) {
    Props p = hydro();
    p.S1 = c.s1;
    p.S2 = c.s2;
    p.S3 = c.s3;
    const double got = etaMaxOf(p);
    const double want = std::isnan(c.exact) ? polynomialRoot(c.s1, c.s2, c.s3) : c.exact;
    if (std::isinf(want)) {
      EXPECT_TRUE(std::isinf(got)) << "S1 " << c.s1 << " S2 " << c.s2 << " S3 " << c.s3 << ": " << got;
      continue;
    }
    EXPECT_NEAR(got, want, 1e-14) << "S1 " << c.s1 << " S2 " << c.s2 << " S3 " << c.s3;
    if (!(want < 1.0)) continue;
    const double F11 = 1.0 - 0.999 * want;
    for (const std::string integ : {"cvode-bdf", "incremental"}) {
      const auto r = runText(material(p) + "Path\n Output rows 11\n Ramp 1e-4 F11 " + num(F11) + "\nDone\n", integ);
      ASSERT_GOOD_RUN(r, integ + " S1 " + num(c.s1) + " S2 " + num(c.s2) + " S3 " + num(c.s3));
      measured(integ + "_Terr_S" + num(c.s1) + "_" + num(c.s2) + "_" + num(c.s3),
               r.rows.back().state.T / isentropeT(0.999 * want) - 1.0);
      EXPECT_NEAR(r.rows.back().state.T / isentropeT(0.999 * want), 1.0, isIncremental(integ) ? 1e-3 : 1e-8);
    }
  }
}

TEST(StressParameters, GruneisenZeroAndLarge) {
  // gamma0 = 0: no thermal coupling, T = T0 exactly (G = 0) and p = p_c(J); gamma0 = 10: T = T0 exp(10
  // eta) = 2201.94 K at eta = 0.2, and the cold term's (1 - gamma0 eta/2) is zero there (p from U alone).
  // Measured T error: 0 (gamma0 = 0, both), 7.7e-9 cvode-bdf and 2.0e-4 incremental (gamma0 = 10).
  for (const std::string integ : {"cvode-bdf", "incremental"}) {
    for (double g : {0.0, 10.0}) {
      Props m = hydro();
      m.gamma0 = g;
      const auto r = runText(material(m) + "Path\n Output rows 11\n Ramp 1e-4 F11 0.8\nDone\n", integ);
      ASSERT_GOOD_RUN(r, integ + " gamma0 " + num(g));
      const auto& s = r.rows.back().state;
      measured(integ + "_Terr_g" + num(g), s.T / (T0 * std::exp(g * 0.2)) - 1.0);
      EXPECT_NEAR(s.T / (T0 * std::exp(g * 0.2)), 1.0, isIncremental(integ) ? 1e-3 : 1e-8) << integ << " " << g;
      if (g == 0.0) {
        EXPECT_EQ(s.T, T0);
      }
    }
  }
}

}  // namespace

namespace {

// A stress target no step can follow (sxx = -1e17 MPa over 1e-4 s with F22, F33 held: the MG pressure is
// finite for every eta < eta_max, so only such absurd targets are unreachable): every integrator stops
// with a clean, explained failure naming time, segment and cause, never NaN and never a hang.
// Measured: incremental "mixed-control stress solve did not converge" at the first step; cvode-bdf
// "the plastic flow ran away under the prescribed stresses" at t = 2.6e-19 s (before that event:
// "compression limit reached" at t = 3.1e-5 s).
TEST(StressFailures, UnreachableStressTargetFailsCleanly) {
  const std::string text = material(seed()) + "Path\n Output rows 11\n Ramp 1e-4 F22 1 sxx -1e17\nDone\n";
  // (arkode-erk also fails cleanly, "ARK_TOO_MUCH_WORK", but only after its 2e6-step budget: too slow
  // for this suite under the sanitizers.)
  for (const std::string integ : {"incremental", "cvode-bdf"}) {
    // cvode-bdf at rtol 1e-6 reaches the compression-limit event in ~30 ms (at 1e-10 it fails its error
    // test after ~0.6 s, 10x that under the sanitizers).
    const auto r = integ == "incremental" ? runText(text, integ, 1000) : runText(text, integ, std::nullopt, 1e-6, 1e-7);
    EXPECT_FALSE(r.ok) << integ;
    EXPECT_NE(r.failure.find("segment 1 (Ramp, line"), std::string::npos) << r.failure;
    EXPECT_TRUE(r.failure.find("compression limit") != std::string::npos ||
                r.failure.find("stress solve did not converge") != std::string::npos ||
                r.failure.find("invariant '") != std::string::npos ||
                r.failure.find("the integrator failed") != std::string::npos ||
                r.failure.find("the plastic flow ran away") != std::string::npos)
        << integ << ": " << r.failure;
    for (const auto& row : r.rows) EXPECT_TRUE(std::isfinite(row.state.p) && std::isfinite(row.state.T)) << integ;
  }
}

}  // namespace
