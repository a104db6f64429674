// Atomic writes, temporaries and the hash cache (see files.hpp).
#include "graintrace/pipeline/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>

#include "graintrace/core/error.hpp"
#include "graintrace/core/sha256.hpp"
#include "graintrace/io/atomic.hpp"

namespace graintrace::pipeline {

namespace {


/// A file whose mtime is this close to now may still change within the same clock tick,
/// so its hash is not cached (the "racy timestamp" problem).
constexpr std::int64_t k_racy_window_ns = 2'000'000'000;

}  // namespace

std::size_t remove_temporaries(const std::filesystem::path& folder) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
    if (entry.is_regular_file() && io::is_temporary_name(entry.path().filename().string()))
      removed += std::filesystem::remove(entry.path(), ec) ? 1 : 0;
  return removed;
}

HashCache::HashCache(std::filesystem::path file) : file_(std::move(file)) {
  std::ifstream in(file_);
  std::string line;
  while (std::getline(in, line)) {
    // One entry per line: "<sha256> <size> <mtime_ns> <absolute path>".
    std::istringstream fields(line);
    Entry entry;
    std::string path;
    if (!(fields >> entry.sha256 >> entry.size >> entry.mtime_ns) || entry.sha256.size() != 64) continue;
    std::getline(fields >> std::ws, path);
    if (!path.empty()) entries_[path] = entry;
  }
}

std::optional<std::string> HashCache::hash(const std::filesystem::path& path) {
  struct stat info {};
  if (stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) return std::nullopt;
  const auto key = std::filesystem::absolute(path).lexically_normal().string();
  const auto size = static_cast<std::uint64_t>(info.st_size);
  const std::int64_t mtime_ns = static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1'000'000'000 + info.st_mtim.tv_nsec;
  const auto found = entries_.find(key);
  if (found != entries_.end() && found->second.size == size && found->second.mtime_ns == mtime_ns)
    return found->second.sha256;
  std::string sha;
  try {
    sha = sha256_file(path);
  } catch (const Error&) {
    return std::nullopt;
  }
  const std::int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::system_clock::now().time_since_epoch()).count();
  if (mtime_ns < now_ns - k_racy_window_ns)
    entries_[key] = {size, mtime_ns, sha};
  else
    entries_.erase(key);
  return sha;
}

void HashCache::save() const {
  std::string text;
  for (const auto& [path, entry] : entries_)
    text += entry.sha256 + " " + std::to_string(entry.size) + " " + std::to_string(entry.mtime_ns) + " " + path + "\n";
  io::write_text_atomically(file_, text);
}

}  // namespace graintrace::pipeline
