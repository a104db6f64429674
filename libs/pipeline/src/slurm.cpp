// SLURM client commands, the job record and the job side of the slurm executor (see slurm.hpp).
#include "graintrace/pipeline/slurm.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>

#include "graintrace/core/error.hpp"
#include "graintrace/io/atomic.hpp"
#include "graintrace/pipeline/files.hpp"
#include "graintrace/pipeline/lock_file.hpp"
#include "graintrace/pipeline/process.hpp"
#include "graintrace/pipeline/stage_state.hpp"

namespace graintrace::pipeline::slurm {

namespace {

constexpr int k_jobs_version = 1;
constexpr int k_spec_version = 1;

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

/// The last non-empty line of a program's output (where SLURM's tools put their error).
std::string last_line(const std::string& text) {
  std::istringstream lines(text);
  std::string line, last;
  while (std::getline(lines, line))
    if (!trim(line).empty()) last = trim(line);
  return last;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::filesystem::path require(const char* name) {
  const auto found = find_program(name, ".", "/nonexistent");
  if (!found)
    throw bad_input(std::string("--executor slurm: ") + name +
                    " not found on PATH (the SLURM client tools: Debian package slurm-client)");
  return *found;
}

/// The job reference of the running job: "ARRAYID_TASK" for a task of an array, else the id.
std::string own_job() {
  const char* array = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  if (array != nullptr && task != nullptr && *array != '\0') return std::string(array) + "_" + task;
  const char* job = std::getenv("SLURM_JOB_ID");
  return job != nullptr ? job : "";
}

void write_marker(const PlannedStage& stage, const JobMarker& marker) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "job" << YAML::Value << YAML::DoubleQuoted << marker.job << YAML::Key
      << "fingerprint" << YAML::Value << marker.fingerprint << YAML::Key << "ran" << YAML::Value << marker.ran
      << YAML::EndMap;
  io::write_text_atomically(marker_path(stage), std::string(out.c_str()) + "\n");
}

}  // namespace

Commands find_commands() { return {require("sbatch"), require("squeue"), require("scontrol"), require("scancel")}; }

std::string submit(const Commands& commands, const std::vector<std::string>& args) {
  std::vector<std::string> argv{commands.sbatch.string(), "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto result = run_capture(argv, true);
  // --parsable prints "ID" or "ID;CLUSTER" (sbatch's warnings may come first, on their own lines).
  const std::string id = trim(last_line(result.output).substr(0, last_line(result.output).find(';')));
  if (result.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw bad_input(last_line(result.output).empty() ? "sbatch exited " + std::to_string(result.exit_code)
                                                     : last_line(result.output));
  return id;
}

std::optional<std::map<std::string, JobState>> query(const Commands& commands, const std::vector<std::string>& ids,
                                                     std::string& error) {
  std::map<std::string, JobState> states;
  if (ids.empty()) return states;
  // -r: one line per array task (pending tasks are otherwise folded into "ID_[0-3]").
  const auto result = run_capture({commands.squeue.string(), "--noheader", "--array", "--states=all", "--format=%i|%T|%r",
                                   "--jobs=" + join(ids, ",")},
                                  true);
  if (result.exit_code != 0) {
    // A job SLURM has purged makes squeue say so and fail; that is an answer, not an error.
    if (result.output.find("Invalid job id") != std::string::npos) return states;
    error = last_line(result.output);
    return std::nullopt;
  }
  std::istringstream lines(result.output);
  std::string line;
  while (std::getline(lines, line)) {
    const auto bar = line.find('|');
    const auto bar2 = line.find('|', bar + 1);
    if (bar == std::string::npos || bar2 == std::string::npos) continue;
    states[trim(line.substr(0, bar))] = {trim(line.substr(bar + 1, bar2 - bar - 1)), trim(line.substr(bar2 + 1))};
  }
  return states;
}

bool is_terminal(const std::string& state) {
  for (const char* s : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED", "OUT_OF_MEMORY",
                        "BOOT_FAIL", "DEADLINE", "SPECIAL_EXIT", "REVOKED"})
    if (state == s) return true;
  return false;
}

std::optional<int> exit_code(const Commands& commands, const std::string& id) {
  const auto result = run_capture({commands.scontrol.string(), "--oneliner", "show", "job", id}, true);
  if (result.exit_code != 0) return std::nullopt;
  // For an array task, `show job ID_TASK` gives that task's line; take the first ExitCode.
  const auto at = result.output.find(" ExitCode=");
  if (at == std::string::npos) return std::nullopt;
  int code = 0, signal = 0;
  if (std::sscanf(result.output.c_str() + at, " ExitCode=%d:%d", &code, &signal) != 2) return std::nullopt;
  return signal != 0 ? 128 + signal : code;
}

std::string cancel(const Commands& commands, const std::vector<std::string>& ids, bool pending_only) {
  if (ids.empty()) return "";
  std::vector<std::string> argv{commands.scancel.string()};
  if (pending_only) argv.emplace_back("--state=PENDING");
  argv.insert(argv.end(), ids.begin(), ids.end());
  const auto result = run_capture(argv, true);
  return result.exit_code == 0 ? "" : last_line(result.output);
}

JobsFile JobsFile::load(const std::filesystem::path& path) {
  JobsFile jobs;
  if (!std::filesystem::exists(path)) return jobs;
  try {
    const YAML::Node root = YAML::LoadFile(path.string());
    if (root["version"].as<int>() != k_jobs_version)
      throw bad_input(path.string() + ": job record version " + root["version"].as<std::string>() + ", expected " +
                      std::to_string(k_jobs_version));
    jobs.driver_pid = root["driver_pid"].as<int>();
    jobs.submitted = root["submitted"].as<std::string>();
    for (const auto& item : root["stages"]) {
      const YAML::Node& body = item.second;
      jobs.stages[item.first.as<std::string>()] = {body["job"].as<std::string>(), body["state"].as<std::string>(),
                                                   body["reason"].as<std::string>(""), body["exit_code"].as<int>(0),
                                                   body["output"].as<std::string>("")};
    }
  } catch (const YAML::Exception& e) {
    throw bad_input(path.string() + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                    ": malformed job record (" + e.msg + "); delete it if no gt-run jobs are queued");
  }
  return jobs;
}

void JobsFile::save(const std::filesystem::path& path) const {
  YAML::Emitter out;
  out << YAML::Comment("SLURM jobs submitted by gt-run --executor slurm; do not edit. gt-run --status shows them.");
  out << YAML::BeginMap << YAML::Key << "version" << YAML::Value << k_jobs_version;
  out << YAML::Key << "driver_pid" << YAML::Value << driver_pid;
  out << YAML::Key << "submitted" << YAML::Value << submitted;
  out << YAML::Key << "stages" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, entry] : stages) {
    out << YAML::Key << name << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "job" << YAML::Value << YAML::DoubleQuoted << entry.job;
    out << YAML::Key << "state" << YAML::Value << entry.state;
    if (!entry.reason.empty()) out << YAML::Key << "reason" << YAML::Value << entry.reason;
    out << YAML::Key << "exit_code" << YAML::Value << entry.exit_code;
    out << YAML::Key << "output" << YAML::Value << entry.output;
    out << YAML::EndMap;
  }
  out << YAML::EndMap << YAML::EndMap;
  io::write_text_atomically(path, std::string(out.c_str()) + "\n");
}

