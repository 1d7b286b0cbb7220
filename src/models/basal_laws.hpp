// The dry model's basal laws, one table (docs/extending.md: a new law is its file under
// models/basal/ and its entry here). The scene's [model] basal_law names one (default coulomb).
#pragma once
#include <string>
#include <tuple>
#include <utility>

#include "models/basal/coulomb.hpp"
#include "models/basal/pouliquen_forterre.hpp"
#include "models/basal/samos_at.hpp"
#include "models/basal/voellmy.hpp"

namespace granfv {

using BasalLaws = std::tuple<CoulombLaw, VoellmyLaw, PouliquenForterreLaw, SamosAtLaw>;
constexpr int n_basal_laws = std::tuple_size_v<BasalLaws>;

// A model that takes the basal laws: its Parameters hold a law's index in the table and its values
// (the scene parser reads them, the scene hash takes them)
template <class Model>
concept TakesBasalLaws = requires(typename Model::Parameters p) {
  p.basal_law = 0;
  p.basal_parameters[0] = 0.0;
};

// Calls f.template operator()<Law>() for the law of this index (0 <= index < n_basal_laws).
template <class F>
inline void with_basal_law(int index, F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((index == static_cast<int>(I) ? (f.template operator()<std::tuple_element_t<I, BasalLaws>>(), 0) : 0), ...);
  }(std::make_index_sequence<n_basal_laws>{});
}

// The index of the law of this name, -1 for none.
inline int basal_law_index(const std::string& name) {
  int found = -1;
  for (int i = 0; i < n_basal_laws; ++i)
    with_basal_law(i, [&]<class Law>() {
      if (name == Law::name) found = i;
    });
  return found;
}

}  // namespace granfv
