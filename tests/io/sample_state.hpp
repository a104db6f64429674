// Hand-written pieces of a graintrace.state file for the io tests: the contact law and the
// history record of `contacts` hertz_mindlin contacts (3 doubles each), as state_io writes them.
#pragma once
#include <graintrace/io/h5.hpp>

#include <string>
#include <vector>

namespace graintrace::io::testing {

inline void write_sample_contact_law(const io::Group& root, hsize_t contacts) {
  root.open_group("contacts").write("history", std::vector<double>(3 * contacts, 0.0), {contacts, 3}, "");
  const io::Group law = root.create_group("contact_law");
  law.set_attribute("model", std::string("hertz_mindlin"));
  law.write_strings("parameter", {"friction"}, "");
  law.write("value", std::vector<double>{0.6}, {1}, "");
  law.write_strings("history_field", {"tangential_force"}, "");
  law.write_strings("history_unit", {"N"}, "");
  law.write("history_width", std::vector<std::int32_t>{3}, {1}, "");
  law.write("history_odd", std::vector<std::int32_t>{1}, {1}, "");
}

}  // namespace graintrace::io::testing
