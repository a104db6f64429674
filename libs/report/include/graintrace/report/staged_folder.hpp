// A folder of outputs written as one: every file goes to a temporary name beside its final
// name (io::AtomicOutput) and all are renamed together at commit, the named last file (the
// report's index.html) after the others, so a reader never finds an index that points at
// missing or half-written files. Files staged but not committed are removed.
#pragma once
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "graintrace/io/atomic.hpp"

namespace graintrace::report {

class StagedFolder {
 public:
  explicit StagedFolder(std::filesystem::path folder) : folder_(std::move(folder)) {}
  /// Temporary path to write `relative` at now (creates its folder).
  [[nodiscard]] const std::filesystem::path& stage(const std::string& relative);
  /// Stages `relative` with `text` as its content.
  void write_text(const std::string& relative, const std::string& text);
  /// Drops a staged file (its temporary is removed).
  void discard(const std::string& relative);
  /// Renames every staged file to its final name, `last` after all the others.
  void commit(const std::string& last);
  [[nodiscard]] const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path folder_;
  std::vector<std::string> order_;
  std::map<std::string, std::unique_ptr<io::AtomicOutput>> outputs_;
};

}  // namespace graintrace::report
