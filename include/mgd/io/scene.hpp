// A scene: one path file = material block(s) + one path (SPEC §4).  Loading validates everything that
// can be checked before a run (the material the path names, Tmjc above the reference temperature,
// det F > 0 and the compression limit along prescribed F), so a run starts only on valid input.
#pragma once

#include <string>
#include <vector>

#include "mgd/io/diagnostics.hpp"
#include "mgd/material/material.hpp"
#include "mgd/path/path.hpp"

namespace mgd {

struct Scene {
  std::string file;                     ///< as given
  std::string text;                     ///< the file's bytes (hashed into the provenance)
  std::vector<MaterialSpec> materials;
  PathSpec path;
  std::vector<Warning> warnings;

  const MaterialSpec& material() const;  ///< the one the path drives
};

/// Parse text (named fileName in messages); throws InputError.
Scene parseScene(const std::string& text, const std::string& fileName);

/// Read and parse a path file; throws InputError.
Scene loadScene(const std::string& fileName);

/// The checks that need both the material and the path (run by parseScene; again after a sweep
/// changes parameters): Tmjc above the reference temperature, output times, det F and the compression
/// limit along every segment whose F is known in advance.  Throws InputError.
void validateScene(const Scene& scene);

/// Path keywords with one-line help (documentation and suggestions).
std::vector<std::pair<std::string, std::string>> pathKeywordHelp();

}  // namespace mgd
