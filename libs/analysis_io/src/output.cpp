// Output file skeleton shared by the three analysis programs (output.hpp).
#include "graintrace/analysis_io/output.hpp"

#include "graintrace/io/atomic.hpp"
#include "graintrace/io/provenance.hpp"
#include "graintrace/io/schema.hpp"

namespace graintrace::analysis_io {

void write_output_file(const std::filesystem::path& path, const std::string& kind, const Provenance& provenance,
                       double wall_seconds, const std::function<void(const io::Group& root)>& body) {
  io::AtomicOutput output(path);
  {
    io::File file = io::File::create(output.temp_path());
    const io::Group root = file.root();
    io::stamp(root, io::schema(kind), provenance.program, provenance.version);
    body(root);
    io::write_provenance(root, provenance, wall_seconds);
    file.close();
  }
  output.commit();
}

void write_reals(const io::Group& group, const std::string& name, const std::vector<double>& values,
                 const std::string& unit) {
  group.write(name, values, {values.size()}, unit);
}

void write_integers(const io::Group& group, const std::string& name, const std::vector<std::int64_t>& values,
                    const std::string& unit) {
  group.write(name, values, {values.size()}, unit);
}

}  // namespace graintrace::analysis_io
