// gt-xdmf on a crafted triax file whose snapshot ids are not 0..N-1 in row order and whose
// contacts cross the periodic boundary: the XDMF parses, every HDF dataset it references
// exists with the declared dimensions, contact lines connect the right rows (or the image
// node at x_second + H n), the particles, contacts and cell are three temporal grids with
// fixed names, strain and step are field data, the final state is the last time step, the
// pvpython script is written, and the triax file is left untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "graintrace/analysis_io/triax_reader.hpp"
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
  // particles: connectivity + geometry + 4; contacts: connectivity + nodes + 4; cell: corners
  EXPECT_EQ(hdf_items, 3u * 6 + 2u * 6 + 3u * 1);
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
  // normal_force_ratio = f_n / <f_n>: forces 2, 3, 4 (mean 3) in row order.
  const auto ratio = side.root().read<double>("snapshots/0a/normal_force_ratio");
  ASSERT_EQ(ratio.size(), 3u);
  EXPECT_NEAR(ratio[0], 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(ratio[1], 1.0, 1e-15);
  EXPECT_NEAR(ratio[2], 4.0 / 3.0, 1e-15);

  // The pvpython script beside it opens the XDMF (found next to itself, else where it was
  // written) with the Xdmf Reader, spheres sized by radius, contacts coloured by normal
  // force, strong ones thresholded (run in ParaView by GtXdmfParaView.*).
  const std::string script = read_text(scratch("view/tx_paraview.py"));
  for (const std::string& what :
       {std::string("XDMF_NAME = 'tx.xdmf'"), "WRITTEN_IN = '" + std::filesystem::absolute(scratch("view")).string() + "'",
        std::string("XDMFReader("), std::string("GlyphType='Sphere'"), std::string("ScaleArray = ['POINTS', 'radius']"),
        std::string("('CELLS', 'normal_force')"), std::string("['CELLS', 'normal_force_ratio']"),
        std::string("'/Root/' + name"), std::string("paraview tx_paraview.py")})
    EXPECT_NE(script.find(what), std::string::npos) << what;
  EXPECT_EQ(script.find("@"), std::string::npos) << "a placeholder left in the script";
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

// Sphere clusters (issue 10): the particles grid holds one vertex per member sphere, at
// x + R(q) (r s_k) with radius r a_k, each carrying its particle's id and the member index;
// contact lines still join the particles' centres. The engine's body frame is the shape's
// principal frame, which for the isotropic octahedron may relabel its satellites (a symmetry
// of the shape), so each particle's vertices are matched to the expected set computed here
// from /shapes, one to one.
namespace {

fixture::TriaxFixture cluster_run() {
  fixture::TriaxFixture f;
  f.particles = 2;
  f.cluster = fixture::octahedral_members();
  for (const auto& [name, step] : {std::pair<std::string, std::int64_t>{"0a", 100}, {"0b", 110}}) {
    fixture::FixtureSnapshot s;
    s.name = name;
    s.strain = name == "0a" ? -0.001 : -0.0011;
    s.step = step;
    s.time = 0.001 * static_cast<double>(step);
    s.cell = 10.0 * Eigen::Matrix3d::Identity();
    s.id = {0, 1};
    s.radius = {0.5, 0.4};
    s.position = {{2, 2, 2}, {2.9, 2, 2}};
    s.orientation = {Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
                     Eigen::Quaterniond::Identity()};
    fixture::FixtureContact c;
    c.first = 0;
    c.second = 1;
    c.sub_sphere = {1, 2};
    c.normal_force = 2.0;
    s.contacts = {c};
    f.snapshots.push_back(s);
  }
  return f;
}

}  // namespace

TEST(GtXdmf, ClustersAreDrawnAsTheirMemberSpheres) {
  const auto f = cluster_run();
  fixture::write_triax(scratch("txc.h5"), f);
  const auto r = run_program("gt-xdmf -i txc.h5 -o viewc/txc.xdmf");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::File side = io::File::open_read(scratch("viewc/txc.xdmf.h5"));
  const auto members = fixture::octahedral_members();
  const auto& snap = f.snapshots[0];
  const auto position = side.root().read<double>("snapshots/0a/member_position");
  const auto radius = side.root().read<double>("snapshots/0a/member_radius");
  const auto id = side.root().read<std::int64_t>("snapshots/0a/member_particle_id");
  const auto index = side.root().read<std::int64_t>("snapshots/0a/member_index");
  ASSERT_EQ(radius.size(), 14u);
  for (std::size_t p = 0; p < 2; ++p) {
    std::vector<bool> matched(7, false);
    for (std::size_t k = 0; k < 7; ++k) {
      const std::size_t v = 7 * p + k;
      const Eigen::Vector3d at(position[3 * v], position[3 * v + 1], position[3 * v + 2]);
      std::size_t best = 7;
      for (std::size_t j = 0; j < 7; ++j) {
        const Eigen::Vector3d s(members[j][0], members[j][1], members[j][2]);
        if ((at - (snap.position[p] + snap.orientation[p] * (snap.radius[p] * s))).norm() < 1e-12) best = j;
      }
      ASSERT_LT(best, 7u) << "vertex " << v << " is at no member's place";
      EXPECT_FALSE(matched[best]) << "two vertices at member " << best;
      matched[best] = true;
      EXPECT_NEAR(radius[v], snap.radius[p] * members[best][3], 1e-15) << v;
      EXPECT_EQ(id[v], snap.id[p]);
      EXPECT_EQ(index[v], static_cast<std::int64_t>(k));
    }
  }
  // The particles grid reads the member arrays; the final state (2 clusters) too.
  const std::string text = read_text(scratch("viewc/txc.xdmf"));
  EXPECT_NE(text.find("txc.xdmf.h5:/snapshots/0a/member_position<"), std::string::npos);
  EXPECT_NE(text.find("txc.xdmf.h5:/final/member_radius<"), std::string::npos);
  EXPECT_NE(text.find("NumberOfElements=\"14\" NodesPerElement=\"1\""), std::string::npos);
  EXPECT_EQ(side.root().read<double>("final/member_radius").size(), 14u);
}

// Issue 14 §2, in ParaView itself (skipped without pvpython): the XDMF opened as the shipped
// script opens it, every time step checked against what gt-xdmf was given, and the shipped
// script's screenshot checked for a drawing.

namespace {

// pvpython: $GT_PVPYTHON, else pvpython on PATH ("" none).
std::string find_pvpython() {
  const char* given = std::getenv("GT_PVPYTHON");
  const std::string pvpython = given != nullptr && *given != '\0' ? given : "pvpython";
  return std::system(("command -v " + pvpython + " > /dev/null 2>&1").c_str()) == 0 ? pvpython : "";
}

// What runs pvpython with an X display: nothing with $DISPLAY set, else a fresh Xvfb ("none":
// neither). Debian's ParaView 5.11 renders through GLX only (no EGL, no OSMesa), and
// --force-offscreen-rendering without a display crashes in XSync. Not xvfb-run -a: it picks
// a display by lock file, and where another container shares the network namespace its Xvfb
// holds the same abstract socket, so ParaView meets a foreign server ("bad X server
// connection"); Xvfb -displayfd picks a display it could really bind.
std::string display_prefix(const std::filesystem::path& folder) {
  if (const char* display = std::getenv("DISPLAY"); display != nullptr && *display != '\0') return "";
  if (std::system("command -v Xvfb > /dev/null 2>&1") != 0) return "none";
  std::ofstream(folder / "with_xvfb.sh") << R"SH(#!/bin/sh
# Runs "$@" with DISPLAY on a fresh Xvfb that chose a free display itself (-displayfd).
f=$(mktemp)
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$f" 2>/dev/null &
x=$!
i=0
while [ ! -s "$f" ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i + 1)); done
if [ ! -s "$f" ]; then echo "with_xvfb.sh: Xvfb did not start" >&2; kill $x; rm -f "$f"; exit 3; fi
DISPLAY=:$(cat "$f")
export DISPLAY
"$@"
rc=$?
kill $x
rm -f "$f"
exit $rc
)SH";
  return "sh " + (folder / "with_xvfb.sh").string() + " ";
}

