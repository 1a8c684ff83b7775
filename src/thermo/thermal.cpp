#include "mgd/thermo/thermal.hpp"

#include "mgd/diagnostics.hpp"

namespace mgd {

std::string_view thermalModeName(ThermalMode m) {
  switch (m) {
    case ThermalMode::Adiabatic: return "adiabatic";
    case ThermalMode::Isothermal: return "isothermal";
    case ThermalMode::PrescribedTemperature: return "temperature";
    case ThermalMode::PrescribedHeating: return "heating";
  }
  return "?";
}

std::optional<ThermalMode> parseThermalMode(std::string_view w) {
  if (iequals(w, "adiabatic")) return ThermalMode::Adiabatic;
  if (iequals(w, "isothermal")) return ThermalMode::Isothermal;
  if (iequals(w, "temperature")) return ThermalMode::PrescribedTemperature;
  if (iequals(w, "heating") || iequals(w, "heatrate")) return ThermalMode::PrescribedHeating;
  return std::nullopt;
}

}  // namespace mgd
