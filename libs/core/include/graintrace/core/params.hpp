// Declared parameters of a program (ParamTable) and their resolved values (Params).
// Every program declares its parameters once, with type, default, unit and meaning; values
// come from a YAML file and `--set key=value` overrides, are checked strictly (unknown key,
// wrong type, non-finite number, outside the declared physical range) wherever values are
// resolved (a run, `--check`, the driver's manifest check) and are written back out canonically with every default,
// so provenance and driver fingerprints see exactly what ran.
#pragma once
#include <yaml-cpp/yaml.h>

#include <cmath>

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace graintrace {

enum class ParamType { integer, real, boolean, string, real_list, string_list };

/// Name of a type as written in `--describe-params` output ("integer", "real", ...).
[[nodiscard]] std::string_view param_type_name(ParamType type);

using ParamValue = std::variant<std::int64_t, double, bool, std::string, std::vector<double>,
                                std::vector<std::string>>;

/// The values a numeric parameter may take (each element, for lists): [min, max], either end
/// open or infinite. Declared with the parameter, so every resolution checks it.
struct Range {
  double min = -std::numeric_limits<double>::infinity();  ///< lower bound
  double max = std::numeric_limits<double>::infinity();   ///< upper bound
  bool min_open = false;  ///< min itself is excluded
  bool max_open = false;  ///< max itself is excluded
  /// (0, max]: strictly positive, at most `max`.
  [[nodiscard]] static Range positive(double max = std::numeric_limits<double>::infinity()) { return {0, max, true, false}; }
  /// [0, max].
  [[nodiscard]] static Range non_negative(double max = std::numeric_limits<double>::infinity()) { return {0, max, false, false}; }
  /// [min, max].
  [[nodiscard]] static Range closed(double min, double max) { return {min, max, false, false}; }
  /// (min, max).
  [[nodiscard]] static Range open(double min, double max) { return {min, max, true, true}; }
  [[nodiscard]] bool unbounded() const { return !std::isfinite(min) && !std::isfinite(max); }
  [[nodiscard]] bool contains(double value) const;
  /// "(0, 1e+12]", "[0, inf)" — the form `--describe-params` writes and reads back.
  [[nodiscard]] std::string text() const;
  /// Parses text(); throws bad_input naming `where`.
  [[nodiscard]] static Range parse(const std::string& text, const std::string& where);
};

/// One declared parameter.
struct ParamSpec {
  std::string name;         ///< key in YAML and in --set
  ParamType type;           ///< value type
  ParamValue default_value; ///< value when not given
  std::string unit;         ///< SI unit, "" when dimensionless
  std::string description;  ///< one line: what it means
  Range range;              ///< allowed values (numbers and number lists)
  bool inherited = false;   ///< no default of its own: taken from the program's input when not given
                            ///< (default_value is the fallback for inputs that carry none)
  std::vector<std::string> choices;  ///< strings and string lists: the values allowed (empty: any)
  /// The program's optional records (a string list over `choices`): what it writes beyond its
  /// main output. The driver sets it, unless the manifest does, to what the stages that read
  /// this one's output declare they read (ParamTable::reads); a program run by hand writes
  /// every record (the default).
  bool records = false;
};

/// The parameters a program accepts.
class ParamTable {
 public:
  ParamTable& integer(std::string name, std::int64_t value, std::string unit, std::string description,
                      Range range = {});
  ParamTable& real(std::string name, double value, std::string unit, std::string description, Range range = {});
  ParamTable& boolean(std::string name, bool value, std::string description);
  ParamTable& string(std::string name, std::string value, std::string description);
  ParamTable& real_list(std::string name, std::vector<double> value, std::string unit, std::string description,
                        Range range = {});
  ParamTable& string_list(std::string name, std::vector<std::string> value, std::string description);
  /// Mark the parameter declared last as inherited (ParamSpec::inherited).
  ParamTable& inherited();
  /// Restrict the string (list) parameter declared last to `values`.
  ParamTable& choices(std::vector<std::string> values);
  /// Mark the string list declared last as the program's optional records (ParamSpec::records).
  ParamTable& records();
  /// The records of its inputs the program reads (names of the producers' ParamSpec::records
  /// choices; an empty list: none, only the main output). Not declared: it may read any.
  ParamTable& reads(std::vector<std::string> names);
  [[nodiscard]] const std::optional<std::vector<std::string>>& reads() const { return reads_; }
  /// The parameter marked records(), if any.
  [[nodiscard]] const ParamSpec* records_param() const;

  [[nodiscard]] const std::vector<ParamSpec>& specs() const { return specs_; }
  [[nodiscard]] const ParamSpec* find(std::string_view name) const;
  /// The table as YAML, for the driver: `parameters:` (a list of {name, type, default, unit,
  /// description, and range, inherited, choices, records where set}) and `reads:` when declared.
  [[nodiscard]] std::string describe_yaml() const;
  /// Rebuild a table from `describe_yaml()` output; `source` names it in errors.
  [[nodiscard]] static ParamTable from_describe_yaml(const std::string& text, const std::string& source);

 private:
  ParamTable& add(ParamSpec spec);
  std::vector<ParamSpec> specs_;
  std::optional<std::vector<std::string>> reads_;
};

/// Converts one YAML value to the declared type; throws bad_input naming `where` and the key.
[[nodiscard]] ParamValue convert_param(const ParamSpec& spec, const YAML::Node& node, const std::string& where);

/// Resolved parameter values: every declared key present, defaults filled in (but for
/// inherited parameters that were not given).
class Params {
 public:
  Params() = default;
  /// Resolve from a YAML mapping (`source` names it in errors: a file name) and overrides
  /// "key=value" (each parsed as YAML). Throws bad_input with file:line:column and key.
  [[nodiscard]] static Params resolve(const ParamTable& table, const YAML::Node& given,
                                      const std::string& source,
                                      const std::vector<std::string>& overrides = {});
  /// Resolve from a YAML file (empty path: defaults only).
  [[nodiscard]] static Params resolve_file(const ParamTable& table, const std::string& path,
                                           const std::vector<std::string>& overrides = {});

  [[nodiscard]] std::int64_t integer(const std::string& name) const;
  [[nodiscard]] double real(const std::string& name) const;
  [[nodiscard]] bool boolean(const std::string& name) const;
  [[nodiscard]] const std::string& string(const std::string& name) const;
  [[nodiscard]] const std::vector<double>& real_list(const std::string& name) const;
  [[nodiscard]] const std::vector<std::string>& string_list(const std::string& name) const;
  [[nodiscard]] const std::map<std::string, ParamValue>& values() const { return values_; }
  /// False for an inherited parameter that was not given (its value comes from the input).
  [[nodiscard]] bool has(const std::string& name) const { return values_.count(name) != 0; }

  /// Canonical YAML: keys sorted, reals in shortest round-trip form, one key per line.
  [[nodiscard]] std::string canonical_yaml() const;
  /// Name of the source the values came from, for error messages ("params.yaml").
  [[nodiscard]] const std::string& source() const { return source_; }

 private:
  [[nodiscard]] const ParamValue& at(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
  std::string source_;
};

/// Shortest decimal text that reads back to exactly `value`.
[[nodiscard]] std::string format_real(double value);
/// YAML text of a value in canonical form ("0.6", "[1, 2]", "\"text\"").
[[nodiscard]] std::string format_param(const ParamValue& value);
/// The YAML document in the text file `path`; bad_input "path: cannot be read", "path: is
/// binary, expected YAML text" or "path:line:column: malformed YAML: ..." otherwise.
[[nodiscard]] YAML::Node load_yaml_file(const std::string& path);
/// "file:line:column" of a YAML node (1-based), or just the file when the node has no mark.
[[nodiscard]] std::string yaml_where(const std::string& file, const YAML::Node& node);

}  // namespace graintrace
