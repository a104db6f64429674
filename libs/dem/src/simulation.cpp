// The simulation kernel (see simulation.hpp): velocity Verlet in the deforming periodic cell,
// the force loop templated on the contact model and on whether events are recorded, the
// deterministic gather, energy bookkeeping and blow-up detection. The neighbour search lives
// in neighbour.cpp.
#include <graintrace/contact/frictionless.hpp>
#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>
#include <graintrace/dem/diagnostics.hpp>
#include <graintrace/dem/rigid_body.hpp>
#include <graintrace/dem/simulation.hpp>
#include <graintrace/geom/vec3_ops.hpp>
#include "simulation_detail.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <type_traits>

namespace graintrace::dem {


Simulation::Simulation(System& system, SimulationOptions options) : sys_(system), options_(options) {
  model_index_ = contact::find_model(sys_.law.model);
  const contact::ModelInfo& model = contact::k_models[model_index_];
  if (sys_.contacts.history_width() != model.history_width) {
    if (sys_.contacts.size() != 0) {
      throw bad_input("simulation: the contact store holds history for another model than '" + sys_.law.model + "'");
    }
    sys_.contacts.set_history_layout(model.history);
  }
  clusters_ = !sys_.shapes.spheres_only();
  const Particles& p = sys_.particles;
  const std::size_t n = p.size();
  if (n == 0) throw bad_input("simulation: the system has no particles");
  if (p.species.size() != n || p.radius.size() != n || p.mass.size() != n || p.inertia.size() != n ||
      p.position.size() != n || p.velocity.size() != n || p.angular_velocity.size() != n ||
      p.orientation.size() != n || p.force.size() != n || p.torque.size() != n) {
    throw bad_input("simulation: particle arrays have different lengths (id has " + std::to_string(n) + ")");
  }
  for (std::size_t b = 0; b < n; ++b) {
    if (p.species[b] < 0 || p.species[b] >= sys_.shapes.size()) {
      throw bad_input("simulation: particle id " + std::to_string(p.id[b]) + " refers to shape " +
                      std::to_string(p.species[b]) + ", the shape table holds " + std::to_string(sys_.shapes.size()));
    }
    if (!(p.radius[b] > 0.0) || !(p.mass[b] > 0.0) || !(p.inertia[b] > 0.0)) {
      throw bad_input("simulation: particle id " + std::to_string(p.id[b]) +
                      " has a non-positive radius, mass or inertia");
    }
  }
  threads_ = options_.threads > 0 ? options_.threads : omp_get_max_threads();
  active_threads_ = threads_;
  if (options_.adapt_threads && threads_ > 1) governor_.emplace(threads_, options_.thread_governor);
#if GRAINTRACE_SIMD_SSE2
  width_ = options_.vector_kernel ? std::min(2, model.max_lanes) : 1;
#else
  width_ = 1;
#endif
  body_damping_ratio_ = sys_.law.value("body_damping_ratio");
  update_caches();
  double mean_radius = 0.0;
  for (double r : p.radius) mean_radius += r;
  mean_radius /= static_cast<double>(n);
  skin_ = options_.skin * mean_radius;
  if (!(skin_ > 0.0)) throw bad_input("simulation: skin must be positive");
  if (options_.time_step > 0.0) {
    set_time_step(options_.time_step, options_.force_time_step);
  } else {
    dt_ = options_.safety_factor * critical_time_step();
  }
}

Simulation::~Simulation() = default;

void Simulation::update_caches() {
  const Particles& p = sys_.particles;
  const std::size_t n = p.size();
  inverse_mass_.resize(n);
  inverse_inertia_.resize(n);
  max_radius_ = 0.0;
  min_radius_ = std::numeric_limits<double>::infinity();
  min_mass_ = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < n; ++b) {
    inverse_mass_[b] = 1.0 / p.mass[b];
    inverse_inertia_[b] = 1.0 / p.inertia[b];
    max_radius_ = std::max(max_radius_, p.radius[b]);
    min_radius_ = std::min(min_radius_, p.radius[b]);
    min_mass_ = std::min(min_mass_, p.mass[b]);
  }
  if (!clusters_) return;
  // Cluster scenes: the member spheres. The time step follows from the smallest member and the
  // smallest effective mass a contact can see, 1 / (1/m + a^2 / I_min) with a the body's outer
  // radius (the lever arm of a contact at its far surface), which is below m for clusters.
  members_ = member_layout(sys_);
  member_body_id_.resize(members_.size());
  for (std::size_t k = 0; k < members_.size(); ++k) member_body_id_[k] = p.id[static_cast<std::size_t>(members_.body[k])];
  principal_moments_.resize(n);
  isotropic_.resize(n);
  outer_radius_.resize(n);
  max_outer_radius_ = 0.0;
  max_radius_ = 0.0;
  min_radius_ = std::numeric_limits<double>::infinity();
  min_mass_ = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < n; ++b) {
    const geom::BodyShape& shape = sys_.shapes.body(p.species[b]);
    const double size = p.radius[b];
    const double unit_mass = shape.volume;
    // Principal moments scaled by this body's own mass (mass / (V r^3) is its density).
    principal_moments_[b] = shape.principal_moments * (p.mass[b] / unit_mass * size * size);
    isotropic_[b] = principal_moments_[b][0] == principal_moments_[b][2];
    if (isotropic_[b]) inverse_inertia_[b] = 1.0 / principal_moments_[b][0];
    outer_radius_[b] = shape.outer_radius * size;
    max_outer_radius_ = std::max(max_outer_radius_, outer_radius_[b]);
    const double lever = outer_radius_[b];
    min_mass_ = std::min(min_mass_, 1.0 / (1.0 / p.mass[b] + lever * lever / principal_moments_[b].minCoeff()));
  }
  for (double r : members_.radius) {
    max_radius_ = std::max(max_radius_, r);
    min_radius_ = std::min(min_radius_, r);
  }
  update_member_motion();
}

void Simulation::update_member_motion() {
  const Particles& p = sys_.particles;
  const std::size_t m = members_.size();
  member_arm_.resize(m);
  member_position_.resize(m);
  member_velocity_.resize(m);
  member_spin_.resize(m);
  const Mat3 l = sys_.cell.velocity_gradient();
  for (std::size_t b = 0; b < p.size(); ++b) {
    const Mat3 rotation = p.orientation[b].toRotationMatrix();
    for (auto k = static_cast<std::size_t>(members_.begin[b]); k < static_cast<std::size_t>(members_.begin[b + 1]); ++k) {
      using namespace geom;
      const Vec3 arm = mul3(rotation, members_.offset[k]);
      member_arm_[k] = arm;
      member_position_[k] = add3(p.position[b], arm);
      member_velocity_[k] = sub3(add3(p.velocity[b], cross3(p.angular_velocity[b], arm)), mul3(l, arm));
      member_spin_[k] = p.angular_velocity[b];
    }
  }
}

