#include "scheme/boundaries.hpp"

#include <stdexcept>

namespace granfv {

const std::vector<BoundaryKindInfo>& boundary_kinds() {
  static const std::vector<BoundaryKindInfo> table = [] {
    std::vector<BoundaryKindInfo> t;
    std::apply([&](auto... kind) { (t.push_back({kind.kind, kind.name, kind.description, kind.keys(), kind.prescribes_fraction}), ...); },
               BoundaryKindList{});
    for (std::size_t i = 0; i < t.size(); ++i)
      if (static_cast<std::size_t>(t[i].kind) != i) throw std::logic_error("BoundaryKindList is not in the enum's order");
    return t;
  }();
  return table;
}

const BoundaryKindInfo* find_boundary_kind(const std::string& name) {
  for (const auto& k : boundary_kinds())
    if (name == k.name) return &k;
  return nullptr;
}

std::string boundary_kind_names() {
  std::string out;
  for (const auto& k : boundary_kinds()) out += (out.empty() ? "" : ", ") + k.name;
  return out;
}

bool brings_material(const BoundaryCondition& bc) {
  bool brings = false;
  with_boundary_kind(bc.kind, [&](auto kind) { brings = decltype(kind)::brings_material(bc); });
  return brings;
}

}  // namespace granfv