// Opens the XDMF with ParaView's Xdmf Reader (as the shipped script does) and compares every
// time step with expected.json. Prints GT-PV-OK, or a GT-PV-FAIL line per mismatch.
constexpr const char* k_check_py = R"PY(# Opens an XDMF written by gt-xdmf as the shipped script does (ParaView's Xdmf Reader) and
# compares every time step with expected.json: block names, point and cell counts, cell
# types, arrays, field data. Prints GT-PV-OK on success; one line per failure otherwise.
import json
import sys

from paraview import servermanager
from paraview.simple import XDMFReader

xdmf, expected_path = sys.argv[1], sys.argv[2]
expected = json.load(open(expected_path))
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


reader = XDMFReader(FileNames=[xdmf])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues)
check(len(times) == len(expected), 'time steps %r, expected %d' % (times, len(expected)))
POINT = {'particles': ['radius', 'velocity', 'angular_velocity', 'id']}
CELL = {'contacts': ['normal_force', 'tangential_force', 'sliding', 'normal_force_ratio']}
VTK_POLY_VERTEX, VTK_POLY_LINE = 2, 4
for t, want in zip(times, expected):
    where = 't=%g' % t
    check(abs(t - want['time_value']) <= 1e-9 * max(1.0, abs(t)), '%s: expected time %r' % (where, want['time_value']))
    reader.UpdatePipeline(t)
    hierarchy = reader.GetDataInformation().DataInformation.GetHierarchy()
    labels = [hierarchy.GetAttributeOrDefault(hierarchy.GetChild(0, i), 'label', '')
              for i in range(hierarchy.GetNumberOfChildren(0))]
    check(labels == ['particles', 'contacts', 'cell'], '%s: block labels %r' % (where, labels))
    data = servermanager.Fetch(reader)
    names = [data.GetMetaData(i).Get(data.NAME()) if data.HasMetaData(i) else None
             for i in range(data.GetNumberOfBlocks())]
    check(names == ['particles', 'contacts', 'cell'], '%s: block names %r' % (where, names))
    for index, name in enumerate(['particles', 'contacts', 'cell']):
        grid = data.GetBlock(index) if index < data.GetNumberOfBlocks() else None
        points, cells, kind = want[name]
        if points == 0:
            check(grid is None or grid.GetNumberOfCells() == 0, '%s %s: expected no grid' % (where, name))
            continue
        if grid is None:
            failures.append('%s %s: no grid' % (where, name))
            continue
        check(grid.GetNumberOfPoints() == points, '%s %s: %d points, expected %d' % (where, name, grid.GetNumberOfPoints(), points))
        check(grid.GetNumberOfCells() == cells, '%s %s: %d cells, expected %d' % (where, name, grid.GetNumberOfCells(), cells))
        types = set(grid.GetCellType(c) for c in range(grid.GetNumberOfCells()))
        check(types == {VTK_POLY_VERTEX if kind == 'vertex' else VTK_POLY_LINE}, '%s %s: cell types %r' % (where, name, types))
        for array in POINT.get(name, []):
            a = grid.GetPointData().GetArray(array)
            check(a is not None and a.GetNumberOfTuples() == points, '%s %s: point array %s' % (where, name, array))
        for array in CELL.get(name, []):
            a = grid.GetCellData().GetArray(array)
            check(a is not None and a.GetNumberOfTuples() == cells, '%s %s: cell array %s' % (where, name, array))
        if name == 'contacts':
            ratio = grid.GetCellData().GetArray('normal_force_ratio')
            if ratio is not None and cells:
                mean = sum(ratio.GetValue(c) for c in range(cells)) / cells
                check(abs(mean - 1.0) < 1e-9, '%s contacts: mean normal_force_ratio %r, expected 1' % (where, mean))
            force = grid.GetCellData().GetArray('normal_force')
            if force is not None and 'max_normal_force' in want:
                check(abs(force.GetRange()[1] - want['max_normal_force']) <= 1e-9 * want['max_normal_force'],
                      '%s contacts: max normal force %r, expected %r' % (where, force.GetRange()[1], want['max_normal_force']))
        if name == 'particles' and 'max_radius' in want:
            r = grid.GetPointData().GetArray('radius')
            check(r is not None and abs(r.GetRange()[1] - want['max_radius']) <= 1e-12,
                  '%s particles: max radius %r, expected %r' % (where, r and r.GetRange()[1], want['max_radius']))
        fields = grid.GetFieldData()
        for field in ('axial_strain', 'step', 'time'):
            a = fields.GetArray(field)
            if a is None:
                failures.append('%s %s: no field data %s' % (where, name, field))
                continue
            check(abs(a.GetValue(0) - want[field]) <= 1e-9 * max(1.0, abs(want[field])),
                  '%s %s: %s %r, expected %r' % (where, name, field, a.GetValue(0), want[field]))
