// CSV and LAMMPS data imports; the LAMMPS export reads back to the same packing.
#include <gtest/gtest.h>
#include <graintrace_test/scratch.hpp>

#include <filesystem>
#include <cmath>
#include <fstream>
#include <functional>

#include "graintrace/core/error.hpp"
#include "graintrace/packing/import.hpp"
#include "graintrace/packing/random_packing.hpp"

using namespace graintrace;

namespace {
std::filesystem::path scratch(const std::string& name, const std::string& text) {
  const auto& dir = graintrace::test::scratch_dir();
  std::ofstream(dir / name) << text;
  return dir / name;
}
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::bad_input);
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(Import, CsvTwoParticleScene) {
  const auto path = scratch("two.csv", "# a head-on pair\nx,y,z,radius,vx\n0.5e-3,1e-3,1e-3,1e-4,0.1\n1.0e-3,1e-3,1e-3,1e-4,-0.1\n");
  const auto p = packing::read_particle_csv(path, {2e-3, 2e-3, 2e-3}, 2650);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p.velocity[0], 0.1);
  EXPECT_DOUBLE_EQ(p.velocity[3], -0.1);
  EXPECT_DOUBLE_EQ(p.position[3], 1.0e-3);
  EXPECT_NEAR(p.mass[0], 2650 * 4.0 / 3.0 * M_PI * 1e-12, 1e-22);
}

TEST(Import, CsvWrapsPositionsIntoTheCell) {
  const auto path = scratch("wrap.csv", "x,y,z,radius\n-0.5e-3,2.5e-3,1e-3,1e-4\n");
  const auto p = packing::read_particle_csv(path, {2e-3, 2e-3, 2e-3}, 2650);
  EXPECT_NEAR(p.position[0], 1.5e-3, 1e-18);
  EXPECT_NEAR(p.position[1], 0.5e-3, 1e-18);
}

TEST(Import, CsvErrorsNameLineAndColumn) {
  const auto bad = scratch("bad.csv", "x,y,z,radius\n1,2,3,abc\n");
  const auto m = error_of([&] { (void)packing::read_particle_csv(bad, {5, 5, 5}, 2650); });
  EXPECT_NE(m.find("bad.csv:2: column radius"), std::string::npos) << m;
  const auto unknown = scratch("unknown.csv", "x,y,z,radius,colour\n");
  EXPECT_NE(error_of([&] { (void)packing::read_particle_csv(unknown, {5, 5, 5}, 2650); }).find("colour"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)packing::read_particle_csv(bad, {}, 2650); }).find("key 'cell'"), std::string::npos);
}

TEST(Import, LammpsExportReadsBackExactly) {
  packing::RandomPackingSpec spec;
  spec.count = 100;
  auto p = packing::make_random_packing(spec);
  p.velocity[4] = 0.25;
  p.angular_velocity[7] = -3;
  const auto path = scratch("packing.data", packing::lammps_data_text(p));
  const auto q = packing::read_lammps_data(path);
  EXPECT_EQ(q.id, p.id);
  EXPECT_EQ(q.radius, p.radius);
  EXPECT_EQ(q.position, p.position);
  EXPECT_EQ(q.velocity, p.velocity);
  EXPECT_EQ(q.angular_velocity, p.angular_velocity);
  EXPECT_EQ(q.cell, p.cell);
  EXPECT_EQ(q.density, p.density);
}

TEST(Import, LammpsTriclinicBoxAndOffsetOrigin) {
  const auto path = scratch("tri.data",
                            "title\n\n1 atoms\n1 atom types\n\n-1 1 xlo xhi\n0 3 ylo yhi\n0 4 zlo zhi\n0.5 0.25 0.125 xy xz yz\n\n"
                            "Atoms # sphere\n\n1 1 0.2 1000 0 1 1\n");
  const auto p = packing::read_lammps_data(path);
  EXPECT_EQ(p.cell, (std::array<double, 9>{2, 0.5, 0.25, 0, 3, 0.125, 0, 0, 4}));
  EXPECT_DOUBLE_EQ(p.position[0], 1.0);  // x - xlo
  EXPECT_DOUBLE_EQ(p.radius[0], 0.1);
}

TEST(Import, LammpsErrorsNameTheLine) {
  const auto short_line = scratch("short.data", "t\n\n1 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n1 1 0.1 1000 0.5\n");
  const auto m = error_of([&] { (void)packing::read_lammps_data(short_line); });
  EXPECT_NE(m.find("short.data:10"), std::string::npos) << m;
  const auto no_box = scratch("nobox.data", "t\n\n1 atoms\n\nAtoms\n\n1 1 0.1 1000 0.5 0.5 0.5\n");
  EXPECT_NE(error_of([&] { (void)packing::read_lammps_data(no_box); }).find("box"), std::string::npos);
}
