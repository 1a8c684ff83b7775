#include "mgd/elasticity/kinematics.hpp"

namespace mgd {

Mat3 hughesWinget(const Mat3& dW) {
  const Mat3 I = Mat3::Identity();
  return (I - 0.5 * dW).inverse() * (I + 0.5 * dW);
}

StepIncrements strainIncrements(const Mat3& Fn, const Mat3& F1, bool deltaF) {
  const Mat3 dF = F1 - Fn;
  const Mat3 dL = deltaF ? dF : Mat3(dF * (0.5 * (F1 + Fn)).inverse());
  StepIncrements inc;
  inc.dD = sym(dL);
  inc.dDdev = dev(inc.dD);
  inc.Q = hughesWinget(skew(dL));
  return inc;
}

}  // namespace mgd
