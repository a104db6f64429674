// gt-kinematics's work (kinematics_stage.hpp).
#include "graintrace/analysis_io/kinematics_stage.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numbers>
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

// Reads dataset `name` of track group g and checks its element count (S × per_sample).
std::vector<double> track_reals(const io::Group& g, const std::string& name, std::size_t samples, std::size_t per_sample) {
  auto v = g.read<double>(name);
  if (v.size() != samples * per_sample)
    throw bad_input(g.file() + ": dataset " + g.child_path(name) + " has " + std::to_string(v.size()) +
                    " elements, expected " + std::to_string(samples * per_sample) + " (S = " + std::to_string(samples) + ")");
  return v;
}

Vec3 vec_at(const std::vector<double>& v, std::size_t k) { return {v[3 * k], v[3 * k + 1], v[3 * k + 2]}; }

TrackKinematics analyse_track(const io::Group& g, const std::string& name, analysis::RollingConvention rolling) {
  TrackKinematics t;
  t.name = name;
  const auto ids = g.real_list_attribute("particle_id");
  const auto radius = g.real_list_attribute("radius");
  if (ids.size() != 2 || radius.size() != 2)
    throw bad_input(g.file() + ": " + g.path() + ": attributes particle_id and radius must hold 2 values");
  t.particle_id = {static_cast<std::int64_t>(ids[0]), static_cast<std::int64_t>(ids[1])};
  t.radius = {radius[0], radius[1]};
  t.created_strain = g.real_attribute("created_strain");
  t.ended_strain = g.real_attribute("ended_strain");
  t.censored = g.integer_attribute("censored") != 0;
  t.strain = g.read<double>("strain");
  const std::size_t n = t.strain.size();
  const auto body = track_reals(g, "body_point", n, 6);
  const auto normal = track_reals(g, "normal", n, 3);
  const auto orientation = track_reals(g, "orientation", n, 8);
  const auto du = track_reals(g, "displacement_increment", n, 6);
  const auto dtheta = track_reals(g, "rotation_increment", n, 6);
  t.contact_radius = track_reals(g, "contact_radius", n, 1);
  const auto sliding = g.read<std::uint8_t>("sliding");
  if (sliding.size() != n) throw bad_input(g.file() + ": dataset " + g.child_path("sliding") + " is not of length S");
  auto world_r = [&](std::size_t s, std::size_t k) {  // contact point − centre, world frame
    const std::size_t o = 8 * s + 4 * k;
    const Eigen::Quaterniond q(orientation[o], orientation[o + 1], orientation[o + 2], orientation[o + 3]);
    return Vec3(q.normalized() * vec_at(body, 2 * s + k));
  };
  constexpr double deg = 180.0 / std::numbers::pi;
  Vec3 trend = Vec3::Zero();
  for (std::size_t s = 0; s < n; ++s) {
    t.elapsed_strain.push_back(t.strain[s] - t.strain[0]);
    std::array<Vec3, 2> d;
    std::array<double, 2> lat{}, lon{}, len{};
    for (std::size_t k = 0; k < 2; ++k) {
      const Vec3 b = vec_at(body, 2 * s + k);
      d[k] = b.norm() > 0 ? Vec3(b.normalized()) : Vec3::Zero();
      lat[k] = std::asin(std::clamp(d[k].z(), -1.0, 1.0)) * deg;
      lon[k] = std::atan2(d[k].y(), d[k].x()) * deg;
      len[k] = s == 0 ? 0.0 : t.path_length[s - 1][k] + (b - vec_at(body, 2 * (s - 1) + k)).norm();
    }
    t.direction.push_back(d);
    t.latitude_deg.push_back(lat);
    t.longitude_deg.push_back(lon);
    t.path_length.push_back(len);
    t.sliding.push_back(s == 0 ? 0 : (sliding[s] != 0 ? 1 : 0));
    if (s == 0) {
      t.du_rigid.push_back(Vec3::Zero());
      t.du_slip.push_back(Vec3::Zero());
      t.du_roll.push_back(Vec3::Zero());
      continue;
    }
    // Mid-segment geometry, increments as stored (changes since sample s − 1).
    const Vec3 r_p = 0.5 * (world_r(s - 1, 0) + world_r(s, 0));
    const Vec3 r_q = 0.5 * (world_r(s - 1, 1) + world_r(s, 1));
    Vec3 nm = vec_at(normal, s - 1) + vec_at(normal, s);
    nm = nm.norm() > 0 ? Vec3(nm.normalized()) : vec_at(normal, s);
    const Vec3 dtp = vec_at(dtheta, 2 * s), dtq = vec_at(dtheta, 2 * s + 1);
    const Vec3 rigid = analysis::du_rigid(analysis::du_centers(vec_at(du, 2 * s), vec_at(du, 2 * s + 1)), dtp, dtq, r_p, r_q);
    const Vec3 slip = analysis::tangential_part(rigid, nm);
    const Vec3 roll = analysis::du_roll(analysis::sphere_curvature(t.radius[0], nm), analysis::sphere_curvature(t.radius[1], nm),
                                        dtp, dtq, nm, rigid, rolling);
    t.du_rigid.push_back(rigid);
    t.du_slip.push_back(slip);
    t.du_roll.push_back(roll);
    trend += roll + 0.5 * slip;
  }
  if (trend.norm() > 0) t.mean_direction = trend.normalized();
  for (std::size_t s = 0; s < n; ++s) {
    t.roll_along.push_back(t.du_roll[s].dot(t.mean_direction));
    t.slip_along.push_back(t.du_slip[s].dot(t.mean_direction));
  }
  return t;
}

