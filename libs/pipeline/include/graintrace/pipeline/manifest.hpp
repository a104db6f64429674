// The manifest: a YAML file naming a pipeline's stages, each with its program, inputs,
// outputs, parameters and sweeps (format in docs/manifest.md). load_manifest checks
// everything that needs no program: YAML syntax, empty or binary files, unknown keys, value
// types, references to unknown stages or outputs, and cycles. Parameters are checked
// against each program's declared table later, in make_plan.
#pragma once
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace graintrace::pipeline {

/// One entry of a stage's `inputs:` list.
struct InputRef {
  std::string text;             ///< as written: "pack", "pack/packing.h5" or "file:PATH"
  YAML::Node node;              ///< where it is written, for error messages
  std::string stage;            ///< producing stage ("" for a file outside the run)
  std::string output;           ///< the producing stage's output file name
  std::filesystem::path file;   ///< outside file, relative to the manifest's folder resolved
  bool every_branch = false;    ///< "STAGE[*]" or "STAGE[*]/FILE": the output of each of its branches
};

/// One stage as written in the manifest.
struct StageDef {
  std::string name;                  ///< key under `stages:`
  YAML::Node name_node;              ///< the key node
  std::string program;               ///< program name (or path, relative to the manifest)
  YAML::Node program_node;           ///< the `program:` value node
  std::vector<InputRef> inputs;      ///< in the order given; passed as -i in that order
  std::vector<std::string> outputs;  ///< file names inside the stage's folder
  YAML::Node params;                 ///< `params:` mapping (undefined when absent)
  YAML::Node sweep;                  ///< `sweep:` mapping of key -> list (undefined when absent)
  std::vector<std::string> sbatch_options;  ///< from `slurm:`, as sbatch arguments ("--time=1:00:00")
};

/// One key of a `variants:` entry: "stage.key: [values]".
struct VariantKey {
  std::string stage;  ///< the stage whose parameter it sets
  std::string key;    ///< the parameter
  YAML::Node key_node;
  YAML::Node values;  ///< non-empty list
};

/// One entry of `variants:`: its keys' values are combined (cartesian product); each
/// combination is one variant of the whole pipeline, which overrides the stages' params.
struct VariantGroup {
  YAML::Node node;
  std::vector<VariantKey> keys;
};

/// A validated manifest.
struct Manifest {
  std::string source;             ///< manifest path as given, used in every message
  std::string pipeline;           ///< pipeline name
  std::filesystem::path run_dir;  ///< run folder, relative to the working directory
  std::vector<StageDef> stages;   ///< topological order: producers before consumers
  std::vector<VariantGroup> variants;  ///< `variants:`, in order (empty when absent)

  /// The stage called `name`, or nullptr.
  [[nodiscard]] const StageDef* find(const std::string& name) const;
  /// Position of stage `name` in `stages`.
  [[nodiscard]] std::optional<std::size_t> index_of(const std::string& name) const;
};

/// Reads and validates a manifest; throws bad_input with one line per error.
[[nodiscard]] Manifest load_manifest(const std::string& path);

}  // namespace graintrace::pipeline
