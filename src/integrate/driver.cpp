#include "mgd/integrate/driver.hpp"

#include <chrono>

namespace mgd {

RunReport runScene(const Scene& scene, const RunOptions& options) {
  auto integ = makeIntegrator(options.integrator);
  if (!integ)
    throw InputError({}, "--integrator", "unknown integrator '" + options.integrator + "'" +
                                             suggestion(options.integrator, integratorNames()));
  MGEOSModel model(scene.material(), scene.path.T0);
  RunReport rep;
  rep.options = options;
  rep.physics = planPhysics(scene, options.columns, options.noSkip);
  model.setActive(rep.physics.temperature, rep.physics.deviatoric);
  const auto t0 = std::chrono::steady_clock::now();
  rep.result = integ->run(model, scene.path, options);
  for (const auto& d : rep.physics.decisions) rep.result.notes.push_back(d);
  rep.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace mgd
