// Mie-Grueneisen equation of state of the seed (SPEC §3.1): Cauchy pressure p(J, U), compression
// positive, with U the internal energy per unit initial mass.
//   eta > 0: p = rho0 [C0^2 eta (1 - gamma0 eta/2) / (1 - S1 eta - S2 eta^2 - S3 eta^3)^2 + gamma0 U]
//   eta <= 0: p = rho0 [C0^2 eta + gamma0 U]                                  with eta = 1 - J.
#pragma once

namespace mgd {

struct MieGruneisen {
  double rho0 = 0.0;    ///< reference density, kg/m^3
  double C0 = 4004.0;   ///< bulk sound speed, m/s
  double gamma0 = 1.64; ///< Grueneisen parameter at the reference state
  double S1 = 1.35;
  double S2 = 0.0;
  double S3 = 0.0;

  /// Denominator polynomial D(eta) = 1 - S1 eta - S2 eta^2 - S3 eta^3.
  double denominator(double eta) const { return 1.0 - eta * (S1 + eta * (S2 + eta * S3)); }

  /// Cold (U = 0) part p_c(J) = p(J, 0), Pa.
  double coldPressure(double J) const;

  /// Cauchy pressure p(J, U), Pa.
  double pressure(double J, double U) const { return coldPressure(J) + rho0 * gamma0 * U; }

  /// dp/dJ at fixed U, Pa.
  double dPressure_dJ(double J) const;

  /// dp/dU at fixed J, kg/m^3 (= rho0 gamma0).
  double dPressure_dU() const { return rho0 * gamma0; }

  /// Bulk modulus at the reference state, K0 = rho0 C0^2, Pa.
  double K0() const { return rho0 * C0 * C0; }

  /// Compression limit eta_max: the smallest positive root of D(eta) (infinity if none), SPEC §3.1.
  double etaMax() const;

  /// The Hugoniot pressure of the linear Us-up form, P_H(eta) = rho0 C0^2 eta / D(eta)^2
  /// (notes/reference-data.md §5a).  Returns the compression branch for eta > 0 only.
  double hugoniotPressure(double eta) const;
};

}  // namespace mgd