for line in failures:
    print('GT-PV-FAIL ' + line)
print('GT-PV-OK' if not failures else 'GT-PV-FAILED %d' % len(failures))
sys.exit(1 if failures else 0)
)PY";

// Reads a PNG: the share of pixels unlike the corner's (the background) and the colour count.
constexpr const char* k_png_py = R"PY(import sys

import numpy
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

reader = vtkPNGReader()
reader.SetFileName(sys.argv[1])
reader.Update()
width, height, _ = reader.GetOutput().GetDimensions()
pixels = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
background = pixels[0]
drawn = float(numpy.mean(numpy.abs(pixels - background).max(axis=1) > 8))
colours = len(numpy.unique(pixels, axis=0))
print('GT-PNG %dx%d drawn=%.4f colours=%d' % (width, height, drawn, colours))
)PY";

// One time step as ParaView should show it.
struct Step {
  double time_value = 0, axial_strain = 0, time = 0;
  std::int64_t step = 0;
  std::size_t particles = 0, contacts = 0, nodes = 0;  // contacts 0: no contacts grid
  double max_radius = 0, max_normal_force = 0;         // 0: not checked
};

std::string json_number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

std::string expected_json(const std::vector<Step>& steps) {
  std::string out = "[\n";
  for (const auto& s : steps) {
    out += std::string(out.size() > 2 ? ",\n" : "") + "{\"time_value\": " + json_number(s.time_value) +
           ", \"axial_strain\": " + json_number(s.axial_strain) + ", \"time\": " + json_number(s.time) +
           ", \"step\": " + std::to_string(s.step) + ", \"particles\": [" + std::to_string(s.particles) + ", " +
           std::to_string(s.particles) + ", \"vertex\"], \"contacts\": [" +
           std::to_string(s.contacts == 0 ? 0 : s.nodes) + ", " + std::to_string(s.contacts) +
           ", \"line\"], \"cell\": [8, 12, \"line\"]";
    if (s.max_radius > 0) out += ", \"max_radius\": " + json_number(s.max_radius);
    if (s.max_normal_force > 0) out += ", \"max_normal_force\": " + json_number(s.max_normal_force);
    out += "}";
  }
  return out + "\n]\n";
}

