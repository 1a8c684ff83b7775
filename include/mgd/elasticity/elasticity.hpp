// The elasticity kinds (SPEC §3.5): one value type per kind, held in one variant as the hardening laws
// are, composed with the Mie-Grueneisen EOS and the hardening law in MGEOSModel.  A kind gives
//   - its rate form for the continuous integrators (OdeSystem): the elastic state X carried in a
//     6-component block (elasticState, stateBlock, stateScale), the Cauchy deviator s(X) (deviator),
//     X' (stateRate), s' (deviatorRate), the plastic strain's rate or none (carriesPlasticStrain,
//     plasticStrainRate) and the point state's fields it owns (unpack);
//   - its incremental update for `incremental` (MGEOSModel::incrementalStep): the step's kinematics and
//     increments, the elastic predictor, the stored state after the radial return (store), the work;
//   - the NairnMPM material it is (material) and its NairnMPM conventions (fromConventions).
#pragma once

#include <variant>

#include "mgd/elasticity/hypoelastic_jaumann.hpp"
#include "mgd/elasticity/neo_hookean_bbar.hpp"

namespace mgd {

/// The kinds.  A new kind is its header (a value type with the members of the kinds above) plus its
/// line here; the material it is (its `material`) then selects it (makeElasticity).
using Elasticity = std::variant<HypoelasticJaumann, NeoHookeanBbar>;

/// The kind of a material type, bound to the material's NairnMPM conventions.
Elasticity makeElasticity(MaterialType type, const NairnConventions& nc);

/// The kind's display name ("hypoelastic Jaumann", ...).
inline std::string_view elasticityName(const Elasticity& e) {
  return std::visit([](const auto& k) { return k.name; }, e);
}

/// Whether the kind's rate form integrates the plastic strain (else it derives it from its elastic state).
inline bool carriesPlasticStrain(const Elasticity& e) {
  return std::visit([](const auto& k) { return k.carriesPlasticStrain; }, e);
}

/// The 2015 code's USAVG step of two half-step passes, an optional convention of a kind (`usavg`).
inline bool twoPassStep(const Elasticity& e) {
  return std::visit([](const auto& k) {
    if constexpr (requires { k.usavg; }) return k.usavg;
    else return false;
  }, e);
}

}  // namespace mgd
