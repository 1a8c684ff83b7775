#include "mgd/integrate/path_constraints.hpp"

#include <sstream>

namespace mgd {

Eigen::VectorXd PathConstraints::freeOf(const Mat3& Fpath) const {
  const auto& freeF = freeComponents();
  Eigen::VectorXd x(static_cast<Eigen::Index>(freeF.size()));
  for (std::size_t j = 0; j < freeF.size(); ++j) x[static_cast<Eigen::Index>(j)] = Fpath(freeF[j] / 3, freeF[j] % 3);
  return x;
}

void PathConstraints::setFree(Mat3& Fpath, const Eigen::VectorXd& x) const {
  const auto& freeF = freeComponents();
  for (std::size_t j = 0; j < freeF.size(); ++j) Fpath(freeF[j] / 3, freeF[j] % 3) = x[static_cast<Eigen::Index>(j)];
}

Mat3 PathConstraints::pathFrame(const Mat3& a, double t) const {
  const Mat3 R = rot_.R(t);
  return R.transpose() * a * R;
}

Eigen::VectorXd PathConstraints::controlled(const Mat3& sigmaPath) const {
  const auto& sIdx = controlledStress();
  Eigen::VectorXd c(static_cast<Eigen::Index>(sIdx.size()));
  for (std::size_t j = 0; j < sIdx.size(); ++j)
    c[static_cast<Eigen::Index>(j)] = voigt(sigmaPath, static_cast<std::size_t>(sIdx[j]));
  return c;
}

Eigen::VectorXd PathConstraints::targets(double t) const {
  Eigen::VectorXd v(static_cast<Eigen::Index>(size()));
  for (std::size_t j = 0; j < size(); ++j) v[static_cast<Eigen::Index>(j)] = plan_.stressTarget(j, t);
  return v;
}

Eigen::VectorXd PathConstraints::targetRates() const {
  const double d = plan_.tEnd() - plan_.tStart();
  Eigen::VectorXd v(static_cast<Eigen::Index>(size()));
  for (std::size_t j = 0; j < size(); ++j)
    v[static_cast<Eigen::Index>(j)] = d > 0.0 ? (plan_.stressTarget(j, plan_.tEnd()) - plan_.stressTarget(j, plan_.tStart())) / d : 0.0;
  return v;
}

std::string PathConstraints::failureMessage(const Eigen::VectorXd& r) const {
  const auto& sIdx = controlledStress();
  std::ostringstream o;
  o.precision(6);
  o << "mixed-control stress solve did not converge (";
  for (std::size_t j = 0; j < sIdx.size(); ++j)
    o << (j ? ", " : "") << kStressNames[static_cast<std::size_t>(sIdx[j])] << " residual "
      << r[static_cast<Eigen::Index>(j)] * 1e-6 << " MPa";
  o << "); the prescribed stresses may be unreachable with the prescribed F components";
  return o.str();
}

}  // namespace mgd
