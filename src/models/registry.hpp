// Every model, one table (docs/extending.md, "a model"): the run and the bench dispatch on a
// scene's [model] kind through it, the scene parser takes its names, and the solver's and the
// initial state's explicit instantiations expand GRANFV_EACH_MODEL.
#pragma once
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "models/dry.hpp"
#include "models/mixture.hpp"

namespace granfv {

using Models = std::tuple<DryModel, MixtureModel>;
// X(Model) for every model of the table (the explicit instantiations)
#define GRANFV_EACH_MODEL(X) X(DryModel) X(MixtureModel)

// every model's parameters, one per model in the table's order (a Scene holds them: io/scene.hpp;
// two models may share a Parameters type)
template <class T>
struct ParametersOf;
template <class... M>
struct ParametersOf<std::tuple<M...>> {
  using type = std::tuple<typename M::Parameters...>;
};
using ModelParameters = ParametersOf<Models>::type;
// a model's place in the table
template <class Model>
constexpr std::size_t model_index = []<std::size_t... I>(std::index_sequence<I...>) {
  std::size_t at = 0;
  ((std::is_same_v<Model, std::tuple_element_t<I, Models>> ? (at = I, 0) : 0), ...);
  return at;
}(std::make_index_sequence<std::tuple_size_v<Models>>{});

// Calls f.template operator()<Model>() for the model of this name; false when none has it.
template <class F>
inline bool with_model(const std::string& name, F&& f) {
  bool found = false;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((!found && name == std::tuple_element_t<I, Models>::name
          ? (found = true, f.template operator()<std::tuple_element_t<I, Models>>(), 0)
          : 0),
     ...);
  }(std::make_index_sequence<std::tuple_size_v<Models>>{});
  return found;
}

// The models' names, in the table's order; and comma-separated, for messages.
inline std::vector<std::string> model_name_list() {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    return std::vector<std::string>{std::tuple_element_t<I, Models>::name...};
  }(std::make_index_sequence<std::tuple_size_v<Models>>{});
}
inline std::string model_names() {
  std::string names;
  for (const auto& n : model_name_list()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

}  // namespace granfv
