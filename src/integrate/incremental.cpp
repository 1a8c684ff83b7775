#include "mgd/integrate/incremental.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mgd/integrate/mixed_control.hpp"
#include "mgd/integrate/shock.hpp"
#include "mgd/integrate/sundials.hpp"

namespace mgd {

namespace {

}  // namespace

std::string segmentLabel(const PathSpec& path, std::size_t k) {
  const Segment& s = path.segments[k];
  return "segment " + std::to_string(k + 1) + " (" + s.keyword + ", line " + std::to_string(s.loc.line) + ")";
}

std::vector<double> outputTimes(const PathSpec& path) {
  const double D = path.duration();
  std::vector<double> t;
  if (path.output.mode == OutputControl::Mode::Rows)
    for (long i = 0; i < path.output.rows; ++i)
      t.push_back(D * static_cast<double>(i) / static_cast<double>(path.output.rows - 1));
  else if (path.output.mode == OutputControl::Mode::Times)
    t = path.output.times;
  for (auto& x : t) x = std::clamp(x, 0.0, D);
  return t;
}

std::vector<long> stepsPerSegment(const PathSpec& path, long N) {
  const double D = path.duration();
  std::vector<long> n;
  for (const auto& s : path.segments) {
    long nk = std::max<long>(1, std::lround(static_cast<double>(N) * s.duration / D));
    if (s.kind == SegmentKind::Shock) nk = std::max(nk, kShockMinSteps);
    n.push_back(nk);
  }
  return n;
}

RunResult IncrementalIntegrator::run(const MGEOSModel& model, const PathSpec& path, const RunOptions& opt) const {
  RunResult res;
  res.integrator = std::string(name());
  res.notes.push_back(
      "incremental: p is computed from U at the start of each step (NairnMPM), so p and U of a row agree to first "
      "order in the step; the CSV holds the stress the algorithm holds");
  const double D = path.duration();
  const long N = opt.steps.value_or(path.steps.value_or(kDefaultSteps));
  const std::vector<long> nSeg = stepsPerSegment(path, N);
  OutputSchedule out(path);
  const bool every = out.every();
  const std::vector<double>& outT = out.times();

  PointState state = model.initialState();
  double up = 0.0;  // particle velocity carried from shock to shock
  if (every || out.takeUpTo(0.0)) res.rows.push_back({state, 0});
  double tSegStart = 0.0;
  const RigidRotation noRotation;
  const RigidRotation& rot = path.rotation ? *path.rotation : noRotation;

  for (std::size_t k = 0; k < path.segments.size(); ++k) {
    const Segment& seg = path.segments[k];
    const double tSegEnd = tSegStart + seg.duration;
    auto fail = [&](double t, const std::string& why) {
      std::ostringstream o;
      o << segmentLabel(path, k) << ", step ending at t = " << t << " s: " << why;
      res.ok = false;
      res.failure = o.str();
      res.stepsUsed = res.stats.steps;
      return res;
    };
    if (seg.kind == SegmentKind::Reset) {
      state = model.initialState();
      state.t = tSegStart;
      state.F = rot.R(tSegStart);
      up = 0.0;
    }
    const Mat3 R0 = rot.R(tSegStart);
    const Mat3 Fbase0 = R0.transpose() * state.F;
    const Mat3 sigBase0 = R0.transpose() * state.sigma() * R0;
    const SegmentPlan plan(path, k, Fbase0, sigBase0, state.T, tSegStart);

    if (seg.kind == SegmentKind::Shock) {
      ShockResult sr = shockJump(model, plan, rot, state, up, incrementalRise(model, rot, nSeg[k], res.stats),
                                 opt.precursors.get());
      if (!sr.ok) return fail(tSegEnd, sr.message);
      appendShockRows(res.rows, sr, k, tSegEnd);
      if (sr.split) res.notes.push_back(splitNote(path, k, sr));
      state = res.rows.back().state;
      up = sr.up;
      out.takeUpTo(tSegEnd);  // rows inside the rise time are not output: the shock row stands for them
      tSegStart = tSegEnd;
      continue;
    }

    // Step ends: uniform in the segment, plus the requested output times inside it.
    std::vector<double> ends;
    for (long j = 1; j <= nSeg[k]; ++j)
      ends.push_back(j == nSeg[k] ? tSegEnd
                                  : tSegStart + seg.duration * static_cast<double>(j) / static_cast<double>(nSeg[k]));
    for (std::size_t o = out.next(); o < outT.size() && outT[o] < tSegEnd; ++o)
      if (outT[o] > tSegStart) ends.push_back(outT[o]);
    std::sort(ends.begin(), ends.end());
    std::vector<double> merged;
    for (double t : ends)
      if (t > tSegStart + kTimeMerge * D && (merged.empty() || t - merged.back() > kTimeMerge * D)) merged.push_back(t);
    if (merged.empty() || merged.back() != tSegEnd) {
      if (!merged.empty() && tSegEnd - merged.back() <= kTimeMerge * D) merged.back() = tSegEnd;
      else merged.push_back(tSegEnd);
    }

    MixedControlSolver mixed(model, plan, rot);
    PointState next;
    for (double t1 : merged) {
      const double dt = t1 - state.t;
      const ThermalStep th = plan.thermalStep(state.t, t1, state.T);
      StepStatus st;
      if (plan.freeComponents().empty()) {
        const Mat3 F1 = rot.R(t1) * plan.Fprescribed(t1);
        st = model.incrementalStep(state, F1, dt, th, next);
        ++res.stats.rhsEvals;
      } else {
        st = mixed.step(state, t1, th, next, res.stats);
      }
      if (!st.ok()) return fail(t1, st.message);
      if (next.alpha > state.alpha) ++res.stats.plasticSteps;
      state = next;
      state.t = t1;
      ++res.stats.steps;
      if (every || out.takeUpTo(t1)) res.rows.push_back({state, k});
    }
    tSegStart = tSegEnd;
  }
  res.stepsUsed = res.stats.steps;
  return res;
}

std::unique_ptr<Integrator> makeIntegrator(std::string_view name) {
  if (name == "incremental") return std::make_unique<IncrementalIntegrator>();
  if (name == "cvode-bdf") return std::make_unique<SundialsIntegrator>(OdeMethod::CvodeBdf);
  if (name == "cvode-adams") return std::make_unique<SundialsIntegrator>(OdeMethod::CvodeAdams);
  if (name == "arkode-erk") return std::make_unique<SundialsIntegrator>(OdeMethod::ArkodeErk);
  if (name == "arkode-dirk") return std::make_unique<SundialsIntegrator>(OdeMethod::ArkodeDirk);
  return nullptr;
}

std::vector<std::string> integratorNames() {
  return {"incremental", "cvode-bdf", "cvode-adams", "arkode-erk", "arkode-dirk"};
}

}  // namespace mgd
