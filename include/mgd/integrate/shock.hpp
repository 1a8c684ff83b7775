// Shock segments (SPEC §3.6): a jump in uniaxial strain along x (path frame) from the current state
// to a target compression eta, particle velocity up or longitudinal stress sigma_L = -sigma_xx.
// The end state satisfies the Rankine-Hugoniot conditions with sigma_L, deviator included:
//   mass and momentum:  sigma_L1 - sigma_L0 = rho0 U_L^2 (J0 - J1),  up1 - up0 = U_L (J0 - J1)
//   energy:             U1 - U0 = (sigma_L0 + sigma_L1)(J0 - J1) / (2 rho0)
// with U_L the Lagrangian shock speed (from rest: U_L = Us and J1 = 1 - up/Us).  The material is
// driven along F11 over the rise time while heat keeps U on the Rayleigh line, so the end state
// lies on the Rayleigh line by construction; sigma_L1 is found by a secant iteration.  The rise
// itself is integrated by the run's integrator (a RiseRunner).
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "mgd/integrate/ode_system.hpp"

namespace mgd {

/// Least number of incremental sub-steps through a shock's rise time.
inline constexpr long kShockMinSteps = 200;

struct ShockResult {
  bool ok = true;
  std::string message;
  PointState state;
  double Us = 0.0;  ///< lab-frame shock velocity, m/s (material ahead moving at up0)
  double up = 0.0;  ///< particle velocity behind the shock, m/s
};

/// Drive the point in uniaxial strain along x from `ahead` to J1 over the rise time: adiabatically
/// without a Rayleigh line, else with U on it.  The end state must have p = p(J1, U1).
using RiseRunner =
    std::function<bool(double J1, const std::optional<RayleighLine>& line, PointState& end, std::string& why)>;

ShockResult shockJump(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation,
                      const PointState& ahead, double upAhead, const RiseRunner& rise);

/// The rise integrated with `subSteps` incremental steps.
RiseRunner incrementalRise(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation,
                           const PointState& ahead, long subSteps, IntegratorStats& stats);

}  // namespace mgd
