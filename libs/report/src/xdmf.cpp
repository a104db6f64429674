// XDMF 3 + sidecar HDF5 for a triax file's snapshots (xdmf.hpp).
#include "graintrace/report/xdmf.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "graintrace/analysis_io/triax_reader.hpp"
#include "graintrace/core/error.hpp"
#include "graintrace/io/atomic.hpp"
#include "graintrace/io/provenance.hpp"
#include "graintrace/io/particles.hpp"
#include "graintrace/io/schema.hpp"
#include "graintrace/io/shapes.hpp"
#include "graintrace/report/document.hpp"

namespace graintrace::report {

namespace {

std::string real(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

struct Item {
  std::string dims;      // "P 3"
  std::string number;    // Float, Int, UChar
  int precision;         // bytes
  std::string location;  // file:/path
};

std::string data_item(const Item& item, const std::string& indent) {
  return indent + "<DataItem Dimensions=\"" + item.dims + "\" NumberType=\"" + item.number + "\" Precision=\"" +
         std::to_string(item.precision) + "\" Format=\"HDF\">" + html_escape(item.location) + "</DataItem>\n";
}

std::string attribute(const std::string& name, const std::string& type, const std::string& center, const Item& item,
                      const std::string& indent) {
  return indent + "<Attribute Name=\"" + name + "\" AttributeType=\"" + type + "\" Center=\"" + center + "\">\n" +
         data_item(item, indent + "  ") + indent + "</Attribute>\n";
}

// A field-data value (Center="Grid": one value for the whole grid, exposed by all three
// ParaView XDMF readers as field data, so it follows the time step).
std::string field(const std::string& name, const std::string& number, const std::string& value, const std::string& indent) {
  return indent + "<Attribute Name=\"" + name + "\" AttributeType=\"Scalar\" Center=\"Grid\">\n" + indent +
         "  <DataItem Dimensions=\"1\" NumberType=\"" + number + "\" Precision=\"8\" Format=\"XML\">" + value +
         "</DataItem>\n" + indent + "</Attribute>\n";
}

// One time step: a snapshot, or the final state of the run (the root datasets of the file).
struct Frame {
  std::string name;         // snapshot name, or "final"
  std::string side_group;   // its group in the sidecar
  std::string positions, radius, velocity, angular_velocity, id, orientation;  // datasets in the triax file
  std::string pairs, image, normal_force, tangential_force, sliding, edges;
  double strain = 0, time = 0;  // eps11, s
  std::int64_t step = 0;
};

std::string python_string(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\\' || c == '\'') out += '\\';
    out += c;
  }
  return out + "'";
}

void replace_all(std::string& text, const std::string& what, const std::string& with) {
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + with.size()))
    text.replace(at, what.size(), with);
}

