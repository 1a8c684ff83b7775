// Linear hardening (NairnMPM law 1, notes §3.2): sigma_y = yield + Ep alpha (or yield (1 + Khard alpha)).
#pragma once

#include <string>
#include <vector>

#include "mgd/hardening/flow.hpp"

namespace mgd {

struct LinearHardening {
  static constexpr std::string_view name = "Linear";
  static constexpr int nairnNumber = 1;  ///< NairnMPM's law number (0: not one of its laws)
  double yield = 1e50;  ///< initial yield stress, Pa (NairnMPM default: never yields)
  double Ep = -1.0;     ///< plastic modulus, Pa; < 0 means "not given" (then Khard is used)
  double Khard = 0.0;   ///< dimensionless slope, used when Ep is not given
  double yieldMin = 0.0;///< floor for softening (Khard < 0), Pa

  double hardeningModulus() const { return Ep >= 0.0 ? Ep : Khard * yield; }
  double flowStress(const FlowArgs& a) const;
  FlowSlopes slopes(const FlowArgs& a) const;
  double initialYield() const { return yield; }
  static const std::vector<PropertyDef<LinearHardening>>& properties();
  bool rateDependent() const { return false; }
  bool temperatureDependent() const { return false; }
  std::string validate() const;
};

}  // namespace mgd
