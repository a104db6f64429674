#include "graintrace/io/atomic.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "graintrace/core/error.hpp"

namespace graintrace::io {

namespace {
void fsync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) throw io_failure(path.string() + ": cannot open to flush");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw io_failure(path.string() + ": fsync failed");
}
}  // namespace

AtomicOutput::AtomicOutput(std::filesystem::path final_path) : final_path_(std::move(final_path)) {
  if (final_path_.filename().empty()) throw bad_input(final_path_.string() + ": output is not a file name");
  const auto folder = final_path_.has_parent_path() ? final_path_.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (!std::filesystem::is_directory(folder)) throw io_failure(folder.string() + ": cannot create output folder");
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
  if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0)
    throw io_failure(final_path_.string() + ": rename from " + temp_path_.string() + " failed");
  committed_ = true;
  fsync_path(final_path_.has_parent_path() ? final_path_.parent_path() : ".", O_RDONLY | O_DIRECTORY);
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicOutput output(path);
  {
    std::ofstream out(output.temp_path(), std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw io_failure(output.temp_path().string() + ": write failed");
  }
  output.commit();
}

bool is_temporary_name(const std::string& file_name) {
  return !file_name.empty() && file_name.front() == '.' && file_name.find(".tmp.") != std::string::npos;
}

}  // namespace graintrace::io
