#include "graintrace/stages/tracks.hpp"

#include <graintrace/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

namespace graintrace::stages {

namespace {

using Sample = Tracks::Sample;
using Track = Tracks::Track;

/// Rotation vector (axis x angle, rad) of a unit quaternion, taking the shorter way round.
geom::Vec3 rotation_vector(geom::Quat q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const geom::Vec3 v = q.vec();
  const double s = v.norm();
  if (s == 0) return geom::Vec3::Zero();
  return (2 * std::atan2(s, q.w()) / s) * v;
}

/// Ranking of tracks: longer elapsed strain first, then earlier creation, then ids.
bool longer(const Track& a, const Track& b) {
  if (a.elapsed() != b.elapsed()) return a.elapsed() > b.elapsed();
  if (a.created_step != b.created_step) return a.created_step < b.created_step;
  return std::make_pair(a.first_id, a.second_id) < std::make_pair(b.first_id, b.second_id);
}

/// The sample of contact `r` between rows `a` and `b` now; `previous` (or nullptr) is the
/// track's last sample, used to unwrap the first centre and for the increments.
Sample make_sample(const dem::System& system, const dem::ContactRecord& r, std::size_t a, std::size_t b,
                   const Sample* previous, double strain) {
  const dem::Particles& p = system.particles;
  Sample s;
  s.step = system.step;
  s.strain = strain;
  geom::Vec3 first = p.position[a];
  if (previous != nullptr) {
    // Positions are wrapped at neighbour rebuilds: add the lattice shift that puts the centre
    // back beside its last unwrapped place (centres move far less than a cell between samples).
    const geom::Vec3 shift = system.cell.inverse_lattice() * (previous->position[0] - first);
    first += system.cell.lattice() * geom::Vec3(shift.array().round().matrix());
  }
  s.position = {first, first + r.branch};
  s.orientation = {p.orientation[a], p.orientation[b]};
  s.normal = r.normal;
  s.overlap = r.overlap;
  const double reduced_radius = p.radius[a] * p.radius[b] / (p.radius[a] + p.radius[b]);
  s.contact_radius = std::sqrt(reduced_radius * std::max(r.overlap, 0.0));
  s.normal_force = r.normal_force;
  s.tangential_force = r.tangential_force;
  s.sliding = r.sliding;
  // Contact point on the line of centres, at each radius less half the overlap.
  const geom::Vec3 from_first = (p.radius[a] - 0.5 * r.overlap) * r.normal;
  const geom::Vec3 from_second = -(p.radius[b] - 0.5 * r.overlap) * r.normal;
  s.contact_point = first + from_first;
  s.body_point = {p.orientation[a].inverse() * from_first, p.orientation[b].inverse() * from_second};
  for (int k = 0; k < 2; ++k) {
    s.displacement[k] = previous != nullptr ? geom::Vec3(s.position[k] - previous->position[k]) : geom::Vec3::Zero();
    s.rotation[k] = previous != nullptr ? rotation_vector(s.orientation[k] * previous->orientation[k].inverse())
                                        : geom::Vec3::Zero();
  }
  return s;
}

void write_track(const io::Group& g, const Track& t) {
  g.set_attribute("particle_id", std::vector<std::int64_t>{t.first_id, t.second_id});
  g.set_attribute("radius", std::vector<double>{t.radius[0], t.radius[1]});
  g.set_attribute("created_step", t.created_step);
  g.set_attribute("created_strain", t.created_strain);
  g.set_attribute("ended_step", t.ended_step);
  g.set_attribute("ended_strain", t.ended_strain);
  g.set_attribute("censored", static_cast<std::int64_t>(t.censored ? 1 : 0));
  const hsize_t n = t.samples.size();
  std::vector<std::int64_t> step;
  std::vector<std::uint8_t> sliding;
  std::vector<double> strain, point, body_point, normal, overlap, contact_radius, normal_force, tangential_force,
      position, orientation, displacement, rotation;
  auto push = [](std::vector<double>& v, const geom::Vec3& x) { v.insert(v.end(), {x[0], x[1], x[2]}); };
  for (const Sample& s : t.samples) {
    step.push_back(s.step);
    strain.push_back(s.strain);
    push(point, s.contact_point);
    push(normal, s.normal);
    overlap.push_back(s.overlap);
    contact_radius.push_back(s.contact_radius);
    normal_force.push_back(s.normal_force);
    push(tangential_force, s.tangential_force);
    sliding.push_back(s.sliding ? 1 : 0);
    for (int k = 0; k < 2; ++k) {
      push(body_point, s.body_point[k]);
      push(position, s.position[k]);
      const geom::Quat& q = s.orientation[k];
      orientation.insert(orientation.end(), {q.w(), q.x(), q.y(), q.z()});
      push(displacement, s.displacement[k]);
      push(rotation, s.rotation[k]);
    }
  }
  g.write("step", step, {n}, "");
  g.write("strain", strain, {n}, "1");
  g.write("contact_point", point, {n, 3}, "m");
  g.write("body_point", body_point, {n, 2, 3}, "m");
  g.write("normal", normal, {n, 3}, "1");
  g.write("overlap", overlap, {n}, "m");
  g.write("contact_radius", contact_radius, {n}, "m");
  g.write("normal_force", normal_force, {n}, "N");
  g.write("tangential_force", tangential_force, {n, 3}, "N");
  g.write("sliding", sliding, {n}, "");
  g.write("position", position, {n, 2, 3}, "m");
  g.write("orientation", orientation, {n, 2, 4}, "1");
  g.write("displacement_increment", displacement, {n, 2, 3}, "m");
  g.write("rotation_increment", rotation, {n, 2, 3}, "rad");
}

Track read_track(const io::Group& g) {
  Track t;
  const auto ids = g.real_list_attribute("particle_id");
  const auto radius = g.real_list_attribute("radius");
  if (ids.size() != 2 || radius.size() != 2) throw bad_input(g.file() + ": " + g.path() + ": expected two particles");
  t.first_id = static_cast<std::int64_t>(ids[0]);
  t.second_id = static_cast<std::int64_t>(ids[1]);
  t.radius = {radius[0], radius[1]};
  t.created_step = g.integer_attribute("created_step");
  t.created_strain = g.real_attribute("created_strain");
  t.ended_step = g.integer_attribute("ended_step");
  t.ended_strain = g.real_attribute("ended_strain");
  t.censored = g.integer_attribute("censored") != 0;
  const auto step = g.read<std::int64_t>("step");
  const auto sliding = g.read<std::uint8_t>("sliding");
  const auto strain = g.read<double>("strain"), point = g.read<double>("contact_point"),
             body_point = g.read<double>("body_point"), normal = g.read<double>("normal"),
             overlap = g.read<double>("overlap"), contact_radius = g.read<double>("contact_radius"),
             normal_force = g.read<double>("normal_force"), tangential_force = g.read<double>("tangential_force"),
             position = g.read<double>("position"), orientation = g.read<double>("orientation"),
             displacement = g.read<double>("displacement_increment"), rotation = g.read<double>("rotation_increment");
  auto vec = [](const std::vector<double>& v, std::size_t at) { return geom::Vec3(v[at], v[at + 1], v[at + 2]); };
  for (std::size_t i = 0; i < step.size(); ++i) {
    Sample s;
    s.step = step[i];
    s.strain = strain[i];
    s.contact_point = vec(point, 3 * i);
    s.normal = vec(normal, 3 * i);
    s.overlap = overlap[i];
    s.contact_radius = contact_radius[i];
    s.normal_force = normal_force[i];
    s.tangential_force = vec(tangential_force, 3 * i);
    s.sliding = sliding[i] != 0;
    for (std::size_t k = 0; k < 2; ++k) {
      const std::size_t at = 3 * (2 * i + k), q = 4 * (2 * i + k);
      s.body_point[k] = vec(body_point, at);
      s.position[k] = vec(position, at);
      s.orientation[k] = geom::Quat(orientation[q], orientation[q + 1], orientation[q + 2], orientation[q + 3]);
      s.displacement[k] = vec(displacement, at);
      s.rotation[k] = vec(rotation, at);
    }
    t.samples.push_back(s);
  }
  return t;
}

}  // namespace

Tracks::Tracks(const dem::System& system, std::array<double, 2> window, std::int64_t count, std::int64_t interval)
    : system_(system), window_(window), count_(count), interval_(interval) {
  if (count_ < 0) throw bad_input("key 'track_count': must not be negative");
  if (interval_ <= 0) throw bad_input("key 'track_interval': must be positive");
  if (!(window_[0] >= 0 && window_[1] >= window_[0]))
    throw bad_input("key 'track_window': expected [begin, end] with 0 <= begin <= end");
}

void Tracks::update(double strain) {
  if (count_ == 0) return;
  const bool window_ahead = strain <= window_[1];  // creations may still come
  if (followed_.empty() && !window_ahead) {
    touching_.clear();
    has_touching_ = false;
    return;
  }
  const std::vector<dem::ContactRecord> records = dem::contact_records(system_);  // ordered by ids
  std::unordered_map<std::int64_t, std::size_t> row_of;
  const dem::Particles& p = system_.particles;
  row_of.reserve(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) row_of.emplace(p.id[k], k);
  auto find = [&](const Pair& pair) -> const dem::ContactRecord* {
    const auto it = std::lower_bound(records.begin(), records.end(), pair, [](const dem::ContactRecord& r, const Pair& x) {
      return std::make_pair(r.first_id, r.second_id) < x;
    });
    return it != records.end() && it->first_id == pair.first && it->second_id == pair.second ? &*it : nullptr;
  };

  for (auto it = followed_.begin(); it != followed_.end();) {
    Track& t = it->second;
    t.ended_step = system_.step;
    t.ended_strain = strain;
    if (const dem::ContactRecord* r = find(it->first)) {
      t.samples.push_back(make_sample(system_, *r, row_of.at(r->first_id), row_of.at(r->second_id), &t.samples.back(), strain));
      ++it;
    } else {
      t.censored = false;
      retire(std::move(t));
      it = followed_.erase(it);
    }
  }

  if (strain >= window_[0] && window_ahead && has_touching_) {
    std::size_t k = 0;  // both lists are ordered by pair
    for (const auto& r : records) {
      const Pair pair{r.first_id, r.second_id};
      while (k < touching_.size() && touching_[k] < pair) ++k;
      if (k < touching_.size() && touching_[k] == pair) continue;
      const std::size_t a = row_of.at(r.first_id), b = row_of.at(r.second_id);
      Track t;
      t.first_id = r.first_id;
      t.second_id = r.second_id;
      t.radius = {p.radius[a], p.radius[b]};
      t.created_step = t.ended_step = system_.step;
      t.created_strain = t.ended_strain = strain;
      t.censored = true;
      t.samples.push_back(make_sample(system_, r, a, b, nullptr, strain));
      followed_.emplace(pair, std::move(t));
    }
  }

  if (window_ahead) {
    touching_.clear();
    touching_.reserve(records.size());
    for (const auto& r : records) touching_.emplace_back(r.first_id, r.second_id);
    has_touching_ = true;
  } else {
    touching_.clear();
    has_touching_ = false;
  }
}

void Tracks::retire(Track track) {
  if (!kept_.empty() && static_cast<std::int64_t>(kept_.size()) >= count_ && !longer(track, kept_.back())) return;
  kept_.insert(std::upper_bound(kept_.begin(), kept_.end(), track, longer), std::move(track));
  if (static_cast<std::int64_t>(kept_.size()) > count_) kept_.pop_back();
}

std::vector<const Track*> Tracks::ranked() const {
  std::vector<const Track*> all;
  for (const auto& t : kept_) all.push_back(&t);
  for (const auto& [pair, t] : followed_) all.push_back(&t);
  std::sort(all.begin(), all.end(), [](const Track* a, const Track* b) { return longer(*a, *b); });
  if (static_cast<std::int64_t>(all.size()) > count_) all.resize(static_cast<std::size_t>(count_));
  return all;
}

void Tracks::write(const io::Group& root) const {
  if (!enabled()) return;
  const io::Group g = root.create_group("tracks");
  const auto tracks = ranked();
  g.set_attribute("count", static_cast<std::int64_t>(tracks.size()));
  g.set_attribute("track_count", count_);
  g.set_attribute("interval", interval_);
  g.set_attribute("window", std::vector<double>{window_[0], window_[1]});
  for (std::size_t k = 0; k < tracks.size(); ++k) write_track(g.create_group(std::to_string(k)), *tracks[k]);
}

void Tracks::write_checkpoint(const io::Group& root) const {
  if (!enabled()) return;
  const io::Group g = root.create_group("tracks");
  g.set_attribute("count", static_cast<std::int64_t>(size()));
  g.set_attribute("track_count", count_);
  g.set_attribute("interval", interval_);
  g.set_attribute("window", std::vector<double>{window_[0], window_[1]});
  g.set_attribute("has_touching", static_cast<std::int64_t>(has_touching_ ? 1 : 0));
  std::vector<std::int64_t> touching;
  touching.reserve(2 * touching_.size());
  for (const auto& [a, b] : touching_) touching.insert(touching.end(), {a, b});
  g.write("touching", touching, {touching_.size(), 2}, "");
  std::size_t k = 0;
  for (const auto& t : kept_) write_track(g.create_group(std::to_string(k++)), t);
  for (const auto& [pair, t] : followed_) write_track(g.create_group(std::to_string(k++)), t);
}

void Tracks::read_checkpoint(const io::Group& root) {
  if (!enabled()) return;
  const io::Group g = root.open_group("tracks");
  kept_.clear();
  followed_.clear();
  for (const auto& name : g.children()) {
    if (g.is_dataset(name)) continue;
    Track t = read_track(g.open_group(name));
    if (t.censored) followed_.emplace(Pair{t.first_id, t.second_id}, std::move(t));
    else kept_.push_back(std::move(t));
  }
  std::sort(kept_.begin(), kept_.end(), longer);
  has_touching_ = g.integer_attribute("has_touching") != 0;
  const auto touching = g.read<std::int64_t>("touching");
  touching_.clear();
  for (std::size_t k = 0; k + 1 < touching.size(); k += 2) touching_.emplace_back(touching[k], touching[k + 1]);
}

}  // namespace graintrace::stages
