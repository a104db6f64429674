// Scratch folders for tests. Every test gets its own folder, made on first use with mkdtemp
// (so neither a parallel `ctest -j` run nor a stale folder of an earlier run can share it)
// and removed when the test ends, unless it failed or GT_KEEP_SCRATCH is set. What a test
// binary makes once and several tests reuse (a compacted state) lives in a per-process cache
// folder, removed when the process ends. No test reads another test's files.
#pragma once
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace graintrace::test {

namespace detail {

inline std::filesystem::path make_unique_dir(std::string stem) {
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  std::string pattern = (std::filesystem::temp_directory_path() / ("gt_" + stem + "_XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + pattern);
  return pattern;
}

inline bool keep_scratch() { return std::getenv("GT_KEEP_SCRATCH") != nullptr; }

/// The current test's folder ("" until it is first asked for).
inline std::filesystem::path& current_test_dir() {
  static std::filesystem::path dir;
  return dir;
}

class ScratchListener : public ::testing::EmptyTestEventListener {
 public:
  void OnTestEnd(const ::testing::TestInfo& info) override {
    auto& dir = current_test_dir();
    if (dir.empty()) return;
    std::error_code ec;
    if (info.result()->Passed() && !keep_scratch()) std::filesystem::remove_all(dir, ec);
    dir.clear();
  }
};

inline bool register_listener() {
  ::testing::UnitTest::GetInstance()->listeners().Append(new ScratchListener);
  return true;
}
inline const bool k_listener_registered = register_listener();

struct ProcessDir {
  std::filesystem::path path = make_unique_dir("cache");
  ~ProcessDir() {
    std::error_code ec;
    const auto* unit = ::testing::UnitTest::GetInstance();
    if (unit->failed_test_count() == 0 && !keep_scratch()) std::filesystem::remove_all(path, ec);
  }
};

}  // namespace detail

/// This test's own scratch folder (outside a test: the process cache folder).
inline const std::filesystem::path& scratch_dir();

/// A folder for files made once per process and reused by several tests.
inline const std::filesystem::path& process_scratch_dir() {
  static const detail::ProcessDir dir;
  return dir.path;
}

inline const std::filesystem::path& scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (info == nullptr) return process_scratch_dir();
  auto& dir = detail::current_test_dir();
  if (dir.empty()) dir = detail::make_unique_dir(std::string(info->test_suite_name()) + "_" + info->name());
  return dir;
}

/// A path in this test's scratch folder.
inline std::filesystem::path scratch(const std::string& name) { return scratch_dir() / name; }

}  // namespace graintrace::test
