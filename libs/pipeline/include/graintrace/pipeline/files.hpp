// Files the driver writes and reads (atomically, through io::write_text_atomically): removal
// of temporaries a killed stage left behind,
// and the content-hash cache that spares re-hashing files whose size and mtime are unchanged.
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace graintrace::pipeline {

/// Removes the temporaries an atomic write left behind (io::is_temporary_name) directly
/// inside `folder`; returns how many.
std::size_t remove_temporaries(const std::filesystem::path& folder);

/// SHA-256 of files, cached by (absolute path, size, mtime in ns) in a text file.
class HashCache {
 public:
  /// A cache kept in `file` (read now when it exists; unreadable lines are dropped).
  explicit HashCache(std::filesystem::path file);
  /// SHA-256 of `path`'s content, or nullopt when it is not a readable regular file.
  [[nodiscard]] std::optional<std::string> hash(const std::filesystem::path& path);
  /// Writes the cache back atomically.
  void save() const;

 private:
  /// What a hash was taken of.
  struct Entry {
    std::uint64_t size = 0;      ///< bytes
    std::int64_t mtime_ns = 0;   ///< modification time, ns since the epoch
    std::string sha256;          ///< content hash, hex
  };
  std::filesystem::path file_;
  std::map<std::string, Entry> entries_;
};

}  // namespace graintrace::pipeline
