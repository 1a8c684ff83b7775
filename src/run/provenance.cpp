#include "mgd/run/provenance.hpp"

#include "mgd/io/material_parser.hpp"

#include <cstdint>
#include <cstdio>
#include <sstream>

#ifndef MGD_VERSION
#define MGD_VERSION "unknown"
#endif

namespace mgd {

std::string fnv1a64Hex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string_view mgdriverVersion() { return MGD_VERSION; }

std::string provenancePathFor(const std::string& csvPath) {
  const std::string ext = ".csv";
  if (csvPath.size() > ext.size() && csvPath.compare(csvPath.size() - ext.size(), ext.size(), ext) == 0)
    return csvPath.substr(0, csvPath.size() - ext.size()) + ".provenance.json";
  return csvPath + ".provenance.json";
}

std::string provenanceJson(const Scene& scene, const RunReport& rep, const std::string& csvPath,
                           const std::vector<Warning>& domainWarnings) {
  const RunResult& r = rep.result;
  std::ostringstream o;
  o.precision(17);
  o << "{\n";
  o << "  \"mgdriver_version\": " << jsonQuoted(std::string(mgdriverVersion())) << ",\n";
  o << "  \"input_file\": " << jsonQuoted(scene.file) << ",\n";
  o << "  \"input_fnv1a64\": " << jsonQuoted(fnv1a64Hex(scene.text)) << ",\n";
  o << "  \"includes\": [";
  for (std::size_t i = 0; i < scene.includes.size(); ++i)
    o << (i ? ", " : "") << "{\"file\": " << jsonQuoted(scene.includes[i].first)
      << ", \"fnv1a64\": " << jsonQuoted(fnv1a64Hex(scene.includes[i].second)) << "}";
  o << "],\n";
  o << "  \"output_csv\": " << jsonQuoted(csvPath) << ",\n";
  o << "  \"material\": " << jsonQuoted(scene.material().id) << ",\n";
  o << "  \"material_type\": " << jsonQuoted(std::string(materialTypeName(scene.material().type))) << ",\n";
  o << "  \"hardening\": " << jsonQuoted(std::string(hardeningName(scene.material().hardening))) << ",\n";
  o << "  \"conventions\": " << jsonQuoted(scene.material().nairnCompat.any() ? "nairnCompat" : "SPEC") << ",\n";
  o << "  \"integrator\": " << jsonQuoted(r.integrator) << ",\n";
  o << "  \"steps\": " << r.stepsUsed << ",\n";
  o << "  \"rtol\": " << rep.options.rtol << ",\n";
  o << "  \"atol\": " << rep.options.effectiveAtol() << ",\n";
  o << "  \"status\": " << jsonQuoted(r.ok ? "ok" : "failed") << ",\n";
  if (!r.ok) o << "  \"failure\": " << jsonQuoted(r.failure) << ",\n";
  o << "  \"rows\": " << r.rows.size() << ",\n";
  o << "  \"wall_s\": " << rep.wallSeconds << ",\n";
  o << "  \"stats\": {\"steps\": " << r.stats.steps << ", \"rhs_evals\": " << r.stats.rhsEvals
    << ", \"jac_evals\": " << r.stats.jacEvals << ", \"err_test_fails\": " << r.stats.errTestFails
    << ", \"conv_fails\": " << r.stats.convFails << ", \"events\": " << r.stats.events
    << ", \"plastic_steps\": " << r.stats.plasticSteps << "},\n";
  const InvariantResiduals& iv = r.invariants;
  o << "  \"invariants\": {\"seq_over_sigma_y\": " << iv.yieldExcess << ", \"surface_distance\": " << iv.surfaceDistance
    << ", \"alpha_decrease\": " << iv.alphaDecrease << ", \"phi_decrease_J_kg\": " << iv.dissipationDecrease
    << ", \"plastic_increment_over_allowed\": " << iv.plasticJump
    << ", \"dissipation_mismatch\": " << iv.dissipationMismatch << ", \"stress_target\": " << iv.stressTarget
    << ", \"steps_redone\": " << iv.rejected << "},\n";
  o << "  \"events\": [";
  for (std::size_t i = 0; i < r.events.events.size(); ++i) {
    const RunEvent& e = r.events.events[i];
    o << (i ? ", " : "") << "{\"t_s\": " << e.t << ", \"event\": " << jsonQuoted(e.name) << ", \"segment\": " << e.segment + 1
      << "}";
  }
  o << "],\n";
  o << "  \"events_unlisted\": " << r.events.unlisted << ",\n";
  o << "  \"columns\": [";
  for (std::size_t i = 0; i < rep.physics.columns.size(); ++i) o << (i ? ", " : "") << jsonQuoted(rep.physics.columns[i]);
  o << "],\n";
  if (!rep.options.sensitivities.empty()) {  // run --sensitivity: the d(column)/d(parameter) columns' parameters
    o << "  \"sensitivities\": [";
    for (std::size_t i = 0; i < rep.options.sensitivities.size(); ++i)
      o << (i ? ", " : "") << jsonQuoted(rep.options.sensitivities[i]);
    o << "],\n  \"sensitivity_values\": [";  // each parameter's value, in input units
    for (std::size_t i = 0; i < rep.options.sensitivities.size(); ++i) {
      const std::string& k = rep.options.sensitivities[i];
      const auto v = iequals(k, "Temperature") ? std::optional<double>(scene.path.T0)
                                                : materialPropertyValue(scene.material(), k);
      o << (i ? ", " : "") << (v ? *v : 0.0);
    }
    o << "],\n";
  }
  o << "  \"no_skip\": " << (rep.options.noSkip ? "true" : "false") << ",\n";
  o << "  \"physics\": [";
  for (std::size_t i = 0; i < rep.physics.decisions.size(); ++i) o << (i ? ", " : "") << jsonQuoted(rep.physics.decisions[i]);
  o << "],\n";
  o << "  \"notes\": [";
  for (std::size_t i = 0; i < r.notes.size(); ++i) o << (i ? ", " : "") << jsonQuoted(r.notes[i]);
  o << "],\n";
  if (rep.errorEstimate) {
    const ErrorEstimate& e = *rep.errorEstimate;
    o << "  \"error_estimate\": {\"ok\": " << (e.ok ? "true" : "false") << ", \"method\": " << jsonQuoted(e.method);
    if (e.ok) {
      o << ", \"overall\": " << e.overall << ", \"worst_column\": " << jsonQuoted(e.worstColumn)
        << ", \"measure\": \"max |err| / max |value| per column\", \"columns\": {";
      for (std::size_t i = 0; i < e.columns.size(); ++i)
        o << (i ? ", " : "") << jsonQuoted(e.columns[i].first) << ": " << e.columns[i].second;
      o << "}";
    } else {
      o << ", \"note\": " << jsonQuoted(e.note);
    }
    o << "},\n";
  }
  o << "  \"warnings\": [";
  for (std::size_t i = 0; i < scene.warnings.size(); ++i)
    o << (i ? ", " : "") << jsonQuoted(formatLoc(scene.warnings[i].loc) + scene.warnings[i].message);
  for (std::size_t i = 0; i < domainWarnings.size(); ++i)
    o << (i || !scene.warnings.empty() ? ", " : "")
      << jsonQuoted(formatLoc(domainWarnings[i].loc) + domainWarnings[i].message);
  o << "]\n}\n";
  return o.str();
}

}  // namespace mgd
