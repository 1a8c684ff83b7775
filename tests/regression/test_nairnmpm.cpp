// nairnCompat against NairnMPM's own 2015 code (commit 262e8c33, hypoelastic MGSCGLMaterial): the
// single-point histories of reference/nairnmpm (README there) for seed copper (JohnsonCook) and PMMA
// (Linear), uniaxial strain F11 = 1 - 1000 t, adiabatic, 298 K, dt = 1e-8 s.
//
// Measure: for each of p, seq, T, alpha, max over all archived rows of |ours - 2015| divided by the
// 2015 column's range (max - min over the run). p, seq and alpha start at 0, so the range is their
// largest value (for alpha its final value); T starts at 298 K, so its range is the temperature rise:
// dividing by |T| instead would hide a difference 5x behind the 298 K offset. Rows are matched by
// time: the 2015 archive's t = step * dt, and our run uses the same dt and writes every step.
//
// NairnMPM2015Data.* check, from the 2015 archive alone, the three things nairnCompat reproduces
// beyond tests/data/README.md N2.2 (src/material/mgeos.cpp, compat branch), so the explanation of each former
// difference is tested, not asserted.
//
// NairnMPMHead.* compare HEMGEOSMaterial with NairnMPM HEAD (7f47b022, hyperelastic HEMGEOSMaterial) on
// the same path: nairnCompat at every row, and the default consistent update with a test of the
// explanation of each column that differs by more than 1e-3 (see the comments there).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "mgd/run/driver.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/io/scene.hpp"
#include "mgd/material/mgeos.hpp"

