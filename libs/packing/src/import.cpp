#include "graintrace/packing/import.hpp"

#include <Eigen/Dense>
#include <charconv>
#include <cmath>
#include <limits>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "graintrace/core/error.hpp"
#include "graintrace/core/params.hpp"

namespace graintrace::packing {

namespace {

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(line);
  while (std::getline(in, part, separator)) {
    const auto first = part.find_first_not_of(" \t\r");
    const auto last = part.find_last_not_of(" \t\r");
    parts.push_back(first == std::string::npos ? "" : part.substr(first, last - first + 1));
  }
  return parts;
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line.substr(0, line.find('#')));
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

double parse_number(const std::string& text, const std::string& where) {
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    throw bad_input(where + ": expected a finite number, found '" + text + "'");
  return value;
}

double sphere_mass(double density, double radius) {
  return density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

// Smallest distance between opposite faces of the cell H (columns are lattice vectors), m.
double smallest_face_width(const Eigen::Matrix3d& h) {
  const double volume = std::abs(h.determinant());
  double width = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
    width = std::min(width, volume / h.col((a + 1) % 3).cross(h.col((a + 2) % 3)).norm());
  return width;
}

std::ifstream open_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw bad_input(path.string() + ": cannot be read");
  return in;
}

}  // namespace

void wrap_positions(io::ParticleData& p) {
  const Eigen::Matrix3d cell = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p.cell.data());
  const Eigen::Matrix3d inverse = cell.inverse();
  for (std::size_t k = 0; k < p.size(); ++k) {
    Eigen::Map<Eigen::Vector3d> x(&p.position[3 * k]);
    const Eigen::Vector3d s = inverse * x;
    const Eigen::Vector3d shift(std::floor(s[0]), std::floor(s[1]), std::floor(s[2]));
    if (!shift.isZero()) x -= cell * shift;  // positions inside the cell stay bit for bit
  }
}

io::ParticleData read_particle_csv(const std::filesystem::path& path, const std::vector<double>& cell, double density) {
  const std::string file = path.string();
  io::ParticleData p;
  if (cell.size() == 3)
    p.cell = {cell[0], 0, 0, 0, cell[1], 0, 0, 0, cell[2]};
  else if (cell.size() == 9)
    std::copy(cell.begin(), cell.end(), p.cell.begin());
  else
    throw bad_input("key 'cell': a CSV packing needs 3 edge lengths or the 9 values of H, found " +
                    std::to_string(cell.size()) + " values");
  const Eigen::Matrix3d h = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p.cell.data());
  if (!(h.determinant() > 0)) throw bad_input("key 'cell': the cell has no positive volume");
  const double cell_width = smallest_face_width(h);
  std::ifstream in = open_text(path);
  std::string line;
  std::map<std::string, std::size_t> column;
  std::size_t line_number = 0;
  const char* required[] = {"x", "y", "z", "radius"};
  const char* optional[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = file + ":" + std::to_string(line_number);
    if (line.find('\0') != std::string::npos) throw bad_input(where + ": binary content, expected CSV text");
    if (line.empty() || line.front() == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto fields = split(line, ',');
    if (column.empty()) {
      for (std::size_t k = 0; k < fields.size(); ++k) {
        bool known = false;
        for (const char* name : required) known = known || fields[k] == name;
        for (const char* name : optional) known = known || fields[k] == name;
        if (!known) throw bad_input(where + ": unknown column '" + fields[k] + "' (expected x, y, z, radius, vx, vy, vz, wx, wy, wz)");
        column[fields[k]] = k;
      }
      for (const char* name : required)
        if (!column.count(name)) throw bad_input(where + ": header lacks column '" + std::string(name) + "'");
      continue;
    }
    if (fields.size() != column.size())
      throw bad_input(where + ": " + std::to_string(fields.size()) + " fields, expected " + std::to_string(column.size()));
    const std::size_t k = p.size();
    p.resize(k + 1);
    p.id[k] = static_cast<std::int64_t>(k);
    auto value = [&](const char* name) {
      const auto it = column.find(name);
      return it == column.end() ? 0.0 : parse_number(fields[it->second], where + ": column " + name);
    };
    p.radius[k] = value("radius");
    if (!(p.radius[k] > 0)) throw bad_input(where + ": column radius: must be positive");
    // A truncated last number ("1.65e-04" cut to "1.6") reads as a whole, finite field: catch
    // it by plausibility, for the last line as for every other.
    if (!(2 * p.radius[k] < cell_width))
      throw bad_input(where + ": column radius: " + fields[column.at("radius")] + " m is not below half the cell width " +
                      format_real(cell_width / 2) + " m (truncated or mistyped number?)");
    const char* vectors[3][3] = {{"x", "y", "z"}, {"vx", "vy", "vz"}, {"wx", "wy", "wz"}};
    for (int a = 0; a < 3; ++a) {
      p.position[3 * k + a] = value(vectors[0][a]);
      p.velocity[3 * k + a] = value(vectors[1][a]);
      p.angular_velocity[3 * k + a] = value(vectors[2][a]);
    }
    p.mass[k] = sphere_mass(density, p.radius[k]);
  }
  if (p.size() == 0) throw bad_input(file + ": holds no particles");
  p.shapes = io::ShapeTable::single_sphere();
  p.density = density;
  wrap_positions(p);
  return p;
}

