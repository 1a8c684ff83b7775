// A scene: one path file = material block(s) + one path (SPEC §4).  Loading validates everything that
// can be checked before a run (the material the path names, Tmjc above the reference temperature,
// det F > 0 and the compression limit along prescribed F), so a run starts only on valid input.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "mgd/diagnostics.hpp"
#include "mgd/material/material.hpp"
#include "mgd/path/path.hpp"

namespace mgd {

struct Scene {
  std::string file;                     ///< as given
  std::string text;                     ///< the file's bytes (hashed into the provenance)
  /// Every file read through `Include` (as resolved, and its bytes), in reading order.
  std::vector<std::pair<std::string, std::string>> includes;
  std::vector<MaterialSpec> materials;
  PathSpec path;
  std::vector<Warning> warnings;

  const MaterialSpec& material() const;  ///< the one the path drives
};

/// Parse text (named fileName in messages); throws InputError.  `Include "FILE"` lines are replaced by
/// FILE's commands: FILE relative to the including file's folder, else to each folder of the
/// environment variable MGD_MATERIAL_PATH (':'-separated); a missing file, an include loop or an error
/// inside an included file names the whole include chain with file:line.
Scene parseScene(const std::string& text, const std::string& fileName);

/// Read and parse a path file; throws InputError.
Scene loadScene(const std::string& fileName);

/// The checks that need both the material and the path (run by parseScene; again after a sweep
/// changes parameters): Tmjc above the reference temperature, output times, det F and the compression
/// limit along every segment whose F is known in advance.  Throws InputError.
void validateScene(const Scene& scene);

/// Durations of the segments given by a rate ('Ramp rate R', 'Ramp erate R') or a target ('Velgrad
/// until Fij V'), from the F at their start (tracked through the segments before them; an F that the
/// material's response sets, after stress control or a shock, is an InputError).  Run by parseScene;
/// again after a sweep changes a target.
///   Ramp rate R:   duration = max over the diagonal targets of |ln(Fii_target / Fii_start)| / R (the time a
///                  constant true strain rate R takes; the Ramp itself stays linear in time, so R is its
///                  mean true strain rate);
///   Ramp erate R:  duration = max |Fij_target - Fij_start| / R (the engineering rate, exact for a linear ramp);
///                  off-diagonal targets use this form under 'rate' too (R is the shear rate);
///   Velgrad until: the first time (exp(L t) F0)_ij reaches the target (constant true strain rate L).
void resolveRateDurations(Scene& scene);

/// Path keywords with one-line help (documentation and suggestions).
std::vector<std::pair<std::string, std::string>> pathKeywordHelp();

}  // namespace mgd
