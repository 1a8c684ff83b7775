// An elasticity kind that lives in the tests (issue 18 item 6): the measure of "a new material kind is one
// elasticity type plus one line".  It is added to the Elasticity variant by the one line under MGD_TEST_LAW
// in include/mgd/elasticity/elasticity.hpp, which only the test build's library mgd_testlaw defines
// (tests/CMakeLists.txt); its nairnName is then a material type of the Material line there.  The shipped
// library and CLI do not have it.
//
// Hypoelasticity on the Kirchhoff deviator tau' = J s with the Jaumann rate (an objective rate of the
// Kirchhoff stress: Belytschko, Liu & Moran, Nonlinear Finite Elements for Continua and Structures (2000),
// ch. 3), J2 flow as MGEOSMaterial's:
//   rate form:    X = tau',  s = X/J,  X' = 2G (D' - Dp) + W X - X W,  s' = X'/J - (J'/J) s
//   incremental:  tau'_trial = Q tau'_n Q^T + 2G dev(dD) (Hughes-Winget Q), s_trial = tau'_trial/J1, and the
//                 radial return on the Cauchy level with 2G/J1 (the return of tau' by 2G, divided by J1)
// with the plastic strain epsP' = Dp + W epsP - epsP W carried.  In uniaxial strain F = diag(lambda, 1, 1)
// from rest, elastic: tau'_xx = (4/3) G ln(lambda), so s_xx = (4/3) G ln(lambda) / lambda where
// MGEOSMaterial's Cauchy-rate kind gives (4/3) G ln(lambda).
#pragma once

#include <string_view>

#include "mgd/elasticity/kinematics.hpp"
#include "mgd/material/conventions.hpp"

namespace mgd {

struct KirchhoffJaumannTest {
  static constexpr std::string_view name = "Kirchhoff-Jaumann (test kind)";
  static constexpr std::string_view nairnName = "KirchhoffJaumannTest";  ///< not a NairnMPM material
  static constexpr bool carriesPlasticStrain = true;

  static KirchhoffJaumannTest fromConventions(const NairnConventions& /*none apply*/) { return {}; }

  // ---- rate form: X = tau' = J s, carried as it is (Pa)
  Mat3 elasticState(const Mat3& block) const { return block; }
  Mat3 stateBlock(const PointState& st) const { return st.J() * st.s; }
  double stateScale(double K0) const { return 1e-2 * K0; }
  template <class Modulus>
  Mat3 deviator(const Mat3& X, double J, Modulus&& /*G*/) const { return X / J; }
  Mat3 stateRate(const Mat3& X, const Mat3& /*s*/, double /*seq*/, const ElasticRateInputs& in) const {
    return 2.0 * in.G * (in.Dd - in.Dp) + in.W * X - X * in.W;
  }
  Mat3 plasticStrainRate(const Mat3& epsP, const ElasticRateInputs& in) const {
    return in.Dp + in.W * epsP - epsP * in.W;
  }
  template <class RatioRate>
  Mat3 deviatorRate(const Mat3& /*X*/, const Mat3& Xdot, const Mat3& s, double /*G0*/, double /*ratio*/,
                    const ElasticRateInputs& in, RatioRate&& /*ratioRate*/) const {
    return Xdot / in.J - (in.Jdot / in.J) * s;
  }
  void unpack(const Mat3& /*X*/, const Mat3& /*F*/, const Mat3& epsP, PointState& st) const { st.plasticStrain = epsP; }

  // ---- incremental update: follows the motion
  StepKinematics stepKinematics(const PointState& n, const Mat3& F1, const Mat3* /*usavgDF*/) const {
    return {n.F, F1, Mat3::Identity(), n.F.determinant(), F1.determinant()};
  }
  StepIncrements increments(const StepKinematics& k) const { return strainIncrements(k.Fn, k.F1, false); }
  ElasticTrial predictor(const PointState& n, const StepKinematics& k, const StepIncrements& inc, double G) const {
    const Mat3 tauTrial = inc.Q * (k.Jn * n.s) * inc.Q.transpose() + 2.0 * G * inc.dDdev;
    return {tauTrial / k.J1, Mat3::Identity(), G / k.J1};
  }
  void store(const PointState& n, const StepKinematics& /*k*/, const StepIncrements& inc, const ElasticTrial& /*trial*/,
             const ReturnedDeviator& r, double /*G*/, double p1, bool /*usavgPass*/, PointState& out) const {
    out.plasticStrain = inc.Q * n.plasticStrain * inc.Q.transpose() + 1.5 * r.dAlpha * r.flowDir;
    out.s = r.devEnd;
    out.p = p1;
  }
  double work(const PointState& n, double rho0, const StepKinematics& k, const StepIncrements& inc, double p1,
              const Mat3& /*devEnd*/, const Mat3& sEnd) const {
    return trapezoidWork(n, rho0, k.Jn, k.J1, p1, sEnd, inc);
  }
  double kirchhoffSeq(const Mat3& devEnd, double J1) const { return J1 * vonMises(devEnd); }
};

}  // namespace mgd
