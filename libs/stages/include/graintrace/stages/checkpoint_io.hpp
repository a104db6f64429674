// Checkpoint files of long stages (data_schema/checkpoint.yaml): the kernel's exact image plus
// the stage's records so far, written atomically next to the output, read back on resume.
#pragma once
#include <graintrace/core/app.hpp>
#include <graintrace/dem/checkpoint.hpp>
#include <graintrace/dem/simulation.hpp>
#include <graintrace/io/h5.hpp>

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace graintrace::stages {

/// Where the checkpoint of `output` lives.
[[nodiscard]] std::filesystem::path checkpoint_path(const std::filesystem::path& output);
/// What must match for a checkpoint to be resumed: program version, parameters, input hashes.
[[nodiscard]] std::string resume_key(const Provenance& provenance);

/// Writes a checkpoint atomically; `write_records` fills /records. `wall_seconds` and
/// `cpu_seconds` are the stage's totals so far (/provenance/run), which a resumed run adds to.
void write_checkpoint(const std::filesystem::path& path, const dem::KernelImage& image, const std::string& key,
                      std::int64_t next_snapshot, const Provenance& provenance, double wall_seconds, double cpu_seconds,
                      const std::function<void(const io::Group&)>& write_records);

/// A checkpoint read back.
struct Checkpoint {
  dem::KernelImage image;
  std::int64_t next_snapshot = 0;
  std::int64_t step = 0;
  double wall_seconds = 0;  ///< the stage's wall time up to the checkpoint, over every run
  double cpu_seconds = 0;   ///< and its CPU time (0 in checkpoints of writers before it)
};
/// Reads the checkpoint at `path` when it exists and its key matches `key` (otherwise nullopt,
/// with a log line saying why); `read_records` reads /records.
[[nodiscard]] std::optional<Checkpoint> read_checkpoint(const std::filesystem::path& path, const std::string& key,
                                                        const std::function<void(const io::Group&)>& read_records);

/// What a long stage does with checkpoints: resume from a matching one, write one when
/// `minutes` of wall time have passed, remove it once the output is complete.
/// With checkpoints on, SIGINT and SIGTERM (Ctrl-C, gt-run's stop, SLURM's scancel or time
/// limit) do not kill the stage: the next checkpoint point writes a checkpoint and the stage
/// exits with 128 + the signal (130, 143), so running the same command again resumes where it
/// stopped. A signal during the final output write lets that write finish.
class Checkpointer {
 public:
  /// Checkpoints of `output` every `minutes` (0: none, and the signals keep their default
  /// action; negative: bad_input); `started` is when the stage started, for its cost.
  Checkpointer(const std::filesystem::path& output, const Provenance& provenance, double minutes,
               std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now());
  /// Restores `simulation` and, through `read_records`, the stage's records from a checkpoint
  /// of this very run; returns its next_snapshot counter, or nullopt when there is none.
  [[nodiscard]] std::optional<std::int64_t> resume(dem::Simulation& simulation,
                                                   const std::function<void(const io::Group&)>& read_records);
  /// Whether the interval has passed since the last checkpoint (or the start), or a stop
  /// signal has arrived.
  [[nodiscard]] bool due() const;
  /// Writes a checkpoint now; after a stop signal, then throws the Error that exits with
  /// 128 + the signal, naming the checkpoint.
  void write(const dem::Simulation& simulation, std::int64_t next_snapshot,
             const std::function<void(const io::Group&)>& write_records);
  /// Removes the checkpoint file, if any.
  void remove() const;
  /// The stage's wall and CPU seconds so far over every run of it: this run's plus those
  /// recorded in the checkpoint it resumed from (for /provenance/run of the output).
  [[nodiscard]] double wall_seconds() const;
  [[nodiscard]] double cpu_seconds() const;

 private:
  std::filesystem::path path_;
  const Provenance& provenance_;
  std::string key_;
  double minutes_;
  std::chrono::steady_clock::time_point last_;
  std::chrono::steady_clock::time_point started_;
  double prior_wall_ = 0, prior_cpu_ = 0;  ///< cost of the runs before this one (from the checkpoint)
};

}  // namespace graintrace::stages
