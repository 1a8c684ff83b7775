// Forward sensitivities of a run (issue 13): d(state)/dp for material parameters p (and the initial
// temperature), integrated by CVODES with the state and error-controlled with it.
//
//   s_k = dy/dp_k,   s_k' = f_y s_k + f_p_k,   the right-hand side a directional difference
//        f_y s_k + f_p_k ~ [f(t, y + h s_k; p + h e_k) - f(t, y; p)] / h
// with the parameter changed in a copy of the model (and of the segment's plan, which depends on the
// start state).  Maps between representations (the packed initial state, Reset, segment ends, a
// mode's state map) are differentiated by central differences along the tangent; at a state event
// g(t, y, p) = 0 with rates f- before and f+ after, the jump conditions
//   dtau/dp = -(g_y s- + g_p) / (g_t + g_y f-),   s+ = M_y (s- + f- dtau/dp) + M_p - f+ dtau/dp
// (M the state map applied there: alpha <-> xi = alpha^n, melt s = 0).  A shock's single jump (an
// iterative Rankine-Hugoniot solve over integrated rises) is differentiated by the implicit function
// theorem at its solution (implicitJumpSensitivity: rises at the solution's unknown, no search); a split
// one by central differences of the whole solve along the state ahead's tangent and the parameter.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mgd/integrate/ode_system.hpp"
#include "mgd/integrate/shock.hpp"
#include "mgd/material/mgeos.hpp"

namespace mgd {

/// A point state as one flat vector (the tangent of a state is a vector of the same layout).
std::vector<double> flattenState(const PointState& s);
PointState unflattenState(const std::vector<double>& v);
/// s + h d (d a tangent of flattenState's layout).
PointState displacedState(const PointState& s, const std::vector<double>& d, double h);

/// The tangents d(state)/dp_k of one state, one per parameter.
using StateTangents = std::vector<std::vector<double>>;

/// What the sensitivities take from the layers above the core (README "Layout": the core includes no
/// io): a material's numeric properties by their input keyword, in input units (the material parser's
/// table), and the output columns of a row (the CSV's).  runScene fills it (run/driver.cpp).
struct SensitivityHooks {
  std::function<std::optional<double>(const MaterialSpec&, const std::string&)> value;  ///< none: no such property
  std::function<void(MaterialSpec&, const std::string&, double)> set;
  std::vector<std::string> keywords;                                  ///< for "did you mean"
  /// d(output columns)/dp of a row (csvValues order) along its state's tangent d (csvDerivatives).
  std::function<std::vector<double>(const OutputRow&, const PointState& d)> columnDerivatives;
};

/// The parameters of a sensitivity run and the models with each one moved.
class SensitivityParameters {
 public:
  /// Relative steps of the central differences: of maps (the packed state, csvValues), of the right-hand
  /// side (larger: its rounding noise, eps |f| / h, must stay well below the sensitivities' error test; also
  /// of unpack and of the guards and state maps at events, whose round-off at kCentralStep showed in the
  /// stresses' derivatives under stress control), and of a shock's jump (rises integrated to a tolerance:
  /// the difference must stand above their noise).
  static constexpr double kCentralStep = 1e-6;
  static constexpr double kRateStep = 1e-5;
  static constexpr double kShockStep = 1e-4;
  /// How the right-hand side f_y s_k + f_p_k and the map to the output (the point state's tangents; the
  /// columns' derivatives from those are closed-form, csvDerivatives) are differenced: Central (`run --sensitivity`, second order), or Forward from the
  /// nominal values the integrator already has, [f(t, y + h s_k; p + h e_k) - f(t, y; p)] / h with the
  /// integrator's f(t, y): one moved evaluation per parameter instead of two, first order (the fit's Jacobians, README
  /// "Fitting").  Events' state maps, the packed start and shocks stay central.
  enum class Differences { Central, Forward };
  /// Forward differences' relative step of the right-hand side: their truncation error is O(h), their
  /// rounding eps |f| / h.
  static constexpr double kForwardRateStep = 1e-7;
  /// The smallest scale of a parameter, in its input units (a value at or near 0 takes this one).
  static constexpr double kScaleFloor = 1e-2;
  enum Variant { Plus, Minus, RatePlus, RateMinus, ShockPlus, ShockMinus, kVariants };

