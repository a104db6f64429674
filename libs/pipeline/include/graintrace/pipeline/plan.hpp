// The plan: the manifest's stages made concrete. make_plan finds each program, asks it for
// its declared parameters (`<program> --describe-params`), checks the manifest's params and
// sweeps against them, and expands sweeps into branches: a swept stage becomes one stage per
// combination of values ("compact[friction=0.1]", folder "compact@friction=0.1"), and every
// stage downstream of it is expanded per branch too. `variants:` (one setting at a time about
// the stages' params) add branches the same way, but only to the stages a variant reaches: the
// reference branches come first, and a stage upstream of every varied one is shared. An input
// "STAGE[*]" reads the output of every branch of STAGE, in plan order, without expanding the
// reader. Stages are in topological order.
#pragma once
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graintrace/pipeline/manifest.hpp"

namespace graintrace::pipeline {

/// One input file of a planned stage.
struct PlannedInput {
  std::filesystem::path path;            ///< file passed with -i
  std::string label;                     ///< name in messages: the output's file name, or the outside path
  std::optional<std::size_t> producer;   ///< index of the producing stage in Plan::stages (none for file:)
};

/// One stage to run: a manifest stage, or one branch of a swept one.
struct PlannedStage {
  std::string name;                           ///< "compact" or "compact[friction=0.1]"
  std::string stage;                          ///< the manifest stage it comes from
  std::filesystem::path folder;               ///< <run_dir>/<stage> or <run_dir>/<stage>@<branch>
  std::filesystem::path program;              ///< resolved program path
  std::string params_yaml;                    ///< canonical resolved params (every default written out)
  std::vector<PlannedInput> inputs;           ///< -i files, in order
  std::vector<std::filesystem::path> outputs; ///< -o files, in order, inside `folder`
  std::vector<std::size_t> upstream;          ///< producing stages, each once
  std::vector<std::string> sbatch_options;    ///< the stage's `slurm:` options, as sbatch arguments
  std::size_t branch = 0;                     ///< index among the branches of its manifest stage (0 if unswept)

  [[nodiscard]] std::filesystem::path params_file() const { return folder / "params.yaml"; }
  [[nodiscard]] std::filesystem::path log_file() const { return folder / "stage.log"; }
  /// The stage's command line for a given fingerprint (DESIGN.md §7, docs/manifest.md); an
  /// empty fingerprint leaves --fingerprint out (the Makefile's recipes, docs/make.md).
  [[nodiscard]] std::vector<std::string> argv(const std::string& fingerprint) const;
};

/// Every stage of a pipeline, producers first.
struct Plan {
  std::string pipeline;               ///< pipeline name
  std::filesystem::path run_dir;      ///< run folder
  std::vector<PlannedStage> stages;   ///< topological order
};

/// Builds the plan; programs are looked up in `program_dir`, then on PATH. Throws bad_input
/// with one line per error (file:line:column and key from the manifest).
[[nodiscard]] Plan make_plan(const Manifest& manifest, const std::filesystem::path& run_dir,
                             const std::filesystem::path& program_dir);

}  // namespace graintrace::pipeline
