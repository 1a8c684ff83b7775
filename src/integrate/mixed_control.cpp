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
    last = model.incrementalStep(n, R1 * Fb, dt, th, candidate, /*relaxOverstress=*/false);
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

  const Eigen::VectorXd target = constraints_.targets(t1);
  Eigen::VectorXd x = start + lastIncrement_, g;
  if (!control.evaluate(x, g)) return control.last;
  control.accept();
  const Eigen::VectorXd r0 = g - target;
  ConstraintSolveOutcome o = solveConstraints(control, x, g, target, kStepSolve);
  stats.jacEvals += o.jacobians;
  if (o.status == ConstraintSolveOutcome::Status::NotConverged) {
    // A stalled solve is restarted from the elastic predictor.  On the yield surface of a perfectly plastic
    // material the finite-difference Jacobian is one-sided: the perturbations that load see no deviatoric
    // stiffness, those that unload see 2G.  Where the targets ask for elastic unloading (physics-fuzz case
    // 013: a stress-free hold after plastic compression, the deviator's target 1/700 of the yield stress
    // smaller per step) the first Newton step put the whole volume change into the loading components,
    // flowed plastically, and stalled on that branch with the deviator's part of the residual, 1.4e3 Pa,
    // along the flow direction (singular value 2.6e4 Pa against 5.8e11).  The elastic step from the start
    // unloads: the isotropic small-strain tangent dsigma = K tr(eps) I + 2G dev(eps), K = -J dp/dJ
    // (SPEC §3.1) not below K0, on the free components' increments (a predictor: Newton corrects it).  A
    // predictor the model rejects (det F <= 0 for an absurd target) leaves the first solve's residual.
    const Eigen::VectorXd xe = start + lastIncrement_ + elasticTangent(Fbase_n).completeOrthogonalDecomposition().solve(-r0);
    Eigen::VectorXd ge;
    if (xe.allFinite() && control.evaluate(xe, ge)) {
      control.accept();
      x = xe;
      const ConstraintSolveOutcome again = solveConstraints(control, x, ge, target, kStepSolve);
      stats.jacEvals += again.jacobians;
      o = again;
    }
  }
  if (o.converged()) {
    lastIncrement_ = x - start;
    return {};
  }
  if (o.status == ConstraintSolveOutcome::Status::EvaluationFailed) return control.last;
  ++stats.convFails;
  return {StepStatus::Code::StressSolveFailed, constraints_.failureMessage(o.r)};
}

Eigen::MatrixXd MixedControlSolver::elasticTangent(const Mat3& Fpath) const {
  const double J = Fpath.determinant();
  const double K = std::max(-J * model_.eos().dPressure_dJ(J), model_.eos().K0());
  const double G = model_.spec().G;
  const Mat3 FInv = Fpath.inverse();
  const Eigen::Index m = lastIncrement_.size();
  Eigen::MatrixXd C(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    Mat3 dF = Mat3::Zero();
    constraints_.setFree(dF, Eigen::VectorXd::Unit(m, j));
    const Mat3 L = dF * FInv;  // the strain increment of a unit change of the component
    const Mat3 eps = 0.5 * (L + L.transpose());
    C.col(j) = constraints_.controlled(K * eps.trace() * Mat3::Identity() + 2.0 * G * dev(eps));
  }
  return C;
}

}  // namespace mgd
