// gt-kinematics's work (kinematics_stage.hpp).
#include "graintrace/analysis_io/kinematics_stage.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <set>

#include "graintrace/analysis_io/output.hpp"
#include "graintrace/core/error.hpp"
#include "graintrace/io/schema.hpp"

namespace graintrace::analysis_io {

namespace {

using analysis::MotionKind;
using analysis::MotionStatistics;

constexpr std::size_t k_kinds = analysis::k_motion_kinds;
const std::vector<std::string> k_motion_names = {"centers_t", "rigid_t", "roll", "migration_p",
                                                 "measured_migration_p"};

// Appends one accumulator's Table 1 numbers and ξ1 histograms to row-major buffers.
struct StatsRows {
  std::vector<double> mean, standard_deviation, vector_standard_deviation, counts, density;
  void add(const MotionStatistics& s) {
    for (std::size_t k = 0; k < k_kinds; ++k) {
      const auto kind = static_cast<MotionKind>(k);
      const auto& c = s.stats(kind);
      mean.insert(mean.end(), {c.xi1.mean(), c.xi2.mean()});
      standard_deviation.insert(standard_deviation.end(), {c.xi1.standard_deviation(), c.xi2.standard_deviation()});
      vector_standard_deviation.push_back(c.vector_standard_deviation());
      const auto& h = s.xi1_histogram(kind);
      counts.insert(counts.end(), h.counts().begin(), h.counts().end());
      const auto d = h.density();
      density.insert(density.end(), d.begin(), d.end());
    }
  }
  void write(const io::Group& g, io::Shape lead, hsize_t bins) const {
    auto shape = [&](std::initializer_list<hsize_t> tail) {
      io::Shape s = lead;
      s.insert(s.end(), tail);
      return s;
    };
    g.write("mean", mean, shape({k_kinds, 2}), "1");
    g.write("standard_deviation", standard_deviation, shape({k_kinds, 2}), "1");
    g.write("vector_standard_deviation", vector_standard_deviation, shape({k_kinds}), "1");
    g.write("xi1_counts", counts, shape({k_kinds, bins}), "1");
    g.write("xi1_density", density, shape({k_kinds, bins}), "1");
  }
};

void write_group(const io::Group& root, const std::string& name, const MotionStatistics& s, std::size_t pairs,
                 hsize_t bins) {
  const io::Group g = root.create_group(name);
  g.set_attribute("pairs", static_cast<std::int64_t>(pairs));
  g.set_attribute("accepted", static_cast<std::int64_t>(s.accepted()));
  g.set_attribute("outside_zone", static_cast<std::int64_t>(s.outside_zone()));
  g.set_attribute("degenerate", static_cast<std::int64_t>(s.degenerate()));
  StatsRows rows;
  rows.add(s);
  rows.write(g, {}, bins);
}

}  // namespace

KinematicsResult analyse_triax_kinematics(const std::filesystem::path& triax_path,
                                          const KinematicsStageOptions& options) {
  const io::File file = io::open_checked(triax_path.string(), {"graintrace.triax"});
  require_spheres(file, "gt-kinematics");
  const auto snapshots = list_snapshots(file);
  auto pairs = snapshot_pairs(snapshots);
  if (!options.pairs.empty()) {
    const std::set<std::string> wanted(options.pairs.begin(), options.pairs.end());
    for (const auto& key : wanted)
      if (std::none_of(pairs.begin(), pairs.end(), [&](const SnapshotPair& p) { return p.key == key; }))
        throw bad_input("key 'pairs': " + file.name() + " has no snapshot pair /snapshots/" + key + "a, " + key + "b");
    std::erase_if(pairs, [&](const SnapshotPair& p) { return !wanted.contains(p.key); });
  }
  if (pairs.empty()) spdlog::warn("{}: no snapshot pairs (<k>a, <k>b) to analyse", file.name());
  KinematicsResult result;
  result.small = MotionStatistics(options.statistics);
  result.large = MotionStatistics(options.statistics);
  for (const auto& pair : pairs) {
    const Snapshot a = read_snapshot(file, pair.a.name);
    const Snapshot b = read_snapshot(file, pair.b.name);
    const PairSteps steps = pair_contact_steps(a, b, options.rolling);
    PairKinematics pk{pair, MotionStatistics(options.statistics), steps.steps.size(), steps.unmatched,
                      -pair.a.strain < options.small_strain_limit};
    for (const auto& step : steps.steps) pk.statistics.add(analysis::contact_motion(step));
    (pk.small_strain ? result.small : result.large).merge(pk.statistics);
    ++(pk.small_strain ? result.small_pairs : result.large_pairs);
    spdlog::info("pair {} (-eps11 = {:.4g}): {} contacts, {} in the zone", pair.key, 0.0 - pair.a.strain, pk.matched,
                 pk.statistics.accepted());
    result.pairs.push_back(std::move(pk));
  }
  return result;
}

void write_kinematics_file(const std::filesystem::path& path, const KinematicsResult& result,
                           const KinematicsStageOptions& options, const Provenance& provenance, double wall_seconds) {
  write_output_file(path, "graintrace.kinematics", provenance, wall_seconds, [&](const io::Group& root) {
    const auto& o = options.statistics;
    const auto& edges = result.small.xi1_histogram(MotionKind::centers_t).edges();
    const hsize_t bins = edges.size() - 1;
    root.write_strings("motions", k_motion_names, "");
    write_reals(root, "xi1_edges", edges, "1");
    const io::Group pairs = root.create_group("pairs");
    const std::size_t n = result.pairs.size();
    pairs.set_attribute("count", static_cast<std::int64_t>(n));
    pairs.set_attribute("small_strain_limit", options.small_strain_limit);
    pairs.set_attribute("latitude_min", o.latitude_min_deg);
    pairs.set_attribute("latitude_max", o.latitude_max_deg);
    pairs.set_attribute("temperate_filter", static_cast<std::int64_t>(o.temperate_filter));
    pairs.set_attribute("rolling_convention",
                        std::string(options.rolling == analysis::RollingConvention::geometric ? "geometric" : "as_printed"));
    std::vector<std::string> key, name_a, name_b;
    std::vector<double> strain;
    std::vector<std::int64_t> step, matched, unmatched, accepted, outside, degenerate, scatter_pair;
    std::vector<std::uint8_t> small;
    std::vector<double> scatter;
    StatsRows rows;
    for (std::size_t k = 0; k < n; ++k) {
      const auto& p = result.pairs[k];
      key.push_back(p.pair.key);
      name_a.push_back(p.pair.a.name);
      name_b.push_back(p.pair.b.name);
      strain.insert(strain.end(), {p.pair.a.strain, p.pair.b.strain});
      step.insert(step.end(), {p.pair.a.step, p.pair.b.step});
      small.push_back(p.small_strain ? 1 : 0);
      matched.push_back(static_cast<std::int64_t>(p.matched));
      unmatched.push_back(static_cast<std::int64_t>(p.unmatched));
      accepted.push_back(static_cast<std::int64_t>(p.statistics.accepted()));
      outside.push_back(static_cast<std::int64_t>(p.statistics.outside_zone()));
      degenerate.push_back(static_cast<std::int64_t>(p.statistics.degenerate()));
      rows.add(p.statistics);
      for (const auto& xy : p.statistics.scatter()) {
        scatter_pair.push_back(static_cast<std::int64_t>(k));
        scatter.insert(scatter.end(), {xy[0], xy[1]});
      }
    }
    pairs.write_strings("key", key, "");
    pairs.write_strings("snapshot_a", name_a, "");
    pairs.write_strings("snapshot_b", name_b, "");
    pairs.write("strain", strain, {n, 2}, "1");
    pairs.write("step", step, {n, 2}, "");
    pairs.write("small_strain", small, {n}, "");
    write_integers(pairs, "contacts", matched, "");
    write_integers(pairs, "unmatched", unmatched, "");
    write_integers(pairs, "accepted", accepted, "");
    write_integers(pairs, "outside_zone", outside, "");
    write_integers(pairs, "degenerate", degenerate, "");
    rows.write(pairs, {n}, bins);
    const io::Group sc = root.create_group("scatter");
    write_integers(sc, "pair", scatter_pair, "");
    sc.write("xi", scatter, {scatter_pair.size(), 2}, "1");
    write_group(root, "small_strains", result.small, result.small_pairs, bins);
    write_group(root, "large_strains", result.large, result.large_pairs, bins);
  });
}

}  // namespace graintrace::analysis_io
