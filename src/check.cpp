#include "mgd/check.hpp"

#include <cmath>
#include <cstdio>

namespace mgd {

namespace {
std::string line(const char* label, double v, const char* unit) {
  char buf[160];
  if (std::isinf(v))
    std::snprintf(buf, sizeof buf, "  %-34s %14s\n", label, "none");
  else
    std::snprintf(buf, sizeof buf, "  %-34s %14.6g %s\n", label, v, unit);
  return buf;
}
}  // namespace

std::string checkReport(const Scene& scene) {
  const MaterialSpec& m = scene.material();
  const PathSpec& p = scene.path;
  const DerivedQuantities d = deriveQuantities(m);
  std::string out = scene.file + ": OK\n";
  out += "material '" + m.id + "' (" + m.displayName + ", " + std::string(materialTypeName(m.type)) + ", hardening " +
         std::string(hardeningName(m.hardening)) + (m.nairnCompat.any() ? ", nairnCompat" : "") + ")\n";
  out += line("K0 = rho0 C0^2", d.K0 * 1e-6, "MPa");
  out += line("linear CTE gamma0 Cv/(3 C0^2)", d.cteLinear, "1/K");
  out += line("compression limit eta_max", d.etaMax, "");
  if (std::isfinite(m.eos.etaCap)) out += line("Kmax cap on K/K0 from eta", m.eos.etaCap, "");
  out += line("bulk wave speed C0", d.bulkWaveSpeed, "m/s");
  out += line("longitudinal wave speed", d.longitudinalWaveSpeed, "m/s");
  out += line("shear wave speed", d.shearWaveSpeed, "m/s");
  out += line("initial yield stress", d.initialYield * 1e-6, "MPa");
  out += line("uniaxial-strain HEL strain Y/(2G)", d.etaHEL, "");
  out += line("HEL, linear K: (K0+4G/3) Y/(2G)", d.helLinear * 1e-6, "MPa");
  out += line("HEL, MG pressure: p(eta_HEL)+2Y/3", d.helMG * 1e-6, "MPa");
  char buf[200];
  std::snprintf(buf, sizeof buf, "path: %zu segment(s), %.6g s, T0 = %.6g K, %s\n", p.segments.size(), p.duration(),
                p.T0, std::string(thermalModeName(p.thermal.mode)).c_str());
  out += buf;
  for (const auto& w : scene.warnings) out += "warning: " + formatLoc(w.loc) + w.message + "\n";
  return out;
}

}  // namespace mgd