void Simulation::refresh_derived() {
  update_caches();
  update_pair_constants();
}

void Simulation::refresh_second_terms() {
  const ContactStore& s = sys_.contacts;
  second_slot_.resize(s.size());
  second_terms_.resize(s.size());
  for (std::size_t k = 0; k < s.second_pairs.size(); ++k) {
    const auto pr = static_cast<std::size_t>(s.second_pairs[k]);
    second_slot_[pr] = static_cast<std::int32_t>(k);
    second_terms_[k] = {s.force[pr], s.torque_second[pr], s.normal_stiffness[pr]};
  }
  second_terms_valid_ = true;
}

void Simulation::update_pair_constants() {
  const ContactStore& s = sys_.contacts;
  const Particles& p = sys_.particles;
  second_terms_valid_ = false;  // a new pair list or new rows
  pair_constants_.resize(s.size());
  for (std::size_t pr = 0; pr < s.size(); ++pr) {
    auto i = static_cast<std::size_t>(s.first[pr]);
    auto j = static_cast<std::size_t>(s.second[pr]);
    double ri = 0.0;
    double rj = 0.0;
    if (clusters_) {
      // Member radii; the bodies' masses.
      ri = members_.radius[i];
      rj = members_.radius[j];
      i = static_cast<std::size_t>(members_.body[i]);
      j = static_cast<std::size_t>(members_.body[j]);
    } else {
      ri = p.radius[i];
      rj = p.radius[j];
    }
    pair_constants_[pr] = {ri * rj / (ri + rj), p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]),
                           1.0 / std::min(ri, rj)};
  }
}

double Simulation::critical_time_step() const {
  double max_overlap = 0.0;
  for (double overlap : sys_.contacts.overlap) max_overlap = std::max(max_overlap, overlap);
  return contact::dispatch_model(model_index_, [&]<class Model>(Model) {
    return Model::critical_time_step(Model::prepare(sys_.law), min_radius_, min_mass_, sys_.density, max_overlap);
  });
}

void Simulation::set_time_step(double dt, bool force) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw bad_input("simulation: time step must be positive and finite");
  const double critical = critical_time_step();
  if (dt > critical && !force) {
    std::ostringstream msg;
    msg << "simulation: time step " << dt << " s exceeds the stable limit " << critical << " s of model '"
        << sys_.law.model << "' (set force_time_step: true to accept it)";
    throw bad_input(msg.str());
  }
  dt_ = dt;
}

Mat3 Simulation::contact_stress() const { return contact_sum_ / sys_.cell.volume(); }
Mat3 Simulation::kinetic_stress() const { return kinetic_sum_ / sys_.cell.volume(); }

template <class F>
void Simulation::dispatch_kernel(F&& f) {
  const bool frictionless = options_.lean && sys_.law.value("friction") == 0.0;
  if (frictionless && !frictionless_) std::fill(sys_.contacts.history.begin(), sys_.contacts.history.end(), 0.0);
  frictionless_ = frictionless;
  contact::dispatch_model(model_index_, [&]<class Model>(Model) {
    if (frictionless) {
      f(contact::Frictionless<Model>{});
    } else {
      f(Model{});
    }
  });
}

void Simulation::ensure_started() {
  if (started_) return;
  build_neighbours();
  const bool events = observer_ != nullptr;
  dispatch_kernel([&]<class Model>(Model) {
    if (events) {
      compute_forces<Model, true>(0.0);
    } else {
      compute_forces<Model, false>(0.0);
    }
  });
  gather_kick(0.0);
  if (!sys_.energy.started) {
    const contact::ElasticEnergy e = elastic_energy(sys_);
    sys_.energy.initial_energy = kinetic_energy_ + e.normal + e.tangential;
    sys_.energy.started = true;
  }
  if (events && !events_.empty()) {
    observer_->on_events(events_, event_threshold_);
  }
  started_ = true;
}

void Simulation::refresh() {
  started_ = false;
  update_caches();
  ensure_started();
}

void Simulation::rebuild() {
  started_ = false;
  ensure_started();
}

void Simulation::step(std::int64_t count) {
  ensure_started();
  const bool events = observer_ != nullptr;
  dispatch_kernel([&]<class Model>(Model) {
    if (events) {
      run<Model, true>(count);
    } else {
      run<Model, false>(count);
    }
  });
}

template <class Model, bool Events>
void Simulation::run(std::int64_t count) {
  for (std::int64_t k = 0; k < count; ++k) {
    if (governor_) active_threads_ = governor_->threads();
    const double step_start = omp_get_wtime();
    const std::int64_t rebuilds_before = rebuild_count_;
    double t0 = step_start;
    if (controller_ != nullptr) {
      const ControlInput input{sys_.cell, stress(), bulk_stiffness(), sys_.time, sys_.step, dt_};
      sys_.cell.set_velocity_gradient(controller_->velocity_gradient(input));
    }
    const Mat3 l = sys_.cell.velocity_gradient();
    const double power_before = -(l * contact_sum_).trace();
    kick_drift(dt_);
    double t1 = omp_get_wtime();
    timing_.integrate += t1 - t0;
    if (needs_rebuild()) {
      build_neighbours();
      t0 = omp_get_wtime();
      timing_.neighbour += t0 - t1;
      t1 = t0;
    }
    compute_forces<Model, Events>(dt_);
    t0 = omp_get_wtime();
    timing_.force += t0 - t1;
    gather_kick(0.5 * dt_);
    t1 = omp_get_wtime();
    timing_.gather += t1 - t0;

    const double power_after = -(l * contact_sum_).trace();
    EnergyLedger& e = sys_.energy;
    e.boundary_work += 0.5 * dt_ * (power_before + power_after);
    e.friction_work += step_friction_work_;
    e.damping_work += step_damping_work_;
    e.local_damping_work += step_local_damping_work_;
    e.body_damping_work += step_body_damping_work_;
    e.rescale_work += step_rescale_work_;
    ++sys_.step;
    sys_.time += dt_;
    check_health(options_.check_interval > 0 && sys_.step % options_.check_interval == 0);
    if constexpr (Events) {
      if (!events_.empty()) observer_->on_events(events_, event_threshold_);
    }
    if (governor_) governor_->record(omp_get_wtime() - step_start, rebuild_count_ == rebuilds_before);
  }
}

