// gt-graph's work (graph_stage.hpp).
#include "graintrace/analysis_io/graph_stage.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "graintrace/analysis_io/output.hpp"
#include "graintrace/core/error.hpp"
#include "graintrace/io/schema.hpp"

namespace graintrace::analysis_io {

namespace {

// Index of the entry whose loading strain s = −ε11 is nearest `s` (first on ties).
template <typename T, typename Strain>
std::size_t nearest(const std::vector<T>& items, double s, Strain strain_of) {
  std::size_t best = 0;
  double best_gap = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < items.size(); ++k) {
    const double gap = std::abs(-strain_of(items[k]) - s);
    if (gap < best_gap) {
      best_gap = gap;
      best = k;
    }
  }
  return best;
}

std::vector<SnapshotPair> chosen_pairs(const io::File& file, const std::vector<SnapshotPair>& pairs,
                                       const GraphStageOptions& options) {
  std::vector<SnapshotPair> chosen;
  auto add = [&](const SnapshotPair& p) {
    if (std::none_of(chosen.begin(), chosen.end(), [&](const SnapshotPair& c) { return c.key == p.key; }))
      chosen.push_back(p);
  };
  if (!options.chi_snapshots.empty()) {
    for (const auto& wanted : options.chi_snapshots) {
      const auto it = std::find_if(pairs.begin(), pairs.end(),
                                   [&](const SnapshotPair& p) { return p.key == wanted || p.a.name == wanted; });
      if (it == pairs.end())
        throw bad_input("key 'chi_snapshots': " + file.name() + " has no snapshot pair '" + wanted +
                        "' (expected a key <k> or a name <k>a with /snapshots/<k>a and /snapshots/<k>b)");
      add(*it);
    }
  } else if (!pairs.empty()) {
    for (double s : options.chi_strains)
      add(pairs[nearest(pairs, s, [](const SnapshotPair& p) { return p.a.strain; })]);
  }
  return chosen;
}

ChiResult chi_at(const io::File& file, const SnapshotPair& pair, const GraphStageOptions& options) {
  const Snapshot a = read_snapshot(file, pair.a.name);
  const Snapshot b = read_snapshot(file, pair.b.name);
  const analysis::RattlerFree net = analysis::remove_rattlers(snapshot_graph(a, a.id), options.rattler_min_contacts);
  const Mat3 E = strain_increment(a, b);
  std::vector<Vec3> fluctuation = displacements(a, b);
  for (std::size_t i = 0; i < fluctuation.size(); ++i) fluctuation[i] -= E * a.position[i];
  ChiResult r{pair,
              analysis::chi_by_distance(net.graph, fluctuation, E, options.max_distance),
              a.id.size() - net.removed,
              net.removed,
              analysis::mean_branch_length(net.graph),
              analysis::half_cell_width(a.cell)};
  spdlog::info("chi at {} (-eps11 = {:.4g}): {} particles, {} rattlers", pair.a.name, 0.0 - pair.a.strain, r.particles,
               r.rattlers);
  int first_limited = 0;
  for (int d = options.max_distance; d >= 1 && analysis::cell_limits_distance(d, r.mean_branch_length, r.half_cell_width); --d)
    first_limited = d;
  if (first_limited > 0)
    spdlog::warn("chi at {}: hop distances >= {} exceed half the cell width ({:.4g} m) at {:.4g} m per hop: shortest paths "
                 "can reach other periodic images (/chi/cell_limited)",
                 pair.a.name, first_limited, r.half_cell_width, r.mean_branch_length);
  return r;
}

}  // namespace

