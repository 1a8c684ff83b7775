// Johnson-Cook hardening (NairnMPM law 3; SPEC §3.5, notes §3.4):
//   sigma_y = (A + B alpha^n) R Theta,
//   R = 1 + C ln(alphaRate/ep0) for alphaRate > ep0, else 1          (SPEC convention)
//   R floored at 0.5 below ep0 exp(-0.5/C), not clipped at 1           (NairnMPM convention, nairnCompat)
//   Theta = 1 - T*^m, T* = (T - Tref)/(Tm - Tref); Theta = 1 for T* <= 0, sigma_y = 0 for T* >= 1 (melt).
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "mgd/hardening/flow.hpp"

namespace mgd {

struct JohnsonCookHardening {
  static constexpr std::string_view name = "JohnsonCook";
  static constexpr int nairnNumber = 3;  ///< NairnMPM's law number (0: not one of its laws)
  double A = 1e50;     ///< Ajc, Pa
  double B = 0.0;      ///< Bjc, Pa
  double n = 1.0;      ///< njc
  double C = 0.0;      ///< Cjc
  double ep0 = 1.0;    ///< ep0jc, 1/s
  double Tm = 1000.0;  ///< Tmjc, K (absolute melt temperature)
  double m = 1.0;      ///< mjc
  // Set when the material is bound to a path (not input keywords):
  double Tref = 298.0;         ///< reference (stress-free) temperature = the path's initial T
  bool nairnRateFloor = false; ///< NairnMPM's rate convention (floor 0.5, no clip at 1)

  double homologousTemperature(double T) const { return (T - Tref) / (Tm - Tref); }
  double rateFactor(double alphaRate) const;
  double thermalFactor(double T) const;
  double flowStress(const FlowArgs& a) const;
  FlowSlopes slopes(const FlowArgs& a) const;
  double initialYield() const { return A; }
  /// The plastic rate at which sigma_y(alpha, rate, T) = seq, for seq above the static flow stress
  /// (SPEC convention: R = 1 + C ln(rate/ep0) above ep0): ep0 exp((seq/sigma_static - 1)/C).
  double rateForStress(double seq, const FlowArgs& a) const;
  /// Rate dependent above ep0 (SPEC convention; R = 1 below), unbounded above.
  RateRange rateRange(const FlowArgs&) const { return C != 0.0 ? RateRange{ep0, RateRange{}.high} : RateRange{}; }
  /// n < 1 makes d sigma_y/d alpha infinite at alpha = 0: the continuous integrators then carry
  /// xi = alpha^n; these give n (0 if not needed) and d sigma_y/d xi.
  double xiExponent() const { return (B != 0.0 && n < 1.0) ? n : 0.0; }
  double dFlowStress_dXi(const FlowArgs& a) const { return B * rateFactor(a.alphaRate) * thermalFactor(a.T); }
  static const std::vector<PropertyDef<JohnsonCookHardening>>& properties();
  /// Melt, a capability (hardening.hpp meltOnset): the temperature at which the thermal factor Theta has
  /// fallen to `Theta` (Tm at Theta = 0, where sigma_y = 0).
  double temperatureAtThermalFactor(double Theta) const { return Tref + (Tm - Tref) * std::pow(1.0 - Theta, 1.0 / m); }
  /// A capability (hardening.hpp infiniteThermalSlopeAt): with m < 1, d Theta/dT = -m T*^(m-1)/(Tm - Tref)
  /// is infinite at T* = 0+, where T = Tref; Theta = 1 below.
  std::optional<double> infiniteThermalSlopeAt() const { return m < 1.0 ? std::optional<double>(Tref) : std::nullopt; }
  bool rateDependent() const { return C != 0.0; }
  bool temperatureDependent() const { return true; }
  std::string validate() const;
};

}  // namespace mgd
