#include "graintrace/core/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "graintrace/core/error.hpp"

namespace graintrace {

std::string_view param_type_name(ParamType type) {
  switch (type) {
    case ParamType::integer: return "integer";
    case ParamType::real: return "real";
    case ParamType::boolean: return "boolean";
    case ParamType::string: return "string";
    case ParamType::real_list: return "real_list";
    case ParamType::string_list: return "string_list";
  }
  return "?";
}

static ParamType param_type_from_name(const std::string& name, const std::string& where) {
  for (auto type : {ParamType::integer, ParamType::real, ParamType::boolean, ParamType::string,
                    ParamType::real_list, ParamType::string_list})
    if (param_type_name(type) == name) return type;
  throw bad_input(where + ": unknown parameter type '" + name + "'");
}

bool Range::contains(double value) const {
  if (min_open ? !(value > min) : !(value >= min)) return false;
  return max_open ? value < max : value <= max;
}

std::string Range::text() const {
  auto end = [](double v) { return std::isinf(v) ? std::string(v < 0 ? "-inf" : "inf") : format_real(v); };
  return std::string(min_open || std::isinf(min) ? "(" : "[") + end(min) + ", " + end(max) +
         (max_open || std::isinf(max) ? ")" : "]");
}

Range Range::parse(const std::string& text, const std::string& where) {
  Range range;
  const auto comma = text.find(',');
  if (text.size() < 5 || comma == std::string::npos || (text.front() != '(' && text.front() != '[') ||
      (text.back() != ')' && text.back() != ']'))
    throw bad_input(where + ": malformed range '" + text + "'");
  auto end = [&](std::string part) {
    part.erase(0, part.find_first_not_of(' '));
    part.erase(part.find_last_not_of(' ') + 1);
    if (part == "inf") return std::numeric_limits<double>::infinity();
    if (part == "-inf") return -std::numeric_limits<double>::infinity();
    double value = 0;
    const auto [stop, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (ec != std::errc() || stop != part.data() + part.size()) throw bad_input(where + ": malformed range '" + text + "'");
    return value;
  };
  range.min = end(text.substr(1, comma - 1));
  range.max = end(text.substr(comma + 1, text.size() - comma - 2));
  range.min_open = text.front() == '(';
  range.max_open = text.back() == ')';
  return range;
}

namespace {
ParamSpec spec_of(std::string name, ParamType type, ParamValue value, std::string unit, std::string description, Range range) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = type;
  spec.default_value = std::move(value);
  spec.unit = std::move(unit);
  spec.description = std::move(description);
  spec.range = range;
  return spec;
}
}  // namespace

ParamTable& ParamTable::add(ParamSpec spec) {
  if (find(spec.name) != nullptr) throw std::logic_error("parameter declared twice: " + spec.name);
  const auto* number = std::get_if<double>(&spec.default_value);
  const auto* integer = std::get_if<std::int64_t>(&spec.default_value);
  if ((number && !spec.range.contains(*number)) || (integer && !spec.range.contains(static_cast<double>(*integer))))
    throw std::logic_error("parameter " + spec.name + ": default outside its range " + spec.range.text());
  specs_.push_back(std::move(spec));
  return *this;
}
ParamTable& ParamTable::integer(std::string name, std::int64_t value, std::string unit, std::string description,
                                Range range) {
  return add(spec_of(std::move(name), ParamType::integer, value, std::move(unit), std::move(description), range));
}
ParamTable& ParamTable::real(std::string name, double value, std::string unit, std::string description, Range range) {
  return add(spec_of(std::move(name), ParamType::real, value, std::move(unit), std::move(description), range));
}
ParamTable& ParamTable::boolean(std::string name, bool value, std::string description) {
  return add(spec_of(std::move(name), ParamType::boolean, value, "", std::move(description), Range{}));
}
ParamTable& ParamTable::string(std::string name, std::string value, std::string description) {
  return add(spec_of(std::move(name), ParamType::string, std::move(value), "", std::move(description), Range{}));
}
ParamTable& ParamTable::real_list(std::string name, std::vector<double> value, std::string unit, std::string description,
                                  Range range) {
  return add(spec_of(std::move(name), ParamType::real_list, std::move(value), std::move(unit), std::move(description), range));
}
ParamTable& ParamTable::string_list(std::string name, std::vector<std::string> value, std::string description) {
  return add(spec_of(std::move(name), ParamType::string_list, std::move(value), "", std::move(description), Range{}));
}

ParamTable& ParamTable::inherited() {
  if (specs_.empty()) throw std::logic_error("inherited() before any parameter");
  specs_.back().inherited = true;
  return *this;
}

ParamTable& ParamTable::choices(std::vector<std::string> values) {
  if (specs_.empty() || (specs_.back().type != ParamType::string && specs_.back().type != ParamType::string_list))
    throw std::logic_error("choices() after a parameter that is not a string or string list");
  ParamSpec& spec = specs_.back();
  spec.choices = std::move(values);
  const auto allowed = [&](const std::string& v) {
    return std::find(spec.choices.begin(), spec.choices.end(), v) != spec.choices.end();
  };
  if (const auto* one = std::get_if<std::string>(&spec.default_value); one && !allowed(*one))
    throw std::logic_error("parameter " + spec.name + ": default outside its choices");
  if (const auto* list = std::get_if<std::vector<std::string>>(&spec.default_value))
    for (const auto& v : *list)
      if (!allowed(v)) throw std::logic_error("parameter " + spec.name + ": default outside its choices");
  return *this;
}

ParamTable& ParamTable::records() {
  if (specs_.empty() || specs_.back().type != ParamType::string_list || specs_.back().choices.empty())
    throw std::logic_error("records() after a parameter that is not a string list with choices");
  if (records_param() != nullptr) throw std::logic_error("records() declared twice");
  specs_.back().records = true;
  return *this;
}

ParamTable& ParamTable::reads(std::vector<std::string> names) {
  reads_ = std::move(names);
  return *this;
}

const ParamSpec* ParamTable::records_param() const {
  for (const auto& spec : specs_)
    if (spec.records) return &spec;
  return nullptr;
}

const ParamSpec* ParamTable::find(std::string_view name) const {
  for (const auto& spec : specs_)
    if (spec.name == name) return &spec;
  return nullptr;
}

std::string ParamTable::describe_yaml() const {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "parameters" << YAML::Value << YAML::BeginSeq;
  for (const auto& spec : specs_) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << spec.name << YAML::Key << "type"
        << YAML::Value << std::string(param_type_name(spec.type)) << YAML::Key << "default"
        << YAML::Value << format_param(spec.default_value) << YAML::Key << "unit" << YAML::Value
        << spec.unit << YAML::Key << "description" << YAML::Value << spec.description;
    if (!spec.range.unbounded()) out << YAML::Key << "range" << YAML::Value << spec.range.text();
    if (spec.inherited) out << YAML::Key << "inherited" << YAML::Value << true;
    if (!spec.choices.empty()) out << YAML::Key << "choices" << YAML::Value << YAML::Flow << spec.choices;
    if (spec.records) out << YAML::Key << "records" << YAML::Value << true;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (reads_) out << YAML::Key << "reads" << YAML::Value << YAML::Flow << *reads_;
  out << YAML::EndMap;
  return out.c_str();
}

ParamTable ParamTable::from_describe_yaml(const std::string& text, const std::string& source) {
  ParamTable table;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw bad_input(source + ": parameter description is not YAML: " + e.msg);
  }
  // A program built before `reads` existed prints the bare list (it declares no reads).
  const YAML::Node list = root.IsSequence() ? root : root["parameters"];
  if (!list.IsSequence())
    throw bad_input(source + ": parameter description is not a mapping with a list 'parameters'");
  if (root.IsMap() && root["reads"]) {
    if (!root["reads"].IsSequence()) throw bad_input(source + ": 'reads' is not a list");
    table.reads_ = root["reads"].as<std::vector<std::string>>();
  }
  for (const auto& item : list) {
    ParamSpec spec;
    spec.name = item["name"].as<std::string>();
    spec.type = param_type_from_name(item["type"].as<std::string>(), source);
    spec.unit = item["unit"] ? item["unit"].as<std::string>() : "";
    spec.description = item["description"] ? item["description"].as<std::string>() : "";
    if (item["range"]) spec.range = Range::parse(item["range"].as<std::string>(), source + ": " + spec.name);
    spec.default_value = convert_param(spec, YAML::Load(item["default"].as<std::string>()), source);
    spec.inherited = item["inherited"] && item["inherited"].as<bool>();
    if (item["choices"]) spec.choices = item["choices"].as<std::vector<std::string>>();
    spec.records = item["records"] && item["records"].as<bool>();
    table.add(std::move(spec));
  }
  return table;
}

