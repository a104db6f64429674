// Figures of a report: the data of one plot (FigureSpec), its CSV, and the gnuplot script that
// draws it as SVG and PNG. Plotter runs gnuplot as a child process with an argv (no shell),
// stdin from /dev/null, output to a log; when gnuplot cannot be found or fails, the caller
// gets the reason and the report says the figure could not be drawn (the CSV stays).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace graintrace::report {

/// One curve or point set.
struct PlotSeries {
  enum class Style { lines, points, linespoints };
  std::string title;       ///< legend entry and CSV `series` column
  std::vector<double> x;   ///< abscissae
  std::vector<double> y;   ///< ordinates, same length
  Style style = Style::linespoints;
};

/// One plot.
struct FigureSpec {
  std::string id;          ///< file stem under figures/ ("fig3a_stress_ratio")
  std::string title;       ///< plot title
  std::string x_label;     ///< axis label as printed
  std::string y_label;
  std::string x_column;    ///< CSV column names (ASCII, no commas)
  std::string y_column;
  bool log_x = false;      ///< logarithmic axes (non-positive values are left out of the plot)
  bool log_y = false;
  std::vector<PlotSeries> series;

  /// Long-format CSV: series,<x_column>,<y_column>, one line per point (NaN as "nan").
  [[nodiscard]] std::string csv() const;
  /// Number of points that can be drawn (finite, and positive on a log axis).
  [[nodiscard]] std::size_t drawable_points() const;
  /// gnuplot script writing `svg` then `png` (pngcairo, or png when cairo is missing).
  [[nodiscard]] std::string gnuplot_script(const std::filesystem::path& svg, const std::filesystem::path& png) const;
};

/// Runs gnuplot.
class Plotter {
 public:
  /// `program`: a name looked up on PATH, or a path; "none" disables drawing.
  explicit Plotter(const std::string& program);
  [[nodiscard]] bool available() const { return !program_path_.empty(); }
  /// Why nothing can be drawn ("" when available()).
  [[nodiscard]] const std::string& why_unavailable() const { return why_unavailable_; }
  /// Draws `figure` into `svg` and `png` via the script file `script` (removed afterwards).
  /// Returns "" on success, else the reason (gnuplot's exit status and first error line).
  [[nodiscard]] std::string draw(const FigureSpec& figure, const std::filesystem::path& svg,
                                 const std::filesystem::path& png, const std::filesystem::path& script) const;

 private:
  std::string program_path_;
  std::string why_unavailable_;
};

}  // namespace graintrace::report
