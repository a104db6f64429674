// Contact tracks for gt-triax (data_schema/triax.yaml /tracks; the paper's Figs. 5 and 6: one
// contact's life). While loading, every contact created while -eps11 lies in a window is
// followed and sampled every `interval` steps until it breaks: the contact point in both
// particles' body frames and in the world, the normal, the patch radius a = sqrt(R* delta),
// the forces, the sliding flag, and both particles' unwrapped positions, orientations and
// their increments since the previous sample (so roll and slip can be computed later).
// Creations and breaks are learnt at the sampling steps from dem::contact_records (a pair
// touching now and not at the previous sample was created; one no longer touching broke), so
// a break and re-touch between two samples goes unseen. Memory stays bounded: a broken track
// is kept only while it is among the `count` longest (by elapsed strain); at the end the
// `count` longest of the kept and the still-touching (censored) ones are written.
#pragma once
#include <graintrace/dem/system.hpp>
#include <graintrace/io/h5.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace graintrace::stages {

class Tracks {
 public:
  /// Follows contacts created while -eps11 lies in [window[0], window[1]], sampling every
  /// `interval` steps; keeps the `count` longest-lived (0: off, update() does nothing).
  Tracks(const dem::System& system, std::array<double, 2> window, std::int64_t count, std::int64_t interval);
  /// Samples now at axial strain `strain` (-eps11): call every `interval` steps, at the start
  /// of loading and once more at its end.
  void update(double strain);
  /// Writes /tracks: the `count` longest tracks, longest first (nothing when off).
  void write(const io::Group& root) const;
  /// Writes every track held (kept and still followed) and the pairs touching at the last
  /// sample under root/tracks: what read_checkpoint needs to continue bit for bit.
  void write_checkpoint(const io::Group& root) const;
  /// Restores what write_checkpoint wrote (nothing to read when off).
  void read_checkpoint(const io::Group& root);
  [[nodiscard]] bool enabled() const { return count_ > 0; }
  [[nodiscard]] std::int64_t interval() const { return interval_; }
  /// Tracks held now: kept (broken) plus followed (touching).
  [[nodiscard]] std::size_t size() const { return kept_.size() + followed_.size(); }

  /// One sample of a followed contact. Index 0 is the first particle (smaller id), 1 the second.
  struct Sample {
    std::int64_t step = 0;                         ///< step of the sample
    double strain = 0;                             ///< -eps11
    geom::Vec3 contact_point;                      ///< world, beside the unwrapped first centre, m
    std::array<geom::Vec3, 2> body_point;          ///< contact point - centre, each particle's body frame, m
    geom::Vec3 normal;                             ///< unit normal, first to second
    double overlap = 0;                            ///< delta, m
    double contact_radius = 0;                     ///< a = sqrt(R* delta), m
    double normal_force = 0;                       ///< N
    geom::Vec3 tangential_force;                   ///< elastic tangential force on the second, N
    bool sliding = false;                          ///< at the Coulomb limit
    std::array<geom::Vec3, 2> position;            ///< centres, unwrapped (second = first + branch), m
    std::array<geom::Quat, 2> orientation;         ///< body to world
    std::array<geom::Vec3, 2> displacement;        ///< centre increments since the previous sample, m
    std::array<geom::Vec3, 2> rotation;            ///< rotation vectors of the increments q q_prev^-1, rad
  };
  /// One contact's life.
  struct Track {
    std::int64_t first_id = 0, second_id = 0;  ///< particle ids, first < second
    std::array<double, 2> radius{};            ///< particle radii, m
    std::int64_t created_step = 0;             ///< first sample that found it touching
    double created_strain = 0;                 ///< -eps11 then
    std::int64_t ended_step = 0;               ///< first sample that found it apart (censored: the last sample)
    double ended_strain = 0;                   ///< -eps11 then
    bool censored = false;                     ///< still touching (followed)
    std::vector<Sample> samples;
    [[nodiscard]] double elapsed() const { return ended_strain - created_strain; }
  };

 private:
  using Pair = std::pair<std::int64_t, std::int64_t>;
  void retire(Track track);
  [[nodiscard]] std::vector<const Track*> ranked() const;

  const dem::System& system_;
  std::array<double, 2> window_;
  std::int64_t count_;
  std::int64_t interval_;
  std::vector<Track> kept_;             ///< broken tracks, longest first, at most count_
  std::map<Pair, Track> followed_;      ///< touching tracks by pair
  std::vector<Pair> touching_;          ///< pairs touching at the last sample (while the window is ahead or open)
  bool has_touching_ = false;           ///< touching_ was taken (creations need a previous sample)
};

}  // namespace graintrace::stages
