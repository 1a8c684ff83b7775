// Mixed control (SPEC §4.2): in a step, the F components freed by prescribed Cauchy stress components
// are solved (Newton with a finite-difference Jacobian and backtracking, restarted from the elastic
// predictor when it stalls) so that those components of the end-of-step stress, in the path's frame,
// equal their targets.
#pragma once

#include <vector>

#include "mgd/integrate/integrator.hpp"

namespace mgd {

class MixedControlSolver {
 public:
  MixedControlSolver(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation);

  /// One incremental step to time t1; the free F components of `out` solve the stress targets.
  StepStatus step(const PointState& n, double t1, const ThermalStep& th, PointState& out, IntegratorStats& stats);

 private:
  const MGEOSModel& model_;
  const SegmentPlan& plan_;
  const RigidRotation& rot_;
  std::vector<double> lastIncrement_;  ///< free-component increment of the previous step (predictor)
};

}  // namespace mgd