// The pvpython script written beside the sidecar (see xdmf.hpp); `folder` is where it is
// written (the GUI's fallback: ParaView runs a --script without __file__).
std::string pvpython_script(const std::string& xdmf_name, const std::string& script_name, const std::string& folder) {
  std::string script = R"PY(# Written by gt-xdmf: opens @XDMF@ in ParaView with the particles drawn as spheres of their
# radius, every contact as a thin line and the strong contacts (normal force above the mean of
# its time step) as thick lines, both coloured by normal force, and the periodic cell as an
# outline, at the last time step (the end of the run). Nothing to click:
#   paraview @SCRIPT@                            the ParaView GUI
#   pvpython @SCRIPT@ --screenshot out.png       a picture (1280x960 PNG)
# ParaView 5.11 as Debian builds it renders through X: without a display, run the pvpython
# line under `xvfb-run -a`. The XDMF is read with ParaView's Xdmf Reader, whose blocks are
# named particles, contacts and cell (the Xdmf3 readers drop the names). It references its
# sidecar by file name and the triax file by a relative path: keep the run folder together.
import os
import sys

from paraview.simple import *  # noqa: F401,F403

XDMF_NAME = @XDMF_NAME@
WRITTEN_IN = @WRITTEN_IN@  # the ParaView GUI runs scripts without __file__: then look here


def find_xdmf():
    """The XDMF beside this script (pvpython), else in the folder gt-xdmf wrote it to, else here."""
    script = globals().get('__file__')
    folders = [os.path.dirname(os.path.abspath(script))] if script else []
    for folder in folders + [WRITTEN_IN, os.getcwd()]:
        if os.path.isfile(os.path.join(folder, XDMF_NAME)):
            return os.path.join(folder, XDMF_NAME)
    sys.stderr.write('%s: not found beside this script, in %s or in %s (run it with pvpython, or from its '
                     'folder)\n' % (XDMF_NAME, WRITTEN_IN, os.getcwd()))
    sys.exit(2)


def block(reader, name):
    """The temporal grid `name` (particles, contacts or cell) as one unstructured grid."""
    extract = ExtractBlock(registrationName=name + ' block', Input=reader, Selectors=['/Root/' + name])
    return MergeBlocks(registrationName=name, Input=extract)


def main(argv):
    xdmf = find_xdmf()
    reader = XDMFReader(registrationName=os.path.basename(xdmf), FileNames=[xdmf])
    reader.UpdatePipelineInformation()
    view = GetActiveViewOrCreate('RenderView')
    view.Background = [1.0, 1.0, 1.0]
    try:
        view.UseColorPaletteForBackground = 0  # ParaView >= 5.10
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 1

    particles = block(reader, 'particles')
    spheres = Glyph(registrationName='spheres (radius)', Input=particles, GlyphType='Sphere')
    spheres.ScaleArray = ['POINTS', 'radius']
    spheres.ScaleFactor = 2.0  # the sphere glyph has radius 0.5
    spheres.GlyphMode = 'All Points'
    spheres.GlyphType.ThetaResolution = 16
    spheres.GlyphType.PhiResolution = 12
    shown = Show(spheres, view)
    shown.ColorArrayName = ['POINTS', '']
    shown.AmbientColor = shown.DiffuseColor = [0.75, 0.75, 0.78]
    shown.Opacity = 0.3

    contacts = block(reader, 'contacts')
    lines = Show(contacts, view)
    ColorBy(lines, ('CELLS', 'normal_force'))
    lines.LineWidth = 1.0
    lines.Opacity = 0.6
    strong = Threshold(registrationName='strong contacts (normal force > mean)', Input=contacts)
    strong.Scalars = ['CELLS', 'normal_force_ratio']
    strong.LowerThreshold = 1.0
    strong.UpperThreshold = 1.0e300
    strong_lines = Show(strong, view)
    ColorBy(strong_lines, ('CELLS', 'normal_force'))
    strong_lines.LineWidth = 4.0
    strong_lines.RenderLinesAsTubes = 1
    force = GetColorTransferFunction('normal_force')
    force.ApplyPreset('Viridis (matplotlib)', True)
    lines.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(force, view)
    bar.Title = 'normal force'
    bar.ComponentTitle = '(N)'
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    bar.TitleFontSize = bar.LabelFontSize = 14

    cell = Show(block(reader, 'cell'), view)
    cell.ColorArrayName = ['POINTS', '']
    cell.AmbientColor = cell.DiffuseColor = [0.0, 0.0, 0.0]
    cell.LineWidth = 2.0

    label = PythonAnnotation(registrationName='strain', Input=particles)
    label.ArrayAssociation = 'Field Data'
    label.Expression = "'-eps11 = %.3f %%   step %d   t = %.4g s' % (100 * axial_strain[0], step[0], time[0])"
    text = Show(label, view)
    text.Color = [0.0, 0.0, 0.0]
    text.WindowLocation = 'Upper Left Corner'
    text.FontSize = 14

    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    times = reader.TimestepValues
    times = [float(t) for t in times] if hasattr(times, '__len__') else [float(times)]
    if times:
        scene.AnimationTime = times[-1]
    # One colour scale for the whole run: up to the largest normal force at any time step.
    largest = 0.0
    for t in times:
        contacts.UpdatePipeline(t)
        array = contacts.CellData.GetArray('normal_force')
        if array is not None:
            largest = max(largest, array.GetRange()[1])
    force.RescaleTransferFunction(0.0, largest if largest > 0 else 1.0)
    force.AutomaticRescaleRangeMode = 'Never'
    view.ViewSize = [1280, 960]
    Render(view)
    camera = GetActiveCamera()  # obliquely, z up
    camera.SetFocalPoint(0.0, 0.0, 0.0)
    camera.SetPosition(1.0, -1.6, 0.9)
    camera.SetViewUp(0.0, 0.0, 1.0)
    view.ResetCamera()
    SetActiveSource(strong)
    Render(view)
    if '--screenshot' in argv:
        SaveScreenshot(argv[argv.index('--screenshot') + 1], view, ImageResolution=[1280, 960])


main(getattr(sys, 'argv', []))
)PY";
  replace_all(script, "@XDMF_NAME@", python_string(xdmf_name));
  replace_all(script, "@WRITTEN_IN@", python_string(folder));
  replace_all(script, "@XDMF@", xdmf_name);
  replace_all(script, "@SCRIPT@", script_name);
  return script;
}

}  // namespace

