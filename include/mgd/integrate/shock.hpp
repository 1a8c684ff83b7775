// Shock segments (SPEC §3.6): a jump in uniaxial strain along x (path frame) from the current state
// to a target compression eta, particle velocity up or longitudinal stress sigma_L = -sigma_xx.
// Each wave's end state satisfies the Rankine-Hugoniot conditions with sigma_L, deviator included,
// relative to the state just ahead of it:
//   mass and momentum:  sigma_L1 - sigma_L0 = rho0 U_L^2 (J0 - J1),  up1 - up0 = U_L (J0 - J1)
//   energy:             U1 - U0 = (sigma_L0 + sigma_L1)(J0 - J1) / (2 rho0)
// with U_L the Lagrangian shock speed (from rest: U_L = Us and J1 = 1 - up/Us).  The material is
// driven along F11 over the rise time while heat keeps U on the Rayleigh line, so the end state
// lies on the Rayleigh line by construction.  An eta target fixes J1 and sigma_L1 is found by a
// secant iteration; a velocity or stress target gives sigma_L1 for each trial J1 (momentum:
// sigma_L1 - sigma_L0 = rho0 (up1 - up0)^2 / (J0 - J1)), so one search on J1 with one rise per trial
// finds both.  The rise itself is integrated by the run's integrator (a RiseRunner).
//
// Two-wave structure: with strength, a shock whose plastic wave would be slower than the elastic
// precursor (U_L of the plastic wave below U_L of the jump to the Hugoniot elastic limit) splits
// into an elastic precursor to the HEL state (the last elastic state of the uniaxial-strain jump
// from the state ahead) and a plastic shock from that state.  The rise time is shared between the
// two waves in proportion to their compressions (J0 - J_HEL, J_HEL - J1), so the strain rate is the
// one of the single jump and the two descriptions meet at the overdrive point, where both waves have
// the same speed.  `Shock ... single` keeps one jump whatever the strength.
#pragma once

#include <functional>
#include <mutex>
#include <vector>
#include <optional>
#include <string>

#include "mgd/integrate/ode_system.hpp"

namespace mgd {

/// Least number of incremental sub-steps through a shock's rise time.
inline constexpr long kShockMinSteps = 200;

struct ShockResult {
  bool ok = true;
  std::string message;
  PointState state;   ///< behind the (last) wave; state.t is the end of the rise
  double Us = 0.0;    ///< lab-frame speed of the (last: plastic) wave, m/s (material ahead moving at up0)
  double up = 0.0;    ///< particle velocity behind it, m/s
  /// Split into an elastic precursor and a plastic shock: the precursor's end state (the HEL state;
  /// precursor.t is the time inside the rise when it is reached), speed and particle velocity.
  bool split = false;
  PointState precursor;
  double UsPrecursor = 0.0, upPrecursor = 0.0;
  /// Speed of the elastic precursor the wave was compared with (0 when none was computed: single,
  /// strengthless, elastic-only, or no elastic range ahead).
  double UsElastic = 0.0;
};

/// Drive the point in uniaxial strain along x from `ahead` (at time t0) to J1 at time t1:
/// adiabatically without a Rayleigh line, else with U on it.  The end state must have p = p(J1, U1).
using RiseRunner = std::function<bool(const PointState& ahead, double t0, double t1, double J1,
                                      const std::optional<RayleighLine>& line, PointState& end, std::string& why)>;

/// The state of the jump from `ahead` to the Hugoniot elastic limit (the last elastic state), and
/// the precursor's speeds; ok = false when there is no elastic range (no strength, elastic-only
/// material, or the state ahead already at yield in compression: its deviator within yieldTol of the
/// precursor's, |s_HEL - s_ahead| <= yieldTol seq_HEL, the run's rtol: a shocked state integrated at rtol
/// sits that close inside the surface, physics-fuzz open/022).
struct ElasticPrecursor {
  bool ok = false;
  PointState state;
  double J = 1.0, sigL = 0.0;
  double UL = 0.0;  ///< Lagrangian speed
  double Us = 0.0, up = 0.0;  ///< lab-frame speed and particle velocity behind it
};
ElasticPrecursor elasticPrecursor(const MGEOSModel& model, const RigidRotation& rotation, const PointState& ahead,
                                  double upAhead, double t0, double t1, const RiseRunner& rise, double yieldTol = 0.0);

/// Precursors already computed, for runs of one material with one integrator (the hugoniot command
/// shares one between its points: every shock from rest has the same precursor).  An entry is used
/// only for exactly the same state ahead, particle velocity and rise time (and start time, when
/// timeMatters: a rotating path frame).  Thread-safe.
class PrecursorCache {
 public:
  std::optional<ElasticPrecursor> find(const PointState& ahead, double upAhead, double t0, double t1,
                                       bool timeMatters) const;
  void store(const PointState& ahead, double upAhead, double t0, double t1, const ElasticPrecursor& p);

