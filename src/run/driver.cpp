#include "mgd/run/driver.hpp"

#include <chrono>

#include "mgd/integrate/sensitivity.hpp"
#include "mgd/integrate/shock.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/material_parser.hpp"

namespace mgd {

namespace {
/// The sensitivities' view of the material parser's property table and the CSV's columns.
std::shared_ptr<const SensitivityHooks> sensitivityHooks() {
  static const auto hooks = std::make_shared<const SensitivityHooks>(SensitivityHooks{
      [](const MaterialSpec& m, const std::string& key) { return materialPropertyValue(m, key); },
      [](MaterialSpec& m, const std::string& key, double v) { setMaterialProperty(m, key, v); },
      materialKeywords(),
      [](const OutputRow& row, const PointState& d) { return csvDerivatives(row, d); }});
  return hooks;
}
}  // namespace

std::vector<std::string> checkSensitivities(const Scene& scene, const RunOptions& options) {
  if (options.sensitivities.empty()) return {};
  const std::string integrator = scene.material().nairnCompat.any() ? "incremental" : options.integrator;
  std::string capable;
  if (!hasForwardSensitivities(integrator, &capable))
    throw InputError({}, "", "--sensitivity needs a CVODE integrator (" + capable + "), not " + integrator);
  return SensitivityParameters(MGEOSModel(scene.material(), scene.path.T0), options.sensitivities, sensitivityHooks())
      .names();
}

RunReport runScene(const Scene& scene, const RunOptions& given) {
  RunOptions options = given;
  if (!options.sensitivities.empty() && !options.sensitivityHooks) options.sensitivityHooks = sensitivityHooks();
  std::string compatNote;
  if (scene.material().nairnCompat.any() && options.integrator != "incremental") {
    // NairnMPM's conventions are those of its discrete update: only `incremental` reproduces them.
    if (options.integratorGiven)
      throw InputError(scene.material().locOf("nairncompat"), "nairnCompat",
                       "reproduces NairnMPM's discrete update and runs with --integrator incremental only (got '" +
                           options.integrator + "')");
    options.integrator = "incremental";
    compatNote = "nairnCompat: integrator incremental (NairnMPM's own discrete update)";
  }
  auto integ = makeIntegrator(options.integrator);
  if (!integ)
    throw InputError({}, "--integrator", "unknown integrator '" + options.integrator + "'" +
                                             suggestion(options.integrator, integratorNames()));
  options.sensitivities = checkSensitivities(scene, options);
  MGEOSModel model(scene.material(), scene.path.T0);
  // Shocks from the same state (a Hugoniot made of Reset and Shock segments) share their elastic precursor.
  if (!options.precursors) options.precursors = std::make_shared<PrecursorCache>();
  RunReport rep;
  rep.options = options;
  rep.physics = planPhysics(scene, options.columns, options.noSkip);
  model.setActive(rep.physics.temperature, rep.physics.deviatoric, rep.physics.reducedState);
  const auto t0 = std::chrono::steady_clock::now();
  rep.result = integ->run(model, scene.path, options);
  for (const auto& d : rep.physics.decisions) rep.result.notes.push_back(d);
  if (!compatNote.empty()) rep.result.notes.push_back(compatNote);
  rep.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace mgd
