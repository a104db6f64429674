// What gt-lammps needs around a LAMMPS run: finding and running programs (no shell), LAMMPS's
// own ERROR line, and reading its text outputs (custom and local dumps, the thermo block of
// its log). Kept apart from main.cpp so the file formats live in one place.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace graintrace::lammps {

/// Full path of `program` (a path, or a name searched on PATH); nullopt when not found.
[[nodiscard]] std::optional<std::filesystem::path> find_program(const std::string& program);

/// Runs argv (argv[0] a path) in `directory` with stdout and stderr into `log`; returns the
/// exit status (128 + signal when killed). Throws io_failure when it cannot start.
[[nodiscard]] int run_program(const std::vector<std::string>& argv, const std::filesystem::path& directory,
                              const std::filesystem::path& log);

/// The first line beginning with "ERROR" in any of `files` ("" when none).
[[nodiscard]] std::string first_error_line(const std::vector<std::filesystem::path>& files);

/// One frame of a LAMMPS text dump (custom or local): the step, the box bounds and the rows.
struct DumpFrame {
  std::int64_t step = 0;
  std::array<double, 3> lo{}, hi{};       ///< box bounds, m
  std::vector<std::string> columns;       ///< column names from the ITEM: ATOMS / ENTRIES line
  std::vector<std::vector<double>> rows;  ///< values in column order
  /// Index of a column; throws io_failure naming the file when absent.
  [[nodiscard]] std::size_t column(const std::string& name, const std::filesystem::path& file) const;
};
/// Every frame of a dump file; throws io_failure naming the file and line on a malformed one.
[[nodiscard]] std::vector<DumpFrame> read_dump(const std::filesystem::path& file);

/// The thermo rows of a LAMMPS log: for each run, the header names and the numeric rows
/// between the header line (starting with `first_column`) and "Loop time".
struct Thermo {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] std::size_t column(const std::string& name, const std::filesystem::path& file) const;
};
/// The thermo block of the first run in `log`; throws io_failure when there is none.
[[nodiscard]] Thermo read_thermo(const std::filesystem::path& log, const std::string& first_column = "Step");

}  // namespace graintrace::lammps
