// MGEOSMaterial's elasticity (SPEC §3.5): objective hypoelasticity on the Cauchy deviator s,
//   s' = 2G (D' - Dp) + W s - s W                          (Jaumann rate; rate form)
//   s1 = Q sn Q^T + 2G dev(dD), Q = Hughes-Winget(dW)      (incremental update, SPEC §5)
// with the plastic strain epsP' = Dp + W epsP - epsP W carried beside it.  Under nairnCompat it follows
// NairnMPM 2015's hypoelastic update (notes/nairnmpm-implementation.md §2.2-2.3): the Kirchhoff deviator
// tau' = J s carried and yield on ||tau'||, Delta F as the strain increment, the 2015 F = I + elastic
// strain, and the USAVG step of two half-step passes (README "Agreement with the 2015 code").
#pragma once

#include <string_view>

#include "mgd/elasticity/kinematics.hpp"
#include "mgd/material/conventions.hpp"

namespace mgd {

struct HypoelasticJaumann {
  static constexpr std::string_view name = "hypoelastic Jaumann";
  static constexpr std::string_view nairnName = "MGEOSMaterial";  ///< the Material line's type
  /// The rate form integrates epsP (the hyperelastic kind derives it from its elastic state).
  static constexpr bool carriesPlasticStrain = true;

  // NairnMPM 2015's conventions (NairnConventions of the same names, README "How this differs from NairnMPM").
  bool kirchhoffDeviator = false;  ///< kirchhoff: tau' = J s carried, yield on ||tau'||
  bool deltaFStrain = false;       ///< strainIncrement: Delta F as the strain increment, NairnMPM's volumetric work
  bool elasticOnlyF = false;       ///< elasticOnlyF: the 2015 code's F = I + elastic strain, and its archive J
  bool usavg = false;              ///< usavg: the 2015 code's step of two half-step passes

  static HypoelasticJaumann fromConventions(const NairnConventions& nc) {
    return {.kirchhoffDeviator = nc.kirchhoff, .deltaFStrain = nc.strainIncrement, .elasticOnlyF = nc.elasticOnlyF,
            .usavg = nc.usavg};
  }

  // ---- rate form (OdeSystem): the elastic state X is the Cauchy deviator s, carried as it is (Pa)
  Mat3 elasticState(const Mat3& block) const { return block; }
  Mat3 stateBlock(const PointState& st) const { return st.s; }
  /// Absolute scale of the block: the deviator of a 1 % strain, K0/100.
  double stateScale(double K0) const { return 1e-2 * K0; }
  /// s = X: the modulus is not needed.
  template <class Modulus>
  Mat3 deviator(const Mat3& X, double /*J*/, Modulus&& /*G*/) const { return X; }
  /// s' = 2G (D' - Dp) + W s - s W (SPEC §3.5, Jaumann rate).
  Mat3 stateRate(const Mat3& /*X*/, const Mat3& s, double /*seq*/, const ElasticRateInputs& in) const {
    return 2.0 * in.G * (in.Dd - in.Dp) + in.W * s - s * in.W;
  }
  /// epsP' = Dp + W epsP - epsP W.
  Mat3 plasticStrainRate(const Mat3& epsP, const ElasticRateInputs& in) const {
    return in.Dp + in.W * epsP - epsP * in.W;
  }
  /// s' = X'.
  template <class RatioRate>
  Mat3 deviatorRate(const Mat3& /*X*/, const Mat3& Xdot, const Mat3& /*s*/, double /*G0*/, double /*ratio*/,
                    const ElasticRateInputs& /*in*/, RatioRate&& /*ratioRate*/) const {
    return Xdot;
  }
  /// The state's plastic strain: the integrated epsP.
  void unpack(const Mat3& /*X*/, const Mat3& /*F*/, const Mat3& epsP, PointState& st) const {
    st.plasticStrain = epsP;
  }

  // ---- incremental update (MGEOSModel::incrementalStep, SPEC §5)
  /// The step from n to the motion's F1; usavgDF: a USAVG pass's increment (null for a whole step).
  StepKinematics stepKinematics(const PointState& n, const Mat3& F1, const Mat3* usavgDF) const;
  StepIncrements increments(const StepKinematics& k) const { return strainIncrements(k.Fn, k.F1, deltaFStrain); }
  /// s_trial = Q devStart Q^T + 2G dev(dD), devStart = sn (or tau'_n = Jn sn); Greturn = G.
  ElasticTrial predictor(const PointState& n, const StepKinematics& k, const StepIncrements& inc, double G) const;
  /// The stored state after the return: epsP, s (= tau'/J under kirchhoffDeviator) and p.
  void store(const PointState& n, const StepKinematics& k, const StepIncrements& inc, const ElasticTrial& trial,
             const ReturnedDeviator& r, double G, double p1, bool usavgPass, PointState& out) const;
  /// Mechanical work of the step (SPEC §3.2); under deltaFStrain NairnMPM's.
  double work(const PointState& n, double rho0, const StepKinematics& k, const StepIncrements& inc, double p1,
              const Mat3& devEnd, const Mat3& sEnd) const;
  /// von Mises of the Kirchhoff deviator stored, tau' (NairnMPM's dissipation, notes §3.1).
  double kirchhoffSeq(const Mat3& devEnd, double J1) const {
    return kirchhoffDeviator ? vonMises(devEnd) : J1 * vonMises(devEnd);
  }
};

}  // namespace mgd