void Simulation::kick_drift(double dt) {
  if (clusters_) return kick_drift_clusters(dt);
  Particles& p = sys_.particles;
  const std::size_t n = p.size();
  const double half = 0.5 * dt;
  const Mat3 l = sys_.cell.velocity_gradient();
  sys_.cell.advance(dt);
  const Mat3 deformation = sys_.cell.lattice() * build_inverse_lattice_;
  const double alpha = options_.local_damping;
  const bool local = alpha > 0.0 || !options_.lean;
  const bool body_damping = body_damping_ratio_ > 0.0 || !options_.lean;
  const double* rate = body_damping_rate_.data();
  const std::size_t chunks = (n + detail::k_body_chunk - 1) / detail::k_body_chunk;
  body_chunks_.resize(chunks);

  Vec3* x = p.position.data();
  Vec3* v = p.velocity.data();
  Vec3* w = p.angular_velocity.data();
  Quat* q = p.orientation.data();
  const Vec3* f = p.force.data();
  const Vec3* t = p.torque.data();
  const Vec3* x0 = build_position_.data();
  const double* im = inverse_mass_.data();
  const double* ii = inverse_inertia_.data();

  const bool affine = !l.isZero(0.0);

#pragma omp parallel for schedule(static) num_threads(active_threads_) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    using namespace geom;
    detail::BodyChunk& acc = body_chunks_[c];
    acc.local_work = 0.0;
    acc.body_work = 0.0;
    acc.max_drift2 = 0.0;
    const std::size_t end = std::min(n, (c + 1) * detail::k_body_chunk);
    for (std::size_t b = c * detail::k_body_chunk; b < end; ++b) {
      Vec3 fb = f[b];
      Vec3 tb = t[b];
      if (local) {
        acc.local_work += detail::local_damping(fb, v[b], alpha, half);
        acc.local_work += detail::local_damping(tb, w[b], alpha, half);
      }
      if (body_damping) acc.body_work += detail::body_damping(fb, v[b], p.mass[b] * rate[b], half);
      const Vec3 vb = axpy3(v[b], half * im[b], fb);
      const Vec3 wb = axpy3(w[b], half * ii[b], tb);
      v[b] = vb;
      w[b] = wb;
      const Vec3 xb = axpy3(x[b], dt, affine ? add3(vb, mul3(l, x[b])) : vb);
      x[b] = xb;
      // dq/dt = (1/2) (0, w) q, first order, renormalised by one Newton step for 1/|q| (the
      // drift per step is O((w dt)^2)). Quaternion coefficients as stored: x, y, z, w.
      double* qc = q[b].coeffs().data();
      const double qx = qc[0], qy = qc[1], qz = qc[2], qw = qc[3];
      const double nx = qx + half * (qw * wb.x() + wb.y() * qz - wb.z() * qy);
      const double ny = qy + half * (qw * wb.y() + wb.z() * qx - wb.x() * qz);
      const double nz = qz + half * (qw * wb.z() + wb.x() * qy - wb.y() * qx);
      const double nw = qw + half * (-(wb.x() * qx + wb.y() * qy + wb.z() * qz));
      const double renorm = 0.5 * (3.0 - (nx * nx + ny * ny + nz * nz + nw * nw));
      qc[0] = nx * renorm;
      qc[1] = ny * renorm;
      qc[2] = nz * renorm;
      qc[3] = nw * renorm;
      const double d2 = norm2(sub3(xb, mul3(deformation, x0[b])));
      acc.max_drift2 = std::max(acc.max_drift2, d2);
    }
  }
  double work = 0.0;
  double body_work = 0.0;
  for (std::size_t c = 0; c < chunks; ++c) {
    work += body_chunks_[c].local_work;
    body_work += body_chunks_[c].body_work;
    max_drift2_ = std::max(max_drift2_, body_chunks_[c].max_drift2);
  }
  step_local_damping_work_ = work;
  step_body_damping_work_ = body_work;
}

bool Simulation::needs_rebuild() const {
  const Mat3 deformation = sys_.cell.lattice() * build_inverse_lattice_;
  const double strain = (deformation - Mat3::Identity()).norm();  // Frobenius >= spectral norm
  return 2.0 * std::sqrt(max_drift2_) + strain * (2.0 * max_radius_ + skin_) >= skin_;
}

template <class Model, bool Events>
void Simulation::compute_forces(double increment_dt) {
#if GRAINTRACE_SIMD_SSE2
  if constexpr (Model::max_lanes >= 2) {
    if (width_ == 2) return force_loop<Model, Events, 2>(increment_dt);
  }
#endif
  force_loop<Model, Events, 1>(increment_dt);
}

namespace {

/// The number type of a force-loop width.
template <int W>
struct LaneType;
template <>
struct LaneType<1> {
  using type = double;
};
#if GRAINTRACE_SIMD_SSE2
template <>
struct LaneType<2> {
  using type = simd::f64x2;
};
#endif

/// Index of each sum the force loop accumulates per chunk.
enum PairSum : int {
  k_sum_lf = 0,             ///< l (x) f, row-major: 9 entries
  k_sum_friction = 9,       ///< friction work, J
  k_sum_rescale = 10,       ///< rescale work, J
  k_sum_damping = 11,       ///< viscous damping work, J
  k_sum_normal_force = 12,  ///< sum of f_n, N
  k_sum_stiffness = 13,     ///< sum of k_n |l|^2, N m
  k_sum_count = 14,
};
/// Partial sums per chunk: touching pair k (in chunk order) adds to partial sum k mod 4 in
/// every width, and the four are added in one fixed order, so the bits do not depend on it.
constexpr int k_partials = 4;
/// Doubles per 64-byte cache line, and how many pair groups ahead the force loop prefetches
/// wide history records.
constexpr std::size_t k_doubles_per_line = 8;
constexpr std::size_t k_prefetch_ahead = 4;

}  // namespace

