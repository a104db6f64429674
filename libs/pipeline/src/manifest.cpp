// Reading and validating a manifest (see manifest.hpp and docs/manifest.md).
#include "graintrace/pipeline/manifest.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include "graintrace/core/error.hpp"
#include "graintrace/pipeline/diagnostics.hpp"

namespace graintrace::pipeline {

const StageDef* Manifest::find(const std::string& name) const {
  const auto index = index_of(name);
  return index ? &stages[*index] : nullptr;
}

std::optional<std::size_t> Manifest::index_of(const std::string& name) const {
  for (std::size_t k = 0; k < stages.size(); ++k)
    if (stages[k].name == name) return k;
  return std::nullopt;
}

namespace {

const std::vector<std::string> k_top_keys = {"pipeline", "run_dir", "stages", "variants"};
const std::vector<std::string> k_stage_keys = {"program", "inputs", "outputs", "params", "sweep", "slurm"};
/// sbatch options the slurm executor sets itself, which a stage's `slurm:` may not give.
const std::vector<std::string> k_driver_sbatch_options = {"array", "chdir", "dependency", "error", "job-name",
                                                          "kill-on-invalid-dep", "output", "parsable", "wrap"};
/// Files the driver writes into every stage folder; outputs may not take these names.
const std::vector<std::string> k_reserved_names = {"params.yaml", "stage.log"};

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::string kind_of(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

bool is_stage_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
           return std::isalnum(c) || c == '_' || c == '-' || c == '.';
         });
}

/// "file:line:column: " for a byte offset in the raw text (1-based, like yaml_where).
std::string where_offset(const std::string& file, const std::string& text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t k = 0; k < offset; ++k) {
    if (text[k] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

/// Checks one manifest's structure, collecting every error.
class Checker {
 public:
  Checker(std::string file, Diagnostics& diagnostics) : file_(std::move(file)), diag_(diagnostics) {}

  /// Keys of `map` are scalars, unique and among `allowed`; `path` names `map` ("" at top).
  void check_keys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& allowed) {
    std::set<std::string> seen;
    for (const auto& item : map) {
      if (!item.first.IsScalar()) {
        error(item.first, path, "keys must be names, found " + kind_of(item.first));
        continue;
      }
      const std::string key = item.first.Scalar();
      const std::string key_path = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second) error(item.first, key_path, "duplicate key");
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        error(item.first, key_path, "unknown key (expected one of: " + join(allowed) + ")");
    }
  }

  /// The scalar text of `node`, or an error naming `path` and `expected`.
  std::optional<std::string> scalar(const YAML::Node& node, const std::string& path, const std::string& expected) {
    if (node.IsScalar() && !node.Scalar().empty()) return node.Scalar();
    error(node, path, "expected " + expected + ", found " + kind_of(node));
    return std::nullopt;
  }

  /// The scalars of list `node`, or errors naming `path`.
  std::vector<std::pair<std::string, YAML::Node>> scalar_list(const YAML::Node& node, const std::string& path,
                                                               const std::string& expected) {
    std::vector<std::pair<std::string, YAML::Node>> items;
    if (!node.IsSequence()) {
      error(node, path, "expected a list of " + expected + ", found " + kind_of(node));
      return items;
    }
    for (const auto& item : node)
      if (auto text = scalar(item, path, expected)) items.emplace_back(*text, item);
    return items;
  }

  void error(const YAML::Node& node, const std::string& path, const std::string& message) {
    diag_.add(file_, node, path, message);
  }

 private:
  std::string file_;
  Diagnostics& diag_;
};

