// Running a plan, Make-style. A stage is stale when the lock file has no record of it, its
// fingerprint (program binary, canonical params, input contents) differs from the record,
// or an output is missing or differs from the hash recorded when it was written; a stage
// downstream of one that will run waits for it and is judged again once its inputs exist,
// so an upstream rerun that reproduces the same bytes reruns nothing below it. Ready stages
// run up to N at a time as child processes; a failure stops new starts; SIGINT/SIGTERM are
// forwarded to the children and the lock file is only ever replaced whole. With the slurm
// executor every stale stage is submitted at once as a batch job depending on its inputs'
// jobs; the driver waits, records each completed job in the lock file as the local executor
// does, and cancels the jobs on SIGINT/SIGTERM (docs/cluster.md).
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "graintrace/pipeline/plan.hpp"

namespace graintrace::pipeline {

/// What to run and how.
struct RunOptions {
  std::vector<std::string> only;   ///< run just these stages (a stage name covers all its branches)
  std::vector<std::string> until;  ///< these stages and everything upstream of them
  bool force = false;              ///< rerun the selected stages even when up to date
  bool dry_run = false;            ///< print what would run, with command lines; run nothing
  bool explain = false;            ///< print for every stage why it would run or that it is up to date; run nothing
  int jobs = 1;                    ///< most stages running at once
  /// "local" (child processes) or "slurm" (one batch job per stale stage, docs/cluster.md).
  std::string executor = "local";
  std::vector<std::string> sbatch_args;  ///< slurm: extra sbatch arguments for every job
  int poll_ms = 5000;                    ///< slurm: time between squeue polls
};

/// Which stages the options select (all when neither --only nor --until is given);
/// throws bad_input for a name that matches no stage.
[[nodiscard]] std::vector<bool> select_stages(const Plan& plan, const RunOptions& options);

/// Runs (or, with dry_run / explain, describes) the plan, printing progress and a summary
/// to `out` and failures to `err`; returns the driver's exit code.
[[nodiscard]] int run_plan(const Plan& plan, const RunOptions& options, std::ostream& out, std::ostream& err);

/// `gt-run --status`: for every stage, up to date or why it would run, which SLURM job made
/// it, and the jobs the last slurm run submitted with their state now (squeue, when it
/// answers) or as last recorded. Takes no lock: it may run beside a working driver.
[[nodiscard]] int show_status(const Plan& plan, std::ostream& out);

}  // namespace graintrace::pipeline