template <class Model, bool Events, int W>
void Simulation::force_loop(double increment_dt) {
  using T = typename LaneType<W>::type;
  using History = typename Model::template History<T>;
  constexpr std::size_t k_width = contact::history_width(Model::history_fields);
  static_assert(k_width == 0 || sizeof(History) == k_width * sizeof(T),
                "History<T> must be its fields, in numbers of type T");
  constexpr int k_groups = k_partials / W;  // vector partial sums: lane q of sums[g] is partial g W + q

  const typename Model::Constants constants = Model::prepare(sys_.law);
  const contact::ViscousDamping::Constants damping = contact::ViscousDamping::prepare(sys_.law);
  const bool viscous = damping.active() || !options_.lean;
  const bool strong_events = options_.strong_events;
  ContactStore& s = sys_.contacts;
  const Particles& p = sys_.particles;
  const std::size_t np = s.size();
  const std::size_t chunks = std::max<std::size_t>(1, (np + detail::k_pair_chunk - 1) / detail::k_pair_chunk);
  pair_chunks_.resize(chunks);

  std::array<Vec3, 27> offsets;
  for (std::uint8_t k = 0; k < 27; ++k) offsets[k] = sys_.cell.image_offset(image_shift(k));
  const Mat3 l = sys_.cell.velocity_gradient();
  const double strong_threshold = options_.strong_force_ratio * mean_normal_force_;
  // The events of this evaluation are judged against this threshold (the mean of the previous
  // evaluation); it is what the observer gets, not the mean updated at the end of this call.
  if constexpr (Events) event_threshold_ = strong_threshold;
  const std::int64_t event_step = sys_.step + (increment_dt > 0.0 ? 1 : 0);
  const double event_time = sys_.time + increment_dt;

  const std::int32_t* first = s.first.data();
  const std::int32_t* second = s.second.data();
  const std::uint8_t* image = s.image.data();
  Vec3* normal = s.normal.data();
  double* overlap = s.overlap.data();
  double* history = s.history.data();
  Vec3* force = s.force.data();
  Vec3* torque_first = s.torque_first.data();
  Vec3* torque_second = s.torque_second.data();
  double* normal_force = s.normal_force.data();
  double* normal_stiffness = s.normal_stiffness.data();
  std::uint8_t* flags = s.flags.data();
  // Sphere scenes: the bodies. Cluster scenes: their member spheres (same kernel, same model).
  const Vec3* x = clusters_ ? member_position_.data() : p.position.data();
  const Vec3* v = clusters_ ? member_velocity_.data() : p.velocity.data();
  const Vec3* w = clusters_ ? member_spin_.data() : p.angular_velocity.data();
  const double* radius = clusters_ ? members_.radius.data() : p.radius.data();
  const std::int64_t* ids = clusters_ ? member_body_id_.data() : p.id.data();
  const std::int32_t* subs = clusters_ ? members_.index.data() : nullptr;
  (void)subs;
  const detail::PairConstants* pair_constants = pair_constants_.data();
  const bool affine = !l.isZero(0.0);
  // One thread on spheres: the chunks run in order, so each body receives its pairs' terms in
  // pair order, which is the order the gather sums them in (gather_kick); it then skips its sums.
  scattered_ = active_threads_ == 1 && !clusters_;
  // The gather's copy of the second-row terms (a scattered step needs none; it is rebuilt
  // from the store the next time it is needed).
  if (scattered_) {
    second_terms_valid_ = false;
  } else if (!second_terms_valid_) {
    refresh_second_terms();
  }
  const std::int32_t* second_slot = scattered_ ? nullptr : second_slot_.data();
  detail::SecondTerms* second_terms = scattered_ ? nullptr : second_terms_.data();
  Vec3* body_force = nullptr;
  Vec3* body_torque = nullptr;
  double* body_stiffness = nullptr;
  if (scattered_) {
    Particles& bodies = sys_.particles;
    std::fill(bodies.force.begin(), bodies.force.end(), Vec3::Zero());
    std::fill(bodies.torque.begin(), bodies.torque.end(), Vec3::Zero());
    body_stiffness_.assign(bodies.size(), 0.0);
    body_force = bodies.force.data();
    body_torque = bodies.torque.data();
    body_stiffness = body_stiffness_.data();
  }

#pragma omp parallel for schedule(static) num_threads(active_threads_) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    using namespace geom;
    detail::PairChunk& acc = pair_chunks_[c];
    acc.reset();
    const std::size_t begin = c * detail::k_pair_chunk;
    const std::size_t end = std::min(np, (c + 1) * detail::k_pair_chunk);
    if constexpr (Events) acc.tagged_events.clear();
    auto tag = [&](std::size_t pr, ContactEvent e) {
      if (subs != nullptr) {
        e.first_sub = subs[first[pr]];
        e.second_sub = subs[second[pr]];
      }
      acc.tagged_events.emplace_back(pr, e);
    };
    (void)tag;

    // Pass 1: distance test; touching pairs go to a compact list with their branch vectors.
    // A listed pair that is not touching has its force, flags and overlap cleared (event: broken).
    acc.touching_pairs.resize(end - begin + 1);
    acc.branch_x.resize(end - begin + 1);
    acc.branch_y.resize(end - begin + 1);
    acc.branch_z.resize(end - begin + 1);
    acc.distance2.resize(end - begin + 1);
    std::size_t count = 0;
    for (std::size_t pr = begin; pr < end; ++pr) {
      const std::int32_t i = first[pr];
      const std::int32_t j = second[pr];
      const Vec3 branch = sub3(add3(x[j], offsets[image[pr]]), x[i]);
      const double contact_distance = radius[i] + radius[j];
      const double d2 = norm2(branch);
      // Branch-free compaction (whether a listed pair touches is unpredictable): every pair
      // is written at `count`, which only advances for touching ones.
      const bool touching = d2 < contact_distance * contact_distance;
      acc.touching_pairs[count] = static_cast<std::int32_t>(pr);
      acc.branch_x[count] = branch.x();
      acc.branch_y[count] = branch.y();
      acc.branch_z[count] = branch.z();
      acc.distance2[count] = d2;
      count += static_cast<std::size_t>(touching);
      // Rarely true: a pair that stopped touching, or holds a stale overlap.
      if (static_cast<int>(!touching) & (static_cast<int>(flags[pr] != 0) | static_cast<int>(overlap[pr] != 0.0))) {
        if (flags[pr] != 0) {
          if constexpr (Events) {
            if (flags[pr] & k_touching) {
              tag(pr, ContactEvent{ContactEventKind::broken, event_step, event_time, ids[i], ids[j], normal_force[pr],
                                   normal[pr]});
            }
          }
          force[pr].setZero();
          torque_first[pr].setZero();
          torque_second[pr].setZero();
          normal_stiffness[pr] = 0.0;
          if (second_terms != nullptr) second_terms[second_slot[pr]] = {Vec3::Zero(), Vec3::Zero(), 0.0};
          flags[pr] = 0;
        }
        overlap[pr] = 0.0;
      }
    }
    const std::size_t pass1_events = Events ? acc.tagged_events.size() : 0;

    // Pass 2: W touching pairs at a time (a short last group repeats its last pair).
    T sums[k_groups][k_sum_count];
    for (auto& group : sums) {
      for (T& value : group) value = simd::splat<T>(0.0);
    }
    std::size_t group_index = 0;
    for (std::size_t k = 0; k < count; k += W, ++group_index) {
      if constexpr (k_width > k_doubles_per_line) {
        // Records wider than a cache line (jager: 83 doubles, 11 lines) of the touching pair
        // k_prefetch_ahead groups on: the touching pairs are scattered through the listed ones,
        // so the hardware prefetcher does not see them coming, and the model would otherwise
        // wait on memory at its first read of every record.
        const std::size_t ahead = k + k_prefetch_ahead * W;
        for (std::size_t q = ahead; q < std::min(count, ahead + W); ++q) {
          const double* next = history + static_cast<std::size_t>(acc.touching_pairs[q]) * k_width;
          for (std::size_t m = 0; m < k_width; m += k_doubles_per_line) __builtin_prefetch(next + m, 1, 3);
          __builtin_prefetch(next + k_width - 1, 1, 3);
        }
      }
      const int lanes = static_cast<int>(std::min<std::size_t>(W, count - k));
      std::size_t pr[W];
      std::size_t slot[W];
      for (int q = 0; q < W; ++q) {
        slot[q] = k + static_cast<std::size_t>(std::min(q, lanes - 1));
        pr[q] = static_cast<std::size_t>(acc.touching_pairs[slot[q]]);
      }
      contact::PairInput<T> in{};
      T d2 = simd::splat<T>(0.0);
      for (int q = 0; q < W; ++q) {
        const std::size_t a = pr[q];
        const std::int32_t i = first[a];
        const std::int32_t j = second[a];
        const std::size_t t = slot[q];
        simd::set_lane(in.branch.x, q, acc.branch_x[t]);
        simd::set_lane(in.branch.y, q, acc.branch_y[t]);
        simd::set_lane(in.branch.z, q, acc.branch_z[t]);
        simd::set_lane(d2, q, acc.distance2[t]);
        const Vec3 dv = sub3(v[j], v[i]);
        simd::set_lane(in.centre_velocity.x, q, dv.x());
        simd::set_lane(in.centre_velocity.y, q, dv.y());
        simd::set_lane(in.centre_velocity.z, q, dv.z());
        simd::set_lane(in.omega_first.x, q, w[i].x());
        simd::set_lane(in.omega_first.y, q, w[i].y());
        simd::set_lane(in.omega_first.z, q, w[i].z());
        simd::set_lane(in.omega_second.x, q, w[j].x());
        simd::set_lane(in.omega_second.y, q, w[j].y());
        simd::set_lane(in.omega_second.z, q, w[j].z());
        simd::set_lane(in.radius_first, q, radius[i]);
        simd::set_lane(in.radius_second, q, radius[j]);
        simd::set_lane(in.effective_radius, q, pair_constants[a].effective_radius);
        simd::set_lane(in.effective_mass, q, pair_constants[a].effective_mass);
        simd::set_lane(in.previous_normal.x, q, normal[a].x());
        simd::set_lane(in.previous_normal.y, q, normal[a].y());
        simd::set_lane(in.previous_normal.z, q, normal[a].z());
        simd::set_lane(in.previous_overlap, q, overlap[a]);
      }
      in.distance = simd::sqrt(d2);
      if (affine) {
        const simd::V3<T>& b = in.branch;
        in.centre_velocity = simd::add(in.centre_velocity, simd::V3<T>{l(0, 0) * b.x + l(0, 1) * b.y + l(0, 2) * b.z,
                                                                        l(1, 0) * b.x + l(1, 1) * b.y + l(1, 2) * b.z,
                                                                        l(2, 0) * b.x + l(2, 1) * b.y + l(2, 2) * b.z});
      }
      const contact::PairKinematics<T> kin = contact::make_pair_kinematics(in, increment_dt);
      // One lane works on the stored record in place; W lanes on a transposed copy.
      // (A model without history, the frictionless form, gets a record it never reads.)
      History lanes_record;
      History* record = &lanes_record;
      double* rows[W];
      if constexpr (k_width > 0) {
        for (int q = 0; q < W; ++q) rows[q] = history + pr[q] * k_width;
        if constexpr (W == 1) {
          record = reinterpret_cast<History*>(rows[0]);
        } else {
          simd::gather_records(reinterpret_cast<T*>(record), rows, k_width);
        }
      }
      contact::ModelOutput<T> out = Model::evaluate(constants, kin, *record);
      const T damping_work = viscous ? contact::ViscousDamping::apply(damping, kin, out) : simd::splat<T>(0.0);
      if constexpr (W > 1 && k_width > 0) simd::scatter_records(reinterpret_cast<const T*>(record), rows, k_width, lanes);

      const simd::V3<T> n_cross_f = simd::cross(kin.normal, out.force);
      const simd::V3<T> tf = simd::scale(-(in.radius_first - 0.5 * kin.overlap), n_cross_f);
      const simd::V3<T> ts = simd::scale(-(in.radius_second - 0.5 * kin.overlap), n_cross_f);
      {
        const simd::V3<T>& b = in.branch;
        const simd::V3<T>& f = out.force;
        const T terms[k_sum_count] = {b.x * f.x, b.x * f.y, b.x * f.z, b.y * f.x, b.y * f.y, b.y * f.z, b.z * f.x,
                                      b.z * f.y, b.z * f.z, out.friction_work, out.rescale_work, damping_work,
                                      out.normal_force, out.normal_stiffness * d2};
        T* group = sums[group_index % k_groups];
        if (lanes == W) {
          for (int m = 0; m < k_sum_count; ++m) group[m] = group[m] + terms[m];
        } else {
          for (int m = 0; m < k_sum_count; ++m) {
            for (int q = 0; q < lanes; ++q) simd::set_lane(group[m], q, simd::lane(group[m], q) + simd::lane(terms[m], q));
          }
        }
      }
      const T ratio_factor = kin.overlap;
      for (int q = 0; q < lanes; ++q) {
        const std::size_t a = pr[q];
        normal[a] = Vec3(simd::lane(kin.normal.x, q), simd::lane(kin.normal.y, q), simd::lane(kin.normal.z, q));
        overlap[a] = simd::lane(kin.overlap, q);
        force[a] = Vec3(simd::lane(out.force.x, q), simd::lane(out.force.y, q), simd::lane(out.force.z, q));
        torque_first[a] = Vec3(simd::lane(tf.x, q), simd::lane(tf.y, q), simd::lane(tf.z, q));
        torque_second[a] = Vec3(simd::lane(ts.x, q), simd::lane(ts.y, q), simd::lane(ts.z, q));
        const double fn = simd::lane(out.normal_force, q);
        normal_force[a] = fn;
        normal_stiffness[a] = simd::lane(out.normal_stiffness, q);
        if (second_terms != nullptr) second_terms[second_slot[a]] = {force[a], torque_second[a], normal_stiffness[a]};
        if (body_force != nullptr) {
          const std::int32_t i = first[a];
          const std::int32_t j = second[a];
          body_force[i] = sub3(body_force[i], force[a]);
          body_force[j] = add3(body_force[j], force[a]);
          body_torque[i] = add3(body_torque[i], torque_first[a]);
          body_torque[j] = add3(body_torque[j], torque_second[a]);
          body_stiffness[i] += normal_stiffness[a];
          body_stiffness[j] += normal_stiffness[a];
        }
        acc.touching += 1;
        const double ratio = simd::lane(ratio_factor, q) * pair_constants[a].inverse_min_radius;
        if (!(ratio <= acc.max_ratio) && !std::isnan(acc.max_ratio)) {  // larger, or the first NaN
          acc.max_ratio = ratio;
          acc.max_pair = static_cast<std::int64_t>(a);
        }
        const bool sliding = simd::lane(out.sliding, q);
        std::uint8_t new_flags = k_touching | (sliding ? k_sliding : 0);
        if constexpr (Events) {
          const bool strong = strong_events && fn > strong_threshold;
          if (strong) new_flags |= k_strong;
          if (!(flags[a] & k_touching)) {
            tag(a, {ContactEventKind::created, event_step, event_time, ids[first[a]], ids[second[a]], fn, normal[a]});
          } else if (strong != ((flags[a] & k_strong) != 0)) {
            tag(a, {strong ? ContactEventKind::became_strong : ContactEventKind::became_weak, event_step, event_time,
                    ids[first[a]], ids[second[a]], fn, normal[a]});
          }
        }
        flags[a] = new_flags;
      }
    }
    double partial[k_partials][k_sum_count];
    for (int g = 0; g < k_groups; ++g) {
      for (int q = 0; q < W; ++q) {
        for (int m = 0; m < k_sum_count; ++m) partial[g * W + q][m] = simd::lane(sums[g][m], q);
      }
    }
    double total[k_sum_count];
    for (int m = 0; m < k_sum_count; ++m) total[m] = (partial[0][m] + partial[1][m]) + (partial[2][m] + partial[3][m]);
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) acc.contact_sum(a, b) = total[k_sum_lf + 3 * a + b];
    }
    acc.friction_work = total[k_sum_friction];
    acc.rescale_work = total[k_sum_rescale];
    acc.damping_work = total[k_sum_damping];
    acc.normal_force_sum = total[k_sum_normal_force];
    acc.stiffness_sum = total[k_sum_stiffness];
    if constexpr (Events) {
      auto& te = acc.tagged_events;
      std::inplace_merge(te.begin(), te.begin() + static_cast<std::ptrdiff_t>(pass1_events), te.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& [pair, e] : te) acc.events.push_back(e);
    }
  }

  contact_sum_.setZero();
  step_friction_work_ = 0.0;
  step_rescale_work_ = 0.0;
  step_damping_work_ = 0.0;
  max_overlap_ratio_ = 0.0;
  max_overlap_pair_ = -1;
  double normal_sum = 0.0;
  stiffness_sum_ = 0.0;
  std::int64_t touching = 0;
  if constexpr (Events) events_.clear();
  for (std::size_t c = 0; c < chunks; ++c) {
    const detail::PairChunk& acc = pair_chunks_[c];
    contact_sum_ += acc.contact_sum;
    step_friction_work_ += acc.friction_work;
    step_rescale_work_ += acc.rescale_work;
    step_damping_work_ += acc.damping_work;
    normal_sum += acc.normal_force_sum;
    stiffness_sum_ += acc.stiffness_sum;
    touching += acc.touching;
    if (!std::isnan(max_overlap_ratio_) && (std::isnan(acc.max_ratio) || acc.max_ratio > max_overlap_ratio_)) {
      max_overlap_ratio_ = acc.max_ratio;
      max_overlap_pair_ = acc.max_pair;
    }
    if constexpr (Events) events_.insert(events_.end(), acc.events.begin(), acc.events.end());
  }
  mean_normal_force_ = touching > 0 ? normal_sum / static_cast<double>(touching) : 0.0;
}

