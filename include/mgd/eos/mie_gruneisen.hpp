// Mie-Grueneisen equation of state of the seed (SPEC §3.1): Cauchy pressure p(J, U), compression
// positive, with U the internal energy per unit initial mass.
//   eta > 0: p = rho0 [C0^2 eta (1 - gamma0 eta/2) / (1 - S1 eta - S2 eta^2 - S3 eta^3)^2 + gamma0 U]
//   eta <= 0: p = rho0 [C0^2 eta + gamma0 U]                                  with eta = 1 - J.
// HEMGEOSMaterial extras (SPEC §2, notes §4.1-4.3):
//   UJOption selects the cold tension branch from a volumetric energy W(J) with K0 = rho0 C0^2:
//     0: W = (K0/2)(1/2 (J^2 - 1) - ln J)  ->  p_c = -(K0/2)(J - 1/J)
//     1: W = (K0/2)(J - 1)^2               ->  p_c = -K0 (J - 1)       (= the linear branch above)
//     2: W = (K0/2)(ln J)^2                ->  p_c = -K0 ln(J)/J
//   (all with dp/dJ = -K0 at J = 1); the energy term rho0 gamma0 U is kept in tension (SPEC §3.4: U
//   always feeds back through p) unless `tensionEnergy` is off (NairnMPM HEAD, notes §7.11).
//   Kmax > 1 caps the cold bulk modulus K = -J dp_c/dJ (NairnMPM's KRatio, notes §4.2) at Kmax K0:
//   beyond eta_cap, where K reaches Kmax K0, p_c = p_c(eta_cap) + Kmax K0 ln(J_cap/J), which has
//   K = Kmax K0 exactly and no compression limit.
#pragma once

#include <limits>

namespace mgd {

struct MieGruneisen {
  double rho0 = 0.0;    ///< reference density, kg/m^3
  double C0 = 4004.0;   ///< bulk sound speed, m/s
  double gamma0 = 1.64; ///< Grueneisen parameter at the reference state
  double S1 = 1.35;
  double S2 = 0.0;
  double S3 = 0.0;
  int tensionLaw = 1;          ///< UJOption 0, 1 or 2 (1: the linear branch of SPEC §3.1)
  bool tensionEnergy = true;   ///< include rho0 gamma0 U in tension
  double etaCap = std::numeric_limits<double>::infinity();  ///< set by capBulkModulus()
  double Kmax = 0.0;

  /// Cap the cold bulk modulus at Kmax K0 (Kmax > 1; otherwise no cap).  Call after S1..S3 are set.
  void capBulkModulus(double KmaxRatio);

  /// The cold tangent bulk modulus ratio K/K0 = -J dp_c/dJ / K0 of the uncapped compression branch.
  double bulkModulusRatio(double eta) const;

  /// Denominator polynomial D(eta) = 1 - S1 eta - S2 eta^2 - S3 eta^3.
  double denominator(double eta) const { return 1.0 - eta * (S1 + eta * (S2 + eta * S3)); }

  /// Cold (U = 0) part p_c(J) = p(J, 0), Pa.
  double coldPressure(double J) const;

  /// Cauchy pressure p(J, U), Pa.
  double pressure(double J, double U) const {
    return coldPressure(J) + ((J <= 1.0 || tensionEnergy) ? rho0 * gamma0 * U : 0.0);
  }

  /// dp/dJ at fixed U, Pa.
  double dPressure_dJ(double J) const;

  /// dp/dU at fixed J, kg/m^3 (= rho0 gamma0).
  double dPressure_dU(double J = 0.0) const { return (J <= 1.0 || tensionEnergy) ? rho0 * gamma0 : 0.0; }

  /// Bulk modulus at the reference state, K0 = rho0 C0^2, Pa.
  double K0() const { return rho0 * C0 * C0; }

  /// Compression limit eta_max: the smallest positive root of D(eta) (infinity if none or if the bulk
  /// modulus is capped), SPEC §3.1.
  double etaMax() const;
  /// The same ignoring the cap.
  double etaSingular() const;

  /// The Hugoniot pressure of the linear Us-up form, P_H(eta) = rho0 C0^2 eta / D(eta)^2
  /// (notes/reference-data.md §5a).  Returns the compression branch for eta > 0 only.
  double hugoniotPressure(double eta) const;
};

}  // namespace mgd
