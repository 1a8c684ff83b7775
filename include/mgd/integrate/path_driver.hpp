// The one path driver (issue #15 item 2): the segment loop, the output schedule, Reset, the rigid
// rotation, the segment plans, shock rows and the run's events, for every integrator family.  An
// integrator supplies a SegmentAdvancer: how it integrates one segment, and how it drives a shock's
// rise (the Rankine-Hugoniot solve itself, shockJump, is shared).
#pragma once

#include <functional>
#include <string>

#include "mgd/integrate/integrator.hpp"
#include "mgd/integrate/sensitivity.hpp"
#include "mgd/integrate/shock.hpp"

namespace mgd {

/// What an advancer is told about the segment it integrates.
struct SegmentContext {
  const MGEOSModel& model;
  const PathSpec& path;
  const RunOptions& opt;
  const RigidRotation& rotation;
  std::size_t index;        ///< 0-based segment number
  const SegmentPlan& plan;  ///< prescribed data in the path frame, from the segment's start state
  double tStart, tEnd;
  OutputSchedule& out;      ///< the requested output times (every(): a row per accepted step)
  RunResult& result;        ///< statistics, invariant residuals and events accumulate here
  RunSensitivity* sens;     ///< forward sensitivities (CVODES advancers; null: none)
};

struct SegmentOutcome {
  bool ok = true;
  std::string message;  ///< on failure: where (time) and why, after the driver's "segment K (...), "
  PointState end;       ///< the state at tEnd
  StateTangents endTangents;  ///< d(end)/dp per parameter, when SegmentContext::sens is set
};

class SegmentAdvancer {
 public:
  using Emit = std::function<void(const PointState&)>;
  virtual ~SegmentAdvancer() = default;
  /// Integrate a Ramp/Hold/Table/Velgrad/Reset segment from `start` (at c.tStart) to c.tEnd: emit the
  /// rows due strictly inside (c.tStart, c.tEnd) in time order (the driver writes the end row).
  virtual SegmentOutcome advance(const SegmentContext& c, const PointState& start, const Emit& emit) = 0;
  /// How this integrator drives a shock's rise from `ahead`.
  virtual RiseRunner rise(const SegmentContext& c, const PointState& ahead) = 0;
  /// Appended to a shock failure's message (error-controlled integrators: a loose tolerance).
  virtual std::string shockAdvice(const std::string& message) const { (void)message; return {}; }
};

/// Drive `model` along `path`, appending rows, statistics, events and a failure to `res`.
void drivePath(const MGEOSModel& model, const PathSpec& path, const RunOptions& opt, SegmentAdvancer& advancer,
               RunResult& res);

}  // namespace mgd
