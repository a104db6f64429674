// gt-kinematics's work (paper, "Grain Motions", Table 1 and Fig. 7): for every snapshot pair
// "<k>a" / "<k>b" of a triax file, the motions of each contact present in both (Eqs. 1–9 via
// analysis::contact_motion, default RollingConvention::geometric), accumulated per pair and
// over the "small strains" (−ε11 of a below the limit, paper: 0.01 %) and "large strains"
// groups; plus, when the triax file has /tracks, the life of each tracked contact (Figs. 5–6:
// its path over each surface, unfolded lengths, slip segments, roll and slip along its mean
// direction); written as a graintrace.kinematics file (data_schema/kinematics.yaml).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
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
  double small_strain_limit = 1e-4;              ///< midpoint s = −ε11 of a pair below this: "small strains"
  double transient_strain = 1e-5;                ///< midpoint s below this: start-up transient, not pooled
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
  bool pooled = true;                   ///< merged into its group (false: inside the start-up transient)
};

/// One single contact's life (triax /tracks/<k>; the paper's Figs. 5 and 6), S samples.
/// Index 0 of the per-particle arrays is the first particle p (smaller id), 1 the second q.
/// Segment s runs from sample s − 1 to s; entries of sample 0 (no segment) are zero.
struct TrackKinematics {
  std::string name;                         ///< group name under /tracks
  std::array<std::int64_t, 2> particle_id{};
  std::array<double, 2> radius{};           ///< m
  double created_strain = 0.0;              ///< −ε11
  double ended_strain = 0.0;                ///< −ε11
  bool censored = false;                    ///< still touching at the end of loading
  std::vector<double> strain;               ///< −ε11 per sample
  std::vector<double> elapsed_strain;       ///< strain − strain[0]
  std::vector<std::array<Vec3, 2>> direction;  ///< unit body-frame point (contact − centre)
  std::vector<std::array<double, 2>> latitude_deg;   ///< asin(direction_z), degrees
  std::vector<std::array<double, 2>> longitude_deg;  ///< atan2(direction_y, direction_x), degrees
  std::vector<std::array<double, 2>> path_length;    ///< cumulative ∑|Δ body point|, m
  std::vector<double> contact_radius;       ///< patch radius, m
  std::vector<std::uint8_t> sliding;        ///< segment ending at s slips (sliding flag of s)
  std::vector<Vec3> du_rigid;               ///< Eq. 1 over segment s (stored increments), m
  std::vector<Vec3> du_slip;                ///< tangential part of du_rigid (Eq. 5), m
  std::vector<Vec3> du_roll;                ///< Eq. 6 over segment s, m
  Vec3 mean_direction = Vec3::Zero();       ///< unit ∑(du_roll + ½ du_slip) (Eq. 8 trace on p); 0 if none
  std::vector<double> roll_along;           ///< du_roll · mean_direction, m
  std::vector<double> slip_along;           ///< du_slip · mean_direction, m
};

/// Reads every /tracks/<k> of an open triax file (none when /tracks is absent) and computes
/// each track's path, unfolded lengths, slip classification and projected roll and slip.
[[nodiscard]] std::vector<TrackKinematics> analyse_tracks(const io::File& file, analysis::RollingConvention rolling);

/// Everything gt-kinematics writes.
struct KinematicsResult {
  std::vector<PairKinematics> pairs;    ///< by the step of a
  analysis::MotionStatistics small;     ///< merged small-strain pairs
  analysis::MotionStatistics large;     ///< merged large-strain pairs
  std::size_t small_pairs = 0;          ///< pairs in `small`
  std::size_t large_pairs = 0;          ///< pairs in `large`
  std::vector<TrackKinematics> tracks;  ///< single-contact tracks (empty: no /tracks written)
};

/// Opens `triax_path` (checked as graintrace.triax; spheres only) and analyses its pairs.
[[nodiscard]] KinematicsResult analyse_triax_kinematics(const std::filesystem::path& triax_path,
                                                        const KinematicsStageOptions& options);

/// Writes the result as a graintrace.kinematics file.
void write_kinematics_file(const std::filesystem::path& path, const KinematicsResult& result,
                           const KinematicsStageOptions& options, const Provenance& provenance, double wall_seconds);

}  // namespace graintrace::analysis_io
