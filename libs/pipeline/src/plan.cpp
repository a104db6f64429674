// Programs, parameter checks and sweep expansion (see plan.hpp).
#include "graintrace/pipeline/plan.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <utility>

#include "graintrace/core/error.hpp"
#include "graintrace/core/params.hpp"
#include "graintrace/pipeline/diagnostics.hpp"
#include "graintrace/pipeline/process.hpp"

namespace graintrace::pipeline {

std::vector<std::string> PlannedStage::argv(const std::string& fingerprint) const {
  std::vector<std::string> args{program.string()};
  for (const auto& input : inputs) args.insert(args.end(), {"-i", input.path.string()});
  for (const auto& output : outputs) args.insert(args.end(), {"-o", output.string()});
  args.insert(args.end(), {"--params", params_file().string(), "--log-file", log_file().string()});
  if (!fingerprint.empty()) args.insert(args.end(), {"--fingerprint", fingerprint});
  return args;
}

namespace {

/// One swept or varied parameter's value in one branch.
struct SweepValue {
  std::string key;   ///< parameter name
  std::string text;  ///< value as written, for names
  YAML::Node node;   ///< value node, for params and messages
  bool operator==(const SweepValue& other) const { return key == other.key && text == other.text; }
};
/// Values per manifest stage (index in Manifest::stages).
using Values = std::map<std::size_t, std::vector<SweepValue>>;
/// A branch: the stage sweeps it took, and the part of one variant (`variants:`) that reaches
/// it (the variant's values for the stage and the stages upstream of it; empty: the reference).
struct Binding {
  Values sweeps;
  Values variant;
};

/// A program and the parameters it declares.
struct Program {
  std::filesystem::path path;  ///< resolved executable
  ParamTable table;            ///< from `--describe-params`
};

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::string value_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

/// Keeps folder names portable: anything but letters, digits and ._=,+- becomes '_'.
std::string folder_safe(std::string text) {
  for (auto& c : text)
    if (!std::isalnum(static_cast<unsigned char>(c)) && std::string("._=,+-").find(c) == std::string::npos) c = '_';
  return text;
}

std::optional<Program> describe(const StageDef& stage, const Manifest& manifest, const std::filesystem::path& program_dir,
                                 std::map<std::string, Program>& known, Diagnostics& diag) {
  const std::string key_path = "stages." + stage.name + ".program";
  const auto path = find_program(stage.program, std::filesystem::path(manifest.source).parent_path(), program_dir);
  if (!path) {
    diag.add(manifest.source, stage.program_node, key_path,
             "program '" + stage.program + "' not found" +
                 (stage.program.find('/') != std::string::npos ? " or not executable"
                                                               : " (looked in " + program_dir.string() + " and on PATH)"));
    return std::nullopt;
  }
  const std::string program_path = path->string();
  if (const auto found = known.find(program_path); found != known.end()) return found->second;
  const auto described = run_capture({program_path, "--describe-params"});
  if (described.exit_code != 0) {
    diag.add(manifest.source, stage.program_node, key_path,
             "'" + program_path + " --describe-params' failed with exit code " + std::to_string(described.exit_code) +
                 " (is it a graintrace program?)");
    return std::nullopt;
  }
  try {
    Program program{*path, ParamTable::from_describe_yaml(described.output, path->string() + " --describe-params")};
    known.emplace(path->string(), program);
    return program;
  } catch (const Error& e) {
    diag.add(manifest.source, stage.program_node, key_path, e.what());
    return std::nullopt;
  }
}

/// Checks one parameter value against the program's declaration.
void check_param(const Manifest& manifest, const Program& program, const std::string& key_path, const std::string& name,
                 const YAML::Node& key, const YAML::Node& value, Diagnostics& diag) {
  const ParamSpec* spec = program.table.find(name);
  if (spec == nullptr) {
    std::vector<std::string> names;
    for (const auto& s : program.table.specs()) names.push_back(s.name);
    diag.add(manifest.source, key, key_path + "." + name,
             "unknown parameter of " + program.path.filename().string() + " (its parameters: " + join(names) + ")");
    return;
  }
  try {
    [[maybe_unused]] const auto converted = convert_param(*spec, value, yaml_where(manifest.source, value) + ": " + key_path);
  } catch (const Error& e) {
    diag.add(e.what());
  }
}

void check_params(const Manifest& manifest, const StageDef& stage, const Program& program, Diagnostics& diag) {
  const std::string path = "stages." + stage.name;
  if (stage.params.IsMap())
    for (const auto& item : stage.params)
      check_param(manifest, program, path + ".params", item.first.Scalar(), item.first, item.second, diag);
  if (stage.sweep.IsMap())
    for (const auto& item : stage.sweep)
      for (const auto& value : item.second)
        check_param(manifest, program, path + ".sweep", item.first.Scalar(), item.first, value, diag);
}

/// Every combination of a stage's swept values (one empty combination when it sweeps nothing).
std::vector<std::vector<SweepValue>> combinations(const StageDef& stage) {
  std::vector<std::vector<SweepValue>> combos{{}};
  if (!stage.sweep.IsMap()) return combos;
  for (const auto& item : stage.sweep) {
    std::vector<std::vector<SweepValue>> next;
    for (const auto& combo : combos)
      for (const auto& value : item.second) {
        next.push_back(combo);
        next.back().push_back({item.first.Scalar(), value_text(value), value});
      }
    combos = std::move(next);
  }
  return combos;
}

bool agree(const Values& a, const Values& b) {
  for (const auto& [stage, values] : a)
    if (const auto found = b.find(stage); found != b.end() && found->second != values) return false;
  return true;
}

/// `values` restricted to the stages in `keep`.
Values restrict(const Values& values, const std::set<std::size_t>& keep) {
  Values out;
  for (const auto& [stage, v] : values)
    if (keep.count(stage)) out.emplace(stage, v);
  return out;
}

/// Every combination of `variants:`, the reference (no values) first.
std::vector<Values> variant_list(const Manifest& manifest) {
  std::vector<Values> out{{}};
  for (const auto& group : manifest.variants) {
    std::vector<Values> combos{{}};
    for (const auto& key : group.keys) {
      const std::size_t stage = *manifest.index_of(key.stage);
      std::vector<Values> next;
      for (const auto& combo : combos)
        for (const auto& value : key.values) {
          next.push_back(combo);
          next.back()[stage].push_back({key.key, value_text(value), value});
        }
      combos = std::move(next);
    }
    out.insert(out.end(), combos.begin(), combos.end());
  }
  return out;
}

/// "friction=0.1,seed=2"; a key varied in several stages is written "stage.key".
std::string branch_label(const Binding& binding, const Manifest& manifest, const std::set<std::string>& shared_keys) {
  std::set<std::size_t> stages;
  for (const auto* part : {&binding.sweeps, &binding.variant})
    for (const auto& item : *part) stages.insert(item.first);
  std::string label;
  for (const std::size_t stage : stages)
    for (const auto* part : {&binding.sweeps, &binding.variant})
      if (const auto found = part->find(stage); found != part->end())
        for (const auto& value : found->second) {
          if (!label.empty()) label += ",";
          if (shared_keys.count(value.key)) label += manifest.stages[stage].name + ".";
          label += value.key + "=" + value.text;
        }
  return label;
}

/// Per manifest stage whose program has optional records (ParamSpec::records): the records the
/// stages reading its output declare they read (ParamTable::reads; a program that declares
/// nothing may read any), in the program's order; none (nullopt) for a stage nobody reads,
/// which keeps the program's default: its output is then the product.
std::vector<std::optional<YAML::Node>> asked_records(const Manifest& manifest,
                                                      const std::vector<std::optional<Program>>& programs) {
  std::vector<std::optional<YAML::Node>> asked(manifest.stages.size());
  for (std::size_t d = 0; d < manifest.stages.size(); ++d) {
    const ParamSpec* records = programs[d]->table.records_param();
    if (records == nullptr) continue;
    std::set<std::string> wanted;
    bool read = false;
    for (std::size_t c = 0; c < manifest.stages.size(); ++c)
      for (const auto& ref : manifest.stages[c].inputs)
        if (ref.stage == manifest.stages[d].name) {
          read = true;
          const auto& reads = programs[c]->table.reads();
          if (reads) wanted.insert(reads->begin(), reads->end());
          else wanted.insert(records->choices.begin(), records->choices.end());
        }
    if (!read) continue;
    YAML::Node list(YAML::NodeType::Sequence);
    for (const auto& name : records->choices)
      if (wanted.count(name) != 0) list.push_back(name);
    asked[d] = list;
  }
  return asked;
}

}  // namespace

Plan make_plan(const Manifest& manifest, const std::filesystem::path& run_dir, const std::filesystem::path& program_dir) {
  Diagnostics diag;
  std::map<std::string, Program> known;
  std::vector<std::optional<Program>> programs;
  for (const auto& stage : manifest.stages) {
    programs.push_back(describe(stage, manifest, program_dir, known, diag));
    if (programs.back()) check_params(manifest, stage, *programs.back(), diag);
  }
  for (std::size_t g = 0; g < manifest.variants.size(); ++g)
    for (const auto& key : manifest.variants[g].keys)
      if (const auto& program = programs[*manifest.index_of(key.stage)])
        for (const auto& value : key.values)
          check_param(manifest, *program, "variants[" + std::to_string(g) + "]." + key.stage, key.key, key.key_node, value,
                      diag);
  diag.throw_if_any();

  // Keys varied in more than one stage are named stage.key in branch names.
  std::map<std::string, std::set<std::size_t>> varied_in;
  for (std::size_t d = 0; d < manifest.stages.size(); ++d)
    if (manifest.stages[d].sweep.IsMap())
      for (const auto& item : manifest.stages[d].sweep) varied_in[item.first.Scalar()].insert(d);
  for (const auto& group : manifest.variants)
    for (const auto& key : group.keys) varied_in[key.key].insert(*manifest.index_of(key.stage));
  std::set<std::string> shared_keys;
  for (const auto& [key, stages] : varied_in)
    if (stages.size() > 1) shared_keys.insert(key);

  // Each stage's ancestry through its per-branch inputs (not the every-branch ones), itself included.
  std::vector<std::set<std::size_t>> lineage(manifest.stages.size());
  for (std::size_t d = 0; d < manifest.stages.size(); ++d) {
    lineage[d].insert(d);
    for (const auto& ref : manifest.stages[d].inputs)
      if (!ref.stage.empty() && !ref.every_branch) {
        const auto& up = lineage[*manifest.index_of(ref.stage)];
        lineage[d].insert(up.begin(), up.end());
      }
  }
  const std::vector<Values> variants = variant_list(manifest);
  const std::vector<std::optional<YAML::Node>> asked = asked_records(manifest, programs);

  Plan plan{manifest.pipeline, run_dir, {}};
  std::vector<Binding> bindings;                                           // per planned stage
  std::vector<std::vector<std::size_t>> branches(manifest.stages.size());  // manifest stage -> planned stages
  std::set<std::string> names;
  for (std::size_t d = 0; d < manifest.stages.size(); ++d) {
    const StageDef& stage = manifest.stages[d];
    // Join the producers' branches that agree on every sweep and variant value they share.
    struct Partial {
      Binding binding;                             ///< sweeps and variant values chosen so far
      std::map<std::size_t, std::size_t> chosen;   ///< manifest producer -> planned stage
    };
    std::vector<Partial> partials{{}};
    std::set<std::size_t> joined;
    for (const auto& ref : stage.inputs) {
      if (ref.stage.empty() || ref.every_branch) continue;
      const std::size_t producer = *manifest.index_of(ref.stage);
      if (!joined.insert(producer).second) continue;
      std::vector<Partial> next;
      for (const auto& partial : partials)
        for (const auto branch : branches[producer])
          if (agree(partial.binding.sweeps, bindings[branch].sweeps) &&
              agree(partial.binding.variant, bindings[branch].variant)) {
            next.push_back(partial);
            next.back().binding.sweeps.insert(bindings[branch].sweeps.begin(), bindings[branch].sweeps.end());
            next.back().binding.variant.insert(bindings[branch].variant.begin(), bindings[branch].variant.end());
            next.back().chosen[producer] = branch;
          }
      partials = std::move(next);
    }
    for (const auto& partial : partials) {
      // The variants this join belongs to: each chosen branch is that variant's own branch of
      // its stage. Each distinct reach of them into this stage is one branch.
      std::vector<Values> reaches;
      for (const auto& variant : variants) {
        bool belongs = true;
        for (const auto& [producer, branch] : partial.chosen)
          belongs = belongs && bindings[branch].variant == restrict(variant, lineage[producer]);
        Values reach = restrict(variant, lineage[d]);
        if (belongs && std::find(reaches.begin(), reaches.end(), reach) == reaches.end()) reaches.push_back(std::move(reach));
      }
      for (const auto& reach : reaches)
        for (const auto& combo : combinations(stage)) {
          Binding binding{partial.binding.sweeps, reach};
          if (!combo.empty()) binding.sweeps[d] = combo;
          const std::string label = branch_label(binding, manifest, shared_keys);
          PlannedStage planned;
          planned.stage = stage.name;
          planned.name = label.empty() ? stage.name : stage.name + "[" + label + "]";
          planned.folder = run_dir / (label.empty() ? stage.name : stage.name + "@" + folder_safe(label));
          planned.program = programs[d]->path;
          YAML::Node given(YAML::NodeType::Map);
          if (stage.params.IsMap())
            for (const auto& item : stage.params) given[item.first.Scalar()] = item.second;
          for (const auto& value : combo) given[value.key] = value.node;
          if (const auto own = reach.find(d); own != reach.end())
            for (const auto& value : own->second) given[value.key] = value.node;
          if (asked[d]) {  // what its readers read, unless the manifest says
            const std::string& key = programs[d]->table.records_param()->name;
            if (!std::as_const(given)[key]) given[key] = *asked[d];
          }
          planned.params_yaml = Params::resolve(programs[d]->table, given, manifest.source).canonical_yaml();
          auto add_upstream = [&](std::size_t producer) {
            if (std::find(planned.upstream.begin(), planned.upstream.end(), producer) == planned.upstream.end())
              planned.upstream.push_back(producer);
          };
          for (const auto& ref : stage.inputs) {
            if (ref.stage.empty()) {
              planned.inputs.push_back({ref.file, ref.file.string(), std::nullopt});
            } else if (ref.every_branch) {
              for (const auto producer : branches[*manifest.index_of(ref.stage)]) {
                const auto& from = plan.stages[producer];
                planned.inputs.push_back({from.folder / ref.output, from.folder.filename().string() + "/" + ref.output,
                                          producer});
                add_upstream(producer);
              }
            } else {
              const std::size_t producer = partial.chosen.at(*manifest.index_of(ref.stage));
              planned.inputs.push_back({plan.stages[producer].folder / ref.output, ref.output, producer});
              add_upstream(producer);
            }
          }
          for (const auto& output : stage.outputs) planned.outputs.push_back(planned.folder / output);
          planned.sbatch_options = stage.sbatch_options;
          planned.branch = branches[d].size();
          if (!names.insert(planned.name).second)
            diag.add(manifest.source, stage.sweep ? stage.sweep : stage.name_node,
                     "stages." + stage.name + (stage.sweep ? ".sweep" : ""), "branch " + planned.name + " appears twice (a value is listed twice?)");
          branches[d].push_back(plan.stages.size());
          bindings.push_back(std::move(binding));
          plan.stages.push_back(std::move(planned));
        }
    }
  }
  diag.throw_if_any();
  return plan;
}

}  // namespace graintrace::pipeline
