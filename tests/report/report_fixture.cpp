#include "report_fixture.hpp"

#include <gtest/gtest.h>
#include <graintrace_test/scratch.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "graintrace/core/app.hpp"
#include "graintrace/io/provenance.hpp"
#include "graintrace/io/schema.hpp"

namespace graintrace::report_test {

const std::filesystem::path& scratch_dir() { return graintrace::test::scratch_dir(); }


ProgramResult run_program(const std::string& args) {
  const auto err = scratch_dir() / "stderr.txt";
  const std::string command = "cd " + scratch_dir().string() + " && " + GT_BIN_DIR + "/" + args +
                              " --log-level error 2> " + err.string() + " > /dev/null";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(err)};
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

io::Group ensure_group(const io::Group& root, const std::string& path) {
  if (path == "/" || path.empty()) return root.open_group("/");
  std::string partial;
  std::size_t start = path.front() == '/' ? 1 : 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const std::string name = path.substr(start, end - start);
    const std::string next = partial + "/" + name;
    if (!root.has(next)) {
      if (partial.empty()) (void)root.create_group(name);
      else (void)root.open_group(partial).create_group(name);
    }
    partial = next;
    start = end + 1;
  }
  return root.open_group(partial);
}

void write_kind(const std::filesystem::path& path, const std::string& kind,
                const std::function<void(const io::Group& root)>& body, const std::map<std::string, hsize_t>& dims,
                const std::string& parameters) {
  io::File file = io::File::create(path);
  const io::Group root = file.root();
  const io::Schema& schema = io::schema(kind);
  io::stamp(root, schema, "report_fixture", "test");
  body(root);
  Provenance provenance;
  provenance.program = "report_fixture";
  provenance.version = "test";
  provenance.parameters = parameters;
  io::write_provenance(root, provenance, 0.0);
  for (const auto& rule : schema.groups) {
    if (!rule.required || rule.path.find('*') != std::string::npos) continue;
    const io::Group g = ensure_group(root, rule.path);
    for (const auto& a : rule.attributes) {
      if (g.has_attribute(a.name)) continue;
      std::size_t n = 1;
      if (!a.shape.empty()) n = std::isdigit(static_cast<unsigned char>(a.shape[0].front())) ? std::stoul(a.shape[0]) : 1;
      if (a.dtype == io::Dtype::string && !a.shape.empty()) g.set_attribute(a.name, std::vector<std::string>(n, ""));
      else if (a.dtype == io::Dtype::string) g.set_attribute(a.name, std::string());
      else if (a.dtype == io::Dtype::float64 && !a.shape.empty()) g.set_attribute(a.name, std::vector<double>(n, 0.0));
      else if (a.dtype == io::Dtype::float64) g.set_attribute(a.name, 0.0);
      else if (!a.shape.empty()) g.set_attribute(a.name, std::vector<std::int64_t>(n, 0));
      else g.set_attribute(a.name, std::int64_t{0});
    }
  }
  for (const auto& rule : schema.datasets) {
    if (!rule.required || rule.path.find('*') != std::string::npos || root.has(rule.path)) continue;
    io::Shape shape;
    for (const auto& symbol : rule.shape) {
      if (std::isdigit(static_cast<unsigned char>(symbol.front()))) shape.push_back(std::stoull(symbol));
      else {
        const auto it = dims.find(symbol);
        shape.push_back(it == dims.end() ? 0 : it->second);
      }
    }
    hsize_t count = 1;
    for (auto d : shape) count *= d;
    const auto slash = rule.path.rfind('/');
    const io::Group parent = slash == 0 ? root.open_group("/") : ensure_group(root, rule.path.substr(0, slash));
    const std::string name = rule.path.substr(slash + 1);
    switch (rule.dtype) {
      case io::Dtype::float64: parent.write(name, std::vector<double>(count, 0.0), shape, rule.unit); break;
      case io::Dtype::int64: parent.write(name, std::vector<std::int64_t>(count, 0), shape, rule.unit); break;
      case io::Dtype::int32: parent.write(name, std::vector<std::int32_t>(count, 0), shape, rule.unit); break;
      case io::Dtype::uint8: parent.write(name, std::vector<std::uint8_t>(count, 0), shape, rule.unit); break;
      case io::Dtype::string: parent.write_strings(name, std::vector<std::string>(count, ""), rule.unit); break;
    }
  }
  file.close();
}

void replace_series(const std::filesystem::path& path, const std::vector<Sample>& samples) {
  io::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  io::Group root(io::Handle(H5Gopen2(file.id(), "/", H5P_DEFAULT), H5Gclose), path.string(), "/");
  const io::Group series = root.open_group("series");
  for (const auto& name : series.children()) H5Ldelete(series.id(), name.c_str(), H5P_DEFAULT);
  const hsize_t t = samples.size();
  std::vector<std::int64_t> step, contacts;
  std::vector<double> time, strain, stress, p, q, e, z, z0, ke, el, zero, fw, ub, in;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Sample& s = samples[k];
    step.push_back(static_cast<std::int64_t>(100 * k));
    contacts.push_back(10);
    time.push_back(0.001 * static_cast<double>(k));
    strain.insert(strain.end(), {-s.axial, s.lateral, s.lateral});
    stress.insert(stress.end(), s.stress.begin(), s.stress.end());
    p.push_back((s.stress[0] + s.stress[1] + s.stress[2]) / 3);
    q.push_back(s.stress[0] - 0.5 * (s.stress[1] + s.stress[2]));
    e.push_back(s.void_ratio);
    z.push_back(4.5);
    z0.push_back(4.6);
    ke.insert(ke.end(), {s.kinetic, 0.5 * s.kinetic});
    el.push_back(s.elastic);
    zero.push_back(0.0);
    fw.push_back(s.friction_work);
    ub.push_back(s.unbalanced);
    in.push_back(s.inertial);
  }
  series.write("step", step, {t}, "");
  series.write("time", time, {t}, "s");
  series.write("strain", strain, {t, 3}, "1");
  series.write("stress", stress, {t, 6}, "Pa");
  series.write("pressure", p, {t}, "Pa");
  series.write("deviator_stress", q, {t}, "Pa");
  series.write("void_ratio", e, {t}, "1");
  series.write("coordination", z, {t}, "1");
  series.write("coordination_no_rattlers", z0, {t}, "1");
  series.write("contact_count", contacts, {t}, "");
  series.write("kinetic_energy", ke, {t, 2}, "J");
  series.write("elastic_energy", el, {t}, "J");
  series.write("boundary_work", zero, {t}, "J");
  series.write("friction_work", fw, {t}, "J");
  series.write("damping_work", zero, {t}, "J");
  series.write("rescale_work", zero, {t}, "J");
  series.write("energy_balance_error", zero, {t}, "J");
  series.write("unbalanced_force_ratio", ub, {t}, "1");
  series.write("inertial_number", in, {t}, "1");
  series.write("sliding_fraction", zero, {t}, "1");
  series.write("servo_work", zero, {t}, "J");
}

}  // namespace graintrace::report_test
