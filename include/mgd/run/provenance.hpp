// Provenance of a run (SPEC §6): version, input file and hash, integrator and its settings,
// statistics and notes, written as a JSON sidecar next to the CSV.
#pragma once

#include <string>

#include "mgd/run/driver.hpp"
#include "mgd/io/json.hpp"

namespace mgd {

/// 64-bit FNV-1a hash of bytes, as 16 hex digits.
std::string fnv1a64Hex(const std::string& bytes);

/// mgdriver's version string.
std::string_view mgdriverVersion();

/// The JSON document.  domainWarnings (mgd/check.hpp: where the result leaves the model's domain) are
/// listed in "warnings" after the input's own.
std::string provenanceJson(const Scene& scene, const RunReport& report, const std::string& csvPath,
                           const std::vector<Warning>& domainWarnings = {});

/// Where the sidecar of a CSV goes: "out.csv" -> "out.provenance.json".
std::string provenancePathFor(const std::string& csvPath);

}  // namespace mgd
