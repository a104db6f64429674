// Validation errors gathered before anything runs. Each is one line,
// "file:line:column: key.path: what was found and what was expected", so the driver can
// report every problem of a manifest at once and exit with code 2.
#pragma once
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace graintrace::pipeline {

/// A list of one-line validation errors.
class Diagnostics {
 public:
  /// Adds one error located at `node` of `file`, about the key at `key_path`.
  void add(const std::string& file, const YAML::Node& node, const std::string& key_path,
           const std::string& message);
  /// Adds one error line as it is.
  void add(std::string line);
  [[nodiscard]] bool empty() const { return lines_.empty(); }
  [[nodiscard]] const std::vector<std::string>& lines() const { return lines_; }
  /// Throws bad_input carrying every line (joined by newlines) when there is any.
  void throw_if_any() const;

 private:
  std::vector<std::string> lines_;
};

}  // namespace graintrace::pipeline
