#include "mgd/elasticity/neo_hookean_bbar.hpp"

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

Mat3 NeoHookeanBbar::stateRate(const Mat3& X, const Mat3& s, double seq, const ElasticRateInputs& in) const {
  const Mat3 Lbar = in.D + in.W - (in.D.trace() / 3.0) * Mat3::Identity();
  Mat3 Xdot = Lbar * X + X * Lbar.transpose();
  if (in.adot > 0.0 && seq > 0.0) {
    const Mat3 P = (in.adot * X.trace() / seq) * s;
    const Mat3 Xinv = X.inverse();
    const double c = (Xinv * P).trace() / Xinv.trace();
    Xdot -= P - c * Mat3::Identity();
  }
  return Xdot;
}

StepKinematics NeoHookeanBbar::stepKinematics(const PointState& n, const Mat3& F1, const Mat3* /*usavgDF*/) const {
  StepKinematics k;
  k.dF = Mat3::Identity();
  k.Fn = n.F;
  k.F1 = F1;
  k.Jn = k.Fn.determinant();
  k.J1 = k.F1.determinant();
  return k;
}

ElasticTrial NeoHookeanBbar::predictor(const PointState& n, const StepKinematics& k, const StepIncrements& /*inc*/,
                                       double G) const {
  // The isochoric relative deformation gradient fbar = (J1/Jn)^(-1/3) F1 Fn^-1 (Simo & Hughes Box 9.1).
  ElasticTrial t{Mat3::Zero(), Mat3::Identity(), G};
  const Mat3 fbar = std::cbrt(k.Jn / k.J1) * (k.F1 * n.F.inverse());
  t.Be = fbar * n.Be * fbar.transpose();
  t.s = hyperelasticDeviator(t.Be, G, k.J1);
  t.Greturn = G * t.Be.trace() / 3.0 / k.J1;
  if (headReturn) t.Greturn *= k.J1;
  return t;
}

void NeoHookeanBbar::store(const PointState& /*n*/, const StepKinematics& k, const StepIncrements& /*inc*/,
                           const ElasticTrial& trial, const ReturnedDeviator& r, double G, double p1,
                           bool /*usavgPass*/, PointState& out) const {
  const Mat3& BeTrial = trial.Be;
  if (!r.storesShear) {
    out.Be = Mat3::Identity();  // no shear stiffness: nothing elastic is stored
  } else if (r.dAlpha == 0.0) {
    out.Be = BeTrial;
  } else if (headReturn) {
    // NairnMPM HEAD (notes §4.3 step 8, §7.3): Be = Be_trial - 2 lambda Ie1bar n with lambda solved
    // on the Cauchy level, i.e. the Be correction lacks the J^(5/3) of the stress correction (the
    // stress written is on the yield surface, the Be kept is below it).
    // With Be_bar = Be/J^(2/3): Be_bar = Be_bar_trial - 3 dAlpha (tr Be_bar_trial/3) flowDir / J^(2/3),
    // not renormalised (NairnMPM does not restore det Be).
    out.Be = BeTrial - (r.dAlpha * BeTrial.trace() / std::cbrt(k.J1 * k.J1)) * r.flowDir;
  } else {
    // Consistent with the stress: dev(Be_bar) = J s/G exactly, det Be_bar = 1.
    out.Be = unimodularWithDeviator((k.J1 / G) * r.devEnd, BeTrial.trace() / 3.0);
  }
  out.plasticStrain = henckyPlasticStrain(out.F, out.Be);  // out.F: the motion's F1
  out.s = r.devEnd;
  out.p = p1;
}

}  // namespace mgd