void write_track(const io::Group& tracks, const TrackKinematics& t) {
  const io::Group g = tracks.create_group(t.name);
  g.set_attribute("particle_id", std::vector<std::int64_t>{t.particle_id[0], t.particle_id[1]});
  g.set_attribute("radius", std::vector<double>{t.radius[0], t.radius[1]});
  g.set_attribute("created_strain", t.created_strain);
  g.set_attribute("ended_strain", t.ended_strain);
  g.set_attribute("censored", static_cast<std::int64_t>(t.censored ? 1 : 0));
  g.set_attribute("mean_direction", std::vector<double>{t.mean_direction.x(), t.mean_direction.y(), t.mean_direction.z()});
  const hsize_t n = t.strain.size();
  std::vector<double> dir, lat, lon, len, norm_len, rigid, slip, roll, roll_sum, slip_sum;
  double rs = 0, ss = 0;
  for (std::size_t s = 0; s < n; ++s) {
    for (std::size_t k = 0; k < 2; ++k) {
      dir.insert(dir.end(), {t.direction[s][k].x(), t.direction[s][k].y(), t.direction[s][k].z()});
      lat.push_back(t.latitude_deg[s][k]);
      lon.push_back(t.longitude_deg[s][k]);
      len.push_back(t.path_length[s][k]);
      norm_len.push_back(t.radius[k] > 0 ? t.path_length[s][k] / t.radius[k] : 0.0);
    }
    auto push = [](std::vector<double>& out, const Vec3& v) { out.insert(out.end(), {v.x(), v.y(), v.z()}); };
    push(rigid, t.du_rigid[s]);
    push(slip, t.du_slip[s]);
    push(roll, t.du_roll[s]);
    rs += t.roll_along[s];
    ss += t.slip_along[s];
    roll_sum.push_back(rs);
    slip_sum.push_back(ss);
  }
  g.write("strain", t.strain, {n}, "1");
  g.write("elapsed_strain", t.elapsed_strain, {n}, "1");
  g.write("direction", dir, {n, 2, 3}, "1");
  g.write("latitude", lat, {n, 2}, "deg");
  g.write("longitude", lon, {n, 2}, "deg");
  g.write("path_length", len, {n, 2}, "m");
  g.write("normalized_path_length", norm_len, {n, 2}, "1");
  g.write("contact_radius", t.contact_radius, {n}, "m");
  g.write("sliding", t.sliding, {n}, "");
  g.write("du_rigid", rigid, {n, 3}, "m");
  g.write("du_slip", slip, {n, 3}, "m");
  g.write("du_roll", roll, {n, 3}, "m");
  g.write("roll_along", t.roll_along, {n}, "m");
  g.write("slip_along", t.slip_along, {n}, "m");
  g.write("cumulative_roll_along", roll_sum, {n}, "m");
  g.write("cumulative_slip_along", slip_sum, {n}, "m");
}

}  // namespace

