// Units: input follows NairnMPM's legacy units (SPEC §1); everything inside mgdriver is SI
// (Pa, kg/m^3, m/s, J/kg, J/(kg K), K, s). These are the only conversion factors in the code.
#pragma once

namespace mgd::units {

inline constexpr double MPa = 1.0e6;            ///< Pa per MPa (G, yield, Ep, Ajc, Bjc, yieldMax)
inline constexpr double g_per_cm3 = 1000.0;     ///< kg/m^3 per g/cm^3 (rho)
inline constexpr double per_MPa = 1.0e-6;       ///< 1/Pa per 1/MPa (GPpG0)
inline constexpr double MPa_s = 1.0e6;          ///< Pa s per MPa s (C2SL)
inline constexpr double eV_over_k = 1.0 / 8.617332478e-5;  ///< K per eV (Uk/k), NairnMPM's constant

}  // namespace mgd::units