void write_job_spec(const std::filesystem::path& spec, const PlannedStage& stage, const std::filesystem::path& run_dir,
                    const std::string& program_sha256, bool force) {
  YAML::Emitter out;
  out << YAML::Comment("Written by gt-run --executor slurm for the job of one stage; read by gt-run --exec-job.");
  out << YAML::BeginMap << YAML::Key << "version" << YAML::Value << k_spec_version;
  out << YAML::Key << "name" << YAML::Value << stage.name;
  out << YAML::Key << "stage" << YAML::Value << stage.stage;
  out << YAML::Key << "run_dir" << YAML::Value << run_dir.string();
  out << YAML::Key << "folder" << YAML::Value << stage.folder.string();
  out << YAML::Key << "program" << YAML::Value << stage.program.string();
  out << YAML::Key << "program_sha256" << YAML::Value << program_sha256;
  out << YAML::Key << "force" << YAML::Value << force;
  out << YAML::Key << "params_yaml" << YAML::Value << YAML::Literal << stage.params_yaml;
  out << YAML::Key << "inputs" << YAML::Value << YAML::BeginSeq;
  for (const auto& input : stage.inputs)
    out << YAML::BeginMap << YAML::Key << "path" << YAML::Value << input.path.string() << YAML::Key << "label"
        << YAML::Value << input.label << YAML::EndMap;
  out << YAML::EndSeq;
  out << YAML::Key << "outputs" << YAML::Value << YAML::BeginSeq;
  for (const auto& output : stage.outputs) out << output.string();
  out << YAML::EndSeq << YAML::EndMap;
  io::write_text_atomically(spec, std::string(out.c_str()) + "\n");
}

