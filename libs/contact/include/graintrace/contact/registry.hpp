// The contact-model registry: ONE checked-in table of every model, cheapest first, in the
// spirit of LAMMPS's gran_sub_mod_register.cpp. A row is a struct that owns everything about
// its model: name and description, its parameters (LawParam rows: unit, default, range),
// its per-contact history (a History<T> record and the HistoryField list that serialises it),
// the widest number pack its `evaluate` runs in, and evaluate itself, written once as a
// template over the number type. To add a model, write its header and add one row to
// ModelTable below (and its tests). Damping terms (damping.hpp) compose with every model.
// A run picks a model once by name; the force loop is then instantiated for that model type
// (dispatch_model), so no contact pays a virtual call or a switch.
#pragma once
#include <graintrace/contact/damping.hpp>
#include <graintrace/contact/hertz_mindlin.hpp>
#include <graintrace/contact/jager.hpp>
#include <graintrace/contact/linear.hpp>

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace graintrace::contact {

// ---- The table: one row per model, cheapest first (DESIGN.md §5). ------------------------
using ModelTable = std::tuple<
    LinearModel,        // linear spring, Coulomb slip
    HertzMindlinModel,  // Hertz + incremental Mindlin, Coulomb slip
    JagerModel          // Hertz + full Cattaneo-Mindlin history (Jäger), the paper's model
    >;
// --------------------------------------------------------------------------------------------

/// What the registry says about one model.
struct ModelInfo {
  std::string_view name;                      ///< the name a manifest uses
  std::string_view description;               ///< one line: the force law
  std::span<const LawParam> parameters;       ///< its own parameters (damping terms' apart)
  std::span<const HistoryField> history;      ///< its per-contact history fields
  std::size_t history_width;                  ///< doubles per contact
  int max_lanes;                              ///< widest number pack evaluate runs in
};

inline constexpr std::size_t k_model_count = std::tuple_size_v<ModelTable>;

namespace detail {
template <class Model>
constexpr ModelInfo model_info() {
  static_assert(sizeof(typename Model::template History<double>) == history_width(Model::history_fields) * sizeof(double),
                "a model's History<double> must be exactly its history fields, in doubles");
  return {Model::name, Model::description, Model::parameters, Model::history_fields, history_width(Model::history_fields),
          Model::max_lanes};
}
template <std::size_t... I>
constexpr std::array<ModelInfo, sizeof...(I)> make_model_infos(std::index_sequence<I...>) {
  return {model_info<std::tuple_element_t<I, ModelTable>>()...};
}
}  // namespace detail

/// The registry rows, in table order.
inline constexpr std::array<ModelInfo, k_model_count> k_models =
    detail::make_model_infos(std::make_index_sequence<k_model_count>{});

/// Row index of the model named `name`; throws bad_input listing the known names.
[[nodiscard]] std::size_t find_model(std::string_view name);
/// The known model names, comma separated (for messages and --help).
[[nodiscard]] std::string model_names();

/// Every parameter of every model and damping term, once each, in table order (models first).
[[nodiscard]] const std::vector<LawParam>& law_parameters();
/// The parameters a law with model `index` uses: the model's, then the damping terms'.
[[nodiscard]] std::vector<LawParam> model_law_parameters(std::size_t index);
/// The law of model `name` with `given` values (names checked: each must be a parameter of
/// that model or a damping term), every other parameter at its default, every value checked
/// against its range and kind. Errors are bad_input naming `where` and the key.
[[nodiscard]] ContactLaw make_law(std::string_view name, const std::map<std::string, double, std::less<>>& given,
                                  const std::string& where);
/// One line: "model hertz_mindlin (friction 0.6, poisson_ratio 0.15, ...)".
[[nodiscard]] std::string describe_law(const ContactLaw& law);

/// Call f(Model{}) with the model type of row `index`; f's return type must not depend on it.
template <class F>
decltype(auto) dispatch_model(std::size_t index, F&& f) {
  return [&]<std::size_t... I>(std::index_sequence<I...>) -> decltype(auto) {
    using Result = decltype(f(std::tuple_element_t<0, ModelTable>{}));
    if constexpr (std::is_void_v<Result>) {
      ((index == I ? (f(std::tuple_element_t<I, ModelTable>{}), true) : false) || ...);
    } else {
      Result result{};
      ((index == I ? (result = f(std::tuple_element_t<I, ModelTable>{}), true) : false) || ...);
      return result;
    }
  }(std::make_index_sequence<k_model_count>{});
}

}  // namespace graintrace::contact
