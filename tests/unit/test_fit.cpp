// mgdriver fit (issue 13 items 2-4): validation.  Each expected value comes from outside the fit: the truth
// the synthetic data were made from, an ordinary least-squares line computed here in closed form, the
// parameters NairnMPM HEAD ran with.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "mgd/fit.hpp"
#include "mgd/run/driver.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/tensor.hpp"

namespace {

const std::string kSrc = MGD_SOURCE_DIR;

std::string scratch(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("mgd_fit_" + name);
  std::filesystem::create_directories(d);
  return d.string();
}

void writeText(const std::string& file, const std::string& text) {
  std::ofstream(file) << text;
}

/// Standard normal deviates by the Box-Muller transform of a seeded 64-bit Mersenne twister (the test's
/// own noise, independent of any library distribution).
class Gaussian {
 public:
  explicit Gaussian(unsigned long long seed) : gen_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(gen_() >> 11) + 0.5) * 0x1.0p-53, u2 = static_cast<double>(gen_() >> 11) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 gen_;
};

// ---------------------------------------------------------------- (a) synthetic recovery
// PMMA with Linear hardening (seq = yield + Ep alpha on the surface), uniaxial strain at 1e3 /s, 41 rows:
// the truth's seq_MPa(t_s) from mgdriver, plus Gaussian noise of 0.5 MPa; fit yield and Ep.
constexpr double kYield = 40.0, kEp = 1500.0, kNoise = 0.5;

struct Synthetic {
  std::string dir, path;
  std::vector<double> t, seq;
};

Synthetic syntheticTruth() {
  Synthetic s;
  s.dir = scratch("synthetic");
  std::string text = mgd::readTextFile(kSrc + "/paths/pmma_uniaxial_strain_1e3.path");
  const auto at = text.find("Output rows 201");
  text.replace(at, 15, "Output rows 41");
  s.path = s.dir + "/pmma.path";
  writeText(s.path, text);
  const auto rep = mgd::runScene(mgd::loadScene(s.path), mgd::RunOptions{});
  EXPECT_TRUE(rep.result.ok);
  for (const auto& r : rep.result.rows) {
    s.t.push_back(r.state.t);
    s.seq.push_back(mgd::vonMises(r.state.s) * 1e-6);
  }
  return s;
}

mgd::FitResult fitSynthetic(const Synthetic& s, unsigned long long seed, mgd::FitSpec* specOut = nullptr) {
  Gaussian g(seed);
  std::string csv = "t_s,seq_MPa\n";
  char b[96];
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    std::snprintf(b, sizeof b, "%.17g,%.17g\n", s.t[i], s.seq[i] + kNoise * g());
    csv += b;
  }
  const std::string data = s.dir + "/data_" + std::to_string(seed) + ".csv", fit = s.dir + "/fit_" + std::to_string(seed) + ".fit";
  writeText(data, csv);
  writeText(fit, "Parameter yield 30 5:100\nParameter Ep 2000 100:5000\nRtol 1e-8\n"
                 "Dataset curve pmma.path data_" + std::to_string(seed) + ".csv x=t_s y=seq_MPa\n");
  mgd::FitSpec spec = mgd::loadFitSpec(fit);
  spec.jobs = 2;
  mgd::FitResult r = mgd::runFit(spec);
  if (specOut) *specOut = spec;
  return r;
}

TEST(FitSynthetic, RecoversTruthWithinTwoStandardErrors) {
  const Synthetic s = syntheticTruth();
  mgd::FitSpec spec;
  const mgd::FitResult r = fitSynthetic(s, 1, &spec);
  ASSERT_TRUE(r.converged) << r.message;
  std::printf("%s", mgd::renderFitReport(spec, r).c_str());
  EXPECT_LE(std::abs(r.values[0] - kYield), 2 * r.stdErrors[0]);
  EXPECT_LE(std::abs(r.values[1] - kEp), 2 * r.stdErrors[1]);
  // s^2 estimates the noise variance (41 - 2 dof: within 40 %)
  EXPECT_NEAR(std::sqrt(r.s2), kNoise, 0.4 * kNoise);
}

