#include "mgd/run/driver.hpp"

#include <chrono>

#include "mgd/integrate/shock.hpp"

namespace mgd {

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