std::string yaml_where(const std::string& file, const YAML::Node& node) {
  const auto mark = node.Mark();
  if (mark.is_null()) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

static ParamValue convert_unchecked(const ParamSpec& spec, const YAML::Node& node, const std::string& where);

namespace {

std::string scalar_text(const YAML::Node& node) { return node.IsScalar() ? node.Scalar() : "<not a scalar>"; }

[[noreturn]] void wrong_type(const ParamSpec& spec, const YAML::Node& node, const std::string& where,
                             const std::string& expected) {
  if (!node.IsDefined() || node.IsNull())
    throw bad_input(where + ": key '" + spec.name + "': expected " + expected + ", found no value");
  throw bad_input(where + ": key '" + spec.name + "': expected " + expected + ", found '" +
                  (node.IsScalar() ? node.Scalar() : node.IsSequence() ? "a list" : "a mapping") + "'");
}

double to_real(const ParamSpec& spec, const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) wrong_type(spec, node, where, "a real number");
  const std::string text = scalar_text(node);
  for (const char* special : {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF", "-.inf", "-.Inf", "+.inf"})
    if (text == special)
      throw bad_input(where + ": key '" + spec.name + "': expected a finite number, found '" + text + "'");
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) wrong_type(spec, node, where, "a real number");
  if (!std::isfinite(value))
    throw bad_input(where + ": key '" + spec.name + "': expected a finite number, found '" + text + "'");
  return value;
}

}  // namespace

namespace {
// Every numeric value against the declared range: "key 'x': must lie in (0, 1e+12] Pa, found 1e+300".
void check_range(const ParamSpec& spec, double value, const std::string& where) {
  if (spec.range.contains(value)) return;
  const Range& r = spec.range;
  const std::string unit = spec.unit.empty() || spec.unit == "1" ? "" : " " + spec.unit;
  const bool integer = spec.type == ParamType::integer;
  auto number = [&](double v) {
    const bool whole = v == std::floor(v) && std::abs(v) < (integer ? 9e15 : 1e6);
    return whole ? std::to_string(static_cast<std::int64_t>(v)) : format_real(v);
  };
  const std::string at_most = std::isinf(r.max) ? "" : std::string(r.max_open ? " and below " : " and at most ") + number(r.max) + unit;
  std::string rule;
  if (r.min == 0 && r.min_open) rule = "must be positive" + at_most;
  else if (r.min == 0 && !r.min_open) rule = "must not be negative" + at_most;
  else if (std::isinf(r.max)) rule = std::string("must be ") + (r.min_open ? "above " : "at least ") + number(r.min) + unit;
  else rule = "must lie in " + std::string(r.min_open ? "(" : "[") + number(r.min) + ", " + number(r.max) +
              (r.max_open ? ")" : "]") + unit;
  throw bad_input(where + ": key '" + spec.name + "': " + rule + ", found " +
                  (spec.type == ParamType::integer ? std::to_string(static_cast<std::int64_t>(value)) : format_real(value)));
}
}  // namespace

ParamValue convert_param(const ParamSpec& spec, const YAML::Node& node, const std::string& where) {
  ParamValue value = convert_unchecked(spec, node, where);
  if (const auto* integer = std::get_if<std::int64_t>(&value)) check_range(spec, static_cast<double>(*integer), where);
  if (const auto* real = std::get_if<double>(&value)) check_range(spec, *real, where);
  if (const auto* list = std::get_if<std::vector<double>>(&value))
    for (double item : *list) check_range(spec, item, where);
  if (!spec.choices.empty()) {
    auto check_choice = [&](const std::string& v) {
      if (std::find(spec.choices.begin(), spec.choices.end(), v) != spec.choices.end()) return;
      std::string names;
      for (const auto& c : spec.choices) names += (names.empty() ? "" : ", ") + c;
      throw bad_input(where + ": key '" + spec.name + "': '" + v + "' is not one of " + names);
    };
    if (const auto* one = std::get_if<std::string>(&value)) check_choice(*one);
    if (const auto* strings = std::get_if<std::vector<std::string>>(&value))
      for (const auto& v : *strings) check_choice(v);
  }
  return value;
}

static ParamValue convert_unchecked(const ParamSpec& spec, const YAML::Node& node, const std::string& where) {
  switch (spec.type) {
    case ParamType::integer: {
      if (!node.IsScalar()) wrong_type(spec, node, where, "an integer");
      const std::string text = node.Scalar();
      std::int64_t value = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (ec != std::errc() || end != text.data() + text.size()) wrong_type(spec, node, where, "an integer");
      return value;
    }
    case ParamType::real: return to_real(spec, node, where);
    case ParamType::boolean: {
      if (!node.IsScalar()) wrong_type(spec, node, where, "true or false");
      const std::string& text = node.Scalar();
      if (text == "true") return true;
      if (text == "false") return false;
      wrong_type(spec, node, where, "true or false");
    }
    case ParamType::string:
      if (!node.IsScalar()) wrong_type(spec, node, where, "a string");
      return node.Scalar();
    case ParamType::real_list: {
      if (!node.IsSequence()) wrong_type(spec, node, where, "a list of real numbers");
      std::vector<double> values;
      for (const auto& item : node) values.push_back(to_real(spec, item, where));
      return values;
    }
    case ParamType::string_list: {
      if (!node.IsSequence()) wrong_type(spec, node, where, "a list of strings");
      std::vector<std::string> values;
      for (const auto& item : node) {
        if (!item.IsScalar()) wrong_type(spec, item, where, "a list of strings");
        values.push_back(item.Scalar());
      }
      return values;
    }
  }
  throw std::logic_error("unhandled parameter type");
}

Params Params::resolve(const ParamTable& table, const YAML::Node& given, const std::string& source,
                       const std::vector<std::string>& overrides) {
  Params params;
  params.source_ = source;
  for (const auto& spec : table.specs()) {
    if (!spec.inherited) params.values_[spec.name] = spec.default_value;
  }
  if (given && !given.IsNull()) {
    if (!given.IsMap()) throw bad_input(yaml_where(source, given) + ": parameters must be a mapping of key: value");
    for (const auto& item : given) {
      const std::string key = item.first.as<std::string>();
      const ParamSpec* spec = table.find(key);
      if (spec == nullptr) throw bad_input(yaml_where(source, item.first) + ": unknown key '" + key + "'");
      params.values_[key] = convert_param(*spec, item.second, yaml_where(source, item.second));
    }
  }
  for (const auto& text : overrides) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) throw bad_input("--set " + text + ": expected key=value");
    const std::string key = text.substr(0, eq);
    const ParamSpec* spec = table.find(key);
    if (spec == nullptr) throw bad_input("--set " + text + ": unknown key '" + key + "'");
    YAML::Node node;
    try {
      node = YAML::Load(text.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw bad_input("--set " + text + ": value is not YAML: " + e.msg);
    }
    params.values_[key] = convert_param(*spec, node, "--set " + key);
  }
  return params;
}

