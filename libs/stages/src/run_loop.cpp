#include "graintrace/stages/run_loop.hpp"

#include <graintrace/io/atomic.hpp>
#include <graintrace/io/provenance.hpp>
#include <graintrace/io/schema.hpp>
#include <graintrace/stages/state_io.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

namespace graintrace::stages {

Progress::Progress(std::string what, double total)
    : what_(std::move(what)), total_(total), terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_line_(start_) {}

void Progress::update(double done, const std::string& status) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double since_line = std::chrono::duration<double>(now - last_line_).count();
  const double fraction = total_ > 0 ? std::min(1.0, done / total_) : 0.0;
  std::string eta = "?";
  if (fraction > 0 && fraction < 1) eta = fmt::format("{:.0f} s", elapsed * (1 - fraction) / fraction);
  const std::string line = fmt::format("{} {:5.1f}% | {} | elapsed {:.0f} s, ETA {}", what_, 100 * fraction, status, elapsed, eta);
  if (terminal_) {
    if (since_line < 0.5) return;
    std::fprintf(stderr, "\r%s\033[K", line.c_str());
    last_line_ = now;
    return;
  }
  if (fraction - last_fraction_ >= 0.05 || since_line >= 30.0) {
    spdlog::info("{}", line);
    last_fraction_ = fraction;
    last_line_ = now;
  }
}

void log_timing(const dem::Simulation& simulation, std::size_t particles, std::int64_t steps, double wall_seconds,
                double output_seconds) {
  const auto& t = simulation.timing();
  const double kernel = t.neighbour + t.force + t.gather + t.integrate;
  const double other = std::max(0.0, wall_seconds - kernel - output_seconds);
  const double total = std::max(wall_seconds, 1e-12);
  auto row = [&](const char* name, double seconds) {
    spdlog::info("  {:<10} {:10.3f} s  {:5.1f} %", name, seconds, 100 * seconds / total);
  };
  if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
  spdlog::info("timing over {} steps of {} particles on {} thread(s): {:.3g} particle-steps/s, {} neighbour rebuilds",
               steps, particles, simulation.threads(),
               kernel > 0 ? static_cast<double>(steps) * static_cast<double>(particles) / wall_seconds : 0.0,
               simulation.rebuild_count());
  row("neighbour", t.neighbour);
  row("force", t.force);
  row("gather", t.gather);
  row("integrate", t.integrate);
  row("output", output_seconds);
  row("other", other);
}

void write_state_file(const std::filesystem::path& path, const dem::System& system, const geom::Mat3& reference_lattice,
                      const std::string& stage, const Provenance& provenance, double wall_seconds) {
  io::AtomicOutput output(path);
  {
    io::File file = io::File::create(output.temp_path());
    const io::Group root = file.root();
    io::stamp(root, io::schema("graintrace.state"), provenance.program, provenance.version);
    write_state(root, system, reference_lattice, stage);
    io::write_provenance(root, provenance, wall_seconds);
    file.close();
  }
  output.commit();
}

}  // namespace graintrace::stages
