#include "mgd/eos/mie_gruneisen.hpp"

#include <cmath>
#include <limits>

namespace mgd {

double MieGruneisen::coldPressure(double J) const {
  const double eta = 1.0 - J;
  if (eta <= 0.0) return rho0 * C0 * C0 * eta;  // tension branch, SPEC §3.1
  const double D = denominator(eta);
  return rho0 * C0 * C0 * eta * (1.0 - 0.5 * gamma0 * eta) / (D * D);
}

double MieGruneisen::dPressure_dJ(double J) const {
  const double eta = 1.0 - J;
  if (eta <= 0.0) return -rho0 * C0 * C0;
  // d/deta [eta (1 - g eta/2) / D^2] = [(1 - g eta) D - 2 eta (1 - g eta/2) D'] / D^3
  const double D = denominator(eta);
  const double dD = -(S1 + eta * (2.0 * S2 + 3.0 * S3 * eta));
  const double num = (1.0 - gamma0 * eta) * D - 2.0 * eta * (1.0 - 0.5 * gamma0 * eta) * dD;
  return -rho0 * C0 * C0 * num / (D * D * D);  // dp/dJ = -dp/deta
}

double MieGruneisen::etaMax() const {
  // D(0) = 1 > 0; scan for the first sign change of D on (0, 1], then bisect to round-off.
  const int nScan = 4000;
  double a = 0.0;
  for (int i = 1; i <= nScan; ++i) {
    const double b = static_cast<double>(i) / nScan;
    if (denominator(b) <= 0.0) {
      double lo = a, hi = b;
      for (int k = 0; k < 200 && hi - lo > 1e-16; ++k) {
        const double mid = 0.5 * (lo + hi);
        (denominator(mid) > 0.0 ? lo : hi) = mid;
      }
      return lo;
    }
    a = b;
  }
  return std::numeric_limits<double>::infinity();
}

double MieGruneisen::hugoniotPressure(double eta) const {
  const double D = denominator(eta);
  return rho0 * C0 * C0 * eta / (D * D);
}

}  // namespace mgd