  /// Throws InputError("--sensitivity", ...) for a name that is no numeric property of the material.
  SensitivityParameters(const MGEOSModel& model, const std::vector<std::string>& names,
                        std::shared_ptr<const SensitivityHooks> hooks, Differences differences = Differences::Central);
  std::size_t size() const { return names_.size(); }
  Differences differences() const { return differences_; }
  const std::vector<std::string>& names() const { return names_; }
  double value(std::size_t k) const { return value_[k]; }
  /// The signed step of variant v of parameter k, in input units.
  double step(std::size_t k, Variant v) const;
  const MGEOSModel& model(std::size_t k, Variant v) const {
    return *models_[k * kVariants + static_cast<std::size_t>(v)];
  }
  /// The scale of parameter k for the steps and the sensitivities' tolerances: max(|p|, kScaleFloor).
  double scale(std::size_t k) const { return scale_[k]; }

  /// d(initial state)/dp_k.
  StateTangents initialTangents() const;
  /// d(csvValues(row))/dp_k from the row state's tangents (SensitivityHooks::columnDerivatives).
  std::vector<std::vector<double>> columnDerivatives(const OutputRow& row, const StateTangents& d) const;

 private:
  std::vector<std::string> names_;
  Differences differences_;
  std::vector<double> value_, scale_;
  std::vector<std::unique_ptr<MGEOSModel>> models_;
  std::shared_ptr<const SensitivityHooks> hooks_;
};

/// What the path driver carries from segment to segment.
struct RunSensitivity {
  explicit RunSensitivity(SensitivityParameters p) : params(std::move(p)), state(params.initialTangents()), up(params.size(), 0.0) {}
  SensitivityParameters params;
  StateTangents state;     ///< of the current state
  std::vector<double> up;  ///< d(up)/dp: the particle velocity carried from shock to shock
  void attach(OutputRow& row, const StateTangents& d) const { row.sensitivities = params.columnDerivatives(row, d); }
};

/// The sensitivity side of one segment: per parameter, the moved systems (model and plan from the
/// start state displaced along its tangent) and the full-length sensitivities s_k of the state vector.
class SegmentSensitivity {
 public:
  SegmentSensitivity(const SensitivityParameters& params, const PathSpec& path, std::size_t index,
                     const RigidRotation& rotation, const PointState& start, double tStart,
                     const StateTangents& startTangents, double rtol, double atol);
  std::size_t count() const { return params_.size(); }
  std::vector<double> scales() const {
    std::vector<double> v;
    for (std::size_t k = 0; k < count(); ++k) v.push_back(params_.scale(k));
    return v;
  }
  /// Called after the nominal system packed `start` and selected its mode: s_k = dy0/dp_k.
  void enter(const OdeSystem& sys, const PointState& start, double t);
  /// The components the integrator carries (the others keep their values and sensitivities).
  void setActive(const std::vector<int>& active) { active_ = active; }
  std::vector<std::vector<double>>& s() { return s_; }
  /// s_k' for every k at (t, y) (full vectors), f = f(t, y) of the nominal system (read by Forward
  /// differences); 0, or > 0 on failure.
  int rhs(double t, const double* y, const double* f, const std::vector<const double*>& sk,
          const std::vector<double*>& sdot) const;
  /// The moved systems follow the nominal mode (after a restart in a given mode).
  void follow(PlasticMode m);
  /// The nominal system went from mode `before` to its present mode at t: yMinus before the state map,
  /// yPlus after.  eventIndex: the guard (in before's event table) whose root fired, or -1 for a change
  /// at a fixed time (no dtau/dp term).  Updates s.
  void jump(OdeSystem& sys, PlasticMode before, int eventIndex, double t, const std::vector<double>& yMinus,
            const std::vector<double>& yPlus, double duration);
  /// The point state's tangents at (t, y) for the sensitivities sFull; nominal = sys.unpack(y, t), sys the
  /// system enter() was given.
  StateTangents tangents(double t, const double* y, const PointState& nominal,
                         const std::vector<std::vector<double>>& sFull) const;

