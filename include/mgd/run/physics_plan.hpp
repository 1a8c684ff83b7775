// Skip what a scene does not need (SPEC §5): before integrating, decide which parts of the physics
// are active -- temperature, the deviatoric response and plasticity, mixed control, shocks, output
// columns -- and say why, for the provenance.  `--no-skip` keeps everything on.
#pragma once

#include <string>
#include <vector>

#include "mgd/io/scene.hpp"

namespace mgd {

struct PhysicsPlan {
  bool temperature = true;   ///< integrate T (else T stays at T0: nothing depends on it, nobody reads it)
  bool deviatoric = true;    ///< s, plastic strain, alpha (else provably zero: G = 0 or an isotropic path)
  bool plasticity = true;    ///< yield checks, return map, plastic events
  bool mixedControl = false; ///< stress-controlled F components are solved
  bool shocks = false;       ///< Rankine-Hugoniot jumps
  /// Continuous integrators: leave out of each segment's ODE the components that no output reads
  /// (the MGEOS plastic strain) or that provably stay zero over it (the heat without a heat source;
  /// the off-diagonal deviator on an unrotated Ramp or Hold with diagonal F and deviator).
  bool reducedState = true;
  std::vector<std::string> columns;    ///< output columns, in CSV order
  std::vector<std::string> decisions;  ///< one line per part: active or skipped, and why
};

/// columns: requested output columns (empty = all); throws InputError for an unknown name.
PhysicsPlan planPhysics(const Scene& scene, const std::vector<std::string>& columns, bool noSkip);

/// True if every segment keeps F and the stress isotropic (F = f(t) I, isotropic stress targets):
/// the deviator then stays exactly zero.
bool isotropicPath(const PathSpec& path);

}  // namespace mgd