YAML::Node load_yaml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw bad_input(path + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  if (content.find('\0') != std::string::npos) throw bad_input(path + ": is binary, expected YAML text");
  try {
    return YAML::Load(content);
  } catch (const YAML::Exception& e) {
    throw bad_input(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                    ": malformed YAML: " + e.msg);
  }
}

Params Params::resolve_file(const ParamTable& table, const std::string& path,
                            const std::vector<std::string>& overrides) {
  if (path.empty()) return resolve(table, YAML::Node(), "defaults", overrides);
  return resolve(table, load_yaml_file(path), path, overrides);
}

const ParamValue& Params::at(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("parameter not declared or not given (inherited): " + name);
  return it->second;
}
std::int64_t Params::integer(const std::string& name) const { return std::get<std::int64_t>(at(name)); }
double Params::real(const std::string& name) const { return std::get<double>(at(name)); }
bool Params::boolean(const std::string& name) const { return std::get<bool>(at(name)); }
const std::string& Params::string(const std::string& name) const { return std::get<std::string>(at(name)); }
const std::vector<double>& Params::real_list(const std::string& name) const {
  return std::get<std::vector<double>>(at(name));
}
const std::vector<std::string>& Params::string_list(const std::string& name) const {
  return std::get<std::vector<std::string>>(at(name));
}

std::string format_real(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, end);
  // Keep reals recognisable as reals when read back as YAML.
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

static std::string quote(const std::string& text) {
  YAML::Emitter out;
  out << YAML::DoubleQuoted << text;
  return out.c_str();
}

std::string format_param(const ParamValue& value) {
  struct Visitor {
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(double v) const { return format_real(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return quote(v); }
    std::string operator()(const std::vector<double>& v) const {
      std::string out = "[";
      for (std::size_t k = 0; k < v.size(); ++k) out += (k ? ", " : "") + format_real(v[k]);
      return out + "]";
    }
    std::string operator()(const std::vector<std::string>& v) const {
      std::string out = "[";
      for (std::size_t k = 0; k < v.size(); ++k) out += (k ? ", " : "") + quote(v[k]);
      return out + "]";
    }
  };
  return std::visit(Visitor{}, value);
}

std::string Params::canonical_yaml() const {
  std::string out;
  for (const auto& [key, value] : values_) out += key + ": " + format_param(value) + "\n";
  return out;
}

}  // namespace graintrace