// Runs the checks on `folder`/`xdmf` (with its <stem>_paraview.py beside it): every time step
// as `steps` says, then the shipped script's screenshot (1280x960) with at least `min_drawn`
// of its pixels unlike the background.
void check_in_paraview(const std::string& pvpython, const std::filesystem::path& folder, const std::string& xdmf,
                       const std::vector<Step>& steps, double min_drawn) {
  std::ofstream(folder / "check.py") << k_check_py;
  std::ofstream(folder / "png_check.py") << k_png_py;
  std::ofstream(folder / "expected.json") << expected_json(steps);
  const std::string dir = folder.string();
  // From another folder, with an absolute path: the script and the reader find the rest.
  const std::string check = "cd / && timeout 300 " + pvpython + " " + dir + "/check.py " + dir + "/" + xdmf + " " + dir +
                            "/expected.json > " + dir + "/check.out 2>&1";
  EXPECT_EQ(std::system(check.c_str()), 0) << read_text(folder / "check.out");
  EXPECT_NE(read_text(folder / "check.out").find("GT-PV-OK"), std::string::npos) << read_text(folder / "check.out");

  const std::string prefix = display_prefix(folder);
  if (prefix == "none") {
    GTEST_SKIP() << "the data checks ran, but no screenshot was taken: no X display ($DISPLAY) and no Xvfb "
                    "(Debian's ParaView renders through X only; apt-get install xvfb)";
  }
  const std::string stem = xdmf.substr(0, xdmf.rfind('.'));
  const std::string shot = "cd / && timeout 300 " + prefix + pvpython + " " + dir + "/" + stem +
                           "_paraview.py --screenshot " + dir + "/shot.png > " + dir + "/shot.out 2>&1";
  // Should ParaView still meet a display it cannot use ("bad X server connection", then
  // SIGABRT), up to 3 tries, each on a fresh Xvfb.
  int status = std::system(shot.c_str());
  for (int attempt = 2; status != 0 && attempt <= 3 &&
                        read_text(folder / "shot.out").find("bad X server connection") != std::string::npos;
       ++attempt) {
    std::cerr << "screenshot: ParaView could not open the X display, try " << attempt << " of 3\n";
    status = std::system(shot.c_str());
  }
  ASSERT_EQ(status, 0) << shot << "\n" << read_text(folder / "shot.out");
  ASSERT_TRUE(std::filesystem::is_regular_file(folder / "shot.png")) << read_text(folder / "shot.out");
  const std::string png = "cd / && timeout 60 " + pvpython + " " + dir + "/png_check.py " + dir + "/shot.png > " + dir +
                          "/png.out 2>&1";
  ASSERT_EQ(std::system(png.c_str()), 0) << read_text(folder / "png.out");
  const std::string out = read_text(folder / "png.out");
  const auto at = out.find("GT-PNG ");
  ASSERT_NE(at, std::string::npos) << out;
  std::istringstream line(out.substr(at + 7));
  std::string size, drawn, colours;
  line >> size >> drawn >> colours;
  SCOPED_TRACE(out.substr(at));
  EXPECT_EQ(size, "1280x960");
  EXPECT_GE(std::stod(drawn.substr(drawn.find('=') + 1)), min_drawn) << "the screenshot is (nearly) blank";
  EXPECT_GE(std::stoi(colours.substr(colours.find('=') + 1)), 50) << "too few colours: no shading or colour map";
}

