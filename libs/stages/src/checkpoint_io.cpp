#include "graintrace/stages/checkpoint_io.hpp"

#include <graintrace/core/error.hpp>
#include <graintrace/core/sha256.hpp>
#include <graintrace/io/atomic.hpp>
#include <graintrace/io/provenance.hpp>
#include <graintrace/io/schema.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <csignal>

namespace graintrace::stages {

namespace {
std::string dataset_name(std::string entry) {
  std::replace(entry.begin(), entry.end(), '/', '.');
  return entry;
}
std::string entry_name(std::string dataset) {
  std::replace(dataset.begin(), dataset.end(), '.', '/');
  return dataset;
}
// SHA-256 over every entry of the image (names and bytes), so any damage to a checkpoint's
// kernel state is found at resume instead of surfacing as a blow-up.
std::string image_digest(const dem::KernelImage& image) {
  Sha256 hash;
  for (const auto& [name, values] : image.reals) {
    hash.update(name + "\n");
    hash.update(values.data(), values.size() * sizeof(double));
  }
  for (const auto& [name, values] : image.integers) {
    hash.update(name + "\n");
    hash.update(values.data(), values.size() * sizeof(std::int64_t));
  }
  return hash.hex();
}
std::string start_over_hint(const std::filesystem::path& path) {
  return "delete " + path.string() + " or rerun with --no-resume to start over";
}
// The stop signal received (0: none). Set by the handler, read by the run loop's thread.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void record_stop_signal(int sig) { g_stop_signal = sig; }

}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& output) {
  return output.parent_path() / (output.filename().string() + ".checkpoint");
}

std::string resume_key(const Provenance& provenance) {
  Sha256 hash;
  hash.update(provenance.program + "\n" + provenance.version + "\n" + provenance.parameters);
  for (const auto& [path, sha] : provenance.inputs) hash.update(sha + "\n");
  return hash.hex();
}

void write_checkpoint(const std::filesystem::path& path, const dem::KernelImage& image, const std::string& key,
                      std::int64_t next_snapshot, const Provenance& provenance, double wall_seconds, double cpu_seconds,
                      const std::function<void(const io::Group&)>& write_records) {
  io::AtomicOutput output(path);
  {
    io::File file = io::File::create(output.temp_path());
    const io::Group root = file.root();
    io::stamp(root, io::schema("graintrace.checkpoint"), provenance.program, provenance.version);
    const io::Group kernel = root.create_group("kernel");
    const io::Group reals = kernel.create_group("real");
    for (const auto& [name, values] : image.reals) reals.write(dataset_name(name), values, {values.size()}, "");
    const io::Group integers = kernel.create_group("integer");
    for (const auto& [name, values] : image.integers) integers.write(dataset_name(name), values, {values.size()}, "");
    write_records(root.create_group("records"));
    const io::Group stage = root.create_group("stage");
    stage.set_attribute("resume_key", key);
    stage.set_attribute("image_sha256", image_digest(image));
    const auto step = image.integers.find("system/step");
    stage.set_attribute("step", step != image.integers.end() && !step->second.empty() ? step->second[0] : std::int64_t{-1});
    stage.set_attribute("next_snapshot", next_snapshot);
    io::write_provenance(root, provenance, wall_seconds, cpu_seconds);
    file.close();
  }
  output.commit();
}

