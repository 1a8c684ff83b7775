// A material as written in the input (SPEC §2): NairnMPM's MGEOSMaterial / HEMGEOSMaterial block,
// converted to SI, with where each property was set (for error messages that name the line).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "mgd/elasticity/elasticity.hpp"
#include "mgd/eos/mie_gruneisen.hpp"
#include "mgd/hardening/hardening.hpp"
#include "mgd/diagnostics.hpp"
#include "mgd/material/conventions.hpp"

namespace mgd {

struct MaterialSpec {
  std::string id;            ///< first argument of the Material line
  std::string displayName;   ///< second argument
  MaterialType type{};       ///< the elasticity kind it names (default: the variant's first, MGEOSMaterial)
  SourceLoc loc;             ///< the Material line

  MieGruneisen eos;          ///< rho0, C0, gamma0, S1..S3 (SI)
  double G = -1.0;           ///< shear modulus, Pa (required; 0 = hydrodynamic)
  double Cv = -1.0;          ///< heat capacity, J/(kg K) (required)
  double kCond = 0.0;        ///< thermal conductivity, W/(m K): stored, unused at a single point
  HardeningLaw hardening = ElasticOnly{};

  /// Taylor-Quinney fraction beta: dissipation = beta sigma_eq alphaDot (SPEC §3.3). Unset = NairnMPM's
  /// rule (plastic power less the energy stored by hardening).
  std::optional<double> taylorQuinney;
  NairnConventions nairnCompat;  ///< NairnMPM's own conventions (SPEC §3.5); `nairnCompat 1` sets all

  double Kmax = 0.0;         ///< HEMGEOS: cap on K/K0 in compression (<= 1: none)
  int UJOption = 0;          ///< HEMGEOS: tension volumetric energy option

  /// Lower-case keyword -> where it was set.
  std::map<std::string, SourceLoc> setAt;

  SourceLoc locOf(const std::string& lowerKeyword) const;
  bool wasSet(const std::string& lowerKeyword) const { return setAt.count(lowerKeyword) != 0; }
};

/// Set the EOS options that follow from the material type (HEMGEOS: UJOption tension branch, Kmax
/// cap; NairnMPM HEAD's choices under nairnCompat).  Idempotent; the parser and the model call it.
void configureEos(MaterialSpec& m);

/// Derived quantities printed by `mgdriver check` (SPEC §7).
struct DerivedQuantities {
  double K0;            ///< rho0 C0^2, Pa
  double cteLinear;     ///< gamma0 Cv / (3 C0^2), 1/K (the page's alpha)
  double etaMax;        ///< compression limit (inf if none)
  double bulkWaveSpeed; ///< C0, m/s
  double longitudinalWaveSpeed;  ///< sqrt((K0 + 4G/3)/rho0), m/s
  double shearWaveSpeed;         ///< sqrt(G/rho0), m/s
  double initialYield;           ///< sigma_y(0) at T = Tref, rate <= ep0, Pa (inf if elastic)
  double helLinear;     ///< uniaxial-strain HEL with linear K: (K0 + 4G/3) Y/(2G), Pa
  double helMG;         ///< the same with the MG pressure at U = 0: p(eta_HEL) + 2Y/3, Pa
  double etaHEL;        ///< Y/(2G)
};

DerivedQuantities deriveQuantities(const MaterialSpec& m);

}  // namespace mgd
