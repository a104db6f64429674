// The speed-accuracy trade study (see tradeoff.hpp and docs/tradeoff.md).
#include "graintrace/report/tradeoff.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "graintrace/core/error.hpp"

namespace graintrace::report {

namespace {

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();

/// A quantity the study compares: one measure, or a whole curve (curve.<name>.at_<s>).
struct Quantity {
  std::string key;    ///< measure key, or the curve's prefix "curve.stress_ratio"
  std::string label;  ///< in words
  std::string unit;
  bool curve = false;
};

const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> list = [] {
    std::vector<Quantity> q{{"curve.stress_ratio", "q/p curve (RMS difference over −ε11)", "1", true},
                            {"curve.void_ratio", "void-ratio curve (RMS difference over −ε11)", "1", true},
                            {"fig3.peak_friction_angle", "peak friction angle φ", "deg", false},
                            {"fig3.peak_strain", "−ε11 at the peak", "1", false},
                            {"table2.contacts.creation_rate", "creation rate", "1", false},
                            {"table2.contacts.initial.median", "median longevity, initial contacts", "1", false},
                            {"table2.contacts.subsequent.median", "median longevity, subsequent contacts", "1", false},
                            {"fig8.fraction_at_0.01", "strong contacts still strong after Δε11 = 1 %", "1", false}};
    for (const std::string group : {"small", "large"})
      for (const auto& [motion, label] : std::vector<std::pair<std::string, std::string>>{
               {"centers_t", "du_centers,t"}, {"rigid_t", "du_rigid,t"}, {"roll", "du_roll"}, {"migration_p", "t_p ds_p"}})
        q.push_back({"table1." + group + "." + motion + ".std_xi1", "Table 1, " + group + " strains: std ξ1 of " + label,
                     "1", false});
    q.push_back({"fig9.std_chi_d1", "std χ at graph distance 1", "1", false});
    q.push_back({"fig9.std_chi_d8", "std χ at graph distance 8", "1", false});
    return q;
  }();
  return list;
}

double value_of(const MeasureSet& set, const std::string& key) {
  for (const auto& m : set.measures)
    if (m.key == key) return m.value;
  return k_nan;
}

/// The curve's samples: strain tag -> value (finite only).
std::map<std::string, double> curve_of(const MeasureSet& set, const std::string& prefix) {
  std::map<std::string, double> out;
  const std::string head = prefix + ".at_";
  for (const auto& m : set.measures)
    if (m.key.rfind(head, 0) == 0 && std::isfinite(m.value)) out[m.key.substr(head.size())] = m.value;
  return out;
}

/// How far run `b` is from run `a` on quantity `q`: b − a for a measure, the RMS difference
/// over the strains both curves have for a curve (NaN when they share none).
double difference(const Quantity& q, const MeasureSet& a, const MeasureSet& b) {
  if (!q.curve) return value_of(b, q.key) - value_of(a, q.key);
  const auto ca = curve_of(a, q.key), cb = curve_of(b, q.key);
  double sum = 0;
  std::size_t n = 0;
  for (const auto& [tag, va] : ca)
    if (const auto it = cb.find(tag); it != cb.end()) {
      sum += (it->second - va) * (it->second - va);
      ++n;
    }
  return n == 0 ? k_nan : std::sqrt(sum / static_cast<double>(n));
}

std::string joined(const std::vector<std::pair<std::string, std::string>>& settings, bool values) {
  std::string out;
  for (const auto& [key, value] : settings) out += (out.empty() ? "" : ",") + (values ? key + "=" + value : key);
  return out;
}

std::string ratio_text(double r) { return format_number(r, 3) + "×"; }

}  // namespace

std::vector<std::pair<std::string, std::string>> branch_settings(const std::string& folder) {
  std::vector<std::pair<std::string, std::string>> out;
  const auto at = folder.find('@');
  if (at == std::string::npos) return out;
  const std::string label = folder.substr(at + 1);
  // Items are split at commas; an item without '=' continues the value before it (a list value).
  std::size_t begin = 0;
  while (true) {
    const auto comma = label.find(',', begin);
    const std::string item = label.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    const auto eq = item.find('=');
    if (eq == std::string::npos && !out.empty()) {
      out.back().second += "," + item;
    } else if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw bad_input(folder + ": not a branch folder of gt-run (expected <stage>@key=value[,key=value...])");
    } else {
      out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    }
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return out;
}

