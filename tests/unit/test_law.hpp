// A hardening law that lives in the tests (issue 18 item 6): the measure of "a new law is one header plus
// one line".  It is added to the HardeningLaw variant by the one line under MGD_TEST_LAW in
// include/mgd/hardening/hardening.hpp, which only the test build's library mgd_testlaw defines
// (tests/CMakeLists.txt); the shipped library and CLI do not have it.
//
// Voce saturation hardening (E. Voce, J. Inst. Metals 74, 537 (1948)) with a power-law rate factor,
// exponential thermal softening and linear pressure hardening:
//
//   sigma_y = [Y0 + Q (1 - exp(-b alpha))] R(alphaRate) Theta(T) P(p)
//   R     = (alphaRate/ep0)^m for alphaRate > ep0, else 1   (rate dependent above ep0, as JC's SPEC convention)
//   Theta = exp(-lambda (T - Tref))
//   P     = max(0, 1 + kappa p)                             (p the Cauchy pressure, compression positive)
//
// Every input of FlowArgs but J enters; the slopes are the closed-form partial derivatives.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mgd/hardening/flow.hpp"
#include "mgd/units.hpp"

namespace mgd {

struct VoceTestHardening {
  static constexpr std::string_view name = "VoceTest";
  static constexpr int nairnNumber = 0;  ///< not one of NairnMPM's laws: named only
  double Y0 = 1e50;        ///< initial yield stress, Pa
  double Q = 0.0;          ///< saturation increment, Pa
  double b = 1.0;          ///< saturation rate (dimensionless)
  double ep0 = 1.0;        ///< reference plastic rate, 1/s
  double m = 0.0;          ///< rate exponent
  double lambda = 0.0;     ///< thermal softening, 1/K
  double kappa = 0.0;      ///< pressure hardening, 1/Pa
  double Tref = 298.0;     ///< bound to the path's initial temperature (hardening.hpp bindReferenceTemperature)

  /// Representative parameters (copper-like: the typed checks of tests/unit/test_law_slopes.cpp use them).
  static VoceTestHardening example() {
    VoceTestHardening l;
    l.Y0 = 80e6;
    l.Q = 250e6;
    l.b = 6.0;
    l.ep0 = 1.0;
    l.m = 0.015;
    l.lambda = 6e-4;
    l.kappa = 2e-11;
    return l;
  }

  double hardening(double alpha) const { return Y0 + Q * (1.0 - std::exp(-b * alpha)); }
  double rateFactor(double rate) const { return rate > ep0 ? std::pow(rate / ep0, m) : 1.0; }
  double thermalFactor(double T) const { return std::exp(-lambda * (T - Tref)); }
  double pressureFactor(double p) const { return std::max(0.0, 1.0 + kappa * p); }
  /// sigma_y without the rate factor.
  double staticStress(const FlowArgs& a) const { return hardening(a.alpha) * thermalFactor(a.T) * pressureFactor(a.p); }

  double flowStress(const FlowArgs& a) const { return staticStress(a) * rateFactor(a.alphaRate); }
  FlowSlopes slopes(const FlowArgs& a) const {
    const double H = hardening(a.alpha), R = rateFactor(a.alphaRate), Th = thermalFactor(a.T), P = pressureFactor(a.p);
    FlowSlopes d;
    d.dAlpha = Q * b * std::exp(-b * a.alpha) * R * Th * P;
    if (a.alphaRate > ep0) d.dRate = H * Th * P * m * R / a.alphaRate;
    d.dT = -lambda * H * R * Th * P;
    if (P > 0.0) d.dP = H * R * Th * kappa;
    return d;
  }
  double initialYield() const { return Y0; }
  /// seq = sigma_static R  =>  alphaRate = ep0 (seq/sigma_static)^(1/m) (below ep0 for seq below the static
  /// stress, continuous there as JC's), the exponent capped as JC's.
  double rateForStress(double seq, const FlowArgs& a) const {
    if (m == 0.0) return 0.0;
    constexpr double kMaxRateExponent = 60.0;
    const double s0 = staticStress(a);
    if (!(s0 > 0.0)) return ep0 * std::exp(kMaxRateExponent);
    if (!(seq > 0.0)) return 0.0;
    return ep0 * std::exp(std::min(std::log(seq / s0) / m, kMaxRateExponent));
  }
  RateRange rateRange(const FlowArgs&) const { return m != 0.0 ? RateRange{ep0, RateRange{}.high} : RateRange{}; }
  bool rateDependent() const { return m != 0.0; }
  bool temperatureDependent() const { return lambda != 0.0; }
  static const std::vector<PropertyDef<VoceTestHardening>>& properties() {
    static const std::vector<PropertyDef<VoceTestHardening>> defs = {
        {"voceY0", units::MPa, &VoceTestHardening::Y0, "initial yield stress (MPa)"},
        {"voceQ", units::MPa, &VoceTestHardening::Q, "saturation increment (MPa)"},
        {"voceB", 1.0, &VoceTestHardening::b, "saturation rate b in 1 - exp(-b alpha)"},
        {"voceEp0", 1.0, &VoceTestHardening::ep0, "reference plastic rate (1/s)"},
        {"voceM", 1.0, &VoceTestHardening::m, "rate exponent m in (rate/ep0)^m"},
        {"voceLambda", 1.0, &VoceTestHardening::lambda, "thermal softening lambda in exp(-lambda (T - Tref)) (1/K)"},
        {"voceKappa", units::per_MPa, &VoceTestHardening::kappa, "pressure hardening kappa in 1 + kappa p (1/MPa)"},
    };
    return defs;
  }
  std::string validate() const {
    if (!(Y0 > 0.0)) return "voceY0 must be > 0";
    if (Q < 0.0) return "voceQ must be >= 0";
    if (!(b > 0.0)) return "voceB must be > 0";
    if (!(ep0 > 0.0)) return "voceEp0 must be > 0";
    if (m < 0.0) return "voceM must be >= 0";
    if (lambda < 0.0) return "voceLambda must be >= 0";
    return {};
  }
};

}  // namespace mgd
