// gt-inspect FILE: validate a graintrace HDF5 file against its schema and print its kind,
// provenance, datasets and a physical summary. --export-lammps OUT writes a packing or state
// as a LAMMPS data file (atom_style sphere) so LAMMPS can run the same scene.
#include <Eigen/Dense>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "graintrace/core/app.hpp"
#include "graintrace/core/error.hpp"
#include "graintrace/core/params.hpp"
#include "graintrace/io/atomic.hpp"
#include "graintrace/io/particles.hpp"
#include "graintrace/io/provenance.hpp"
#include "graintrace/io/schema.hpp"
#include "graintrace/packing/import.hpp"
#include "graintrace/packing/random_packing.hpp"
#include "graintrace/packing/size_distribution.hpp"

using namespace graintrace;

namespace {

std::string shape_text(const io::Shape& shape) {
  std::string text = "[";
  for (std::size_t k = 0; k < shape.size(); ++k) text.append(k ? ", " : "").append(std::to_string(shape[k]));
  return text + "]";
}

void print_particles_summary(const io::ParticleData& p) {
  const Eigen::Matrix3d cell = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p.cell.data());
  const double solid = packing::sphere_solid_fraction(p);
  std::vector<double> diameters;
  for (double r : p.radius) diameters.push_back(2 * r);
  std::vector<double> sorted = diameters;
  std::sort(sorted.begin(), sorted.end());
  std::cout << "summary:\n"
            << "  particles: " << p.size() << "\n"
            << "  shapes: " << p.shapes.name.size() << " (";
  for (std::size_t s = 0; s < p.shapes.name.size(); ++s) std::cout << (s ? ", " : "") << p.shapes.name[s];
  std::cout << ")\n"
            << "  cell_lengths_m: [" << format_real(cell.col(0).norm()) << ", " << format_real(cell.col(1).norm())
            << ", " << format_real(cell.col(2).norm()) << "]\n"
            << "  cell_volume_m3: " << format_real(std::abs(cell.determinant())) << "\n"
            << "  solid_fraction: " << format_real(solid) << "\n"
            << "  void_ratio: " << format_real(1 / solid - 1) << "\n";
  if (!sorted.empty())
    std::cout << "  diameter_min_m: " << format_real(sorted.front()) << "\n"
              << "  diameter_median_by_number_m: " << format_real(sorted[sorted.size() / 2]) << "\n"
              << "  diameter_median_by_mass_m: " << format_real(packing::mass_median(diameters)) << "\n"
              << "  diameter_max_m: " << format_real(sorted.back()) << "\n";
  const auto overlaps = packing::find_overlaps(p);
  std::cout << "  overlapping_pairs: " << overlaps.overlapping_pairs << "\n"
            << "  max_overlap_over_radius: " << format_real(overlaps.max_relative_overlap) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string export_lammps;
  AppSpec spec;
  spec.name = "gt-inspect";
  spec.summary = "Validate a graintrace HDF5 file and print its schema, provenance and a summary";
  spec.min_inputs = 1;
  spec.max_inputs = 1;
  spec.needs_output = false;
  spec.extra_options = [&](CLI::App& cli) {
    cli.add_option("--export-lammps", export_lammps, "write a packing or state as a LAMMPS data file");
  };
  return run_app(argc, argv, spec, [&](AppContext& context) {
    const std::string path = context.inputs.front().string();
    const io::File file = io::File::open_read(path);
    const io::Stamp stamp = io::read_stamp(file);
    const auto names = io::schema_names();
    if (std::find(names.begin(), names.end(), stamp.name) == names.end())
      throw bad_input(path + ": attribute /schema is " + stamp.name + ", which this build does not know");
    const io::Schema& kind = io::schema(stamp.name);
    io::validate(file, kind);
    const io::Group root = file.root();
    std::cout << "file: " << path << "\n"
              << "schema: " << kind.name << "\n"
              << "schema_version: " << kind.version << "\n"
              << "valid: true\n";
    const Provenance prov = io::read_provenance(root);
    std::cout << "provenance:\n  program: " << prov.program << "\n  version: " << prov.version
              << "\n  fingerprint: \"" << prov.fingerprint << "\"\n  inputs:\n";
    for (const auto& [input, hash] : prov.inputs) std::cout << "    - {path: \"" << input << "\", sha256: " << hash << "}\n";
    std::cout << "  parameters:\n";
    std::string line;
    std::istringstream parameters(prov.parameters);
    while (std::getline(parameters, line)) std::cout << "    " << line << "\n";
    std::cout << "  run:\n    command_line: \"" << prov.run_command_line << "\"\n    host: " << prov.run_host
              << "\n    started_utc: " << prov.run_started_utc << "\n";
    std::cout << "datasets:\n";
    for (const auto& rule : kind.datasets) {
      if (!root.is_dataset(rule.path)) continue;
      std::cout << "  " << rule.path << ": {dtype: " << io::dtype_name(root.dataset_dtype(rule.path))
                << ", shape: " << shape_text(root.dataset_shape(rule.path)) << ", unit: \"" << rule.unit << "\"}\n";
    }
    const bool has_particles = root.has("particles/all/position");
    if (has_particles) {
      const io::ParticleData particles = io::read_particles(root);
      print_particles_summary(particles);
      if (!export_lammps.empty()) {
        io::write_text_atomically(export_lammps, packing::lammps_data_text(particles));
        std::cout << "exported: " << export_lammps << "\n";
      }
    } else if (!export_lammps.empty()) {
      throw bad_input(path + ": holds no particles to export (schema " + kind.name + ")");
    }
  });
}
