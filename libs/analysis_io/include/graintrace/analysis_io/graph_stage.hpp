// gt-graph's work (paper, "Movements at Distance and Force Chains", Eq. 10, Figs. 9–10): the
// contact graph of chosen snapshots (rattlers removed), χ statistics by hop distance over
// the snapshot pair starting there, the dominant force chains at a reference snapshot and
// their Spearman persistence ρ against later snapshots; written as a graintrace.graph file
// (data_schema/graph.yaml). Distances are streamed by analysis (no n×n matrix).
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "graintrace/analysis/graph.hpp"
#include "graintrace/analysis_io/triax_reader.hpp"
#include "graintrace/core/app.hpp"

namespace graintrace::analysis_io {

/// Settings of the graph stage.
struct GraphStageOptions {
  std::vector<std::string> chi_snapshots;      ///< pair keys <k> or names <k>a for χ; overrides chi_strains
  /// s = −ε11: the pair whose a is nearest each. "The start of loading" is the first pair after
  /// the start-up transient (2.5e-5), not the pair from rest, whose motions are the transient's
  /// (std χ at distance 1: 0.65 from rest, 1.30 at 2.5e-5 on the paper scene; paper 1.56).
  std::vector<double> chi_strains = {2.5e-5, 0.06};
  int max_distance = 8;                        ///< χ at hop distances 1..max_distance
  std::size_t rattler_min_contacts = 2;        ///< fewer contacts (iterated) make a rattler (as libs/dem)
  bool force_chains = true;                    ///< compute Fig. 10
  std::string chain_reference;                 ///< reference snapshot name; "" : nearest chain_reference_strain
  double chain_reference_strain = 0.06;        ///< s = −ε11 of the reference (paper: 6 %)
  std::vector<std::string> chain_snapshots;    ///< later snapshots to compare; empty: all after the reference
  analysis::ForceChainOptions chains;          ///< hop distance 6, top 10 %, A/F intensity
};

/// χ by distance at one snapshot pair.
struct ChiResult {
  SnapshotPair pair;                           ///< a: the graph; a→b: the motion
  std::vector<analysis::ChiAtDistance> chi;    ///< distances 1..max_distance
  std::size_t particles = 0;                   ///< particles in the load-bearing network
  std::size_t rattlers = 0;                    ///< particles removed as rattlers
  double mean_branch_length = 0.0;             ///< over the network's pairs at a, m
  double half_cell_width = 0.0;                ///< half the smallest face-to-face width of the cell at a, m
};

/// Persistence of the reference's chains at one later snapshot.
struct ChainComparison {
  SnapshotInfo later;                          ///< the later snapshot
  std::size_t reference_chains = 0;            ///< dominant chains at the reference
  std::size_t later_chains = 0;                ///< dominant chains at the later snapshot
  std::size_t shared_chains = 0;               ///< dominant in both
  std::size_t union_size = 0;                  ///< sample of ρ
  double rho = 0.0;                            ///< Spearman ρ of f̄ over the union
};

/// Everything gt-graph writes.
struct GraphResult {
  std::vector<ChiResult> chi;                  ///< one per chosen pair
  bool chains_done = false;                    ///< force chains computed
  SnapshotInfo reference;                      ///< reference snapshot of the chains
  std::vector<std::int64_t> chain_p;           ///< particle id P of each dominant reference chain
  std::vector<std::int64_t> chain_q;           ///< particle id Q
  std::vector<double> chain_intensity;         ///< f̄ = A/F, N, descending
  std::vector<ChainComparison> comparisons;    ///< by step of the later snapshot
};

/// Opens `triax_path` (checked as graintrace.triax) and runs the graph analyses.
[[nodiscard]] GraphResult analyse_triax_graph(const std::filesystem::path& triax_path, const GraphStageOptions& options);

/// Writes the result as a graintrace.graph file.
void write_graph_file(const std::filesystem::path& path, const GraphResult& result, const GraphStageOptions& options,
                      const Provenance& provenance, double wall_seconds);

}  // namespace graintrace::analysis_io
