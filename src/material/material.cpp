#include "mgd/material/material.hpp"

#include <cmath>
#include <limits>

namespace mgd {

void configureEos(MaterialSpec& m) {
  if (!hasEosTensionOptions(m.type)) return;
  // Tension branch: UJOption if given; otherwise SPEC §3.1's linear branch, or NairnMPM HEAD's
  // default option 0 without the energy term under nairnCompat (notes §4.3, §7.11).
  m.eos.tensionLaw = m.wasSet("ujoption") ? m.UJOption : (m.nairnCompat.tension ? 0 : 1);
  m.eos.tensionEnergy = !m.nairnCompat.tension;
  m.eos.capBulkModulus(m.Kmax);
}

SourceLoc MaterialSpec::locOf(const std::string& lowerKeyword) const {
  auto it = setAt.find(lowerKeyword);
  return it != setAt.end() ? it->second : loc;
}

DerivedQuantities deriveQuantities(const MaterialSpec& m) {
  DerivedQuantities d{};
  const MieGruneisen& e = m.eos;
  d.K0 = e.K0();
  d.cteLinear = e.gamma0 * m.Cv / (3.0 * e.C0 * e.C0);
  d.etaMax = e.etaMax();
  d.bulkWaveSpeed = e.C0;
  d.longitudinalWaveSpeed = std::sqrt((d.K0 + 4.0 * m.G / 3.0) / e.rho0);
  d.shearWaveSpeed = std::sqrt(m.G / e.rho0);
  d.initialYield = initialYield(m.hardening);
  const double inf = std::numeric_limits<double>::infinity();
  if (std::isfinite(d.initialYield) && m.G > 0.0) {
    // Uniaxial strain, elastic, small strain: s_x = -(4/3) G eps, yield at (3/2)|s_x| = Y
    // (notes/reference-data.md §5e).
    d.etaHEL = d.initialYield / (2.0 * m.G);
    d.helLinear = (d.K0 + 4.0 * m.G / 3.0) * d.etaHEL;
    d.helMG = e.pressure(1.0 - d.etaHEL, 0.0) + 2.0 * d.initialYield / 3.0;
  } else {
    d.etaHEL = inf;
    d.helLinear = inf;
    d.helMG = inf;
  }
  return d;
}

}  // namespace mgd
