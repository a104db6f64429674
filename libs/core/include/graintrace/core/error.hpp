// Errors that cross library boundaries, each carrying the exit code a program maps it to
// (DESIGN.md §8): 2 bad input, 3 numerical failure, 4 I/O failure.
#pragma once
#include <stdexcept>
#include <string>

namespace graintrace {

enum class ExitCode : int { ok = 0, failure = 1, bad_input = 2, numerical = 3, io = 4 };

/// An error with a one-line message that names the file and key or dataset at fault.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  [[nodiscard]] ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

/// Bad input: malformed or impossible parameters, wrong file kind, missing dataset.
[[nodiscard]] Error bad_input(const std::string& message);
/// Numerical failure: blow-up, NaN, runaway energy.
[[nodiscard]] Error numerical_failure(const std::string& message);
/// I/O failure: a write, flush or rename that the system refused.
[[nodiscard]] Error io_failure(const std::string& message);

}  // namespace graintrace
