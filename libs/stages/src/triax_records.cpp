#include "graintrace/stages/triax_records.hpp"

#include <graintrace/core/error.hpp>

#include <algorithm>
#include <cmath>

namespace graintrace::stages {

geom::Vec3 log_strain(const geom::PeriodicCell& cell, const geom::Mat3& reference_lattice) {
  const geom::Mat3& h = cell.lattice();
  return {std::log(h(0, 0) / reference_lattice(0, 0)), std::log(h(1, 1) / reference_lattice(1, 1)),
          std::log(h(2, 2) / reference_lattice(2, 2))};
}

// ---- Series -----------------------------------------------------------------------------

void Series::add(const dem::Diagnostics& d, const geom::Vec3& strain, double servo_work) {
  // A row never holds NaN or infinity: the run stops here, naming the quantity and the step.
  struct Quantity {
    const char* name;
    double value;
    bool booked_by_every_engine;
  };
  const Quantity quantities[] = {
      {"axial strain", strain[0], true}, {"lateral strain", strain[1], true}, {"mean stress p", d.pressure, true},
      {"deviator stress q", d.deviator_stress, true}, {"void ratio", d.void_ratio, true},
      {"kinetic energy", d.translational_kinetic_energy + d.rotational_kinetic_energy, true},
      {"elastic energy", d.normal_elastic_energy + d.tangential_elastic_energy, false},
      {"boundary work", d.boundary_work, true}, {"friction work", d.friction_work, false},
      {"unbalanced force ratio", d.unbalanced_force_ratio, false}, {"inertial number", d.inertial_number, true},
      {"time", d.time, true}};
  for (const auto& [name, value, everywhere] : quantities)
    if (!std::isfinite(value) && (complete_ || everywhere))
      throw numerical_failure("step " + std::to_string(d.step) + ": " + name + " is " +
                              (std::isnan(value) ? "NaN" : "infinite") + " (the run has blown up; nothing was written)");
  if (!d.stress.allFinite())
    throw numerical_failure("step " + std::to_string(d.step) + ": the stress tensor is not finite (the run has blown up)");
  step_.push_back(d.step);
  time_.push_back(d.time);
  strain_.insert(strain_.end(), {strain[0], strain[1], strain[2]});
  const auto& s = d.stress;
  stress_.insert(stress_.end(), {s(0, 0), s(1, 1), s(2, 2), s(0, 1), s(0, 2), s(1, 2)});
  pressure_.push_back(d.pressure);
  deviator_.push_back(d.deviator_stress);
  void_ratio_.push_back(d.void_ratio);
  coordination_.push_back(d.coordination);
  coordination_nr_.push_back(d.coordination_no_rattlers);
  contact_count_.push_back(d.contact_count);
  kinetic_.insert(kinetic_.end(), {d.translational_kinetic_energy, d.rotational_kinetic_energy});
  elastic_.push_back(d.normal_elastic_energy + d.tangential_elastic_energy);
  boundary_work_.push_back(d.boundary_work);
  friction_work_.push_back(d.friction_work);
  damping_work_.push_back(d.damping_work);
  rescale_work_.push_back(d.rescale_work);
  energy_error_.push_back(d.energy_balance_error);
  unbalanced_.push_back(d.unbalanced_force_ratio);
  inertial_.push_back(d.inertial_number);
  sliding_.push_back(d.sliding_fraction);
  servo_work_.push_back(servo_work);
}

namespace {
struct Column {
  const char* name;
  hsize_t width;
  const char* unit;
};
}  // namespace

void Series::write(const io::Group& root) const {
  const io::Group g = root.create_group("series");
  g.set_attribute("interval", interval_);
  const hsize_t t = step_.size();
  g.write("step", step_, {t}, "");
  g.write("contact_count", contact_count_, {t}, "");
  const std::pair<Column, const std::vector<double>*> columns[] = {
      {{"time", 1, "s"}, &time_},
      {{"strain", 3, "1"}, &strain_},
      {{"stress", 6, "Pa"}, &stress_},
      {{"pressure", 1, "Pa"}, &pressure_},
      {{"deviator_stress", 1, "Pa"}, &deviator_},
      {{"void_ratio", 1, "1"}, &void_ratio_},
      {{"coordination", 1, "1"}, &coordination_},
      {{"coordination_no_rattlers", 1, "1"}, &coordination_nr_},
      {{"kinetic_energy", 2, "J"}, &kinetic_},
      {{"elastic_energy", 1, "J"}, &elastic_},
      {{"boundary_work", 1, "J"}, &boundary_work_},
      {{"friction_work", 1, "J"}, &friction_work_},
      {{"damping_work", 1, "J"}, &damping_work_},
      {{"rescale_work", 1, "J"}, &rescale_work_},
      {{"energy_balance_error", 1, "J"}, &energy_error_},
      {{"unbalanced_force_ratio", 1, "1"}, &unbalanced_},
      {{"inertial_number", 1, "1"}, &inertial_},
      {{"sliding_fraction", 1, "1"}, &sliding_},
      {{"servo_work", 1, "J"}, &servo_work_},
  };
  for (const auto& [column, data] : columns)
    g.write(column.name, *data, column.width == 1 ? io::Shape{t} : io::Shape{t, column.width}, column.unit);
}

void Series::read(const io::Group& root) {
  const io::Group g = root.open_group("series");
  interval_ = g.integer_attribute("interval");
  step_ = g.read<std::int64_t>("step");
  contact_count_ = g.read<std::int64_t>("contact_count");
  std::pair<const char*, std::vector<double>*> columns[] = {
      {"time", &time_}, {"strain", &strain_}, {"stress", &stress_}, {"pressure", &pressure_},
      {"deviator_stress", &deviator_}, {"void_ratio", &void_ratio_}, {"coordination", &coordination_},
      {"coordination_no_rattlers", &coordination_nr_}, {"kinetic_energy", &kinetic_}, {"elastic_energy", &elastic_},
      {"boundary_work", &boundary_work_}, {"friction_work", &friction_work_}, {"damping_work", &damping_work_},
      {"rescale_work", &rescale_work_}, {"energy_balance_error", &energy_error_}, {"unbalanced_force_ratio", &unbalanced_},
      {"inertial_number", &inertial_}, {"sliding_fraction", &sliding_}, {"servo_work", &servo_work_}};
  for (auto& [name, data] : columns) *data = g.read<double>(name);
}

// ---- Journal ----------------------------------------------------------------------------

Journal::Journal(const dem::System& system, const geom::Mat3& reference_lattice, double strong_force_ratio,
                 std::int64_t strong_check_interval)
    : system_(system),
      reference_lattice_(reference_lattice),
      check_interval_(strong_check_interval),
      strong_force_ratio_(strong_force_ratio),
      by_pair_(!system.shapes.spheres_only()) {
  if (check_interval_ < 0) throw bad_input("key 'strong_check_interval': must not be negative");
  for (const auto id : system.particles.id) contacts_of_[id] = 0;
  const auto records = dem::contact_records(system);
  double mean = 0;
  for (const auto& r : records) mean += r.normal_force;
  mean = records.empty() ? 0.0 : mean / static_cast<double>(records.size());
  const std::map<Key, double> totals = by_pair_ ? pair_totals() : std::map<Key, double>{};
  double pair_mean = 0;
  for (const auto& [pair, total] : totals) pair_mean += total / static_cast<double>(totals.size());
  initial_pair_threshold_ = strong_force_ratio * pair_mean;
  for (const auto& r : records) {
    const Key key{r.first_id, r.second_id, r.first_sub, r.second_sub};
    ++contacts_of_[r.first_id];
    ++contacts_of_[r.second_id];
    initial_id_.insert(initial_id_.end(), {r.first_id, r.second_id});
    initial_sub_.insert(initial_sub_.end(), {r.first_sub, r.second_sub});
    initial_force_.push_back(r.normal_force);
    if (by_pair_) {
      ++pair_contacts_[pair_of(key)];
      const double total = totals.at(pair_of(key));
      initial_strong_.push_back(total > initial_pair_threshold_ ? 1 : 0);
      if (initial_strong_.back() && check_interval_ > 0)
        strength_[pair_of(key)] = {true, true, total, initial_pair_threshold_};
      continue;
    }
    initial_strong_.push_back(r.normal_force > strong_force_ratio * mean ? 1 : 0);
    if (initial_strong_.back() && check_interval_ > 0) strength_[key] = {true, true, r.normal_force, strong_force_ratio * mean};
  }
}

std::map<Journal::Key, double> Journal::pair_totals() const {
  const dem::ContactStore& c = system_.contacts;
  const dem::MemberLayout layout = dem::member_layout(system_);
  const auto& id = system_.particles.id;
  std::map<Key, double> totals;
  for (std::size_t pr = 0; pr < c.size(); ++pr) {
    if (!c.touching(pr)) continue;
    std::int64_t a = id[static_cast<std::size_t>(layout.body[static_cast<std::size_t>(c.first[pr])])];
    std::int64_t b = id[static_cast<std::size_t>(layout.body[static_cast<std::size_t>(c.second[pr])])];
    if (a > b) std::swap(a, b);
    totals[{a, b, -1, -1}] += c.normal_force[pr];
  }
  return totals;
}

void Journal::append(std::int64_t step, double strain, std::uint8_t kind, const Key& key, double force,
                     double threshold) {
  const auto& [a, b, sa, sb] = key;
  step_.push_back(step);
  strain_.push_back(strain);
  kind_.push_back(kind);
  particle_id_.insert(particle_id_.end(), {a, b});
  sub_sphere_.insert(sub_sphere_.end(), {sa, sb});
  normal_force_.push_back(force);
  mean_normal_force_.push_back(threshold);
  contact_count_.insert(contact_count_.end(), {contacts_of_[a], contacts_of_[b]});
}

void Journal::on_events(std::span<const dem::ContactEvent> events, double strong_threshold) {
  record(events, log_strain(system_.cell, reference_lattice_)[0], strong_threshold);
}

void Journal::record(std::span<const dem::ContactEvent> events, double strain, double strong_threshold) {
  for (const auto& e : events) {
    const bool swap = e.first_id > e.second_id;
    const std::int64_t a = swap ? e.second_id : e.first_id, b = swap ? e.first_id : e.second_id;
    const Key key{a, b, swap ? e.second_sub : e.first_sub, swap ? e.first_sub : e.second_sub};
    switch (e.kind) {
      case dem::ContactEventKind::created:
        ++contacts_of_[a];
        ++contacts_of_[b];
        if (by_pair_) ++pair_contacts_[pair_of(key)];
        append(e.step, strain, 0, key, e.normal_force, strong_threshold);
        break;
      case dem::ContactEventKind::broken: {
        --contacts_of_[a];
        --contacts_of_[b];
        if (by_pair_) {
          // The pair stays neighbours (and keeps its strong state) while one contact touches.
          const Key pair = pair_of(key);
          if (--pair_contacts_[pair] == 0) {
            pair_contacts_.erase(pair);
            const auto it = strength_.find(pair);
            if (it != strength_.end()) {
              append(e.step, strain, 3, pair, 0.0, it->second.threshold);
              strength_.erase(it);
            }
          }
          append(e.step, strain, 1, key, e.normal_force, strong_threshold);
          break;
        }
        const auto it = strength_.find(key);
        if (it != strength_.end() && it->second.recorded) append(e.step, strain, 3, key, e.normal_force, strong_threshold);
        if (it != strength_.end()) strength_.erase(it);
        append(e.step, strain, 1, key, e.normal_force, strong_threshold);
        break;
      }
      case dem::ContactEventKind::became_strong:
      case dem::ContactEventKind::became_weak: {
        if (by_pair_) break;  // clusters: the pair's state, judged at check()
        const bool strong = e.kind == dem::ContactEventKind::became_strong;
        if (check_interval_ == 1) {
          // Written at once, but only when it changes the state the journal holds: the kernel's
          // flags start without the strong state of /journal/initial/strong (a contact strong
          // at the start crosses "to strong" at the first step), which was written twice.
          const auto it = strength_.find(key);
          if (strong == (it != strength_.end() && it->second.recorded)) break;
          append(e.step, strain, strong ? 2 : 3, key, e.normal_force, strong_threshold);
          if (strong)
            strength_[key] = {true, true, e.normal_force, strong_threshold};
          else
            strength_.erase(it);
          break;
        }
        auto [it, inserted] = strength_.try_emplace(key);
        if (inserted) it->second.recorded = !strong;  // it was recorded in the other state
        it->second = {strong, it->second.recorded, e.normal_force, strong_threshold};
        break;
      }
    }
  }
}

void Journal::check() {
  if (by_pair_) {
    if (check_interval_ == 0) return;
    const double strain = log_strain(system_.cell, reference_lattice_)[0];
    const std::map<Key, double> totals = pair_totals();
    double mean = 0;
    for (const auto& [pair, total] : totals) mean += total / static_cast<double>(totals.size());
    const double threshold = strong_force_ratio_ * mean;
    for (const auto& [pair, total] : totals) {
      const auto it = strength_.find(pair);
      const bool strong = total > threshold, recorded = it != strength_.end();
      if (strong == recorded) continue;
      append(system_.step, strain, strong ? 2 : 3, pair, total, threshold);
      if (strong)
        strength_[pair] = {true, true, total, threshold};
      else
        strength_.erase(it);
    }
    return;
  }
  if (check_interval_ <= 1) return;
  const double strain = log_strain(system_.cell, reference_lattice_)[0];
  for (auto it = strength_.begin(); it != strength_.end();) {
    Strength& s = it->second;
    if (s.now != s.recorded) {
      append(system_.step, strain, s.now ? 2 : 3, it->first, s.force, s.threshold);
      s.recorded = s.now;
    }
    it = s.now ? std::next(it) : strength_.erase(it);  // weak and written weak: nothing left to track
  }
}

void Journal::write(const io::Group& root) const {
  const io::Group g = root.create_group("journal");
  g.set_attribute("strong_check_interval", check_interval_);
  const hsize_t e = step_.size();
  g.write("step", step_, {e}, "");
  g.write("strain", strain_, {e}, "1");
  g.write("kind", kind_, {e}, "");
  g.write("particle_id", particle_id_, {e, 2}, "");
  g.write("sub_sphere", sub_sphere_, {e, 2}, "");
  g.write("normal_force", normal_force_, {e}, "N");
  g.write("mean_normal_force", mean_normal_force_, {e}, "N");
  g.write("contact_count", contact_count_, {e, 2}, "");
  const io::Group initial = g.create_group("initial");
  const hsize_t i = initial_force_.size();
  initial.write("particle_id", initial_id_, {i, 2}, "");
  initial.write("sub_sphere", initial_sub_, {i, 2}, "");
  initial.write("normal_force", initial_force_, {i}, "N");
  initial.write("strong", initial_strong_, {i}, "");
}

void Journal::read(const io::Group& root) {
  const io::Group g = root.open_group("journal");
  check_interval_ = g.integer_attribute("strong_check_interval");
  step_ = g.read<std::int64_t>("step");
  strain_ = g.read<double>("strain");
  kind_ = g.read<std::uint8_t>("kind");
  particle_id_ = g.read<std::int64_t>("particle_id");
  sub_sphere_ = g.read<std::int32_t>("sub_sphere");
  normal_force_ = g.read<double>("normal_force");
  mean_normal_force_ = g.read<double>("mean_normal_force");
  contact_count_ = g.read<std::int32_t>("contact_count");
  initial_id_ = g.read<std::int64_t>("initial/particle_id");
  initial_sub_ = g.read<std::int32_t>("initial/sub_sphere");
  initial_force_ = g.read<double>("initial/normal_force");
  initial_strong_ = g.read<std::uint8_t>("initial/strong");
  // Counts now: the initial contacts plus every creation minus every extinction.
  for (auto& [id, count] : contacts_of_) count = 0;
  for (const auto id : initial_id_) ++contacts_of_[id];
  strength_.clear();
  pair_contacts_.clear();
  for (std::size_t k = 0; k < initial_strong_.size(); ++k) {
    const Key key{initial_id_[2 * k], initial_id_[2 * k + 1], initial_sub_[2 * k], initial_sub_[2 * k + 1]};
    if (by_pair_) ++pair_contacts_[pair_of(key)];
    // A pair's threshold is written with its weak crossing when its last contact parts; a
    // sphere contact's breaking takes the step's threshold instead.
    if (initial_strong_[k] && check_interval_ > 0)
      strength_[by_pair_ ? pair_of(key) : key] = {true, true, initial_force_[k], by_pair_ ? initial_pair_threshold_ : 0.0};
  }
  for (std::size_t k = 0; k < kind_.size(); ++k) {
    const Key key{particle_id_[2 * k], particle_id_[2 * k + 1], sub_sphere_[2 * k], sub_sphere_[2 * k + 1]};
    const int delta = kind_[k] == 0 ? 1 : kind_[k] == 1 ? -1 : 0;
    contacts_of_[std::get<0>(key)] += delta;
    contacts_of_[std::get<1>(key)] += delta;
    if (by_pair_ && delta != 0 && (pair_contacts_[pair_of(key)] += delta) == 0) pair_contacts_.erase(pair_of(key));
    if (kind_[k] == 2) strength_[key] = {true, true, normal_force_[k], mean_normal_force_[k]};
    if ((kind_[k] == 1 && !by_pair_) || kind_[k] == 3) strength_.erase(key);
  }
}

// ---- ArrayGroup and Snapshots -------------------------------------------------------------

void ArrayGroup::add(const std::string& name, std::vector<double> data, io::Shape shape, const std::string& unit) {
  arrays.push_back({name, {io::Dtype::float64, std::move(shape), unit, std::move(data), {}}});
}
void ArrayGroup::add(const std::string& name, io::Dtype dtype, std::vector<std::int64_t> data, io::Shape shape,
                     const std::string& unit) {
  arrays.push_back({name, {dtype, std::move(shape), unit, {}, std::move(data)}});
}

void ArrayGroup::write(const io::Group& group) const {
  for (const auto& [name, value] : real_attributes) group.set_attribute(name, value);
  for (const auto& [name, value] : integer_attributes) group.set_attribute(name, value);
  for (const auto& [name, a] : arrays) {
    switch (a.dtype) {
      case io::Dtype::float64: group.write(name, a.reals, a.shape, a.unit); break;
      case io::Dtype::int64: group.write(name, a.integers, a.shape, a.unit); break;
      case io::Dtype::int32:
        group.write(name, std::vector<std::int32_t>(a.integers.begin(), a.integers.end()), a.shape, a.unit);
        break;
      case io::Dtype::uint8:
        group.write(name, std::vector<std::uint8_t>(a.integers.begin(), a.integers.end()), a.shape, a.unit);
        break;
      case io::Dtype::string: throw std::logic_error("ArrayGroup holds no strings");
    }
  }
}

ArrayGroup ArrayGroup::read(const io::Group& group) {
  ArrayGroup out;
  for (const auto& name : group.children()) {
    if (!group.is_dataset(name)) continue;
    Array a;
    a.dtype = group.dataset_dtype(name);
    a.unit = group.dataset_unit(name);
    if (a.dtype == io::Dtype::float64)
      a.reals = group.read<double>(name, &a.shape);
    else
      a.integers = group.read<std::int64_t>(name, &a.shape);
    out.arrays.emplace_back(name, std::move(a));
  }
  for (const char* name : {"strain", "time"}) out.real_attributes.emplace_back(name, group.real_attribute(name));
  out.integer_attributes.emplace_back("step", group.integer_attribute("step"));
  return out;
}

void Snapshots::take(const std::string& name, const dem::System& system, double strain) {
  const FileView view = file_view(system);
  const io::ParticleData& p = view.particles;
  const hsize_t n = p.size(), c = view.contacts.size();
  ArrayGroup g;
  g.real_attributes = {{"strain", strain}, {"time", system.time}};
  g.integer_attributes = {{"step", system.step}};
  g.add("edges", row_major(system.cell.lattice().transpose()), {3, 3}, "m");
  g.add("velocity_gradient", row_major(system.cell.velocity_gradient()), {3, 3}, "s-1");
  g.add("id", io::Dtype::int64, p.id, {n}, "");
  g.add("radius", p.radius, {n}, "m");
  g.add("position", p.position, {n, 3}, "m");
  g.add("orientation", p.orientation, {n, 4}, "1");
  g.add("velocity", p.velocity, {n, 3}, "m s-1");
  g.add("angular_velocity", p.angular_velocity, {n, 3}, "rad s-1");
  std::unordered_map<std::int64_t, std::size_t> row_of;
  for (std::size_t k = 0; k < n; ++k) row_of[p.id[k]] = k;
  std::vector<std::int64_t> ids, subs, images, sliding;
  std::vector<double> normal, point, normal_force, tangential_force, tangential_displacement;
  for (const auto& r : view.contacts) {
    ids.insert(ids.end(), {r.first_id, r.second_id});
    subs.insert(subs.end(), {r.first_sub, r.second_sub});
    images.insert(images.end(), {r.image[0], r.image[1], r.image[2]});
    const std::size_t a = row_of.at(r.first_id);
    // Contact point: on the line of the members' centres, at the first member's radius less half
    // the overlap (a sphere's member is the sphere itself).
    const geom::SubSphere& member = system.shapes.body(p.species[a]).members.at(static_cast<std::size_t>(r.first_sub));
    const geom::Quat q(p.orientation[4 * a], p.orientation[4 * a + 1], p.orientation[4 * a + 2], p.orientation[4 * a + 3]);
    const geom::Vec3 member_centre =
        geom::Vec3(p.position[3 * a], p.position[3 * a + 1], p.position[3 * a + 2]) + q * (member.centre * p.radius[a]);
    const double reach = member.radius * p.radius[a] - 0.5 * r.overlap;
    for (int k = 0; k < 3; ++k) {
      normal.push_back(r.normal[k]);
      point.push_back(member_centre[k] + reach * r.normal[k]);
      tangential_force.push_back(r.tangential_force[k]);
      tangential_displacement.push_back(r.tangential_displacement[k]);
    }
    normal_force.push_back(r.normal_force);
    sliding.push_back(r.sliding ? 1 : 0);
  }
  g.add("contact_particle_id", io::Dtype::int64, ids, {c, 2}, "");
  g.add("contact_sub_sphere", io::Dtype::int32, subs, {c, 2}, "");
  g.add("contact_image", io::Dtype::int32, images, {c, 3}, "");
  g.add("contact_normal", normal, {c, 3}, "1");
  g.add("contact_point", point, {c, 3}, "m");
  g.add("contact_normal_force", normal_force, {c}, "N");
  g.add("contact_tangential_force", tangential_force, {c, 3}, "N");
  g.add("contact_tangential_displacement", tangential_displacement, {c, 3}, "m");
  g.add("contact_sliding", io::Dtype::uint8, sliding, {c}, "");
  taken_.emplace_back(name, std::move(g));
}

void Snapshots::write(const io::Group& root) const {
  const io::Group g = root.create_group("snapshots");
  g.set_attribute("count", static_cast<std::int64_t>(taken_.size()));
  for (const auto& [name, arrays] : taken_) arrays.write(g.create_group(name));
}

void Snapshots::read(const io::Group& root) {
  taken_.clear();
  const io::Group g = root.open_group("snapshots");
  for (const auto& name : g.children()) taken_.emplace_back(name, ArrayGroup::read(g.open_group(name)));
}

}  // namespace graintrace::stages
