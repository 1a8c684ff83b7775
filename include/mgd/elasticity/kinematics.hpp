// Common vocabulary of the elasticity kinds (SPEC §3.5, §5): the motion as a kind reads it, over one
// step of `incremental` (StepKinematics, StepIncrements) or at one instant of the rate form
// (ElasticRateInputs), and what its elastic predictor and the radial return hand on.
#pragma once

#include "mgd/material/state.hpp"
#include "mgd/tensor.hpp"

namespace mgd {

/// Hughes-Winget incremental rotation Q = (I - dW/2)^-1 (I + dW/2): exactly orthogonal, so rigid
/// rotations rotate the stress and change no invariant (SPEC §3.5).
Mat3 hughesWinget(const Mat3& dW);

/// The strain and spin increments of a step from Fn to F1 (SPEC §5): the midpoint velocity gradient
/// dL = (F1 - Fn) Fmid^-1, or under nairnCompat's strainIncrement Delta F itself; Q the Hughes-Winget
/// rotation of dL's spin.
struct StepIncrements {
  Mat3 dD, dDdev, Q;
};
StepIncrements strainIncrements(const Mat3& Fn, const Mat3& F1, bool deltaF);

/// One step of `incremental` as the elasticity kind takes it: the start and end F of its update (the
/// motion's, or under nairnCompat's elasticOnlyF the 2015 code's F = I + elastic strain), their
/// determinants, and the increment dF applied to that F (I when the update follows the motion).
struct StepKinematics {
  Mat3 Fn, F1, dF;
  double Jn, J1;
};

/// Elastic predictor (SPEC §3.5): the trial deviator s (the deviator the update carries: Cauchy's, or
/// Kirchhoff's under nairnCompat), the modulus of the radial return, seq = seqTrial - 3 Greturn dAlpha,
/// and for the hyperelastic kind Be_bar_trial (identity for the hypoelastic one).
struct ElasticTrial {
  Mat3 s;
  Mat3 Be;
  double Greturn;
};

/// The outcome of the radial return that the kind turns into its stored state: dAlpha, the flow
/// direction n = s_trial/seq_trial (Dp dt = (3/2) dAlpha n), the returned deviator
/// devEnd = s_trial - 3 Greturn dAlpha n in the carried measure, and whether shear is stored at all
/// (G > 0 and the deviatoric response active).
struct ReturnedDeviator {
  double dAlpha;
  Mat3 flowDir;
  Mat3 devEnd;
  bool storesShear;
};

/// Mechanical work per unit initial mass over a step (SPEC §3.2), trapezoidal in the Cauchy pressure and
/// deviator: -(pn + p1)/2 (J1 - Jn)/rho0 + (Jn sn + J1 s1) : dD'/(2 rho0).
inline double trapezoidWork(const PointState& n, double rho0, double Jn, double J1, double p1, const Mat3& sEnd,
                            const StepIncrements& inc) {
  return -0.5 * (n.p + p1) * (J1 - Jn) / rho0 + 0.5 * ddot(Jn * n.s + J1 * sEnd, inc.dDdev) / rho0;
}

/// What the rate forms read at one instant: the rate of deformation D, its deviator D', the spin W,
/// J and J', the current shear modulus G = G0 (G/G0)(p, T, J), the plastic rate alphaDot and
/// Dp = (3/2) alphaDot s/seq.
struct ElasticRateInputs {
  const Mat3& D;
  const Mat3& Dd;
  const Mat3& W;
  double J, Jdot;
  double G;
  double adot;
  const Mat3& Dp;
};

}  // namespace mgd