GraphResult analyse_triax_graph(const std::filesystem::path& triax_path, const GraphStageOptions& options) {
  if (options.max_distance < 1) throw bad_input("key 'max_distance': must be at least 1");
  if (options.chains.hop_distance < 1) throw bad_input("key 'chain_hop_distance': must be at least 1");
  if (!(options.chains.top_fraction > 0.0 && options.chains.top_fraction <= 1.0))
    throw bad_input("key 'chain_top_fraction': must be in (0, 1]");
  const io::File file = io::open_checked(triax_path.string(), {"graintrace.triax"});
  require_record(file, "snapshots", "gt-graph");
  const auto snapshots = list_snapshots(file);
  const auto pairs = snapshot_pairs(snapshots);
  GraphResult result;
  for (const auto& pair : chosen_pairs(file, pairs, options)) result.chi.push_back(chi_at(file, pair, options));
  if (!options.force_chains) return result;
  if (snapshots.empty()) {
    spdlog::warn("{}: no snapshots; no force chains", file.name());
    return result;
  }
  // Reference snapshot: named, or the 'a' snapshot (any snapshot if there is none) nearest the strain.
  std::size_t ref = 0;
  if (!options.chain_reference.empty()) {
    const auto it = std::find_if(snapshots.begin(), snapshots.end(),
                                 [&](const SnapshotInfo& s) { return s.name == options.chain_reference; });
    if (it == snapshots.end())
      throw bad_input("key 'chain_reference': " + file.name() + " has no group /snapshots/" + options.chain_reference);
    ref = static_cast<std::size_t>(it - snapshots.begin());
  } else {
    std::vector<SnapshotInfo> candidates;
    for (const auto& s : snapshots)
      if (!s.name.empty() && s.name.back() == 'a') candidates.push_back(s);
    if (candidates.empty()) candidates = snapshots;
    const auto& pick = candidates[nearest(candidates, options.chain_reference_strain,
                                          [](const SnapshotInfo& s) { return s.strain; })];
    ref = static_cast<std::size_t>(std::find_if(snapshots.begin(), snapshots.end(),
                                                [&](const SnapshotInfo& s) { return s.name == pick.name; }) -
                                   snapshots.begin());
  }
  result.reference = snapshots[ref];
  std::vector<SnapshotInfo> later;
  if (!options.chain_snapshots.empty()) {
    for (const auto& name : options.chain_snapshots) {
      const auto it = std::find_if(snapshots.begin(), snapshots.end(), [&](const SnapshotInfo& s) { return s.name == name; });
      if (it == snapshots.end()) throw bad_input("key 'chain_snapshots': " + file.name() + " has no group /snapshots/" + name);
      later.push_back(*it);
    }
  } else {
    for (std::size_t k = ref + 1; k < snapshots.size(); ++k) later.push_back(snapshots[k]);
  }
  const Snapshot reference = read_snapshot(file, result.reference.name);
  std::vector<std::int64_t> ids = reference.id;
  std::sort(ids.begin(), ids.end());
  auto network = [&](const Snapshot& s) {
    return analysis::remove_rattlers(snapshot_graph(s, ids), options.rattler_min_contacts).graph;
  };
  const analysis::ContactGraph reference_graph = network(reference);
  for (const auto& c : analysis::dominant_force_chains(reference_graph, options.chains)) {
    result.chain_p.push_back(ids[c.p]);
    result.chain_q.push_back(ids[c.q]);
    result.chain_intensity.push_back(c.intensity);
  }
  spdlog::info("force chains at {} (-eps11 = {:.4g}): {} dominant", result.reference.name, 0.0 - result.reference.strain,
               result.chain_p.size());
  for (const auto& info : later) {
    const auto p = analysis::force_chain_persistence(reference_graph, network(read_snapshot(file, info.name)),
                                                     options.chains);
    result.comparisons.push_back({info, p.reference_chains, p.later_chains, p.shared_chains, p.union_size, p.rho});
    spdlog::info("  vs {} (d eps = {:.4g}): rho = {:.3f}", info.name, -(info.strain - result.reference.strain), p.rho);
  }
  result.chains_done = true;
  return result;
}