// The ParaView GUI itself (`paraview <stem>_paraview.py`, what the README tells a user to type):
// the GUI runs a script given on its command line without __file__, so the shipped script must
// find the XDMF on its own. gui_wrap.py runs it exactly so inside the GUI (--dr: no saved
// settings, so no first-start dialog blocks it), lists the pipeline it built, saves what the
// GUI's view shows and quits; the picture must be a drawing, as the pvpython one.
void check_in_paraview_gui(const std::string& pvpython, const std::filesystem::path& folder, const std::string& xdmf) {
  const std::string gui = std::filesystem::path(pvpython).parent_path().empty()
                              ? std::string("paraview")
                              : (std::filesystem::path(pvpython).parent_path() / "paraview").string();
  if (std::system(("command -v " + gui + " > /dev/null 2>&1").c_str()) != 0)
    GTEST_SKIP() << "the ParaView GUI (paraview) is not installed beside pvpython: the GUI path was not opened";
  const std::string prefix = display_prefix(folder);
  if (prefix == "none") GTEST_SKIP() << "no X display and no Xvfb: the ParaView GUI was not opened";
  const std::string dir = folder.string();
  const std::string stem = xdmf.substr(0, xdmf.rfind('.'));
  std::ofstream(folder / "gui_wrap.py") << "import os, traceback\n"
                                           "log = open(" << std::quoted(dir + "/gui.log") << ", 'w')\n"
                                           "try:\n"
                                           "    code = open(" << std::quoted(dir + "/" + stem + "_paraview.py") << ").read()\n"
                                           "    exec(compile(code, 'shipped', 'exec'), {'__name__': '__main__'})\n"
                                           "    from paraview.simple import GetSources, GetActiveView, SaveScreenshot\n"
                                           "    log.write('GT-GUI sources %s\\n' % sorted(k[0] for k in GetSources().keys()))\n"
                                           "    SaveScreenshot(" << std::quoted(dir + "/gui.png") << ", GetActiveView(), ImageResolution=[1280, 960])\n"
                                           "    log.write('GT-GUI saved\\n')\n"
                                           "except BaseException:\n"
                                           "    log.write(traceback.format_exc())\n"
                                           "log.close()\n"
                                           "os._exit(0)\n";
  const std::string run = "cd / && timeout 400 " + prefix + gui + " --dr " + dir + "/gui_wrap.py > " + dir +
                          "/gui.out 2>&1";
  ASSERT_EQ(std::system(run.c_str()), 0) << run << "\n" << read_text(folder / "gui.out");
  const std::string log = read_text(folder / "gui.log");
  ASSERT_NE(log.find("GT-GUI saved"), std::string::npos) << log;
  for (const char* source : {"'spheres (radius)'", "'contacts'", "'strong contacts (normal force > mean)'", "'cell'"})
    EXPECT_NE(log.find(source), std::string::npos) << source << " missing from the GUI's pipeline: " << log;
  const std::string png = "cd / && timeout 60 " + pvpython + " " + dir + "/png_check.py " + dir + "/gui.png > " + dir +
                          "/gui_png.out 2>&1";
  ASSERT_EQ(std::system(png.c_str()), 0) << read_text(folder / "gui_png.out");
  const std::string out = read_text(folder / "gui_png.out");
  const auto at = out.find("GT-PNG ");
  ASSERT_NE(at, std::string::npos) << out;
  std::istringstream line(out.substr(at + 7));
  std::string size, drawn, colours;
  line >> size >> drawn >> colours;
  SCOPED_TRACE("GUI " + out.substr(at));
  EXPECT_GE(std::stod(drawn.substr(drawn.find('=') + 1)), 0.05) << "the GUI's view is (nearly) blank";
  EXPECT_GE(std::stoi(colours.substr(colours.find('=') + 1)), 50) << "too few colours in the GUI's view";
}

}  // namespace

