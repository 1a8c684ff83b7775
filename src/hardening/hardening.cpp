#include "mgd/hardening/hardening.hpp"

#include <algorithm>
#include <utility>
#include <cctype>
#include <climits>
#include <type_traits>
#include <cmath>
#include <limits>

#include "mgd/diagnostics.hpp"
#include "mgd/units.hpp"

namespace mgd {

namespace {

template <class Law>
bool setProperty(Law& law, std::string_view key, double value) {
  for (const auto& def : Law::properties()) {
    if (iequals(def.name, key)) {
      law.*(def.member) = value * def.toSI;
      return true;
    }
  }
  return false;
}

template <class Law>
std::optional<double> propertyValue(const Law& law, std::string_view key) {
  for (const auto& def : Law::properties())
    if (iequals(def.name, key)) return law.*(def.member) / def.toSI;
  return std::nullopt;
}

std::string positive(double v, std::string_view what) {
  if (!(v > 0.0)) return std::string(what) + " must be > 0";
  return {};
}

}  // namespace

// ------------------------------------------------------------------ ElasticOnly
double ElasticOnly::flowStress(const FlowArgs&) const {
  return std::numeric_limits<double>::infinity();
}
double ElasticOnly::initialYield() const { return std::numeric_limits<double>::infinity(); }
const std::vector<PropertyDef<ElasticOnly>>& ElasticOnly::properties() {
  static const std::vector<PropertyDef<ElasticOnly>> defs;
  return defs;
}

// ------------------------------------------------------------------ Linear (notes §3.2)
double LinearHardening::flowStress(const FlowArgs& a) const {
  return std::max(yield + hardeningModulus() * a.alpha, yieldMin);
}
FlowSlopes LinearHardening::slopes(const FlowArgs& a) const {
  if (yield + hardeningModulus() * a.alpha <= yieldMin) return {};
  return {hardeningModulus(), 0.0};
}
const std::vector<PropertyDef<LinearHardening>>& LinearHardening::properties() {
  static const std::vector<PropertyDef<LinearHardening>> defs = {
      {"yield", units::MPa, &LinearHardening::yield, "initial yield stress (MPa)"},
      {"Ep", units::MPa, &LinearHardening::Ep, "plastic modulus dsigma_y/dalpha (MPa, >= 0)"},
      {"Khard", 1.0, &LinearHardening::Khard, "dimensionless slope: sigma_y = yield (1 + Khard alpha)"},
      {"yieldMin", units::MPa, &LinearHardening::yieldMin, "floor of the flow stress under softening (MPa)"},
  };
  return defs;
}
std::string LinearHardening::validate() const {
  if (auto e = positive(yield, "yield"); !e.empty()) return e;
  if (yieldMin < 0.0) return "yieldMin must be >= 0";
  return {};
}

// ------------------------------------------------------------------ Nonlinear (notes §3.3)
double NonlinearHardening::flowStress(const FlowArgs& a) const {
  const double base = 1.0 + Khard * a.alpha;
  if (base <= 0.0) return yieldMin;
  return std::max(yield * std::pow(base, nhard), yieldMin);
}
FlowSlopes NonlinearHardening::slopes(const FlowArgs& a) const {
  const double base = 1.0 + Khard * a.alpha;
  if (base <= 0.0 || yield * std::pow(base, nhard) <= yieldMin) return {};
  return {yield * Khard * nhard * std::pow(base, nhard - 1.0), 0.0};
}
const std::vector<PropertyDef<NonlinearHardening>>& NonlinearHardening::properties() {
  static const std::vector<PropertyDef<NonlinearHardening>> defs = {
      {"yield", units::MPa, &NonlinearHardening::yield, "initial yield stress (MPa)"},
      {"Khard", 1.0, &NonlinearHardening::Khard, "hardening coefficient K in yield (1 + K alpha)^n"},
      {"nhard", 1.0, &NonlinearHardening::nhard, "hardening exponent n"},
      {"yieldMin", units::MPa, &NonlinearHardening::yieldMin, "floor of the flow stress (MPa)"},
  };
  return defs;
}
std::string NonlinearHardening::validate() const {
  if (auto e = positive(yield, "yield"); !e.empty()) return e;
  if (yieldMin < 0.0) return "yieldMin must be >= 0";
  return {};
}

double Nonlinear2Hardening::flowStress(const FlowArgs& a) const {
  const double h = a.alpha > 0.0 ? std::pow(a.alpha, nhard) : 0.0;
  return std::max(yield * (1.0 + Khard * h), yieldMin);
}
FlowSlopes Nonlinear2Hardening::slopes(const FlowArgs& a) const {
  if (Khard == 0.0) return {};
  if (a.alpha <= 0.0) {
    if (nhard < 1.0) return {std::copysign(std::numeric_limits<double>::infinity(), Khard), 0.0};
    return {nhard == 1.0 ? yield * Khard : 0.0, 0.0};
  }
  if (flowStress(a) <= yieldMin) return {};
  return {yield * Khard * nhard * std::pow(a.alpha, nhard - 1.0), 0.0};
}
const std::vector<PropertyDef<Nonlinear2Hardening>>& Nonlinear2Hardening::properties() {
  static const std::vector<PropertyDef<Nonlinear2Hardening>> defs = {
      {"yield", units::MPa, &Nonlinear2Hardening::yield, "initial yield stress (MPa)"},
      {"Khard", 1.0, &Nonlinear2Hardening::Khard, "hardening coefficient K in yield (1 + K alpha^n)"},
      {"nhard", 1.0, &Nonlinear2Hardening::nhard, "hardening exponent n"},
      {"yieldMin", units::MPa, &Nonlinear2Hardening::yieldMin, "floor of the flow stress (MPa)"},
  };
  return defs;
}
std::string Nonlinear2Hardening::validate() const {
  if (auto e = positive(yield, "yield"); !e.empty()) return e;
  if (!(nhard > 0.0)) return "nhard must be > 0";
  if (yieldMin < 0.0) return "yieldMin must be >= 0";
  return {};
}

// ------------------------------------------------------------------ Johnson-Cook (notes §3.4)
double JohnsonCookHardening::rateFactor(double alphaRate) const {
  if (C == 0.0) return 1.0;
  const double ratio = alphaRate / ep0;
  if (!nairnRateFloor) return ratio > 1.0 ? 1.0 + C * std::log(ratio) : 1.0;  // SPEC §3.5
  // NairnMPM: 1 + C ln(ratio), floored at 0.5 where ratio <= exp(-0.5/C) (notes §3.4, §7.6).
  const double ratioMin = std::exp(-0.5 / C);
  return ratio > ratioMin ? 1.0 + C * std::log(ratio) : 0.5;
}

double JohnsonCookHardening::thermalFactor(double T) const {
  const double Tstar = homologousTemperature(T);
  if (Tstar <= 0.0) return 1.0;
  if (Tstar >= 1.0) return 0.0;
  return 1.0 - std::pow(Tstar, m);
}

double JohnsonCookHardening::flowStress(const FlowArgs& a) const {
  const double Theta = thermalFactor(a.T);
  if (Theta == 0.0) return 0.0;  // melt: the deviatoric stress relaxes to zero
  const double hard = A + (a.alpha > 0.0 ? B * std::pow(a.alpha, n) : 0.0);
  return hard * rateFactor(a.alphaRate) * Theta;
}

FlowSlopes JohnsonCookHardening::slopes(const FlowArgs& a) const {
  const double Theta = thermalFactor(a.T);
  if (Theta == 0.0) return {};
  const double R = rateFactor(a.alphaRate);
  FlowSlopes d;
  if (B != 0.0) {
    if (a.alpha > 0.0)
      d.dAlpha = B * n * std::pow(a.alpha, n - 1.0) * R * Theta;
    else
      d.dAlpha = n < 1.0 ? std::numeric_limits<double>::infinity() : (n == 1.0 ? B * R * Theta : 0.0);
  }
  const double Tstar = homologousTemperature(a.T);
  if (Tstar > 0.0 && Tstar < 1.0) {
    const double hard0 = A + (a.alpha > 0.0 ? B * std::pow(a.alpha, n) : 0.0);
    d.dT = -hard0 * R * m * std::pow(Tstar, m - 1.0) / (Tm - Tref);
  }
  const double ratio = a.alphaRate / ep0;
  const bool logActive = nairnRateFloor ? (C != 0.0 && ratio > std::exp(-0.5 / C)) : ratio > 1.0;
  if (C != 0.0 && logActive && a.alphaRate > 0.0) {
    const double hard = A + (a.alpha > 0.0 ? B * std::pow(a.alpha, n) : 0.0);
    d.dRate = hard * Theta * C / a.alphaRate;
  }
  return d;
}

double JohnsonCookHardening::rateForStress(double seq, const FlowArgs& a) const {
  FlowArgs s = a;
  s.alphaRate = 0.0;
  const double sigmaStatic = flowStress(s);
  if (C == 0.0) return 0.0;
  // The exponent is capped: beyond exp(kMaxRateExponent) the flow is instantaneous on any time scale
  // of a path (and near melt, sigma_static -> 0, the uncapped rate overflows).
  constexpr double kMaxRateExponent = 60.0;
  if (!(sigmaStatic > 0.0)) return ep0 * std::exp(kMaxRateExponent);
  return ep0 * std::exp(std::min((seq / sigmaStatic - 1.0) / C, kMaxRateExponent));
}

const std::vector<PropertyDef<JohnsonCookHardening>>& JohnsonCookHardening::properties() {
  static const std::vector<PropertyDef<JohnsonCookHardening>> defs = {
      {"Ajc", units::MPa, &JohnsonCookHardening::A, "A: yield stress at zero plastic strain (MPa)"},
      {"Bjc", units::MPa, &JohnsonCookHardening::B, "B: strain-hardening coefficient (MPa)"},
      {"njc", 1.0, &JohnsonCookHardening::n, "n: strain-hardening exponent"},
      {"Cjc", 1.0, &JohnsonCookHardening::C, "C: strain-rate coefficient"},
      {"ep0jc", 1.0, &JohnsonCookHardening::ep0, "reference plastic strain rate (1/s)"},
      {"Tmjc", 1.0, &JohnsonCookHardening::Tm, "melt temperature (K, absolute)"},
      {"mjc", 1.0, &JohnsonCookHardening::m, "m: thermal-softening exponent"},
  };
  return defs;
}

std::string JohnsonCookHardening::validate() const {
  if (auto e = positive(A, "Ajc"); !e.empty()) return e;
  if (B < 0.0) return "Bjc must be >= 0";
  if (auto e = positive(n, "njc"); !e.empty()) return e;
  if (C < 0.0) return "Cjc must be >= 0";
  if (auto e = positive(ep0, "ep0jc"); !e.empty()) return e;
  if (auto e = positive(m, "mjc"); !e.empty()) return e;
  if (auto e = positive(Tm, "Tmjc"); !e.empty()) return e;
  return {};
}

// ------------------------------------------------------------------ registry
namespace {
/// Each alternative of the HardeningLaw variant, in variant order.
template <class F, std::size_t... I>
void forEachLaw(F&& f, std::index_sequence<I...>) {
  (f(std::in_place_type<std::variant_alternative_t<I, HardeningLaw>>), ...);
}
template <class F>
void forEachLaw(F&& f) {
  forEachLaw(std::forward<F>(f), std::make_index_sequence<std::variant_size_v<HardeningLaw>>{});
}
}  // namespace

const std::vector<HardeningName>& hardeningNames() {
  // Generated from the variant's members: a new law is its header plus its line in HardeningLaw.
  static const std::vector<HardeningName> names = [] {
    std::vector<HardeningName> v;
    forEachLaw([&]<class L>(std::in_place_type_t<L>) {
      if constexpr (!std::is_same_v<L, ElasticOnly>) v.push_back({L::name, L::nairnNumber, true});
    });
    // NairnMPM's numbers in order, then the named-only laws (number 0) in variant order.
    std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
      return (a.number == 0 ? INT_MAX : a.number) < (b.number == 0 ? INT_MAX : b.number);
    });
    return v;
  }();
  return names;
}

