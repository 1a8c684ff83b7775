#include "mgd/elasticity/elasticity.hpp"

#include <stdexcept>
#include <string>

namespace mgd {

namespace {
/// The alternative of Elasticity, from index I on, whose `material` is `type`.
template <std::size_t I = 0>
Elasticity kindFor(MaterialType type, const NairnConventions& nc) {
  using Kind = std::variant_alternative_t<I, Elasticity>;
  if (Kind::material == type) return Kind::fromConventions(nc);
  if constexpr (I + 1 < std::variant_size_v<Elasticity>) return kindFor<I + 1>(type, nc);
  else throw std::logic_error("no elasticity kind for " + std::string(materialTypeName(type)));
}
}  // namespace

Elasticity makeElasticity(MaterialType type, const NairnConventions& nc) { return kindFor(type, nc); }

}  // namespace mgd
