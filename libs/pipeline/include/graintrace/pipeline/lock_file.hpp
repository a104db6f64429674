// The run folder's memory of what ran: the lock file (<run_dir>/gt-run.lock, YAML) holds,
// per stage, its fingerprint, the hashes it was made from and the hashes of the outputs it
// wrote; it is rewritten atomically after every stage that completes. RunDirLock is the
// flock that keeps a second driver out of a run folder while one is working in it.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace graintrace::pipeline {

/// A file and the SHA-256 of its content.
struct FileRecord {
  std::string path;    ///< as the driver names it (relative to the working directory)
  std::string sha256;  ///< content hash, hex
};

/// What one completed stage was made from and what it produced.
struct StageRecord {
  std::string fingerprint;          ///< SHA-256 over program, params and input hashes
  std::string program;              ///< program path
  std::string program_sha256;       ///< content hash of the program binary
  std::string params_sha256;        ///< hash of the canonical params text
  std::vector<FileRecord> inputs;   ///< inputs in -i order
  std::vector<FileRecord> outputs;  ///< outputs in -o order
  /// Every other file the stage wrote into its folder (side files: triax.xdmf.h5, report
  /// figures), tracked like outputs: one missing or changed makes the stage stale.
  std::vector<FileRecord> side_outputs;
  /// The SLURM job that ran it ("1234", or "1234_5" for a task of a job array) under
  /// `gt-run --executor slurm`; "" when it ran locally.
  std::string job;
};

/// The lock file of a run folder.
class LockFile {
 public:
  /// Reads `path`; a missing file is an empty lock. Throws bad_input when it is malformed.
  [[nodiscard]] static LockFile load(const std::filesystem::path& path);
  /// The record of stage `name`, or nullptr.
  [[nodiscard]] const StageRecord* find(const std::string& name) const;
  /// Sets the record of stage `name`.
  void set(const std::string& name, StageRecord record);
  /// Rewrites the file atomically.
  void save() const;

 private:
  std::filesystem::path path_;
  std::map<std::string, StageRecord> records_;
};

/// An exclusive flock on <run_dir>/.gt-run.flock, held while the object lives.
class RunDirLock {
 public:
  /// Takes the lock; throws bad_input naming the run folder when another driver holds it.
  explicit RunDirLock(const std::filesystem::path& run_dir);
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace graintrace::pipeline
