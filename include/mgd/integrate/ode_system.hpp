// The continuous form of SPEC §3 along one path segment, for the error-controlled integrators:
//   MGEOS:   s' = 2G (D' - Dp) + W s - s W,  Dp = (3/2) alphaDot s/seq              (§3.5, Jaumann)
//   HEMGEOS: Be_bar' = Lbar Be_bar + Be_bar Lbar^T - alphaDot I1 s/seq + c I,  s = G dev(Be_bar)/J
//            (Lbar = L - tr(L)/3 I; the plastic part is the rate form of Simo's return map, c keeps
//            det Be_bar = 1: the continuum limit of the incremental update)
//   G = G0 G(p, T, J)/G0 for SCGL/SL.
//   U' = (J/rho0) sigma:D + Qdot,   T' = -gamma0 T J' + (PhiDot + Qdot)/Cv          (§3.2, §3.3)
//   epsP' = Dp + W epsP - epsP W,   Phi' = (J/rho0) sigma_y(0; alphaDot, T, p) alphaDot  (or beta seq alphaDot)
// with p = p(J, U) (§3.1) evaluated at every state, so every output state is consistent.  The plastic
// rate depends on a discrete mode held constant between events (root functions):
//   Elastic: alphaDot = 0;  RateIndependent: alphaDot from the consistency condition (seq stays on
//   sigma_y at rate <= ep0);  Viscoplastic: alphaDot inverts sigma_y(alpha, alphaDot) = seq (JC overstress);
//   RateCapped: alphaDot from the consistency condition on sigma_y(alphaRate = inf) (SL above the
//   rate at which Y_T reaches Y_P);  Melted: s = 0 (JC T* >= 1).
// Stress-controlled F components are states whose rates solve the affine condition on sigma'.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "mgd/integrate/integrator.hpp"

namespace mgd {

enum class PlasticMode { Elastic, RateIndependent, Viscoplastic, RateCapped, Melted };
std::string_view plasticModeName(PlasticMode m);

/// Energy control of a shock's rise: U' follows the Rayleigh line sigma_R(J), linear in J.
struct RayleighLine {
  double J0 = 1.0, J1 = 1.0, sigL0 = 0.0, sigL1 = 0.0;
  double sigma(double J) const { return sigL0 + (sigL1 - sigL0) * (J0 - J) / (J0 - J1); }
};

class OdeSystem {
 public:
  // State layout.
  /// 6: Cauchy deviator (MGEOS, Pa) or Be_bar - I (HEMGEOS: the relative tolerance then acts on the
  /// elastic strain, not on the identity), Voigt xx yy zz yz xz xy
  static constexpr int kS = 0;
  static constexpr int kU = 6;      ///< J/kg
  static constexpr int kT = 7;      ///< K
  static constexpr int kA = 8;      ///< alpha, or xi = alpha^n in RateIndependent mode when n < 1
  static constexpr int kPhi = 9;    ///< J/kg
  static constexpr int kQ = 10;     ///< J/kg
  static constexpr int kEp = 11;    ///< 6: plastic strain, Voigt (MGEOS; HEMGEOS computes it from Be_bar)
  static constexpr int kFree = 17;  ///< free (stress-controlled) F components of the path frame

  OdeSystem(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation);

  int size() const { return kFree + static_cast<int>(plan_.freeComponents().size()); }
  PlasticMode mode() const { return mode_; }
  bool usesXi() const { return mode_ == PlasticMode::RateIndependent && xiN_ > 0.0; }
  bool hyperelastic() const { return hyper_; }
  void setRayleigh(const RayleighLine& r) { rayleigh_ = r; hasRayleigh_ = true; }
  void setRateless(bool r) { rateless_ = r; }  ///< IMEX: the part of the RHS without plastic flow

  /// Pack a point state (at time t) into y for the current mode; unpack y at t.
  void pack(const PointState& s, double t, double* y) const;
  PointState unpack(const double* y, double t) const;

  /// Pick the mode for the state y at t (on entry to a segment and after every event); may change y
  /// (alpha <-> xi, the melt jump s = 0).  `fired` is the index of the root function that fired (-1 on
  /// entry): at a threshold event the state sits on the threshold, so the crossing's direction, not a
  /// re-evaluation to round-off, decides.  Returns true if the mode changed.
  bool selectMode(double t, double* y, int fired = -1);

  /// y' = f(t, y); returns 0, or > 0 for a recoverable failure (the integrator cuts the step).
  int rhs(double t, const double* y, double* ydot) const;

  /// Root functions of the current mode (events), with their directions and what each means.
  int rootCount() const;
  void roots(double t, const double* y, double* g) const;
  std::vector<int> rootDirections() const;
  /// The root functions that end the run rather than change the mode (compression limit, T <= 0).
  bool rootIsFailure(int i) const;
  std::string rootFailureMessage(int i) const;

  /// The components the integrator carries (the others keep their values: PhysicsPlan skips).
  std::vector<int> activeComponents() const;

  /// Natural scale of each component, for absolute tolerances (atol_i = atol * scale_i).
  std::vector<double> scales() const;

 private:
  struct Kinematics {
    Mat3 F, D, W;
    double J, Jdot;
  };
  struct Rates {
    Mat3 stateDot;  ///< rate of the kS block (s' or Be_bar')
    Mat3 sdot;      ///< rate of the Cauchy deviator
    Mat3 epdot;
    double Udot, Tdot, adot, phidot, qdot, pdot;
    Mat3 sigmaDotBase;  ///< for mixed control
  };
  Kinematics kinematics(double t, const double* y, const Eigen::VectorXd& freeRates) const;
  void rates(double t, const double* y, const Kinematics& k, Rates& r) const;
  /// All rates for a given plastic rate alphaDot (xiDot when xi is carried); flowRate is the rate
  /// at which sigma_y is evaluated (0 in RateIndependent, inf in RateCapped, alphaDot otherwise).
  void flowRates(double t, const double* y, const Kinematics& k, double adot, double xiDot, double flowRate,
                 Rates& r) const;
  /// Cauchy deviator of the state (HEMGEOS: from Be_bar) and the current shear modulus.
  Mat3 deviatorOf(const double* y, const Kinematics& k) const;
  Mat3 elasticTensor(const double* y) const;  ///< HEMGEOS: Be_bar
  double shearModulus(const double* y, const Kinematics& k) const;
  FlowArgs flowArgs(const double* y, const Kinematics& k, double rate) const;
  double alphaOf(const double* y) const;
  /// Rates of the free (stress-controlled) F components that make the controlled stresses follow
  /// their targets, for the current mode.
  Eigen::VectorXd freeRates(double t, const double* y, bool& ok) const;
  double consistencyRate(double t, const double* y, const Kinematics& k, double& xiRate) const;

  const MGEOSModel& model_;
  const SegmentPlan& plan_;
  const RigidRotation& rot_;
  PlasticMode mode_ = PlasticMode::Elastic;
  double xiN_ = 0.0;          ///< n of the xi = alpha^n substitution (0: none)
  bool rateDependent_ = false;
  bool hasCap_ = false;       ///< the law has a finite RateRange::high (SL)
  bool hyper_ = false;        ///< HEMGEOSMaterial
  bool hasRayleigh_ = false;
  RayleighLine rayleigh_;
  bool rateless_ = false;
  double etaMax_;
  double meltT_ = std::numeric_limits<double>::infinity();  ///< JC: where Melted begins
};

}  // namespace mgd
