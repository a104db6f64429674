#include "graintrace/io/atomic.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "graintrace/core/error.hpp"

namespace graintrace::io {

namespace {
void fsync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) throw io_failure(path.string() + ": cannot open to flush (" + errno_text(errno) + ")");
  const int rc = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (rc != 0) throw io_failure(path.string() + ": fsync failed (" + errno_text(error) + ")");
}

// The PID a temporary's name ends with, or 0.
pid_t temporary_pid(const std::string& name) {
  const auto at = name.rfind(".tmp.");
  if (at == std::string::npos) return 0;
  const std::string digits = name.substr(at + 5);
  if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return 0;
  return static_cast<pid_t>(std::stol(digits));
}
}  // namespace

std::string errno_text(int error) { return std::strerror(error); }

void require_regular_or_absent(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || status.type() == std::filesystem::file_type::not_found) {
    if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec)))
      throw bad_input(path.string() + ": output is a dangling symbolic link; refusing to write through it");
    return;
  }
  if (status.type() != std::filesystem::file_type::regular)
    throw bad_input(path.string() + ": output exists and is not a regular file (" +
                    (status.type() == std::filesystem::file_type::directory ? "a folder" : "a device, pipe or socket") +
                    "); refusing to replace it");
}

std::size_t remove_stale_temporaries(const std::filesystem::path& folder) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (!is_temporary_name(name) || !entry.is_regular_file(ec)) continue;
    const pid_t pid = temporary_pid(name);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // its writer may still run
    if (std::filesystem::remove(entry.path(), ec)) ++removed;
  }
  return removed;
}

AtomicOutput::AtomicOutput(std::filesystem::path final_path) : final_path_(std::move(final_path)) {
  if (final_path_.filename().empty()) throw bad_input(final_path_.string() + ": output is not a file name");
  const auto folder = final_path_.has_parent_path() ? final_path_.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (!std::filesystem::is_directory(folder))
    throw io_failure(folder.string() + ": cannot create output folder (" + ec.message() + ")");
  require_regular_or_absent(final_path_);
  remove_stale_temporaries(folder);
  temp_path_ = folder / ("." + final_path_.filename().string() + ".tmp." + std::to_string(::getpid()));
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_path_, ec);
  }
}

void AtomicOutput::commit() {
  fsync_path(temp_path_, O_RDONLY);
  require_regular_or_absent(final_path_);  // the target may have changed since construction
  if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0)
    throw io_failure(final_path_.string() + ": rename from " + temp_path_.string() + " failed (" + errno_text(errno) + ")");
  committed_ = true;
  fsync_path(final_path_.has_parent_path() ? final_path_.parent_path() : ".", O_RDONLY | O_DIRECTORY);
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicOutput output(path);
  {
    std::ofstream out(output.temp_path(), std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw io_failure(output.temp_path().string() + ": write failed (" + errno_text(errno) + ")");
  }
  output.commit();
}

bool is_temporary_name(const std::string& file_name) {
  return !file_name.empty() && file_name.front() == '.' && file_name.find(".tmp.") != std::string::npos;
}

}  // namespace graintrace::io
