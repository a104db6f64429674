#include "graintrace/report/paper_reference.hpp"

#include <stdexcept>
#include <string>

namespace graintrace::report::paper {

const Value& value(std::string_view id) {
  for (const auto& v : k_values)
    if (v.id == id) return v;
  throw std::out_of_range("paper_reference.hpp has no value '" + std::string(id) + "'");
}

}  // namespace graintrace::report::paper
