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

}  // namespace mgd
