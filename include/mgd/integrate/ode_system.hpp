// The continuous form of SPEC §3 along one path segment, for the error-controlled integrators:
//   X' of the elasticity kind's elastic state X (elasticity/, the kind's rate form), Dp = (3/2) alphaDot s/seq:
//     hypoelastic Jaumann (MGEOS): X = s,      s' = 2G (D' - Dp) + W s - s W                      (§3.5)
//     neo-Hookean (HEMGEOS):      X = Be_bar, Be_bar' = Lbar Be_bar + Be_bar Lbar^T - alphaDot I1 s/seq + c I,
//                                 s = G dev(Be_bar)/J  (Lbar = L - tr(L)/3 I; the plastic part is the rate
//                                 form of Simo's return map, c keeps det Be_bar = 1)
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
// A superposed rigid rotation R(t) (F = R Fb) is applied in closed form: the state is carried in the path
// frame (X_b = R^T X R, where these rates are the unrotated path's), and pack/unpack rotate it.  In the lab
// frame the integrator would follow the rotation itself, its phase error growing with the turns made.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mgd/integrate/integrator.hpp"
#include "mgd/integrate/path_constraints.hpp"

namespace mgd {

enum class PlasticMode { Elastic, RateIndependent, Viscoplastic, RateCapped, Melted };
std::string_view plasticModeName(PlasticMode m);
/// The modes in which the material flows plastically (alphaDot > 0).
inline bool isFlowing(PlasticMode m) {
  return m == PlasticMode::RateIndependent || m == PlasticMode::Viscoplastic || m == PlasticMode::RateCapped;
}

/// The events (root functions) of the continuous integrators.  Each mode has a table of them
/// (OdeSystem::events): a guard g(t, y) whose crossing in `direction` fires the event; the mode's
/// inside is direction * g < 0.  A failure event ends the run; any other hands over to `target`.
enum class EventKind {
  CompressionLimit,  ///< eta reaches eta_max (failure)
  ZeroTemperature,   ///< T reaches 0 K (failure)
  YieldOnset,        ///< Elastic: seq - sigma_y(static) rises through 0
  Unloading,         ///< RateIndependent: the consistency rate falls through 0
  FasterThanStatic,  ///< RateIndependent: the consistency rate exceeds RateRange::low
  StaticSurface,     ///< Viscoplastic: seq falls to the static flow stress
  CappedSurface,     ///< Viscoplastic: seq reaches the capped flow stress (SL)
  SlowerThanCap,     ///< RateCapped: the consistency rate falls below RateRange::high
  Melt,              ///< JC: T reaches the melt threshold
  Solidify,          ///< Melted: T falls below it
  FlowRunaway,       ///< stress control, plastic: alpha-dot x the segment's duration exceeds kRunawayStrain (failure)
};
struct ModeEvent {
  EventKind kind;
  std::string_view name;
  int direction;       ///< +1: fires when g rises through 0, -1: when it falls through 0
  bool failure;
  PlasticMode target;  ///< the mode handed over to (re-checked against its own guards)
};

/// One invariant found violated after an accepted step.
struct InvariantViolation {
  std::string name;
  double amount = 0.0;
  double limit = 0.0;
};

/// The continuous integrators treat Johnson-Cook melt as reached when the thermal factor
/// Theta = 1 - T*^m falls to this value: the viscoplastic flow is infinitely stiff as Theta -> 0 and
/// the deviator left (Theta sigma_y0, < 1 MPa for copper) is dropped.  `incremental` melts at T* = 1.
/// (verify allows rows near the band that deviator.)
inline constexpr double kMeltTheta = 1e-3;

class OdeSystem {
 public:
  // State layout.
  /// 6: the elasticity kind's state block (its stateBlock): the Cauchy deviator (hypoelastic, Pa) or
  /// Be_bar - I (neo-Hookean: the relative tolerance then acts on the elastic strain, not on the
  /// identity), Voigt xx yy zz yz xz xy
  static constexpr int kS = 0;
  static constexpr int kU = 6;      ///< J/kg
  static constexpr int kT = 7;      ///< K
  static constexpr int kA = 8;      ///< alpha, or xi = alpha^n in RateIndependent mode when n < 1
  static constexpr int kPhi = 9;    ///< J/kg
  static constexpr int kQ = 10;     ///< J/kg
  static constexpr int kEp = 11;    ///< 6: plastic strain, Voigt (a kind that carriesPlasticStrain; else unused)
  static constexpr int kFree = 17;  ///< free (stress-controlled) F components of the path frame

