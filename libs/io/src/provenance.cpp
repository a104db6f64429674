#include "graintrace/io/provenance.hpp"


namespace graintrace::io {


void write_provenance(const Group& root, const Provenance& provenance, double wall_seconds, double cpu_seconds) {
  const Group group = root.create_group("provenance");
  group.set_attribute("program", provenance.program);
  group.set_attribute("version", provenance.version);
  group.set_attribute("parameters", provenance.parameters);
  group.set_attribute("fingerprint", provenance.fingerprint);
  const Group inputs = group.create_group("inputs");
  inputs.set_attribute("count", static_cast<std::int64_t>(provenance.inputs.size()));
  for (std::size_t k = 0; k < provenance.inputs.size(); ++k) {
    const Group input = inputs.create_group(std::to_string(k));
    input.set_attribute("path", provenance.inputs[k].first);
    input.set_attribute("sha256", provenance.inputs[k].second);
  }
  const Group run = group.create_group("run");
  run.set_attribute("command_line", provenance.run_command_line);
  run.set_attribute("host", provenance.run_host);
  run.set_attribute("started_utc", provenance.run_started_utc);
  run.set_attribute("finished_utc", utc_now());
  run.set_attribute("wall_seconds", wall_seconds);
  run.set_attribute("cpu_seconds", cpu_seconds);
}

Provenance read_provenance(const Group& root) {
  const Group group = root.open_group("provenance");
  Provenance provenance;
  provenance.program = group.string_attribute("program");
  provenance.version = group.string_attribute("version");
  provenance.parameters = group.string_attribute("parameters");
  provenance.fingerprint = group.string_attribute("fingerprint");
  const Group inputs = group.open_group("inputs");
  const auto count = inputs.integer_attribute("count");
  for (std::int64_t k = 0; k < count; ++k) {
    const Group input = inputs.open_group(std::to_string(k));
    provenance.inputs.emplace_back(input.string_attribute("path"), input.string_attribute("sha256"));
  }
  const Group run = group.open_group("run");
  provenance.run_command_line = run.string_attribute("command_line");
  provenance.run_host = run.string_attribute("host");
  provenance.run_started_utc = run.string_attribute("started_utc");
  return provenance;
}

}  // namespace graintrace::io
