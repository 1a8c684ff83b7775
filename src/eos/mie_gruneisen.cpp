#include "mgd/eos/mie_gruneisen.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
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
  // D(eta) = 1 - S1 eta - S2 eta^2 - S3 eta^3 is a cubic with D(0) = 1: between consecutive critical
  // points (roots of D') it is monotone, so the first piece of (0, 1] where D reaches 0 holds the limit
  // (a double root, D touching 0 at a critical point, counts too).  Bisection to round-off.
  std::vector<double> knots = {0.0};
  const double a = -3.0 * S3, b = -2.0 * S2, c = -S1;  // D'(eta) = a eta^2 + b eta + c
  if (a != 0.0) {
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) {
      const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      for (double r : {q / a, q != 0.0 ? c / q : std::numeric_limits<double>::quiet_NaN()})
        if (r > 0.0 && r < 1.0) knots.push_back(r);
    }
  } else if (b != 0.0) {
    const double r = -c / b;
    if (r > 0.0 && r < 1.0) knots.push_back(r);
  }
  std::sort(knots.begin(), knots.end());
  knots.push_back(1.0);
  for (std::size_t i = 1; i < knots.size(); ++i) {
    double lo = knots[i - 1], hi = knots[i];
    if (denominator(hi) > 0.0) continue;
    for (int k = 0; k < 200 && hi - lo > 0.0; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (mid == lo || mid == hi) break;
      (denominator(mid) > 0.0 ? lo : hi) = mid;
    }
    return lo;
  }
  return std::numeric_limits<double>::infinity();
}

double MieGruneisen::hugoniotPressure(double eta) const {
  const double D = denominator(eta);
  return rho0 * C0 * C0 * eta / (D * D);
}

}  // namespace mgd
