// What a row of the contact-model table declares about itself, and the contact law of a run.
// A model (or a damping term) lists its parameters as LawParam rows — name, unit, default,
// valid range, one-line description — and its per-contact history as HistoryField rows. The
// stages declare their command-line parameters from these rows, checkpoints, state files and
// schemas serialise the history from them, and ContactLaw holds the values a run uses, by name,
// every default filled in. Nothing outside a model's header lists its parameters or fields.
#pragma once
#include <cstddef>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace graintrace::contact {

/// How a parameter is written in a manifest.
enum class LawParamKind { real, integer, boolean };

/// One parameter of a model or damping term.
struct LawParam {
  std::string_view name;         ///< key in manifests and --set
  std::string_view unit;         ///< SI unit ("1": dimensionless)
  double default_value;          ///< value when not given
  double min;                    ///< smallest valid value
  double max;                    ///< largest valid value
  bool min_open;                 ///< true: min itself is invalid
  std::string_view description;  ///< one line
  LawParamKind kind = LawParamKind::real;
  bool max_open = false;         ///< true: max itself is invalid
};

inline constexpr double k_unbounded = std::numeric_limits<double>::infinity();

/// One field of a model's per-contact history: `width` consecutive doubles of its record.
struct HistoryField {
  std::string_view name;         ///< dataset name under /contacts/history
  std::string_view unit;         ///< SI unit
  int width;                     ///< doubles in the field
  bool odd;                      ///< changes sign when the pair's first and second bodies swap
  std::string_view description;  ///< one line
};

/// Doubles in a history record with these fields.
[[nodiscard]] constexpr std::size_t history_width(std::span<const HistoryField> fields) {
  std::size_t w = 0;
  for (const HistoryField& f : fields) w += static_cast<std::size_t>(f.width);
  return w;
}

/// The contact law of a run: a model of the table and every parameter value by name (the
/// model's and the damping terms'), defaults filled in by contact::complete_law.
struct ContactLaw {
  std::string model = "hertz_mindlin";         ///< registry name
  std::map<std::string, double, std::less<>> values;  ///< parameter name -> value (SI)

  /// Value of parameter `name`; throws bad_input when the law lacks it.
  [[nodiscard]] double value(std::string_view name) const;
  /// True when `name` is set.
  [[nodiscard]] bool has(std::string_view name) const { return values.find(name) != values.end(); }
  bool operator==(const ContactLaw&) const = default;
};

/// Effective moduli of two like grains (Johnson 1985, §4.2 and §7.2): E* = E / (2 (1 - nu^2))
/// with E = 2 G (1 + nu), so E* = G / (1 - nu); G* = G / (2 (2 - nu)), so Mindlin's no-slip
/// stiffness is 8 G* a.
[[nodiscard]] inline double effective_young_modulus(double shear_modulus, double poisson_ratio) {
  const double young = 2.0 * shear_modulus * (1.0 + poisson_ratio);
  return young / (2.0 * (1.0 - poisson_ratio * poisson_ratio));
}
[[nodiscard]] inline double effective_shear_modulus(double shear_modulus, double poisson_ratio) {
  return shear_modulus / (2.0 * (2.0 - poisson_ratio));
}

}  // namespace graintrace::contact
