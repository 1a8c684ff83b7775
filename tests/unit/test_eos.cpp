// Mie-Grueneisen EOS (SPEC §3.1) against closed forms and published numbers
// (tests/data/README.md §5a, §5c, §6).
#include <gtest/gtest.h>

#include <cmath>

#include "mgd/eos/mie_gruneisen.hpp"

namespace {

mgd::MieGruneisen seedCopper() {
  mgd::MieGruneisen e;
  e.rho0 = 8960.0;
  e.C0 = 3933.0;
  e.S1 = 1.5;
  e.gamma0 = 1.99;
  return e;
}

// tests/data/README.md §5a: (eta, P_H GPa, U_H J/kg) of the seed copper, 7 significant digits.
struct HugoniotRow {
  double eta, PH_GPa, UH;
};
const HugoniotRow kHugoniot[] = {
    {0.001, 0.139014, 7.7575},   {0.01, 1.428511, 797.16},     {0.05, 8.099206, 2.259823e4},
    {0.10, 19.183067, 1.070484e5}, {0.15, 34.613360, 2.897324e5}, {0.20, 56.570474, 6.313669e5},
    {0.25, 88.702503, 1.237479e6}, {0.30, 137.452226, 2.301098e6},
};

TEST(MieGruneisen, HugoniotIdentityTable) {
  // p(J = 1 - eta, U = U_H) = P_H: the seed form reproduces the linear Us-up Hugoniot exactly.
  // Tolerance: half a unit in the table's last place (5e-7 GPa) plus 1e-6 relative for the rounding
  // of U_H in the table.
  const auto e = seedCopper();
  for (const auto& r : kHugoniot) {
    const double p = e.pressure(1.0 - r.eta, r.UH);
    EXPECT_NEAR(p, r.PH_GPa * 1e9, 0.5e-6 * 1e9 + 1e-6 * r.PH_GPa * 1e9) << "eta = " << r.eta;
  }
}

TEST(MieGruneisen, HugoniotIdentityExact) {
  // With U_H = P_H eta / (2 rho0) computed in double precision the identity holds to round-off.
  const auto e = seedCopper();
  for (double eta = 0.01; eta < 0.6; eta += 0.01) {
    const double PH = e.rho0 * e.C0 * e.C0 * eta / std::pow(1.0 - e.S1 * eta, 2);
    const double UH = PH * eta / (2.0 * e.rho0);
    EXPECT_NEAR(e.pressure(1.0 - eta, UH) / PH, 1.0, 1e-14) << "eta = " << eta;
    EXPECT_NEAR(e.hugoniotPressure(eta) / PH, 1.0, 1e-15);
  }
}

TEST(MieGruneisen, TensionBranchPublishedPoints) {
  // tests/data/README.md §6: singularity-eos copper constants evaluated with the seed form (b = 0):
  // rho 8000 kg/m^3, e 1e5 J/kg -> -1.431138320e10 Pa; rho 9000, 5e4 -> 1.996874901e9; 9500, 1e4 -> 9.602170939e9.
  mgd::MieGruneisen e;
  e.rho0 = 8930.0;
  e.C0 = 3940.0;
  e.S1 = 1.489;
  e.gamma0 = 2.02;
  EXPECT_NEAR(e.pressure(8930.0 / 8000.0, 1e5) / -1.431138320e10, 1.0, 1e-9);
  EXPECT_NEAR(e.pressure(8930.0 / 9000.0, 5e4) / 1.996874901e9, 1.0, 1e-9);
  EXPECT_NEAR(e.pressure(8930.0 / 9500.0, 1e4) / 9.602170939e9, 1.0, 1e-9);
  // Cold tension: rho0 C0^2 eta at J = 1.01 -> -1.386257e9 Pa (same section).
  EXPECT_NEAR(e.pressure(1.01, 0.0) / -1.386257e9, 1.0, 1e-6);
}

TEST(MieGruneisen, TensionBranchIsLinear) {
  const auto e = seedCopper();
  for (double J : {1.0001, 1.01, 1.1, 1.5, 2.0})
    for (double U : {0.0, 1e4, -1e4})
      EXPECT_DOUBLE_EQ(e.pressure(J, U), e.rho0 * (e.C0 * e.C0 * (1.0 - J) + e.gamma0 * U));
}

TEST(MieGruneisen, DerivativesAgainstFiniteDifferences) {
  // Central differences with h = 1e-6 J: truncation O(h^2 p''') well below the 1e-7 tolerance.
  mgd::MieGruneisen e = seedCopper();
  e.S2 = 0.3;
  e.S3 = -0.2;
  for (double J : {1.3, 1.01, 0.999, 0.95, 0.8, 0.7}) {
    const double h = 1e-6;
    const double fd = (e.pressure(J + h, 1e4) - e.pressure(J - h, 1e4)) / (2 * h);
    EXPECT_NEAR(e.dPressure_dJ(J) / fd, 1.0, 1e-7) << "J = " << J;
    const double hU = 10.0;
    const double fdU = (e.pressure(J, 1e4 + hU) - e.pressure(J, 1e4 - hU)) / (2 * hU);
    EXPECT_NEAR(e.dPressure_dU() / fdU, 1.0, 1e-9);
  }
}

TEST(MieGruneisen, TangentModulusClosedForm) {
  // dp/deta = rho0 C0^2 [1 + (S - g0) eta] / (1 - S eta)^3 at U = 0 (tests/data/README.md §5a, Uintah doc).
  const auto e = seedCopper();
  for (double eta : {0.0001, 0.05, 0.2, 0.4}) {
    const double closed = e.K0() * (1.0 + (e.S1 - e.gamma0) * eta) / std::pow(1.0 - e.S1 * eta, 3);
    EXPECT_NEAR(-e.dPressure_dJ(1.0 - eta) / closed, 1.0, 1e-13);
  }
  EXPECT_DOUBLE_EQ(-e.dPressure_dJ(1.0), e.K0());
}

TEST(MieGruneisen, FreeThermalExpansionIdentity) {
  // At p = 0 in tension: J = 1 + gamma0 U / C0^2 exactly (tests/data/README.md §5c); U = 38500 J/kg -> J = 1.00495297.
  const auto e = seedCopper();
  for (double U : {1.0, 385.0, 38500.0, 192500.0}) {
    const double J = 1.0 + e.gamma0 * U / (e.C0 * e.C0);
    EXPECT_NEAR(e.pressure(J, U), 0.0, 1e-12 * e.K0());
  }
  // The library's EOS itself: its zero in J at U = 38500 J/kg (bisection on e.pressure) is the worked
  // number of tests/data/README.md §5c, 1.00495297 to its 8 decimals.
  double lo = 1.0, hi = 1.1;  // p(1, U) = rho0 gamma0 U > 0, p(1.1, U) < 0
  for (int it = 0; it < 100; ++it) (e.pressure(0.5 * (lo + hi), 38500.0) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(0.5 * (lo + hi), 1.00495297, 5e-9);
}

TEST(MieGruneisen, CompressionLimit) {
  auto e = seedCopper();
  EXPECT_NEAR(e.etaMax(), 1.0 / 1.5, 1e-14);
  e.S2 = 1.0;  // 1 - 1.5 eta - eta^2 = 0 -> eta = (-1.5 + sqrt(2.25 + 4))/2
  EXPECT_NEAR(e.etaMax(), (-1.5 + std::sqrt(6.25)) / 2.0, 1e-14);
  e.S1 = 0.0;
  e.S2 = 0.0;
  EXPECT_TRUE(std::isinf(e.etaMax()));
  // Two roots 1e-4 apart: D = (1 - eta/0.60005)(1 - eta/0.60015) (a sampled scan missed both).
  e.S1 = 1.0 / 0.60005 + 1.0 / 0.60015;
  e.S2 = -1.0 / (0.60005 * 0.60015);
  EXPECT_NEAR(e.etaMax(), 0.60005, 1e-12);
  // A double root (D touches 0): D = (1 - eta/0.5)^2.
  e.S1 = 4.0;
  e.S2 = -4.0;
  EXPECT_NEAR(e.etaMax(), 0.5, 1e-7);
}

}  // namespace
