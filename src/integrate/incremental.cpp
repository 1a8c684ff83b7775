#include "mgd/integrate/incremental.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mgd {

namespace {

/// Times closer than this fraction of the path duration are the same time.
constexpr double kTimeMerge = 1e-12;

std::string segmentLabel(const PathSpec& path, std::size_t k) {
  const Segment& s = path.segments[k];
  return "segment " + std::to_string(k + 1) + " (" + s.kind + ", line " + std::to_string(s.loc.line) + ")";
}

}  // namespace

std::vector<double> outputTimes(const PathSpec& path, const std::vector<double>& stepTimes) {
  const double D = path.duration();
  std::vector<double> t;
  switch (path.output.mode) {
    case OutputControl::Mode::EveryStep:
      t.push_back(0.0);
      t.insert(t.end(), stepTimes.begin(), stepTimes.end());
      break;
    case OutputControl::Mode::Rows:
      for (long i = 0; i < path.output.rows; ++i)
        t.push_back(D * static_cast<double>(i) / static_cast<double>(path.output.rows - 1));
      break;
    case OutputControl::Mode::Times:
      t = path.output.times;
      break;
  }
  for (auto& x : t) x = std::clamp(x, 0.0, D);
  return t;
}

RunResult IncrementalIntegrator::run(const MGEOSModel& model, const PathSpec& path, const RunOptions& opt) const {
  RunResult res;
  res.integrator = std::string(name());
  res.notes.push_back(
      "incremental: p is computed from U at the start of each step (NairnMPM), so p and U of a row agree to first "
      "order in the step; the CSV holds the stress the algorithm holds");
  const Trajectory traj(path);
  const double D = traj.duration();
  const long N = opt.steps.value_or(path.steps.value_or(kDefaultSteps));

  // Step end times: uniform within each segment, plus the requested output times.
  std::vector<double> uniform;
  std::vector<std::size_t> segOf;
  for (std::size_t k = 0; k < traj.size(); ++k) {
    const double t0 = traj.startTime(k), t1 = traj.endTime(k);
    const long nk = std::max<long>(1, std::lround(static_cast<double>(N) * (t1 - t0) / D));
    for (long j = 1; j <= nk; ++j) uniform.push_back(j == nk ? t1 : t0 + (t1 - t0) * static_cast<double>(j) / static_cast<double>(nk));
  }
  std::vector<double> outT = outputTimes(path, uniform);
  std::vector<double> grid = uniform;
  grid.insert(grid.end(), outT.begin(), outT.end());
  std::sort(grid.begin(), grid.end());
  std::vector<double> steps;
  for (double t : grid)
    if (t > kTimeMerge * D && (steps.empty() || t - steps.back() > kTimeMerge * D)) steps.push_back(t);
  // Segment ends are exact: snap each merged time to the nearest segment end when it is one.
  for (auto& t : steps)
    for (std::size_t k = 0; k < traj.size(); ++k)
      if (std::abs(t - traj.endTime(k)) <= kTimeMerge * D) t = traj.endTime(k);

  auto isOutput = [&](double t, std::size_t& next) {
    bool hit = false;
    while (next < outT.size() && outT[next] <= t + kTimeMerge * D) {
      hit = true;
      ++next;
    }
    return hit;
  };

  PointState state = model.initialState();
  std::size_t nextOut = 0;
  if (isOutput(0.0, nextOut)) res.rows.push_back({state, 0});
  std::size_t k = 0;
  PointState next;
  for (double t1 : steps) {
    while (k + 1 < traj.size() && t1 > traj.endTime(k) + kTimeMerge * D) ++k;
    const double dt = t1 - state.t;
    ThermalStep th;
    th.mode = traj.thermal(k);
    const StepStatus st = model.incrementalStep(state, traj.F(k, t1), dt, th, next);
    ++res.stats.rhsEvals;
    if (!st.ok()) {
      std::ostringstream o;
      o << segmentLabel(path, k) << ", step ending at t = " << t1 << " s: " << st.message;
      res.ok = false;
      res.failure = o.str();
      return res;
    }
    if (next.alpha > state.alpha) ++res.stats.plasticSteps;
    state = next;
    state.t = t1;
    ++res.stats.steps;
    if (isOutput(t1, nextOut)) res.rows.push_back({state, k});
  }
  res.stepsUsed = res.stats.steps;
  return res;
}

std::unique_ptr<Integrator> makeIntegrator(std::string_view name) {
  if (name == "incremental") return std::make_unique<IncrementalIntegrator>();
  return nullptr;
}

std::vector<std::string> integratorNames() { return {"incremental"}; }

}  // namespace mgd
