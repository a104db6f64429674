// The contact-model registry: ONE checked-in table of every model (name, description, the
// per-contact state it carries), in the spirit of LAMMPS's gran_sub_mod_register.cpp. To add
// a model, write its header (a struct with the members of LinearModel) and add one row to
// ModelTable below. A run picks a model once by name; the force loop is then instantiated for
// that model type (dispatch_model), so no contact pays a virtual call or a switch.
#pragma once
#include <graintrace/contact/hertz_mindlin.hpp>
#include <graintrace/contact/linear.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

namespace graintrace::contact {

// ---- The table: one row per model, cheapest first (DESIGN.md §5). ------------------------
using ModelTable = std::tuple<
    LinearModel,        // linear spring, Coulomb slip
    HertzMindlinModel   // Hertz + incremental Mindlin, Coulomb slip
    // JaegerModel      // slot: full Cattaneo-Mindlin under arbitrary normal/tangential
    //                  // histories (Jäger algorithm, Kuhn 2011), the paper's model
    >;
// --------------------------------------------------------------------------------------------

/// What the registry says about one model.
struct ModelInfo {
  std::string_view name;         ///< the name a manifest uses
  std::string_view description;  ///< one line: the force law
  std::string_view state;        ///< the per-contact state it carries
};

inline constexpr std::size_t k_model_count = std::tuple_size_v<ModelTable>;

namespace detail {
template <std::size_t... I>
constexpr std::array<ModelInfo, sizeof...(I)> make_model_infos(std::index_sequence<I...>) {
  return {ModelInfo{std::tuple_element_t<I, ModelTable>::name, std::tuple_element_t<I, ModelTable>::description,
                    std::tuple_element_t<I, ModelTable>::state}...};
}
}  // namespace detail

/// The registry rows, in table order.
inline constexpr std::array<ModelInfo, k_model_count> k_models =
    detail::make_model_infos(std::make_index_sequence<k_model_count>{});

/// Row index of the model named `name`; throws bad_input listing the known names.
[[nodiscard]] std::size_t find_model(std::string_view name);
/// The known model names, comma separated (for messages and --help).
[[nodiscard]] std::string model_names();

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