std::optional<Checkpoint> read_checkpoint(const std::filesystem::path& path, const std::string& key,
                                          const std::function<void(const io::Group&)>& read_records) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  try {
  const io::File file = io::open_checked(path.string(), {"graintrace.checkpoint"});
  const io::Group root = file.root();
  const io::Group stage = root.open_group("stage");
  if (stage.string_attribute("resume_key") != key) {
    spdlog::warn("{}: checkpoint of another run (parameters, inputs or program differ); starting afresh", path.string());
    return std::nullopt;
  }
  Checkpoint checkpoint;
  checkpoint.step = stage.integer_attribute("step");
  checkpoint.next_snapshot = stage.integer_attribute("next_snapshot");
  const io::Group run = root.open_group("provenance/run");
  checkpoint.wall_seconds = run.real_attribute("wall_seconds");
  if (run.has_attribute("cpu_seconds")) checkpoint.cpu_seconds = run.real_attribute("cpu_seconds");
  const io::Group reals = root.open_group("kernel/real");
  for (const auto& name : reals.children()) checkpoint.image.reals[entry_name(name)] = reals.read<double>(name);
  const io::Group integers = root.open_group("kernel/integer");
  for (const auto& name : integers.children()) checkpoint.image.integers[entry_name(name)] = integers.read<std::int64_t>(name);
  if (stage.has_attribute("image_sha256") && stage.string_attribute("image_sha256") != image_digest(checkpoint.image))
    throw bad_input(path.string() + ": kernel state does not match its recorded SHA-256");
  read_records(root.open_group("records"));
  return checkpoint;
  } catch (const Error& e) {
    // Whatever is wrong inside, the way out is the same: say it is the checkpoint.
    const std::string what = e.what();
    throw bad_input(path.string() + ": damaged checkpoint (" +
                    (what.rfind(path.string() + ": ", 0) == 0 ? what.substr(path.string().size() + 2) : what) + "); " +
                    start_over_hint(path));
  }
}

Checkpointer::Checkpointer(const std::filesystem::path& output, const Provenance& provenance, double minutes,
                           std::chrono::steady_clock::time_point started)
    : path_(checkpoint_path(output)), provenance_(provenance), key_(resume_key(provenance)), minutes_(minutes),
      last_(std::chrono::steady_clock::now()), started_(started) {
  if (!(minutes >= 0)) throw bad_input("key 'checkpoint_minutes': must not be negative");
  if (minutes_ > 0) {
    struct sigaction action {};
    action.sa_handler = record_stop_signal;
    sigemptyset(&action.sa_mask);
    for (const int sig : {SIGINT, SIGTERM}) sigaction(sig, &action, nullptr);
  }
}

std::optional<std::int64_t> Checkpointer::resume(dem::Simulation& simulation,
                                                 const std::function<void(const io::Group&)>& read_records) {
  const auto checkpoint = read_checkpoint(path_, key_, read_records);
  if (!checkpoint) return std::nullopt;
  try {
    dem::restore(simulation, checkpoint->image);
  } catch (const Error& e) {
    throw bad_input(path_.string() + ": damaged checkpoint (" + e.what() + "); " + start_over_hint(path_));
  }
  prior_wall_ = checkpoint->wall_seconds;
  prior_cpu_ = checkpoint->cpu_seconds;
  spdlog::info("resumed from {} at step {}", path_.string(), checkpoint->step);
  return checkpoint->next_snapshot;
}

bool Checkpointer::due() const {
  return minutes_ > 0 &&
         (g_stop_signal != 0 ||
          std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >= 60 * minutes_);
}

void Checkpointer::write(const dem::Simulation& simulation, std::int64_t next_snapshot,
                         const std::function<void(const io::Group&)>& write_records) {
  const dem::KernelImage image = dem::capture(simulation);
  write_checkpoint(path_, image, key_, next_snapshot, provenance_, wall_seconds(), cpu_seconds(), write_records);
  last_ = std::chrono::steady_clock::now();
  if (const int sig = g_stop_signal; sig != 0)
    throw Error(static_cast<ExitCode>(128 + sig),
                std::string(sig == SIGINT ? "SIGINT" : "SIGTERM") + " received: stopped with a checkpoint in " +
                    path_.string() + "; run the same command again to resume from it");
}

double Checkpointer::wall_seconds() const {
  return prior_wall_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

double Checkpointer::cpu_seconds() const { return prior_cpu_ + process_cpu_seconds(); }

void Checkpointer::remove() const {
  std::error_code ignored;
  std::filesystem::remove(path_, ignored);
}

}  // namespace graintrace::stages