StageDef read_stage(Checker& check, const YAML::Node& key, const YAML::Node& body,
                    const std::filesystem::path& manifest_dir) {
  StageDef stage;
  stage.name = key.IsScalar() ? key.Scalar() : "";
  stage.name_node = key;
  const std::string path = "stages." + stage.name;
  if (!is_stage_name(stage.name))
    check.error(key, path, "stage names may use only letters, digits, '_', '-' and '.'");
  if (!body.IsMap()) {
    check.error(body, path, "expected a mapping with keys " + join(k_stage_keys) + ", found " + kind_of(body));
    return stage;
  }
  check.check_keys(body, path, k_stage_keys);

  if (const auto program = body["program"]) {
    stage.program_node = program;
    if (auto text = check.scalar(program, path + ".program", "a program name")) stage.program = *text;
  } else {
    check.error(key, path, "missing key 'program'");
  }

  if (const auto outputs = body["outputs"]) {
    std::set<std::string> seen;
    for (const auto& [name, node] : check.scalar_list(outputs, path + ".outputs", "file names")) {
      if (name.find('/') != std::string::npos || name.front() == '.')
        check.error(node, path + ".outputs", "'" + name + "': expected a plain file name (no '/', not starting with '.')");
      else if (std::find(k_reserved_names.begin(), k_reserved_names.end(), name) != k_reserved_names.end())
        check.error(node, path + ".outputs", "'" + name + "' is reserved for the driver (" + join(k_reserved_names) + ")");
      else if (!seen.insert(name).second)
        check.error(node, path + ".outputs", "'" + name + "' is listed twice");
      stage.outputs.push_back(name);
    }
    if (outputs.IsSequence() && outputs.size() == 0) check.error(outputs, path + ".outputs", "expected at least one output");
  } else {
    check.error(key, path, "missing key 'outputs'");
  }

  if (const auto inputs = body["inputs"]) {
    for (const auto& [text, node] : check.scalar_list(inputs, path + ".inputs", "stage names or file:PATH")) {
      InputRef ref{text, node, "", "", {}};
      if (text.rfind("file:", 0) == 0) {
        const std::filesystem::path file = text.substr(5);
        ref.file = file.is_absolute() ? file : (manifest_dir / file).lexically_normal();
        if (file.empty())
          check.error(node, path + ".inputs", "'file:' needs a path");
        else if (!std::filesystem::is_regular_file(ref.file))
          check.error(node, path + ".inputs", "file '" + ref.file.string() + "' does not exist");
      } else {
        const auto slash = text.find('/');
        ref.stage = text.substr(0, slash);
        if (slash != std::string::npos) ref.output = text.substr(slash + 1);
        constexpr std::string_view every = "[*]";
        if (ref.stage.size() > every.size() && ref.stage.compare(ref.stage.size() - every.size(), every.size(), every) == 0) {
          ref.stage.resize(ref.stage.size() - every.size());
          ref.every_branch = true;
        }
      }
      stage.inputs.push_back(std::move(ref));
    }
  }

  const YAML::Node params = body["params"];
  if (params) {
    stage.params = params;
    if (!params.IsMap()) check.error(params, path + ".params", "expected a mapping of key: value, found " + kind_of(params));
    else check.check_keys(params, path + ".params", {});
  }

  if (const auto sweep = body["sweep"]) {
    stage.sweep = sweep;
    if (!sweep.IsMap()) {
      check.error(sweep, path + ".sweep", "expected a mapping of key: [values], found " + kind_of(sweep));
    } else {
      check.check_keys(sweep, path + ".sweep", {});
      for (const auto& item : sweep) {
        const std::string key_path = path + ".sweep." + (item.first.IsScalar() ? item.first.Scalar() : "?");
        if (!item.second.IsSequence() || item.second.size() == 0)
          check.error(item.second, key_path, "expected a non-empty list of values, found " + kind_of(item.second));
        if (params && params.IsMap() && item.first.IsScalar() && params[item.first.Scalar()])
          check.error(item.first, key_path, "is also given under params; give it in one place");
      }
    }
  }
  if (const auto slurm = body["slurm"]) {
    // sbatch long options for this stage's jobs: `cpus-per-task: 4` -> --cpus-per-task=4,
    // `exclusive: true` -> --exclusive. sbatch itself judges the values when it submits.
    if (!slurm.IsMap()) {
      check.error(slurm, path + ".slurm", "expected a mapping of sbatch option: value, found " + kind_of(slurm));
    } else {
      check.check_keys(slurm, path + ".slurm", {});
      for (const auto& item : slurm) {
        if (!item.first.IsScalar()) continue;
        const std::string option = item.first.Scalar();
        const std::string key_path = path + ".slurm." + option;
        const bool name_ok = !option.empty() && std::islower(static_cast<unsigned char>(option.front())) &&
                             option.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") == std::string::npos;
        if (!name_ok) {
          check.error(item.first, key_path, "expected an sbatch long option name (e.g. cpus-per-task, time, partition)");
        } else if (std::find(k_driver_sbatch_options.begin(), k_driver_sbatch_options.end(), option) !=
                   k_driver_sbatch_options.end()) {
          check.error(item.first, key_path, "is set by gt-run itself (" + join(k_driver_sbatch_options) + ")");
        } else if (!item.second.IsScalar() || item.second.Scalar().empty() ||
                   item.second.Scalar().find('\n') != std::string::npos) {
          check.error(item.second, key_path, "expected a single value (or true for a flag), found " + kind_of(item.second));
        } else if (item.second.Tag() != "!" && item.second.Scalar() == "true") {
          stage.sbatch_options.push_back("--" + option);
        } else {
          stage.sbatch_options.push_back("--" + option + "=" + item.second.Scalar());
        }
      }
    }
  }
  return stage;
}

