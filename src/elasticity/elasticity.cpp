#include "mgd/elasticity/elasticity.hpp"

#include <stdexcept>
#include <string>

namespace mgd {

namespace {
/// Alternative I of Elasticity, if it is the type's, else the next.
template <std::size_t I = 0>
Elasticity kindFor(MaterialType type, const NairnConventions& nc) {
  using Kind = std::variant_alternative_t<I, Elasticity>;
  if (type.kind == I) return Kind::fromConventions(nc);
  if constexpr (I + 1 < std::variant_size_v<Elasticity>) return kindFor<I + 1>(type, nc);
  else throw std::logic_error("no elasticity kind " + std::to_string(type.kind));
}
template <std::size_t I = 0>
bool tensionOptions(MaterialType type) {
  using Kind = std::variant_alternative_t<I, Elasticity>;
  if (type.kind == I) {
    if constexpr (requires { Kind::eosTensionOptions; }) return Kind::eosTensionOptions;
    else return false;
  }
  if constexpr (I + 1 < std::variant_size_v<Elasticity>) return tensionOptions<I + 1>(type);
  else return false;
}
}  // namespace

std::string_view materialTypeName(MaterialType t) {
  for (const MaterialTypeEntry& e : kMaterialTypes)
    if (e.type == t) return e.name;
  return "?";
}

Elasticity makeElasticity(MaterialType type, const NairnConventions& nc) { return kindFor(type, nc); }

bool hasEosTensionOptions(MaterialType type) { return tensionOptions(type); }

}  // namespace mgd