bool makeHardening(std::string_view key, HardeningLaw& out) {
  bool found = false;
  forEachLaw([&]<class L>(std::in_place_type_t<L>) {
    if constexpr (!std::is_same_v<L, ElasticOnly>)
      if (!found && (iequals(L::name, key) || (L::nairnNumber > 0 && key == std::to_string(L::nairnNumber)))) {
        out = L{};
        found = true;
      }
  });
  return found;
}

std::string_view hardeningName(const HardeningLaw& law) {
  return std::visit([](const auto& l) -> std::string_view { return l.name; }, law);
}

bool setHardeningProperty(HardeningLaw& law, std::string_view key, double value) {
  return std::visit([&](auto& l) { return setProperty(l, key, value); }, law);
}

std::optional<double> hardeningPropertyValue(const HardeningLaw& law, std::string_view key) {
  return std::visit([&](const auto& l) { return propertyValue(l, key); }, law);
}

std::vector<std::string> hardeningPropertyNames(const HardeningLaw& law) {
  return std::visit(
      [](const auto& l) {
        std::vector<std::string> names;
        for (const auto& d : std::decay_t<decltype(l)>::properties()) names.emplace_back(d.name);
        return names;
      },
      law);
}

std::string lawOwning(std::string_view key) {
  for (const auto& h : hardeningNames()) {
    HardeningLaw law;
    if (!makeHardening(h.name, law)) continue;
    for (auto& n : hardeningPropertyNames(law))
      if (iequals(n, key)) return std::string(h.name);
  }
  return {};
}

std::string otherLawNote(const HardeningLaw& law, std::string_view key) {
  if (hardeningPropertyValue(law, key)) return {};
  const std::string owner = lawOwning(key);
  if (owner.empty()) return {};
  return " (it belongs to " + owner + " hardening; this material has " + std::string(hardeningName(law)) + ")";
}

std::string validateHardening(const HardeningLaw& law) {
  return std::visit(
      [](const auto& l) -> std::string {
        for (const auto& d : std::decay_t<decltype(l)>::properties())
          if (!std::isfinite(l.*(d.member))) return std::string(d.name) + " is too large (not finite in SI units)";
        return l.validate();
      },
      law);
}

}  // namespace mgd
