// XDMF 3 + sidecar HDF5 for a triax file's snapshots (xdmf.hpp).
#include "graintrace/report/xdmf.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <unordered_map>

#include "graintrace/analysis_io/triax_reader.hpp"
#include "graintrace/core/error.hpp"
#include "graintrace/io/atomic.hpp"
#include "graintrace/io/provenance.hpp"
#include "graintrace/io/schema.hpp"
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
  const std::filesystem::path folder = std::filesystem::absolute(xdmf).parent_path();
  const std::string triax_ref = std::filesystem::relative(std::filesystem::absolute(triax_path), folder).string();
  const std::string sidecar_ref = summary.sidecar.filename().string();

  struct Counts {
    std::size_t particles = 0, contacts = 0, nodes = 0;
  };
  std::vector<Counts> counts;
  {
    io::AtomicOutput out(summary.sidecar);
    io::File side = io::File::create(out.temp_path());
    const io::Group side_root = side.root();
    side_root.set_attribute("description",
                            std::string("gt-xdmf helper for ") + triax_ref +
                                ": per snapshot, nodes = particle positions then image-shifted copies of the second "
                                "particle of contacts crossing the periodic boundary; connectivity = rows into nodes; "
                                "box_nodes = cell corners");
    side_root.set_attribute("source", triax_ref);
    const io::Group side_snapshots = side_root.create_group("snapshots");
    for (const auto& info : snapshots) {
      const io::Group g = root.open_group("snapshots/" + info.name);
      const auto ids = g.read<std::int64_t>("id");
      const auto position = g.read<double>("position");
      const auto pairs = g.read<std::int64_t>("contact_particle_id");
      const auto image = g.read<std::int32_t>("contact_image");
      const auto edges = g.read<double>("edges");  // rows = lattice vectors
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
            throw bad_input(triax_path.string() + ": /snapshots/" + info.name + "/contact_particle_id row " +
                            std::to_string(c) + " names particle " + std::to_string(pairs[2 * c + e]) +
                            ", which is not in /snapshots/" + info.name + "/id");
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
      std::vector<double> box;
      for (const auto& f : std::array<std::array<int, 3>, 8>{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                                              {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}})
        for (int i = 0; i < 3; ++i) {
          double x = 0;
          for (int j = 0; j < 3; ++j) x += f[static_cast<std::size_t>(j)] * edges[static_cast<std::size_t>(3 * j + i)];
          box.push_back(x);
        }
      const io::Group s = side_snapshots.create_group(info.name);
      s.write("nodes", nodes, {nodes.size() / 3, 3}, "m");
      s.write("connectivity", connectivity, {q, 2}, "");
      s.write("box_nodes", box, {8, 3}, "m");
      counts.push_back({ids.size(), q, nodes.size() / 3});
      summary.contacts += q;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    io::write_provenance(side_root, provenance, wall);
    side.close();
    out.commit();
  }

  std::string x = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
                  "<!-- Written by gt-xdmf from " + html_escape(triax_ref) +
                  " (read in place) and " + html_escape(sidecar_ref) +
                  " (contact connectivity and image nodes). Open in ParaView with the XDMF3 reader; "
                  "Point Gaussian or Glyph (scale by radius) draws the particles. -->\n"
                  "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n  <Domain>\n"
                  "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < snapshots.size(); ++k) {
    const auto& info = snapshots[k];
    const Counts& c = counts[k];
    const std::string name = html_escape(info.name);
    const std::string in_triax = triax_ref + ":/snapshots/" + info.name + "/";
    const std::string in_side = sidecar_ref + ":/snapshots/" + info.name + "/";
    const std::string p = std::to_string(c.particles), q = std::to_string(c.contacts);
    const double t = options.time_value == "time" ? info.time : -info.strain;
    x += "      <Grid Name=\"" + name + "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
    x += "        <Time Value=\"" + real(t) + "\"/>\n";
    x += "        <Information Name=\"strain_eps11\" Value=\"" + real(info.strain) + "\"/>\n";
    x += "        <Information Name=\"step\" Value=\"" + std::to_string(info.step) + "\"/>\n";
    x += "        <Information Name=\"time\" Value=\"" + real(info.time) + "\"/>\n";
    const std::string in = "            ";
    if (c.particles > 0) {
      x += "        <Grid Name=\"particles\" GridType=\"Uniform\">\n";
      x += "          <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + p + "\" NodesPerElement=\"1\"/>\n";
      x += "          <Geometry GeometryType=\"XYZ\">\n" + data_item({p + " 3", "Float", 8, in_triax + "position"}, in) +
           "          </Geometry>\n";
      x += attribute("radius", "Scalar", "Node", {p, "Float", 8, in_triax + "radius"}, "          ");
      x += attribute("velocity", "Vector", "Node", {p + " 3", "Float", 8, in_triax + "velocity"}, "          ");
      x += attribute("angular_velocity", "Vector", "Node", {p + " 3", "Float", 8, in_triax + "angular_velocity"}, "          ");
      x += attribute("id", "Scalar", "Node", {p, "Int", 8, in_triax + "id"}, "          ");
      x += "        </Grid>\n";
    }
    if (c.contacts > 0) {
      x += "        <Grid Name=\"contacts\" GridType=\"Uniform\">\n";
      x += "          <Topology TopologyType=\"Polyline\" NumberOfElements=\"" + q + "\" NodesPerElement=\"2\">\n" +
           data_item({q + " 2", "Int", 8, in_side + "connectivity"}, in) + "          </Topology>\n";
      x += "          <Geometry GeometryType=\"XYZ\">\n" +
           data_item({std::to_string(c.nodes) + " 3", "Float", 8, in_side + "nodes"}, in) + "          </Geometry>\n";
      x += attribute("normal_force", "Scalar", "Cell", {q, "Float", 8, in_triax + "contact_normal_force"}, "          ");
      x += attribute("tangential_force", "Vector", "Cell", {q + " 3", "Float", 8, in_triax + "contact_tangential_force"},
                     "          ");
      x += attribute("sliding", "Scalar", "Cell", {q, "UChar", 1, in_triax + "contact_sliding"}, "          ");
      x += "        </Grid>\n";
    }
    x += "        <Grid Name=\"box\" GridType=\"Uniform\">\n";
    x += "          <Topology TopologyType=\"Hexahedron\" NumberOfElements=\"1\">\n"
         "            <DataItem Dimensions=\"1 8\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">0 1 2 3 4 5 6 7</DataItem>\n"
         "          </Topology>\n";
    x += "          <Geometry GeometryType=\"XYZ\">\n" + data_item({"8 3", "Float", 8, in_side + "box_nodes"}, in) +
         "          </Geometry>\n";
    x += "        </Grid>\n";
    x += "      </Grid>\n";
  }
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  io::write_text_atomically(xdmf, x);
  summary.snapshots = snapshots.size();
  return summary;
}

}  // namespace graintrace::report
