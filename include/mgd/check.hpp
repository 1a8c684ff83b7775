// `mgdriver check`: validate a path file and print the derived quantities of its material
// (K0, the CTE from gamma0 and Cv, eta_max, wave speeds, the uniaxial-strain HEL).
#pragma once

#include <string>
#include <vector>

#include "mgd/integrate/integrator.hpp"

#include "mgd/io/scene.hpp"

namespace mgd {

std::string checkReport(const Scene& scene);

// ---- Where a result leaves the model's domain: warnings, not errors (README "Domain warnings").
//  * compression: eta within 10 % of the compression limit (eta >= 0.9 eta_max), where the EOS's
//    denominator 1 - S1 eta - S2 eta^2 - S3 eta^3 heads to 0 and p grows without bound;
//  * melt: T at or above the law's melt temperature (meltOnset: Johnson-Cook's Tmjc; the flow stress is 0
//    there; the first output row past it);
//  * fit range: a stress target, a shock stress or a pressure above p_fit = rho0 C0^2 (1 + S1), the
//    Hugoniot pressure of the linear Us-up fit at up = C0, about where the shock data such fits are
//    made from end (e.g. Marsh 1980 copper: to 366 GPa; the seed copper's p_fit is 346 GPa);
//  * tension: p below -K0/100 (1 % volumetric tension), where the linear tension branch of the EOS
//    has no cavitation or spall.

/// p_fit = rho0 C0^2 (1 + S1), Pa.
double fitPressureLimit(const MaterialSpec& m);
/// The tension warning level, Pa (negative): -K0/100.
double tensionPressureLimit(const MaterialSpec& m);
/// Warnings the path's own targets raise (stress targets, shock stresses above p_fit), before a run.
std::vector<Warning> pathDomainWarnings(const Scene& scene);
/// Warnings from a run's rows (compression limit, melt, pressure above p_fit, tension), with the time
/// of the first row past each level; one message per kind.
std::vector<Warning> resultDomainWarnings(const Scene& scene, const std::vector<OutputRow>& rows);

}  // namespace mgd