TEST(GtXdmfParaView, CraftedRunReadsBackAtEveryTimeStepAndTheScriptDraws) {
  const std::string pvpython = find_pvpython();
  if (pvpython.empty())
    GTEST_SKIP() << "pvpython (ParaView's Python) not found on PATH (or set GT_PVPYTHON): the XDMF was not opened in "
                    "ParaView (scripts/setup-extras.sh installs it)";
  fixture::TriaxFixture f;
  f.snapshots = {snapshot("0a", -0.001, 100, 0.0), snapshot("0b", -0.0011, 110, 0.01)};
  fixture::write_triax(scratch("pv.h5"), f);
  ASSERT_EQ(run_program("gt-xdmf -i pv.h5 -o pvview/pv.xdmf").exit_code, 0);
  // 0a and 0b: 4 particles, 3 contacts (2 through a periodic image: 6 nodes), largest force 4;
  // then the final state: 8 particles and no contacts (no contacts grid), at 1 s.
  std::vector<Step> steps(3);
  steps[0] = {0.1, 0.001, 0.1, 100, 4, 3, 6, 0.8, 4.0};
  steps[1] = {0.11, 0.0011, 0.11, 110, 4, 3, 6, 0.8, 4.0};
  steps[2] = {1.0, 0.01, 1.0, 1000, 8, 0, 0, 0, 0};
  check_in_paraview(pvpython, scratch("pvview"), "pv.xdmf", steps, 0.01);
}

TEST(GtXdmfParaView, ClusterRunReadsBackAsMemberSpheres) {
  const std::string pvpython = find_pvpython();
  if (pvpython.empty())
    GTEST_SKIP() << "pvpython (ParaView's Python) not found on PATH (or set GT_PVPYTHON): the XDMF was not opened in "
                    "ParaView (scripts/setup-extras.sh installs it)";
  fixture::write_triax(scratch("pvc.h5"), cluster_run());
  ASSERT_EQ(run_program("gt-xdmf -i pvc.h5 -o pvcview/pvc.xdmf").exit_code, 0);
  // 0a and 0b: 2 clusters = 14 member spheres (largest 0.5 x 0.8), 1 contact; then the final
  // state: 2 clusters (radius 0.5 in the fixture), no contacts.
  std::vector<Step> steps(3);
  steps[0] = {0.1, 0.001, 0.1, 100, 14, 1, 2, 0.4, 2.0};
  steps[1] = {0.11, 0.0011, 0.11, 110, 14, 1, 2, 0.4, 2.0};
  steps[2] = {1.0, 0.01, 1.0, 1000, 14, 0, 0, 0.4, 0};
  check_in_paraview(pvpython, scratch("pvcview"), "pvc.xdmf", steps, 0.002);
}

