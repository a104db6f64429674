// Look-up of contact models by name in the registry table (see registry.hpp).
#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>

namespace graintrace::contact {

std::string model_names() {
  std::string names;
  for (const ModelInfo& m : k_models) {
    if (!names.empty()) names += ", ";
    names += m.name;
  }
  return names;
}

std::size_t find_model(std::string_view name) {
  for (std::size_t i = 0; i < k_models.size(); ++i) {
    if (k_models[i].name == name) return i;
  }
  throw bad_input("contact model '" + std::string(name) + "' is not in the registry; expected one of: " +
                  model_names());
}

}  // namespace graintrace::contact