// Over 30 seeds the fitted values scatter as the reported standard errors say: the sample standard
// deviation over the seeds against the rms of the reported errors, within 30 % (the sample deviation of
// 30 draws itself has a relative spread of about 13 %).
TEST(FitSynthetic, ScatterOverThirtySeedsMatchesStandardErrors) {
  const Synthetic s = syntheticTruth();
  constexpr int kSeeds = 30;
  std::vector<std::vector<double>> v(2), se(2);
  int within = 0;
  for (int k = 0; k < kSeeds; ++k) {
    const mgd::FitResult r = fitSynthetic(s, 1000 + static_cast<unsigned long long>(k));
    ASSERT_TRUE(r.converged) << r.message;
    for (int j = 0; j < 2; ++j) {
      v[j].push_back(r.values[j]);
      se[j].push_back(r.stdErrors[j]);
    }
    within += std::abs(r.values[0] - kYield) <= 2 * r.stdErrors[0];
  }
  const double truth[2] = {kYield, kEp};
  for (int j = 0; j < 2; ++j) {
    double mean = 0, var = 0, ms = 0;
    for (int k = 0; k < kSeeds; ++k) mean += v[j][k] / kSeeds;
    for (int k = 0; k < kSeeds; ++k) {
      var += std::pow(v[j][k] - mean, 2) / (kSeeds - 1);
      ms += se[j][k] * se[j][k] / kSeeds;
    }
    const double ratio = std::sqrt(var) / std::sqrt(ms);
    std::printf("parameter %d: truth %g, mean of fits %.6g, scatter %.4g, rms reported std error %.4g, ratio %.3f\n", j,
                truth[j], mean, std::sqrt(var), std::sqrt(ms), ratio);
    EXPECT_NEAR(ratio, 1.0, 0.3);
    EXPECT_LE(std::abs(mean - truth[j]), 3 * std::sqrt(ms / kSeeds));  // unbiased
  }
  EXPECT_GE(within, 25);  // about 95 % inside 2 standard errors
}

// ---------------------------------------------------------------- (b) Marsh (1980) copper
struct Line {
  double A = 0, B = 0, seA = 0, seB = 0;
  std::size_t n = 0;
};

/// Ordinary least squares Us = A + B up over Marsh's shots with 200 <= up <= 3000 m/s, in closed form, with
/// standard errors from s^2 (X^T X)^-1, s^2 = SSE / (n - 2).
Line marshLine() {
  const std::string f = kSrc + "/reference/hugoniot/copper_marsh1980.csv";
  const mgd::CsvTable t = mgd::parseCsv(mgd::readTextFile(f), f, true);
  const auto iu = static_cast<std::size_t>(t.columnIndex("Up_km_s")), is = static_cast<std::size_t>(t.columnIndex("Us_km_s"));
  std::vector<double> x, y;
  for (const auto& r : t.rows) {
    const double up = r[iu] * 1e3, Us = r[is] * 1e3;
    if (up >= 200.0 && up <= 3000.0) x.push_back(up), y.push_back(Us);
  }
  Line L;
  L.n = x.size();
  const double n = static_cast<double>(L.n);
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < L.n; ++i) sx += x[i], sy += y[i];
  const double mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < L.n; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  L.B = sxy / sxx;
  L.A = my - L.B * mx;
  double sse = 0;
  for (std::size_t i = 0; i < L.n; ++i) sse += std::pow(y[i] - L.A - L.B * x[i], 2);
  const double s2 = sse / (n - 2);
  L.seB = std::sqrt(s2 / sxx);
  L.seA = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
  return L;
}

TEST(FitMarsh, StrengthlessEqualsLeastSquaresLine) {
  const Line L = marshLine();
  ASSERT_EQ(L.n, 143u);
  mgd::FitSpec spec = mgd::loadFitSpec(kSrc + "/examples/fit/copper_marsh.fit");
  spec.jobs = 2;
  const auto t0 = std::chrono::steady_clock::now();
  const mgd::FitResult r = mgd::runFit(spec);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r.converged) << r.message;
  std::printf("%sleast squares: C0 %.6f +- %.6f, S1 %.8f +- %.8f (%zu shots); fit %.2f s\n",
              mgd::renderFitReport(spec, r).c_str(), L.A, L.seA, L.B, L.seB, L.n, wall);
  EXPECT_EQ(r.residuals, L.n);
  EXPECT_NEAR(r.values[0], L.A, 1e-4 * L.A);
  EXPECT_NEAR(r.values[1], L.B, 1e-4 * L.B);
  EXPECT_NEAR(r.stdErrors[0], L.seA, 1e-3 * L.seA);
  EXPECT_NEAR(r.stdErrors[1], L.seB, 1e-3 * L.seB);
}

