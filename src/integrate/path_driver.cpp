#include "mgd/integrate/path_driver.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace mgd {

namespace {
/// The moved shock solves of a sensitivity run are at most this tolerance (see drivePath).
constexpr double kShockSensitivityRtol = 1e-12;
}  // namespace

void drivePath(const MGEOSModel& model, const PathSpec& path, const RunOptions& opt, SegmentAdvancer& advancer,
               RunResult& res) {
  OutputSchedule out(path);
  const bool every = out.every();
  const RigidRotation noRotation;
  const RigidRotation& rot = path.rotation ? *path.rotation : noRotation;

  PointState state = model.initialState();
  double up = 0.0;  // particle velocity carried from shock to shock
  // Forward sensitivities (issue 13): the tangents of the state carried along with it.
  std::optional<RunSensitivity> sens;
  if (!opt.sensitivities.empty()) {
    sens.emplace(SensitivityParameters(model, opt.sensitivities, opt.sensitivityHooks,
                                       opt.sensitivityForwardDifferences ? SensitivityParameters::Differences::Forward
                                                                         : SensitivityParameters::Differences::Central));
    res.sensitivityParams = opt.sensitivities;
  }
  auto pushRow = [&](OutputRow row) {
    if (sens) sens->attach(row, sens->state);
    res.rows.push_back(std::move(row));
  };
  // The rows' count is known unless every step is a row (plus a row per segment end and shock
  // precursor): one allocation, no copies as the table grows.  A ~100 kB table grown by doubling
  // peaks at 1.5x its size, and in a process that runs many paths (bench, sweep) each run's freed
  // heap top was handed back to the system and its pages faulted in again by the next run.
  if (!every) res.rows.reserve(out.times().size() + 2 * path.segments.size() + 1);
  if (every || out.takeUpTo(0.0)) pushRow({state, 0});
  double tSegStart = 0.0;
  for (std::size_t k = 0; k < path.segments.size(); ++k) {
    const Segment& seg = path.segments[k];
    const double tSegEnd = tSegStart + seg.duration;
    if (seg.kind == SegmentKind::Reset) {  // SPEC §4: back to the initial state, in the rotated frame
      state = model.initialState();
      state.t = tSegStart;
      state.F = rot.R(tSegStart);
      up = 0.0;
      if (sens) {
        sens->state = sens->params.initialTangents();
        sens->up.assign(sens->params.size(), 0.0);
      }
      res.events.reset();
    }
    // The plan is in the path frame: F and sigma of the start state rotated back by R(tStart)^T.
    const Mat3 R0 = rot.R(tSegStart);
    const SegmentPlan plan(path, k, R0.transpose() * state.F, R0.transpose() * state.sigma() * R0, state.T, tSegStart);
    const SegmentContext c{model, path, opt, rot, k, plan, tSegStart, tSegEnd, out, res, sens ? &*sens : nullptr};

    if (seg.kind == SegmentKind::Shock) {
      // SPEC §3.6: one row, the jump's end state (two when it splits into an elastic precursor and a
      // plastic wave: the precursor's row first); rows inside the rise time are not output.
      const ShockResult sr = shockJump(model, plan, rot, state, up, advancer.rise(c, state), opt.precursors.get(), opt.rtol);
      if (!sr.ok) {
        res.ok = false;
        res.failure = segmentLabel(path, k) + ": " + sr.message + advancer.shockAdvice(sr.message);
        res.stepsUsed = res.stats.steps;
        return;
      }
      const double alphaAhead = state.alpha;
      const std::size_t firstRow = res.rows.size();
      appendShockRows(res.rows, sr, k, tSegEnd);
      const bool speedsOnly = opt.shockSpeedSensitivitiesOnly && k + 1 == path.segments.size() && !sr.split &&
                              isAlgebraicJump(model, state);
      if (sens && speedsOnly) {  // nothing reads the state's tangents after the last shock
        const ShockSensitivity ss = algebraicShockSensitivity(sens->params, model, sr, seg.shockBy, seg.shockValue, rot,
                                                              state, up, sens->state, sens->up);
        res.rows.back().dUs = ss.dUs;
        res.rows.back().dup = ss.dup;
      } else if (sens) {
        // The jump's derivatives, from solves at most kShockSensitivityRtol (a difference of two of them
        // divides their noise by the step).  A single jump: the implicit function theorem at its solution, from
        // rises without the search (implicitJumpSensitivity).  A split one: the same solve with each parameter
        // moved (its plan from the moved state ahead).
        RunOptions tight = opt;
        tight.rtol = std::min(opt.rtol, kShockSensitivityRtol);
        if (opt.atol >= 0.0) tight.atol = opt.atol * tight.rtol / opt.rtol;
        auto context = [&](const MGEOSModel& m, const RunOptions& o, const SegmentPlan& p, RunResult& scratch,
                           OutputSchedule& noRows) {
          return SegmentContext{m, path, o, rot, k, p, tSegStart, tSegEnd, noRows, scratch, nullptr};
        };
        auto movedPlan = [&](const PointState& ahead) {
          return SegmentPlan(path, k, R0.transpose() * ahead.F, R0.transpose() * ahead.sigma() * R0, ahead.T, tSegStart);
        };
        auto at = [&](const MGEOSModel& m, const PointState& ahead, double upAhead, double z) {
          const SegmentPlan p = movedPlan(ahead);
          RunResult scratch;
          OutputSchedule noRows(path);
          const SegmentContext cm = context(m, tight, p, scratch, noRows);
          return jumpAt(m, seg.shockBy, seg.shockValue, rot, ahead, upAhead, plan.tStart(), plan.tEnd(),
                        advancer.rise(cm, ahead), z);
        };
        auto solve = [&](const MGEOSModel& m, const PointState& ahead, double upAhead) {
          const SegmentPlan p = movedPlan(ahead);
          RunResult scratch;
          OutputSchedule noRows(path);
          const SegmentContext cm = context(m, tight, p, scratch, noRows);
          return shockJump(m, p, rot, ahead, upAhead, advancer.rise(cm, ahead), nullptr, opt.rtol);  // the run's split
        };
        try {
          const ShockSensitivity ss =
              sr.split ? shockSensitivity(sens->params, sr, state, up, sens->state, sens->up, solve)
                       : implicitJumpSensitivity(sens->params, model, jumpUnknown(seg.shockBy, rot, sr),
                                                 SensitivityParameters::kShockStep * jumpUnknownScale(seg.shockBy, rot, state, sr), state, up,
                                                 sens->state, sens->up, SensitivityParameters::ShockPlus, true, at);
          if (sr.split) {
            sens->attach(res.rows[firstRow], ss.precursor);
            res.rows[firstRow].dUs = ss.dUsPrecursor;
            res.rows[firstRow].dup = ss.dupPrecursor;
          }
          sens->attach(res.rows.back(), ss.state);
          res.rows.back().dUs = ss.dUs;
          res.rows.back().dup = ss.dup;
          sens->state = ss.state;
          sens->up = ss.dup;
        } catch (const std::runtime_error& e) {
          res.ok = false;
          res.failure = segmentLabel(path, k) + ": sensitivities: " + e.what();
          res.stepsUsed = res.stats.steps;
          return;
        }
      }
      if (sr.split) {
        res.notes.push_back(splitNote(path, k, sr));
        res.events.add(sr.precursor.t, k, "shock precursor");
      }
      state = res.rows.back().state;
      up = sr.up;
      res.events.add(tSegEnd, k, "shock");
      res.events.observe(tSegEnd, k, state.alpha > alphaAhead, model.melted(state.T));
      res.events.add(tSegEnd, k, "segment end");
      out.takeUpTo(tSegEnd);
      tSegStart = tSegEnd;
      continue;
    }

    const SegmentOutcome o = advancer.advance(c, state, [&](const PointState& s) { res.rows.push_back({s, k}); });
    if (!o.ok) {
      res.ok = false;
      res.failure = segmentLabel(path, k) + ", " + o.message;
      res.stepsUsed = res.stats.steps;
      return;
    }
    state = o.end;
    state.t = tSegEnd;
    // A prescribed temperature ends at its prescription.  The integrators carry T (~300 K) as a state, its
    // round-off ulps of T per step, and the next segment's prescription starts from the state's T: the heat
    // that holds T to it, q = Cv (T_end - T_start) + ..., and U inherit that round-off times Cv (on
    // tests/tolerance/copper_tiny_strain_ptemp.path, U 2.3 J/kg, arkode-dirk's T was 2.1e-12 K off after the
    // ramp at rtol 1e-12, and its U 355 rtol off after the hold).
    if (plan.effectiveThermalMode() == ThermalMode::PrescribedTemperature) state.T = plan.temperatureAt(tSegEnd);
    if (sens) {
      if (o.endTangents.size() != sens->params.size()) {  // runScene admits only the CVODE integrators
        res.ok = false;
        res.failure = segmentLabel(path, k) + ": this integrator computes no sensitivities";
        res.stepsUsed = res.stats.steps;
        return;
      }
      sens->state = o.endTangents;
    }
    res.events.add(tSegEnd, k, "segment end");
    out.skipBefore(tSegEnd);  // emitted inside the segment
    if (every || out.takeUpTo(tSegEnd)) pushRow({state, k});
    tSegStart = tSegEnd;
  }
  res.stepsUsed = res.stats.steps;
}

}  // namespace mgd
