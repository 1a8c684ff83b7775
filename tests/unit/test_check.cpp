// `mgdriver check` (README "Command line"; src/cli/main.cpp prints mgd::checkReport verbatim): the printed
// K0, CTE, compression limit, wave speeds, initial yield and uniaxial-strain HEL against closed forms
// computed here from the material's parameters, and for the seed copper against the independently
// worked numbers of tests/data/README.md §1 and §5e.  The report prints 6 significant digits (%.6g),
// so a printed value is within 5e-6 relative of the exact one (a half unit in the 6th digit, at worst
// at a leading 1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "mgd/check.hpp"
#include "mgd/io/scene.hpp"

namespace {

/// The number printed after `label` in a check report (NaN if the line is missing; inf for "none").
double printed(const std::string& report, const std::string& label) {
  const auto at = report.find("  " + label);
  if (at == std::string::npos) return std::nan("");
  const std::string rest = report.substr(at + 2 + label.size(), report.find('\n', at) - at - 2 - label.size());
  if (rest.find("none") != std::string::npos) return INFINITY;
  return std::strtod(rest.c_str(), nullptr);
}

constexpr double kPrinted = 5e-6;  // relative resolution of %.6g

void expectPrinted(const std::string& report, const std::string& label, double exact) {
  const double v = printed(report, label);
  ASSERT_FALSE(std::isnan(v)) << "no line '" << label << "' in:\n" << report;
  EXPECT_NEAR(v / exact, 1.0, kPrinted) << label << ": printed " << v << ", closed form " << exact;
}

const char* kK0 = "K0 = rho0 C0^2";
const char* kCte = "linear CTE gamma0 Cv/(3 C0^2)";
const char* kEtaMax = "compression limit eta_max";
const char* kBulk = "bulk wave speed C0";
const char* kLong = "longitudinal wave speed";
const char* kShear = "shear wave speed";
const char* kYield = "initial yield stress";
const char* kEtaHel = "uniaxial-strain HEL strain Y/(2G)";
const char* kHelLinear = "HEL, linear K: (K0+4G/3) Y/(2G)";
const char* kHelMG = "HEL, MG pressure: p(eta_HEL)+2Y/3";

TEST(CheckReport, SeedCopperAgainstWorkedNumbers) {
  const auto scene = mgd::loadScene(MGD_SOURCE_DIR "/paths/copper_uniaxial_strain_1e3.path");
  const std::string r = mgd::checkReport(scene);
  // tests/data/README.md §1 (seed copper, derived): K = 138.5977 GPa, c_L = 4755.1 m/s, c_shear =
  // 2314.6 m/s, alpha = gamma0 Cv/(3 C0^2) = 1.6510e-5 /K; §5e with Y = A = 90 MPa: eps_HEL = 9.375e-4,
  // HEL = 189.9353 MPa (linear K), 190.1800 MPa (MG pressure); eta_max = 1/S1.  Each to the digits quoted.
  EXPECT_NEAR(printed(r, kK0), 138597.7, 0.05 + kPrinted * 138597.7);
  EXPECT_NEAR(printed(r, kCte), 1.6510e-5, 0.00005e-5);
  EXPECT_NEAR(printed(r, kEtaMax), 1.0 / 1.5, kPrinted);
  EXPECT_NEAR(printed(r, kBulk), 3933.0, 1e-9);
  EXPECT_NEAR(printed(r, kLong), 4755.1, 0.05 + kPrinted * 4755.1);
  EXPECT_NEAR(printed(r, kShear), 2314.6, 0.05 + kPrinted * 2314.6);
  EXPECT_NEAR(printed(r, kYield), 90.0, 1e-9);
  EXPECT_NEAR(printed(r, kEtaHel), 9.375e-4, kPrinted * 9.375e-4);
  EXPECT_NEAR(printed(r, kHelLinear), 189.9353, 0.00005 + kPrinted * 189.9353);
  EXPECT_NEAR(printed(r, kHelMG), 190.1800, 0.00005 + kPrinted * 190.1800);
}

TEST(CheckReport, ClosedFormsOfAnotherMaterial) {
  // A PMMA-like material with S2 != 0 and a linear law (tests/data/README.md §1.1 Lucite EOS, S2 changed
  // so the denominator has a root), written out here:
  const double rho0 = 1182.0, C0 = 2180.0, S1 = 2.088, S2 = 0.5, g0 = 0.85, Cv = 1466.0, G = 1.0e9, Y = 40e6;
  const std::string text =
      "Material \"pm\",\"PMMA\",\"MGEOSMaterial\"\n C0 2180\n S1 2.088\n S2 0.5\n gamma0 0.85\n rho 1.182\n"
      " G 1000\n Cv 1466\n hardening Linear\n yield 40\n Ep 1500\nDone\nPath\n Ramp 1e-4 F11 0.9\nDone\n";
  const std::string r = mgd::checkReport(mgd::parseScene(text, "pmma.path"));
  const double K0 = rho0 * C0 * C0;
  expectPrinted(r, kK0, K0 * 1e-6);
  expectPrinted(r, kCte, g0 * Cv / (3.0 * C0 * C0));
  // 1 - S1 eta - S2 eta^2 = 0: eta = (-S1 + sqrt(S1^2 + 4 S2))/(2 S2).
  expectPrinted(r, kEtaMax, (-S1 + std::sqrt(S1 * S1 + 4.0 * S2)) / (2.0 * S2));
  expectPrinted(r, kBulk, C0);
  expectPrinted(r, kLong, std::sqrt((K0 + 4.0 * G / 3.0) / rho0));
  expectPrinted(r, kShear, std::sqrt(G / rho0));
  expectPrinted(r, kYield, Y * 1e-6);
  // Uniaxial strain: s_x = -(4/3) G eps, yield at (3/2)|s_x| = Y: eps = Y/(2G); sigma_x = (K0 + 4G/3) eps
  // (linear) or p(eta) + 2Y/3 with the seed compression branch at U = 0.
  const double e = Y / (2.0 * G);
  expectPrinted(r, kEtaHel, e);
  expectPrinted(r, kHelLinear, (K0 + 4.0 * G / 3.0) * e * 1e-6);
  const double p = K0 * e * (1.0 - g0 * e / 2.0) / std::pow(1.0 - S1 * e - S2 * e * e, 2);
  expectPrinted(r, kHelMG, (p + 2.0 * Y / 3.0) * 1e-6);
}

TEST(CheckReport, ElasticAndNoLimitPrintNone) {
  // S1 = 0: no compression limit; no hardening: no yield, so no HEL.
  const std::string text = "Material \"a\",\"A\",\"MGEOSMaterial\"\n C0 3000\n S1 0\n rho 2\n G 1000\n Cv 900\nDone\n"
                           "Path\n Ramp 1e-4 F11 0.9\nDone\n";
  const std::string r = mgd::checkReport(mgd::parseScene(text, "a.path"));
  EXPECT_TRUE(std::isinf(printed(r, kEtaMax)));
  EXPECT_TRUE(std::isinf(printed(r, kHelLinear)));
  expectPrinted(r, kK0, 2000.0 * 3000.0 * 3000.0 * 1e-6);
  expectPrinted(r, kCte, 1.64 * 900.0 / (3.0 * 3000.0 * 3000.0));  // gamma0 default 1.64 (README)
}

}  // namespace
