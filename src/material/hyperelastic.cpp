#include "mgd/material/hyperelastic.hpp"

#include <cmath>

namespace mgd {

Mat3 unimodularWithDeviator(const Mat3& A, double guess) {
  const double I2 = -0.5 * ddot(A, A.transpose());
  const double detA = A.determinant();
  double x = guess;
  for (int k = 0; k < 50; ++k) {  // Newton on a cubic increasing for x > 0 near the root
    const double g = x * x * x + I2 * x + detA - 1.0;
    const double dg = 3.0 * x * x + I2;
    const double step = g / dg;
    x -= step;
    if (std::abs(step) <= 1e-16 * std::abs(x)) break;
  }
  return A + x * Mat3::Identity();
}

Mat3 logSpd(const Mat3& A) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(A);
  const Vec3 l = es.eigenvalues().array().log();
  return es.eigenvectors() * l.asDiagonal() * es.eigenvectors().transpose();
}

Mat3 henckyPlasticStrain(const Mat3& F, const Mat3& BeBar) {
  const double J = F.determinant();
  const Mat3 Bbar = std::pow(J, -2.0 / 3.0) * (F * F.transpose());
  return 0.5 * (logSpd(Bbar) - logSpd(BeBar));
}

}  // namespace mgd