/// Resolves "stage" to "stage/<first output>" and checks every reference.
void check_references(Manifest& manifest, Checker& check) {
  std::vector<std::string> names;
  for (const auto& stage : manifest.stages) names.push_back(stage.name);
  for (auto& stage : manifest.stages) {
    for (auto& ref : stage.inputs) {
      if (ref.stage.empty()) continue;
      const std::string path = "stages." + stage.name + ".inputs";
      const StageDef* producer = manifest.find(ref.stage);
      if (producer == nullptr) {
        check.error(ref.node, path, "unknown stage '" + ref.stage + "' (stages: " + join(names) + ")");
        continue;
      }
      if (producer->outputs.empty()) continue;  // already reported
      if (ref.output.empty()) ref.output = producer->outputs.front();
      if (std::find(producer->outputs.begin(), producer->outputs.end(), ref.output) == producer->outputs.end())
        check.error(ref.node, path, "stage '" + ref.stage + "' has no output '" + ref.output + "' (its outputs: " +
                                        join(producer->outputs) + ")");
    }
  }
}

/// Reads `variants:`: a list of mappings "stage.key: [values]" naming existing stages, none
/// of whose keys the stage also sweeps.
void read_variants(Manifest& manifest, Checker& check, const YAML::Node& node) {
  if (!node.IsSequence() || node.size() == 0) {
    check.error(node, "variants", "expected a non-empty list of mappings {stage.key: [values]}, found " + kind_of(node));
    return;
  }
  for (std::size_t k = 0; k < node.size(); ++k) {
    const YAML::Node entry = node[k];
    const std::string path = "variants[" + std::to_string(k) + "]";
    if (!entry.IsMap() || entry.size() == 0) {
      check.error(entry, path, "expected a non-empty mapping {stage.key: [values]}, found " + kind_of(entry));
      continue;
    }
    check.check_keys(entry, path, {});
    VariantGroup group{entry, {}};
    for (const auto& item : entry) {
      if (!item.first.IsScalar()) continue;
      const std::string name = item.first.Scalar();
      const std::string key_path = path + "." + name;
      const auto dot = name.find('.');
      const std::string stage = dot == std::string::npos ? "" : name.substr(0, dot);
      const StageDef* def = manifest.find(stage);
      if (dot == std::string::npos || dot + 1 == name.size()) {
        check.error(item.first, key_path, "expected stage.key (the stage and its parameter)");
        continue;
      }
      if (def == nullptr) {
        std::vector<std::string> names;
        for (const auto& s : manifest.stages) names.push_back(s.name);
        check.error(item.first, key_path, "unknown stage '" + stage + "' (stages: " + join(names) + ")");
        continue;
      }
      const std::string key = name.substr(dot + 1);
      if (!item.second.IsSequence() || item.second.size() == 0) {
        check.error(item.second, key_path, "expected a non-empty list of values, found " + kind_of(item.second));
        continue;
      }
      if (def->sweep.IsMap() && def->sweep[key])
        check.error(item.first, key_path, "is also swept by stage " + stage + "; vary it in one place");
      group.keys.push_back({stage, key, item.first, item.second});
    }
    manifest.variants.push_back(std::move(group));
  }
}