std::filesystem::path marker_path(const PlannedStage& stage) { return stage.folder / ".gt-run-job"; }

std::optional<JobMarker> read_marker(const std::filesystem::path& path) {
  try {
    if (!std::filesystem::exists(path)) return std::nullopt;
    const YAML::Node root = YAML::LoadFile(path.string());
    return JobMarker{root["job"].as<std::string>(), root["fingerprint"].as<std::string>(), root["ran"].as<bool>()};
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

int exec_job(const std::filesystem::path& spec) {
  const auto fail = [&](const std::string& message) {
    std::cerr << "gt-run --exec-job " << spec.string() << ": " << message << std::endl;
    return static_cast<int>(ExitCode::bad_input);
  };
  PlannedStage stage;
  std::filesystem::path run_dir;
  std::string submitted_sha;
  bool force = false;
  try {
    const YAML::Node root = YAML::LoadFile(spec.string());
    if (root["version"].as<int>() != k_spec_version) return fail("job spec version " + root["version"].as<std::string>());
    stage.name = root["name"].as<std::string>();
    stage.stage = root["stage"].as<std::string>();
    run_dir = root["run_dir"].as<std::string>();
    stage.folder = root["folder"].as<std::string>();
    stage.program = root["program"].as<std::string>();
    submitted_sha = root["program_sha256"].as<std::string>();
    force = root["force"].as<bool>();
    stage.params_yaml = root["params_yaml"].as<std::string>();
    for (const auto& input : root["inputs"])
      stage.inputs.push_back({input["path"].as<std::string>(), input["label"].as<std::string>(), std::nullopt});
    for (const auto& output : root["outputs"]) stage.outputs.emplace_back(output.as<std::string>());
  } catch (const YAML::Exception& e) {
    return fail("unreadable job spec (" + e.msg + ")");
  }
  HashCache cache(run_dir / ".gt-run-hashes");  // read only: the driver alone writes it back
  const Sources now = stage_sources(stage, cache);
  if (now.program_sha256.empty()) return fail("stage " + stage.name + ": program " + stage.program.string() + " is gone");
  if (now.program_sha256 != submitted_sha)
    return fail("stage " + stage.name + ": program " + stage.program.string() +
                " changed since the job was submitted; rerun gt-run");
  for (std::size_t i = 0; i < stage.inputs.size(); ++i)
    if (!now.inputs[i]) return fail("stage " + stage.name + ": input " + stage.inputs[i].path.string() + " does not exist");

  // Judged again now that its inputs exist: an upstream rerun that reproduced the same bytes
  // leaves this stage up to date, as under the local executor.
  JobMarker marker{own_job(), now.fingerprint, false};
  std::vector<std::string> why;
  try {
    const LockFile lock = LockFile::load(run_dir / "gt-run.lock");
    why = stale_reasons(stage, lock.find(stage.name), now, cache, force, {}, {});
  } catch (const Error& e) {
    return fail(e.what());
  }
  std::filesystem::create_directories(stage.folder);
  if (why.empty()) {
    write_marker(stage, marker);
    std::cout << "up to date " << stage.name << " (its inputs are as when it last ran)" << std::endl;
    return 0;
  }
  if (const auto removed = remove_temporaries(stage.folder); removed > 0)
    std::cout << stage.name << ": removed " << removed << " leftover temporary file(s) in " << stage.folder.string()
              << std::endl;
  io::write_text_atomically(stage.params_file(), stage.params_yaml);
  marker.ran = true;
  write_marker(stage, marker);
  const auto argv = stage.argv(now.fingerprint);
  std::cout << "run " << stage.name << " (" << join(why, "; ") << ")\n  " << command_line_text(argv) << std::endl;
  // OpenMP stages use the CPUs the job was given unless OMP_NUM_THREADS says otherwise.
  if (const char* cpus = std::getenv("SLURM_CPUS_PER_TASK"); cpus != nullptr && std::getenv("OMP_NUM_THREADS") == nullptr)
    setenv("OMP_NUM_THREADS", cpus, 1);
  std::vector<char*> args;
  for (const auto& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  std::cout.flush();
  execv(args[0], args.data());
  return fail("cannot execute " + argv.front() + ": " + std::strerror(errno));
}

}  // namespace graintrace::pipeline::slurm
