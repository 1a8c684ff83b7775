// SCGL and SL hardening (notes/nairnmpm-implementation.md §3.5, §3.6); formulas in steinberg.hpp.
#include "mgd/hardening/steinberg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mgd/units.hpp"

namespace mgd {

namespace {

/// A stress in Pa printed in the input unit (MPa), e.g. "2200 MPa".
std::string inMPa(double pa) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g MPa", pa / units::MPa);
  return buf;
}

std::string mustBe(std::string_view key, std::string_view condition) {
  std::string s(key);
  s.append(" must be ").append(condition);
  return s;
}

}  // namespace

// ------------------------------------------------------------------ shared SCGL/SL part (notes §3.5)
double SteinbergCommon::uncappedHardening(double alpha) const {
  const double base = 1.0 + betahard * alpha;
  if (!(base > 0.0)) return 0.0;  // not reached with betahard >= 0, alpha >= 0
  return yield * std::pow(base, nhard);
}

double SteinbergCommon::athermalStress(double alpha) const {
  return std::min(uncappedHardening(alpha), yieldMax);
}

double SteinbergCommon::athermalSlope(double alpha) const {
  const double base = 1.0 + betahard * alpha;
  if (!(base > 0.0) || uncappedHardening(alpha) >= yieldMax) return 0.0;  // capped at Ymax
  return yield * betahard * nhard * std::pow(base, nhard - 1.0);
}

// G/G0 = 1 + (G'_P/G0) p / eta^(1/3) + (G'_T/G0)(T - T0), eta = rho/rho0 = 1/J, so p/eta^(1/3) = p J^(1/3):
// Steinberg, Cochran & Guinan, J. Appl. Phys. 51, 1498 (1980), with the Cauchy pressure p.  NairnMPM
// uses J p and an extra leading J here (notes §3.5, §7.5); that is deliberately not reproduced.
double SteinbergCommon::shearRatio(const FlowArgs& a) const {
  const double ratio = 1.0 + GPpG0 * a.p * std::cbrt(a.J) + GTpG0 * (a.T - Tref);
  return ratio > 0.0 ? ratio : 0.0;
}

FlowSlopes SteinbergCommon::shearRatioSlopes(const FlowArgs& a) const {
  const double cbrtJ = std::cbrt(a.J);
  const double ratio = 1.0 + GPpG0 * a.p * cbrtJ + GTpG0 * (a.T - Tref);
  FlowSlopes d;
  if (!(ratio > 0.0)) return d;  // floored at 0
  d.dP = GPpG0 * cbrtJ;
  d.dT = GTpG0;
  d.dJ = GPpG0 * a.p / (3.0 * cbrtJ * cbrtJ);  // d J^(1/3)/dJ = J^(-2/3)/3
  return d;
}

std::string SteinbergCommon::validateCommon() const {
  if (!(yield > 0.0)) return mustBe("yield", "> 0");
  if (!(yieldMax >= yield)) {
    // NairnMPM raises the same error (notes §3.5, §7.13); its default yieldMax = 0 never passes.
    std::string s = mustBe("yieldMax", ">= yield: the maximum yield stress (");
    s.append(inMPa(yieldMax)).append(") is less than the yield stress (").append(inMPa(yield));
    s.append("); give yieldMax (MPa) after the hardening line");
    return s;
  }
  if (!(betahard >= 0.0)) return mustBe("betahard", ">= 0");
  if (!(nhard >= 0.0)) return mustBe("nhard", ">= 0");
  return {};
}

// ------------------------------------------------------------------ SCGL (law 4)
double SCGLHardening::flowStress(const FlowArgs& a) const {
  return athermalStress(a.alpha) * shearRatio(a);
}

FlowSlopes SCGLHardening::slopes(const FlowArgs& a) const {
  const double G = shearRatio(a);
  const FlowSlopes dG = shearRatioSlopes(a);
  const double Y = athermalStress(a.alpha);
  FlowSlopes d;
  d.dAlpha = athermalSlope(a.alpha) * G;
  d.dT = Y * dG.dT;
  d.dP = Y * dG.dP;
  d.dJ = Y * dG.dJ;
  return d;
}