/// Orders stages so producers come first; reports a cycle at the input that closes it.
void sort_stages(Manifest& manifest, Checker& check) {
  const std::size_t count = manifest.stages.size();
  enum class Mark { none, active, done };
  std::vector<Mark> marks(count, Mark::none);
  std::vector<std::size_t> order, stack;
  bool cyclic = false;
  std::function<void(std::size_t)> visit = [&](std::size_t k) {
    marks[k] = Mark::active;
    stack.push_back(k);
    for (const auto& ref : manifest.stages[k].inputs) {
      const auto producer = manifest.index_of(ref.stage);
      if (!producer || cyclic) continue;
      if (marks[*producer] == Mark::active) {
        std::string cycle;
        const auto from = std::find(stack.begin(), stack.end(), *producer);
        for (auto it = from; it != stack.end(); ++it) cycle += manifest.stages[*it].name + " -> ";
        check.error(ref.node, "stages." + manifest.stages[k].name + ".inputs",
                    "cycle: " + cycle + manifest.stages[*producer].name);
        cyclic = true;
      } else if (marks[*producer] == Mark::none) {
        visit(*producer);
      }
    }
    stack.pop_back();
    marks[k] = Mark::done;
    order.push_back(k);
  };
  for (std::size_t k = 0; k < count && !cyclic; ++k)
    if (marks[k] == Mark::none) visit(k);
  if (cyclic) return;
  std::vector<StageDef> sorted;
  for (const auto k : order) sorted.push_back(std::move(manifest.stages[k]));
  manifest.stages = std::move(sorted);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw bad_input(path + ": manifest cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Manifest load_manifest(const std::string& path) {
  const std::string text = read_text(path);
  const auto binary = std::find_if(text.begin(), text.end(), [](unsigned char c) {
    return c < 0x20 && c != '\n' && c != '\r' && c != '\t';
  });
  if (binary != text.end())
    throw bad_input(where_offset(path, text, static_cast<std::size_t>(binary - text.begin())) +
                    ": manifest is binary (control byte " + std::to_string(static_cast<unsigned char>(*binary)) +
                    "), expected YAML text");
  YAML::Node loaded;
  try {
    loaded = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw bad_input(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                    ": malformed YAML: " + e.msg);
  }
  const YAML::Node& root = loaded;
  if (!root.IsDefined() || root.IsNull())
    throw bad_input(path + ":1:1: manifest is empty, expected a mapping with keys " + join(k_top_keys));

  Diagnostics diagnostics;
  Checker check(path, diagnostics);
  if (!root.IsMap()) {
    check.error(root, "", "expected a mapping with keys " + join(k_top_keys) + ", found " + kind_of(root));
    diagnostics.throw_if_any();
  }
  check.check_keys(root, "", k_top_keys);

  Manifest manifest;
  manifest.source = path;
  if (const auto name = root["pipeline"]) {
    if (auto value = check.scalar(name, "pipeline", "a pipeline name")) manifest.pipeline = *value;
  } else {
    check.error(root, "", "missing key 'pipeline'");
  }
  if (const auto run_dir = root["run_dir"]) {
    if (auto value = check.scalar(run_dir, "run_dir", "a folder path")) {
      manifest.run_dir = *value;
      // Like outputs and stage names, a relative run folder stays inside the manifest's tree;
      // writing elsewhere takes an explicit absolute path.
      const std::filesystem::path folder(*value);
      if (!folder.is_absolute())
        for (const auto& part : folder)
          if (part == "..") {
            check.error(run_dir, "run_dir", "'" + *value + "' leaves the manifest's tree ('..'); give an absolute path "
                                            "to run elsewhere");
            break;
          }
    }
  } else {
    manifest.run_dir = std::filesystem::path("runs") / manifest.pipeline;
  }
  const auto stages = root["stages"];
  if (!stages) {
    check.error(root, "", "missing key 'stages'");
  } else if (!stages.IsMap() || stages.size() == 0) {
    check.error(stages, "stages", "expected a mapping of stage name: {program, inputs, outputs, ...}, found " +
                                      kind_of(stages));
  } else {
    check.check_keys(stages, "stages", {});
    const auto manifest_dir = std::filesystem::path(path).parent_path();
    for (const auto& item : stages) manifest.stages.push_back(read_stage(check, item.first, item.second, manifest_dir));
  }
  diagnostics.throw_if_any();
  if (const auto variants = root["variants"]) read_variants(manifest, check, variants);
  check_references(manifest, check);
  diagnostics.throw_if_any();
  sort_stages(manifest, check);
  diagnostics.throw_if_any();
  return manifest;
}

}  // namespace graintrace::pipeline