  OdeSystem(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation);

  int size() const { return kFree + static_cast<int>(plan_.freeComponents().size()); }
  bool mixedControl() const { return !plan_.freeComponents().empty(); }  ///< stress targets in force
  PlasticMode mode() const { return mode_; }
  /// Back to the mode a saved state was packed in (a rejected step restarts there).
  void restoreMode(PlasticMode m) { mode_ = m; }
  bool usesXi() const { return usesXiIn(mode_); }
  /// A shock's rise: U held on the Rayleigh line by heat (PathConstraints).
  void setRayleigh(const RayleighLine& r) { constraints_.setRayleigh(r); }

  /// Pack a point state (at time t) into y for the current mode; unpack y at t.
  void pack(const PointState& s, double t, double* y) const;
  PointState unpack(const double* y, double t) const;

  /// Tolerance the invariants and the surface events are tied to (issue 8): the integrator's rtol.
  void setTolerance(double rtol, double atol);
  double invariantTolerance() const { return invariantTol_; }

  /// Pick the mode for the state y at t (on entry to a segment and after every event); may change y
  /// (alpha <-> xi, the melt jump s = 0).  `fired` are the (non-failure) events that fired, empty on
  /// entry: the state sits on their thresholds, so their targets are the candidates; a candidate is
  /// taken only if every exit guard of it is on its inside (else its guard's target is tried).
  /// Returns true if the mode changed.
  bool selectMode(double t, double* y, const std::vector<EventKind>& fired = {});
  /// Switch to mode `next`, applying its state map to y (alpha <-> xi = alpha^n; entering Melted: s = 0).
  void enterMode(PlasticMode next, double* y);

  /// y' = f(t, y); returns 0, or > 0 for a recoverable failure (the integrator cuts the step).
  int rhs(double t, const double* y, double* ydot) const;

  /// The events of the current mode; roots() gives their guards in the same order.
  const std::vector<ModeEvent>& events() const { return eventsOf(mode_); }
  const std::vector<ModeEvent>& eventsOf(PlasticMode m) const;
  void roots(double t, const double* y, double* g) const;
  std::string failureMessage(EventKind e) const;
  /// Where rate-independent flow at (t, y) cannot exist: the law softens faster than the elastic response
  /// unloads (d sigma_y/d alpha <= -3G, so the consistency condition gives no plastic rate >= 0: a snap-back
  /// no tolerance resolves).  The message for the failure, or nothing.
  std::optional<std::string> softeningInstability(double t, const double* y) const;
  /// Where the flowing state at (t, y) sits at a temperature where the flow stress has an infinite slope in T
  /// (infiniteThermalSlopeAt) while T moves, and the flow stress changes by more than rtol of itself between
  /// T and the next representable temperature: no step of an error test at rtol moves T by one rounding
  /// (cvode-bdf holds T there to its last bit).  The message for the failure after steps of h, or nothing.
  std::optional<std::string> thermalSingularity(double t, const double* y, double h, double rtol) const;

  /// The model's invariants after an accepted step from (t0, y0) to (t1, y1) in the current mode;
  /// adds the residuals to `res` and returns the first one beyond its limit, if any.
  std::optional<InvariantViolation> checkStep(double t0, const double* y0, double t1, const double* y1,
                                              InvariantResiduals& res) const;

  /// The components the integrator carries over a segment starting at y0 (the others keep their
  /// values: PhysicsPlan skips).
  std::vector<int> activeComponents(const double* y0) const;

  /// Times strictly inside the segment where the prescribed data have a kink (a Table's rows): the
  /// integrators stop and restart there rather than step across a jump in the rates.
  std::vector<double> breakpoints() const;

  /// Natural scale of each component, for absolute tolerances (atol_i = atol * scale_i).
  std::vector<double> scales() const;