io::ParticleData read_lammps_data(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in = open_text(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (line.find('\0') != std::string::npos) throw bad_input(file + ": binary content, expected a LAMMPS data file");
    lines.push_back(line);
  }
  std::int64_t atoms = -1;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, tilt[3] = {0, 0, 0};  // xy xz yz
  bool have_box[3] = {false, false, false};
  std::size_t k = 1;  // line 0 is the title
  for (; k < lines.size(); ++k) {
    const auto w = words(lines[k]);
    const std::string where = file + ":" + std::to_string(k + 1);
    if (w.empty()) continue;
    if (w.size() == 2 && w[1] == "atoms") {
      atoms = static_cast<std::int64_t>(parse_number(w[0], where));
    } else if (w.size() == 4 && w[3].size() == 3 && w[3][1] == 'h' && w[2].size() == 3 && w[2][1] == 'l') {
      const int axis = w[2][0] - 'x';
      if (axis < 0 || axis > 2) throw bad_input(where + ": unknown box line");
      lo[axis] = parse_number(w[0], where);
      hi[axis] = parse_number(w[1], where);
      have_box[axis] = true;
    } else if (w.size() == 6 && w[3] == "xy") {
      for (int a = 0; a < 3; ++a) tilt[a] = parse_number(w[a], where);
    } else if (std::isalpha(static_cast<unsigned char>(w[0][0]))) {
      break;  // first section header
    }
  }
  if (atoms <= 0) throw bad_input(file + ": header lacks a positive 'N atoms' line");
  for (int a = 0; a < 3; ++a)
    if (!have_box[a] || !(hi[a] > lo[a])) throw bad_input(file + ": header lacks a valid box line for axis " + std::string(1, static_cast<char>('x' + a)));
  io::ParticleData p;
  p.resize(static_cast<std::size_t>(atoms));
  p.shapes = io::ShapeTable::single_sphere();
  // LAMMPS: a = (lx,0,0), b = (xy,ly,0), c = (xz,yz,lz); H has them as columns.
  p.cell = {hi[0] - lo[0], tilt[0], tilt[1], 0, hi[1] - lo[1], tilt[2], 0, 0, hi[2] - lo[2]};
  std::map<std::int64_t, std::size_t> row_of;
  bool have_atoms = false;
  std::string section;
  for (; k < lines.size(); ++k) {
    const auto w = words(lines[k]);
    const std::string where = file + ":" + std::to_string(k + 1);
    if (w.empty()) continue;
    if (std::isalpha(static_cast<unsigned char>(w[0][0]))) {
      section = w[0];
      have_atoms = have_atoms || section == "Atoms";
      continue;
    }
    if (section == "Atoms") {
      if (w.size() != 7 && w.size() != 10)
        throw bad_input(where + ": Atoms line has " + std::to_string(w.size()) +
                        " fields, expected 7 or 10 (atom_style sphere: id type diameter density x y z [ix iy iz])");
      const auto id = static_cast<std::int64_t>(parse_number(w[0], where + ": id"));
      if (row_of.count(id)) throw bad_input(where + ": atom id " + w[0] + " appears twice");
      const std::size_t row = row_of.size();
      if (row >= p.size()) throw bad_input(where + ": more atoms than the header's " + std::to_string(atoms));
      row_of[id] = row;
      p.id[row] = id - 1;  // LAMMPS counts from 1, graintrace from 0
      const double diameter = parse_number(w[2], where + ": diameter");
      const double density = parse_number(w[3], where + ": density");
      if (!(diameter > 0) || !(density > 0)) throw bad_input(where + ": diameter and density must be positive");
      if (p.density == 0) p.density = density;
      if (std::abs(density - p.density) > 1e-9 * p.density)
        throw bad_input(where + ": density " + w[3] + " differs from the first atom's; graintrace uses one material");
      p.radius[row] = diameter / 2;
      p.mass[row] = sphere_mass(density, p.radius[row]);
      for (int a = 0; a < 3; ++a) p.position[3 * row + a] = parse_number(w[4 + a], where) - lo[a];
    } else if (section == "Velocities") {
      if (w.size() != 7)
        throw bad_input(where + ": Velocities line has " + std::to_string(w.size()) + " fields, expected 7 (id vx vy vz wx wy wz)");
      const auto id = static_cast<std::int64_t>(parse_number(w[0], where + ": id"));
      const auto it = row_of.find(id);
      if (it == row_of.end()) throw bad_input(where + ": velocity for unknown atom id " + w[0]);
      for (int a = 0; a < 3; ++a) {
        p.velocity[3 * it->second + a] = parse_number(w[1 + a], where);
        p.angular_velocity[3 * it->second + a] = parse_number(w[4 + a], where);
      }
    }  // other sections (Masses, ...) are not needed for spheres of one material
  }
  if (!have_atoms || row_of.size() != p.size())
    throw bad_input(file + ": Atoms section holds " + std::to_string(row_of.size()) + " atoms, header says " +
                    std::to_string(atoms));
  wrap_positions(p);
  return p;
}

