// CSV and gnuplot script of a FigureSpec; gnuplot run with posix_spawn.
// GCC 12 warns -Wrestrict inside libstdc++ on `"literal" + std::string` (a false positive,
// GCC bug 105329); the warning is silenced for this file only.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include "graintrace/report/figure.hpp"

#include "graintrace/core/params.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

extern char** environ;

namespace graintrace::report {

namespace {

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  return format_real(v);  // shortest text that reads back to v
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A gnuplot single-quoted string ('' stands for ').
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "''";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out + "'";
}

bool drawable(const FigureSpec& f, double x, double y) {
  return std::isfinite(x) && std::isfinite(y) && (!f.log_x || x > 0) && (!f.log_y || y > 0);
}

const char* style_name(PlotSeries::Style s) {
  switch (s) {
    case PlotSeries::Style::lines: return "lines";
    case PlotSeries::Style::points: return "points";
    case PlotSeries::Style::linespoints: return "linespoints";
  }
  return "linespoints";
}

std::string find_on_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

}  // namespace

std::string FigureSpec::csv() const {
  std::string out = "series," + x_column + "," + y_column + "\n";
  for (const auto& s : series)
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k)
      out += csv_field(s.title) + "," + number(s.x[k]) + "," + number(s.y[k]) + "\n";
  return out;
}

std::size_t FigureSpec::drawable_points() const {
  std::size_t n = 0;
  for (const auto& s : series)
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) n += drawable(*this, s.x[k], s.y[k]) ? 1 : 0;
  return n;
}

std::string FigureSpec::gnuplot_script(const std::filesystem::path& svg, const std::filesystem::path& png) const {
  std::string out = "set encoding utf8\nunset key\n";
  std::vector<std::size_t> plotted;
  for (std::size_t i = 0; i < series.size(); ++i) {
    std::string block;
    for (std::size_t k = 0; k < series[i].x.size() && k < series[i].y.size(); ++k)
      if (drawable(*this, series[i].x[k], series[i].y[k]))
        block += number(series[i].x[k]) + " " + number(series[i].y[k]) + "\n";
    if (block.empty()) continue;
    out += "$d" + std::to_string(i) + " << EOD\n" + block + "EOD\n";
    plotted.push_back(i);
  }
  out += "set title " + quoted(title) + " noenhanced\n";
  out += "set xlabel " + quoted(x_label) + " noenhanced\n";
  out += "set ylabel " + quoted(y_label) + " noenhanced\n";
  out += "set key noenhanced outside below center horizontal box\n";  // never over the data
  out += "set grid\nset offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05\n";
  if (log_x) out += "set logscale x\nset format x '%g'\n";
  if (log_y) out += "set logscale y\n";
  std::string plot = "plot ";
  for (std::size_t n = 0; n < plotted.size(); ++n) {
    const auto& s = series[plotted[n]];
    plot += std::string(n ? ", " : "") + "$d" + std::to_string(plotted[n]) + " using 1:2 with " + style_name(s.style) +
            (s.style == PlotSeries::Style::lines ? " lw 1.5" : " lw 1.5 pt 7 ps 0.9") + " title " + quoted(s.title) + " noenhanced";
  }
  if (plotted.empty()) plot += "NaN notitle";
  out += "set terminal svg size 760,480 dynamic font 'sans,12' background rgb 'white'\n";
  out += "set output " + quoted(svg.string()) + "\n" + plot + "\nunset output\n";
  out += "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n  set terminal pngcairo size 960,600 font 'sans,11' "
         "background rgb 'white'\n} else {\n  set terminal png size 960,600 background rgb 'white'\n}\n";
  out += "set output " + quoted(png.string()) + "\nreplot\nunset output\n";
  return out;
}

Plotter::Plotter(const std::string& program) {
  if (program == "none" || program.empty()) {
    why_unavailable_ = "drawing was turned off (parameter gnuplot = \"" + program + "\")";
    return;
  }
  program_path_ = find_on_path(program);
  if (program_path_.empty())
    why_unavailable_ = "gnuplot ('" + program + "') was not found on PATH (install the Debian package gnuplot-nox)";
}

std::string Plotter::draw(const FigureSpec& figure, const std::filesystem::path& svg, const std::filesystem::path& png,
                          const std::filesystem::path& script) const {
  if (!available()) return why_unavailable_;
  if (figure.drawable_points() == 0) return "no finite data points to plot (see the CSV)";
  {
    std::ofstream out(script, std::ios::binary);
    out << figure.gnuplot_script(svg, png);
    if (!out) return "cannot write the gnuplot script " + script.string();
  }
  const std::filesystem::path log = script.string() + ".log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::string arg0 = program_path_, arg1 = script.string();
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program_path_.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  std::error_code ec;
  if (rc != 0) {
    std::filesystem::remove(script, ec);
    std::filesystem::remove(log, ec);
    return "cannot start " + program_path_ + " (error " + std::to_string(rc) + ")";
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::string first_error;
  {
    std::ifstream in(log);
    std::string line;
    while (std::getline(in, line))
      if (line.find_first_not_of(" \t^") != std::string::npos && first_error.empty() &&
          (line.find("rror") != std::string::npos || line.find("line ") != std::string::npos))
        first_error = line;
  }
  std::filesystem::remove(script, ec);
  std::filesystem::remove(log, ec);
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && std::filesystem::is_regular_file(svg) &&
                  std::filesystem::is_regular_file(png);
  if (ok) return "";
  std::string why = WIFEXITED(status) ? "gnuplot exited with status " + std::to_string(WEXITSTATUS(status))
                                      : std::string("gnuplot was killed by a signal");
  if (!first_error.empty()) why += ": " + first_error;
  return why;
}

}  // namespace graintrace::report
