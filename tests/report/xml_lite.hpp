// A strict little XML reader for the tests: elements, double- or single-quoted attributes,
// text, the XML declaration, a DOCTYPE without internal entities, comments, and the five
// predefined entities. Throws std::runtime_error on anything malformed (mismatched or
// unclosed tags, junk after the root), which is what "well-formed" means here.
#pragma once
#include <cctype>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace graintrace::xml {

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<std::unique_ptr<Element>> children;
  std::string text;
  /// Every descendant (self included) named `tag`, in document order.
  void collect(const std::string& tag, std::vector<const Element*>& out) const {
    if (name == tag) out.push_back(this);
    for (const auto& c : children) c->collect(tag, out);
  }
};

class Parser {
 public:
  explicit Parser(std::string text) : s_(std::move(text)) {}
  std::unique_ptr<Element> parse() {
    skip_misc();
    if (!starts("<")) fail("no root element");
    auto root = element();
    skip_misc();
    if (pos_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("XML: " + why + " at offset " + std::to_string(pos_));
  }
  bool starts(const char* p) const { return s_.compare(pos_, std::char_traits<char>::length(p), p) == 0; }
  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  void skip_until(const char* end) {
    const auto at = s_.find(end, pos_);
    if (at == std::string::npos) fail(std::string("missing ") + end);
    pos_ = at + std::char_traits<char>::length(end);
  }
  void skip_misc() {
    for (;;) {
      skip_space();
      if (starts("<?")) skip_until("?>");
      else if (starts("<!--")) skip_until("-->");
      else if (starts("<!DOCTYPE")) skip_until(">");
      else return;
    }
  }
  std::string name() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_' ||
                                s_[pos_] == ':' || s_[pos_] == '-' || s_[pos_] == '.'))
      ++pos_;
    if (pos_ == start) fail("expected a name");
    return s_.substr(start, pos_ - start);
  }
  std::string decode(const std::string& raw) const {
    std::string out;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] == '<') throw std::runtime_error("XML: raw '<' in text or attribute");
      if (raw[k] != '&') {
        out += raw[k];
        continue;
      }
      const auto end = raw.find(';', k);
      if (end == std::string::npos) throw std::runtime_error("XML: unterminated entity");
      const std::string entity = raw.substr(k + 1, end - k - 1);
      if (entity == "amp") out += '&';
      else if (entity == "lt") out += '<';
      else if (entity == "gt") out += '>';
      else if (entity == "quot") out += '"';
      else if (entity == "apos") out += '\'';
      else throw std::runtime_error("XML: unknown entity &" + entity + ";");
      k = end;
    }
    return out;
  }
  std::unique_ptr<Element> element() {
    ++pos_;  // '<'
    auto e = std::make_unique<Element>();
    e->name = name();
    for (;;) {
      skip_space();
      if (starts("/>")) {
        pos_ += 2;
        return e;
      }
      if (starts(">")) {
        ++pos_;
        break;
      }
      const std::string key = name();
      skip_space();
      if (!starts("=")) fail("expected '=' after attribute " + key);
      ++pos_;
      skip_space();
      const char quote = pos_ < s_.size() ? s_[pos_] : '\0';
      if (quote != '"' && quote != '\'') fail("expected a quoted value for " + key);
      const auto end = s_.find(quote, pos_ + 1);
      if (end == std::string::npos) fail("unterminated attribute " + key);
      if (e->attributes.count(key)) fail("duplicate attribute " + key);
      e->attributes[key] = decode(s_.substr(pos_ + 1, end - pos_ - 1));
      pos_ = end + 1;
    }
    for (;;) {
      if (pos_ >= s_.size()) fail("unclosed element " + e->name);
      if (starts("<!--")) skip_until("-->");
      else if (starts("</")) {
        pos_ += 2;
        const std::string closing = name();
        if (closing != e->name) fail("</" + closing + "> closes <" + e->name + ">");
        skip_space();
        if (!starts(">")) fail("expected '>'");
        ++pos_;
        return e;
      } else if (starts("<")) e->children.push_back(element());
      else {
        const auto next = s_.find('<', pos_);
        if (next == std::string::npos) fail("unclosed element " + e->name);
        e->text += decode(s_.substr(pos_, next - pos_));
        pos_ = next;
      }
    }
  }
  std::string s_;
  std::size_t pos_ = 0;
};

}  // namespace graintrace::xml