namespace {
/// The properties SCGL and SL share (NairnMPM's SL is a subclass of SCGL, notes §3.6), for either law.
template <class Law>
std::vector<PropertyDef<Law>> steinbergCommonProperties(const char* yieldHelp) {
  return {
      {"yield", units::MPa, &Law::yield, yieldHelp},
      {"yieldMax", units::MPa, &Law::yieldMax, "Ymax: cap on sigma0 (1 + beta alpha)^n (MPa, >= yield)"},
      {"betahard", 1.0, &Law::betahard, "beta in sigma0 (1 + beta alpha)^n"},
      {"nhard", 1.0, &Law::nhard, "n in sigma0 (1 + beta alpha)^n"},
      {"GPpG0", units::per_MPa, &Law::GPpG0, "G'_P/G0: pressure coefficient of G (1/MPa)"},
      {"GTpG0", 1.0, &Law::GTpG0, "G'_T/G0: temperature coefficient of G (1/K)"},
  };
}
}  // namespace

const std::vector<PropertyDef<SCGLHardening>>& SCGLHardening::properties() {
  static const std::vector<PropertyDef<SCGLHardening>> defs =
      steinbergCommonProperties<SCGLHardening>("sigma0: yield stress at alpha = 0 in the reference state (MPa)");
  return defs;
}

// ------------------------------------------------------------------ SL (law 5, notes §3.6)
namespace {

/// ln edot at a clamped Y_T, with what its slopes need.
struct ThermalEval {
  double logRate;  ///< ln edot
  double dY;       ///< d ln edot / dY_T (> 0 inside the interval when C2 > 0)
  double dT;       ///< d ln edot / dT at fixed Y_T
};

ThermalEval evalThermal(const SLHardening& l, double YT, double T) {
  const double Y = std::clamp(YT, l.YTmin(), l.YP);
  const double u = 1.0 - Y / l.YP;
  const double a = T > 0.0 ? 2.0 * l.UkOverk / T : std::numeric_limits<double>::infinity();  // 2 Uk/(k T)
  // 1/edot = A + B, A = exp(x1), x1 = a u^2 - ln C1 (thermal activation), B = exp(x2), x2 = ln(C2/Y) (drag).
  const double x1 = (u == 0.0 ? 0.0 : a * u * u) - std::log(l.C1);
  const double x2 = l.C2 > 0.0 ? std::log(l.C2 / Y) : -std::numeric_limits<double>::infinity();
  const double hi = std::max(x1, x2);
  const double lo = std::min(x1, x2);
  ThermalEval e{};
  e.logRate = -(hi + std::log1p(std::exp(lo - hi)));  // -ln(A + B), without overflow
  const double wA = 1.0 / (1.0 + std::exp(x2 - x1));   // A/(A + B)
  // d ln edot/dY = [2 a u A/Y_P + C2/Y^2]/(A + B);  d ln edot/dT = (a u^2/T) A/(A + B).
  e.dY = wA * 2.0 * a * u / l.YP + (1.0 - wA) / Y;
  e.dT = u == 0.0 ? 0.0 : wA * a * u * u / T;
  return e;
}

}  // namespace

double SLHardening::logPlasticRate(double YT, double T) const { return evalThermal(*this, YT, T).logRate; }

double SLHardening::plasticRate(double YT, double T) const { return std::exp(logPlasticRate(YT, T)); }

double SLHardening::thermalStress(double rate, double T) const {
  double lo = YTmin();
  double hi = YP;
  if (!(rate > plasticRate(lo, T))) return lo;
  if (rate >= plasticRate(hi, T)) return hi;  // includes rate = +inf
  const double lnr = std::log(rate);
  if (evalThermal(*this, lo, T).logRate - lnr >= 0.0) return lo;  // rounding at the ends
  if (evalThermal(*this, hi, T).logRate - lnr <= 0.0) return hi;

  // Start from the larger of the two one-term roots, each a lower bound of the root because
  // edot < C1 exp(-a u^2) and edot < Y/C2:  Y_A = Y_P (1 - sqrt(ln(C1/rate)/a)),  Y_B = C2 rate.
  const double a = 2.0 * UkOverk / T;
  double guess = lo;
  if (const double s = (std::log(C1) - lnr) / a; s >= 0.0 && std::isfinite(s))
    guess = std::max(guess, YP * (1.0 - std::sqrt(s)));
  guess = std::max(guess, C2 * rate);
  double y = std::clamp(guess, lo, hi);

  // Safeguarded Newton on g(Y) = ln edot(Y) - ln rate, increasing, with the bracket g(lo) < 0 < g(hi):
  // a Newton step is taken when it stays inside the bracket and at least halves the step before the
  // last; otherwise the bracket is bisected (geometrically while it spans more than a factor 4).
  constexpr double kRelTol = 1e-14;
  double dxOld = hi - lo;
  double dx = dxOld;
  for (int it = 0; it < 300; ++it) {
    const ThermalEval e = evalThermal(*this, y, T);
    const double g = e.logRate - lnr;
    if (g == 0.0) return y;
    if (g < 0.0) lo = y;
    else hi = y;
    const double newton = y - g / e.dY;
    if (e.dY > 0.0 && std::abs(g / e.dY) <= kRelTol * y) return newton;  // converged (step below ~ulps)
    const bool useNewton = e.dY > 0.0 && std::isfinite(newton) && newton > lo && newton < hi &&
                           std::abs(2.0 * g) <= std::abs(dxOld * e.dY);
    dxOld = dx;
    const double prev = y;
    if (useNewton) y = newton;
    else y = hi > 4.0 * lo ? std::sqrt(lo * hi) : lo + 0.5 * (hi - lo);
    dx = y - prev;
    if (std::abs(dx) <= kRelTol * y || hi - lo <= kRelTol * lo) return y;
  }
  return y;
}

