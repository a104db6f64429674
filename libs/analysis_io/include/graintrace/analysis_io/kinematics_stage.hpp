// gt-kinematics's work (paper, "Grain Motions", Table 1 and Fig. 7): for every snapshot pair
// "<k>a" / "<k>b" of a triax file, the motions of each contact present in both (Eqs. 1–9 via
// analysis::contact_motion, default RollingConvention::geometric), accumulated per pair and
// over the "small strains" (−ε11 of a below the limit, paper: 0.01 %) and "large strains"
// groups; written as a graintrace.kinematics file (data_schema/kinematics.yaml).
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "graintrace/analysis/kinematics.hpp"
#include "graintrace/analysis_io/triax_reader.hpp"
#include "graintrace/core/app.hpp"

namespace graintrace::analysis_io {

/// Settings of the kinematics stage.
struct KinematicsStageOptions {
  analysis::MotionStatisticsOptions statistics;  ///< zone, ξ1 bins; max_scatter_points per pair
  double small_strain_limit = 1e-4;              ///< s = −ε11 of a below this: "small strains"
  analysis::RollingConvention rolling = analysis::RollingConvention::geometric;  ///< Eq. 6 sign
  std::vector<std::string> pairs;                ///< pair keys <k> to analyse; empty: all
};

/// One pair's statistics.
struct PairKinematics {
  SnapshotPair pair;                    ///< the two snapshots
  analysis::MotionStatistics statistics;  ///< Table 1 / Fig. 7 accumulators
  std::size_t matched = 0;              ///< contacts of a present in b
  std::size_t unmatched = 0;            ///< contacts of a absent from b
  bool small_strain = false;            ///< belongs to the small-strain group
};

/// Everything gt-kinematics writes.
struct KinematicsResult {
  std::vector<PairKinematics> pairs;    ///< by the step of a
  analysis::MotionStatistics small;     ///< merged small-strain pairs
  analysis::MotionStatistics large;     ///< merged large-strain pairs
  std::size_t small_pairs = 0;          ///< pairs in `small`
  std::size_t large_pairs = 0;          ///< pairs in `large`
};

/// Opens `triax_path` (checked as graintrace.triax; spheres only) and analyses its pairs.
[[nodiscard]] KinematicsResult analyse_triax_kinematics(const std::filesystem::path& triax_path,
                                                        const KinematicsStageOptions& options);

/// Writes the result as a graintrace.kinematics file.
void write_kinematics_file(const std::filesystem::path& path, const KinematicsResult& result,
                           const KinematicsStageOptions& options, const Provenance& provenance, double wall_seconds);

}  // namespace graintrace::analysis_io