void Simulation::gather_kick(double half_dt) {
  if (clusters_) return gather_kick_clusters(half_dt);
  Particles& p = sys_.particles;
  const ContactStore& s = sys_.contacts;
  const std::size_t n = p.size();
  const std::size_t chunks = (n + detail::k_body_chunk - 1) / detail::k_body_chunk;
  body_chunks_.resize(chunks);
  const double alpha = options_.local_damping;

  Vec3* v = p.velocity.data();
  Vec3* w = p.angular_velocity.data();
  Vec3* f = p.force.data();
  Vec3* t = p.torque.data();
  const double* mass = p.mass.data();
  const double* inertia = p.inertia.data();
  const double* im = inverse_mass_.data();
  const double* ii = inverse_inertia_.data();
  const std::int32_t* first_begin = s.first_begin.data();
  const std::int32_t* second_begin = s.second_begin.data();
  if (!scattered_ && !second_terms_valid_) refresh_second_terms();  // the force loop keeps them otherwise
  const detail::SecondTerms* second_terms = second_terms_.data();
  const Vec3* force = s.force.data();
  const Vec3* torque_first = s.torque_first.data();
  const double* kn = s.normal_stiffness.data();
  const bool local = alpha > 0.0 || !options_.lean;
  const bool body_damping = body_damping_ratio_ > 0.0 || !options_.lean;
  body_damping_rate_.resize(n, 0.0);
  double* rate = body_damping_rate_.data();
  const double two_beta = 2.0 * body_damping_ratio_;
  const bool scattered = scattered_;
  const double* scattered_stiffness = body_stiffness_.data();

#pragma omp parallel for schedule(static) num_threads(active_threads_) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    using namespace geom;
    detail::BodyChunk& acc = body_chunks_[c];
    double ks[6] = {0, 0, 0, 0, 0, 0};  // sum m v' (x) v': xx, xy, xz, yy, yz, zz
    double kinetic = 0.0;
    double local_work = 0.0;
    double body_work = 0.0;
    const std::size_t end = std::min(n, (c + 1) * detail::k_body_chunk);
    for (std::size_t b = c * detail::k_body_chunk; b < end; ++b) {
      double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
      double stiffness = 0.0;
      if (scattered) {
        fx = f[b].x(), fy = f[b].y(), fz = f[b].z();
        tx = t[b].x(), ty = t[b].y(), tz = t[b].z();
        stiffness = scattered_stiffness[b];
      } else {
        // In pair order, as the force loop scatters on one thread: the pairs where b is second
        // (their first is smaller, so they are listed earlier), then those where it is first.
        for (std::int32_t k = second_begin[b]; k < second_begin[b + 1]; ++k) {
          const detail::SecondTerms& term = second_terms[k];
          if (body_damping) stiffness += term.stiffness;
          fx += term.force.x();
          fy += term.force.y();
          fz += term.force.z();
          tx += term.torque.x();
          ty += term.torque.y();
          tz += term.torque.z();
        }
        for (std::int32_t k = first_begin[b]; k < first_begin[b + 1]; ++k) {
          if (body_damping) stiffness += kn[k];
          fx -= force[k].x();
          fy -= force[k].y();
          fz -= force[k].z();
          tx += torque_first[k].x();
          ty += torque_first[k].y();
          tz += torque_first[k].z();
        }
      }
      // The gather also adds the zero terms of listed pairs that do not touch, which the scatter
      // skips: the sums then agree except in the sign of an exact zero; + 0.0 makes it +0 in both.
      Vec3 fb(fx + 0.0, fy + 0.0, fz + 0.0);
      Vec3 tb(tx + 0.0, ty + 0.0, tz + 0.0);
      f[b] = fb;
      t[b] = tb;
      Vec3 vb = v[b];
      Vec3 wb = w[b];
      if (body_damping) rate[b] = two_beta * std::sqrt(stiffness * im[b]);  // c_b / m_b, 1/s
      if (half_dt > 0.0) {
        if (local) {
          local_work += detail::local_damping(fb, vb, alpha, half_dt);
          local_work += detail::local_damping(tb, wb, alpha, half_dt);
        }
        if (body_damping) body_work += detail::body_damping(fb, vb, mass[b] * rate[b], half_dt);
        vb = axpy3(vb, half_dt * im[b], fb);
        wb = axpy3(wb, half_dt * ii[b], tb);
        v[b] = vb;
        w[b] = wb;
      }
      const double m = mass[b];
      detail::add_kinetic_tensor(ks, m, vb);
      kinetic += 0.5 * (m * norm2(vb) + inertia[b] * norm2(wb));
    }
    acc.kinetic_sum = detail::symmetric_from_upper(ks);
    acc.kinetic_energy = kinetic;
    acc.local_work = local_work;
    acc.body_work = body_work;
  }
  reduce_gather_chunks(chunks, false);
}

