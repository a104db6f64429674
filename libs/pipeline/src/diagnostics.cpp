// Validation errors gathered before anything runs (see diagnostics.hpp).
#include "graintrace/pipeline/diagnostics.hpp"

#include "graintrace/core/error.hpp"
#include "graintrace/core/params.hpp"

namespace graintrace::pipeline {

void Diagnostics::add(const std::string& file, const YAML::Node& node, const std::string& key_path,
                      const std::string& message) {
  lines_.push_back(yaml_where(file, node) + ": " + (key_path.empty() ? "" : key_path + ": ") + message);
}

void Diagnostics::add(std::string line) { lines_.push_back(std::move(line)); }

void Diagnostics::throw_if_any() const {
  if (lines_.empty()) return;
  std::string text;
  for (const auto& line : lines_) text += (text.empty() ? "" : "\n") + line;
  throw bad_input(text);
}

}  // namespace graintrace::pipeline
