#include "graintrace/core/error.hpp"

namespace graintrace {
Error bad_input(const std::string& message) { return {ExitCode::bad_input, message}; }
Error numerical_failure(const std::string& message) { return {ExitCode::numerical, message}; }
Error io_failure(const std::string& message) { return {ExitCode::io, message}; }
}  // namespace graintrace
