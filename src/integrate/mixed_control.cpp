#include "mgd/integrate/mixed_control.hpp"

#include <algorithm>
#include <cmath>

namespace mgd {

namespace {
/// Convergence of the stress solve: |residual| <= kStressTolAbs + kStressTolRel * |sigma|max.
/// 1e-8 MPa is above the round-off of K0 * eps_machine for any realistic K0 (1e11 Pa * 1e-16).
constexpr double kStressTolAbs = 1e-2;   // Pa
constexpr double kStressTolRel = 1e-13;
constexpr int kMaxIterations = 60;
constexpr double kFdStep = 1e-8;         // relative perturbation of F components for the Jacobian

/// The end-of-step stress solve as solveConstraints sees it: x the free F components (path frame) at t1,
/// g(x) the controlled components of the step's end stress in the path frame.
struct StepControl {
  const MGEOSModel& model;
  const PathConstraints& constraints;
  const PointState& n;
  const Mat3& Fpres;  ///< the prescribed components at t1 (path frame)
  const Mat3 R1;      ///< the rigid rotation at t1: F = R1 Fpath
  double t1, dt;
  const ThermalStep& th;
  IntegratorStats& stats;
  PointState& out;    ///< the state at the current point
  PointState candidate;
  StepStatus last;    ///< the last constitutive update's status (returned when one fails)

  bool evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    Mat3 Fb = Fpres;
    constraints.setFree(Fb, x);
    last = model.incrementalStep(n, R1 * Fb, dt, th, candidate);
    ++stats.rhsEvals;
    if (!last.ok()) return false;
    // The targets are met by the step's end state, p = p(J1, U1): the step's own pressure is the start's
    // U's (NairnMPM's lag), and a solve on it feeds the step's work back into the next step's pressure
    // with a gain gamma0 p J / K, above 1 at p = 5.5e5 MPa (physics-fuzz case 014: F22 oscillating
    // 1 +- 2e-4, growing, to J 0.44 -> 0.67 at every step count).
    const double p1 = model.eos().pressure(candidate.J(), candidate.U);
    g = constraints.controlled(constraints.pathFrame(candidate.s - p1 * Mat3::Identity(), t1));
    return true;
  }
  void accept() { out = candidate; }
  double tolerance() const { return kStressTolAbs + kStressTolRel * out.sigma().cwiseAbs().maxCoeff(); }
  double fdStep(int /*iteration*/, const Eigen::VectorXd& x, std::size_t j) const {
    return kFdStep * std::max(1.0, std::abs(x[static_cast<Eigen::Index>(j)]));
  }
};
constexpr ConstraintSolveSettings kStepSolve{.maxIterations = kMaxIterations, .testStart = true, .lineSearch = true};
}  // namespace

MixedControlSolver::MixedControlSolver(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation)
    : model_(model), plan_(plan), rot_(rotation), constraints_(plan, rotation),
      lastIncrement_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(plan.freeComponents().size()))) {}

StepStatus MixedControlSolver::step(const PointState& n, double t1, const ThermalStep& th, PointState& out,
                                    IntegratorStats& stats) {
  const Mat3 Fbase_n = rot_.R(n.t).transpose() * n.F;
  const Mat3 Fpres = plan_.Fprescribed(t1);
  const Eigen::VectorXd start = constraints_.freeOf(Fbase_n);
  StepControl control{model_, constraints_, n, Fpres, rot_.R(t1), t1, t1 - n.t, th, stats, out, {}, {}};

  Eigen::VectorXd x = start + lastIncrement_, g;
  if (!control.evaluate(x, g)) return control.last;
  control.accept();
  const ConstraintSolveOutcome o = solveConstraints(control, x, g, constraints_.targets(t1), kStepSolve);
  stats.jacEvals += o.jacobians;
  if (o.converged()) {
    lastIncrement_ = x - start;
    return {};
  }
  if (o.status == ConstraintSolveOutcome::Status::EvaluationFailed) return control.last;
  ++stats.convFails;
  return {StepStatus::Code::StressSolveFailed, constraints_.failureMessage(o.r)};
}

}  // namespace mgd