// The chunks' sums in chunk order (the same bits for any thread count); clusters add their
// branch-vector corrections to the contact stress sum.
void Simulation::reduce_gather_chunks(std::size_t chunks, bool branch_corrections) {
  kinetic_sum_.setZero();
  kinetic_energy_ = 0.0;
  double work = 0.0;
  double body_work = 0.0;
  for (std::size_t c = 0; c < chunks; ++c) {
    kinetic_sum_ += body_chunks_[c].kinetic_sum;
    kinetic_energy_ += body_chunks_[c].kinetic_energy;
    work += body_chunks_[c].local_work;
    body_work += body_chunks_[c].body_work;
    if (branch_corrections) contact_sum_ += body_chunks_[c].branch_correction;
  }
  step_local_damping_work_ += work;
  step_body_damping_work_ += body_work;
}

// ---- cluster scenes -------------------------------------------------------------------------
// Rigid bodies made of member spheres: velocity Verlet on the momentum and on the world-frame
// angular momentum, the orientation advanced by rigid::rotate_at_constant_spin (isotropic
// inertia: exact) or rigid::free_rotation (the symmetric splitting for distinct moments); then
// every member's arm, position and velocity. Members are listed per body, so a body's work is
// one contiguous range and the chunks give the same bits for any thread count.

