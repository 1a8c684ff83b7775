// Steinberg-Cochran-Guinan (NairnMPM law 4, "SCGL") and Steinberg-Lund (law 5, "SL") hardening
// (notes/nairnmpm-implementation.md §3.5, §3.6).  Both scale the flow stress and the shear modulus by
//
//   G/G0 = max(0, 1 + (G'_P/G0) p / eta^(1/3) + (G'_T/G0) (T - Tref)),  eta = rho/rho0 = 1/J,
//
// the textbook form of D. J. Steinberg, S. G. Cochran & M. W. Guinan, J. Appl. Phys. 51, 1498 (1980),
// with p the Cauchy pressure (compression positive).  NairnMPM evaluates the pressure term with its
// stored Kirchhoff pressure J p and multiplies the ratio by J (notes §3.5 and §7.5: p J^(4/3) and a
// leading J, made for the hypoelastic MGSCGL); mgdriver does not reproduce that.
//
//   SCGL: sigma_y = min(sigma0 (1 + beta alpha)^n, Ymax) G/G0
//   SL:   sigma_y = [min(sigma0 (1 + beta alpha)^n, Ymax) + Y_T(alphaRate, T)] G/G0
//
// with the thermally activated part Y_T of D. J. Steinberg & C. M. Lund, J. Appl. Phys. 65, 1528
// (1989) defined by its inverse (notes §3.6)
//
//   edot(Y_T) = 1 / [ (1/C1) exp( (2 Uk/(k T)) (1 - Y_T/Y_P)^2 ) + C2/Y_T ],  Y_T in [Y_Tmin, Y_P],
//
// Y_Tmin = Y_P/1e5 (NairnMPM's floor).  edot increases strictly on that interval, so Y_T(rate) is
// Y_Tmin at or below edot(Y_Tmin), Y_P at or above edot(Y_P), and the root in between.
#pragma once

#include <string>
#include <vector>

#include "mgd/hardening/flow.hpp"
#include "mgd/units.hpp"

namespace mgd {

/// The parameters and functions SCGL and SL share: the athermal (work-hardening) part and the
/// shear-modulus ratio.  Not a law by itself (it is not in the HardeningLaw variant).
struct SteinbergCommon {
  double yield = 2200e6;    ///< sigma0, Pa (NairnMPM default: "some tungsten properties")
  double yieldMax = 0.0;    ///< Ymax, Pa; NairnMPM's default 0 is below yield, so it must be given
  double betahard = 0.0;    ///< beta
  double nhard = 1.0;       ///< n
  double GPpG0 = 1e-11;     ///< G'_P/G0, 1/Pa (input 1/MPa, default 1e-5)
  double GTpG0 = -2.2e-4;   ///< G'_T/G0, 1/K
  // Set when the material is bound to a path (not an input keyword):
  double Tref = 298.0;      ///< reference temperature T0 of G(T) = the path's initial temperature

  /// sigma0 (1 + beta alpha)^n before the cap.
  double uncappedHardening(double alpha) const;
  /// min(sigma0 (1 + beta alpha)^n, Ymax) (Pa).
  double athermalStress(double alpha) const;
  /// d athermalStress / d alpha (0 once capped).
  double athermalSlope(double alpha) const;
  /// G/G0 (see the file comment); floored at 0.
  double shearRatio(const FlowArgs& a) const;
  /// d(G/G0)/dp, d(G/G0)/dT, d(G/G0)/dJ in dP, dT, dJ (all 0 where the ratio is floored).
  FlowSlopes shearRatioSlopes(const FlowArgs& a) const;
  /// Empty if the shared parameters are admissible, else a message starting with the keyword.
  std::string validateCommon() const;
};

struct SCGLHardening : SteinbergCommon {
  static constexpr std::string_view name = "SCGL";
  static constexpr int nairnNumber = 4;  ///< NairnMPM's law number (0: not one of its laws)

  double flowStress(const FlowArgs& a) const;
  FlowSlopes slopes(const FlowArgs& a) const;
  /// sigma0: the flow stress at alpha = 0 in the reference state (p = 0, T = Tref, so G/G0 = 1).
  double initialYield() const { return yield; }
  static const std::vector<PropertyDef<SCGLHardening>>& properties();
  bool rateDependent() const { return false; }
  bool temperatureDependent() const { return GTpG0 != 0.0; }
  std::string validate() const { return validateCommon(); }
};

struct SLHardening : SteinbergCommon {
  static constexpr std::string_view name = "SL";
  static constexpr int nairnNumber = 5;  ///< NairnMPM's law number (0: not one of its laws)
  /// NairnMPM's lower bound of Y_T, as a fraction of Y_P.
  static constexpr double kYTminFraction = 1e-5;

  double UkOverk = 0.31 * units::eV_over_k;         ///< Uk/k, K (input Uk in eV, or UkOverk in K)
  double YP = 1000e6;                               ///< Peierls stress Y_P, Pa (also the cap on Y_T)
  double C1 = 0.71e6;                               ///< C1SL, 1/s
  double C2 = 0.012e6;                              ///< C2SL, Pa s (input MPa s)

  double YTmin() const { return kYTminFraction * YP; }
  /// ln edot(Y_T, T); Y_T is clamped to [Y_Tmin, Y_P] (so the result is non-decreasing in Y_T).
  double logPlasticRate(double YT, double T) const;
  /// edot(Y_T, T) (1/s): the plastic rate at which the thermal part of the flow stress is Y_T.
  double plasticRate(double YT, double T) const;
  /// Y_T(rate, T) (Pa): the inverse of plasticRate, clamped to [Y_Tmin, Y_P]; +inf gives Y_P.
  double thermalStress(double rate, double T) const;
  /// dY_T/drate and dY_T/dT at fixed rate (both 0 where Y_T is clamped).
  void thermalStressSlopes(double rate, double T, double& dRate, double& dT) const;

  double flowStress(const FlowArgs& a) const;
  FlowSlopes slopes(const FlowArgs& a) const;
  /// sigma0 + Y_Tmin: the static (zero-rate) flow stress at alpha = 0 in the reference state.
  double initialYield() const { return yield + YTmin(); }
  /// [edot(Y_Tmin, T), edot(Y_P, T)].
  RateRange rateRange(const FlowArgs& a) const;
  /// The plastic rate at which sigma_y = seq: Y_T = seq/(G/G0) - athermal part, clamped to
  /// [Y_Tmin, Y_P], then edot(Y_T, T) (closed form).  With G/G0 = 0, edot(Y_P, T).
  double rateForStress(double seq, const FlowArgs& a) const;
  static const std::vector<PropertyDef<SLHardening>>& properties();
  bool rateDependent() const { return true; }
  bool temperatureDependent() const { return true; }
  std::string validate() const;
};

}  // namespace mgd
