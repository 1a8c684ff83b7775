// The driver: binds a scene's material to its path and runs the chosen integrator.
#pragma once

#include <optional>

#include "mgd/run/error_estimate.hpp"
#include "mgd/integrate/integrator.hpp"
#include "mgd/run/physics_plan.hpp"
#include "mgd/io/scene.hpp"

namespace mgd {

struct RunReport {
  RunResult result;
  RunOptions options;
  PhysicsPlan physics;
  double wallSeconds = 0.0;
  std::optional<ErrorEstimate> errorEstimate;  ///< run --estimate-error
};

/// run/sweep --sensitivity's requirements (issue 13): a CVODE integrator (a nairnCompat material runs
/// incremental) and names of numeric properties of the material (or Temperature); throws InputError.
/// Returns the names spelled as the input keywords (ajc -> Ajc), as the columns name them.
std::vector<std::string> checkSensitivities(const Scene& scene, const RunOptions& options);
/// Throws InputError (at the material's line) where `integrator` refuses the scene's material: arkode-dirk and a
/// hardening exponent in [0.85, 1) (driver.cpp kDirkXiExponentLimit).  runScene calls it.
void checkIntegratorForMaterial(const Scene& scene, const std::string& integrator);

/// Run a scene; throws InputError (no file line) for an unknown integrator name.
RunReport runScene(const Scene& scene, const RunOptions& options);

}  // namespace mgd
