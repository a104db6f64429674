// SLURM for the driver (`gt-run --executor slurm`, docs/cluster.md): the client commands
// (sbatch, squeue, scontrol, scancel, run by fork/exec and their output parsed), the run
// folder's record of submitted jobs (<run_dir>/gt-run.jobs), and the job side: each job runs
// `gt-run --exec-job SPEC`, which judges its stage again against the lock file once its
// inputs exist, writes params.yaml and execs the stage program with its fingerprint, the
// same command line the local executor runs.
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graintrace/pipeline/plan.hpp"

namespace graintrace::pipeline::slurm {

/// The SLURM client programs, found on PATH.
struct Commands {
  std::filesystem::path sbatch, squeue, scontrol, scancel;
};

/// Finds sbatch, squeue, scontrol and scancel on PATH; throws bad_input naming the first
/// one missing.
[[nodiscard]] Commands find_commands();

/// Runs `sbatch --parsable ARGS...`; returns the job id. Throws bad_input carrying sbatch's
/// own error line when it refuses.
[[nodiscard]] std::string submit(const Commands& commands, const std::vector<std::string>& args);

/// A job's (or array task's) state as squeue reports it.
struct JobState {
  std::string state;   ///< PENDING, RUNNING, COMPLETED, FAILED, CANCELLED, TIMEOUT, ...
  std::string reason;  ///< e.g. Dependency, Resources, NonZeroExitCode ("None" when none)
};

/// The states of `ids` (job ids; the tasks of an array are listed one by one as
/// "ARRAYID_TASK"). Jobs SLURM no longer knows are absent. nullopt when squeue fails
/// (`error` then holds its message).
[[nodiscard]] std::optional<std::map<std::string, JobState>> query(const Commands& commands,
                                                                   const std::vector<std::string>& ids,
                                                                   std::string& error);

/// True for the states a job does not leave.
[[nodiscard]] bool is_terminal(const std::string& state);

/// Exit code of a finished job or task (scontrol's ExitCode=CODE:SIGNAL; 128 + SIGNAL when a
/// signal ended it); nullopt when SLURM does not say.
[[nodiscard]] std::optional<int> exit_code(const Commands& commands, const std::string& id);

/// scancel `ids`; with `pending_only`, only those not yet started. Returns scancel's error
/// text ("" on success).
std::string cancel(const Commands& commands, const std::vector<std::string>& ids, bool pending_only);

/// One entry of the run folder's job record.
struct JobEntry {
  std::string job;         ///< "1234" or "1234_5"
  std::string state;       ///< last state seen ("SUBMITTED" before squeue saw it)
  std::string reason;      ///< squeue's reason, or the driver's note
  int exit_code = 0;       ///< once finished
  std::string output;      ///< the job's stdout/stderr file
};

/// <run_dir>/gt-run.jobs: the jobs the last `gt-run --executor slurm` submitted, per stage.
struct JobsFile {
  int driver_pid = 0;                       ///< the driver that submitted them
  std::string submitted;                    ///< when (UTC, ISO 8601)
  std::map<std::string, JobEntry> stages;   ///< stage name -> its job

  /// Reads `path`; a missing file is empty. Throws bad_input when it is malformed.
  [[nodiscard]] static JobsFile load(const std::filesystem::path& path);
  /// Rewrites `path` atomically.
  void save(const std::filesystem::path& path) const;
};

/// Writes the spec a job reads (`gt-run --exec-job SPEC`): the stage as planned, the program
/// hash it was submitted with, and whether it is forced.
void write_job_spec(const std::filesystem::path& spec, const PlannedStage& stage, const std::filesystem::path& run_dir,
                    const std::string& program_sha256, bool force);

/// What a job left in its stage folder (<folder>/.gt-run-job) for the driver: which job it
/// was, the fingerprint it ran with, and whether it ran the program or found the stage up to
/// date.
struct JobMarker {
  std::string job;
  std::string fingerprint;
  bool ran = false;
};
[[nodiscard]] std::filesystem::path marker_path(const PlannedStage& stage);
/// nullopt when the file is missing or unreadable.
[[nodiscard]] std::optional<JobMarker> read_marker(const std::filesystem::path& path);

/// The job side: reads `spec`, judges the stage against the lock file (up to date: exits 0
/// without running it), else writes params.yaml and replaces itself with the stage program.
/// Returns an exit code only when it does not exec (up to date, or a one-line error: 2).
[[nodiscard]] int exec_job(const std::filesystem::path& spec);

}  // namespace graintrace::pipeline::slurm
