// gt-pack: generate a packing (random loose spheres or octahedral sphere clusters in a periodic
// cube) or build one from a CSV particle list or a LAMMPS data file given with -i.
#include <spdlog/spdlog.h>

#include <chrono>

#include "graintrace/core/app.hpp"
#include "graintrace/core/error.hpp"
#include "graintrace/packing/import.hpp"
#include "graintrace/packing/random_packing.hpp"

using namespace graintrace;

int main(int argc, char** argv) {
  AppSpec spec;
  spec.name = "gt-pack";
  spec.params.reads({});
  spec.summary = "Generate a random packing of spheres or sphere clusters in a periodic cell, or import one (-i list.csv | -i file.data)";
  spec.min_inputs = 0;
  spec.max_inputs = 1;
  spec.params.integer("count", 6400, "", "number of spheres (random packing)", Range::positive(1e9))
      .real("solid_fraction", 0.3, "1", "solid fraction of the random packing (random placement saturates near 0.38)",
            Range::open(0, 1))
      .real("diameter_min", 0.075e-3, "m", "smallest diameter (paper: 0.075 mm)", Range::positive())
      .real("diameter_median", 0.165e-3, "m", "median diameter by mass, D50 (paper: 0.165 mm)", Range::positive())
      .real("diameter_max", 0.28e-3, "m", "largest diameter (paper: 0.28 mm)", Range::positive())
      .integer("seed", 1, "", "random seed: same seed, same packing")
      .real("density", 2650, "kg m-3", "solid density (quartz; our choice, the paper gives none)", Range::positive(1e5))
      .integer("max_attempts", 1000000, "", "placement attempts per sphere before giving up", Range::closed(1, 1e12))
      .string("shape", "sphere",
              "particle shape of a random packing: sphere, or cluster7 (the paper's octahedral 7-sphere cluster; "
              "its nominal radius is half the drawn diameter)")
      .real("cluster_central_radius", 0.8, "1", "cluster7: central sphere radius, units of the nominal radius (Kuhn's 0.8)",
            Range::open(0, 10))
      .real("cluster_satellite_radius", 0.6, "1", "cluster7: satellite radius, units of the nominal radius (Kuhn's 0.6)",
            Range::open(0, 10))
      .real("cluster_satellite_distance", 0.64, "1",
            "cluster7: centre-to-satellite distance, units of the nominal radius (Kuhn's 0.64)", Range::open(0, 10))
      .string("input_format", "auto", "format of -i: csv, lammps, or auto (by extension: .csv is CSV)")
      .real_list("cell", {}, "m", "cell of a CSV import: 3 edge lengths or the 9 entries of H row-major");
  return run_app(argc, argv, spec, [](AppContext& context) {
    const auto start = std::chrono::steady_clock::now();
    const Params& params = context.params;
    io::ParticleData particles;
    packing::Generation generation;
    if (context.inputs.empty()) {
      packing::RandomPackingSpec request;
      request.count = params.integer("count");
      request.solid_fraction = params.real("solid_fraction");
      request.sizes = packing::SizeDistribution(params.real("diameter_min"), params.real("diameter_median"),
                                                params.real("diameter_max"));
      request.seed = static_cast<std::uint64_t>(params.integer("seed"));
      request.density = params.real("density");
      request.max_attempts = params.integer("max_attempts");
      request.shape = params.string("shape");
      request.cluster = {params.real("cluster_central_radius"), params.real("cluster_satellite_radius"),
                         params.real("cluster_satellite_distance")};
      if (request.shape != "sphere" && request.shape != "cluster7")
        throw bad_input(params.source() + ": key 'shape': expected sphere or cluster7, found '" + request.shape + "'");
      spdlog::info("placing {} {} at solid fraction {}", request.count,
                   request.shape == "sphere" ? "spheres" : "octahedral clusters", request.solid_fraction);
      particles = packing::make_random_packing(request);
      generation = {"random", packing::SizeDistribution::name(), params.integer("seed")};
    } else {
      const auto& input = context.inputs.front();
      std::string format = params.string("input_format");
      if (format == "auto") format = input.extension() == ".csv" ? "csv" : "lammps";
      if (format == "csv") {
        if (!(params.real("density") > 0)) throw bad_input("key 'density': must be positive");
        particles = packing::read_particle_csv(input, params.real_list("cell"), params.real("density"));
      } else if (format == "lammps") {
        particles = packing::read_lammps_data(input);
      } else {
        throw bad_input(params.source() + ": key 'input_format': expected csv, lammps or auto, found '" + format + "'");
      }
      generation = {format, "", 0};
      const auto overlaps = packing::find_overlaps(particles);
      if (overlaps.overlapping_pairs > 0)
        spdlog::warn("{} overlapping pairs; largest overlap {:.3g} of the smaller radius (rows {} and {})",
                     overlaps.overlapping_pairs, overlaps.max_relative_overlap, overlaps.first, overlaps.second);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    packing::write_packing_file(context.output, particles, generation, context.provenance, wall);
    spdlog::info("wrote {} ({} particles, solid fraction {:.4f}, {:.2f} s)", context.output.string(), particles.size(),
                 packing::solid_fraction(particles), wall);
  });
}
