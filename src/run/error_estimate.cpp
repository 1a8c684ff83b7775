#include "mgd/run/error_estimate.hpp"

#include <algorithm>
#include <cstdio>

#include "mgd/run/driver.hpp"
#include "mgd/io/compare.hpp"
#include "mgd/io/csv.hpp"

namespace mgd {

namespace {
constexpr double kTightening = 1000.0;
constexpr double kMinRtol = 1e-14, kMinAtol = 1e-17;
constexpr long kRichardsonFactor = 4;

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}
}  // namespace

RunOptions refinedOptions(const RunOptions& used, const RunResult& first, bool& richardson) {
  RunOptions o = used;
  o.precursors.reset();  // the tighter run computes its own shock precursors
  o.integrator = first.integrator.empty() ? used.integrator : first.integrator;
  o.integratorGiven = true;
  richardson = o.integrator == "incremental";
  if (richardson) {
    o.steps = std::max<long>(1, first.stepsUsed) * kRichardsonFactor;
  } else {
    o.rtol = std::max(used.rtol / kTightening, kMinRtol);
    o.atol = std::max(used.effectiveAtol() / kTightening, kMinAtol);
  }
  return o;
}

std::vector<std::pair<std::string, double>> scaledDifferences(const Scene& scene, const RunReport& a, const RunReport& b) {
  const bool shocks = scene.path.hasShocks();
  const CsvTable ta = parseCsv(renderCsv(a.result.rows, shocks, a.physics.columns), "first run");
  const CsvTable tb = parseCsv(renderCsv(b.result.rows, shocks, b.physics.columns), "second run");
  CompareOptions opt;
  opt.rtol = 0.0;
  opt.atol = 0.0;
  const CompareResult r = compareTables(ta, "first run", tb, "second run", opt);
  // Scale: a column's max |b|, but the stresses share the largest stress (a prescribed-zero component
  // is measured against the stress scale, not against its own round-off), the energies (U, phi, q) the
  // largest energy, and F and J at least 1.
  auto group = [](const std::string& n) {
    if (n.size() > 4 && n.compare(n.size() - 4, 4, "_MPa") == 0) return 1;
    if (n == "U_J_kg" || n == "phi_J_kg" || n == "q_J_kg") return 2;
    if (n == "J" || (n.size() == 3 && n[0] == 'F')) return 3;
    return 0;
  };
  double groupScale[4] = {0.0, 1e-3 * scene.material().eos.K0() * 1e-6, 0.0, 1.0};  // stresses >= 1e-3 K0, MPa
  for (const auto& c : r.columns) groupScale[group(c.name)] = std::max(groupScale[group(c.name)], c.maxAbsReference);
  std::vector<std::pair<std::string, double>> out;
  for (const auto& c : r.columns) {
    if (c.name == "eta") continue;  // 1 - J: J's error again
    const int gi = group(c.name);
    const double scale = gi == 0 ? c.maxAbsReference : groupScale[gi];
    out.emplace_back(c.name, scale > 0.0 ? c.maxAbsError / scale : c.maxAbsError);
  }
  return out;
}

ErrorEstimate estimateError(const Scene& scene, const RunOptions& used, const RunReport& first) {
  ErrorEstimate e;
  bool richardson = false;
  const RunOptions o = refinedOptions(used, first.result, richardson);
  e.method = richardson ? "second run at " + std::to_string(*o.steps) + " steps (" + std::to_string(kRichardsonFactor) +
                              "x), Richardson for first order: (4/3) |a - b|"
                        : "second run at rtol " + g(o.rtol) + ", atol " + g(o.atol) + " (" + o.integrator + "): |a - b|";
  if (!first.result.ok) {
    e.note = "the run failed: no estimate";
    return e;
  }
  const RunReport second = runScene(scene, o);
  if (!second.result.ok) {
    e.note = "the second run failed: " + second.result.failure;
    return e;
  }
  const double factor = richardson ? double(kRichardsonFactor) / double(kRichardsonFactor - 1) : 1.0;
  e.columns = scaledDifferences(scene, first, second);
  for (auto& [name, v] : e.columns) {
    v *= factor;
    if (v >= e.overall) {
      e.overall = v;
      e.worstColumn = name;
    }
  }
  e.ok = true;
  return e;
}

}  // namespace mgd
