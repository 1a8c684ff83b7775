// NairnMPM's own conventions where SPEC's defaults differ (README "How this differs from NairnMPM"): the
// input switch `nairnCompat 1` and its per-convention keywords.  The elasticity kinds read the ones that
// concern them (their fromConventions), MGEOSModel the others.
#pragma once

namespace mgd {

/// NairnMPM's own conventions where SPEC's defaults differ (README "How this differs from NairnMPM"),
/// one flag each so that each one's effect can be measured; the input switch `nairnCompat 1` sets all.
struct NairnConventions {
  bool kirchhoff = false;        ///< MGEOS: tau' = J s carried and yield on ||tau'|| (2015); HEMGEOS: HEAD's
                                 ///< return (mu_bar on the Cauchy level, Be corrected without J^(5/3))
  bool strainIncrement = false;  ///< MGEOS: Delta F as the strain increment and NairnMPM's volumetric work
  bool elasticOnlyF = false;     ///< MGEOS: the 2015 code's F = I + elastic strain, and its archive J
  bool rateFloor = false;        ///< Johnson-Cook R floored at 0.5 below ep0, not clipped at 1 (notes §7.6)
  bool returnMap = false;        ///< NairnMPM's safe Newton that stops short (notes §3.1), laws without a closed form
  bool dissipation = false;      ///< lambda (s_stored : n) - dalpha [K(alpha1) - K(0)] (notes §3.1, §4.3)
  bool tension = false;          ///< HEMGEOS: UJOption 0 by default and no energy term in tension (notes §7.11)
  /// MGEOS: the 2015 code's USAVG step (262e8c33 UpdateStrainsFirst/Last): two half-step passes, both with
  /// the step-start velocity gradient L = (F1 - F0) F0^-1 / dt as dF = I + L dt/2 + (L dt/2)^2/2, the JC
  /// temperature of the step start in both, and (adiabatic) the second pass's heat reaching T a step later.
  bool usavg = false;

  bool any() const {
    return kirchhoff || strainIncrement || elasticOnlyF || rateFloor || returnMap || dissipation || tension || usavg;
  }
  static NairnConventions all() {
    return {.kirchhoff = true, .strainIncrement = true, .elasticOnlyF = true, .rateFloor = true,
            .returnMap = true, .dissipation = true, .tension = true, .usavg = true};
  }
};

}  // namespace mgd
