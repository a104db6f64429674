// Logging for every program: spdlog to stderr and, when given, to a per-stage log file.
#pragma once
#include <string>

namespace graintrace {
/// Installs the default logger named `program`; `level` is an spdlog level name
/// ("trace", "debug", "info", "warn", "error", "off"); throws bad_input for another name.
void setup_logging(const std::string& program, const std::string& level, const std::string& log_file);
}  // namespace graintrace