 private:
  struct Moved {
    std::unique_ptr<SegmentPlan> plan;
    std::unique_ptr<OdeSystem> sys;
  };
  const Moved& moved(std::size_t k, SensitivityParameters::Variant v) const {
    return moved_[k * kMoved + static_cast<std::size_t>(v)];
  }
  const SensitivityParameters& params_;
  StateTangents startTangents_;
  static constexpr std::size_t kMoved = 4;  ///< Plus, Minus, RatePlus, RateMinus per parameter
  std::vector<Moved> moved_;
  std::vector<std::vector<double>> s_;
  std::vector<int> active_;
  const OdeSystem* nominal_ = nullptr;  ///< the segment's nominal system (enter)
  mutable std::vector<double> work_, workRate_, workMinus_;
};

}  // namespace mgd

namespace mgd {

/// The derivatives of a shock segment: its rows' state tangents (the precursor's when split) and
/// d(Us)/dp, d(up)/dp of each wave.
struct ShockSensitivity {
  StateTangents precursor, state;
  std::vector<double> dUsPrecursor, dupPrecursor, dUs, dup;
};
/// Solve the shock segment for a moved model, its plan built from the moved state ahead.
using ShockSolve = std::function<ShockResult(const MGEOSModel& model, const PointState& ahead, double upAhead)>;
/// Central differences of the shock's solve: for each parameter k, the solve with p_k +- h and the state
/// ahead (and its particle velocity) displaced by +- h along its tangent.  Throws std::runtime_error
/// naming the parameter when a moved solve fails or splits differently from the nominal one.
ShockSensitivity shockSensitivity(const SensitivityParameters& params, const ShockResult& nominal, const PointState& ahead,
                                  double upAhead, const StateTangents& aheadTangents, const std::vector<double>& dupAhead,
                                  const ShockSolve& solve);

/// A single jump at its unknown z (jumpAt) for a moved model and state ahead.
using JumpEvaluator = std::function<JumpAt(const MGEOSModel& model, const PointState& ahead, double upAhead, double z)>;
/// The implicit function theorem at a single jump's solution z (jumpUnknown): its residual R(z; p, ahead) = 0
/// (jumpAt) gives dz/dp_k = -R_p / R_z, and Us, up and the state behind X(z; p, ahead) (withState) follow,
/// dX/dp_k = X_p + X_z dz/dp_k.  Each partial a central difference: in z by +-dz at the nominal model and
/// state ahead, in p_k by the variant `plus` (Plus: kCentralStep, ShockPlus: kShockStep) and its minus, with
/// the state ahead (and its up) moved along its tangent.  Two evaluations of the jump per parameter and two
/// more, against the whole solve's (a search over rises) two per parameter.  Throws std::runtime_error naming
/// the parameter when an evaluation fails.  At the overdrive point (a moved jump that would split) the
/// derivative is the single jump's, one-sided.
ShockSensitivity implicitJumpSensitivity(const SensitivityParameters& params, const MGEOSModel& model, double z,
                                         double dz, const PointState& ahead, double upAhead,
                                         const StateTangents& aheadTangents, const std::vector<double>& dupAhead,
                                         SensitivityParameters::Variant plus, bool withState, const JumpEvaluator& at);

/// d(Us)/dp and d(up)/dp only (the state's tangents left empty) of a single jump that is algebraic in J1
/// (isAlgebraicJump: no deviator): the implicit function theorem at the converged J1, whose target residual
/// R(J1; p, ahead) = 0 (algebraicJump) through implicitJumpSensitivity, each partial a central difference of
/// the algebraic jump (relative step kCentralStep), no rise.
/// model: the nominal one (the partials in J1 are taken there).
ShockSensitivity algebraicShockSensitivity(const SensitivityParameters& params, const MGEOSModel& model,
                                           const ShockResult& nominal, ShockTarget by, double value,
                                           const RigidRotation& rotation, const PointState& ahead, double upAhead,
                                           const StateTangents& aheadTangents, const std::vector<double>& dupAhead);

}  // namespace mgd
