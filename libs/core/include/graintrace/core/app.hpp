// The command line every program shares (DESIGN.md §8), built on CLI11:
//   --help --version -i/--input -o/--output --params FILE --set key=value --threads --fixed-threads
//   --log-level --log-file --fingerprint --describe-params --check --no-resume
// run_app parses it, resolves parameters, hashes inputs for provenance, sets up logging and
// maps errors to exit codes: 0 success, 2 bad input, 3 numerical failure, 4 I/O failure.
#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "graintrace/core/params.hpp"

namespace CLI {
class App;
}

namespace graintrace {

/// What an output file records about how it was made. `run_*` fields vary from run to run
/// and live apart (HDF5 group /provenance/run) so comparisons can skip them.
struct Provenance {
  std::string program;     ///< producing program, e.g. "gt-pack"
  std::string version;     ///< git describe of the build
  std::string parameters;  ///< canonical YAML of every resolved parameter
  std::string fingerprint; ///< driver fingerprint of the stage ("" when run by hand)
  std::vector<std::pair<std::string, std::string>> inputs;  ///< (path, SHA-256 of content)
  std::string run_command_line;  ///< the exact argv, space-joined
  std::string run_host;          ///< host name
  std::string run_started_utc;   ///< ISO 8601 start time
};

/// A program's identity and interface.
struct AppSpec {
  std::string name;            ///< program name, e.g. "gt-pack"
  std::string summary;         ///< one line for --help
  ParamTable params;           ///< declared parameters
  std::size_t min_inputs = 0;  ///< fewest -i files
  std::size_t max_inputs = 0;  ///< most -i files
  bool needs_output = true;    ///< whether -o is required
  /// Program-specific command-line options beyond the common ones (may be empty).
  std::function<void(CLI::App&)> extra_options;
};

/// Everything a program's body receives.
struct AppContext {
  Params params;                                   ///< resolved parameters
  std::vector<std::filesystem::path> inputs;       ///< -i files, in order, all existing
  std::filesystem::path output;                    ///< -o file ("" when not needed)
  int threads = 1;                                 ///< OpenMP threads in use
  bool adapt_threads = true;                       ///< false with --fixed-threads: every step on all of them
  bool resume = true;                              ///< false with --no-resume: ignore checkpoints
  Provenance provenance;                           ///< to be written into every output
};

/// The current time as ISO 8601 UTC ("2026-12-14T21:08:49Z").
[[nodiscard]] std::string utc_now();

/// CPU seconds (user + system, every thread) this process has used so far (getrusage).
[[nodiscard]] double process_cpu_seconds();

/// Parses argv, runs `body`, and returns the exit code; never throws.
int run_app(int argc, char** argv, const AppSpec& spec, const std::function<void(AppContext&)>& body);

}  // namespace graintrace
