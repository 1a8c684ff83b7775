#include "mgd/check.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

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
  out += line("fit range p_fit = rho0 C0^2 (1+S1)", fitPressureLimit(m) * 1e-6, "MPa");
  out += line("tension level -K0/100", tensionPressureLimit(m) * 1e-6, "MPa");
  for (const auto& w : pathDomainWarnings(scene)) out += "warning: " + formatLoc(w.loc) + w.message + "\n";
  return out;
}

double fitPressureLimit(const MaterialSpec& m) { return m.eos.K0() * (1.0 + m.eos.S1); }

double tensionPressureLimit(const MaterialSpec& m) { return -0.01 * m.eos.K0(); }

namespace {
std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}
}  // namespace

std::vector<Warning> pathDomainWarnings(const Scene& scene) {
  const MaterialSpec& m = scene.material();
  const double pFit = fitPressureLimit(m);
  std::vector<Warning> out;
  for (const auto& seg : scene.path.segments) {
    for (std::size_t j = 0; j < seg.stressTarget.size(); ++j)
      if (seg.stressTarget[j] && std::abs(*seg.stressTarget[j]) > pFit)
        out.push_back({seg.loc, std::string("domain: the stress target ") + kStressNames[j] + " = " +
                                    num(*seg.stressTarget[j] * 1e-6) + " MPa is beyond what the EOS fit can mean: |s| > p_fit = "
                                    "rho0 C0^2 (1 + S1) = " + num(pFit * 1e-6) + " MPa (the Us-up fit's Hugoniot at up = C0)"});
    if (seg.kind == SegmentKind::Shock && seg.shockBy == ShockTarget::LongitudinalStress && seg.shockValue > pFit)
      out.push_back({seg.loc, "domain: the shock stress " + num(seg.shockValue * 1e-6) +
                                  " MPa is beyond what the EOS fit can mean: > p_fit = rho0 C0^2 (1 + S1) = " +
                                  num(pFit * 1e-6) + " MPa"});
    if (seg.kind == SegmentKind::Shock && seg.shockBy == ShockTarget::ParticleVelocity && seg.shockValue > m.eos.C0)
      out.push_back({seg.loc, "domain: the shock's particle velocity " + num(seg.shockValue) +
                                  " m/s is beyond what the EOS fit can mean: up > C0 = " + num(m.eos.C0) + " m/s"});
  }
  return out;
}

std::vector<Warning> resultDomainWarnings(const Scene& scene, const std::vector<OutputRow>& rows) {
  const MaterialSpec& m = scene.material();
  const double etaMax = m.eos.etaMax(), pFit = fitPressureLimit(m), pTension = tensionPressureLimit(m);
  const std::optional<double> Tm = meltOnset(m.hardening, 0.0);  // none for a law that does not melt
  std::vector<Warning> out;
  bool nearLimit = false, melted = false, pastFit = false, tension = false;
  const SourceLoc where{scene.file, 0};
  for (const auto& r : rows) {
    const PointState& s = r.state;
    const double eta = 1.0 - s.J();
    if (!nearLimit && std::isfinite(etaMax) && eta >= 0.9 * etaMax) {
      nearLimit = true;
      out.push_back({where, "domain: at t = " + num(s.t) + " s eta = " + num(eta) +
                                " is within 10 % of the compression limit eta_max = " + num(etaMax) + " (p = " +
                                num(s.p * 1e-6) + " MPa): the EOS's denominator nears 0, p grows without bound"});
    }
    if (!melted && Tm && s.T >= *Tm) {
      melted = true;
      out.push_back({where, "domain: at t = " + num(s.t) + " s T = " + num(s.T) +
                                " K is past the melt temperature Tm = " + num(*Tm) +
                                " K (first output row past it): the flow stress is 0, the solid model no longer applies"});
    }
    if (!pastFit && s.p > pFit) {
      pastFit = true;
      out.push_back({where, "domain: at t = " + num(s.t) + " s p = " + num(s.p * 1e-6) +
                                " MPa is beyond what the EOS fit can mean: p > p_fit = rho0 C0^2 (1 + S1) = " +
                                num(pFit * 1e-6) + " MPa (the Us-up fit's Hugoniot at up = C0)"});
    }
    if (!tension && s.p < pTension) {
      tension = true;
      out.push_back({where, "domain: at t = " + num(s.t) + " s p = " + num(s.p * 1e-6) + " MPa is below -K0/100 = " +
                                num(pTension * 1e-6) +
                                " MPa: tension the EOS's linear branch describes without cavitation or spall"});
    }
  }
  return out;
}

}  // namespace mgd
