#include "mgd/elasticity/hypoelastic_jaumann.hpp"

namespace mgd {

StepKinematics HypoelasticJaumann::stepKinematics(const PointState& n, const Mat3& F1, const Mat3* usavgDF) const {
  // nairnCompat (elasticOnlyF): the 2015 code rebuilds F_n from its stored strains (notes §2.2 steps 2-3), and
  // in its 3D runs that F_n is I + (elastic strain) only: the plastic strain is left out. Its archives show
  // it (README of reference/nairnmpm; test NairnMPM2015Data.*). It then takes F_{n+1} = dF F_n, Delta F =
  // F_{n+1} - F_n, J = det F_{n+1}, and its elastic strain becomes F_{n+1} - I - (plastic increment).
  // So F_2015 = F - D with D_{n+1} = dF D_n + d eps_p, carried here in plasticStrain.  dF is the motion's
  // F1 Fn^-1, or a USAVG pass's own.
  StepKinematics k;
  k.dF = elasticOnlyF ? (usavgDF ? *usavgDF : Mat3(F1 * n.F.inverse())) : Mat3::Identity();
  k.Fn = elasticOnlyF ? Mat3(n.F - n.plasticStrain) : n.F;
  k.F1 = elasticOnlyF ? Mat3(k.dF * k.Fn) : F1;
  k.Jn = k.Fn.determinant();
  k.J1 = k.F1.determinant();
  return k;
}

ElasticTrial HypoelasticJaumann::predictor(const PointState& n, const StepKinematics& k, const StepIncrements& inc,
                                           double G) const {
  // The deviator carried is Cauchy's (SPEC) or Kirchhoff's (nairnCompat, tau' = J s).
  const double Jscale_n = kirchhoffDeviator ? k.Jn : 1.0;
  const Mat3 devStart = Jscale_n * n.s;
  ElasticTrial t{Mat3::Zero(), Mat3::Identity(), G};
  t.s = inc.Q * devStart * inc.Q.transpose() + 2.0 * G * inc.dDdev;
  return t;
}

void HypoelasticJaumann::store(const PointState& n, const StepKinematics& k, const StepIncrements& inc,
                               const ElasticTrial& /*trial*/, const ReturnedDeviator& r, double /*G*/, double p1,
                               bool usavgPass, PointState& out) const {
  // out.F is the motion's F1.
  if (elasticOnlyF) {
    // nairnCompat: plasticStrain holds F - F_2015 (the part the 2015 code's F leaves out), carried by dF.
    out.plasticStrain = k.dF * n.plasticStrain + 1.5 * r.dAlpha * r.flowDir;
    // A USAVG pass's dF is the MPM's, not the motion's: the difference F1 - dF F0 (the 2015 code's
    // kinematic drift, O(dt^2) per step) is part of what its F leaves out.
    if (usavgPass) out.plasticStrain += out.F - k.dF * n.F;
  } else {
    out.plasticStrain = inc.Q * n.plasticStrain * inc.Q.transpose() + 1.5 * r.dAlpha * r.flowDir;
  }
  // nairnCompat (MGEOS): that code stores tau'/rho0 and J p/rho0 and archives them times rho0/J with the
  // J of its F after the step (elastic strain updated), not the J1 its pressure used.
  const double Jend = elasticOnlyF ? Mat3(out.F - out.plasticStrain).determinant() : k.J1;
  out.s = kirchhoffDeviator ? Mat3(r.devEnd / Jend) : r.devEnd;
  out.p = elasticOnlyF ? p1 * k.J1 / Jend : p1;
}

double HypoelasticJaumann::work(const PointState& n, double rho0, const StepKinematics& k, const StepIncrements& inc,
                                double p1, const Mat3& devEnd, const Mat3& sEnd) const {
  if (deltaFStrain) {
    // NairnMPM's -Pbar delV with P = J p/rho0, delV = 1 - Jn/J1, and 1/2 (tau_n + tau_1):dEps/rho0, devEnd the
    // deviator the update carried (tau' under kirchhoffDeviator, else s).
    const double delV = 1.0 - k.Jn / k.J1;
    const Mat3 tauEnd = kirchhoffDeviator ? devEnd : Mat3(k.J1 * devEnd);
    return -0.5 * (k.Jn * n.p + k.J1 * p1) / rho0 * delV + 0.5 * ddot(k.Jn * n.s + tauEnd, inc.dD) / rho0;
  }
  return trapezoidWork(n, rho0, k.Jn, k.J1, p1, sEnd, inc);
}

}  // namespace mgd
