// Nonlinear hardening laws (NairnMPM laws 2 and 6, notes §3.3):
//   Nonlinear:  sigma_y = yield (1 + Khard alpha)^nhard
//   Nonlinear2: sigma_y = yield (1 + Khard alpha^nhard)
#pragma once

#include <string>
#include <vector>

#include "mgd/hardening/flow.hpp"

namespace mgd {

struct NonlinearHardening {
  static constexpr std::string_view name = "Nonlinear";
  static constexpr int nairnNumber = 2;  ///< NairnMPM's law number (0: not one of its laws)
  double yield = 1e50;
  double Khard = 0.0;
  double nhard = 1.0;
  double yieldMin = 0.0;

  double flowStress(const FlowArgs& a) const;
  FlowSlopes slopes(const FlowArgs& a) const;
  double initialYield() const { return yield; }
  static const std::vector<PropertyDef<NonlinearHardening>>& properties();
  bool rateDependent() const { return false; }
  bool temperatureDependent() const { return false; }
  std::string validate() const;
};

struct Nonlinear2Hardening {
  static constexpr std::string_view name = "Nonlinear2";
  static constexpr int nairnNumber = 6;  ///< NairnMPM's law number (0: not one of its laws)
  double yield = 1e50;
  double Khard = 0.0;
  double nhard = 1.0;
  double yieldMin = 0.0;

  double flowStress(const FlowArgs& a) const;
  FlowSlopes slopes(const FlowArgs& a) const;  ///< dAlpha is +inf at alpha = 0 when nhard < 1
  double initialYield() const { return yield; }
  double xiExponent() const { return (Khard != 0.0 && nhard < 1.0) ? nhard : 0.0; }
  double dFlowStress_dXi(const FlowArgs&) const { return yield * Khard; }
  static const std::vector<PropertyDef<Nonlinear2Hardening>>& properties();
  bool rateDependent() const { return false; }
  bool temperatureDependent() const { return false; }
  std::string validate() const;
};

}  // namespace mgd
