// Hardening laws (SPEC §3.5, notes/nairnmpm-implementation.md §3): the flow stress
// sigma_y(alpha, alphaRate, T, p) of J2 plasticity with isotropic hardening, one value type per law,
// held in one variant so a material names its law in one line and the hot path dispatches statically.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "mgd/hardening/johnson_cook.hpp"
#include "mgd/hardening/linear.hpp"
#include "mgd/hardening/nonlinear.hpp"
#include "mgd/hardening/steinberg.hpp"
#ifdef MGD_TEST_LAW  // the test build's library only (tests/CMakeLists.txt, mgd_testlaw): tests/unit/test_law.hpp
#include "test_law.hpp"
#endif

namespace mgd {

/// No hardening line: the material never yields.
struct ElasticOnly {
  static constexpr std::string_view name = "none";
  static constexpr int nairnNumber = 0;  ///< NairnMPM's law number (0: not one of its laws)
  double flowStress(const FlowArgs&) const;
  FlowSlopes slopes(const FlowArgs&) const { return {}; }
  double initialYield() const;
  static const std::vector<PropertyDef<ElasticOnly>>& properties();
  bool rateDependent() const { return false; }
  bool temperatureDependent() const { return false; }
  std::string validate() const { return {}; }
};

/// The laws.  A new law is its header (a value type with the members of the laws above; the optional
/// capabilities below are found with `requires`) plus its line here: the law table, the material
/// keywords and the typed checks of every law (tests/unit/test_law_slopes.cpp) follow from this list.
using HardeningLaw = std::variant<ElasticOnly, LinearHardening, NonlinearHardening,
                                  Nonlinear2Hardening, JohnsonCookHardening, SCGLHardening, SLHardening
#ifdef MGD_TEST_LAW
                                  , VoceTestHardening
#endif
                                  >;

/// The law table: name and NairnMPM's number (notes §3); 0 for a law that is not one of NairnMPM's
/// (named only, listed after the numbered ones).
struct HardeningName {
  std::string_view name;
  int number;
  bool available;  ///< false for the laws this build does not provide yet
};
const std::vector<HardeningName>& hardeningNames();

/// Build the default law for a name or number (case-insensitive); returns false if unknown.
bool makeHardening(std::string_view nameOrNumber, HardeningLaw& out);

/// The law's display name ("Linear", "JohnsonCook", ...).
std::string_view hardeningName(const HardeningLaw& law);

inline double flowStress(const HardeningLaw& law, const FlowArgs& a) {
  return std::visit([&](const auto& l) { return l.flowStress(a); }, law);
}
inline FlowSlopes flowSlopes(const HardeningLaw& law, const FlowArgs& a) {
  return std::visit([&](const auto& l) { return l.slopes(a); }, law);
}
inline double initialYield(const HardeningLaw& law) {
  return std::visit([](const auto& l) { return l.initialYield(); }, law);
}
inline bool isElasticOnly(const HardeningLaw& law) {
  return std::holds_alternative<ElasticOnly>(law);
}
inline bool isTemperatureDependent(const HardeningLaw& law) {
  return std::visit([](const auto& l) { return l.temperatureDependent(); }, law);
}
inline bool isRateDependent(const HardeningLaw& law) {
  return std::visit([](const auto& l) { return l.rateDependent(); }, law);
}
/// The exponent n of a law whose d sigma_y/d alpha is infinite at alpha = 0 (a power alpha^n, n < 1): the
/// continuous integrators carry xi = alpha^n in its rate-independent flow; 0 for a law that needs none.
template <class Law>
double xiExponentOf(const Law& l) {
  if constexpr (requires { l.xiExponent(); }) return l.xiExponent();
  return 0.0;
}
inline double xiExponent(const HardeningLaw& law) {
  return std::visit([](const auto& l) { return xiExponentOf(l); }, law);
}

/// Melt, an optional capability of a law (one that defines temperatureAtThermalFactor, e.g. JC): the
/// temperature at which its thermal softening factor has fallen to Theta; none for laws that do not melt.
inline std::optional<double> meltOnset(const HardeningLaw& law, double Theta) {
  return std::visit([&](const auto& l) -> std::optional<double> {
    if constexpr (requires { l.temperatureAtThermalFactor(Theta); }) return l.temperatureAtThermalFactor(Theta);
    else return std::nullopt;
  }, law);
}

/// The temperature at which the law's flow stress has an infinite slope in T, an optional capability
/// (Johnson-Cook with m < 1 at T = Tref); none for the other laws.
inline std::optional<double> infiniteThermalSlopeAt(const HardeningLaw& law) {
  return std::visit([](const auto& l) -> std::optional<double> {
    if constexpr (requires { l.infiniteThermalSlopeAt(); }) return l.infiniteThermalSlopeAt();
    else return std::nullopt;
  }, law);
}

/// Shear-modulus ratio G(p, T, J)/G0 (SCGL and SL, notes §3.5; 1 for the other laws).  It scales the
/// elastic shear modulus; the laws that have it also carry it in their flow stress.
inline double shearRatio(const HardeningLaw& law, const FlowArgs& a) {
  return std::visit([&](const auto& l) -> double {
    if constexpr (requires { l.shearRatio(a); }) return l.shearRatio(a);
    else return 1.0;
  }, law);
}
/// d(G/G0)/dp, d(G/G0)/dT, d(G/G0)/dJ in the dP, dT, dJ fields (zero for laws without a ratio).
inline FlowSlopes shearRatioSlopes(const HardeningLaw& law, const FlowArgs& a) {
  return std::visit([&](const auto& l) -> FlowSlopes {
    if constexpr (requires { l.shearRatioSlopes(a); }) return l.shearRatioSlopes(a);
    else return {};
  }, law);
}
/// Where the law is rate dependent (see RateRange).
inline RateRange rateRange(const HardeningLaw& law, const FlowArgs& a) {
  return std::visit([&](const auto& l) -> RateRange {
    if constexpr (requires { l.rateRange(a); }) return l.rateRange(a);
    else return {};
  }, law);
}
/// For a rate-dependent law and seq between sigma_y(rate = low) and sigma_y(rate = high): the plastic
/// rate at which sigma_y(alpha, rate, T, p, J) = seq (0 for rate-independent laws).
inline double rateForStress(const HardeningLaw& law, double seq, const FlowArgs& a) {
  return std::visit([&](const auto& l) -> double {
    if constexpr (requires { l.rateForStress(seq, a); }) return l.rateForStress(seq, a);
    else return 0.0;
  }, law);
}
/// Bind the path's reference (stress-free) temperature to the laws that use one (JC, SCGL, SL).
inline void bindReferenceTemperature(HardeningLaw& law, double Tref) {
  std::visit([&](auto& l) {
    if constexpr (requires { l.Tref; }) l.Tref = Tref;
  }, law);
}

/// Set one property by (case-insensitive) name; value already in the input units.
/// Returns false if the law has no such property.
bool setHardeningProperty(HardeningLaw& law, std::string_view key, double inputValue);

/// The value of one property by (case-insensitive) name, in the input units; none if the law has no such property.
std::optional<double> hardeningPropertyValue(const HardeningLaw& law, std::string_view key);

/// The property names the law accepts (for suggestions and documentation).
std::vector<std::string> hardeningPropertyNames(const HardeningLaw& law);

/// The first law (in the law table's order) with a property of this (case-insensitive) name; "" if none.
std::string lawOwning(std::string_view key);

/// For a property of another law: " (it belongs to JohnsonCook hardening; this material has Linear)", else "".
std::string otherLawNote(const HardeningLaw& law, std::string_view key);

/// Empty string if the law's parameters are admissible, else a message.
std::string validateHardening(const HardeningLaw& law);

}  // namespace mgd
