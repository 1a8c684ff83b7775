// JSON text helpers shared by the provenance sidecar and compare's reports (no other dependency, so
// the fuzz targets link it alone).
#pragma once

#include <string>

namespace mgd {

/// s as a JSON string literal (quotes, backslashes and control characters escaped).
std::string jsonQuoted(const std::string& s);

}  // namespace mgd
