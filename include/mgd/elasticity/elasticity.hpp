// The elasticity kinds (SPEC §3.5): one value type per kind, held in one variant as the hardening laws
// are, composed with the Mie-Grueneisen EOS and the hardening law in MGEOSModel.  A kind gives
//   - its rate form for the continuous integrators (OdeSystem): the elastic state X carried in a
//     6-component block (elasticState, stateBlock, stateScale), the Cauchy deviator s(X) (deviator),
//     X' (stateRate), s' (deviatorRate), the plastic strain's rate or none (carriesPlasticStrain,
//     plasticStrainRate) and the point state's fields it owns (unpack);
//   - its incremental update for `incremental` (MGEOSModel::incrementalStep): the step's kinematics and
//     increments, the elastic predictor, the stored state after the radial return (store), the work;
//   - the NairnMPM material it is (nairnName, the Material line's type) and its NairnMPM conventions
//     (fromConventions).
#pragma once

#include <array>
#include <cstddef>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "mgd/elasticity/hypoelastic_jaumann.hpp"
#include "mgd/elasticity/neo_hookean_bbar.hpp"
#ifdef MGD_TEST_LAW
#include "test_kind.hpp"
#endif

namespace mgd {

/// The kinds.  A new kind is its header (a value type with the members of the kinds above; a source file
/// of its own in src/elasticity/ is compiled without a CMake line) plus its line here: its `nairnName` is then
/// a material type of the Material line (kMaterialTypes), which selects it (makeElasticity), and the typed
/// checks of every kind (tests/unit/test_elasticity.cpp) run on it.
using Elasticity = std::variant<HypoelasticJaumann, NeoHookeanBbar
#ifdef MGD_TEST_LAW  // the test build's library only (tests/CMakeLists.txt, mgd_testlaw): tests/unit/test_kind.hpp
                                , KirchhoffJaumannTest
#endif
                                >;

/// A material type (the Material line's third argument): the alternative of Elasticity it selects.
struct MaterialType {
  std::size_t kind = 0;  ///< index in Elasticity
  template <class Kind, std::size_t I = 0>
  static constexpr MaterialType of() {
    if constexpr (std::is_same_v<Kind, std::variant_alternative_t<I, Elasticity>>) return {I};
    else return of<Kind, I + 1>();
  }
  friend constexpr bool operator==(MaterialType, MaterialType) = default;
};

/// The material types and their NairnMPM names (each kind's nairnName): the parser's list.
struct MaterialTypeEntry {
  MaterialType type;
  std::string_view name;
};
template <std::size_t... I>
constexpr std::array<MaterialTypeEntry, sizeof...(I)> materialTypeTable(std::index_sequence<I...>) {
  return {MaterialTypeEntry{MaterialType{I}, std::variant_alternative_t<I, Elasticity>::nairnName}...};
}
inline constexpr auto kMaterialTypes = materialTypeTable(std::make_index_sequence<std::variant_size_v<Elasticity>>{});

std::string_view materialTypeName(MaterialType t);

/// The kind of a material type, bound to the material's NairnMPM conventions.
Elasticity makeElasticity(MaterialType type, const NairnConventions& nc);

/// Whether the type has HEMGEOSMaterial's EOS options UJOption and Kmax (a kind's `eosTensionOptions`).
bool hasEosTensionOptions(MaterialType type);

/// The kind's display name ("hypoelastic Jaumann", ...).
inline std::string_view elasticityName(const Elasticity& e) {
  return std::visit([](const auto& k) { return k.name; }, e);
}

/// Whether the kind's rate form integrates the plastic strain (else it derives it from its elastic state).
inline bool carriesPlasticStrain(const Elasticity& e) {
  return std::visit([](const auto& k) { return k.carriesPlasticStrain; }, e);
}

/// Whether the kind yields on the Kirchhoff deviator ||tau'|| (an optional convention, `kirchhoffDeviator`).
inline bool yieldsOnKirchhoff(const Elasticity& e) {
  return std::visit([](const auto& k) {
    if constexpr (requires { k.kirchhoffDeviator; }) return k.kirchhoffDeviator;
    else return false;
  }, e);
}

/// The 2015 code's USAVG step of two half-step passes, an optional convention of a kind (`usavg`).
inline bool twoPassStep(const Elasticity& e) {
  return std::visit([](const auto& k) {
    if constexpr (requires { k.usavg; }) return k.usavg;
    else return false;
  }, e);
}

}  // namespace mgd