void write_graph_file(const std::filesystem::path& path, const GraphResult& result, const GraphStageOptions& options,
                      const Provenance& provenance, double wall_seconds) {
  write_output_file(path, "graintrace.graph", provenance, wall_seconds, [&](const io::Group& root) {
    const io::Group chi = root.create_group("chi");
    chi.set_attribute("max_distance", static_cast<std::int64_t>(options.max_distance));
    chi.set_attribute("rattler_min_contacts", static_cast<std::int64_t>(options.rattler_min_contacts));
    const std::size_t g = result.chi.size();
    const auto d = static_cast<std::size_t>(options.max_distance);
    std::vector<std::string> names;
    std::vector<double> strain, mean, std_dev, min, max, branch, half_width;
    std::vector<std::int64_t> distance, count, degenerate, particles, rattlers, multiple_images;
    std::vector<std::uint8_t> cell_limited;
    for (std::size_t k = 1; k <= d; ++k) distance.push_back(static_cast<std::int64_t>(k));
    for (const auto& r : result.chi) {
      names.push_back(r.pair.a.name);
      strain.push_back(r.pair.a.strain);
      particles.push_back(static_cast<std::int64_t>(r.particles));
      rattlers.push_back(static_cast<std::int64_t>(r.rattlers));
      branch.push_back(r.mean_branch_length);
      half_width.push_back(r.half_cell_width);
      for (std::size_t k = 1; k <= d; ++k) {
        const auto it = std::find_if(r.chi.begin(), r.chi.end(),
                                     [&](const analysis::ChiAtDistance& c) { return c.distance == static_cast<int>(k); });
        const analysis::RunningStats stats = it != r.chi.end() ? it->chi : analysis::RunningStats{};
        count.push_back(static_cast<std::int64_t>(stats.count()));
        degenerate.push_back(it != r.chi.end() ? static_cast<std::int64_t>(it->degenerate) : 0);
        multiple_images.push_back(it != r.chi.end() ? static_cast<std::int64_t>(it->multiple_images) : 0);
        cell_limited.push_back(
            analysis::cell_limits_distance(static_cast<int>(k), r.mean_branch_length, r.half_cell_width) ? 1 : 0);
        mean.push_back(stats.mean());
        std_dev.push_back(stats.standard_deviation());
        min.push_back(stats.min());
        max.push_back(stats.max());
      }
    }
    chi.write_strings("snapshot", names, "");
    write_reals(chi, "strain", strain, "1");
    write_integers(chi, "distance", distance, "");
    write_integers(chi, "particles", particles, "");
    write_integers(chi, "rattlers", rattlers, "");
    chi.write("count", count, {g, d}, "");
    chi.write("degenerate", degenerate, {g, d}, "");
    chi.write("mean", mean, {g, d}, "1");
    chi.write("standard_deviation", std_dev, {g, d}, "1");
    chi.write("min", min, {g, d}, "1");
    chi.write("max", max, {g, d}, "1");
    write_reals(chi, "mean_branch_length", branch, "m");
    write_reals(chi, "half_cell_width", half_width, "m");
    chi.write("multiple_images", multiple_images, {g, d}, "");
    chi.write("cell_limited", cell_limited, {g, d}, "");

    const io::Group fc = root.create_group("force_chains");
    fc.set_attribute("computed", static_cast<std::int64_t>(result.chains_done));
    fc.set_attribute("reference", result.chains_done ? result.reference.name : std::string());
    // s = -eps11, compression positive, as /strong@reference_strain of journal.h5 and the
    // chain_reference_strain parameter (the snapshot's own eps11 is /snapshots/*@strain).
    fc.set_attribute("reference_strain",
                     result.chains_done ? 0.0 - result.reference.strain : std::numeric_limits<double>::quiet_NaN());
    fc.set_attribute("hop_distance", static_cast<std::int64_t>(options.chains.hop_distance));
    fc.set_attribute("top_fraction", options.chains.top_fraction);
    fc.set_attribute("hop_count", std::string(options.chains.hop_count == analysis::ChainHopCount::hop_distance
                                                  ? "hop_distance" : "weighted_path"));
    fc.set_attribute("rattler_min_contacts", static_cast<std::int64_t>(options.rattler_min_contacts));
    write_integers(fc, "reference_p", result.chain_p, "");
    write_integers(fc, "reference_q", result.chain_q, "");
    write_reals(fc, "reference_intensity", result.chain_intensity, "N");
    std::vector<std::string> later;
    std::vector<double> later_strain, elapsed, rho;
    std::vector<std::int64_t> ref_chains, later_chains, shared, union_size;
    for (const auto& c : result.comparisons) {
      later.push_back(c.later.name);
      later_strain.push_back(c.later.strain);
      elapsed.push_back(-(c.later.strain - result.reference.strain));
      rho.push_back(c.rho);
      ref_chains.push_back(static_cast<std::int64_t>(c.reference_chains));
      later_chains.push_back(static_cast<std::int64_t>(c.later_chains));
      shared.push_back(static_cast<std::int64_t>(c.shared_chains));
      union_size.push_back(static_cast<std::int64_t>(c.union_size));
    }
    fc.write_strings("snapshot", later, "");
    write_reals(fc, "strain", later_strain, "1");
    write_reals(fc, "elapsed_strain", elapsed, "1");
    write_reals(fc, "rho", rho, "1");
    write_integers(fc, "reference_chains", ref_chains, "");
    write_integers(fc, "later_chains", later_chains, "");
    write_integers(fc, "shared_chains", shared, "");
    write_integers(fc, "union_size", union_size, "");
  });
}

}  // namespace graintrace::analysis_io