namespace {

const std::string kSrc = MGD_SOURCE_DIR;

struct Archive {
  mgd::CsvTable t;
  double at(std::size_t row, const char* col) const {
    const int c = t.columnIndex(col);
    EXPECT_GE(c, 0) << col;
    return c < 0 ? NAN : t.rows[row][static_cast<std::size_t>(c)];
  }
};

Archive loadLegacy(const std::string& material) {
  const std::string f = kSrc + "/reference/nairnmpm/nairnmpm_legacy_262e8c33_" + material +
                        "_uniaxial_strain_dt1e-8.csv";
  return {mgd::parseCsv(mgd::readTextFile(f), f, true)};
}

void replaceOnce(std::string& s, const std::string& from, const std::string& to) {
  const auto k = s.find(from);
  ASSERT_NE(k, std::string::npos) << from;
  s.replace(k, from.size(), to);
}

/// The shipped path with nairnCompat 1, run to the 2015 archive's last row (step 10001: its MaxTime
/// is 0.1000005 ms) at its step, 1e-8 s, writing every step.
mgd::Scene compatScene(const std::string& material) {
  std::string text = mgd::readTextFile(kSrc + "/paths/" + material + "_uniaxial_strain_1e3.path");
  replaceOnce(text, "\nDone", "\n  nairnCompat 1\nDone");
  replaceOnce(text, "Output rows 201", "Output every");
  replaceOnce(text, "Ramp 1e-4 F11 0.9", "Ramp 1.0001e-4 F11 0.89999");
  return mgd::parseScene(text, material + " (nairnCompat, 10001 steps)");
}

struct Agreement {
  double p = 0, seq = 0, T = 0, alpha = 0;      // max |diff| / range
  double Thalf = 0;                             // T compared half a step earlier (see below)
  double pFinal = 0, seqFinal = 0, TFinal = 0, alphaFinal = 0;  // at the last row, / |2015 value|
  std::size_t rows = 0;
};

Agreement compare(const std::string& material) {
  Agreement a;
  const Archive leg = loadLegacy(material);
  mgd::RunOptions opt;
  opt.integrator = "incremental";
  opt.steps = 10001;
  const auto rep = mgd::runScene(compatScene(material), opt);
  EXPECT_TRUE(rep.result.ok) << rep.result.failure;
  const auto& rows = rep.result.rows;
  EXPECT_EQ(rows.size(), 10002u);
  if (rows.size() != 10002u) return a;
  const char* cols[4] = {"p_MPa", "seq_MPa", "T_K", "alpha"};
  double lo[4], hi[4];
  std::fill(lo, lo + 4, 1e300);
  std::fill(hi, hi + 4, -1e300);
  for (std::size_t r = 0; r < leg.t.rows.size(); ++r)
    for (int c = 0; c < 4; ++c) {
      lo[c] = std::min(lo[c], leg.at(r, cols[c]));
      hi[c] = std::max(hi[c], leg.at(r, cols[c]));
    }
  auto ours = [](const mgd::PointState& s, int c) {
    switch (c) {
      case 0: return s.p * 1e-6;
      case 1: return mgd::vonMises(s.s) * 1e-6;
      case 2: return s.T;
      default: return s.alpha;
    }
  };
  double* worst[4] = {&a.p, &a.seq, &a.T, &a.alpha};
  double* last[4] = {&a.pFinal, &a.seqFinal, &a.TFinal, &a.alphaFinal};
  for (std::size_t r = 0; r < leg.t.rows.size(); ++r) {
    const double step = leg.at(r, "step");
    const auto k = static_cast<std::size_t>(std::lround(step));
    EXPECT_LT(k, rows.size());
    if (k >= rows.size()) continue;
    const mgd::PointState& s = rows[k].state;
    EXPECT_NEAR(s.t, leg.at(r, "t_s"), 1e-15);
    EXPECT_NEAR(s.F(0, 0), leg.at(r, "F11"), 1e-9);  // the 2015 F11 = x_p/x_p0
    for (int c = 0; c < 4; ++c) {
      const double d = std::abs(ours(s, c) - leg.at(r, cols[c]));
      *worst[c] = std::max(*worst[c], d / (hi[c] - lo[c]));
      if (r + 1 == leg.t.rows.size()) *last[c] = d / std::abs(leg.at(r, cols[c]));
    }
    // The 2015 code runs USAVG (MPMMethod 2): two half-step strain updates per step, and the heat of
    // the second one enters T in the next step's particle update, so its archived T lags by half a
    // step. nairnCompat (usavg) reproduces that lag; our T half a step earlier (mean of steps k-1 and
    // k) is therefore further from the archive than our T itself:
    if (k > 0) {
      const double Thalf = 0.5 * (rows[k - 1].state.T + s.T);
      a.Thalf = std::max(a.Thalf, std::abs(Thalf - leg.at(r, "T_K")) / (hi[2] - lo[2]));
    }
    ++a.rows;
  }
  return a;
}

void report(const std::string& name, const Agreement& a) {
  std::printf("nairnCompat vs NairnMPM 262e8c33, %s, %zu rows: max |diff|/range  p %.1e  seq %.1e  T %.1e "
              "(half a step earlier %.1e)  alpha %.1e;  last row |diff|/|value|  p %.1e  seq %.1e  T %.1e  "
              "alpha %.1e\n",
              name.c_str(), a.rows, a.p, a.seq, a.T, a.Thalf, a.alpha, a.pFinal, a.seqFinal, a.TFinal,
              a.alphaFinal);
}

/// Every archived row within 1e-3 on p, seq, T and alpha (NairnMPM2015Algorithm.* in
/// test_nairnmpm2015.cpp holds every column to 1e-4); the archive's half-step T lag is reproduced (our T
/// half a step earlier is further from it).
void expectEveryRowWithin1e3(const std::string& material, const std::string& name) {
  const Agreement a = compare(material);
  report(name, a);
  EXPECT_EQ(a.rows, 201u);
  EXPECT_LE(a.p, 1e-3);
  EXPECT_LE(a.seq, 1e-3);
  EXPECT_LE(a.T, 1e-3);
  EXPECT_LE(a.alpha, 1e-3);
  EXPECT_LT(a.T, a.Thalf);
}

TEST(NairnMPM2015, CopperJohnsonCookEveryRowWithin1e3) { expectEveryRowWithin1e3("copper", "copper (JohnsonCook)"); }

TEST(NairnMPM2015, PmmaLinearEveryRowWithin1e3) { expectEveryRowWithin1e3("pmma", "PMMA (Linear)"); }

// 1. The 2015 code's F is I + (elastic strain): its archived stress is its stored tau'/rho0 times
// rho0/J with J = det(I + eps_e) (tau'_xx = 2G (2/3)(exx - eyy) there), not the J of the motion
// x_p/x_p0, and its archived p is the MG pressure at that J with e = its work. With the motion's J the
// EOS misses its p by more than 1e-3 of the range (copper 1.6e-3 at the end, PMMA 1.4e-2).
TEST(NairnMPM2015Data, ItsJIsTheDeterminantOfIPlusElasticStrain) {
  struct M {
    const char* name;
    double rho0, C0, S1, gamma0, G;
  };
  for (const M m : {M{"copper", 8960, 3933, 1.5, 1.99, 48000e6}, M{"pmma", 1180, 2300, 1.82, 1.82, 1075e6}}) {
    const Archive leg = loadLegacy(m.name);
    auto pMG = [&](double J, double e) {
      const double x = 1 - J;
      return m.rho0 * (m.C0 * m.C0 * x * (1 - m.gamma0 * x / 2) / std::pow(1 - m.S1 * x, 2) + m.gamma0 * e) * 1e-6;
    };
    const std::size_t n = leg.t.rows.size();
    const double pRange = leg.at(n - 1, "p_MPa");
    double worstRatio = 0, worstPelastic = 0, worstPmotion = 0, maxJgap = 0;
    for (std::size_t r = 1; r < n; ++r) {
      const double exx = leg.at(r, "exx"), eyy = leg.at(r, "eyy"), ezz = leg.at(r, "ezz");
      const double Je = (1 + exx) * (1 + eyy) * (1 + ezz), Jx = leg.at(r, "F11");
      const double tauXX = 2 * m.G * (2.0 / 3.0) * (exx - eyy) * 1e-6;
      const double sXX = leg.at(r, "sxx_MPa") + leg.at(r, "p_MPa");
      worstRatio = std::max(worstRatio, std::abs(tauXX / sXX / Je - 1));
      // e of the step's start: the archived work less half this row's work increment is within it.
      const double e = leg.at(r, "work_J_per_kg"), p = leg.at(r, "p_MPa");
      worstPelastic = std::max(worstPelastic, std::abs(pMG(Je, e) - p) / pRange);
      worstPmotion = std::max(worstPmotion, std::abs(pMG(Jx, e) - p) / pRange);
      maxJgap = std::max(maxJgap, std::abs(Je - Jx));
    }
    std::printf("%s: 2015 archive tau'/s vs det(I+eps_e) %.1e; EOS at det(I+eps_e) misses p by %.1e, at "
                "x_p/x_p0 by %.1e of the range; max |det(I+eps_e) - x_p/x_p0| %.1e\n",
                m.name, worstRatio, worstPelastic, worstPmotion, maxJgap);
    EXPECT_LT(worstRatio, 1e-9);
    EXPECT_LT(worstPelastic, 1e-4);
    EXPECT_GT(worstPmotion, 1e-3);
    EXPECT_GT(maxJgap, 1e-4);
  }
}

// 2. Its plastic strain is sum(lambda n) with alpha = -pexx (uniaxial strain: n_xx = -sqrt(2/3)),
// and its strains add up to more compression than the motion: exx + pexx = sum of Delta F_xx is
// F_xx of an F built with the elastic strain only, drifting from x_p/x_p0 - 1 by about the integral
// of alpha dF11 (copper -3.4e-3 at the end).
TEST(NairnMPM2015Data, ItsStrainIncrementsFollowTheElasticOnlyF) {
  const Archive leg = loadLegacy("copper");
  const std::size_t n = leg.t.rows.size();
  double intAlpha = 0, worstAlpha = 0;
  for (std::size_t r = 1; r < n; ++r) {
    worstAlpha = std::max(worstAlpha, std::abs(leg.at(r, "alpha") + leg.at(r, "pexx")));
    intAlpha += 0.5 * (leg.at(r, "alpha") + leg.at(r - 1, "alpha")) * (leg.at(r, "F11") - leg.at(r - 1, "F11"));
  }
  const double drift = leg.at(n - 1, "exx") + leg.at(n - 1, "pexx") - (leg.at(n - 1, "F11") - 1);
  std::printf("copper 2015 archive: |alpha + pexx| <= %.1e; (exx + pexx) - (F11 - 1) = %.3e, integral of alpha "
              "dF11 = %.3e\n",
              worstAlpha, drift, intAlpha);
  EXPECT_LT(worstAlpha, 1e-15);
  EXPECT_NEAR(drift, intAlpha, 0.05 * std::abs(intAlpha));
  EXPECT_LT(drift, -3e-3);
}

// 3. Its Johnson-Cook return map does not converge: the stress stays above the flow stress at the
// archived plastic rate. tau_eq = J seq (J = det(I + eps_e)) against K(alpha, d alpha/dt, T) with the
// rate between archived rows: about 1.5 % above all along (the rate the stress implies is about twice
// the real one). Its safe Newton moves a bracket end to the new iterate by the sign of g at the old one
// (tests/data/README.md N3.1), so after a Newton step that stops short of the root the bisections close in on that
// iterate; nairnCompat does the same (nairnLambda in src/material/mgeos.cpp). PMMA's Linear law has a
// closed form there, and its tau_eq equals yield + Ep alpha.
TEST(NairnMPM2015Data, ItsJohnsonCookStressIsAboveTheFlowStressAtItsRate) {
  const mgd::Scene scene = compatScene("copper");
  const mgd::MGEOSModel model(scene.material(), 298.0);
  const Archive leg = loadLegacy("copper");
  double lo = 1e300, hi = 0;
  for (std::size_t r = 40; r < leg.t.rows.size(); ++r) {  // from step 2000, well past the yield knee
    const double Je = (1 + leg.at(r, "exx")) * (1 + leg.at(r, "eyy")) * (1 + leg.at(r, "ezz"));
    const double tau = leg.at(r, "seq_MPa") * 1e6 * Je;
    const double rate = (leg.at(r, "alpha") - leg.at(r - 1, "alpha")) / (leg.at(r, "t_s") - leg.at(r - 1, "t_s"));
    const mgd::FlowArgs a{leg.at(r, "alpha"), rate, leg.at(r, "T_K"), leg.at(r, "p_MPa") * 1e6, Je};
    const double excess = tau / mgd::flowStress(model.hardening(), a) - 1;
    lo = std::min(lo, excess);
    hi = std::max(hi, excess);
  }
  std::printf("copper 2015 archive: tau_eq / K(alpha, rate, T) - 1 in [%.4f, %.4f]\n", lo, hi);
  EXPECT_GT(lo, 0.010);
  EXPECT_LT(hi, 0.020);

  const Archive pm = loadLegacy("pmma");
  double worst = 0;
  for (std::size_t r = 60; r < pm.t.rows.size(); ++r) {  // plastic from step ~1860
    const double Je = (1 + pm.at(r, "exx")) * (1 + pm.at(r, "eyy")) * (1 + pm.at(r, "ezz"));
    const double tau = pm.at(r, "seq_MPa") * Je;
    worst = std::max(worst, std::abs(tau / (40 + 1500 * pm.at(r, "alpha")) - 1));
  }
  std::printf("PMMA 2015 archive: |tau_eq / (yield + Ep alpha) - 1| <= %.1e\n", worst);
  EXPECT_LT(worst, 1e-6);
}

// ---------------------------------------------------------------------------------------------------
// HEMGEOSMaterial against NairnMPM HEAD (commit 7f47b022, hyperelastic HEMGEOSMaterial): the same
// path, reference/nairnmpm/nairnmpm_head_*_uniaxial_strain_dt1e-8.csv. Same measure as above. The HEAD
// archive rows are at steps 0, 50, 100, 151, ..., 9951, 10000 (its `step` column); our run uses its
// dt = 1e-8 s over 1e-4 s and writes every step.

Archive loadHead(const std::string& material, const std::string& dt = "1e-8") {
  const std::string f =
      kSrc + "/reference/nairnmpm/nairnmpm_head_" + material + "_uniaxial_strain_dt" + dt + ".csv";
  return {mgd::parseCsv(mgd::readTextFile(f), f, true)};
}

/// The shipped path as HEMGEOSMaterial (nairnCompat 1, or the default consistent update), every step
/// written.
mgd::Scene headScene(const std::string& material, bool compat) {
  std::string text = mgd::readTextFile(kSrc + "/paths/" + material + "_uniaxial_strain_1e3.path");
  replaceOnce(text, "\"MGEOSMaterial\"", "\"HEMGEOSMaterial\"");
  if (compat) replaceOnce(text, "\nDone", "\n  nairnCompat 1\nDone");
  replaceOnce(text, "Output rows 201", "Output every");
  return mgd::parseScene(text, material + (compat ? " (HEMGEOS nairnCompat)" : " (HEMGEOS)"));
}

/// That scene run incrementally at HEAD's dt = 1e-8 s: 10 000 steps to F11 = 0.9.
std::vector<mgd::PointState> runHead(const std::string& material, bool compat) {
  mgd::RunOptions opt;
  opt.integrator = "incremental";
  opt.steps = 10000;
  const auto rep = mgd::runScene(headScene(material, compat), opt);
  EXPECT_TRUE(rep.result.ok) << rep.result.failure;
  std::vector<mgd::PointState> out;
  for (const auto& r : rep.result.rows) out.push_back(r.state);
  EXPECT_EQ(out.size(), 10001u);
  return out;
}

const char* const kCols[4] = {"p_MPa", "seq_MPa", "T_K", "alpha"};

double column(const mgd::PointState& s, int c) {
  switch (c) {
    case 0: return s.p * 1e-6;
    case 1: return mgd::vonMises(s.s) * 1e-6;
    case 2: return s.T;
    default: return s.alpha;
  }
}

/// Column c of our run at the fractional step x (linear between the two steps around it).
double columnAt(const std::vector<mgd::PointState>& run, double x, int c) {
  x = std::clamp(x, 0.0, static_cast<double>(run.size() - 1));
  const auto k = std::min(static_cast<std::size_t>(x), run.size() - 2);
  const double w = x - static_cast<double>(k);
  return (1 - w) * column(run[k], c) + w * column(run[k + 1], c);
}

/// Per column range of a reference archive (max - min over its rows).
std::array<double, 4> ranges(const Archive& ref) {
  std::array<double, 4> lo, hi, r;
  lo.fill(1e300);
  hi.fill(-1e300);
  for (std::size_t i = 0; i < ref.t.rows.size(); ++i)
    for (int c = 0; c < 4; ++c) {
      lo[c] = std::min(lo[c], ref.at(i, kCols[c]));
      hi[c] = std::max(hi[c], ref.at(i, kCols[c]));
    }
  for (int c = 0; c < 4; ++c) r[c] = hi[c] - lo[c];
  return r;
}

/// Fractional step of our run (dt = 1e-8 s) at a HEAD row: its time t_s / dt (the archive's step number
/// at dt = 1e-8 s), or (byF11) where our F11 equals the row's archived F11 = 1 + exx.
double matchStep(const std::vector<mgd::PointState>& run, const Archive& ref, std::size_t row, bool byF11) {
  const double k = ref.at(row, "t_s") / 1e-8;
  const auto i = static_cast<std::size_t>(std::lround(k));
  if (!byF11 || i < 1) return k;
  const double F = ref.at(row, "F11"), Fi = run[i].F(0, 0), Fprev = run[i - 1].F(0, 0);
  return static_cast<double>(i) - (F - Fi) / (Fprev - Fi);  // our F11 is linear in the step
}

struct HeadAgreement {
  std::array<double, 4> byStep{}, byF11{};  // max over rows |ours - HEAD| / HEAD range
  std::array<double, 4> last{};             // last row, |ours - HEAD| / |HEAD|, matched by F11
  double TlagF11 = 0;   // T matched by F11 and taken one step earlier (HEAD's archived T lags a step)
  double maxF11lag = 0; // max |HEAD F11 - ours| at the same time
  std::size_t rows = 0;
};

HeadAgreement compareHead(const std::vector<mgd::PointState>& run, const Archive& ref) {
  HeadAgreement a;
  const auto range = ranges(ref);
  for (std::size_t r = 0; r < ref.t.rows.size(); ++r) {
    const double x = matchStep(run, ref, r, false), xF = matchStep(run, ref, r, true);
    EXPECT_LE(x, static_cast<double>(run.size() - 1));
    a.maxF11lag = std::max(a.maxF11lag, std::abs(ref.at(r, "F11") - (1 - 1e-5 * x)));
    for (int c = 0; c < 4; ++c) {
      const double h = ref.at(r, kCols[c]);
      a.byStep[c] = std::max(a.byStep[c], std::abs(columnAt(run, x, c) - h) / range[c]);
      a.byF11[c] = std::max(a.byF11[c], std::abs(columnAt(run, xF, c) - h) / range[c]);
      if (r + 1 == ref.t.rows.size()) a.last[c] = std::abs(columnAt(run, xF, c) - h) / std::abs(h);
    }
    a.TlagF11 = std::max(a.TlagF11, std::abs(columnAt(run, xF - 1, 2) - ref.at(r, "T_K")) / range[2]);
    ++a.rows;
  }
  return a;
}

void reportHead(const std::string& what, const HeadAgreement& a) {
  std::printf("%s, %zu rows, max |diff|/range (T: of the rise):\n"
              "  | rows matched by | p       | seq     | T       | alpha   |\n"
              "  | step            | %.1e | %.1e | %.1e | %.1e |\n"
              "  | F11             | %.1e | %.1e | %.1e | %.1e |\n"
              "  F11-matched T one step earlier %.1e; last row |diff|/|HEAD| (by F11): p %.1e  seq %.1e  T %.1e  "
              "alpha %.1e; max |F11_HEAD - F11_ours| at the same step %.1e\n",
              what.c_str(), a.rows, a.byStep[0], a.byStep[1], a.byStep[2], a.byStep[3], a.byF11[0], a.byF11[1],
              a.byF11[2], a.byF11[3], a.TlagF11, a.last[0], a.last[1], a.last[2], a.last[3], a.maxF11lag);
}

// Rows by step or by F11: HEAD's F lags the imposed one (first-order series of its F update, README of
// reference/nairnmpm), by 5e-7 at the end, i.e. 0.05 of a step. Its stress, J and plastic strain are
// functions of its own F, so the row is the state at its archived F11: matching by F11 takes p, seq and
// alpha from ~5e-6 down to <= 5e-7 (copper alpha 5e-10). T is not changed by it: HEAD adds a step's
// adiabatic temperature rise in the particle update after that step's archive (tests/data/README.md N4.3,
// IncrementHeatEnergy), so its archived T is one step behind; with that lag T agrees to < 1e-8.
void compatWithin1e3(const std::string& material) {
  const Archive ref = loadHead(material);
  const HeadAgreement a = compareHead(runHead(material, true), ref);
  reportHead("HEMGEOS nairnCompat vs NairnMPM HEAD 7f47b022, " + material, a);
  EXPECT_EQ(a.rows, 201u);
  for (int c = 0; c < 4; ++c) {
    EXPECT_LE(a.byStep[c], 1e-3) << kCols[c];
    EXPECT_LE(a.byF11[c], 1e-3) << kCols[c];
  }
  EXPECT_LT(a.byF11[0], 0.2 * a.byStep[0]);  // p: the row is the state at HEAD's F11
  EXPECT_LT(a.byF11[3], 0.2 * a.byStep[3]);  // alpha
  EXPECT_LT(a.TlagF11, 1e-7);                // T: the archive's one-step lag
}

TEST(NairnMPMHead, CopperCompatEveryRowWithin1e3) { compatWithin1e3("copper"); }
TEST(NairnMPMHead, PmmaCompatEveryRowWithin1e3) { compatWithin1e3("pmma"); }

// The default (consistent) HEMGEOS update against HEAD. p agrees within 1e-3; alpha, seq and T do not,
// and each is explained below (rows matched by F11, T one step earlier, as in the compat test).
//
// (a) alpha: the J^(5/3) of tests/data/README.md N7.3 and the Kirchhoff-level mu_bar of N4.3 step 8. In seq form (on
// the Cauchy level, Gc = mu_bar/J = G tr(Be_bar)/(3J) the Cauchy shear modulus, Delta the elastic
// trial increment of a step, Y the flow stress, H = dY/dalpha):
//   consistent: seq_{n+1} = seq_n + Delta - 3 Gc dalpha = Y_{n+1}, so in steady flow
//               dalpha (3 Gc + H) = Delta - (the part of Y_{n+1} - Y_n not due to alpha).
//   HEAD: the return uses mu_bar = J Gc, so the written stress is trial - 3 J Gc dalpha' = Y_{n+1}, but
//         the kept Be relaxes by 3 J Gc dalpha' / J^(5/3) = 3 Gc J^(-2/3) dalpha' on the Cauchy level:
//         the kept state is Y_{n+1} - 3 Gc dalpha' (J^(-2/3) - J) below the surface, and the next trial
//         starts from it. With dalpha'_n = dalpha'_{n+1}:  dalpha' (3 Gc J^(-2/3) + H) = the same right side.
//   So dalpha_HEAD / dalpha_consistent = (3 Gc + H) / (3 Gc J^(-2/3) + H), which is J^(2/3) when
//   H << 3 Gc (copper: H ~ 0.6 GPa, 3 Gc ~ 160 GPa) but not for PMMA (H = 1.5 GPa, 3 Gc = 3.6 GPa).
//   Tested: this factor, with Gc and H of our run, integrated over our steps, reproduces HEAD's alpha.
// (b) seq: copper's JC return stops short of its root in HEAD as in 2015 (nairnLambda in mgeos.cpp):
//   HEAD's seq is above K(its alpha, rate, T) (rate = d alpha/dt between its rows) by 1.0-1.6 % from
//   step 251 on (before it, at the knee, alpha < 4e-4 and the rate between rows is undefined), the 2015 band [1 %, 2 %] of NairnMPM2015Data.ItsJohnsonCookStressIsAboveTheFlowStressAtItsRate,
//   and our nairnCompat run shows the same offset. Our converged seq is K at our state; with the
//   weighted alpha of (a), its rate, and HEAD's offset, K reproduces HEAD's seq. PMMA (Linear, closed
//   form in both) has no offset: seq = 40 + 1500 alpha MPa in HEAD and ours, so its seq difference is
//   1500 MPa times the alpha difference of (a).
// (c) T: the dissipation. Ours is J K(0) dalpha/rho0 (SPEC §3.3); HEAD's is lambda (s_stored:n) -
//   dalpha [K(alpha_1) - K(0)] (tests/data/README.md N4.3, N7.7), archived as plastic_energy. T obeys dT = -gamma0 T dJ
//   + dphi/Cv in both, so heat dphi added at J' is worth exp(-gamma0 (J - J')) dphi/Cv at J. Adding
//   that integral of (phi_HEAD - phi_ours) to our T gives HEAD's T; the HEAD archive itself follows its
//   dissipation formula (checked from its own columns).
// The time step is not needed: HEAD's dt = 1e-8 and 2.5e-9 final states differ by ~2e-5 (README there).
struct Explained {
  double alphaUnweighted = 0, alphaJ23 = 0, alphaFactor = 0;  // max |. - alpha_HEAD| / alpha range
  double offsetLo = 1e300, offsetHi = -1e300;  // HEAD seq / K(its alpha, rate, T) - 1 (rows from step 251)
  double offsetCompat = 0;  // max |HEAD offset - our nairnCompat run's offset|
  double seqPredicted = 0;  // max |K(weighted alpha, weighted rate, our T) (1 + HEAD offset) - seq_HEAD| / range
  double seqKnee = 0;       // max |seq_ours - seq_HEAD| / range over steps 50-201 (not explained by a test)
  double seqLinear = 0;     // max |seq_HEAD - (40 + 1500 alpha_HEAD)| / range (PMMA)
  double seqByAlpha = 0;    // max |(seq_ours - seq_HEAD) - 1500 MPa (alpha_ours - alpha_HEAD)| / range (PMMA)
  double Traw = 0, Tcorrected = 0;  // max |T_ours (+ the dissipation difference) - T_HEAD| / rise
  double phiFormula = 0;            // max |HEAD's dissipation formula on its columns - its phi| / final phi
  double phiOurs = 0, phiHead = 0;  // final dissipation, J/kg
};

Explained explain(const std::string& material, const std::vector<mgd::PointState>& run) {
  Explained e;
  const Archive ref = loadHead(material);
  const auto compat = runHead(material, true);
  const mgd::Scene scene = headScene(material, false), cscene = headScene(material, true);
  const mgd::MGEOSModel model(scene.material(), 298.0), cmodel(cscene.material(), 298.0);
  const auto& law = model.hardening();
  const auto& claw = cmodel.hardening();  // HEAD's JC (rate floor 0.5; no difference once plastic)
  const double G = scene.material().G, Cv = scene.material().Cv, gamma0 = scene.material().eos.gamma0;
  const double rho0 = scene.material().eos.rho0;
  const auto range = ranges(ref);
  const std::size_t n = run.size(), rows = ref.t.rows.size();
  auto at = [&](const std::vector<double>& v, double x) {
    x = std::max(x, 0.0);
    const auto k = std::min(static_cast<std::size_t>(x), n - 2);
    const double w = x - static_cast<double>(k);
    return (1 - w) * v[k] + w * v[k + 1];
  };

  // (a) alpha_HEAD against our alpha weighted step by step.
  std::vector<double> W(n, 0.0), WF(n, 0.0), phi(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    const double J = run[k].J(), J23 = std::cbrt(J * J), da = run[k].alpha - run[k - 1].alpha;
    const double Gc = G * run[k].Be.trace() / 3.0 / J;
    const double H = mgd::flowSlopes(law, {run[k].alpha, run[k].alphaRate, run[k - 1].T, run[k].p, J}).dAlpha;
    W[k] = W[k - 1] + J23 * da;
    WF[k] = WF[k - 1] + (std::isfinite(H) ? da * (3 * Gc + H) / (3 * Gc / J23 + H) : da);  // H(0) = inf for JC
    phi[k] = run[k].phi;
  }
  for (std::size_t r = 1; r < rows; ++r) {
    const double x = matchStep(run, ref, r, true), ah = ref.at(r, "alpha");
    e.alphaUnweighted = std::max(e.alphaUnweighted, std::abs(columnAt(run, x, 3) - ah) / range[3]);
    e.alphaJ23 = std::max(e.alphaJ23, std::abs(at(W, x) - ah) / range[3]);
    e.alphaFactor = std::max(e.alphaFactor, std::abs(at(WF, x) - ah) / range[3]);
  }

  // (b) seq: HEAD's offset above its flow stress, the same offset in our nairnCompat run, and HEAD's seq
  // predicted from our default run.
  for (std::size_t r = 1; r < 5; ++r) {  // steps 50-201: the knee, alpha < 4e-4
    const double x = matchStep(run, ref, r, true);
    e.seqKnee = std::max(e.seqKnee, std::abs(columnAt(run, x, 1) - ref.at(r, "seq_MPa")) / range[1]);
  }
  for (std::size_t r = 5; r < rows; ++r) {  // from step 251 (alpha 7e-4), where d alpha/dt between rows is defined
    if (!(ref.at(r - 1, "alpha") > 0)) continue;  // PMMA: elastic up to step ~1800
    const double x = matchStep(run, ref, r, true);
    const auto k = static_cast<std::size_t>(std::lround(x));
    const double rate = (ref.at(r, "alpha") - ref.at(r - 1, "alpha")) / (ref.at(r, "t_s") - ref.at(r - 1, "t_s"));
    const mgd::FlowArgs ah{ref.at(r, "alpha"), rate, ref.at(r, "T_K"), ref.at(r, "p_MPa") * 1e6, ref.at(r, "F11")};
    const double seqh = ref.at(r, "seq_MPa"), off = seqh / (mgd::flowStress(claw, ah) * 1e-6) - 1;
    e.offsetLo = std::min(e.offsetLo, off);
    e.offsetHi = std::max(e.offsetHi, off);
    const mgd::PointState& c = compat[k];
    const mgd::FlowArgs ac{c.alpha, c.alphaRate, compat[k - 1].T, c.p, c.J()};
    e.offsetCompat = std::max(e.offsetCompat, std::abs(mgd::vonMises(c.s) / mgd::flowStress(claw, ac) - 1 - off));
    const double J = run[k].J(), ratio = (WF[k] - WF[k - 1]) / (run[k].alpha - run[k - 1].alpha);
    const mgd::FlowArgs ap{at(WF, x), run[k].alphaRate * ratio, run[k - 1].T, run[k].p, J};
    e.seqPredicted = std::max(e.seqPredicted, std::abs(mgd::flowStress(law, ap) * 1e-6 * (1 + off) - seqh) / range[1]);
  }
  for (std::size_t r = 0; r < rows && material == "pmma"; ++r) {
    const double ah = ref.at(r, "alpha"), seqh = ref.at(r, "seq_MPa"), x = matchStep(run, ref, r, true);
    if (!(ah > 0)) continue;  // elastic rows: seq below the yield
    e.seqLinear = std::max(e.seqLinear, std::abs(seqh - (40 + 1500 * ah)) / range[1]);
    const double dseq = columnAt(run, x, 1) - seqh, dalpha = columnAt(run, x, 3) - ah;
    e.seqByAlpha = std::max(e.seqByAlpha, std::abs(dseq - 1500 * dalpha) / range[1]);
  }

  // (c) T: our T plus the temperature HEAD's extra (here: smaller) dissipation leaves at each row.
  const double phiEnd = ref.at(rows - 1, "plastic_energy_J_per_kg");
  double phiSum = 0;
  for (std::size_t r = 1; r < rows; ++r) {
    double dT = 0;
    for (std::size_t i = 1; i <= r; ++i) {
      const double dphiH = ref.at(i, "plastic_energy_J_per_kg") - ref.at(i - 1, "plastic_energy_J_per_kg");
      const double xi = matchStep(run, ref, i, true) - 1, xi0 = i == 1 ? 0.0 : matchStep(run, ref, i - 1, true) - 1;
      const double Jmid = 0.5 * (ref.at(i, "F11") + ref.at(i - 1, "F11"));
      dT += std::exp(-gamma0 * (ref.at(r, "F11") - Jmid)) * (dphiH - (at(phi, xi) - at(phi, xi0))) / Cv;
    }
    const double To = columnAt(run, std::max(matchStep(run, ref, r, true) - 1, 0.0), 2), Th = ref.at(r, "T_K");
    e.Traw = std::max(e.Traw, std::abs(To - Th) / range[2]);
    e.Tcorrected = std::max(e.Tcorrected, std::abs(To + dT - Th) / range[2]);
    // HEAD's formula on its own columns, trapezoidal between rows: dphi = dalpha (J seq - K(alpha) + K(0))/rho0.
    auto integrand = [&](std::size_t q) {
      const double rate = q == 0 ? 0.0 : (ref.at(q, "alpha") - ref.at(q - 1, "alpha")) / (ref.at(q, "t_s") - ref.at(q - 1, "t_s"));
      const double J = ref.at(q, "F11"), T = ref.at(q, "T_K"), p = ref.at(q, "p_MPa") * 1e6;
      return (J * ref.at(q, "seq_MPa") * 1e6 - mgd::flowStress(claw, {ref.at(q, "alpha"), rate, T, p, J}) +
              mgd::flowStress(claw, {0.0, rate, T, p, J})) / rho0;
    };
    phiSum += 0.5 * (integrand(r) + integrand(r - 1)) * (ref.at(r, "alpha") - ref.at(r - 1, "alpha"));
    e.phiFormula = std::max(e.phiFormula, std::abs(phiSum - ref.at(r, "plastic_energy_J_per_kg")) / phiEnd);
  }
  e.phiOurs = run.back().phi;
  e.phiHead = phiEnd;
  std::printf("%s, default vs HEAD explained (max over rows, / range):\n"
              "  (a) alpha: unweighted %.2e, sum of J^(2/3) dalpha %.2e, sum of (3Gc + H)/(3Gc J^(-2/3) + H) "
              "dalpha %.2e; final %.6f / %.6f / %.6f, HEAD %.6f\n"
              "  (b) seq: HEAD seq / K(its state) - 1 in [%.2e, %.2e], |that - ours with nairnCompat| <= %.1e; "
              "K(weighted alpha and rate, our T) (1 + HEAD offset) vs HEAD %.2e (steps 50-201, not covered: seq differs by %.1e); PMMA seq - (40 + 1500 alpha) "
              "%.1e, seq diff - 1500 alpha diff %.1e\n"
              "  (c) T: %.2e, with the dissipation difference %.2e; HEAD phi vs its formula %.1e; final phi ours "
              "%.2f, HEAD %.2f J/kg\n",
              material.c_str(), e.alphaUnweighted, e.alphaJ23, e.alphaFactor, run.back().alpha, W.back(), WF.back(),
              ref.at(rows - 1, "alpha"), e.offsetLo, e.offsetHi, e.offsetCompat, e.seqPredicted, e.seqKnee, e.seqLinear,
              e.seqByAlpha, e.Traw, e.Tcorrected, e.phiFormula, e.phiOurs, e.phiHead);
  return e;
}

HeadAgreement defaultTable(const std::string& material, std::vector<mgd::PointState>& run) {
  run = runHead(material, false);
  const HeadAgreement a = compareHead(run, loadHead(material));
  reportHead("HEMGEOS default (consistent) vs NairnMPM HEAD 7f47b022, " + material, a);
  EXPECT_EQ(a.rows, 201u);
  EXPECT_LE(a.byF11[0], 1e-3);  // p agrees
  EXPECT_GT(a.byF11[1], 1e-3);  // seq, T and alpha do not: explained below
  EXPECT_GT(a.TlagF11, 1e-3);
  EXPECT_GT(a.byF11[3], 1e-3);
  return a;
}

TEST(NairnMPMHead, CopperDefaultDifferencesExplained) {
  std::vector<mgd::PointState> run;
  defaultTable("copper", run);
  const Explained e = explain("copper", run);
  EXPECT_GT(e.alphaUnweighted, 3e-2);  // (a)
  EXPECT_LT(e.alphaJ23, 5e-4);
  EXPECT_LT(e.alphaFactor, 5e-4);
  EXPECT_GT(e.offsetLo, 0.010);  // (b): the 2015 band
  EXPECT_LT(e.offsetHi, 0.020);
  EXPECT_LT(e.offsetCompat, 1e-3);
  EXPECT_LT(e.seqPredicted, 1e-3);
  EXPECT_LT(e.seqKnee, 1e-2);  // steps 50-201 (4.7e-3): not covered by an explanation test
  EXPECT_GT(e.Traw, 1e-3);  // (c)
  EXPECT_LT(e.Tcorrected, 1e-4);
  EXPECT_LT(e.phiFormula, 1e-2);
}

TEST(NairnMPMHead, PmmaDefaultDifferencesExplained) {
  std::vector<mgd::PointState> run;
  defaultTable("pmma", run);
  const Explained e = explain("pmma", run);
  EXPECT_GT(e.alphaUnweighted, 2e-2);  // (a): J^(2/3) alone is not enough here (H ~ 3 Gc / 2.4)
  EXPECT_GT(e.alphaJ23, 1e-2);
  EXPECT_LT(e.alphaFactor, 5e-4);
  EXPECT_LT(e.offsetHi, 1e-5);  // (b): no offset; seq is linear in alpha in both
  EXPECT_GT(e.offsetLo, -1e-5);
  EXPECT_LT(e.seqLinear, 1e-5);
  EXPECT_LT(e.seqByAlpha, 1e-6);
  EXPECT_GT(e.Traw, 1e-3);  // (c)
  EXPECT_LT(e.Tcorrected, 1e-4);
  EXPECT_LT(e.phiFormula, 1e-2);
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// Each NairnMPM convention alone (README "How this differs from NairnMPM": the effect of each
// difference on a shipped path).  The seed copper path (MGEOS and HEMGEOS) and the PMMA path, run with
// `incremental` at the default 10000 steps: SPEC's conventions, then SPEC plus one convention, then all
// of them (= nairnCompat 1).  Final states are printed (they are the README's table); the assertions
// check what each convention is documented to do:
//   kirchhoff: MGEOS yield on ||tau'|| = J ||s||, so the Cauchy seq rises ~1/J (>= 8 % at J = 0.9);
//              HEMGEOS (HEAD's return) gives less plastic strain (alpha down >= 2 %);
//   strainIncrement: Delta F instead of the logarithmic increment, so less plastic strain (alpha down);
//   rateFloor, returnMap: JC only (no effect on PMMA's Linear law, exactly), returnMap raises copper's seq
//              (the early stop leaves the stress above the flow stress);
//   dissipation: changes T only through the heat (p changes only through U);
//   tension: no effect on a compression path, exactly;
//   all: identical to nairnCompat 1.
namespace {

struct Final {
  double sxx, p, seq, T, alpha;
};

Final runWith(const std::string& material, const std::string& type, const mgd::NairnConventions& nc) {
  std::string text = mgd::readTextFile(kSrc + "/paths/" + material + "_uniaxial_strain_1e3.path");
  replaceOnce(text, "\"MGEOSMaterial\"", "\"" + type + "\"");
  mgd::Scene scene = mgd::parseScene(text, material + " " + type);
  scene.materials[0].nairnCompat = nc;
  mgd::configureEos(scene.materials[0]);
  mgd::RunOptions opt;
  opt.integrator = "incremental";
  opt.integratorGiven = true;
  const mgd::RunResult r = mgd::runScene(scene, opt).result;
  EXPECT_TRUE(r.ok) << r.failure;
  const mgd::PointState& s = r.rows.back().state;
  return {s.sigma()(0, 0) * 1e-6, s.p * 1e-6, mgd::vonMises(s.s) * 1e-6, s.T, s.alpha};
}

/// The README's "Each convention alone" table, as printed there (seq MPa, alpha, and T K for copper or
/// p MPa for PMMA; `other` is what the README prints besides: copper elasticOnlyF's p, PMMA
/// dissipation's T).  A run of this test must reproduce every printed digit: this keeps the README's
/// numbers true (they are a record of the library's own output, not an independent reference).
/// NaN: the README says "no effect", i.e. the SPEC row's values.
struct ReadmeCell {
  double seq, alpha, third, other;
};
constexpr double kNoEffect = std::numeric_limits<double>::quiet_NaN();
constexpr ReadmeCell kSame{kNoEffect, kNoEffect, kNoEffect, kNoEffect};
struct ReadmeRow {
  const char* name;
  ReadmeCell cell[3];  // copper MGEOS, copper HEMGEOS, PMMA MGEOS
};
const ReadmeRow kReadmeTable[] = {
    {"SPEC",
     {{240.44, 0.06857, 365.743, kNoEffect},
      {240.49, 0.06864, 365.746, kNoEffect},
      {99.21, 0.03948, 929.43, kNoEffect}}},
    {"kirchhoff",
     {{267.16, 0.06857, 365.743, kNoEffect},
      {238.61, 0.06625, 365.674, kNoEffect},
      {110.24, 0.03948, 929.94, kNoEffect}}},
    {"strainIncrement", {{237.62, 0.06502, 365.637, kNoEffect}, kSame, {95.56, 0.03704, 928.81, kNoEffect}}},
    {"elasticOnlyF", {{240.44, 0.06857, 365.748, 18982.2}, kSame, {99.21, 0.03948, 915.59, kNoEffect}}},
    {"rateFloor", {kSame, kSame, kSame}},
    {"returnMap", {{244.10, 0.06855, 365.743, kNoEffect}, {243.73, 0.06862, 365.745, kNoEffect}, kSame}},
    {"dissipation",
     {{240.47, 0.06857, 365.609, kNoEffect},
      {240.52, 0.06864, 365.611, kNoEffect},
      {99.21, 0.03948, kNoEffect, 358.358}}},
    {"tension", {kSame, kSame, kSame}},
    {"usavg", {{240.44, 0.06857, 365.740, kNoEffect}, kSame, {99.21, 0.03948, 929.44, 358.406}}},
    {"all",
     {{270.12, 0.06723, 365.878, kNoEffect},
      {242.50, 0.06623, 365.608, kNoEffect},
      {107.25, 0.03777, 915.78, kNoEffect}}},
};

/// A run's final state against its README cell, to half a unit in each printed last digit (seq, p 2
/// decimals, alpha 5, T 3; copper elasticOnlyF's p 1).  "No effect" cells are the SPEC cell's numbers.
void expectReadmeCell(const char* convention, int column, const Final& f) {
  const ReadmeRow* row = nullptr;
  for (const auto& r : kReadmeTable)
    if (std::string(r.name) == convention) row = &r;
  ASSERT_NE(row, nullptr) << convention;
  ReadmeCell c = row->cell[column];
  const ReadmeCell& spec = kReadmeTable[0].cell[column];
  if (std::isnan(c.seq)) c = {spec.seq, spec.alpha, spec.third, kNoEffect};
  const bool pmma = column == 2;
  const std::string what = std::string(convention) + ", README column " + std::to_string(column + 1);
  EXPECT_NEAR(f.seq, c.seq, 0.005 + 1e-9) << what;
  EXPECT_NEAR(f.alpha, c.alpha, 5e-6 + 1e-12) << what;
  if (!std::isnan(c.third)) {
    EXPECT_NEAR(pmma ? f.p : f.T, c.third, (pmma ? 0.005 : 5e-4) + 1e-9) << what;
  }
  if (!std::isnan(c.other)) {
    EXPECT_NEAR(pmma ? f.T : f.p, c.other, (pmma ? 5e-4 : 0.05) + 1e-9) << what;
  }
}

}  // namespace

TEST(NairnConventions, EffectOfEachOnTheShippedPaths) {
  using NC = mgd::NairnConventions;
  struct One {
    const char* name;
    bool NC::*flag;
  };
  const One ones[] = {{"kirchhoff", &NC::kirchhoff},     {"strainIncrement", &NC::strainIncrement},
                      {"elasticOnlyF", &NC::elasticOnlyF}, {"rateFloor", &NC::rateFloor},
                      {"returnMap", &NC::returnMap},     {"dissipation", &NC::dissipation},
                      {"tension", &NC::tension},         {"usavg", &NC::usavg}};
  struct Case {
    const char* material;
    const char* type;
  };
  for (const Case c : {Case{"copper", "MGEOSMaterial"}, Case{"copper", "HEMGEOSMaterial"}, Case{"pmma", "MGEOSMaterial"}}) {
    const bool hyper = std::string(c.type) == "HEMGEOSMaterial";
    const bool jc = std::string(c.material) == "copper";
    const Final spec = runWith(c.material, c.type, NC{});
    const int column = jc ? (hyper ? 1 : 0) : 2;
    expectReadmeCell("SPEC", column, spec);
    std::printf("%s %s, F11 = 0.9 (incremental, 10000 steps)\n  %-16s sxx %10.2f  p %9.2f  seq %7.2f  T %8.3f  alpha %.5f\n",
                c.material, c.type, "SPEC", spec.sxx, spec.p, spec.seq, spec.T, spec.alpha);
    for (const One& o : ones) {
      NC nc;
      nc.*(o.flag) = true;
      const Final f = runWith(c.material, c.type, nc);
      std::printf("  + %-14s sxx %10.2f  p %9.2f  seq %7.2f  T %8.3f  alpha %.5f\n", o.name, f.sxx, f.p, f.seq, f.T,
                  f.alpha);
      expectReadmeCell(o.name, column, f);
      const std::string what = std::string(c.material) + " " + c.type + " + " + o.name;
      const std::string name = o.name;
      if (name == "kirchhoff" && !hyper) {
        EXPECT_GT(f.seq, 1.08 * spec.seq) << what;
      }
      if (name == "kirchhoff" && hyper) {
        EXPECT_LT(f.alpha, 0.98 * spec.alpha) << what;
      }
      if (name == "strainIncrement" && !hyper) {
        EXPECT_LT(f.alpha, spec.alpha) << what;
      }
      if ((name == "rateFloor" || name == "returnMap") && !jc) {
        EXPECT_EQ(f.seq, spec.seq) << what;
        EXPECT_EQ(f.alpha, spec.alpha) << what;
      }
      if (name == "returnMap" && jc) {
        EXPECT_GT(f.seq, 1.005 * spec.seq) << what;
      }
      if (name == "dissipation") {
        EXPECT_NE(f.T, spec.T) << what;
      }
      if (name == "tension" || (hyper && (name == "strainIncrement" || name == "elasticOnlyF" || name == "usavg"))) {
        // no effect: compression only / conventions of the hypoelastic code
        EXPECT_EQ(f.seq, spec.seq) << what;
        EXPECT_EQ(f.p, spec.p) << what;
        EXPECT_EQ(f.T, spec.T) << what;
      }
    }
    const Final all = runWith(c.material, c.type, NC::all());
    std::printf("  %-16s sxx %10.2f  p %9.2f  seq %7.2f  T %8.3f  alpha %.5f\n", "all (nairnCompat)", all.sxx, all.p,
                all.seq, all.T, all.alpha);
    expectReadmeCell("all", column, all);
    // The same as the input switch.
    std::string text = mgd::readTextFile(kSrc + "/paths/" + c.material + "_uniaxial_strain_1e3.path");
    replaceOnce(text, "\"MGEOSMaterial\"", std::string("\"") + c.type + "\"");
    replaceOnce(text, "\nDone", "\n  nairnCompat 1\nDone");
    mgd::RunOptions opt;
    const mgd::RunResult r = mgd::runScene(mgd::parseScene(text, "compat"), opt).result;
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_EQ(r.rows.back().state.alpha, all.alpha);
    EXPECT_EQ(mgd::vonMises(r.rows.back().state.s) * 1e-6, all.seq);
  }
}

// The yield knee of copper (HEAD rows at steps 50..201, alpha < 4e-4), where the default-vs-HEAD seq
// difference (up to 4.7e-3 of HEAD's seq range) has no explanation in NairnMPMHead.CopperDefault...: it is
// the early-stopping return map alone.  SPEC's HEMGEOS plus only the `returnMap` convention brings those
// rows to within 1e-4 (measured 2.6e-5), every other single convention leaves them above 4e-3 (measured:
// kirchhoff 4.8e-3, rateFloor and dissipation 4.7e-3); rows matched by step, as the runs write every step.
TEST(NairnMPMHead, CopperYieldKneeIsTheEarlyStoppingReturn) {
  const Archive head = loadHead("copper");
  double seqRange = 0.0;
  for (std::size_t i = 0; i < head.t.rows.size(); ++i) seqRange = std::max(seqRange, std::abs(head.at(i, "seq_MPa")));
  auto kneeDifference = [&](const mgd::NairnConventions& nc) {
    std::string text = mgd::readTextFile(kSrc + "/paths/copper_uniaxial_strain_1e3.path");
    replaceOnce(text, "\"MGEOSMaterial\"", "\"HEMGEOSMaterial\"");
    replaceOnce(text, "Output rows 201", "Output every");
    mgd::Scene scene = mgd::parseScene(text, "copper HEMGEOS");
    scene.materials[0].nairnCompat = nc;
    mgd::RunOptions opt;
    opt.integrator = "incremental";
    opt.integratorGiven = true;
    opt.steps = 10000;
    const mgd::RunResult r = mgd::runScene(scene, opt).result;
    EXPECT_TRUE(r.ok) << r.failure;
    double d = 0.0;
    for (std::size_t i = 0; i < head.t.rows.size(); ++i) {
      const long step = std::lround(head.at(i, "step"));
      if (step <= 0 || step > 201 || static_cast<std::size_t>(step) >= r.rows.size()) continue;
      const double ours = mgd::vonMises(r.rows[static_cast<std::size_t>(step)].state.s) * 1e-6;
      d = std::max(d, std::abs(ours - head.at(i, "seq_MPa")) / seqRange);
    }
    return d;
  };
  mgd::NairnConventions returnMap;
  returnMap.returnMap = true;
  const double dNone = kneeDifference({}), dReturn = kneeDifference(returnMap);
  std::printf("copper yield knee (HEAD steps 50..201), max |seq - HEAD|/range: SPEC %.2e, + returnMap %.2e\n", dNone,
              dReturn);
  EXPECT_GT(dNone, 4e-3);
  EXPECT_LT(dReturn, 1e-4);
  for (bool mgd::NairnConventions::*flag : {&mgd::NairnConventions::kirchhoff, &mgd::NairnConventions::rateFloor,
                                            &mgd::NairnConventions::dissipation}) {
    mgd::NairnConventions other;
    other.*flag = true;
    EXPECT_GT(kneeDifference(other), 4e-3);
  }
}
