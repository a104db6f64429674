// HTML and Markdown renderings of a Document, and the report's number formatting.
// GCC 12 warns -Wrestrict inside libstdc++ on `"literal" + std::string` (a false positive,
// GCC bug 105329); the warning is silenced for this file only.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include "graintrace/report/document.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace graintrace::report {

namespace {

// No sideways scrolling at 1280 px and below: table cells, captions and preformatted text
// may break anywhere (SHA-256 hashes and paths have no spaces), tables never exceed the page.
constexpr const char* k_css = R"(body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;max-width:60rem;margin:2rem auto;padding:0 1rem;color:#1b1b1b;line-height:1.45;overflow-wrap:anywhere}
h1{font-size:1.6rem;margin-bottom:.2rem}h2{font-size:1.25rem;border-bottom:1px solid #ccc;padding-bottom:.2rem;margin-top:2.2rem}
p.subtitle{color:#555;margin-top:0}
table{border-collapse:collapse;margin:.6rem 0 1rem 0;font-size:.9rem;max-width:100%}
caption{text-align:left;font-weight:600;padding-bottom:.3rem}
th,td{border:1px solid #bbb;padding:.25rem .55rem;text-align:left;vertical-align:top;overflow-wrap:anywhere;word-break:break-word}
th{background:#eef1f5}td.paper,th.paper{background:#fbf6e6;font-style:italic}
p.note{font-size:.85rem;color:#444;margin-top:-.6rem}
div.na{border-left:4px solid #c77;background:#fbeeee;padding:.4rem .7rem;margin:.6rem 0}
figure{margin:1rem 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:.9rem;color:#333}
pre{background:#f5f5f5;padding:.6rem;white-space:pre-wrap;overflow-wrap:anywhere;font-size:.8rem}
nav ol{columns:2;font-size:.9rem}
details{margin-top:2.2rem}summary{cursor:pointer}summary h2{display:inline-block;margin:0;border:none}

)";

std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

struct HtmlBlock {
  std::string& out;
  void operator()(const Paragraph& p) const { out += "<p>" + html_escape(p.text) + "</p>\n"; }
  void operator()(const NotAvailable& n) const {
    out += "<div class=\"na\"><strong>" + html_escape(n.what) + ": not available</strong> — " +
           html_escape(n.why) + "</div>\n";
  }
  void operator()(const Table& t) const {
    auto is_paper = [&](std::size_t c) { return c < t.paper_columns.size() && t.paper_columns[c]; };
    out += "<table>\n";
    if (!t.caption.empty()) out += "<caption>" + html_escape(t.caption) + "</caption>\n";
    out += "<thead><tr>";
    for (std::size_t c = 0; c < t.header.size(); ++c)
      out += std::string(is_paper(c) ? "<th class=\"paper\">" : "<th>") + html_escape(t.header[c]) + "</th>";
    out += "</tr></thead>\n<tbody>\n";
    for (const auto& row : t.rows) {
      out += "<tr>";
      for (std::size_t c = 0; c < row.size(); ++c)
        out += std::string(is_paper(c) ? "<td class=\"paper\">" : "<td>") + html_escape(row[c]) + "</td>";
      out += "</tr>\n";
    }
    out += "</tbody>\n</table>\n";
    if (!t.note.empty()) out += "<p class=\"note\">" + html_escape(t.note) + "</p>\n";
  }
  void operator()(const Preformatted& p) const { out += "<pre>" + html_escape(p.text) + "</pre>\n"; }
  void operator()(const FigureBlock& f) const {
    const std::string stem = "figures/" + f.id;
    out += "<figure id=\"" + html_escape(f.id) + "\">\n";
    if (f.drawn)
      out += "<img src=\"" + stem + ".svg\" alt=\"" + html_escape(f.caption) + "\"/>\n";
    else
      out += "<div class=\"na\"><strong>figure could not be drawn</strong> — " + html_escape(f.why_not) +
             "</div>\n";
    out += "<figcaption>" + html_escape(f.caption) + " — ";
    if (f.drawn) out += "<a href=\"" + stem + ".svg\">SVG</a>, <a href=\"" + stem + ".png\">PNG</a>, ";
    out += "<a href=\"" + stem + ".csv\">data (CSV)</a></figcaption>\n</figure>\n";
  }
};

struct MarkdownBlock {
  std::string& out;
  void operator()(const Paragraph& p) const { out += p.text + "\n\n"; }
  void operator()(const NotAvailable& n) const { out += "> **" + n.what + ": not available** — " + n.why + "\n\n"; }
  void operator()(const Table& t) const {
    if (!t.caption.empty()) out += "**" + t.caption + "**\n\n";
    out += "|";
    for (const auto& h : t.header) out += " " + markdown_cell(h) + " |";
    out += "\n|";
    for (std::size_t c = 0; c < t.header.size(); ++c) out += " --- |";
    out += "\n";
    for (const auto& row : t.rows) {
      out += "|";
      for (const auto& cell : row) out += " " + markdown_cell(cell) + " |";
      out += "\n";
    }
    out += "\n";
    if (!t.note.empty()) out += "*" + t.note + "*\n\n";
  }
  void operator()(const Preformatted& p) const { out += "```yaml\n" + p.text + (p.text.ends_with('\n') ? "" : "\n") + "```\n\n"; }
  void operator()(const FigureBlock& f) const {
    const std::string stem = "figures/" + f.id;
    if (f.drawn)
      out += "![" + f.caption + "](" + stem + ".svg)\n\n" + f.caption + " — [SVG](" + stem + ".svg), [PNG](" + stem +
             ".png), [data (CSV)](" + stem + ".csv)\n\n";
    else
      out += "> **figure could not be drawn** — " + f.why_not + "\n\n" + f.caption + " — [data (CSV)](" + stem +
             ".csv)\n\n";
  }
};

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string format_number(double value, int digits) {
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0) return "0";  // never "-0"
  char buffer[64];
  const double magnitude = std::abs(value);
  if (magnitude >= 1 && magnitude < 1e7) {
    // Fixed notation for ordinary magnitudes ("100000", not "1e+05"), rounded to `digits`
    // significant digits, trailing zeros dropped as %g does.
    const int integer_digits = static_cast<int>(std::floor(std::log10(magnitude))) + 1;
    const double scale = std::pow(10.0, std::max(integer_digits - digits, 0));
    const double rounded = integer_digits > digits ? std::round(value / scale) * scale : value;
    std::snprintf(buffer, sizeof buffer, "%.*f", std::max(digits - integer_digits, 0), rounded);
    std::string text = buffer;
    if (text.find('.') != std::string::npos) {
      text.erase(text.find_last_not_of('0') + 1);
      if (text.back() == '.') text.pop_back();
    }
    return text;
  }
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string format_percent(double value, int digits) {
  if (!std::isfinite(value)) return format_number(value, digits);
  return format_number(100.0 * value, digits) + " %";
}

std::string format_count(long long value) { return std::to_string(value); }

std::string Document::html() const {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n<title>" +
                    html_escape(title) + "</title>\n<style>\n" + k_css + "</style>\n</head>\n<body>\n";
  out += "<h1>" + html_escape(title) + "</h1>\n";
  if (!subtitle.empty()) out += "<p class=\"subtitle\">" + html_escape(subtitle) + "</p>\n";
  out += "<nav><ol>\n";
  for (const auto& s : sections) out += "<li><a href=\"#" + s.anchor + "\">" + html_escape(s.title) + "</a></li>\n";
  out += "</ol></nav>\n";
  for (const auto& s : sections) {
    out += "<section id=\"" + s.anchor + "\">\n";
    if (s.collapsed) out += "<details>\n<summary><h2>" + html_escape(s.title) + "</h2> (click to show)</summary>\n";
    else out += "<h2>" + html_escape(s.title) + "</h2>\n";
    for (const auto& b : s.blocks) std::visit(HtmlBlock{out}, b);
    if (s.collapsed) out += "</details>\n";
    out += "</section>\n";
  }
  out += "</body>\n</html>\n";
  return out;
}

std::string Document::markdown() const {
  std::string out = "# " + title + "\n\n";
  if (!subtitle.empty()) out += subtitle + "\n\n";
  for (const auto& s : sections) {
    out += "## " + s.title + "\n\n";
    if (s.collapsed) out += "<details>\n<summary>show " + s.title + "</summary>\n\n";
    for (const auto& b : s.blocks) std::visit(MarkdownBlock{out}, b);
    if (s.collapsed) out += "</details>\n\n";
  }
  return out;
}

}  // namespace graintrace::report
