// graintrace_tile_state: a large dense scene from a small one, for the memory and step-time
// measurement of issue 11 §2 (100 000 spheres): the input state's cell repeated nx x ny x nz
// times along its lattice vectors, every particle copied with a new id (k x N + its id), at
// rest, contacts not carried (they re-form at the first force evaluation, with no tangential
// history). The periodic packing is dense and in contact everywhere, as the input is.
#include <graintrace/core/app.hpp>
#include <graintrace/core/error.hpp>
#include <graintrace/stages/run_loop.hpp>
#include <graintrace/stages/stage_params.hpp>
#include <graintrace/stages/state_io.hpp>

#include <spdlog/spdlog.h>

#include <chrono>

using namespace graintrace;

int main(int argc, char** argv) {
  AppSpec spec;
  spec.name = "graintrace_tile_state";
  spec.summary = "Repeat a state's periodic cell nx x ny x nz times (benchmark scenes)";
  spec.min_inputs = 1;
  spec.max_inputs = 1;
  spec.params.integer("nx", 2, "", "copies along lattice vector 1", Range::closed(1, 64))
      .integer("ny", 2, "", "copies along lattice vector 2", Range::closed(1, 64))
      .integer("nz", 2, "", "copies along lattice vector 3", Range::closed(1, 64));
  return run_app(argc, argv, spec, [](AppContext& context) {
    const auto start = std::chrono::steady_clock::now();
    stages::Scene scene = stages::read_scene(context.inputs.front().string());
    const dem::System& in = scene.system;
    const std::int64_t n[3] = {context.params.integer("nx"), context.params.integer("ny"), context.params.integer("nz")};
    dem::System out;
    out.shapes = in.shapes;
    out.density = in.density;
    out.set_law(scene.law ? *scene.law : in.law);
    geom::Mat3 lattice = in.cell.lattice();
    for (int a = 0; a < 3; ++a) lattice.col(a) *= static_cast<double>(n[a]);
    out.cell = geom::PeriodicCell(lattice);
    const dem::Particles& p = in.particles;
    std::int64_t copy = 0;
    for (std::int64_t i = 0; i < n[0]; ++i)
      for (std::int64_t j = 0; j < n[1]; ++j)
        for (std::int64_t k = 0; k < n[2]; ++k, ++copy) {
          const geom::Vec3 shift = in.cell.lattice() * geom::Vec3(static_cast<double>(i), static_cast<double>(j),
                                                                  static_cast<double>(k));
          for (std::size_t b = 0; b < p.size(); ++b) {
            const std::size_t row = out.particles.add(copy * static_cast<std::int64_t>(p.size()) + p.id[b], p.radius[b],
                                                      p.mass[b], p.inertia[b], p.position[b] + shift, p.species[b]);
            out.particles.orientation[row] = p.orientation[b];
          }
        }
    spdlog::info("{} x {} x {} copies of {} particles: {} particles", n[0], n[1], n[2], p.size(), out.particles.size());
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stages::write_state_file(context.output, out, out.cell.lattice(), "tile", context.provenance, wall,
                             process_cpu_seconds());
  });
}
