// The constraints a path segment puts on the point beyond its prescribed F, for both integrator families
// (issue 18 item 2):
//   - stress targets (SPEC §4.2, mixed control): the free F components x (path frame), one per controlled
//     Cauchy component, are such that those components of the path-frame stress R^T sigma R follow their
//     targets.  `incremental` solves for x at each step end (MixedControlSolver: the end-of-step stresses
//     equal the targets); the continuous integrators carry x as states and solve for its rates
//     (OdeSystem::freeRates: the controlled stress rates equal the targets' rates, relaxed towards the
//     targets).  Both go through one solve, solveConstraints (below).
//   - the Rayleigh line of a shock's rise (SPEC §3.6): U is held on U_R(J) = U0 + int_J^J0 sigma_R dJ'/rho0,
//     sigma_R linear in J, by heat: its integral for `incremental` (incrementalRise), its rate for the
//     continuous form (OdeSystem).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mgd/path/path.hpp"

namespace mgd {

/// Energy control of a shock's rise: U follows the Rayleigh line sigma_R(J), linear in J, from
/// (J0, sigma_L0) to (J1, sigma_L1).
struct RayleighLine {
  double J0 = 1.0, J1 = 1.0, sigL0 = 0.0, sigL1 = 0.0;
  double sigma(double J) const { return sigL0 + (sigL1 - sigL0) * (J0 - J) / (J0 - J1); }
  /// U_R(J) - U0 = int_J^J0 sigma_R(J') dJ' / rho0 (the incremental rise's end-of-step energy).
  double energyGain(double J, double rho0) const {
    const double c = J0 - J;
    return (sigL0 * c + 0.5 * (sigL1 - sigL0) * c * c / (J0 - J1)) / rho0;
  }
  /// The heat rate that keeps U on the line, U' = sigma_R(J) (-J') / rho0, given the mechanical work rate
  /// (the continuous form's Q').
  double heatRate(double J, double Jdot, double rho0, double work) const { return sigma(J) * (-Jdot) / rho0 - work; }
};

/// How solveConstraints iterates (the two families' problems differ: see their settings).
struct ConstraintSolveSettings {
  int maxIterations = 1;
  bool testStart = true;   ///< test convergence at the start point (else the first iteration always steps)
  bool lineSearch = false; ///< backtrack by halving to the first step that reduces |r|_2 (else take the full step)
};
struct ConstraintSolveOutcome {
  enum class Status { Converged, NotConverged, NonFiniteStep, EvaluationFailed } status = Status::NotConverged;
  Eigen::VectorXd r;  ///< residual g(x) - target at the last accepted point
  int jacobians = 0;  ///< Jacobians completed
  bool converged() const { return status == Status::Converged; }
};
/// Halvings of the line search before a Newton step counts as failed.
inline constexpr int kConstraintLineSearchHalvings = 30;

/// The one solve of the constraints g(x) = target, Newton with a forward-difference Jacobian:
///   dx = A^+ (-r),  r = g(x) - target,  A_ij = (g_i(x + h_j e_j) - g_i(x)) / h_j
/// with A^+ the complete orthogonal decomposition's minimum-norm solution: with no shear stiffness (G = 0,
/// melt) only the volume change is determined (A has rank 1) and the free components share it equally,
/// smoothly in time; a pivoting LU would put it all on one of them, switching as round-off between them
/// changes sign.  Converged when |r|_inf <= problem.tolerance().  On entry g holds g(x); on return x is the
/// last accepted point.  The problem provides
///   bool evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& g)  g(x); false: the point cannot be evaluated
///   void accept()                       the point evaluated last is the current one (line search, full step)
///   double tolerance() const            the convergence bound at the current point
///   double fdStep(int iteration, const Eigen::VectorXd& x, std::size_t j) const   h_j
template <class Problem>
ConstraintSolveOutcome solveConstraints(Problem& problem, Eigen::VectorXd& x, Eigen::VectorXd g,
                                        const Eigen::VectorXd& target, const ConstraintSolveSettings& settings) {
  using Status = ConstraintSolveOutcome::Status;
  const Eigen::Index m = x.size();
  ConstraintSolveOutcome out;
  out.r = g - target;
  Eigen::MatrixXd A(m, m);
  Eigen::VectorXd gp(m);
  for (int it = 0; it < settings.maxIterations; ++it) {
    if ((it > 0 || settings.testStart) && out.r.lpNorm<Eigen::Infinity>() <= problem.tolerance()) {
      out.status = Status::Converged;
      return out;
    }
    for (Eigen::Index j = 0; j < m; ++j) {
      Eigen::VectorXd xp = x;
      const double h = problem.fdStep(it, x, static_cast<std::size_t>(j));
      xp[j] += h;
      if (!problem.evaluate(xp, gp)) {
        out.status = Status::EvaluationFailed;
        return out;
      }
      A.col(j) = (gp - g) / h;
    }
    ++out.jacobians;
    const Eigen::VectorXd dx = A.completeOrthogonalDecomposition().solve(-out.r);
    if (!dx.allFinite()) {
      out.status = Status::NonFiniteStep;
      return out;
    }
    if (!settings.lineSearch) {
      x = x + dx;
      if (!problem.evaluate(x, g)) {
        out.status = Status::EvaluationFailed;
        return out;
      }
      problem.accept();
      out.r = g - target;
      continue;
    }
    bool accepted = false;
    double lambda = 1.0;
    for (int b = 0; b < kConstraintLineSearchHalvings; ++b, lambda *= 0.5) {
      const Eigen::VectorXd xn = x + lambda * dx;
      if (problem.evaluate(xn, gp)) {
        const Eigen::VectorXd rn = gp - target;
        if (rn.norm() < out.r.norm()) {
          x = xn;
          g = gp;
          out.r = rn;
          problem.accept();
          accepted = true;
          break;
        }
      }
    }
    if (!accepted) return out;  // NotConverged: no step reduces the residual
  }
  return out;
}

/// A segment's constraints: its stress targets (none: an empty set) and the Rayleigh line of a rise.
class PathConstraints {
 public:
  PathConstraints(const SegmentPlan& plan, const RigidRotation& rotation) : plan_(plan), rot_(rotation) {}

