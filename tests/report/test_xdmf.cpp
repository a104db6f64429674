// gt-xdmf on a crafted triax file whose snapshot ids are not 0..N-1 in row order and whose
// contacts cross the periodic boundary: the XDMF parses, every HDF dataset it references
// exists with the declared dimensions, contact lines connect the right rows (or the image
// node at x_second + H n), the particles, contacts and cell are three temporal grids with
// fixed names, strain and step are field data, the final state is the last time step, the
// pvpython script is written, and the triax file is left untouched.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "graintrace/core/sha256.hpp"
#include "report_fixture.hpp"
#include "triax_fixture.hpp"
#include "xml_lite.hpp"

using namespace graintrace;
using namespace graintrace::report_test;

namespace {

fixture::FixtureSnapshot snapshot(const std::string& name, double strain, std::int64_t step, double shift) {
  fixture::FixtureSnapshot s;
  s.name = name;
  s.strain = strain;
  s.step = step;
  s.time = 0.001 * static_cast<double>(step);  // before the final state (1 s)
  s.cell = 10.0 * Eigen::Matrix3d::Identity();
  s.id = {5, 3, 9, 1};
  s.radius = {0.5, 0.6, 0.7, 0.8};
  s.position = {{1, 1, 0.3 + shift}, {1, 2, 0.3}, {1, 1, 9.5}, {9.6, 1, 9.5}};
  fixture::FixtureContact a;  // rows 1 and 0, no image
  a.first = 3;
  a.second = 5;
  a.normal_force = 2.0;
  fixture::FixtureContact b;  // 5 (row 0) with 9 (row 2) through the image below: z 9.5 - 10
  b.first = 5;
  b.second = 9;
  b.image = {0, 0, -1};
  b.normal_force = 3.0;
  fixture::FixtureContact c;  // 1 (row 3) with 9 (row 2) through the image to the right: x 1 + 10
  c.first = 1;
  c.second = 9;
  c.image = {1, 0, 0};
  c.normal_force = 4.0;
  s.contacts = {a, b, c};
  return s;
}

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

TEST(GtXdmf, ReferencesExistWithDeclaredDimensions) {
  fixture::TriaxFixture f;
  f.snapshots = {snapshot("0b", -0.0011, 110, 0.01), snapshot("0a", -0.001, 100, 0.0)};
  fixture::write_triax(scratch("tx.h5"), f);
  const std::string before = sha256_file(scratch("tx.h5"));
  const auto r = run_program("gt-xdmf -i tx.h5 -o view/tx.xdmf");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(sha256_file(scratch("tx.h5")), before);
  const auto root = xml::Parser(read_text(scratch("view/tx.xdmf"))).parse();
  ASSERT_EQ(root->name, "Xdmf");
  EXPECT_EQ(root->attributes.at("Version"), "3.0");

  // Three temporal grids with fixed names; time steps 0a, 0b (step order) and the final state
  // (step 1000, time 1 s, 8 particles, no contacts: no contacts grid at that step).
  const xml::Element& domain = *root->children.at(0);
  ASSERT_EQ(domain.children.size(), 3u);
  const std::vector<std::string> names = {"particles", "contacts", "cell"};
  const std::vector<std::size_t> steps = {3, 2, 3};
  for (std::size_t k = 0; k < 3; ++k) {
    const xml::Element& collection = *domain.children[k];
    SCOPED_TRACE(names[k]);
    EXPECT_EQ(collection.attributes.at("Name"), names[k]);
    EXPECT_EQ(collection.attributes.at("CollectionType"), "Temporal");
    ASSERT_EQ(collection.children.size(), steps[k]);
    double previous = -1;
    for (const auto& grid : collection.children) {
      EXPECT_EQ(grid->attributes.at("Name"), names[k]);  // block names do not change with time
      std::vector<const xml::Element*> time, attributes, topology;
      grid->collect("Time", time);
      grid->collect("Attribute", attributes);
      grid->collect("Topology", topology);
      ASSERT_EQ(time.size(), 1u);
      const double t = std::stod(time[0]->attributes.at("Value"));
      EXPECT_GT(t, previous);
      previous = t;
      // strain, step and time as field data (Center="Grid"), which every reader exposes
      std::map<std::string, std::string> fields;
      for (const auto* a : attributes)
        if (a->attributes.at("Center") == "Grid") fields[a->attributes.at("Name")] = words(a->children.at(0)->text).at(0);
      ASSERT_EQ(fields.size(), 3u);
      EXPECT_EQ(std::stod(fields.at("time")), t);
      ASSERT_EQ(topology.size(), 1u);
      ASSERT_EQ(topology[0]->children.size(), 1u) << "explicit connectivity";
      if (k == 0) {
        EXPECT_EQ(topology[0]->attributes.at("TopologyType"), "Polyvertex");
      }
      if (k == 2) {  // the cell as an outline of 12 lines, never a solid
        EXPECT_EQ(topology[0]->attributes.at("TopologyType"), "Polyline");
        EXPECT_EQ(topology[0]->attributes.at("NumberOfElements"), "12");
      }
      if (k != 1 && grid.get() == collection.children.back().get()) {
        EXPECT_EQ(t, 1.0);  // the last time step is the end of the run
        EXPECT_EQ(fields.at("step"), "1000");
        EXPECT_NEAR(std::stod(fields.at("axial_strain")), 0.01, 1e-12);
      }
      if (grid.get() == collection.children.front().get()) {
        EXPECT_EQ(fields.at("step"), "100");
        EXPECT_NEAR(std::stod(fields.at("axial_strain")), 0.001, 1e-12);
      }
    }
  }
  const std::string text = read_text(scratch("view/tx.xdmf"));
  EXPECT_EQ(text.find("Hexahedron"), std::string::npos);
  EXPECT_NE(text.find(">../tx.h5:/snapshots/0a/position<"), std::string::npos) << "triax file relative to the XDMF";
  EXPECT_NE(text.find(">tx.xdmf.h5:/final/cell_nodes<"), std::string::npos) << "sidecar by file name";
  EXPECT_NE(text.find("move the run folder as a whole"), std::string::npos);
  std::vector<const xml::Element*> items;
  root->collect("DataItem", items);

  std::size_t hdf_items = 0;
  for (const auto* item : items) {
    if (item->attributes.at("Format") != "HDF") continue;
    ++hdf_items;
    const std::string where = words(item->text).at(0);
    const auto colon = where.find(':');
    ASSERT_NE(colon, std::string::npos) << where;
    const auto file_path = scratch("view") / where.substr(0, colon);
    const std::string dataset = where.substr(colon + 1);
    SCOPED_TRACE(where);
    const io::File file = io::File::open_read(file_path);
    ASSERT_TRUE(file.root().is_dataset(dataset));
    const io::Shape shape = file.root().dataset_shape(dataset);
    const auto dims = words(item->attributes.at("Dimensions"));
    ASSERT_EQ(dims.size(), shape.size());
    for (std::size_t k = 0; k < dims.size(); ++k) EXPECT_EQ(std::stoull(dims[k]), shape[k]);
    const auto dtype = file.root().dataset_dtype(dataset);
    const std::string number = item->attributes.at("NumberType");
    const int precision = std::stoi(item->attributes.at("Precision"));
    if (dtype == io::Dtype::float64) { EXPECT_TRUE(number == "Float" && precision == 8); }
    if (dtype == io::Dtype::int64) { EXPECT_TRUE(number == "Int" && precision == 8); }
    if (dtype == io::Dtype::uint8) { EXPECT_TRUE(number == "UChar" && precision == 1); }
  }
  // particles: connectivity + geometry + 4; contacts: connectivity + nodes + 3; cell: corners
  EXPECT_EQ(hdf_items, 3u * 6 + 2u * 5 + 3u * 1);
  EXPECT_TRUE(std::filesystem::exists(scratch("view/tx.xdmf.h5")));

  // Connectivity of 0a: rows by id (5 -> 0, 3 -> 1, 9 -> 2, 1 -> 3); crossing contacts end
  // at image nodes 4 and 5 placed at x_9 + H n.
  const io::File side = io::File::open_read(scratch("view/tx.xdmf.h5"));
  const auto connectivity = side.root().read<std::int64_t>("snapshots/0a/connectivity");
  EXPECT_EQ(connectivity, (std::vector<std::int64_t>{1, 0, 0, 4, 3, 5}));
  io::Shape shape;
  const auto nodes = side.root().read<double>("snapshots/0a/nodes", &shape);
  ASSERT_EQ(shape, (io::Shape{6, 3}));
  EXPECT_EQ(std::vector<double>(nodes.begin() + 12, nodes.end()), (std::vector<double>{1, 1, -0.5, 11, 1, 9.5}));
  const auto box = side.root().read<double>("snapshots/0a/cell_nodes");
  EXPECT_EQ(side.root().read<std::int64_t>("final/point_connectivity"), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(side.root().read<std::int64_t>("snapshots/0a/point_connectivity"), (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(std::vector<double>(box.begin() + 18, box.begin() + 21), (std::vector<double>{10, 10, 10}));
  for (const auto& name : side.root().children()) EXPECT_NE(name.front(), '.');

  // The pvpython script beside it opens the XDMF found next to itself, spheres sized by
  // radius, contacts coloured by normal force.
  const std::string script = read_text(scratch("view/tx_paraview.py"));
  for (const char* what : {"XDMF = os.path.join(HERE, 'tx.xdmf')", "Xdmf3ReaderT", "GlyphType='Sphere'",
                           "ScaleArray = ['POINTS', 'radius']", "('CELLS', 'normal_force')", "'/Root/' + name"})
    EXPECT_NE(script.find(what), std::string::npos) << what;
}

TEST(GtXdmf, FileWithoutSnapshotsIsRefused) {
  fixture::write_triax(scratch("nosnap.h5"), fixture::TriaxFixture{});
  const auto r = run_program("gt-xdmf -i nosnap.h5 -o nosnap.xdmf");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no snapshot"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(scratch("nosnap.xdmf")));
  EXPECT_FALSE(std::filesystem::exists(scratch("nosnap.xdmf.h5")));
  EXPECT_FALSE(std::filesystem::exists(scratch("nosnap_paraview.py")));
}

// Issue 14 §2 (skipped without pvpython): ParaView reads the three named blocks, the
// particles have one vertex cell each at the last time step, and the shipped script runs
// and saves a screenshot.
TEST(GtXdmf, PvpythonOpensTheNamedBlocksAndRunsTheShippedScript) {
  const char* given = std::getenv("GT_PVPYTHON");
  const std::string pvpython = given != nullptr && *given != '\0' ? given : "pvpython";
  if (std::system(("command -v " + pvpython + " > /dev/null 2>&1").c_str()) != 0)
    GTEST_SKIP() << "pvpython (ParaView's Python) not found on PATH (or set GT_PVPYTHON): the XDMF was not opened in "
                    "ParaView";
  fixture::TriaxFixture f;
  f.snapshots = {snapshot("0a", -0.001, 100, 0.0), snapshot("0b", -0.0011, 110, 0.01)};
  fixture::write_triax(scratch("pv.h5"), f);
  ASSERT_EQ(run_program("gt-xdmf -i pv.h5 -o pvview/pv.xdmf").exit_code, 0);
  std::ofstream(scratch("pvview/check.py")) << R"(import sys
from paraview.simple import *
from paraview import servermanager
reader = Xdmf3ReaderT(FileName=[sys.argv[1]])
reader.UpdatePipelineInformation()
reader.UpdatePipeline(max(reader.TimestepValues))
data = servermanager.Fetch(reader)
names = [data.GetMetaData(i).Get(data.NAME()) for i in range(data.GetNumberOfBlocks())]
assert names == ['particles', 'contacts', 'cell'], names
particles = data.GetBlock(0)
assert particles.GetNumberOfPoints() == 8 and particles.GetNumberOfCells() == 8, particles
assert particles.GetFieldData().GetArray('step') is not None
print('GT-PV-OK')
)";
  const std::string folder = scratch("pvview").string();
  const std::string check = "cd " + folder + " && timeout 120 " + pvpython + " check.py " + folder + "/pv.xdmf > check.out 2>&1";  // absolute: Xdmf3Reader* mis-joins a bare relative name
  EXPECT_EQ(std::system(check.c_str()), 0) << read_text(scratch("pvview/check.out"));
  EXPECT_NE(read_text(scratch("pvview/check.out")).find("GT-PV-OK"), std::string::npos);
  const std::string shot = "cd / && timeout 120 " + pvpython + " --force-offscreen-rendering " + folder + "/pv_paraview.py --screenshot " + folder +
                           "/shot.png > " + folder + "/shot.out 2>&1";
  EXPECT_EQ(std::system(shot.c_str()), 0) << read_text(scratch("pvview/shot.out"));
  EXPECT_TRUE(std::filesystem::is_regular_file(scratch("pvview/shot.png")));
}
