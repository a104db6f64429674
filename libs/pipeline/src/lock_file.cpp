// The lock file and the run-folder flock (see lock_file.hpp).
#include "graintrace/io/atomic.hpp"
#include "graintrace/pipeline/lock_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>

#include "graintrace/core/error.hpp"
#include "graintrace/pipeline/files.hpp"

namespace graintrace::pipeline {

namespace {

constexpr int k_lock_version = 1;

std::vector<FileRecord> read_files(const YAML::Node& node) {
  std::vector<FileRecord> files;
  for (const auto& item : node) files.push_back({item["path"].as<std::string>(), item["sha256"].as<std::string>()});
  return files;
}

void write_files(YAML::Emitter& out, const char* key, const std::vector<FileRecord>& files) {
  out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (const auto& file : files)
    out << YAML::BeginMap << YAML::Key << "path" << YAML::Value << file.path << YAML::Key << "sha256" << YAML::Value
        << file.sha256 << YAML::EndMap;
  out << YAML::EndSeq;
}

}  // namespace

LockFile LockFile::load(const std::filesystem::path& path) {
  LockFile lock;
  lock.path_ = path;
  if (!std::filesystem::exists(path)) return lock;
  try {
    const YAML::Node root = YAML::LoadFile(path.string());
    if (root["version"].as<int>() != k_lock_version)
      throw bad_input(path.string() + ": lock file version " + root["version"].as<std::string>() + ", expected " +
                      std::to_string(k_lock_version) + "; delete it to rerun every stage");
    for (const auto& item : root["stages"]) {
      const YAML::Node& body = item.second;
      StageRecord record{body["fingerprint"].as<std::string>(), body["program"].as<std::string>(),
                         body["program_sha256"].as<std::string>(), body["params_sha256"].as<std::string>(),
                         read_files(body["inputs"]), read_files(body["outputs"]), {}, ""};
      if (body["side_outputs"]) record.side_outputs = read_files(body["side_outputs"]);
      if (body["job"]) record.job = body["job"].as<std::string>();
      lock.records_[item.first.as<std::string>()] = std::move(record);
    }
  } catch (const YAML::Exception& e) {
    throw bad_input(path.string() + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                    ": malformed lock file (" + e.msg + "); delete it to rerun every stage");
  }
  return lock;
}

const StageRecord* LockFile::find(const std::string& name) const {
  const auto found = records_.find(name);
  return found == records_.end() ? nullptr : &found->second;
}

void LockFile::set(const std::string& name, StageRecord record) { records_[name] = std::move(record); }

void LockFile::save() const {
  YAML::Emitter out;
  out << YAML::Comment("Written by gt-run after each stage completes; do not edit.");
  out << YAML::BeginMap << YAML::Key << "version" << YAML::Value << k_lock_version;
  out << YAML::Key << "stages" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, record] : records_) {
    out << YAML::Key << name << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "fingerprint" << YAML::Value << record.fingerprint;
    out << YAML::Key << "program" << YAML::Value << record.program;
    out << YAML::Key << "program_sha256" << YAML::Value << record.program_sha256;
    out << YAML::Key << "params_sha256" << YAML::Value << record.params_sha256;
    write_files(out, "inputs", record.inputs);
    write_files(out, "outputs", record.outputs);
    if (!record.side_outputs.empty()) write_files(out, "side_outputs", record.side_outputs);
    if (!record.job.empty()) out << YAML::Key << "job" << YAML::Value << YAML::DoubleQuoted << record.job;
    out << YAML::EndMap;
  }
  out << YAML::EndMap << YAML::EndMap;
  io::write_text_atomically(path_, std::string(out.c_str()) + "\n");
}

RunDirLock::RunDirLock(const std::filesystem::path& run_dir) {
  const auto path = run_dir / ".gt-run.flock";
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io_failure(path.string() + ": cannot be opened: " + std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = {};
    [[maybe_unused]] const auto got = pread(fd_, holder, sizeof holder - 1, 0);
    close(fd_);
    fd_ = -1;
    throw bad_input("run directory " + run_dir.string() + " is in use by another gt-run (pid " +
                    (holder[0] ? std::string(holder) : std::string("unknown")) + ")");
  }
  const std::string pid = std::to_string(getpid());
  if (ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const auto wrote = pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

RunDirLock::~RunDirLock() {
  if (fd_ >= 0) close(fd_);
}

}  // namespace graintrace::pipeline
