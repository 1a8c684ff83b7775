// Common vocabulary of the hardening laws: the state a flow stress depends on, its slopes, and the
// table that maps an input keyword (legacy units) to a law parameter (SI).
#pragma once

#include <string_view>

namespace mgd {

/// Arguments of sigma_y: equivalent plastic strain alpha, its rate (1/s), temperature (K), Cauchy
/// pressure (Pa) and J.  (SPEC §3.5: sigma_y(alpha, alphaRate, T, p).)
struct FlowArgs {
  double alpha = 0.0;
  double alphaRate = 0.0;
  double T = 0.0;
  double p = 0.0;
  double J = 1.0;
};

/// Partial derivatives of sigma_y (Pa) with respect to alpha, alphaRate (Pa s) and T (Pa/K).
struct FlowSlopes {
  double dAlpha = 0.0;
  double dRate = 0.0;
  double dT = 0.0;
};

/// One input keyword of a law: its name, the factor from input units to SI, and its member.
template <class Law>
struct PropertyDef {
  std::string_view name;
  double toSI;
  double Law::*member;
  std::string_view help;
};

}  // namespace mgd
