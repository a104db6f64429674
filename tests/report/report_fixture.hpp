// Small synthetic inputs for gt-report and gt-xdmf: any schema kind filled from its rules
// (what a test does not write is zero-filled with the sizes it names), a crafted /series
// put into a triax file made by tests/analysis_io/triax_fixture, and a program runner.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "graintrace/io/h5.hpp"

namespace graintrace::report_test {

/// A per-process scratch folder, removed after a run without failures (keep it with GT_KEEP_SCRATCH=1).
[[nodiscard]] const std::filesystem::path& scratch_dir();
[[nodiscard]] inline std::filesystem::path scratch(const std::string& name) { return scratch_dir() / name; }

struct ProgramResult {
  int exit_code = -1;
  std::string err;
};
/// Runs "GT_BIN_DIR/<args>" in the scratch folder.
[[nodiscard]] ProgramResult run_program(const std::string& args);

/// Creates every group of `path` below `root` that is missing; returns the last.
io::Group ensure_group(const io::Group& root, const std::string& path);

/// Writes a file of schema `kind`: stamp, `body`, provenance (program "report_fixture",
/// parameters `parameters`), then every required group, attribute and dataset the body left
/// out, zero-filled; dimension sizes come from `dims` (default 0).
void write_kind(const std::filesystem::path& path, const std::string& kind,
                const std::function<void(const io::Group& root)>& body, const std::map<std::string, hsize_t>& dims,
                const std::string& parameters = "{}");

/// One /series sample.
struct Sample {
  double axial = 0;                       ///< s = -eps11
  double lateral = 0;                     ///< eps22 = eps33
  std::array<double, 6> stress{};         ///< Pa
  double kinetic = 0;                     ///< translational; rotational is kinetic / 2
  double elastic = 1;                     ///< J
  double friction_work = 0;               ///< cumulative, J
  double unbalanced = 0;
  double inertial = 0;
  double void_ratio = 0.6;
};
/// Replaces /series of the triax file `path` (made by fixture::write_triax) with `samples`.
void replace_series(const std::filesystem::path& path, const std::vector<Sample>& samples);

/// Reads a whole text file.
[[nodiscard]] std::string read_text(const std::filesystem::path& path);

}  // namespace graintrace::report_test
