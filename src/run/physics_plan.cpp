#include "mgd/run/physics_plan.hpp"

#include <algorithm>

#include "mgd/io/csv.hpp"

namespace mgd {

bool isotropicPath(const PathSpec& path) {
  for (const auto& s : path.segments) {
    if (s.kind == SegmentKind::Shock || s.kind == SegmentKind::Velgrad || s.kind == SegmentKind::Table) return false;
    for (int c : {1, 2, 3, 5, 6, 7})
      if (s.Ftarget[static_cast<std::size_t>(c)] && *s.Ftarget[static_cast<std::size_t>(c)] != 0.0) return false;
    const auto& d = s.Ftarget;
    const bool anyDiag = d[0] || d[4] || d[8];
    if (anyDiag && !(d[0] && d[4] && d[8] && *d[0] == *d[4] && *d[4] == *d[8])) return false;
    const auto& t = s.stressTarget;
    for (std::size_t j = 3; j < 6; ++j)
      if (t[j]) return false;
    const bool anyNormal = t[0] || t[1] || t[2];
    if (anyNormal && !(t[0] && t[1] && t[2] && *t[0] == *t[1] && *t[1] == *t[2])) return false;
    if (anyDiag && anyNormal) return false;
  }
  return true;
}

PhysicsPlan planPhysics(const Scene& scene, const std::vector<std::string>& columns, bool noSkip) {
  PhysicsPlan plan;
  const MaterialSpec& m = scene.material();
  const PathSpec& p = scene.path;
  const auto all = csvColumns(p.hasShocks());
  if (columns.empty()) {
    plan.columns = all;
  } else {
    plan.columns.push_back("t_s");
    for (const auto& c : columns) {
      if (std::find(all.begin(), all.end(), c) == all.end())
        throw InputError({}, "--columns", "unknown output column '" + c + "'" + suggestion(c, all));
      if (c != "t_s") plan.columns.push_back(c);
    }
  }
  plan.mixedControl = p.hasStressControl();
  plan.shocks = p.hasShocks();
  plan.decisions.push_back(std::string("mixed-control solve: ") +
                           (plan.mixedControl ? "active (stress components are prescribed)" : "skipped (no stress control)"));
  plan.decisions.push_back(std::string("shock machinery: ") + (plan.shocks ? "active" : "skipped (no Shock segment)"));

  const bool wantT = std::find(plan.columns.begin(), plan.columns.end(), "T_K") != plan.columns.end();
  bool prescribedT = false;
  for (const auto& s : p.segments) {
    const ThermalSpec th = s.thermal.value_or(p.thermal);
    prescribedT = prescribedT || th.mode == ThermalMode::PrescribedTemperature ||
                  (s.kind == SegmentKind::Table && !s.tableTemperature.empty());
  }
  const bool tDependent = isTemperatureDependent(m.hardening);
  if (noSkip) {
    plan.decisions.push_back("temperature: integrated (--no-skip)");
  } else if (tDependent || prescribedT || wantT) {
    plan.decisions.push_back(std::string("temperature: integrated (") +
                             (tDependent ? "the hardening law depends on T" : prescribedT ? "a thermal mode prescribes T" : "T_K is output") + ")");
  } else {
    plan.temperature = false;
    plan.decisions.push_back("temperature: skipped (no T-dependent hardening, no prescribed T, T_K not output)");
  }
  if (noSkip) {
    plan.decisions.push_back("deviatoric response: integrated (--no-skip)");
  } else if (m.G == 0.0) {
    plan.deviatoric = false;
    plan.decisions.push_back("deviatoric response: skipped (G = 0: hydrodynamic)");
  } else if (isotropicPath(p)) {
    plan.deviatoric = false;
    plan.decisions.push_back("deviatoric response: skipped (isotropic path: the deviator stays zero)");
  } else {
    plan.decisions.push_back("deviatoric response: integrated");
  }
  plan.reducedState = !noSkip;
  plan.decisions.push_back(noSkip ? "ODE state: every component (--no-skip)"
                                  : "ODE state: per segment, without the components no output reads or that stay zero "
                                    "(plastic strain; heat with no source; off-diagonal deviator on unrotated diagonal "
                                    "ramps)");
  plan.plasticity = plan.deviatoric && !isElasticOnly(m.hardening);
  if (!noSkip && plan.deviatoric && isElasticOnly(m.hardening))
    plan.decisions.push_back("plasticity: skipped (no hardening law: elastic)");
  else if (!plan.deviatoric)
    plan.decisions.push_back("plasticity: skipped (no deviator)");
  else
    plan.decisions.push_back("plasticity: active (return map / plastic-mode events only once yielding)");
  return plan;
}

}  // namespace mgd
