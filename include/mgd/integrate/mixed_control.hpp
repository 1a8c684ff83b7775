// Mixed control (SPEC §4.2) for `incremental`: in a step, the F components freed by prescribed Cauchy
// stress components are solved (solveConstraints: Newton with a finite-difference Jacobian and
// backtracking, restarted from the elastic predictor when it stalls) so that those components of the
// end-of-step stress, in the path's frame, equal their targets (PathConstraints).
#pragma once

#include <vector>

#include "mgd/integrate/integrator.hpp"
#include "mgd/integrate/path_constraints.hpp"

namespace mgd {

class MixedControlSolver {
 public:
  MixedControlSolver(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation);

  /// One incremental step to time t1; the free F components of `out` solve the stress targets.
  StepStatus step(const PointState& n, double t1, const ThermalStep& th, PointState& out, IntegratorStats& stats);

 private:
  /// The controlled stresses' change per unit change of each free component (path frame) from Fpath, for
  /// an isotropic elastic response: the elastic predictor of a stalled solve.
  Eigen::MatrixXd elasticTangent(const Mat3& Fpath) const;
  const MGEOSModel& model_;
  const SegmentPlan& plan_;
  const RigidRotation& rot_;
  PathConstraints constraints_;
  Eigen::VectorXd lastIncrement_;  ///< free-component increment of the previous step (predictor)
};

}  // namespace mgd
