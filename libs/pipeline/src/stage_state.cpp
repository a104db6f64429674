// Sources, staleness and completed records of a stage (see stage_state.hpp).
#include "graintrace/pipeline/stage_state.hpp"

#include <algorithm>
#include <filesystem>

#include "graintrace/core/sha256.hpp"

namespace graintrace::pipeline {

Sources stage_sources(const PlannedStage& stage, HashCache& cache) {
  Sources now;
  now.program_sha256 = cache.hash(stage.program).value_or("");
  now.params_sha256 = sha256_hex(stage.params_yaml);
  bool complete = !now.program_sha256.empty();
  for (const auto& input : stage.inputs) {
    now.inputs.push_back(cache.hash(input.path));
    complete = complete && now.inputs.back().has_value();
  }
  if (complete) {
    // The fingerprint: program identity, canonical params, input contents in -i order.
    Sha256 hash;
    hash.update("graintrace stage fingerprint v1\nprogram " + now.program_sha256 + "\nparams\n" + stage.params_yaml +
                "inputs\n");
    for (const auto& input : now.inputs) hash.update(*input + "\n");
    now.fingerprint = hash.hex();
  }
  return now;
}

std::vector<std::string> stale_reasons(const PlannedStage& stage, const StageRecord* record, const Sources& now,
                                       HashCache& cache, bool force, const std::vector<bool>& pending,
                                       const std::vector<std::string>& upstream) {
  std::vector<std::string> why;
  if (force) why.emplace_back("forced");
  if (record == nullptr) {
    why.emplace_back("never run");
  } else {
    if (record->program_sha256 != now.program_sha256) why.emplace_back("program changed");
    if (record->params_sha256 != now.params_sha256) why.emplace_back("params changed");
    for (std::size_t i = 0; i < stage.inputs.size(); ++i) {
      const PlannedInput& input = stage.inputs[i];
      if (i < pending.size() && pending[i]) continue;  // judged again once its producer has run
      if (!now.inputs[i])
        why.push_back("input " + input.label + " missing");
      else if (i >= record->inputs.size() || record->inputs[i].sha256 != *now.inputs[i])
        why.push_back("input " + input.label + " changed");
    }
    if (record->inputs.size() > stage.inputs.size()) why.emplace_back("inputs removed");
    for (std::size_t o = 0; o < stage.outputs.size(); ++o) {
      const auto name = stage.outputs[o].filename().string();
      const auto hash = cache.hash(stage.outputs[o]);
      if (!hash)
        why.push_back("output " + name + " missing");
      else if (o >= record->outputs.size() || record->outputs[o].sha256 != *hash)
        why.push_back("output " + name + " changed");
    }
    for (const auto& side : record->side_outputs) {
      const auto hash = cache.hash(side.path);
      const auto name = std::filesystem::path(side.path).lexically_relative(stage.folder).string();
      if (!hash) why.push_back("output " + name + " missing");
      else if (*hash != side.sha256) why.push_back("output " + name + " changed");
    }
  }
  why.insert(why.end(), upstream.begin(), upstream.end());
  if (why.empty() && record->fingerprint != now.fingerprint) why.emplace_back("fingerprint changed");
  return why;
}

std::optional<StageRecord> completed_record(const PlannedStage& stage, const Sources& now, HashCache& cache,
                                            std::string& missing) {
  StageRecord record;
  record.fingerprint = now.fingerprint;
  record.program = stage.program.string();
  record.program_sha256 = now.program_sha256;
  record.params_sha256 = now.params_sha256;
  for (std::size_t i = 0; i < stage.inputs.size(); ++i)
    record.inputs.push_back({stage.inputs[i].path.string(), now.inputs[i].value_or("")});
  for (const auto& output : stage.outputs) {
    const auto hash = cache.hash(output);
    if (!hash) {
      missing = output.string();
      return std::nullopt;
    }
    record.outputs.push_back({output.string(), *hash});
  }
  // Side files: whatever else the stage left in its own folder, but the driver's own files.
  std::error_code ec;
  std::vector<std::filesystem::path> side;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(stage.folder, ec)) {
    const auto& path = entry.path();
    if (!entry.is_regular_file(ec) || path.filename().string().front() == '.') continue;
    if (path == stage.params_file() || path == stage.log_file()) continue;
    if (std::find(stage.outputs.begin(), stage.outputs.end(), path) != stage.outputs.end()) continue;
    side.push_back(path);
  }
  std::sort(side.begin(), side.end());
  for (const auto& path : side)
    if (const auto hash = cache.hash(path)) record.side_outputs.push_back({path.string(), *hash});
  return record;
}

}  // namespace graintrace::pipeline