void Simulation::kick_drift_clusters(double dt) {
  Particles& p = sys_.particles;
  const std::size_t n = p.size();
  const double half = 0.5 * dt;
  const Mat3 l = sys_.cell.velocity_gradient();
  sys_.cell.advance(dt);
  const Mat3 deformation = sys_.cell.lattice() * build_inverse_lattice_;
  const double alpha = options_.local_damping;
  const bool local = alpha > 0.0 || !options_.lean;
  const bool body_damping = body_damping_ratio_ > 0.0 || !options_.lean;
  body_damping_rate_.resize(n, 0.0);
  const double* rate = body_damping_rate_.data();
  const std::size_t chunks = (n + detail::k_body_chunk - 1) / detail::k_body_chunk;
  body_chunks_.resize(chunks);
  const bool affine = !l.isZero(0.0);

#pragma omp parallel for schedule(static) num_threads(active_threads_) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    using namespace geom;
    detail::BodyChunk& acc = body_chunks_[c];
    acc.local_work = 0.0;
    acc.body_work = 0.0;
    acc.max_drift2 = 0.0;
    const std::size_t end = std::min(n, (c + 1) * detail::k_body_chunk);
    for (std::size_t b = c * detail::k_body_chunk; b < end; ++b) {
      Vec3 fb = p.force[b];
      Vec3 tb = p.torque[b];
      if (local) {
        acc.local_work += detail::local_damping(fb, p.velocity[b], alpha, half);
        acc.local_work += detail::local_damping(tb, p.angular_velocity[b], alpha, half);
      }
      if (body_damping) acc.body_work += detail::body_damping(fb, p.velocity[b], p.mass[b] * rate[b], half);
      const Vec3 vb = axpy3(p.velocity[b], half * inverse_mass_[b], fb);
      p.velocity[b] = vb;
      Quat& q = p.orientation[b];
      if (isotropic_[b]) {
        const Vec3 wb = axpy3(p.angular_velocity[b], half * inverse_inertia_[b], tb);
        p.angular_velocity[b] = wb;
        rigid::rotate_at_constant_spin(q, wb, dt);
      } else {
        const Vec3& moments = principal_moments_[b];
        const Vec3 momentum = axpy3(rigid::angular_momentum(q, moments, p.angular_velocity[b]), half, tb);
        rigid::free_rotation(q, momentum, moments, dt);
        p.angular_velocity[b] = rigid::angular_velocity(q, moments, momentum);
      }
      const Vec3 xb = axpy3(p.position[b], dt, affine ? add3(vb, mul3(l, p.position[b])) : vb);
      p.position[b] = xb;
      const Vec3 wb = p.angular_velocity[b];
      const Mat3 rotation = q.toRotationMatrix();
      const Mat3& lnew = sys_.cell.velocity_gradient();
      for (auto k = static_cast<std::size_t>(members_.begin[b]); k < static_cast<std::size_t>(members_.begin[b + 1]);
           ++k) {
        const Vec3 arm = mul3(rotation, members_.offset[k]);
        const Vec3 xk = add3(xb, arm);
        member_arm_[k] = arm;
        member_position_[k] = xk;
        member_velocity_[k] = sub3(add3(vb, cross3(wb, arm)), mul3(lnew, arm));
        member_spin_[k] = wb;
        acc.max_drift2 = std::max(acc.max_drift2, norm2(sub3(xk, mul3(deformation, build_position_[k]))));
      }
    }
  }
  double work = 0.0;
  double body_work = 0.0;
  for (std::size_t c = 0; c < chunks; ++c) {
    work += body_chunks_[c].local_work;
    body_work += body_chunks_[c].body_work;
    max_drift2_ = std::max(max_drift2_, body_chunks_[c].max_drift2);
  }
  step_local_damping_work_ = work;
  step_body_damping_work_ = body_work;
}