TradeStudy tradeoff_study(const std::vector<TradeRun>& runs, const TradeOptions& options, const std::string& version) {
  // The reference, the seeds (the noise floor) and the axes.
  std::optional<std::size_t> reference;
  for (std::size_t k = 0; k < runs.size(); ++k)
    if (runs[k].settings.empty()) {
      if (reference)
        throw bad_input(runs[k].measures.source + ": a second reference run (the first was " +
                        runs[*reference].measures.source + "); the study needs exactly one branch without variant");
      reference = k;
    }
  if (!reference)
    throw bad_input("no reference run among the " + std::to_string(runs.size()) +
                    " inputs (a report folder without '@', the manifest's params without variant)");
  for (const auto& run : runs)
    if (!std::isfinite(value_of(run.measures, options.cost_key)))
      throw bad_input(run.measures.source + ": key '" + options.cost_key +
                      "' (the cost measure) is missing or not finite; rerun gt-report on this run");
  const std::size_t ref = *reference;
  auto cost = [&](std::size_t k) { return value_of(runs[k].measures, options.cost_key); };

  std::vector<std::size_t> seeds;
  std::map<std::string, std::vector<std::size_t>> axes;  // axis (keys joined) -> runs
  std::vector<std::string> axis_order;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (k == ref) continue;
    const std::string axis = joined(runs[k].settings, false);
    if (axis == options.seed_key) {
      seeds.push_back(k);
      continue;
    }
    if (!axes.count(axis)) axis_order.push_back(axis);
    axes[axis].push_back(k);
  }

  // Noise floor: the RMS over the seeds of their difference from the reference.
  const auto& qs = quantities();
  std::vector<double> noise(qs.size(), k_nan);
  for (std::size_t i = 0; i < qs.size(); ++i) {
    double sum = 0;
    std::size_t n = 0;
    for (const auto s : seeds)
      if (const double d = difference(qs[i], runs[ref].measures, runs[s].measures); std::isfinite(d)) {
        sum += d * d;
        ++n;
      }
    if (n > 0) noise[i] = std::sqrt(sum / static_cast<double>(n));
  }

  TradeStudy study;
  Document& doc = study.document;
  doc.title = "graintrace speed–accuracy trade of " + std::to_string(runs.size()) + " runs";
  doc.subtitle = "Written by gt-tradeoff " + version + ". Each setting is set against the finest setting of its axis; " +
                 "a difference is within scatter when it is no larger than the seeds' own difference from the " +
                 "reference (their RMS over the " + std::to_string(seeds.size()) + " seed run(s)). Cost: " +
                 options.cost_key + ". Every number is computed from the runs' measures.yaml.";

  Section recommend{"recommendations", "Recommendations", {}};
  Section tables{"axes", "Each axis against its finest setting", {}};
  Section pareto{"pareto", "Cost against error, per measure", {}};
  if (seeds.empty())
    recommend.blocks.emplace_back(NotAvailable{"The seed scatter", "no run varies only '" + options.seed_key +
                                                                       "': nothing says which differences are noise"});

  struct Point {
    double cost;
    double error;
    bool reference;
  };
  std::vector<std::map<std::string, std::vector<Point>>> points(qs.size());  // per quantity: axis -> points

  for (const auto& axis : axis_order) {
    std::vector<std::size_t> members = axes[axis];
    members.push_back(ref);
    std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
    // The comparator: the manifest's choice, else the most expensive setting.
    std::size_t finest = members.front();
    for (const auto& entry : options.finest) {
      const auto eq = entry.find('=');
      if (eq == std::string::npos) throw bad_input("key 'finest': '" + entry + "' is not key=value");
      bool on_axis = false;
      for (const auto& [key, value] : runs[axes[axis].front()].settings) on_axis = on_axis || key == entry.substr(0, eq);
      if (!on_axis) continue;
      const std::string value = entry.substr(eq + 1);
      bool found = false;
      for (const auto m : members)
        if ((value == "reference" && m == ref) ||
            (m != ref && runs[m].settings.size() == 1 && runs[m].settings[0].second == value)) {
          finest = m;
          found = true;
        }
      if (!found) throw bad_input("key 'finest': '" + entry + "' names no run of axis " + axis);
    }
    // The reference's own values of the axis's keys, from its stages' parameters where a
    // report input ran them (a gt-pack key, such as count, is not among them).
    std::string reference_name = "reference";
    {
      std::string values;
      for (const auto& [key, value] : runs[axes[axis].front()].settings)
        if (const std::string v = runs[ref].measures.parameter(key); !v.empty())
          values += (values.empty() ? "" : ",") + key + "=" + v;
      if (!values.empty()) reference_name += " (" + values + ")";
    }
    auto name = [&](std::size_t m) { return m == ref ? reference_name : joined(runs[m].settings, true); };
    Table t{axis + ": every setting against " + name(finest), {"measure", "unit"}, {}, {false, false}, ""};
    for (const auto m : members) t.header.push_back(name(m) + (m == finest ? " (finest)" : ""));
    t.header.push_back("seed scatter");
    t.paper_columns.assign(t.header.size(), false);
    std::vector<std::string> cost_row{"cost (" + options.cost_key + ")", "s"}, speed_row{"cost of the finest ÷ cost", "1"};
    for (const auto m : members) {
      cost_row.push_back(format_number(cost(m), 4));
      speed_row.push_back(ratio_text(cost(finest) / cost(m)));
    }
    cost_row.push_back("");
    speed_row.push_back("");
    t.rows.push_back(cost_row);
    t.rows.push_back(speed_row);
    // Per member: how many quantities are outside the scatter, and which.
    std::map<std::size_t, std::vector<std::string>> outside;
    std::map<std::size_t, std::size_t> judged;
    for (std::size_t i = 0; i < qs.size(); ++i) {
      std::vector<std::string> row{qs[i].label, qs[i].unit};
      bool any = false;
      for (const auto m : members) {
        if (m == finest) {
          const double v = qs[i].curve ? k_nan : value_of(runs[m].measures, qs[i].key);
          row.push_back(qs[i].curve ? "—" : "= " + format_number(v, 4));
          any = any || std::isfinite(v) || (qs[i].curve && !curve_of(runs[m].measures, qs[i].key).empty());
          continue;
        }
        const double d = difference(qs[i], runs[finest].measures, runs[m].measures);
        if (!std::isfinite(d)) {
          row.push_back("n/a");
          continue;
        }
        any = true;
        std::string cell = (qs[i].curve ? "RMS " : (d >= 0 ? "Δ +" : "Δ ")) + format_number(d, 3);
        if (std::isfinite(noise[i])) {
          const bool within = std::abs(d) <= noise[i];
          cell += within ? " (within)" : " (OUTSIDE)";
          ++judged[m];
          if (!within) outside[m].push_back(qs[i].label);
        }
        row.push_back(cell);
        points[i][axis].push_back({cost(m), std::abs(d), m == ref});
      }
      row.push_back(format_number(noise[i], 3));
      if (any) t.rows.push_back(std::move(row));
    }
    tables.blocks.emplace_back(std::move(t));

    // The recommendation: the cheapest setting cheaper than the finest with every measure
    // within the scatter; else what the cheapest costs in accuracy.
    const std::string peak_key = "fig3.peak_friction_angle";
    const double peak_ref = value_of(runs[finest].measures, peak_key);
    const double peak_noise = noise[static_cast<std::size_t>(
        std::find_if(qs.begin(), qs.end(), [&](const Quantity& q) { return q.key == peak_key; }) - qs.begin())];
    auto peak_text = [&](std::size_t m) {
      const double d = value_of(runs[m].measures, peak_key) - peak_ref;
      if (!std::isfinite(d)) return std::string("peak φ not available");
      return "moves peak φ by " + std::string(d >= 0 ? "+" : "") + format_number(d, 3) + "°" +
             (std::isfinite(peak_noise) ? (std::abs(d) <= peak_noise ? " (within scatter)" : " (outside scatter)") : "");
    };
    std::optional<std::size_t> pick;
    std::optional<std::size_t> cheapest;
    for (const auto m : members) {
      if (m == finest || !(cost(m) < cost(finest))) continue;
      if (!cheapest || cost(m) < cost(*cheapest)) cheapest = m;
      if (judged[m] > 0 && outside[m].empty() && (!pick || cost(m) < cost(*pick))) pick = m;
    }
    std::string text;
    if (!cheapest) {
      text = axis + ": no setting is cheaper than " + name(finest) + ".";
    } else if (pick) {
      text = axis + ": " + name(*pick) + " costs " + ratio_text(cost(finest) / cost(*pick)) + " less than " +
             name(finest) + " and " + peak_text(*pick) + "; all " + std::to_string(judged[*pick]) +
             " measures compared are within the seed scatter. Recommended.";
      if (*cheapest != *pick)
        text += " The cheapest, " + name(*cheapest) + " (" + ratio_text(cost(finest) / cost(*cheapest)) + " less), " +
                peak_text(*cheapest) + " and leaves " + std::to_string(outside[*cheapest].size()) +
                " measure(s) outside the scatter.";
    } else {
      text = axis + ": " + name(*cheapest) + " costs " + ratio_text(cost(finest) / cost(*cheapest)) + " less than " +
             name(finest) + " and " + peak_text(*cheapest);
      if (judged[*cheapest] == 0) {
        text += "; with no seed scatter nothing says whether that is noise.";
      } else {
        std::string list;
        for (const auto& label : outside[*cheapest]) list += (list.empty() ? "" : "; ") + label;
        text += "; " + std::to_string(outside[*cheapest].size()) + " of " + std::to_string(judged[*cheapest]) +
                " measures are outside the seed scatter (" + list + "). No cheaper setting keeps every measure " +
                "within it: keep " + name(finest) + ".";
      }
    }
    recommend.blocks.emplace_back(Paragraph{text});
  }

  // The noise floor itself.
  {
    Table t{"The seeds at the reference setting: each one's difference from the reference", {"measure", "unit", "reference"},
            {}, {}, ""};
    for (const auto s : seeds) t.header.push_back(runs[s].name);
    t.header.push_back("seed scatter (RMS)");
    t.paper_columns.assign(t.header.size(), false);
    for (std::size_t i = 0; i < qs.size(); ++i) {
      std::vector<std::string> row{qs[i].label, qs[i].unit,
                                   qs[i].curve ? "—" : format_number(value_of(runs[ref].measures, qs[i].key), 4)};
      for (const auto s : seeds) row.push_back(format_number(difference(qs[i], runs[ref].measures, runs[s].measures), 3));
      row.push_back(format_number(noise[i], 3));
      t.rows.push_back(std::move(row));
    }
    tables.blocks.insert(tables.blocks.begin(), std::move(t));
  }

  // Pareto figures: cost against |error| per quantity, one point set per axis, the reference
  // (the manifest's setting) as its own set, and the seed scatter as a line.
  double lo = 0, hi = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    lo = k == 0 ? cost(k) : std::min(lo, cost(k));
    hi = k == 0 ? cost(k) : std::max(hi, cost(k));
  }
  for (std::size_t i = 0; i < qs.size(); ++i) {
    if (points[i].empty()) continue;
    FigureSpec f{"pareto_" + qs[i].key, qs[i].label + ": cost against error", options.cost_key + " (s)",
                 "|error| against the axis's finest (" + qs[i].unit + ")", "cost_s", "error", true, true, {}};
    for (auto& c : f.id)
      if (c == '.') c = '_';
    PlotSeries marked{"reference (the manifest's setting)", {}, {}, PlotSeries::Style::points};
    for (const auto& axis : axis_order) {
      const auto it = points[i].find(axis);
      if (it == points[i].end()) continue;
      PlotSeries s{axis, {}, {}, PlotSeries::Style::points};
      for (const auto& p : it->second) {
        (p.reference ? marked : s).x.push_back(p.cost);
        (p.reference ? marked : s).y.push_back(p.error);
      }
      if (!s.x.empty()) f.series.push_back(std::move(s));
    }
    if (!marked.x.empty()) f.series.push_back(std::move(marked));
    if (std::isfinite(noise[i]) && noise[i] > 0)
      f.series.push_back({"seed scatter", {lo, hi}, {noise[i], noise[i]}, PlotSeries::Style::lines});
    pareto.blocks.push_back(FigureBlock{f.id, qs[i].label + ": each setting's cost and its error against the finest "
                                                            "setting of its axis (the finest itself has none)",
                                        false, ""});
    study.figures.push_back(std::move(f));
  }

  Section inputs{"inputs", "Inputs", {}, true};
  Table list{"The runs: each one's measures.yaml", {"run", "settings", options.cost_key, "file"}, {}, {}, ""};
  for (std::size_t k = 0; k < runs.size(); ++k)
    list.rows.push_back({runs[k].name, runs[k].settings.empty() ? "reference" : joined(runs[k].settings, true),
                         format_number(cost(k), 4), runs[k].measures.source});
  inputs.blocks.emplace_back(std::move(list));

  doc.sections = {std::move(recommend), std::move(tables), std::move(pareto), std::move(inputs)};
  return study;
}

}  // namespace graintrace::report
