// nairnCompat on an MGEOSMaterial against NairnMPM's 2015 code (nairnj/nairn-mpm-fea 262e8c33, trunk/,
// hypoelastic MGSCGLMaterial), at every archived row of the five 2015-code histories of
// reference/nairnmpm (README there: how the code was built, run and read). Two are the shared cases
// (copper JohnsonCook and PMMA Linear, uniaxial strain at 1e3 /s); three are runs made for this test
// with the same build: copper at 1e5 /s, copper at 1e4 /s with an unloading leg (reverse yielding),
// PMMA with Nonlinear hardening at 1e4 /s with an unloading leg, and copper in simple shear (the one
// place where a part of the 2015 update, its rotation rule, is not reproduced: see that test).
//
// The expectation is independent of mgdriver: it is the 2015 code's own output (its binary archives,
// read by reference/nairnmpm/extract_legacy_archive.py). Measure per column: max over rows of
// |mgdriver - 2015| / (max - min of the 2015 column). Bound: 1e-4 for every compared column (but the
// normal stresses in simple shear, 5e-4).
// Rows are matched by time (step * 1e-8 s); our run writes every step at the 2015 code's dt.
//
// What makes the agreement (src/material/mgeos.cpp, nairnCompat): the 2015 code's USAVG step (two
// half-step passes, both with the step-start velocity gradient), its F = I + elastic strain, its safe
// Newton, its rate floor, its dissipation rule, and its archived T that lacks the second pass's heat.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "mgd/run/driver.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/io/scene.hpp"

namespace {

const std::string kSrc = MGD_SOURCE_DIR;

struct Case {
  const char* label;
  const char* archive;   // reference/nairnmpm/nairnmpm_legacy_262e8c33_<archive>.csv
  const char* material;  // paths/<material>.path: its Material block
  const char* segments;  // the path's segments
  long steps;            // 2015 steps (dt = 1e-8 s)
  double normalBound = 1e-4;  // bound for sxx, syy, szz (simple shear: see the test)
};

/// The shipped scene's Material block with nairnCompat 1, and the 2015 run's path.
mgd::Scene scene(const Case& c) {
  std::string text = mgd::readTextFile(kSrc + "/paths/" + c.material + ".path");
  const auto k = text.find("\nDone");
  EXPECT_NE(k, std::string::npos);
  text = text.substr(0, k) + "\n  nairnCompat 1\nDone\n\nPath\n  Temperature 298\n  Thermal adiabatic\n"
         "  Output every\n" + c.segments + "Done\n";
  return mgd::parseScene(text, std::string(c.label) + " (nairnCompat)");
}

struct Column {
  const char* name;
  double (*ours)(const mgd::PointState&);
};

const Column kColumns[] = {
    {"p_MPa", [](const mgd::PointState& s) { return s.p * 1e-6; }},
    {"sxx_MPa", [](const mgd::PointState& s) { return s.sigma()(0, 0) * 1e-6; }},
    {"syy_MPa", [](const mgd::PointState& s) { return s.sigma()(1, 1) * 1e-6; }},
    {"szz_MPa", [](const mgd::PointState& s) { return s.sigma()(2, 2) * 1e-6; }},
    {"sxy_MPa", [](const mgd::PointState& s) { return s.sigma()(0, 1) * 1e-6; }},
    {"seq_MPa", [](const mgd::PointState& s) { return mgd::vonMises(s.s) * 1e-6; }},
    {"T_K", [](const mgd::PointState& s) { return s.T; }},
    {"alpha", [](const mgd::PointState& s) { return s.alpha; }},
    {"work_J_per_kg", [](const mgd::PointState& s) { return s.U; }},
    {"plastic_energy_J_per_kg", [](const mgd::PointState& s) { return s.phi; }},
};

void expectEveryColumnWithin1e4(const Case& c) {
  const std::string f = kSrc + "/reference/nairnmpm/nairnmpm_legacy_262e8c33_" + c.archive + ".csv";
  const mgd::CsvTable ref = mgd::parseCsv(mgd::readTextFile(f), f, true);
  mgd::RunOptions opt;
  opt.integrator = "incremental";
  opt.steps = c.steps;
  const auto rep = mgd::runScene(scene(c), opt);
  ASSERT_TRUE(rep.result.ok) << rep.result.failure;
  const auto& rows = rep.result.rows;
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(c.steps + 1));
  auto col = [&](const char* name) {
    const int i = ref.columnIndex(name);
    EXPECT_GE(i, 0) << name;
    return i;
  };
  const int iStep = col("step"), iT = col("t_s"), iF = col("F11_imposed");
  std::string line = std::string(c.label) + ", " + std::to_string(ref.rows.size()) + " rows: max |diff|/range";
  for (const Column& k : kColumns) {
    const int i = col(k.name);
    double lo = 1e300, hi = -1e300, worst = 0;
    long worstStep = 0;
    for (const auto& r : ref.rows) {
      lo = std::min(lo, r[i]);
      hi = std::max(hi, r[i]);
    }
    for (const auto& r : ref.rows) {
      const auto n = static_cast<std::size_t>(std::lround(r[iStep]));
      ASSERT_LT(n, rows.size());
      const mgd::PointState& s = rows[n].state;
      ASSERT_NEAR(s.t, r[iT], 1e-15);
      ASSERT_NEAR(s.F(0, 0), r[iF], 1e-12);  // the motion (the 2015 F11 = x_p/x_p0 lags at the kink)
      // A column that is 0 all along (sxy in uniaxial strain) must be 0 to round-off.
      const double d = hi > lo ? std::abs(k.ours(s) - r[i]) / (hi - lo) : std::abs(k.ours(s) - r[i]) * 1e6;
      if (d > worst) {
        worst = d;
        worstStep = static_cast<long>(n);
      }
    }
    char buf[96];
    std::snprintf(buf, sizeof buf, "  %s %.1e", k.name, worst);
    line += buf;
    const std::string name = k.name;
    const bool normal = name == "sxx_MPa" || name == "syy_MPa" || name == "szz_MPa";
    EXPECT_LE(worst, normal ? c.normalBound : 1e-4) << c.label << ": " << k.name << " at step " << worstStep;
  }
  std::printf("nairnCompat vs NairnMPM 262e8c33, %s\n", line.c_str());
}

}  // namespace