void Simulation::gather_kick_clusters(double half_dt) {
  Particles& p = sys_.particles;
  const ContactStore& s = sys_.contacts;
  const std::size_t n = p.size();
  const std::size_t chunks = (n + detail::k_body_chunk - 1) / detail::k_body_chunk;
  body_chunks_.resize(chunks);
  const double alpha = options_.local_damping;
  const std::int32_t* first_begin = s.first_begin.data();
  const std::int32_t* second_begin = s.second_begin.data();
  if (!scattered_ && !second_terms_valid_) refresh_second_terms();  // the force loop keeps them otherwise
  const detail::SecondTerms* second_terms = second_terms_.data();
  const Vec3* force = s.force.data();
  const Vec3* torque_first = s.torque_first.data();
  const double* kn = s.normal_stiffness.data();
  const bool local = alpha > 0.0 || !options_.lean;
  const bool body_damping = body_damping_ratio_ > 0.0 || !options_.lean;
  body_damping_rate_.resize(n, 0.0);
  double* rate = body_damping_rate_.data();
  const double two_beta = 2.0 * body_damping_ratio_;

#pragma omp parallel for schedule(static) num_threads(active_threads_) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    using namespace geom;
    detail::BodyChunk& acc = body_chunks_[c];
    double ks[6] = {0, 0, 0, 0, 0, 0};
    double kinetic = 0.0;
    double local_work = 0.0;
    double body_work = 0.0;
    Mat3 correction = Mat3::Zero();
    const std::size_t end = std::min(n, (c + 1) * detail::k_body_chunk);
    for (std::size_t b = c * detail::k_body_chunk; b < end; ++b) {
      Vec3 fb = Vec3::Zero();
      Vec3 tb = Vec3::Zero();
      double stiffness = 0.0;
      for (std::int32_t m = members_.begin[b]; m < members_.begin[b + 1]; ++m) {
        Vec3 fm = Vec3::Zero();
        Vec3 tm = Vec3::Zero();
        for (std::int32_t k = first_begin[m]; k < first_begin[m + 1]; ++k) {
          if (body_damping) stiffness += kn[k];
          fm = sub3(fm, force[k]);
          tm = add3(tm, torque_first[k]);
        }
        for (std::int32_t k = second_begin[m]; k < second_begin[m + 1]; ++k) {
          const detail::SecondTerms& term = second_terms[k];
          if (body_damping) stiffness += term.stiffness;
          fm = add3(fm, term.force);
          tm = add3(tm, term.torque);
        }
        const Vec3& arm = member_arm_[static_cast<std::size_t>(m)];
        fb = add3(fb, fm);
        tb = add3(tb, add3(tm, cross3(arm, fm)));
        // sum_c l_body (x) f = sum_c l_member (x) f - sum_members arm (x) F_member.
        correction -= arm * fm.transpose();
      }
      p.force[b] = fb;
      p.torque[b] = tb;
      Vec3 vb = p.velocity[b];
      Vec3 wb = p.angular_velocity[b];
      if (body_damping) rate[b] = two_beta * std::sqrt(stiffness * inverse_mass_[b]);
      const Vec3& moments = principal_moments_[b];
      if (half_dt > 0.0) {
        if (local) {
          local_work += detail::local_damping(fb, vb, alpha, half_dt);
          local_work += detail::local_damping(tb, wb, alpha, half_dt);
        }
        if (body_damping) body_work += detail::body_damping(fb, vb, p.mass[b] * rate[b], half_dt);
        vb = axpy3(vb, half_dt * inverse_mass_[b], fb);
        if (isotropic_[b]) {
          wb = axpy3(wb, half_dt * inverse_inertia_[b], tb);
        } else {
          const Quat& q = p.orientation[b];
          wb = rigid::angular_velocity(q, moments, axpy3(rigid::angular_momentum(q, moments, wb), half_dt, tb));
        }
        p.velocity[b] = vb;
        p.angular_velocity[b] = wb;
      }
      const double mb = p.mass[b];
      detail::add_kinetic_tensor(ks, mb, vb);
      const double spin = isotropic_[b] ? 0.5 * moments[0] * norm2(wb) : rigid::rotational_energy(p.orientation[b], moments, wb);
      kinetic += 0.5 * mb * norm2(vb) + spin;
    }
    acc.kinetic_sum = detail::symmetric_from_upper(ks);
    acc.kinetic_energy = kinetic;
    acc.local_work = local_work;
    acc.body_work = body_work;
    acc.branch_correction = correction;
  }
  reduce_gather_chunks(chunks, true);
}

void Simulation::check_health(bool full_scan) {
  const Particles& p = sys_.particles;
  const ContactStore& s = sys_.contacts;
  if (!(max_overlap_ratio_ <= options_.max_overlap_ratio)) {
    std::ostringstream msg;
    msg << "step " << sys_.step << ": ";
    if (max_overlap_pair_ >= 0) {
      const auto pr = static_cast<std::size_t>(max_overlap_pair_);
      auto body_of = [&](std::int32_t row) {
        return static_cast<std::size_t>(clusters_ ? members_.body[static_cast<std::size_t>(row)] : row);
      };
      msg << "particles id " << p.id[body_of(s.first[pr])] << " and id " << p.id[body_of(s.second[pr])]
          << (clusters_ ? " (member spheres)" : "") << " overlap by " << max_overlap_ratio_
          << " of the smaller radius, above key 'max_overlap_ratio' = " << options_.max_overlap_ratio;
      if (const double limit = critical_time_step(); dt_ > limit) {
        msg << ": the time step " << dt_ << " s is " << dt_ / limit
            << " x the stable limit of this scene (key 'time_step', accepted by force_time_step)";
      } else {
        msg << ": the material is too soft for the load (key 'shear_modulus'), or the time step or loading rate is "
               "too large";
      }
    } else {
      msg << "non-finite contact overlap";
    }
    throw numerical_failure(msg.str());
  }
  const bool finite = std::isfinite(kinetic_energy_);
  if (!finite || full_scan) {
    for (std::size_t b = 0; b < p.size(); ++b) {
      if (!p.position[b].allFinite() || !p.velocity[b].allFinite() || !p.angular_velocity[b].allFinite() ||
          !p.force[b].allFinite()) {
        throw numerical_failure("step " + std::to_string(sys_.step) + ": particle id " + std::to_string(p.id[b]) +
                                " has a non-finite position, velocity or force");
      }
    }
    if (!finite) throw numerical_failure("step " + std::to_string(sys_.step) + ": non-finite kinetic energy");
  }
  if (full_scan) {
    const EnergyLedger& e = sys_.energy;
    const double reference = e.initial_energy + std::max(e.boundary_work, 0.0);
    if (kinetic_energy_ > options_.runaway_energy_factor * reference && kinetic_energy_ > 0.0) {
      std::size_t worst = 0;
      double worst_energy = -1.0;
      for (std::size_t b = 0; b < p.size(); ++b) {
        const double eb = p.mass[b] * p.velocity[b].squaredNorm() + p.inertia[b] * p.angular_velocity[b].squaredNorm();
        if (eb > worst_energy) {
          worst_energy = eb;
          worst = b;
        }
      }
      std::ostringstream msg;
      msg << "step " << sys_.step << ": runaway kinetic energy " << kinetic_energy_ << " J exceeds "
          << options_.runaway_energy_factor << " x (initial energy + boundary work) = "
          << options_.runaway_energy_factor * reference << " J; fastest particle id " << p.id[worst];
      throw numerical_failure(msg.str());
    }
  }
}

}  // namespace graintrace::dem
