// Schema checks: each mismatch gives one error naming file, dataset or attribute, found and expected.
#include <graintrace_test/sample_state.hpp>

#include <gtest/gtest.h>
#include <graintrace_test/scratch.hpp>

#include <filesystem>
#include <fstream>
#include <functional>

#include "graintrace/core/error.hpp"
#include "graintrace/io/h5.hpp"
#include "graintrace/io/particles.hpp"
#include "graintrace/io/provenance.hpp"
#include "graintrace/io/schema.hpp"

using namespace graintrace;

namespace {
using graintrace::test::scratch;

// Writes a packing, letting `tamper` change the root before provenance is added.
std::string write_packing(const std::string& name, const std::function<void(const io::Group&, io::ParticleData&)>& tamper,
                          const std::string& kind = "graintrace.packing") {
  const auto path = scratch(name);
  io::ParticleData p;
  p.resize(2);
  p.cell = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  p.shapes = io::ShapeTable::single_sphere();
  p.density = 2650;
  p.radius = {0.1, 0.1};
  p.mass = {1, 1};
  io::File file = io::File::create(path);
  const io::Group root = file.root();
  io::stamp(root, io::schema(kind), "test", "v0");
  tamper(root, p);
  io::write_particles(root, p);
  const io::Group generation = root.create_group("generation");
  generation.set_attribute("method", std::string("random"));
  generation.set_attribute("solid_fraction", 0.3);
  io::write_provenance(root, Provenance{}, 0);
  file.close();
  return path.string();
}

std::string open_error(const std::string& path, const std::string& kind = "graintrace.packing") {
  try {
    (void)io::open_checked(path, {kind});
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::bad_input);
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(Schema, EveryKindParsesAndListsItsDatasets) {
  for (const auto& name : io::schema_names()) {
    const auto& kind = io::schema(name);
    EXPECT_GT(kind.version, 0) << name;
    EXPECT_FALSE(kind.datasets.empty() && kind.groups.empty()) << name;
  }
  EXPECT_NE(std::find(io::schema_names().begin(), io::schema_names().end(), "graintrace.state"), io::schema_names().end());
}

TEST(Schema, ValidFileOpens) {
  const auto path = write_packing("valid.h5", [](const io::Group&, io::ParticleData&) {});
  EXPECT_EQ(open_error(path), "no error");
}

TEST(Schema, OtherKindIsRefusedWithBothNames) {
  const auto path = write_packing("kind.h5", [](const io::Group&, io::ParticleData&) {});
  const auto message = open_error(path, "graintrace.state");
  EXPECT_NE(message.find("kind.h5"), std::string::npos) << message;
  EXPECT_NE(message.find("graintrace.packing version 1"), std::string::npos) << message;
  EXPECT_NE(message.find("expected graintrace.state version 2"), std::string::npos) << message;
}

TEST(Schema, OtherVersionIsRefused) {
  const auto path = write_packing("version.h5", [](const io::Group& root, io::ParticleData&) {
    root.set_attribute("schema_version", std::int64_t{99});
  });
  const auto message = open_error(path);
  EXPECT_NE(message.find("version 99"), std::string::npos) << message;
}

TEST(Schema, MissingDatasetIsNamed) {
  const auto path = scratch("missing.h5").string();
  {
    io::File file = io::File::create(path);
    const io::Group root = file.root();
    io::stamp(root, io::schema("graintrace.packing"), "test", "v0");
    io::write_provenance(root, Provenance{}, 0);
    root.create_group("generation").set_attribute("method", std::string("x"));
    root.open_group("generation").set_attribute("solid_fraction", 0.1);
    root.create_group("particles").create_group("all").create_group("box").set_attribute("dimension", std::int64_t{3});
    root.open_group("particles/all/box").set_attribute("boundary", std::vector<std::string>{"periodic", "periodic", "periodic"});
    file.close();
  }
  const auto message = open_error(path);
  EXPECT_NE(message.find("dataset /particles/all/box/edges is missing"), std::string::npos) << message;
}

TEST(Schema, WrongShapeNamesFoundAndExpected) {
  const auto path = write_packing("shape.h5", [](const io::Group& root, io::ParticleData&) {
    (void)root.create_group("extra");  // harmless: unknown groups are allowed
  });
  EXPECT_EQ(open_error(path), "no error");
  // A contact table whose rows disagree with the others (C bound by the first dataset).
  const auto bad = scratch("shape2.h5").string();
  {
    io::File file = io::File::create(bad);
    const io::Group root = file.root();
    io::stamp(root, io::schema("graintrace.state"), "test", "v0");
    io::ParticleData p;
    p.resize(2);
    p.shapes = io::ShapeTable::single_sphere();
    io::write_particles(root, p);
    const io::Group cell = root.create_group("cell");
    cell.write("velocity_gradient", std::vector<double>(9, 0.0), {3, 3}, "s-1");
    cell.write("reference_edges", std::vector<double>(9, 1.0), {3, 3}, "m");
    const io::Group contacts = root.create_group("contacts");
    contacts.write("particle_id", std::vector<std::int64_t>{0, 1, 0, 1}, {2, 2}, "");
    contacts.write("sub_sphere", std::vector<std::int32_t>(4, 0), {2, 2}, "");
    contacts.write("image", std::vector<std::int32_t>(6, 0), {2, 3}, "");
    contacts.write("normal", std::vector<double>(6, 0.0), {2, 3}, "1");
    contacts.write("overlap", std::vector<double>(2, 0.0), {2}, "m");
    contacts.write("normal_force", std::vector<double>(2, 0.0), {2}, "N");
    contacts.write("tangential_force", std::vector<double>(9, 0.0), {3, 3}, "N");  // 3 rows, C = 2
    contacts.write("sliding", std::vector<std::uint8_t>(2, 0), {2}, "");
    graintrace::io::testing::write_sample_contact_law(root, 2);
    const io::Group sim = root.create_group("simulation");
    for (const char* name : {"stage", "contact_model"}) sim.set_attribute(name, std::string("x"));
    sim.set_attribute("step", std::int64_t{0});
    sim.set_attribute("time", 0.0);
    io::write_provenance(root, Provenance{}, 0);
    file.close();
  }
  const auto message = open_error(bad, "graintrace.state");
  EXPECT_NE(message.find("dataset /contacts/tangential_force has shape [3, 3]"), std::string::npos) << message;
  EXPECT_NE(message.find("expected [C, 3] with C = 2"), std::string::npos) << message;
}

TEST(Schema, WrongUnitAndTypeAreNamed) {
  const auto unit = write_packing("unit.h5", [](const io::Group&, io::ParticleData&) {}, "graintrace.packing");
  EXPECT_EQ(open_error(unit), "no error");
  const auto path = scratch("dtype.h5").string();
  {
    io::File file = io::File::create(path);
    const io::Group root = file.root();
    io::stamp(root, io::schema("graintrace.packing"), "test", "v0");
    const io::Group box = root.create_group("particles").create_group("all").create_group("box");
    box.set_attribute("dimension", std::int64_t{3});
    box.set_attribute("boundary", std::vector<std::string>{"periodic", "periodic", "periodic"});
    box.write("edges", std::vector<std::int64_t>(9, 1), {3, 3}, "m");  // integers where reals belong
    root.create_group("generation").set_attribute("method", std::string("x"));
    root.open_group("generation").set_attribute("solid_fraction", 0.1);
    io::write_provenance(root, Provenance{}, 0);
    file.close();
  }
  const auto message = open_error(path);
  EXPECT_NE(message.find("dataset /particles/all/box/edges has type int64, expected float64"), std::string::npos) << message;
}

TEST(Schema, TruncatedFileIsRefused) {
  const auto good = write_packing("whole.h5", [](const io::Group&, io::ParticleData&) {});
  const auto truncated = scratch("truncated.h5");
  const auto size = std::filesystem::file_size(good);
  {
    std::ifstream in(good, std::ios::binary);
    std::string bytes(size / 2, '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(truncated, std::ios::binary) << bytes;
  }
  const auto message = open_error(truncated.string());
  EXPECT_NE(message.find("truncated.h5"), std::string::npos) << message;
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
}

TEST(Schema, NotHdf5IsRefused) {
  const auto path = scratch("text.h5");
  std::ofstream(path) << "not hdf5\n";
  const auto message = open_error(path.string());
  EXPECT_NE(message.find("not a readable HDF5 file"), std::string::npos) << message;
}
