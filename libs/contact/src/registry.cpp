// Look-up of contact models by name in the registry table, and contact laws built and checked
// from the rows' parameter lists (see registry.hpp).
#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>
#include <graintrace/core/params.hpp>

#include <algorithm>
#include <cmath>

namespace graintrace::contact {

namespace {

template <class Tuple, class F>
void for_each_row(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) { (f(std::tuple_element_t<I, Tuple>{}), ...); }
  (std::make_index_sequence<std::tuple_size_v<Tuple>>{});
}

void add_unique(std::vector<LawParam>& list, const LawParam& p) {
  const auto same = std::find_if(list.begin(), list.end(), [&](const LawParam& q) { return q.name == p.name; });
  if (same == list.end()) list.push_back(p);
}

std::vector<LawParam> damping_parameters() {
  std::vector<LawParam> list;
  for_each_row<DampingTable>([&]<class Term>(Term) {
    for (const LawParam& p : Term::parameters) add_unique(list, p);
  });
  return list;
}

}  // namespace

double ContactLaw::value(std::string_view name) const {
  const auto it = values.find(name);
  if (it == values.end()) {
    throw bad_input("contact law of model '" + model + "' has no parameter '" + std::string(name) + "'");
  }
  return it->second;
}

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

const std::vector<LawParam>& law_parameters() {
  static const std::vector<LawParam> all = [] {
    std::vector<LawParam> list;
    for (const ModelInfo& m : k_models) {
      for (const LawParam& p : m.parameters) add_unique(list, p);
    }
    for (const LawParam& p : damping_parameters()) add_unique(list, p);
    return list;
  }();
  return all;
}

std::vector<LawParam> model_law_parameters(std::size_t index) {
  std::vector<LawParam> list(k_models.at(index).parameters.begin(), k_models.at(index).parameters.end());
  for (const LawParam& p : damping_parameters()) add_unique(list, p);
  return list;
}

ContactLaw make_law(std::string_view name, const std::map<std::string, double, std::less<>>& given,
                    const std::string& where) {
  const std::size_t index = find_model(name);
  const std::vector<LawParam> used = model_law_parameters(index);
  const std::string prefix = where.empty() ? std::string() : where + ": ";
  for (const auto& [key, value] : given) {
    if (std::none_of(used.begin(), used.end(), [&](const LawParam& p) { return p.name == key; })) {
      std::string names;
      for (const LawParam& p : used) names += (names.empty() ? "" : ", ") + std::string(p.name);
      throw bad_input(prefix + "key '" + key + "' is not a parameter of contact model '" + std::string(name) +
                      "' (its parameters: " + names + ")");
    }
  }
  ContactLaw law;
  law.model = std::string(name);
  for (const LawParam& p : used) {
    const auto it = given.find(p.name);
    const double v = it == given.end() ? p.default_value : it->second;
    const std::string key(p.name);
    const bool below = p.min_open ? !(v > p.min) : !(v >= p.min);
    const bool above = p.max_open ? !(v < p.max) : !(v <= p.max);
    if (!std::isfinite(v) || below || above) {
      throw bad_input(prefix + "key '" + key + "': must lie in " + (p.min_open ? "(" : "[") + format_real(p.min) + ", " +
                      format_real(p.max) + (p.max_open ? ")" : "]") + ", found " + format_real(v));
    }
    if (p.kind != LawParamKind::real && v != std::floor(v)) {
      throw bad_input(prefix + "key '" + key + "': must be a whole number, found " + format_real(v));
    }
    law.values.emplace(key, v);
  }
  return law;
}

std::string describe_law(const ContactLaw& law) {
  std::string text = "model " + law.model + " (";
  bool first = true;
  for (const auto& [key, value] : law.values) {
    text += (first ? "" : ", ") + key + " " + format_real(value);
    first = false;
  }
  return text + ")";
}

}  // namespace graintrace::contact