 private:
  struct Entry {
    PointState ahead;
    double up, t0, t1;
    ElasticPrecursor p;
  };
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
};

/// The compression (J0 - J1) / J0 of the hydrodynamic Hugoniot from the state ahead (J0, sigma_L0, up0) at
/// a target: Us = C0 + S1 up relative to it, or P_H(eta) = target - sigma_L0; the first estimate of a jump.
double hydroEtaEstimate(const MieGruneisen& e, ShockTarget by, double value, double J0, double sigL0, double up0);

/// The energy U1 behind a jump from (J0, sigma_L0, U0) to J1 with deviator component sxx behind (path frame): the
/// energy condition with sigma_L1 = -sxx + p(J1, U1), solved for U1.
double jumpEnergy(const MieGruneisen& e, double J0, double sigL0, double U0, double J1, double sxx);

/// Without deviatoric response and with no deviator ahead, a single jump's end stress is algebraic in J1:
/// sigma_L1 = p(J1, U1), U1 = jumpEnergy(..., sxx = 0); the rise only carries T (and q) to the end state.
bool isAlgebraicJump(const MGEOSModel& model, const PointState& ahead);
/// That jump at J1: Us and up behind, and the residual of the target (eta, up or sigma_L) there, 0 at the
/// solution (singleJump's search, whose root it is).
struct AlgebraicJump {
  double residual = 0.0, Us = 0.0, up = 0.0;
};
AlgebraicJump algebraicJump(const MGEOSModel& model, ShockTarget by, double value, const RigidRotation& rotation,
                            const PointState& ahead, double upAhead, double J1);

/// One wave's jump at the unknown z of singleJump's search, without the search: for a velocity or stress target
/// z is the trial J1 and the Rayleigh line ends at the stress the target gives there (mass and momentum, or
/// the target), the residual the target's; for an eta target z is the line's end stress sigma_L1 at the fixed
/// J1, the residual the rise's end stress less z.  One rise on that line, the end state closed exactly (the
/// energy condition), and Us, up behind it.  The residual is 0 at the solution (jumpUnknown of a result).
/// For the implicit function theorem (shock sensitivities: jumpSensitivity).
struct JumpAt {
  bool ok = false;
  std::string message;
  PointState state;
  double residual = 0.0, Us = 0.0, up = 0.0;
};
JumpAt jumpAt(const MGEOSModel& model, ShockTarget by, double value, const RigidRotation& rotation,
              const PointState& ahead, double upAhead, double t0, double t1, const RiseRunner& rise, double z);
/// The unknown z (jumpAt) of a single jump's solution r: J1, or sigma_L1 of an eta target.
double jumpUnknown(ShockTarget by, const RigidRotation& rotation, const ShockResult& r);
/// Its scale across the jump from `ahead`: the compression J0 - J1, or the rise of sigma_L.
double jumpUnknownScale(ShockTarget by, const RigidRotation& rotation, const PointState& ahead, const ShockResult& r);

/// The shock segment of `plan` from `ahead` (at particle velocity upAhead): one jump, or an elastic
/// precursor and a plastic shock (above).  `cache` (may be null): RunOptions::precursors; yieldTol:
/// elasticPrecursor's.
ShockResult shockJump(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation,
                      const PointState& ahead, double upAhead, const RiseRunner& rise, PrecursorCache* cache = nullptr,
                      double yieldTol = 0.0);

/// The rise integrated with `subSteps` incremental steps (per wave).
RiseRunner incrementalRise(const MGEOSModel& model, const RigidRotation& rotation, long subSteps,
                           IntegratorStats& stats);

/// The CSV rows of a shock segment k ending at time tEnd: the precursor's (when split) and the last wave's.
/// The provenance note of a split shock (segment k of path).
std::string splitNote(const PathSpec& path, std::size_t k, const ShockResult& shock);

void appendShockRows(std::vector<OutputRow>& rows, const ShockResult& shock, std::size_t k, double tEnd);

}  // namespace mgd
