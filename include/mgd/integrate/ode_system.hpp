// The continuous form of SPEC §3 along one path segment, for the error-controlled integrators:
//   s' = 2G (D' - Dp) + W s - s W,  Dp = (3/2) alphaDot s/seq                       (§3.5, Jaumann)
//   U' = (J/rho0) sigma:D + Qdot,   T' = -gamma0 T J' + (PhiDot + Qdot)/Cv          (§3.2, §3.3)
//   epsP' = Dp + W epsP - epsP W,   Phi' = (J/rho0) sigma_y(0; alphaDot, T, p) alphaDot  (or beta seq alphaDot)
// with p = p(J, U) (§3.1) evaluated at every state, so every output state is consistent.  The plastic
// rate depends on a discrete mode held constant between events (root functions):
//   Elastic: alphaDot = 0;  RateIndependent: alphaDot from the consistency condition (seq stays on
//   sigma_y at rate <= ep0);  Viscoplastic: alphaDot inverts sigma_y(alpha, alphaDot) = seq (JC overstress);
//   Melted: s = 0 (JC T* >= 1).
// Stress-controlled F components are states whose rates solve the affine condition on sigma'.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "mgd/integrate/integrator.hpp"

namespace mgd {

enum class PlasticMode { Elastic, RateIndependent, Viscoplastic, Melted };
std::string_view plasticModeName(PlasticMode m);

/// Energy control of a shock's rise: U' follows the Rayleigh line sigma_R(J), linear in J.
struct RayleighLine {
  double J0 = 1.0, J1 = 1.0, sigL0 = 0.0, sigL1 = 0.0;
  double sigma(double J) const { return sigL0 + (sigL1 - sigL0) * (J0 - J) / (J0 - J1); }
};

class OdeSystem {
 public:
  // State layout.
  static constexpr int kS = 0;      ///< 6: Cauchy deviator, Voigt xx yy zz yz xz xy, Pa
  static constexpr int kU = 6;      ///< J/kg
  static constexpr int kT = 7;      ///< K
  static constexpr int kA = 8;      ///< alpha, or xi = alpha^n in RateIndependent mode when n < 1
  static constexpr int kPhi = 9;    ///< J/kg
  static constexpr int kQ = 10;     ///< J/kg
  static constexpr int kEp = 11;    ///< 6: plastic strain, Voigt
  static constexpr int kFree = 17;  ///< free (stress-controlled) F components of the path frame

  OdeSystem(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation);

  int size() const { return kFree + static_cast<int>(plan_.freeComponents().size()); }
  PlasticMode mode() const { return mode_; }
  bool usesXi() const { return mode_ == PlasticMode::RateIndependent && xiN_ > 0.0; }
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
    Mat3 sdot, epdot;
    double Udot, Tdot, adot, phidot, qdot;
    Mat3 sigmaDotBase;  ///< for mixed control
  };
  Kinematics kinematics(double t, const double* y, const Eigen::VectorXd& freeRates) const;
  void rates(double t, const double* y, const Kinematics& k, Rates& r) const;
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
  double ep0_ = 0.0;
  bool hasRayleigh_ = false;
  RayleighLine rayleigh_;
  bool rateless_ = false;
  double etaMax_;
  double meltT_ = std::numeric_limits<double>::infinity();  ///< JC: where Melted begins
};

}  // namespace mgd
