// Atomic outputs: a file is written under a temporary name in its final folder, flushed to
// disk and renamed over the final name only when complete. A killed or failed stage leaves
// at most a hidden temporary (".name.tmp.PID"), never a file that looks finished, and never
// touches the previous output.
#pragma once
#include <filesystem>

namespace graintrace::io {

class AtomicOutput {
 public:
  /// Prepares a temporary beside `final_path`, creating the folder if needed.
  explicit AtomicOutput(std::filesystem::path final_path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  /// Where to write now.
  [[nodiscard]] const std::filesystem::path& temp_path() const { return temp_path_; }
  /// Where the file will be once committed.
  [[nodiscard]] const std::filesystem::path& final_path() const { return final_path_; }
  /// fsync the temporary, rename it over the final name, fsync the folder.
  void commit();

 private:
  std::filesystem::path final_path_;
  std::filesystem::path temp_path_;
  bool committed_ = false;
};

/// Writes `text` to `path` atomically (for YAML, CSV and other small text outputs).
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

/// True for names this project uses for temporaries (".name.tmp.PID").
[[nodiscard]] bool is_temporary_name(const std::string& file_name);

}  // namespace graintrace::io
