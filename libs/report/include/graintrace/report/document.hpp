// A report as plain data — sections of paragraphs, tables, figures and "not available"
// notes — rendered twice: as one self-contained HTML page (inline CSS, images referenced
// relatively, opens from the file system) and as its Markdown twin. Also the number
// formatting every report value goes through, so both renderings print the same digits.
#pragma once
#include <string>
#include <variant>
#include <vector>

namespace graintrace::report {

/// A paragraph of plain text (escaped when rendered).
struct Paragraph {
  std::string text;
};

/// A section's data is missing: `what` is missing and `why` (names the input file or stage).
struct NotAvailable {
  std::string what;  ///< e.g. "Table 2"
  std::string why;   ///< e.g. "journal.h5 (gt-journal output) was not among the inputs"
};

/// A table of already formatted cells; `paper_columns` marks columns holding the paper's values.
struct Table {
  std::string caption;                         ///< shown above the table
  std::vector<std::string> header;             ///< column titles
  std::vector<std::vector<std::string>> rows;  ///< cells, one vector per row
  std::vector<bool> paper_columns;             ///< per column: values typed in from the paper
  std::string note;                            ///< shown below ("" none)
};

/// Preformatted text (parameter YAML).
struct Preformatted {
  std::string text;
};

/// A figure drawn (or not) under figures/: <id>.svg, <id>.png, <id>.csv.
struct FigureBlock {
  std::string id;       ///< file stem under figures/
  std::string caption;  ///< what it shows
  bool drawn = false;   ///< SVG and PNG exist
  std::string why_not;  ///< when not drawn (the CSV is still written)
};

using Block = std::variant<Paragraph, NotAvailable, Table, Preformatted, FigureBlock>;

/// One titled section; `anchor` is its HTML id. A `collapsed` section (inputs, provenance,
/// parameters) renders closed: HTML <details>, its title the <summary>; in Markdown the same
/// <details> wrapper under the "## title" heading.
struct Section {
  std::string anchor;
  std::string title;
  std::vector<Block> blocks;
  bool collapsed = false;
};

/// The whole report.
struct Document {
  std::string title;
  std::string subtitle;
  std::vector<Section> sections;
  [[nodiscard]] std::string html() const;
  [[nodiscard]] std::string markdown() const;
};

/// `value` with `digits` significant digits ("%.4g"); "n/a" for NaN, "inf" / "-inf".
[[nodiscard]] std::string format_number(double value, int digits = 4);
/// `value` as a percentage with `digits` significant digits ("1.25 %").
[[nodiscard]] std::string format_percent(double value, int digits = 3);
/// An integer with no grouping.
[[nodiscard]] std::string format_count(long long value);
/// Escapes &, <, >, " for HTML.
[[nodiscard]] std::string html_escape(const std::string& text);

}  // namespace graintrace::report
