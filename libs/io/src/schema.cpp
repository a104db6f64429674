#include "graintrace/io/schema.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>

#include "graintrace/core/error.hpp"

namespace graintrace::io {

namespace {

constexpr const char* common_schema_name = "graintrace.common";

Dtype parse_dtype(const std::string& text, const std::string& where) {
  for (auto dtype : {Dtype::float64, Dtype::int64, Dtype::int32, Dtype::uint8, Dtype::string})
    if (text == dtype_name(dtype)) return dtype;
  throw std::logic_error(where + ": unknown dtype " + text);
}

std::vector<std::string> parse_shape(const YAML::Node& node) {
  std::vector<std::string> shape;
  if (node)
    for (const auto& d : node) shape.push_back(d.as<std::string>());
  return shape;
}

Schema parse_schema(const EmbeddedSchema& source) {
  const std::string where = std::string("data_schema/") + source.file_name;
  const YAML::Node root = YAML::Load(source.text);
  Schema kind;
  kind.name = root["schema"].as<std::string>();
  kind.abstract = root["abstract"] && root["abstract"].as<bool>();
  if (root["extends"])
    for (const auto& base : root["extends"]) kind.extends.push_back(base.as<std::string>());
  kind.version = root["version"].as<std::int64_t>();
  kind.description = root["description"] ? root["description"].as<std::string>() : "";
  for (const auto& d : root["dimensions"]) kind.dimensions[d.first.as<std::string>()] = d.second.as<std::string>();
  for (const auto& g : root["groups"]) {
    GroupRule rule;
    rule.path = g.first.as<std::string>();
    rule.required = !g.second["required"] || g.second["required"].as<bool>();
    for (const auto& a : g.second["attributes"])
      rule.attributes.push_back({a.first.as<std::string>(), parse_dtype(a.second["type"].as<std::string>(), where),
                                 parse_shape(a.second["shape"]),
                                 !a.second["required"] || a.second["required"].as<bool>()});
    kind.groups.push_back(std::move(rule));
  }
  for (const auto& d : root["datasets"]) {
    DatasetRule rule;
    rule.path = d.first.as<std::string>();
    rule.dtype = parse_dtype(d.second["dtype"].as<std::string>(), where);
    rule.shape = parse_shape(d.second["shape"]);
    rule.unit = d.second["unit"].as<std::string>();
    rule.required = !d.second["required"] || d.second["required"].as<bool>();
    rule.description = d.second["description"] ? d.second["description"].as<std::string>() : "";
    rule.nonfinite = d.second["nonfinite"] && d.second["nonfinite"].as<bool>();
    kind.datasets.push_back(std::move(rule));
  }
  return kind;
}

const std::map<std::string, Schema>& all_schemas() {
  static const std::map<std::string, Schema> table = [] {
    std::map<std::string, Schema> parsed;
    for (const auto& source : embedded_schemas()) {
      Schema kind = parse_schema(source);
      parsed.emplace(kind.name, std::move(kind));
    }
    // Resolve `extends` (common is the implicit base of every kind): bases' rules come first.
    std::map<std::string, Schema> resolved;
    std::function<const Schema&(const std::string&, int)> resolve = [&](const std::string& name, int depth) -> const Schema& {
      if (const auto done = resolved.find(name); done != resolved.end()) return done->second;
      const auto source = parsed.find(name);
      if (source == parsed.end() || depth > 8) throw std::logic_error("data_schema: cannot resolve schema " + name);
      Schema kind = source->second;
      std::vector<std::string> bases = kind.extends;
      if (name != common_schema_name) bases.insert(bases.begin(), common_schema_name);
      std::vector<GroupRule> groups;
      std::vector<DatasetRule> datasets;
      for (const auto& base_name : bases) {
        const Schema& base = resolve(base_name, depth + 1);
        for (const auto& g : base.groups)
          if (std::none_of(groups.begin(), groups.end(), [&](const GroupRule& r) { return r.path == g.path; }))
            groups.push_back(g);
        for (const auto& d : base.datasets)
          if (std::none_of(datasets.begin(), datasets.end(), [&](const DatasetRule& r) { return r.path == d.path; }))
            datasets.push_back(d);
        kind.dimensions.insert(base.dimensions.begin(), base.dimensions.end());
      }
      groups.insert(groups.end(), kind.groups.begin(), kind.groups.end());
      datasets.insert(datasets.end(), kind.datasets.begin(), kind.datasets.end());
      kind.groups = std::move(groups);
      kind.datasets = std::move(datasets);
      return resolved.emplace(name, std::move(kind)).first->second;
    };
    for (const auto& [name, kind] : parsed) resolve(name, 0);
    return resolved;
  }();
  return table;
}

std::string shape_text(const Shape& shape) {
  std::string text = "[";
  for (std::size_t k = 0; k < shape.size(); ++k) text.append(k ? ", " : "").append(std::to_string(shape[k]));
  return text + "]";
}

std::string rule_shape_text(const std::vector<std::string>& shape) {
  std::string text = "[";
  for (std::size_t k = 0; k < shape.size(); ++k) text.append(k ? ", " : "").append(shape[k]);
  return text + "]";
}

}  // namespace

const Schema& schema(const std::string& name) {
  const auto& table = all_schemas();
  const auto it = table.find(name);
  if (it == table.end()) throw std::logic_error("no schema named " + name);
  return it->second;
}

std::vector<std::string> schema_names() {
  std::vector<std::string> names;
  for (const auto& [name, kind] : all_schemas())
    if (!kind.abstract) names.push_back(name);
  return names;
}

void stamp(const Group& root, const Schema& kind, const std::string& program, const std::string& version) {
  root.set_attribute("schema", kind.name);
  root.set_attribute("schema_version", kind.version);
  const Group h5md = root.create_group("h5md");
  h5md.set_attribute("version", std::vector<std::int64_t>{1, 1});
  const Group creator = h5md.create_group("creator");
  creator.set_attribute("name", program);
  creator.set_attribute("version", version);
  const Group author = h5md.create_group("author");
  author.set_attribute("name", std::string("graintrace"));
}

Stamp read_stamp(const File& file) {
  const Group root = file.root();
  if (!root.has_attribute("schema") || !root.has_attribute("schema_version"))
    throw bad_input(file.name() + ": attribute /schema is missing (not a graintrace file)");
  return {root.string_attribute("schema"), root.integer_attribute("schema_version")};
}

namespace {
// Expands a rule path with one '*' component into the paths present in the file.
std::vector<std::string> expand(const Group& root, const std::string& path) {
  const auto star = path.find("/*");
  if (star == std::string::npos) return {path};
  const std::string parent = path.substr(0, star);
  const std::string rest = path.substr(star + 2);
  std::vector<std::string> paths;
  if (!root.has(parent.empty() ? "/" : parent)) return paths;
  for (const auto& child : root.open_group(parent.empty() ? "/" : parent).children()) {
    const std::string candidate = parent + "/" + child;
    if (root.has(candidate) && !root.is_dataset(candidate)) paths.push_back(candidate + rest);
  }
  return paths;
}
// The instance a wildcard path was expanded for ("/snapshots/0a" of "/snapshots/0a/id"), or "".
std::string instance_of(const std::string& rule, const std::string& path) {
  const auto star = rule.find("/*");
  if (star == std::string::npos) return "";
  const auto end = path.find('/', star + 1);
  return path.substr(0, end);
}
}  // namespace

namespace {
// Whether a rule path ("/snapshots/*/position") names `path` ("/snapshots/0a/position").
bool rule_matches(const std::string& rule, const std::string& path) {
  std::size_t r = 0, p = 0;
  while (r < rule.size() && p < path.size()) {
    if (rule[r] == '*') {
      const auto next = path.find('/', p);
      p = next == std::string::npos ? path.size() : next;
      ++r;
      continue;
    }
    if (rule[r] != path[p]) return false;
    ++r;
    ++p;
  }
  return r == rule.size() && p == path.size();
}

void collect_datasets(const Group& group, std::vector<std::string>& out) {
  for (const auto& name : group.children()) {
    const std::string path = group.child_path(name);
    if (group.is_dataset(name)) out.push_back(path);
    else if (group.has(name)) collect_datasets(group.open_group(name), out);
  }
}
}  // namespace

std::string find_nonfinite(const File& file, const Schema& kind) {
  const Group root = file.root();
  std::vector<std::string> datasets;
  collect_datasets(root, datasets);
  for (const auto& path : datasets) {
    if (root.dataset_dtype(path) != Dtype::float64) continue;
    if (std::any_of(kind.datasets.begin(), kind.datasets.end(),
                    [&](const DatasetRule& r) { return r.nonfinite && rule_matches(r.path, path); }))
      continue;
    Shape shape;
    const auto values = root.read<double>(path, &shape);
    for (std::size_t k = 0; k < values.size(); ++k)
      if (!std::isfinite(values[k])) {
        const std::size_t row_size = shape.size() > 1 ? values.size() / std::max<hsize_t>(shape[0], 1) : 1;
        return "dataset " + path + " holds " + (std::isnan(values[k]) ? "NaN" : "infinity") + " at element " +
               std::to_string(k) + " (row " + std::to_string(k / std::max<std::size_t>(row_size, 1)) + ")";
      }
  }
  return "";
}

void require_finite(const File& file) {
  const Group root = file.root();
  if (!root.has_attribute("schema")) return;
  const std::string name = root.string_attribute("schema");
  const auto& table = all_schemas();
  const auto kind = table.find(name);
  if (kind == table.end()) return;
  const std::string found = find_nonfinite(file, kind->second);
  if (!found.empty())
    throw numerical_failure(file.name() + ": refusing to write a non-finite value: " + found + " (schema " + name +
                            " allows none there)");
}

void validate(const File& file, const Schema& kind) {
  const Group root = file.root();
  const Stamp found = read_stamp(file);
  if (found.name != kind.name || found.version != kind.version)
    throw bad_input(file.name() + ": attribute /schema is " + found.name + " version " + std::to_string(found.version) +
                    ", expected " + kind.name + " version " + std::to_string(kind.version));
  std::map<std::string, std::pair<hsize_t, std::string>> bound;  // dimension -> (size, dataset that set it)
  auto check_dimension = [&](const std::string& symbol, const std::string& key, hsize_t size, const std::string& where,
                             const std::string& expected) {
    if (std::isdigit(static_cast<unsigned char>(symbol.front()))) {
      if (std::stoull(symbol) != size) throw bad_input(where + ", expected " + expected);
      return;
    }
    const auto [it, inserted] = bound.emplace(key, std::make_pair(size, where));
    if (!inserted && it->second.first != size)
      throw bad_input(where + ", expected " + expected + " with " + symbol + " = " + std::to_string(it->second.first));
  };
  for (const auto& rule : kind.groups) {
    for (const auto& path : expand(root, rule.path)) {
      if (!root.has(path)) {
        if (!rule.required) continue;
        throw bad_input(file.name() + ": group " + path + " is missing (schema " + kind.name + ", version " +
                        std::to_string(kind.version) + ")");
      }
      const Group group = root.open_group(path);
      for (const auto& attribute : rule.attributes)
        if (attribute.required && !group.has_attribute(attribute.name))
          throw bad_input(file.name() + ": attribute " + path + "@" + attribute.name + " is missing (schema " +
                          kind.name + ", version " + std::to_string(kind.version) + ")");
    }
  }
  // A group marked required: false may be absent with everything under it.
  auto under_absent_optional_group = [&](const std::string& path) {
    for (auto slash = path.rfind('/'); slash != std::string::npos && slash > 0; slash = path.rfind('/', slash - 1)) {
      const std::string parent = path.substr(0, slash);
      if (root.has(parent)) return false;
      for (const auto& rule : kind.groups)
        if (rule.path == parent && !rule.required) return true;
    }
    return false;
  };
  for (const auto& rule : kind.datasets)
    for (const auto& path : expand(root, rule.path)) {
    const std::string instance = instance_of(rule.path, path);  // dimensions "X*" bind per instance
    const std::string where = file.name() + ": dataset " + path;
    if (!root.is_dataset(path)) {
      if (!rule.required && !root.has(path)) continue;
      if (!root.has(path) && under_absent_optional_group(path)) continue;
      throw bad_input(where + " is missing (schema " + kind.name + ", version " + std::to_string(kind.version) + ")");
    }
    const Dtype dtype = root.dataset_dtype(path);
    if (dtype != rule.dtype)
      throw bad_input(where + " has type " + dtype_name(dtype) + ", expected " + dtype_name(rule.dtype));
    const Shape shape = root.dataset_shape(path);
    const std::string expected = rule_shape_text(rule.shape);
    if (shape.size() != rule.shape.size())
      throw bad_input(where + " has shape " + shape_text(shape) + ", expected " + expected);
    for (std::size_t k = 0; k < shape.size(); ++k)
      check_dimension(rule.shape[k], rule.shape[k].back() == '*' ? rule.shape[k] + instance : rule.shape[k], shape[k],
                      where + " has shape " + shape_text(shape), expected);
    const std::string unit = root.dataset_unit(path);
    if (unit != rule.unit)
      throw bad_input(where + " has unit '" + unit + "', expected '" + rule.unit + "'");
  }
  if (const std::string found = find_nonfinite(file, kind); !found.empty())
    throw bad_input(file.name() + ": " + found + "; schema " + kind.name + " allows none there (damaged or "
                    "written by a faulty program)");
}

File open_checked(const std::string& path, const std::vector<std::string>& kinds) {
  File file = File::open_read(path);
  const Stamp found = read_stamp(file);
  for (const auto& name : kinds)
    if (found.name == name) {
      validate(file, schema(name));
      return file;
    }
  std::string expected;
  for (const auto& name : kinds)
    expected.append(expected.empty() ? "" : " or ").append(name) += " version " + std::to_string(schema(name).version);
  throw bad_input(path + ": attribute /schema is " + found.name + " version " + std::to_string(found.version) +
                  ", expected " + expected);
}

}  // namespace graintrace::io