  /// Under stress control: an absolute error tolerance of the free F components that holds the controlled
  /// stresses to their own tolerance, the strain that moves them by rtol of their size (max |sigma_c| at y
  /// and of the targets at the segment's ends) plus their absolute tolerance (atol of a 1 % strain's
  /// stress, as the deviator's: scales()), over the stiffest modulus of one free component,
  /// max(K(J), K0) + 4G/3; never looser than rtol + atol (F ~ 1).
  double controlledStrainTolerance(double t, const double* y, double rtol, double atol) const;

 private:
  struct Kinematics {  ///< of the path frame (Fb, its D and W)
    Mat3 F, D, W;
    double J, Jdot;
  };
  struct Rates {
    Mat3 stateDot;  ///< rate of the kS block: X' of the elasticity kind (s' or Be_bar')
    Mat3 sdot;      ///< rate of the Cauchy deviator
    Mat3 epdot;
    double Udot, Tdot, adot, phidot, qdot, pdot;
    Mat3 sigmaDotBase;  ///< for mixed control (set only under it)
  };
  Kinematics kinematics(double t, const double* y, const Eigen::VectorXd& freeRates) const;
  void rates(PlasticMode mode, double t, const double* y, const Kinematics& k, Rates& r) const;
  double plasticRate(PlasticMode mode, double t, const double* y, const Kinematics& k, double& xiDot, double& flowRate) const;
  /// The rate-independent consistency rate at one state (and xi' with xi = alpha^n), for the guards that read it.
  struct ConsistencyAt {
    bool known = false;
    double rate = 0.0, xiRate = 0.0;
  };
  /// Guard of event e at (t, y); `shared` carries what guards of one state have in common (roots).
  double guard(EventKind e, double t, const double* y, const Kinematics& k, ConsistencyAt* shared = nullptr) const;
  /// Tolerance below which a guard counts as on its threshold (not past it).
  double guardTolerance(EventKind e, const double* y, const Kinematics& k) const;
  /// The plastic mode the state (t, y) is in, judged on the state alone.
  PlasticMode classify(double t, const double* y, bool solidifying, bool onSurface) const;
  /// The kinematics of mode m's rates at (t, y): with the free (stress-controlled) F rates that mode
  /// solves for (Elastic: the elastic predictor).
  Kinematics modeKinematics(PlasticMode m, double t, const double* y) const;
  std::vector<ModeEvent> buildEvents(PlasticMode m) const;
  /// Bounds, from the segment's prescribed data and start stress, on how much it can change the states
  /// whose absolute tolerances follow them (scales()); all infinite under stress control and in a shock's
  /// rise, where the prescribed data do not bound them.  Computed once, at construction (bounds_).
  struct SegmentBounds {
    double energy;         ///< U (and q), J/kg: the mechanical work plus the heat its thermal mode supplies
    double dissipation;    ///< phi, J/kg: the work plus the deviator's stored elastic energy
    double plasticStrain;  ///< alpha: the strain path plus the start deviator's elastic strain
  };
  SegmentBounds segmentBounds() const;
  /// The energy of a 1 % strain, 1e-4 C0^2, J/kg: the absolute scale of U, phi and q (scales()).
  double energyScale() const;
  /// All rates for a given plastic rate alphaDot (xiDot when xi is carried); flowRate is the rate
  /// at which sigma_y is evaluated (0 in RateIndependent, inf in RateCapped, alphaDot otherwise).
  void flowRates(double t, const double* y, const Kinematics& k, double adot, double xiDot, double flowRate,
                 Rates& r) const;
  template <class Kind>
  void flowRates(const Kind& elastic, double t, const double* y, const Kinematics& k, double adot, double xiDot,
                 double flowRate, Rates& r) const;
  /// Cauchy deviator of the state (the kind's s(X): X itself, or from Be_bar) and the current shear modulus.
  Mat3 deviatorOf(const double* y, const Kinematics& k) const;
  Mat3 elasticState(const double* y) const;  ///< the kind's X: s or Be_bar
  double shearModulus(const double* y, const Kinematics& k) const;
  /// What a plastic increment can draw on at one state (checkStep): the path's deviatoric strain rate
  /// eps_eq(Dd) and the elastic strain the deviator holds, seq/(3G).
  struct PlasticReach {
    double strainRate = 0.0, elasticStrain = 0.0;
  };
  PlasticReach plasticReach(const double* y, const Kinematics& k, double seq) const;
  FlowArgs flowArgs(const double* y, const Kinematics& k, double rate) const;
  /// phi' / alphaDot at (y, k): (J/rho0) sigma_y(0; flowRate, T, p), or beta seq J/rho0 (SPEC §3.3).
  double dissipationPerAlpha(const double* y, const Kinematics& k, double flowRate) const;
  /// The same from values the caller already has (the right-hand side: no second EOS or deviator); y for
  /// alpha where viscoplastic flow runs below the law's static range (continued there, see the definition).
  double dissipationPerAlpha(double J, double T, double p, double seq, double flowRate, const double* y) const;
  double alphaOf(const double* y) const;
  /// Rates of the free (stress-controlled) F components that make the controlled stresses follow
  /// their targets (PathConstraints, solveConstraints), for the given mode.
  Eigen::VectorXd freeRates(PlasticMode mode, double t, const double* y, bool& ok) const;
  /// The plastic rate that keeps seq on sigma_y (static, or capped in RateCapped), with the drift
  /// seq - sigma_y relaxed over kSurfaceRelaxation of the segment (Baumgarte stabilisation).
  double consistencyRate(PlasticMode mode, double t, const double* y, const Kinematics& k, double& xiRate) const;
  bool usesXiIn(PlasticMode m) const { return m == PlasticMode::RateIndependent && xiN_ > 0.0; }