std::string lammps_data_text(const io::ParticleData& p) {
  const auto& h = p.cell;  // row-major
  if (h[3] != 0 || h[6] != 0 || h[7] != 0)
    throw bad_input("cell: LAMMPS needs a along x and b in the xy plane (H lower entries zero)");
  for (std::size_t s = 0; s < p.shapes.name.size(); ++s)
    if (p.shapes.sphere_offset[s + 1] - p.shapes.sphere_offset[s] != 1)
      throw bad_input("shapes: only single-sphere shapes can be written as LAMMPS atom_style sphere");
  std::ostringstream out;
  out << "LAMMPS data file written by graintrace (atom_style sphere, units si)\n\n"
      << p.size() << " atoms\n1 atom types\n\n"
      << "0 " << format_real(h[0]) << " xlo xhi\n0 " << format_real(h[4]) << " ylo yhi\n0 " << format_real(h[8])
      << " zlo zhi\n";
  if (h[1] != 0 || h[2] != 0 || h[5] != 0)
    out << format_real(h[1]) << " " << format_real(h[2]) << " " << format_real(h[5]) << " xy xz yz\n";
  out << "\nAtoms # sphere\n\n";
  for (std::size_t k = 0; k < p.size(); ++k)
    out << p.id[k] + 1 << " 1 " << format_real(2 * p.radius[k]) << " " << format_real(p.density) << " "
        << format_real(p.position[3 * k]) << " " << format_real(p.position[3 * k + 1]) << " "
        << format_real(p.position[3 * k + 2]) << "\n";
  out << "\nVelocities\n\n";
  for (std::size_t k = 0; k < p.size(); ++k)
    out << p.id[k] + 1 << " " << format_real(p.velocity[3 * k]) << " " << format_real(p.velocity[3 * k + 1]) << " "
        << format_real(p.velocity[3 * k + 2]) << " " << format_real(p.angular_velocity[3 * k]) << " "
        << format_real(p.angular_velocity[3 * k + 1]) << " " << format_real(p.angular_velocity[3 * k + 2]) << "\n";
  return out.str();
}

}  // namespace graintrace::packing

#include "graintrace/core/version.hpp"
#include "graintrace/io/atomic.hpp"
#include "graintrace/io/provenance.hpp"
#include "graintrace/io/schema.hpp"
#include "graintrace/packing/random_packing.hpp"
#include "graintrace/packing/size_distribution.hpp"

namespace graintrace::packing {

void check_plausible(const io::ParticleData& particles, const std::string& source) {
  const Eigen::Matrix3d h = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(particles.cell.data());
  if (!h.allFinite() || !(h.determinant() > 0)) throw bad_input(source + ": the cell is not finite or has no positive volume");
  const double width = smallest_face_width(h);
  for (std::size_t k = 0; k < particles.size(); ++k) {
    const double r = particles.radius[k];
    if (!(r > 0) || !(2 * r < width))
      throw bad_input(source + ": particle id " + std::to_string(particles.id[k]) + " has radius " + format_real(r) +
                      " m, not in (0, half the cell width " + format_real(width / 2) + " m)");
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(particles.position[3 * k + a]) || !std::isfinite(particles.velocity[3 * k + a]) ||
          !std::isfinite(particles.angular_velocity[3 * k + a]))
        throw bad_input(source + ": particle id " + std::to_string(particles.id[k]) +
                        " has a non-finite position or velocity");
  }
  const double fraction = sphere_solid_fraction(particles);
  if (!(fraction <= 1))
    throw bad_input(source + ": solid fraction " + format_real(fraction) +
                    " is above 1 (radii or cell wrong: truncated or mistyped numbers?)");
}

void write_packing_file(const std::filesystem::path& path, const io::ParticleData& particles,
                        const Generation& generation, const Provenance& provenance, double wall_seconds) {
  check_plausible(particles, provenance.inputs.empty() ? path.string() : provenance.inputs.front().first);
  io::AtomicOutput output(path);
  {
    io::File file = io::File::create(output.temp_path());
    const io::Group root = file.root();
    io::stamp(root, io::schema("graintrace.packing"), provenance.program, provenance.version);
    io::write_particles(root, particles);
    const io::Group group = root.create_group("generation");
    group.set_attribute("method", generation.method);
    group.set_attribute("solid_fraction", sphere_solid_fraction(particles));
    group.set_attribute("size_distribution", generation.size_distribution);
    group.set_attribute("seed", generation.seed);
    std::vector<double> diameters;
    for (double r : particles.radius) diameters.push_back(2 * r);
    group.set_attribute("diameter_mass_median", mass_median(diameters));
    io::write_provenance(root, provenance, wall_seconds);
    file.close();
  }
  output.commit();
}

}  // namespace graintrace::packing
