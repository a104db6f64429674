// File kinds and their layouts. Each kind is described by one machine-readable file in
// data_schema/ (embedded into this library at build time); writers stamp a file with its kind
// and version, readers open files through `open_checked`, which refuses another kind or
// version and checks every required group, attribute and dataset (type, shape, unit).
// Errors name the file, the dataset or attribute, what was found and what was expected.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "graintrace/io/h5.hpp"

namespace graintrace::io {

/// One schema file as embedded at build time.
struct EmbeddedSchema {
  const char* file_name;  ///< e.g. "packing.yaml"
  const char* text;       ///< its YAML text
};
[[nodiscard]] const std::vector<EmbeddedSchema>& embedded_schemas();

/// An attribute a group or the root must carry.
struct AttributeRule {
  std::string name;
  Dtype dtype;
  std::vector<std::string> shape;  ///< empty: scalar
  bool required = true;            ///< `required: false`: absent in files of older writers
};

/// A group that must exist, with its required attributes.
struct GroupRule {
  std::string path;
  std::vector<AttributeRule> attributes;
  bool required = true;
};

/// A dataset with its element type, shape (numbers or dimension names) and unit.
struct DatasetRule {
  std::string path;
  Dtype dtype;
  std::vector<std::string> shape;
  std::string unit;
  bool required = true;
  std::string description;
  bool nonfinite = false;  ///< documented to hold NaN or infinity ("nonfinite: true"); else none may
};

/// One file kind.
struct Schema {
  std::string name;          ///< e.g. "graintrace.packing"
  std::int64_t version = 0;  ///< bumped when the layout changes
  std::string description;   ///< what the file holds
  bool abstract = false;     ///< a fragment other kinds extend; no file is of this kind
  std::vector<std::string> extends;  ///< kinds whose rules this one includes
  std::map<std::string, std::string> dimensions;  ///< dimension name -> meaning
  std::vector<GroupRule> groups;
  std::vector<DatasetRule> datasets;
};

/// The schema of a kind, e.g. schema("graintrace.packing"); common rules are merged in.
[[nodiscard]] const Schema& schema(const std::string& name);
/// Every kind known to this build.
[[nodiscard]] std::vector<std::string> schema_names();

/// Writes the root's kind stamp and the /h5md metadata (creator, version).
void stamp(const Group& root, const Schema& kind, const std::string& program, const std::string& version);

/// Kind and version a file claims, or throws bad_input naming the file.
struct Stamp {
  std::string name;
  std::int64_t version = 0;
};
[[nodiscard]] Stamp read_stamp(const File& file);

/// Where a float dataset of `file` holds NaN or infinity that `kind` does not document for it:
/// "dataset /series/pressure holds NaN at element 12 (row 12)", or "" when there is none.
[[nodiscard]] std::string find_nonfinite(const File& file, const Schema& kind);

/// Checks a file against a schema; throws bad_input with file, dataset, found and expected.
void validate(const File& file, const Schema& kind);

/// Opens `path` read-only and validates it as `kind` (one of `kinds` when several are accepted).
[[nodiscard]] File open_checked(const std::string& path, const std::vector<std::string>& kinds);

}  // namespace graintrace::io
