#include "mgd/integrate/incremental.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mgd/integrate/mixed_control.hpp"
#include "mgd/integrate/path_driver.hpp"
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

namespace {

/// NairnMPM's explicit update (SPEC §5 incremental): a fixed number of steps per segment, shared by
/// duration, with the requested output times as further step ends.
class IncrementalAdvancer final : public SegmentAdvancer {
 public:
  IncrementalAdvancer(const PathSpec& path, long N) : nSeg_(stepsPerSegment(path, N)) {}

  SegmentOutcome advance(const SegmentContext& c, const PointState& start, const Emit& emit) override {
    SegmentOutcome o;
    const double D = c.path.duration();
    const double tSegStart = c.tStart, tSegEnd = c.tEnd, duration = c.path.segments[c.index].duration;
    const long n = nSeg_[c.index];
    // Step ends: uniform in the segment, plus the requested output times inside it.
    std::vector<double> ends;
    for (long j = 1; j <= n; ++j)
      ends.push_back(j == n ? tSegEnd : tSegStart + duration * static_cast<double>(j) / static_cast<double>(n));
    const std::vector<double>& outT = c.out.times();
    for (std::size_t i = c.out.next(); i < outT.size() && outT[i] < tSegEnd; ++i)
      if (outT[i] > tSegStart) ends.push_back(outT[i]);
    std::sort(ends.begin(), ends.end());
    std::vector<double> merged;
    for (double t : ends)
      if (t > tSegStart + kTimeMerge * D && (merged.empty() || t - merged.back() > kTimeMerge * D)) merged.push_back(t);
    if (merged.empty() || merged.back() != tSegEnd) {
      if (!merged.empty() && tSegEnd - merged.back() <= kTimeMerge * D) merged.back() = tSegEnd;
      else merged.push_back(tSegEnd);
    }

    RunResult& res = c.result;
    MixedControlSolver mixed(c.model, c.plan, c.rotation);
    PointState state = start, next;
    for (double t1 : merged) {
      const double dt = t1 - state.t;
      const ThermalStep th = c.plan.thermalStep(state.t, t1, state.T);
      StepStatus st;
      if (c.plan.freeComponents().empty()) {
        const Mat3 F1 = c.rotation.R(t1) * c.plan.Fprescribed(t1);
        st = c.model.incrementalStep(state, F1, dt, th, next);
        ++res.stats.rhsEvals;
      } else {
        st = mixed.step(state, t1, th, next, res.stats);
      }
      if (!st.ok()) {
        std::ostringstream m;
        m << "step ending at t = " << t1 << " s: " << st.message;
        o.ok = false;
        o.message = m.str();
        return o;
      }
      if (next.alpha > state.alpha) ++res.stats.plasticSteps;
      res.events.observe(t1, c.index, next.alpha > state.alpha, c.model.melted(next.T));
      state = next;
      state.t = t1;
      ++res.stats.steps;
      if (t1 < tSegEnd && (c.out.every() || c.out.takeUpTo(t1))) emit(state);
    }
    o.end = state;
    return o;
  }

  RiseRunner rise(const SegmentContext& c, const PointState& ahead) override {
    (void)ahead;  // the runner starts from the state it is given (a split shock's plastic wave: the HEL state)
    return incrementalRise(c.model, c.rotation, nSeg_[c.index], c.result.stats);
  }

 private:
  std::vector<long> nSeg_;
};

}  // namespace

RunResult IncrementalIntegrator::run(const MGEOSModel& model, const PathSpec& path, const RunOptions& opt) const {
  RunResult res;
  res.integrator = std::string(name());
  res.notes.push_back(
      "incremental: p is computed from U at the start of each step (NairnMPM), so p and U of a row agree to first "
      "order in the step; the CSV holds the stress the algorithm holds");
  IncrementalAdvancer advancer(path, opt.steps.value_or(path.steps.value_or(kDefaultSteps)));
  drivePath(model, path, opt, advancer, res);
  return res;
}

const std::vector<IntegratorEntry>& integratorTable() {
  // The one list of integrators: the CLI's --integrator help and checks, makeIntegrator, the tests'
  // per-integrator loops and the bench read it.
  static const std::vector<IntegratorEntry> table = {
      {"incremental", "NairnMPM's explicit update, fixed steps", false, false,
       [](std::string_view) { return std::unique_ptr<Integrator>(new IncrementalIntegrator()); }},
      {"cvode-bdf", "SUNDIALS CVODE, variable-order BDF (stiff), error controlled", true, true,
       [](std::string_view n) { return std::unique_ptr<Integrator>(new SundialsIntegrator(OdeMethod::CvodeBdf, n)); }},
      {"cvode-adams", "SUNDIALS CVODE, Adams-Moulton, error controlled", true, true,
       [](std::string_view n) { return std::unique_ptr<Integrator>(new SundialsIntegrator(OdeMethod::CvodeAdams, n)); }},
      {"arkode-erk", "SUNDIALS ARKODE, explicit Dormand-Prince 5(4), error controlled", true, false,
       [](std::string_view n) { return std::unique_ptr<Integrator>(new SundialsIntegrator(OdeMethod::ArkodeErk, n)); }},
      {"arkode-dirk", "SUNDIALS ARKODE, diagonally implicit ARK5(4)8L[2]SA, error controlled", true, false,
       [](std::string_view n) { return std::unique_ptr<Integrator>(new SundialsIntegrator(OdeMethod::ArkodeDirk, n)); }},
  };
  return table;
}

std::unique_ptr<Integrator> makeIntegrator(std::string_view name) {
  for (const auto& e : integratorTable())
    if (e.name == name) return e.make(e.name);
  return nullptr;
}

bool hasForwardSensitivities(std::string_view name, std::string* names) {
  bool has = false;
  std::vector<std::string_view> capable;
  for (const auto& e : integratorTable()) {
    if (e.forwardSensitivities) capable.push_back(e.name);
    if (e.forwardSensitivities && e.name == name) has = true;
  }
  if (names) {
    names->clear();
    for (std::size_t i = 0; i < capable.size(); ++i)
      *names += std::string(i == 0 ? "" : i + 1 == capable.size() ? " or " : ", ") + std::string(capable[i]);
  }
  return has;
}

std::vector<std::string> integratorNames() {
  std::vector<std::string> names;
  for (const auto& e : integratorTable()) names.emplace_back(e.name);
  return names;
}

}  // namespace mgd