XdmfSummary write_xdmf(const std::filesystem::path& triax_path, const std::filesystem::path& xdmf,
                       const XdmfOptions& options, const Provenance& provenance) {
  const auto start = std::chrono::steady_clock::now();
  if (options.time_value != "time" && options.time_value != "strain")
    throw bad_input("key 'time_value': expected time or strain, found '" + options.time_value + "'");
  const io::File triax = io::open_checked(triax_path.string(), {"graintrace.triax"});
  const io::Group root = triax.root();
  const auto snapshots = analysis_io::list_snapshots(triax);
  if (snapshots.empty()) throw bad_input(triax_path.string() + ": /snapshots holds no snapshot; nothing to show in ParaView");

  XdmfSummary summary;
  summary.sidecar = xdmf.string() + ".h5";
  summary.script = xdmf.parent_path() / (xdmf.stem().string() + "_paraview.py");
  const std::filesystem::path folder = std::filesystem::absolute(xdmf).parent_path();
  const std::string triax_ref = std::filesystem::relative(std::filesystem::absolute(triax_path), folder).string();
  const std::string sidecar_ref = summary.sidecar.filename().string();

  // The time steps: every snapshot, then the final state when it is later than the last one.
  std::vector<Frame> frames;
  for (const auto& info : snapshots) {
    const std::string g = "/snapshots/" + info.name + "/";
    frames.push_back({info.name, "snapshots/" + info.name, g + "position", g + "radius", g + "velocity",
                      g + "angular_velocity", g + "id", g + "orientation", g + "contact_particle_id", g + "contact_image",
                      g + "contact_normal_force", g + "contact_tangential_force", g + "contact_sliding", g + "edges",
                      info.strain, info.time, info.step});
  }
  {
    const io::Group sim = root.open_group("simulation");
    Frame last{"final", "final", "/particles/all/position", "/particles/all/radius", "/particles/all/velocity",
               "/particles/all/angular_velocity", "/particles/all/id", "/particles/all/orientation",
               "/contacts/particle_id", "/contacts/image",
               "/contacts/normal_force", "/contacts/tangential_force", "/contacts/sliding", "/particles/all/box/edges",
               0.0, sim.real_attribute("time"), sim.integer_attribute("step")};
    // eps11 = ln(H11 / H0_11), the triax schema's log strain, from the final box.
    const auto edges = root.read<double>("particles/all/box/edges");
    const auto reference = root.read<double>("cell/reference_edges");
    last.strain = std::log(edges.at(0) / reference.at(0));
    if (last.step > frames.back().step) {
      frames.push_back(std::move(last));
      summary.final_state = true;
    }
  }

  // Sphere clusters: the particles grid draws every member sphere (centre x + R(q) r s_k,
  // radius r a_k, in the shape's principal frame as the engine moves it), from the sidecar.
  const io::ParticleData final_particles = io::read_particles(root);
  const geom::ShapeTable shapes = io::shape_table(final_particles.shapes, triax_path.string());
  const bool members = !shapes.spheres_only();
  std::unordered_map<std::int64_t, std::int32_t> species_of;
  for (std::size_t k = 0; k < final_particles.size(); ++k) species_of.emplace(final_particles.id[k], final_particles.species[k]);
  summary.member_spheres = members;

  struct Counts {
    std::size_t particles = 0, contacts = 0, nodes = 0, vertices = 0;
  };
  std::vector<Counts> counts;
  {
    io::AtomicOutput out(summary.sidecar);
    io::File side = io::File::create(out.temp_path());
    const io::Group side_root = side.root();
    side_root.set_attribute("description",
                            std::string("gt-xdmf helper for ") + triax_ref +
                                ": per time step (snapshots/<name>, then final = the end of the run), nodes = particle "
                                "positions then image-shifted copies of the second particle of contacts crossing the "
                                "periodic boundary; connectivity = contact rows into nodes; point_connectivity = "
                                "0..P-1 (one vertex per particle; for sphere clusters one per member sphere, from member_position, "
                                "member_radius, member_velocity, member_angular_velocity, member_particle_id and "
                                "member_index); cell_nodes = cell corners; normal_force_ratio = contact normal "
                                "force / its mean at the time step");
    side_root.set_attribute("source", triax_ref);
    const io::Group side_snapshots = side_root.create_group("snapshots");
    for (const auto& frame : frames) {
      const auto ids = root.read<std::int64_t>(frame.id);
      const auto position = root.read<double>(frame.positions);
      const auto pairs = root.read<std::int64_t>(frame.pairs);
      const auto image = root.read<std::int32_t>(frame.image);
      const auto edges = root.read<double>(frame.edges);  // rows = lattice vectors
      std::unordered_map<std::int64_t, std::int64_t> row;
      for (std::size_t k = 0; k < ids.size(); ++k) row.emplace(ids[k], static_cast<std::int64_t>(k));
      std::vector<double> nodes = position;
      const std::size_t q = pairs.size() / 2;
      std::vector<std::int64_t> connectivity(2 * q);
      for (std::size_t c = 0; c < q; ++c) {
        std::array<std::int64_t, 2> r{};
        for (int e = 0; e < 2; ++e) {
          const auto it = row.find(pairs[2 * c + static_cast<std::size_t>(e)]);
          if (it == row.end())
            throw bad_input(triax_path.string() + ": " + frame.pairs + " row " + std::to_string(c) + " names particle " +
                            std::to_string(pairs[2 * c + e]) + ", which is not in " + frame.id);
          r[static_cast<std::size_t>(e)] = it->second;
        }
        const int* n = &image[3 * c];
        connectivity[2 * c] = r[0];
        if (n[0] == 0 && n[1] == 0 && n[2] == 0) {
          connectivity[2 * c + 1] = r[1];
          continue;
        }
        connectivity[2 * c + 1] = static_cast<std::int64_t>(nodes.size() / 3);
        for (int i = 0; i < 3; ++i) {
          double x = position[3 * static_cast<std::size_t>(r[1]) + static_cast<std::size_t>(i)];
          for (int j = 0; j < 3; ++j) x += n[j] * edges[static_cast<std::size_t>(3 * j + i)];
          nodes.push_back(x);
        }
        ++summary.image_nodes;
      }
      // f_n / <f_n> of this time step: the strong contacts (ratio > 1) the script thresholds.
      const auto normal_force = root.read<double>(frame.normal_force);
      double mean = 0;
      for (double f : normal_force) mean += f / static_cast<double>(q);
      std::vector<double> ratio(q, 0.0);
      for (std::size_t c = 0; c < q && mean > 0; ++c) ratio[c] = normal_force[c] / mean;
      std::vector<double> box;
      for (const auto& f : std::array<std::array<int, 3>, 8>{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                                              {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}})
        for (int i = 0; i < 3; ++i) {
          double x = 0;
          for (int j = 0; j < 3; ++j) x += f[static_cast<std::size_t>(j)] * edges[static_cast<std::size_t>(3 * j + i)];
          box.push_back(x);
        }
      const io::Group s = frame.name == "final" && frame.side_group == "final" ? side_root.create_group("final")
                                                                               : side_snapshots.create_group(frame.name);
      std::size_t vertices = ids.size();
      if (members) {
        const auto radius = root.read<double>(frame.radius);
        const auto orientation = root.read<double>(frame.orientation);
        const auto velocity = root.read<double>(frame.velocity);
        const auto spin = root.read<double>(frame.angular_velocity);
        std::vector<double> m_position, m_radius, m_velocity, m_spin;
        std::vector<std::int64_t> m_id, m_member;
        for (std::size_t k = 0; k < ids.size(); ++k) {
          const auto it = species_of.find(ids[k]);
          if (it == species_of.end())
            throw bad_input(triax_path.string() + ": " + frame.id + " names particle " + std::to_string(ids[k]) +
                            ", which is not in /particles/all/id");
          const geom::Quat q(orientation[4 * k], orientation[4 * k + 1], orientation[4 * k + 2], orientation[4 * k + 3]);
          const geom::Vec3 x(position[3 * k], position[3 * k + 1], position[3 * k + 2]);
          const auto& body = shapes.body(it->second).members;
          for (std::size_t j = 0; j < body.size(); ++j) {
            const geom::Vec3 c = x + q.normalized() * (body[j].centre * radius[k]);
            m_position.insert(m_position.end(), {c[0], c[1], c[2]});
            m_radius.push_back(body[j].radius * radius[k]);
            m_velocity.insert(m_velocity.end(), velocity.begin() + 3 * static_cast<std::ptrdiff_t>(k),
                              velocity.begin() + 3 * static_cast<std::ptrdiff_t>(k) + 3);
            m_spin.insert(m_spin.end(), spin.begin() + 3 * static_cast<std::ptrdiff_t>(k),
                          spin.begin() + 3 * static_cast<std::ptrdiff_t>(k) + 3);
            m_id.push_back(ids[k]);
            m_member.push_back(static_cast<std::int64_t>(j));
          }
        }
        vertices = m_radius.size();
        s.write("member_position", m_position, {vertices, 3}, "m");
        s.write("member_radius", m_radius, {vertices}, "m");
        s.write("member_velocity", m_velocity, {vertices, 3}, "m s-1");
        s.write("member_angular_velocity", m_spin, {vertices, 3}, "rad s-1");
        s.write("member_particle_id", m_id, {vertices}, "");
        s.write("member_index", m_member, {vertices}, "");
      }
      std::vector<std::int64_t> points(vertices);
      for (std::size_t k = 0; k < points.size(); ++k) points[k] = static_cast<std::int64_t>(k);
      s.write("nodes", nodes, {nodes.size() / 3, 3}, "m");
      s.write("connectivity", connectivity, {q, 2}, "");
      s.write("point_connectivity", points, {points.size()}, "");
      s.write("cell_nodes", box, {8, 3}, "m");
      s.write("normal_force_ratio", ratio, {q}, "");
      counts.push_back({ids.size(), q, nodes.size() / 3, vertices});
      summary.contacts += q;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    io::write_provenance(side_root, provenance, wall);
    side.close();
    out.commit();
  }

  const std::string xdmf_name = xdmf.filename().string();
  std::string x = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
                  "<!-- Written by gt-xdmf from " + html_escape(triax_ref) +
                  " (read in place) and " + html_escape(sidecar_ref) +
                  " (contact and vertex connectivity, image nodes, cell corners).\n"
                  "     Three temporal grids with fixed names: particles (one vertex per particle, or per member sphere of a "
                  "sphere cluster with its particle's id and its member index: radius, velocity, "
                  "angular_velocity, id), contacts (2-node lines: normal_force, tangential_force, sliding, "
                  "normal_force_ratio = normal_force / its mean at the time step) and cell "
                  "(the periodic cell's 12 edges as lines). Each time step carries axial_strain (-eps11), step and "
                  "time as field data; the last time step is the end of the run (the final state).\n"
                  "     Paths: the sidecar by file name (keep it beside this file), the triax file relative to this "
                  "folder (" + html_escape(triax_ref) + "): move the run folder as a whole, not this folder alone.\n"
                  "     Open with ParaView's Xdmf Reader (XDMFReader: blocks named particles, contacts, cell; the "
                  "Xdmf3 Reader T calls them Block0..2 in that order, the Xdmf3 Reader S merges them into one), or "
                  "run paraview " + html_escape(summary.script.filename().string()) +
                  " (spheres sized by radius, contacts coloured by normal force, strong contacts thick). -->\n"
                  "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n  <Domain>\n";
  const std::string in = "            ";
  auto open_step = [&](std::size_t k, const std::string& name) {
    const Frame& frame = frames[k];
    const double t = options.time_value == "time" ? frame.time : -frame.strain;
    std::string g = "      <Grid Name=\"" + name + "\" GridType=\"Uniform\">\n";
    g += "        <Time Value=\"" + real(t) + "\"/>\n";
    g += "        <Information Name=\"snapshot\" Value=\"" + html_escape(frame.name) + "\"/>\n";
    return g;
  };
  auto step_fields = [&](std::size_t k) {
    const Frame& frame = frames[k];
    return field("axial_strain", "Float", real(-frame.strain), "          ") +
           field("step", "Int", std::to_string(frame.step), "          ") +
           field("time", "Float", real(frame.time), "          ");
  };
  auto side_path = [&](std::size_t k, const std::string& dataset) {
    const Frame& frame = frames[k];
    return sidecar_ref + ":/" + (frame.side_group == "final" ? std::string("final") : "snapshots/" + frame.name) + "/" +
           dataset;
  };
  // particles
  x += "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& frame = frames[k];
    const std::string p = std::to_string(counts[k].vertices);
    if (counts[k].particles == 0) continue;
    // Spheres: the triax file's arrays in place; clusters: the sidecar's member arrays.
    auto source = [&](const std::string& sphere_path, const std::string& member_dataset) {
      return members ? side_path(k, member_dataset) : triax_ref + ":" + sphere_path;
    };
    x += open_step(k, "particles");
    x += "          <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + p + "\" NodesPerElement=\"1\">\n" +
         data_item({p, "Int", 8, side_path(k, "point_connectivity")}, in) + "          </Topology>\n";
    x += "          <Geometry GeometryType=\"XYZ\">\n" +
         data_item({p + " 3", "Float", 8, source(frame.positions, "member_position")}, in) + "          </Geometry>\n";
    x += attribute("radius", "Scalar", "Node", {p, "Float", 8, source(frame.radius, "member_radius")}, "          ");
    x += attribute("velocity", "Vector", "Node", {p + " 3", "Float", 8, source(frame.velocity, "member_velocity")},
                   "          ");
    x += attribute("angular_velocity", "Vector", "Node",
                   {p + " 3", "Float", 8, source(frame.angular_velocity, "member_angular_velocity")}, "          ");
    x += attribute("id", "Scalar", "Node", {p, "Int", 8, source(frame.id, "member_particle_id")}, "          ");
    if (members)
      x += attribute("member", "Scalar", "Node", {p, "Int", 8, side_path(k, "member_index")}, "          ");
    x += step_fields(k) + "      </Grid>\n";
  }
  x += "    </Grid>\n";
  // contacts (a time step without contacts has no contacts grid)
  x += "    <Grid Name=\"contacts\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& frame = frames[k];
    if (counts[k].contacts == 0) continue;
    const std::string q = std::to_string(counts[k].contacts);
    x += open_step(k, "contacts");
    x += "          <Topology TopologyType=\"Polyline\" NumberOfElements=\"" + q + "\" NodesPerElement=\"2\">\n" +
         data_item({q + " 2", "Int", 8, side_path(k, "connectivity")}, in) + "          </Topology>\n";
    x += "          <Geometry GeometryType=\"XYZ\">\n" +
         data_item({std::to_string(counts[k].nodes) + " 3", "Float", 8, side_path(k, "nodes")}, in) +
         "          </Geometry>\n";
    x += attribute("normal_force", "Scalar", "Cell", {q, "Float", 8, triax_ref + ":" + frame.normal_force}, "          ");
    x += attribute("tangential_force", "Vector", "Cell", {q + " 3", "Float", 8, triax_ref + ":" + frame.tangential_force},
                   "          ");
    x += attribute("sliding", "Scalar", "Cell", {q, "UChar", 1, triax_ref + ":" + frame.sliding}, "          ");
    x += attribute("normal_force_ratio", "Scalar", "Cell", {q, "Float", 8, side_path(k, "normal_force_ratio")},
                   "          ");
    x += step_fields(k) + "      </Grid>\n";
  }
  x += "    </Grid>\n";
  // cell: the 12 edges of the parallelepiped, as lines (an outline that hides nothing)
  x += "    <Grid Name=\"cell\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    x += open_step(k, "cell");
    x += "          <Topology TopologyType=\"Polyline\" NumberOfElements=\"12\" NodesPerElement=\"2\">\n"
         "            <DataItem Dimensions=\"12 2\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">"
         "0 1 1 2 2 3 3 0 4 5 5 6 6 7 7 4 0 4 1 5 2 6 3 7</DataItem>\n"
         "          </Topology>\n";
    x += "          <Geometry GeometryType=\"XYZ\">\n" + data_item({"8 3", "Float", 8, side_path(k, "cell_nodes")}, in) +
         "          </Geometry>\n";
    x += step_fields(k) + "      </Grid>\n";
  }
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  io::write_text_atomically(xdmf, x);
  io::write_text_atomically(summary.script, pvpython_script(xdmf_name, summary.script.filename().string(), folder.string()));
  summary.snapshots = frames.size();
  return summary;
}

}  // namespace graintrace::report
