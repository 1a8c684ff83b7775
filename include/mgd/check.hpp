// `mgdriver check`: validate a path file and print the derived quantities of its material
// (K0, the CTE from gamma0 and Cv, eta_max, wave speeds, the uniaxial-strain HEL).
#pragma once

#include <string>

#include "mgd/io/scene.hpp"

namespace mgd {

std::string checkReport(const Scene& scene);

}  // namespace mgd
