#include "mgd/eos/mie_gruneisen.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
#include <limits>

namespace mgd {

namespace {
/// The uncapped compression branch f(eta) = eta (1 - g eta/2)/D^2 and its slope df/deta.
struct Branch {
  double f, df;
};
Branch compressionBranch(const MieGruneisen& e, double eta) {
  // d/deta [eta (1 - g eta/2) / D^2] = [(1 - g eta) D - 2 eta (1 - g eta/2) D'] / D^3
  const double D = e.denominator(eta);
  const double dD = -(e.S1 + eta * (2.0 * e.S2 + 3.0 * e.S3 * eta));
  const double num = (1.0 - e.gamma0 * eta) * D - 2.0 * eta * (1.0 - 0.5 * e.gamma0 * eta) * dD;
  return {eta * (1.0 - 0.5 * e.gamma0 * eta) / (D * D), num / (D * D * D)};
}
}  // namespace

double MieGruneisen::coldPressure(double J) const {
  const double eta = 1.0 - J;
  const double K0v = rho0 * C0 * C0;
  if (eta <= 0.0) {  // tension (SPEC §3.1; UJOption, see the header)
    if (tensionLaw == 0) return -0.5 * K0v * (J - 1.0 / J);
    if (tensionLaw == 2) return -K0v * std::log(J) / J;
    return K0v * eta;
  }
  if (eta > etaCap) {  // capped bulk modulus: K = Kmax K0
    const double Jcap = 1.0 - etaCap;
    return K0v * compressionBranch(*this, etaCap).f + Kmax * K0v * std::log(Jcap / J);
  }
  return K0v * compressionBranch(*this, eta).f;
}

double MieGruneisen::dPressure_dJ(double J) const {
  const double eta = 1.0 - J;
  const double K0v = rho0 * C0 * C0;
  if (eta <= 0.0) {
    if (tensionLaw == 0) return -0.5 * K0v * (1.0 + 1.0 / (J * J));
    if (tensionLaw == 2) return -K0v * (1.0 - std::log(J)) / (J * J);
    return -K0v;
  }
  if (eta > etaCap) return -Kmax * K0v / J;
  return -K0v * compressionBranch(*this, eta).df;  // dp/dJ = -dp/deta
}

double MieGruneisen::bulkModulusRatio(double eta) const {
  return (1.0 - eta) * compressionBranch(*this, eta).df;
}

void MieGruneisen::capBulkModulus(double KmaxRatio) {
  Kmax = KmaxRatio;
  etaCap = std::numeric_limits<double>::infinity();
  if (!(KmaxRatio > 1.0)) return;
  // K/K0 starts at 1 and grows without bound towards the singularity (or towards J -> 0): bisect the
  // first crossing of Kmax, scanning in small steps so a non-monotone stretch is not skipped.
  const double top = std::min(etaSingular(), 1.0);
  double lo = 0.0;
  const int n = 1000;
  for (int i = 1; i <= n; ++i) {
    double hi = top * i / n;
    if (i == n) hi = top * (1.0 - 1e-12);
    const double r = bulkModulusRatio(hi);
    if (!(r < KmaxRatio)) {
      for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        if (mid == lo || mid == hi) break;
        (bulkModulusRatio(mid) < KmaxRatio ? lo : hi) = mid;
      }
      etaCap = lo;
      return;
    }
    lo = hi;
  }
  etaCap = lo;
}

double MieGruneisen::etaMax() const {
  if (etaCap < std::numeric_limits<double>::infinity()) return std::numeric_limits<double>::infinity();
  return etaSingular();
}

double MieGruneisen::etaSingular() const {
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
