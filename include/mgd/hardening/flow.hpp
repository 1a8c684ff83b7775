// Common vocabulary of the hardening laws: the state a flow stress depends on, its slopes, and the
// table that maps an input keyword (legacy units) to a law parameter (SI).
#pragma once

#include <limits>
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

/// Partial derivatives of sigma_y (Pa) with respect to alpha, alphaRate (Pa s), T (Pa/K), the
/// Cauchy pressure p (Pa/Pa) and J (Pa).  The same struct carries the slopes of the shear-modulus
/// ratio G/G0 (then dAlpha = dRate = 0, the others per unit of p, T, J).
struct FlowSlopes {
  double dAlpha = 0.0;
  double dRate = 0.0;
  double dT = 0.0;
  double dP = 0.0;
  double dJ = 0.0;
};

/// Plastic rates (1/s) between which a law is rate dependent: for alphaRate <= low, sigma_y is its
/// value at alphaRate = 0 (rate-independent flow at the static surface); for alphaRate >= high it is
/// its value at alphaRate = +inf (rate-independent flow at the capped surface); in between,
/// sigma_y(alphaRate) increases strictly and rateForStress inverts it.
/// Johnson-Cook (SPEC convention): [ep0, inf).  Steinberg-Lund: [edot(Y_Tmin), edot(Y_P)].
/// Rate-independent laws: [inf, inf).
struct RateRange {
  double low = std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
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
