// Hand-written pieces of a graintrace.state file for the tests that write one by hand: the contact law and the
// history record of `contacts` hertz_mindlin contacts (3 doubles each), as state_io writes them.
#pragma once
#include <graintrace/io/h5.hpp>

#include <string>
#include <vector>

namespace graintrace::io::testing {

/// /contacts/history (zeros) and /contact_law for `contacts` contacts of `model` (linear or
/// hertz_mindlin: one 3-double field) with friction 0.6 and shear modulus 29 GPa.
inline void write_sample_contact_law(const io::Group& root, hsize_t contacts, const std::string& model = "hertz_mindlin") {
  const io::Group group = root.has("contacts") ? root.open_group("contacts") : root.create_group("contacts");
  group.write("history", std::vector<double>(3 * contacts, 0.0), {contacts, 3}, "");
  const io::Group law = root.create_group("contact_law");
  law.set_attribute("model", model);
  law.write_strings("parameter", {"friction", "shear_modulus"}, "");
  law.write("value", std::vector<double>{0.6, 29e9}, {2}, "");
  law.write_strings("history_field", {"tangential_force"}, "");
  law.write_strings("history_unit", {"N"}, "");
  law.write("history_width", std::vector<std::int32_t>{3}, {1}, "");
  law.write("history_odd", std::vector<std::int32_t>{1}, {1}, "");
}

}  // namespace graintrace::io::testing
