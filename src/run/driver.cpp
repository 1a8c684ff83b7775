#include "mgd/run/driver.hpp"

#include <chrono>
#include <sstream>
#include <variant>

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

/// arkode-dirk refuses a power-law hardening exponent at and above this (README, Integrators: "arkode-dirk and
/// a hardening exponent near 1").  With xi = alpha^n carried (hardening.hpp xiExponent) the flow rate after
/// yield onset, alpha' = w xi', has w = alpha^(1-n)/n, which varies like xi^((1-n)/n) over the decades of xi the
/// steps cover from the onset on: a nearly logarithmic kink that arkode-dirk's error estimate does not see
/// (its embedded solution is made of the same implicit stages); its error grew with the step, not with rtol
/// (physics-fuzz cases 028, 029: 3e-5 .. 2e-4 at rtol 1e-6 .. 1e-12; Nonlinear2 in uniaxial stress and
/// strain: n 0.7 .. 0.88 within 14 rtol at rtol 1e-4 .. 1e-12, n 0.9 32 rtol at 1e-4, n 0.92 .. 0.99 up to
/// 1e3 .. 1e7 rtol).  The other integrators met 23 rtol on the same paths at n 0.95 .. 0.999.
constexpr double kDirkXiExponentLimit = 0.85;

void checkIntegratorForMaterial(const Scene& scene, const std::string& integrator) {
  const MaterialSpec& m = scene.material();
  const double n = xiExponent(m.hardening);
  if (integrator != "arkode-dirk" || n < kDirkXiExponentLimit) return;
  const std::string key = std::holds_alternative<JohnsonCookHardening>(m.hardening) ? "njc" : "nhard";
  std::ostringstream o;
  o << "is " << n << ": arkode-dirk does not integrate the onset of flow of a hardening exponent in [" << kDirkXiExponentLimit
    << ", 1) within its tolerance (the flow rate grows like alpha^(1-n) from yield onset, a kink its error estimate "
       "does not see; README, Integrators); use cvode-bdf (the default), cvode-adams or arkode-erk";
  throw InputError(m.locOf(key), key, o.str());
}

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
  checkIntegratorForMaterial(scene, options.integrator);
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