#ifdef GT_HAVE_SIMULATION_STAGES
// The quickstart's chain on a tiny scene (150 spheres, 0.2 % axial strain), in the quickstart's
// folder layout (pack/, compact/, triax/, paraview/): what ParaView reads at every time step
// matches the triax file, and the shipped script draws the packing and its contacts.
TEST(GtXdmfParaView, TinyQuickstartRunReadsBackAtEveryTimeStepAndTheScriptDraws) {
  const std::string pvpython = find_pvpython();
  if (pvpython.empty())
    GTEST_SKIP() << "pvpython (ParaView's Python) not found on PATH (or set GT_PVPYTHON): the XDMF was not opened in "
                    "ParaView (scripts/setup-extras.sh installs it)";
  for (const char* folder : {"qs/pack", "qs/compact", "qs/triax", "qs/paraview"})
    std::filesystem::create_directories(scratch(folder));
  auto run = [](const std::string& args) {
    const auto r = run_program(args);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    return r.exit_code == 0;
  };
  ASSERT_TRUE(run("gt-pack --set count=150 --set solid_fraction=0.45 --set seed=1 -o qs/pack/packing.h5"));
  ASSERT_TRUE(run("gt-compact -i qs/pack/packing.h5 -o qs/compact/compacted.h5 --threads 1 --set target_pressure=1.0e5 "
                  "--set friction=0.6"));
  ASSERT_TRUE(run("gt-triax -i qs/compact/compacted.h5 -o qs/triax/triax.h5 --threads 1 --set final_strain=0.002 "
                  "--set 'snapshot_strains=[0.0, 0.001]'"));
  ASSERT_TRUE(run("gt-xdmf -i qs/triax/triax.h5 -o qs/paraview/triax.xdmf"));

  // What each time step holds, read from the triax file: the snapshots, then the final state.
  const io::File triax = io::File::open_read(scratch("qs/triax/triax.h5"));
  const io::Group root = triax.root();
  auto step_of = [&](const std::string& g, const std::string& id, const std::string& pairs, const std::string& image,
                     const std::string& radius, const std::string& force) {
    Step s;
    s.particles = root.dataset_shape(g + id)[0];
    s.contacts = root.dataset_shape(g + pairs)[0];
    const auto n = root.read<std::int32_t>(g + image);
    s.nodes = s.particles;
    for (std::size_t c = 0; c < s.contacts; ++c) s.nodes += (n[3 * c] != 0 || n[3 * c + 1] != 0 || n[3 * c + 2] != 0);
    for (double r : root.read<double>(g + radius)) s.max_radius = std::max(s.max_radius, r);
    for (double f : root.read<double>(g + force)) s.max_normal_force = std::max(s.max_normal_force, f);
    return s;
  };
  std::vector<Step> steps;
  for (const auto& info : analysis_io::list_snapshots(triax)) {
    Step s = step_of("snapshots/" + info.name + "/", "id", "contact_particle_id", "contact_image", "radius",
                     "contact_normal_force");
    s.time_value = s.time = info.time;
    s.axial_strain = -info.strain;
    s.step = info.step;
    steps.push_back(s);
  }
  ASSERT_EQ(steps.size(), 4u);  // each snapshot strain gives a pair, <k>a and <k>b
  const io::Group sim = root.open_group("simulation");
  Step last = step_of("", "particles/all/id", "contacts/particle_id", "contacts/image", "particles/all/radius",
                      "contacts/normal_force");
  last.time_value = last.time = sim.real_attribute("time");
  last.axial_strain = -analysis_io::final_strain(triax);
  last.step = sim.integer_attribute("step");
  ASSERT_GT(last.step, steps.back().step) << "the final state is later than the last snapshot";
  steps.push_back(last);
  for (const auto& s : steps) {
    EXPECT_EQ(s.particles, 150u);
    EXPECT_GT(s.contacts, 100u) << "a compacted packing has its contact network";
  }
  check_in_paraview(pvpython, scratch("qs/paraview"), "triax.xdmf", steps, 0.05);
  if (HasFatalFailure() || IsSkipped()) return;
  check_in_paraview_gui(pvpython, scratch("qs/paraview"), "triax.xdmf");
}
#endif