// With the seed's strength (Johnson-Cook, G = 48 GPa, two waves below overdrive) the same shots give a lower
// C0 and a higher S1: at a given up the strong material's Us is higher (sigma_L = rho0 Us up carries the
// deviator, about 2Y/3 above p, a Us excess of ~(2Y/3)/(rho0 up) that fades with up), so the line through the
// data must start lower and rise faster.  Measured: C0 -22.5 m/s (-2.1 standard errors), S1 +0.0099 (+1.5).
// It takes 27 s wall, 56 s of CPU on 2 cores in the Release build (measured after the faster shock search;
// 80 s of CPU before) and minutes under the sanitizers, so it is not in the default suite (its ctest is listed
// as disabled); .ci/run runs it, gating, on the Release build, as
//   build/tests/mgd_fit_tests --gtest_also_run_disabled_tests --gtest_filter='FitMarsh.DISABLED_*'
TEST(FitMarsh, DISABLED_StrengthLowersC0AndRaisesS1) {
  const Line L = marshLine();
  const std::string dir = scratch("marsh_strength");
  std::string text = mgd::readTextFile(kSrc + "/examples/fit/copper_marsh.fit");
  text.replace(text.find(" strengthless up="), 13, "");  // the Dataset line's option
  for (const char* rel : {"../../materials/copper.mat", "../../reference/hugoniot/copper_marsh1980.csv"}) {
    const auto at = text.find(rel);
    text.replace(at, std::string(rel).size(), kSrc + "/" + std::string(rel).substr(6));
  }
  writeText(dir + "/strength.fit", text);
  mgd::FitSpec spec = mgd::loadFitSpec(dir + "/strength.fit");
  spec.jobs = 2;
  const mgd::FitResult r = mgd::runFit(spec);
  ASSERT_TRUE(r.converged) << r.message;
  std::printf("%sstrengthless (least squares): C0 %.3f, S1 %.5f; with strength C0 moves by %+.3f m/s (%+.2f std "
              "errors), S1 by %+.5f (%+.2f std errors)\n",
              mgd::renderFitReport(spec, r).c_str(), L.A, L.B, r.values[0] - L.A, (r.values[0] - L.A) / r.stdErrors[0],
              r.values[1] - L.B, (r.values[1] - L.B) / r.stdErrors[1]);
  EXPECT_LT(r.values[0], L.A - 2 * r.stdErrors[0]);
  EXPECT_GT(r.values[1], L.B);
}

// ---------------------------------------------------------------- (c) NairnMPM HEAD's copper
// Ajc, Bjc, njc of HEMGEOSMaterial with nairnCompat (NairnMPM's incremental update, so FD Jacobians) fitted to
// HEAD's archived history (seq_MPa against t_s, 201 rows) from a start 20 % off (the README's example): HEAD
// ran with 90 MPa, 292 MPa, 0.31.  The residuals left (rms 4e-5 MPa) are not noise but a smooth discrepancy
// between the two codes' discrete updates, so s^2 (J^T J)^-1 (independent errors) is small; measured: the
// values within 3 of those standard errors and within 2e-6 relative.
TEST(FitNairnMPM, HeadCopperRecoversJohnsonCook) {
  mgd::FitSpec spec = mgd::loadFitSpec(kSrc + "/examples/fit/copper_nairnmpm_head.fit");
  spec.jobs = 2;
  const mgd::FitResult r = mgd::runFit(spec);
  ASSERT_TRUE(r.converged) << r.message;
  std::printf("%s", mgd::renderFitReport(spec, r).c_str());
  EXPECT_EQ(r.jacobianUsed, mgd::JacobianSource::FiniteDifference);
  const double truth[3] = {90.0, 292.0, 0.31};
  for (int j = 0; j < 3; ++j) {
    std::printf("%s: fitted - truth = %.3g (%.2f standard errors, %.2g relative)\n", spec.params[j].name.c_str(),
                r.values[j] - truth[j], (r.values[j] - truth[j]) / r.stdErrors[j], (r.values[j] - truth[j]) / truth[j]);
    EXPECT_LE(std::abs(r.values[j] - truth[j]), 3 * r.stdErrors[j]) << spec.params[j].name;
    EXPECT_LE(std::abs(r.values[j] - truth[j]), 2e-6 * truth[j]) << spec.params[j].name;
  }
}

// ---------------------------------------------------------------- the two Jacobian sources
// The same fit with finite-difference (forward and central) and with sensitivity Jacobians must reach the same
// optimum and report the same standard errors.
// The second case reads x = F22 in uniaxial stress, a state column that moves with the parameters: the
// sensitivity path's chain rule dr/dp = dy/dp - (dy/dx)(dx/dp) against the finite differences'
// re-interpolation.
void compareJacobianSources(const std::string& fitFile) {
  mgd::FitSpec spec = mgd::loadFitSpec(fitFile);
  spec.jobs = 2;
  spec.jacobian = mgd::JacobianSource::Sensitivity;
  const mgd::FitResult se = mgd::runFit(spec);
  spec.jacobian = mgd::JacobianSource::FiniteDifference;
  const mgd::FitResult fwd = mgd::runFit(spec);
  spec.jacobian = mgd::JacobianSource::CentralDifference;
  const mgd::FitResult central = mgd::runFit(spec);
  EXPECT_EQ(se.jacobianUsed, mgd::JacobianSource::Sensitivity);
  EXPECT_EQ(central.jacobianUsed, mgd::JacobianSource::CentralDifference);
  for (const mgd::FitResult* r : {&fwd, &central}) {
    const mgd::FitResult& fd = *r;
    ASSERT_TRUE(fd.converged && se.converged) << fd.message << " / " << se.message;
    for (std::size_t j = 0; j < fd.values.size(); ++j) {
      std::printf("%s: %s %.12g +- %.6g, sensitivity %.12g +- %.6g\n", spec.params[j].name.c_str(),
                  mgd::jacobianSourceName(fd.jacobianUsed).c_str(), fd.values[j], fd.stdErrors[j], se.values[j],
                  se.stdErrors[j]);
      EXPECT_NEAR(se.values[j], fd.values[j], 1e-6 * std::abs(fd.values[j]) + 0.1 * fd.stdErrors[j]);
      // The Jacobian's part of the standard error, sqrt(diag (J^T J)^-1) = stdError / s: s itself is the
      // residual's rms, and where the data are the model's own converged run (the first case) the residual is
      // integration noise, whose rms differs by ~1 % between two optima 1e-11 apart.
      EXPECT_NEAR(se.stdErrors[j] / std::sqrt(se.s2), fd.stdErrors[j] / std::sqrt(fd.s2),
                  1e-3 * fd.stdErrors[j] / std::sqrt(fd.s2));
    }
  }
}