void SLHardening::thermalStressSlopes(double rate, double T, double& dRate, double& dT) const {
  dRate = 0.0;
  dT = 0.0;
  if (!(rate > plasticRate(YTmin(), T)) || !(rate < plasticRate(YP, T))) return;  // clamped: constant
  const ThermalEval e = evalThermal(*this, thermalStress(rate, T), T);
  if (!(e.dY > 0.0)) return;
  // ln edot(Y_T(rate, T), T) = ln rate:  dY_T/drate = 1/(rate d ln edot/dY),
  // dY_T/dT = -(d ln edot/dT)/(d ln edot/dY).
  dRate = 1.0 / (rate * e.dY);
  dT = -e.dT / e.dY;
}

double SLHardening::flowStress(const FlowArgs& a) const {
  return (athermalStress(a.alpha) + thermalStress(a.alphaRate, a.T)) * shearRatio(a);
}

FlowSlopes SLHardening::slopes(const FlowArgs& a) const {
  const double G = shearRatio(a);
  const FlowSlopes dG = shearRatioSlopes(a);
  const double Y = athermalStress(a.alpha) + thermalStress(a.alphaRate, a.T);
  double dYrate = 0.0;
  double dYT = 0.0;
  thermalStressSlopes(a.alphaRate, a.T, dYrate, dYT);
  FlowSlopes d;
  d.dAlpha = athermalSlope(a.alpha) * G;
  d.dRate = dYrate * G;
  d.dT = dYT * G + Y * dG.dT;
  d.dP = Y * dG.dP;
  d.dJ = Y * dG.dJ;
  return d;
}

RateRange SLHardening::rateRange(const FlowArgs& a) const {
  return {plasticRate(YTmin(), a.T), plasticRate(YP, a.T)};
}

double SLHardening::rateForStress(double seq, const FlowArgs& a) const {
  const double G = shearRatio(a);
  if (!(G > 0.0)) return plasticRate(YP, a.T);  // sigma_y = 0 at every rate
  return plasticRate(seq / G - athermalStress(a.alpha), a.T);  // plasticRate clamps Y_T
}

const std::vector<PropertyDef<SLHardening>>& SLHardening::properties() {
  // NairnMPM's C2SL writes into YP (notes §7.9); here C2SL sets C2.
  static const std::vector<PropertyDef<SLHardening>> defs = [] {
    auto d = steinbergCommonProperties<SLHardening>("sigma0: athermal yield stress at alpha = 0 (MPa)");
    d.insert(d.end(), {
        {"Uk", units::eV_over_k, &SLHardening::UkOverk, "kink-pair energy Uk (eV)"},
        {"UkOverk", 1.0, &SLHardening::UkOverk, "kink-pair energy over Boltzmann's constant Uk/k (K)"},
        {"YP", units::MPa, &SLHardening::YP, "Peierls stress Y_P, the cap on the thermal part (MPa)"},
        {"C1SL", 1.0, &SLHardening::C1, "C1: rate constant of thermal activation (1/s)"},
        {"C2SL", units::MPa_s, &SLHardening::C2, "C2: drag coefficient (MPa s)"},
    });
    return d;
  }();
  return defs;
}

std::string SLHardening::validate() const {
  if (auto e = validateCommon(); !e.empty()) return e;
  if (!(YP > 0.0)) return mustBe("YP", "> 0");
  if (!(C1 > 0.0)) return mustBe("C1SL", "> 0");
  if (!(C2 >= 0.0)) return mustBe("C2SL", ">= 0");
  if (!(UkOverk > 0.0)) return mustBe("Uk", "> 0 (Uk in eV, or UkOverk in K)");
  return {};
}

}  // namespace mgd
