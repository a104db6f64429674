#include "graintrace/report/measures.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "graintrace/core/error.hpp"
#include "graintrace/core/params.hpp"
#include "graintrace/report/paper_reference.hpp"

namespace graintrace::report {
namespace {

constexpr const char* k_schema = "graintrace.measures";
constexpr int k_version = 1;
constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();

bool known_paper_id(const std::string& id) {
  for (const auto& v : paper::k_values)
    if (v.id == id) return true;
  return false;
}

std::string paper_cell(const paper::Value& v) {
  const std::string relation = v.relation == "=" ? "" : (v.relation == "<" ? "< " : "~ ");
  return relation + format_number(v.value, 4);
}

}  // namespace

std::string measures_yaml(const MeasureSet& set) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap << YAML::Key << "schema" << YAML::Value << k_schema << YAML::Key << "version" << YAML::Value
      << k_version << YAML::Key << "shape" << YAML::Value << set.shape << YAML::Key << "inputs" << YAML::Value
      << YAML::BeginMap;
  for (const auto& [role, sha] : set.inputs) out << YAML::Key << role << YAML::Value << sha;
  out << YAML::EndMap;
  if (!set.parameters.empty()) {
    out << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
    for (const auto& [role, text] : set.parameters) out << YAML::Key << role << YAML::Value << YAML::Literal << text;
    out << YAML::EndMap;
  }
  out << YAML::Key << "measures" << YAML::Value << YAML::BeginSeq;
  for (const auto& m : set.measures) {
    out << YAML::BeginMap << YAML::Key << "key" << YAML::Value << m.key << YAML::Key << "value" << YAML::Value;
    if (std::isnan(m.value)) out << ".nan";
    else if (std::isinf(m.value)) out << (m.value > 0 ? ".inf" : "-.inf");
    else out << m.value;
    out << YAML::Key << "unit" << YAML::Value << m.unit << YAML::Key << "paper" << YAML::Value << m.paper << YAML::Key
        << "label" << YAML::Value << m.label << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::string MeasureSet::parameter(const std::string& key) const {
  // The loading's parameters first: a setting of gt-triax is also a parameter of gt-compact.
  std::vector<std::pair<std::string, std::string>> ordered;
  for (const auto& entry : parameters)
    if (entry.first == "triax") ordered.push_back(entry);
  for (const auto& entry : parameters)
    if (entry.first != "triax") ordered.push_back(entry);
  for (const auto& [role, text] : ordered) {
    try {
      const YAML::Node node = YAML::Load(text);
      if (node.IsMap() && node[key]) {
        if (node[key].IsScalar()) return node[key].Scalar();
        YAML::Emitter out;
        out << YAML::Flow << node[key];
        return out.c_str();
      }
    } catch (const YAML::Exception&) {
      continue;  // not YAML: nothing to find in it
    }
  }
  return "";
}

MeasureSet read_measures(const std::filesystem::path& path) {
  const std::string file = path.string();
  const YAML::Node root = load_yaml_file(file);
  auto fail = [&](const YAML::Node& node, const std::string& what) { throw bad_input(yaml_where(file, node) + ": " + what); };
  if (!root.IsMap()) fail(root, "expected a mapping (a measures.yaml written by gt-report)");
  static const std::set<std::string> top = {"schema", "version", "shape", "inputs", "parameters", "measures"};
  for (const auto& item : root)
    if (top.count(item.first.Scalar()) == 0) fail(item.first, "unknown key '" + item.first.Scalar() + "'");
  for (const char* key : {"schema", "version", "measures"})
    if (!root[key]) fail(root, "key '" + std::string(key) + "' is missing");
  if (!root["schema"].IsScalar() || root["schema"].Scalar() != k_schema)
    fail(root["schema"], "key 'schema': expected " + std::string(k_schema) + ", found '" +
                             (root["schema"].IsScalar() ? root["schema"].Scalar() : std::string("<not a scalar>")) + "'");
  if (!root["version"].IsScalar() || root["version"].Scalar() != std::to_string(k_version))
    fail(root["version"], "key 'version': expected " + std::to_string(k_version));
  MeasureSet set;
  set.source = file;
  if (root["shape"]) {
    if (!root["shape"].IsScalar()) fail(root["shape"], "key 'shape': expected a string");
    set.shape = root["shape"].Scalar();
  }
  if (root["inputs"]) {
    if (!root["inputs"].IsMap()) fail(root["inputs"], "key 'inputs': expected a mapping role -> SHA-256");
    for (const auto& item : root["inputs"]) {
      if (!item.second.IsScalar()) fail(item.second, "key 'inputs." + item.first.Scalar() + "': expected a string");
      set.inputs.emplace_back(item.first.Scalar(), item.second.Scalar());
    }
  }
  if (root["parameters"]) {
    if (!root["parameters"].IsMap()) fail(root["parameters"], "key 'parameters': expected a mapping role -> YAML text");
    for (const auto& item : root["parameters"]) {
      if (!item.second.IsScalar()) fail(item.second, "key 'parameters." + item.first.Scalar() + "': expected a string");
      set.parameters.emplace_back(item.first.Scalar(), item.second.Scalar());
    }
  }
  const YAML::Node list = root["measures"];
  if (!list.IsSequence()) fail(list, "key 'measures': expected a list");
  std::set<std::string> seen;
  static const std::set<std::string> fields = {"key", "value", "unit", "paper", "label"};
  for (std::size_t k = 0; k < list.size(); ++k) {
    const YAML::Node m = list[k];
    const std::string where = "measures[" + std::to_string(k) + "]";
    if (!m.IsMap()) fail(m, "key '" + where + "': expected a mapping");
    for (const auto& item : m)
      if (fields.count(item.first.Scalar()) == 0) fail(item.first, "key '" + where + "." + item.first.Scalar() + "': unknown");
    for (const char* f : {"key", "value"})
      if (!m[f] || !m[f].IsScalar()) fail(m, "key '" + where + "." + f + "': missing or not a scalar");
    Measure out{m["key"].Scalar(), m["label"] ? m["label"].Scalar() : "", m["unit"] ? m["unit"].Scalar() : "1", k_nan,
                m["paper"] ? m["paper"].Scalar() : ""};
    if (!seen.insert(out.key).second) fail(m["key"], "key '" + where + ".key': '" + out.key + "' is listed twice");
    const std::string text = m["value"].Scalar();
    if (text == ".nan" || text == ".NaN") {
      out.value = k_nan;
    } else {
      try {
        out.value = m["value"].as<double>();
      } catch (const YAML::Exception&) {
        fail(m["value"], "key '" + where + ".value': expected a number, found '" + text + "'");
      }
    }
    if (!out.paper.empty() && !known_paper_id(out.paper))
      fail(m["paper"], "key '" + where + ".paper': '" + out.paper + "' is not a row of the paper's values (paper_reference.hpp)");
    set.measures.push_back(std::move(out));
  }
  return set;
}

namespace {

// Keys in the order the first set that has them lists them; each set's measures by key.
struct KeyIndex {
  std::vector<std::string> keys;
  std::map<std::string, const Measure*> first;
  std::vector<std::map<std::string, const Measure*>> by_set;
  explicit KeyIndex(const std::vector<const MeasureSet*>& sets) : by_set(sets.size()) {
    for (std::size_t s = 0; s < sets.size(); ++s)
      for (const auto& m : sets[s]->measures) {
        by_set[s][m.key] = &m;
        if (first.emplace(m.key, &m).second) keys.push_back(m.key);
      }
  }
  // The finite values of `key` over the sets, and its mean (NaN: none).
  [[nodiscard]] std::vector<double> finite(const std::string& key) const {
    std::vector<double> out;
    for (const auto& set : by_set) {
      const auto it = set.find(key);
      if (it != set.end() && std::isfinite(it->second->value)) out.push_back(it->second->value);
    }
    return out;
  }
};

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return k_nan;
  double mean = 0;
  for (double x : v) mean += x;
  return mean / static_cast<double>(v.size());
}

// Every run's value, their mean and scatter, and the paper's, for runs of one shape.
Table runs_table(const std::vector<const MeasureSet*>& sets, const std::vector<std::string>& labels,
                 const std::string& title) {
  const KeyIndex index(sets);
  Table t{title, {"measure", "key", "unit"}, {}, {false, false, false}, ""};
  for (const auto& label : labels) {
    t.header.push_back(label);
    t.paper_columns.push_back(false);
  }
  for (const char* h : {"n", "mean", "scatter (std)", "paper", "mean / paper", "paper's bound met by every run"}) {
    t.header.push_back(h);
    t.paper_columns.push_back(std::string(h) == "paper");
  }
  for (const auto& key : index.keys) {
    const Measure& m = *index.first.at(key);
    std::vector<std::string> row = {m.label, key, m.unit};
    for (const auto& set : index.by_set) {
      const auto it = set.find(key);
      row.push_back(it == set.end() ? "—" : format_number(it->second->value, 4));
    }
    const std::vector<double> finite = index.finite(key);
    const double mean = mean_of(finite);
    double scatter = k_nan;
    if (finite.size() >= 2) {
      double ss = 0;
      for (double v : finite) ss += (v - mean) * (v - mean);
      scatter = std::sqrt(ss / static_cast<double>(finite.size() - 1));
    }
    row.push_back(std::to_string(finite.size()));
    row.push_back(format_number(mean, 4));
    row.push_back(finite.size() >= 2 ? format_number(scatter, 3) : finite.empty() ? "—" : "— (one run)");
    if (m.paper.empty()) {
      row.insert(row.end(), {"—", "—", "—"});
    } else {
      const paper::Value& p = paper::value(m.paper);
      row.push_back(paper_cell(p));
      row.push_back(p.relation == "<" || p.value == 0 ? "—" : format_number(mean / p.value, 3));
      if (p.relation == "<") {
        // Judged over the runs that give the value; a run that cannot give it is named, not failed.
        bool all = !finite.empty();
        for (double v : finite) all = all && v < p.value;
        const std::string of = finite.size() == sets.size() ? ""
                                                             : " (the " + std::to_string(finite.size()) + " of " +
                                                                   std::to_string(sets.size()) + " runs that give it)";
        row.push_back(finite.empty() ? "—" : (all ? "yes" : "NO") + of);
      } else {
        row.push_back("—");
      }
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

Document compare_document(const std::vector<MeasureSet>& sets, const std::vector<std::string>& labels,
                          const std::string& version) {
  if (sets.empty()) throw bad_input("gt-compare needs at least one measures.yaml (-i)");
  Document doc;
  doc.title = "graintrace comparison of " + std::to_string(sets.size()) + " runs";
  std::string from;
  for (std::size_t k = 0; k < sets.size(); ++k) from += (k ? ", " : "") + labels[k] + " (" + sets[k].source + ")";
  doc.subtitle = "Written by gt-compare " + version + " from " + from +
                 ". Mean and scatter (sample standard deviation, n − 1) are over the runs that give a finite value; the "
                 "paper's values (shaded) are typed in once, in libs/report/paper_reference.hpp.";
  // Runs of one shape are compared with each other; runs of several shapes (the paper's two
  // assemblies) get a table per shape, each with its own column of the paper, then the
  // shapes' means side by side.
  std::vector<std::string> shapes;
  std::map<std::string, std::vector<const MeasureSet*>> sets_of;
  std::map<std::string, std::vector<std::string>> labels_of;
  for (std::size_t k = 0; k < sets.size(); ++k) {
    if (!sets_of.contains(sets[k].shape)) shapes.push_back(sets[k].shape);
    sets_of[sets[k].shape].push_back(&sets[k]);
    labels_of[sets[k].shape].push_back(labels[k]);
  }
  if (shapes.size() == 1) {
    doc.sections.push_back({"comparison", "Measures side by side",
                            {runs_table(sets_of.at(shapes[0]), labels, "Each run's value, their mean and scatter, and the paper's")}});
  } else {
    Table both{"The assemblies side by side: each shape's mean over its runs and the paper's value for that shape",
               {"measure", "key", "unit"}, {}, {false, false, false}, ""};
    std::vector<KeyIndex> indices;
    for (const auto& shape : shapes) {
      indices.emplace_back(sets_of.at(shape));
      both.header.insert(both.header.end(), {"ours: " + shape + " (mean of " + std::to_string(sets_of.at(shape).size()) + ")",
                                             "paper: " + shape});
      both.paper_columns.insert(both.paper_columns.end(), {false, true});
    }
    std::vector<std::string> keys;
    std::set<std::string> seen;
    for (const auto& index : indices)
      for (const auto& key : index.keys)
        if (seen.insert(key).second) keys.push_back(key);
    for (const auto& key : keys) {
      const Measure* any = nullptr;
      for (const auto& index : indices)
        if (any == nullptr && index.first.contains(key)) any = index.first.at(key);
      std::vector<std::string> row = {any->label, key, any->unit};
      for (const auto& index : indices) {
        const auto it = index.first.find(key);
        if (it == index.first.end()) {
          row.insert(row.end(), {"—", "—"});
          continue;
        }
        const std::vector<double> finite = index.finite(key);
        row.push_back(finite.empty() ? "—" : format_number(mean_of(finite), 4));
        row.push_back(it->second->paper.empty() ? "—" : paper_cell(paper::value(it->second->paper)));
      }
      both.rows.push_back(std::move(row));
    }
    std::vector<Block> blocks;
    blocks.emplace_back(std::move(both));
    for (const auto& shape : shapes)
      blocks.emplace_back(runs_table(sets_of.at(shape), labels_of.at(shape),
                                     shape + ": each run's value, their mean and scatter, and the paper's for " + shape));
    doc.sections.push_back({"comparison", "Measures side by side", std::move(blocks)});
  }
  Table inputs{"What each run's report was computed from (measures.yaml inputs)", {"run", "shape", "role", "SHA-256"}, {}, {}, ""};
  for (std::size_t s = 0; s < sets.size(); ++s)
    for (const auto& [role, sha] : sets[s].inputs) inputs.rows.push_back({labels[s], sets[s].shape, role, sha});
  doc.sections.push_back({"inputs", "Inputs", {std::move(inputs)}, true});
  return doc;
}

}  // namespace graintrace::report