TEST(NairnMPM2015Algorithm, CopperJohnsonCook1e3) {
  expectEveryColumnWithin1e4({"copper JC 1e3 /s", "copper_uniaxial_strain_dt1e-8", "copper_uniaxial_strain_1e3",
                              "  Ramp 1.0001e-4 F11 0.89999\n", 10001});
}

TEST(NairnMPM2015Algorithm, PmmaLinear1e3) {
  expectEveryColumnWithin1e4({"PMMA Linear 1e3 /s", "pmma_uniaxial_strain_dt1e-8", "pmma_uniaxial_strain_1e3",
                              "  Ramp 1.0001e-4 F11 0.89999\n", 10001});
}

TEST(NairnMPM2015Algorithm, CopperJohnsonCook1e5) {
  expectEveryColumnWithin1e4({"copper JC 1e5 /s", "copper_uniaxial_strain_1e5_dt1e-8", "copper_uniaxial_strain_1e3",
                              "  Ramp 1.01e-6 F11 0.899\n", 101});
}

TEST(NairnMPM2015Algorithm, CopperJohnsonCookUnloading1e4) {
  expectEveryColumnWithin1e4({"copper JC 1e4 /s + unloading", "copper_unload_1e4_dt1e-8",
                              "copper_uniaxial_strain_1e3", "  Ramp 1e-5 F11 0.9\n  Ramp 2.01e-6 F11 0.9201\n",
                              1201});
}

TEST(NairnMPM2015Algorithm, PmmaNonlinearUnloading1e4) {
  expectEveryColumnWithin1e4({"PMMA Nonlinear 1e4 /s + unloading", "pmma_nonlinear_unload_1e4_dt1e-8",
                              "pmma_nonlinear_uniaxial_strain_1e3", "  Ramp 1e-5 F11 0.9\n  Ramp 5.01e-6 F11 0.9501\n",
                              1501});
}

// Simple shear F12 = 1e3/s t to 0.1 (the 2015 code's grid vx = 1000 y mm/s): the kinematics and the
// plasticity agree as on the uniaxial paths (p, sxy, seq, T, alpha, U, phi within 1e-4 of their ranges;
// measured <= 2.2e-7; szz 1.3e-7), but the small in-plane normal stresses that the spin makes (sxx -15.6,
// syy -3.0 MPa at the end) differ by up to 4.6e-5 and 2.4e-4 of their ranges (syy: 7e-4 MPa): the 2015 code rotates with its
// linearised Jaumann midpoint rule (IsoPlasticity Hypo3DCalculations, notes §2.5), nairnCompat with
// Hughes-Winget. Not reproduced; bound 5e-4 on the normal stresses only, so that this stays measured.
TEST(NairnMPM2015Algorithm, CopperJohnsonCookSimpleShear1e3) {
  expectEveryColumnWithin1e4({"copper JC simple shear 1e3 /s", "copper_simple_shear_1e3_dt1e-8",
                              "copper_uniaxial_strain_1e3", "  Ramp 1.0001e-4 F12 0.10001\n", 10001, 5e-4});
}
