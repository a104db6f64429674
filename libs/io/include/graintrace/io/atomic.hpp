// Atomic outputs: a file is written under a temporary name in its final folder, flushed to
// disk and renamed over the final name only when complete. A killed or failed stage leaves
// at most a hidden temporary (".name.tmp.PID"), never a file that looks finished, and never
// touches the previous output. An output that exists and is not a regular file (a device, a
// folder, a socket) is refused, never replaced. Temporaries that killed runs left in the folder
// (".name.tmp.PID" whose process is gone) are removed when the next output there is prepared.
#pragma once
#include <filesystem>

namespace graintrace::io {

class AtomicOutput {
 public:
  /// Prepares a temporary beside `final_path`, creating the folder if needed; throws bad_input
  /// when `final_path` exists and is not a regular file.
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

/// Removes the temporaries in `folder` whose writing process no longer runs; returns how many.
std::size_t remove_stale_temporaries(const std::filesystem::path& folder);

/// Throws bad_input when `path` exists and is not a regular file (or a link to one).
void require_regular_or_absent(const std::filesystem::path& path);

/// The system's text for the error `errno` holds now, or for `error` ("No space left on device").
[[nodiscard]] std::string errno_text(int error);

}  // namespace graintrace::io
