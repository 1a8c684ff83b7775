// HEMGEOSMaterial's elasticity (SPEC §3.5; Simo & Hughes, Computational Inelasticity (1998) §9.2-9.3):
// multiplicative plasticity with the isochoric elastic left Cauchy-Green tensor Be_bar (det = 1) and
// its neo-Hookean Kirchhoff deviator tau' = G dev(Be_bar), s = tau'/J,
//   Be_bar' = Lbar Be_bar + Be_bar Lbar^T - alphaDot I1 s/seq + c I     (rate form; Lbar = L - tr(L)/3 I,
//             c keeps det Be_bar = 1: the continuum limit of the incremental update)
//   Be_bar_trial = fbar Be_bar_n fbar^T, fbar = (J1/Jn)^(-1/3) F1 Fn^-1, then the radial return
//             (Simo & Hughes Box 9.1) with Simo & Miehe's volume-preserving correction (eq. 9.3.33)
// and the plastic strain ln V - ln Ve derived from it.  Under nairnCompat: NairnMPM HEAD's return.
#pragma once

#include <string_view>

#include "mgd/elasticity/kinematics.hpp"
#include "mgd/material/conventions.hpp"

namespace mgd {

/// The Cauchy deviator of HEMGEOS: s = tau'/J = G dev(Be_bar)/J (G already scaled by G(p,T)/G0).
inline Mat3 hyperelasticDeviator(const Mat3& BeBar, double G, double J) { return (G / J) * dev(BeBar); }

/// Be_bar with a given deviator A (tr A = 0) and det = 1: A + x I with x the root of det(A + x I) = 1,
/// x^3 + I2(A) x + det(A) - 1 = 0 with I2 = -tr(A^2)/2 (Simo & Miehe's volume-preserving correction
/// of the return map, Simo & Hughes eq. 9.3.33).  `guess` is tr(Be_bar_trial)/3.
Mat3 unimodularWithDeviator(const Mat3& A, double guess);

/// Logarithmic plastic strain ln V - ln Ve = (ln Bbar - ln Be_bar)/2, with Bbar = J^(-2/3) F F^T.
Mat3 henckyPlasticStrain(const Mat3& F, const Mat3& BeBar);

/// Symmetric positive-definite matrix logarithm.
Mat3 logSpd(const Mat3& A);

struct NeoHookeanBbar {
  static constexpr std::string_view name = "neo-Hookean Be_bar";
  static constexpr std::string_view nairnName = "HEMGEOSMaterial";  ///< the Material line's type
  /// HEMGEOSMaterial's EOS options: UJOption (the tension branch) and Kmax (the bulk-modulus cap).
  static constexpr bool eosTensionOptions = true;
  static constexpr bool carriesPlasticStrain = false;  ///< ln V - ln Ve follows from Be_bar

  /// nairnCompat's kirchhoff: NairnMPM HEAD's return (mu_bar on the Cauchy level, Be corrected without J^(5/3)).
  bool headReturn = false;

  static NeoHookeanBbar fromConventions(const NairnConventions& nc) { return {.headReturn = nc.kirchhoff}; }

  // ---- rate form (OdeSystem): the elastic state X is Be_bar, carried as Be_bar - I (the relative
  // tolerance then acts on the elastic strain, not on the identity)
  Mat3 elasticState(const Mat3& block) const { return block + Mat3::Identity(); }
  Mat3 stateBlock(const PointState& st) const { return st.Be - Mat3::Identity(); }
  /// Absolute scale of the block: a 1 % elastic strain.
  double stateScale(double /*K0*/) const { return 1e-2; }
  /// s = G dev(Be_bar)/J with the current modulus G().
  template <class Modulus>
  Mat3 deviator(const Mat3& X, double J, Modulus&& G) const { return hyperelasticDeviator(X, G(), J); }
  /// Be_bar' = Lbar Be_bar + Be_bar Lbar^T - (P - c I), P = alphaDot I1 s/seq, c = tr(Be_bar^-1 P)/tr(Be_bar^-1).
  Mat3 stateRate(const Mat3& X, const Mat3& s, double seq, const ElasticRateInputs& in) const;
  /// Not integrated: zero.
  Mat3 plasticStrainRate(const Mat3& /*epsP*/, const ElasticRateInputs& /*in*/) const { return Mat3::Zero(); }
  /// s' of s = G0 (G/G0)(p, T, J) dev(Be_bar)/J: (G0/J) ((G/G0)' dev(Be_bar) + (G/G0) dev(Be_bar')) - (J'/J) s,
  /// with (G/G0)' = ratioRate().
  template <class RatioRate>
  Mat3 deviatorRate(const Mat3& X, const Mat3& Xdot, const Mat3& s, double G0, double ratio,
                    const ElasticRateInputs& in, RatioRate&& ratioRate) const {
    const double ratioDot = ratioRate();
    const Mat3 devX = dev(X);
    return (G0 / in.J) * (ratioDot * devX + ratio * dev(Xdot)) - (in.Jdot / in.J) * s;
  }
  /// The state's Be_bar = X and its plastic strain ln V - ln Ve.
  void unpack(const Mat3& X, const Mat3& F, const Mat3& /*epsP*/, PointState& st) const {
    st.Be = X;
    st.plasticStrain = henckyPlasticStrain(F, st.Be);
  }

  // ---- incremental update (MGEOSModel::incrementalStep, SPEC §5): the update follows the motion
  StepKinematics stepKinematics(const PointState& n, const Mat3& F1, const Mat3* usavgDF) const;
  StepIncrements increments(const StepKinematics& k) const { return strainIncrements(k.Fn, k.F1, false); }
  /// Be_bar_trial = fbar Be_bar_n fbar^T, s = G dev(Be_bar_trial)/J1; the return scales tau' by the same
  /// factor as Be_bar's deviator, with mu_bar = G tr(Be_bar_trial)/3, so on the Cauchy level
  /// Greturn = mu_bar/J1 (NairnMPM HEAD, headReturn: the Kirchhoff-level mu_bar, notes §4.3 step 8).
  ElasticTrial predictor(const PointState& n, const StepKinematics& k, const StepIncrements& inc, double G) const;
  /// The stored state after the return: Be_bar, its plastic strain, s and p.
  void store(const PointState& n, const StepKinematics& k, const StepIncrements& inc, const ElasticTrial& trial,
             const ReturnedDeviator& r, double G, double p1, bool usavgPass, PointState& out) const;
  /// Mechanical work of the step (SPEC §3.2): trapezoidal.
  double work(const PointState& n, double rho0, const StepKinematics& k, const StepIncrements& inc, double p1,
              const Mat3& /*devEnd*/, const Mat3& sEnd) const {
    return trapezoidWork(n, rho0, k.Jn, k.J1, p1, sEnd, inc);
  }
  /// von Mises of the Kirchhoff deviator, J1 seq (NairnMPM's dissipation, notes §3.1).
  double kirchhoffSeq(const Mat3& devEnd, double J1) const { return J1 * vonMises(devEnd); }
};

}  // namespace mgd
