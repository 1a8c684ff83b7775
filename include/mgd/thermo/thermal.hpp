// Thermal modes (SPEC §3.4): how the heat supply Qdot of the energy and temperature laws is set.
//   adiabatic: Qdot = 0;  isothermal: T held, Qdot removes thermoelastic and dissipated heat;
//   prescribed temperature: Qdot makes T follow T(t);  prescribed heating: Qdot given.
#pragma once

#include <optional>
#include <string_view>

namespace mgd {

enum class ThermalMode { Adiabatic, Isothermal, PrescribedTemperature, PrescribedHeating };

std::string_view thermalModeName(ThermalMode m);
std::optional<ThermalMode> parseThermalMode(std::string_view word);

/// The thermal control of one step.
struct ThermalStep {
  ThermalMode mode = ThermalMode::Adiabatic;
  double Tend = 0.0;  ///< PrescribedTemperature: T at the end of the step, K
  double heat = 0.0;  ///< PrescribedHeating: heat supplied during the step, J/kg (initial mass)
  /// If set, overrides the mode: heat is whatever brings U to this value at the end of the step
  /// (the Rayleigh-line energy of a shock, SPEC §3.6); T rises by (dissipation + heat)/Cv.
  std::optional<double> Uend;
};

/// The heat balance of every thermal mode (SPEC §3.3-3.4), the one rule of both integrator families:
///   Cv (T1 - T0) = Cv dT_thermoelastic + dphi + dQ,
/// over a step (T0 the start temperature, increments; T1 the end temperature) or per unit time (T0 = 0,
/// rates; T1 is then T').  A mode prescribes the heat (Adiabatic: dQ = 0; PrescribedHeating: dQ = heat,
/// also the Rayleigh-line heat of a shock) or the temperature (Isothermal: T1 = T0; PrescribedTemperature:
/// T1 = Tprescribed), and the other follows.
struct HeatBalance {
  double T;  ///< T1 (or T')
  double Q;  ///< dQ (or Q')
};
inline HeatBalance heatBalance(ThermalMode mode, double Cv, double T0, double dTthermoelastic, double dPhi,
                               double heat, double Tprescribed) {
  switch (mode) {
    case ThermalMode::Adiabatic: return {T0 + dTthermoelastic + dPhi / Cv, 0.0};
    case ThermalMode::PrescribedHeating: return {T0 + dTthermoelastic + (dPhi + heat) / Cv, heat};
    case ThermalMode::Isothermal: return {T0, -Cv * dTthermoelastic - dPhi};
    case ThermalMode::PrescribedTemperature: return {Tprescribed, Cv * (Tprescribed - T0 - dTthermoelastic) - dPhi};
  }
  return {T0, 0.0};
}

}  // namespace mgd