TEST(FitJacobian, SensitivityEqualsFiniteDifferencesOnTime) {
  compareJacobianSources(kSrc + "/examples/fit/copper_jc_converged.fit");
}

/// A fit reading x = F22 in uniaxial stress (a state column that moves with the parameters), sxx with noise.
std::string stateColumnFit() {
  const std::string dir = scratch("jacobian_state_x");
  std::string text = mgd::readTextFile(kSrc + "/paths/pmma_nonlinear2_uniaxial_stress_1e3.path");
  text.replace(text.find("Output rows 201"), 15, "Output rows 41");
  writeText(dir + "/stress.path", text);
  const auto rep = mgd::runScene(mgd::loadScene(dir + "/stress.path"), mgd::RunOptions{});
  EXPECT_TRUE(rep.result.ok);
  Gaussian g(7);
  std::string csv = "F22,sxx_MPa\n";
  char b[96];
  // F22 grows from 1 (uniaxial compression); the last rows are left out, so the data stay inside the F22 range
  // of runs at other parameter values
  for (std::size_t i = 1; i + 4 < rep.result.rows.size(); ++i) {
    const auto& st = rep.result.rows[i].state;
    std::snprintf(b, sizeof b, "%.17g,%.17g\n", st.F(1, 1), st.sigma()(0, 0) * 1e-6 + 0.2 * g());
    csv += b;
  }
  writeText(dir + "/data.csv", csv);
  writeText(dir + "/state_x.fit", "Parameter yield 50 5:200\nParameter G 1200 200:5000\n"
                                  "Dataset curve stress.path data.csv x=F22 y=sxx_MPa\n");
  return dir + "/state_x.fit";
}

TEST(FitJacobian, SensitivityEqualsFiniteDifferencesOnAStateColumn) { compareJacobianSources(stateColumnFit()); }

// The fit's economies with sensitivity Jacobians (forward differences; steering Jacobians from runs at a looser
// tolerance, the final one at the fit's) against every Jacobian from the run at the fit's tolerance with central
// differences: the same optimum, and the reported standard errors (README "Fitting": the ones the economies must
// not change) to 1e-4 relative.  Noisy data, so the residual is not integration noise: PMMA's curve (0.5 MPa)
// and the uniaxial-stress fit above (stress control, x a state column).
void compareEconomies(mgd::FitSpec spec) {
  spec.jobs = 2;
  spec.economicalJacobians = true;
  const mgd::FitResult economical = mgd::runFit(spec);
  spec.economicalJacobians = false;
  const mgd::FitResult controlled = mgd::runFit(spec);
  ASSERT_TRUE(economical.converged && controlled.converged) << economical.message << " / " << controlled.message;
  EXPECT_EQ(economical.jacobianUsed, mgd::JacobianSource::Sensitivity);
  for (std::size_t j = 0; j < spec.params.size(); ++j) {
    std::printf("%s: economical %.12g +- %.8g, controlled %.12g +- %.8g\n", spec.params[j].name.c_str(),
                economical.values[j], economical.stdErrors[j], controlled.values[j], controlled.stdErrors[j]);
    EXPECT_NEAR(economical.values[j], controlled.values[j], 1e-3 * controlled.stdErrors[j]);
    EXPECT_NEAR(economical.stdErrors[j], controlled.stdErrors[j], 1e-4 * controlled.stdErrors[j]);
  }
}

TEST(FitJacobian, EconomiesKeepTheStandardErrors) {
  mgd::FitSpec spec;
  fitSynthetic(syntheticTruth(), 3, &spec);
  compareEconomies(spec);
  compareEconomies(mgd::loadFitSpec(stateColumnFit()));
}

}  // namespace