  std::size_t size() const { return plan_.freeComponents().size(); }
  bool stressControlled() const { return !plan_.freeComponents().empty(); }
  /// Free F components (row-major) and the Cauchy components (kStressNames order) they control, pairwise.
  const std::vector<int>& freeComponents() const { return plan_.freeComponents(); }
  const std::vector<int>& controlledStress() const { return plan_.controlledStress(); }

  /// The free components of a path-frame F; and F with them set to x.
  Eigen::VectorXd freeOf(const Mat3& Fpath) const;
  void setFree(Mat3& Fpath, const Eigen::VectorXd& x) const;

  /// A lab-frame tensor in the path frame at t, R^T a R.
  Mat3 pathFrame(const Mat3& a, double t) const;

  /// The controlled components of a path-frame tensor; the targets at t and their rates over the segment
  /// (linear in time); the residual of a path-frame stress at t, controlled - target.
  Eigen::VectorXd controlled(const Mat3& sigmaPath) const;
  Eigen::VectorXd targets(double t) const;
  Eigen::VectorXd targetRates() const;
  Eigen::VectorXd residual(const Mat3& sigmaPath, double t) const { return controlled(sigmaPath) - targets(t); }

  /// Why a solve failed, from its residual (Pa): each controlled component's residual in MPa.
  std::string failureMessage(const Eigen::VectorXd& r) const;

  void setRayleigh(const RayleighLine& line) { rayleigh_ = line; }
  /// The rise's Rayleigh line, if the segment is one (null otherwise).
  const RayleighLine* rayleigh() const { return rayleigh_ ? &*rayleigh_ : nullptr; }

 private:
  const SegmentPlan& plan_;
  const RigidRotation& rot_;
  std::optional<RayleighLine> rayleigh_;
};

}  // namespace mgd