  const MGEOSModel& model_;
  const Elasticity& elastic_;  ///< the model's elasticity kind
  const SegmentPlan& plan_;
  SegmentBounds bounds_{};  ///< segmentBounds(), for scales()
  const RigidRotation& rot_;     ///< from the path frame of the state to the lab frame (pack, unpack)
  PathConstraints constraints_;  ///< the stress targets (in the path frame, the state's) and the Rayleigh line
  PlasticMode mode_ = PlasticMode::Elastic;
  double xiN_ = 0.0;          ///< n of the xi = alpha^n substitution (0: none)
  bool rateDependent_ = false;
  bool hasCap_ = false;       ///< the law has a finite RateRange::high (SL)
  double etaMax_;
  double meltT_ = std::numeric_limits<double>::infinity();  ///< JC: where Melted begins
  bool plastic_ = false;      ///< the material can yield (a law and G > 0)
  bool melts_ = false;        ///< the law has a melt threshold (JC) and G > 0
  double surfaceTol_ = 1e-8;  ///< yield onset fires at seq = sigma_y (1 + surfaceTol_)
  double meltBand_ = 1e-8;    ///< melt fires at T = meltT_ (1 + meltBand_), solidification at meltT_ (1 - meltBand_)
  double invariantTol_ = 1e-6;
  double phiNoise_ = 0.0;     ///< J/kg: phi's absolute tolerance, 10x (the integrator's noise on it)
  double alphaNoise_ = 0.0;   ///< the alpha state's (alpha or xi) error per step: kAlphaNoiseFactor x its atol
  double reachNoise_ = 0.0;   ///< the alpha state's error per step in checkStep's reach bound: kReachNoiseFactor x its atol
  std::vector<ModeEvent> events_[5];
  /// checkStep's end-of-step plastic rate and dissipation per unit alpha, the next step's start values.
  struct StepEnd {
    bool valid = false;
    double t = 0.0;
    PlasticMode mode = PlasticMode::Elastic;
    std::vector<double> y;
    double rate = 0.0, c = 0.0;
    PlasticReach reach;
  };
  mutable StepEnd stepEnd_;
  /// The kinematics of the state evaluated last by kinematicsAt: CVODE evaluates the guards (roots) at the
  /// end of every step before it returns the step, so checkStep's end state is usually that state.
  struct StateKinematics {
    bool valid = false;
    double t = 0.0;
    PlasticMode mode = PlasticMode::Elastic;
    std::vector<double> y;
    Kinematics k;
  };
  mutable StateKinematics lastKinematics_;
  /// The kinematics at the last t evaluated, when no stress is controlled (F(t) prescribed).
  struct PrescribedKinematics {
    bool valid = false;
    double t = 0.0;
    Kinematics k;
  };
  mutable PrescribedKinematics prescribedAt_;
  /// The kinematics at (t, y) in the current mode, the free F rates solved (freeRates; zero where that fails).
  const Kinematics& kinematicsAt(double t, const double* y) const;
};

}  // namespace mgd
