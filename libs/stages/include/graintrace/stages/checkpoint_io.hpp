// Checkpoint files of long stages (data_schema/checkpoint.yaml): the kernel's exact image plus
// the stage's records so far, written atomically next to the output, read back on resume.
#pragma once
#include <graintrace/core/app.hpp>
#include <graintrace/dem/checkpoint.hpp>
#include <graintrace/io/h5.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace graintrace::stages {

/// Where the checkpoint of `output` lives.
[[nodiscard]] std::filesystem::path checkpoint_path(const std::filesystem::path& output);
/// What must match for a checkpoint to be resumed: program version, parameters, input hashes.
[[nodiscard]] std::string resume_key(const Provenance& provenance);

/// Writes a checkpoint atomically; `write_records` fills /records.
void write_checkpoint(const std::filesystem::path& path, const dem::KernelImage& image, const std::string& key,
                      std::int64_t next_snapshot, const Provenance& provenance,
                      const std::function<void(const io::Group&)>& write_records);

/// A checkpoint read back.
struct Checkpoint {
  dem::KernelImage image;
  std::int64_t next_snapshot = 0;
  std::int64_t step = 0;
};
/// Reads the checkpoint at `path` when it exists and its key matches `key` (otherwise nullopt,
/// with a log line saying why); `read_records` reads /records.
[[nodiscard]] std::optional<Checkpoint> read_checkpoint(const std::filesystem::path& path, const std::string& key,
                                                        const std::function<void(const io::Group&)>& read_records);

}  // namespace graintrace::stages
