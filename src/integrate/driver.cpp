#include "mgd/integrate/driver.hpp"

#include <chrono>

#include "mgd/integrate/sensitivity.hpp"
#include "mgd/integrate/shock.hpp"

namespace mgd {

void EventLog::add(double t, std::size_t seg, std::string name) {
  if (events.size() >= kMaxListed) {
    ++unlisted;
    return;
  }
  events.push_back({t, std::move(name), seg});
}

void EventLog::observe(double t, std::size_t seg, bool flowing, bool melted) {
  if (melted != melted_) add(t, seg, melted ? "melt" : "solidify");
  melted_ = melted;
  if (melted) return;  // no flow surface while melted
  if (flowing && !flowing_) add(t, seg, yielded_ ? "re-yield" : "yield onset");
  if (!flowing && flowing_) add(t, seg, "unloading");
  if (flowing) yielded_ = true;
  flowing_ = flowing;
}

void checkSensitivities(const Scene& scene, const RunOptions& options) {
  if (options.sensitivities.empty()) return;
  const std::string integrator = scene.material().nairnCompat.any() ? "incremental" : options.integrator;
  if (integrator != "cvode-bdf" && integrator != "cvode-adams")
    throw InputError({}, "", "--sensitivity needs a CVODE integrator (cvode-bdf or cvode-adams), not " + integrator);
  (void)SensitivityParameters(MGEOSModel(scene.material(), scene.path.T0), options.sensitivities);
}

RunReport runScene(const Scene& scene, const RunOptions& given) {
  RunOptions options = given;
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
  checkSensitivities(scene, options);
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
