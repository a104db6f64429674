// What a stage would be made from if it ran now, whether that makes it stale against its
// lock-file record, and the record a completed run leaves. Shared by the local scheduler,
// the slurm executor and the job a SLURM node runs (gt-run --exec-job), so all three judge
// a stage by the same fingerprint and the same rules (docs/manifest.md, "When a stage runs").
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "graintrace/pipeline/files.hpp"
#include "graintrace/pipeline/lock_file.hpp"
#include "graintrace/pipeline/plan.hpp"

namespace graintrace::pipeline {

/// What a stage would be made from if it ran now.
struct Sources {
  std::string program_sha256;                       ///< "" when the program is gone
  std::string params_sha256;                        ///< hash of the canonical params text
  std::vector<std::optional<std::string>> inputs;   ///< content hashes; nullopt for a missing file
  std::string fingerprint;                          ///< "" while an input (or the program) is missing
};

/// Hashes the program, params and inputs of `stage` and, when all exist, its fingerprint.
[[nodiscard]] Sources stage_sources(const PlannedStage& stage, HashCache& cache);

/// Why `stage` must run, given its lock-file `record` (nullptr: none) and `now`; empty when up
/// to date. Inputs whose `pending[i]` is true (their producer will run) are not judged;
/// `upstream` (e.g. "upstream pack will run") is appended before the final fingerprint check.
[[nodiscard]] std::vector<std::string> stale_reasons(const PlannedStage& stage, const StageRecord* record,
                                                     const Sources& now, HashCache& cache, bool force,
                                                     const std::vector<bool>& pending,
                                                     const std::vector<std::string>& upstream);

/// The record of a completed run of `stage` made from `now`: its outputs' hashes and every
/// side file it left in its folder. nullopt, with `missing` set, when an output is missing.
[[nodiscard]] std::optional<StageRecord> completed_record(const PlannedStage& stage, const Sources& now,
                                                          HashCache& cache, std::string& missing);

}  // namespace graintrace::pipeline