std::vector<TrackKinematics> analyse_tracks(const io::File& file, analysis::RollingConvention rolling) {
  std::vector<TrackKinematics> out;
  const io::Group root = file.root();
  if (!root.has("tracks")) return out;
  const io::Group tracks = root.open_group("tracks");
  std::vector<std::string> names;
  for (const auto& c : tracks.children())
    if (!tracks.is_dataset(c)) names.push_back(c);
  // Numeric names in numeric order (0, 1, ..., 10), others after them by name.
  auto numeric = [](const std::string& s) { return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }); };
  std::sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) {
    if (numeric(a) != numeric(b)) return numeric(a);
    if (numeric(a) && a.size() != b.size()) return a.size() < b.size();
    return a < b;
  });
  for (const auto& name : names) out.push_back(analyse_track(tracks.open_group(name), name, rolling));
  return out;
}

KinematicsResult analyse_triax_kinematics(const std::filesystem::path& triax_path,
                                          const KinematicsStageOptions& options) {
  const io::File file = io::open_checked(triax_path.string(), {"graintrace.triax"});
  require_record(file, "snapshots", "gt-kinematics");
  const MemberRadii members = MemberRadii::read(file);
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
    const PairSteps steps = pair_contact_steps(a, b, members, options.rolling);
    // A pair is classed by its midpoint strain, so a snapshot that lands a few 1e-9 past its
    // scheduled strain cannot move it across the limit; pairs inside the start-up transient
    // (the first increment from rest) are analysed alone but not pooled.
    const double midpoint = -0.5 * (pair.a.strain + pair.b.strain);
    PairKinematics pk{pair, MotionStatistics(options.statistics), steps.steps.size(), steps.unmatched,
                      midpoint < options.small_strain_limit, midpoint >= options.transient_strain};
    for (const auto& step : steps.steps) pk.statistics.add(analysis::contact_motion(step));
    if (pk.pooled) {
      (pk.small_strain ? result.small : result.large).merge(pk.statistics);
      ++(pk.small_strain ? result.small_pairs : result.large_pairs);
    }
    spdlog::info("pair {} (-eps11 = {:.4g}): {} contacts, {} in the zone", pair.key, 0.0 - pair.a.strain, pk.matched,
                 pk.statistics.accepted());
    result.pairs.push_back(std::move(pk));
  }
  result.tracks = analyse_tracks(file, options.rolling);
  for (const auto& t : result.tracks)
    spdlog::info("track {} ({} samples): unfolded path on p {:.4g} R over elapsed strain {:.4g}", t.name, t.strain.size(),
                 t.strain.empty() || t.radius[0] <= 0 ? 0.0 : t.path_length.back()[0] / t.radius[0],
                 t.elapsed_strain.empty() ? 0.0 : t.elapsed_strain.back());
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
    pairs.set_attribute("transient_strain", options.transient_strain);
    pairs.set_attribute("latitude_min", o.latitude_min_deg);
    pairs.set_attribute("latitude_max", o.latitude_max_deg);
    pairs.set_attribute("temperate_filter", static_cast<std::int64_t>(o.temperate_filter));
    pairs.set_attribute("rolling_convention",
                        std::string(options.rolling == analysis::RollingConvention::geometric ? "geometric" : "as_printed"));
    std::vector<std::string> key, name_a, name_b;
    std::vector<double> strain;
    std::vector<std::int64_t> step, matched, unmatched, accepted, outside, degenerate, scatter_pair;
    std::vector<std::uint8_t> small, pooled;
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
      pooled.push_back(p.pooled ? 1 : 0);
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
    pairs.write("pooled", pooled, {n}, "");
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
    if (!result.tracks.empty()) {
      const io::Group tracks = root.create_group("tracks");
      tracks.set_attribute("count", static_cast<std::int64_t>(result.tracks.size()));
      for (const auto& t : result.tracks) write_track(tracks, t);
    }
  });
}

}  // namespace graintrace::analysis_io
