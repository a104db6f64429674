// The simulation kernel (see simulation.hpp): velocity Verlet in the deforming periodic cell,
// the force loop templated on the contact model and on whether events are recorded, the
// deterministic gather, energy bookkeeping and blow-up detection. The neighbour search lives
// in neighbour.cpp.
#include <graintrace/contact/hertz_mindlin_x2.hpp>
#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>
#include <graintrace/dem/diagnostics.hpp>
#include <graintrace/dem/simulation.hpp>
#include "simulation_detail.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>

namespace graintrace::dem {

using contact::ContactHistory;
using contact::ContactOutput;

Simulation::Simulation(System& system, SimulationOptions options) : sys_(system), options_(options) {
  model_index_ = contact::find_model(sys_.model);
  if (!sys_.shapes.spheres_only()) {
    throw bad_input("simulation: the shape table holds non-sphere shapes; the kernel simulates spheres only so far");
  }
  const Particles& p = sys_.particles;
  const std::size_t n = p.size();
  if (n == 0) throw bad_input("simulation: the system has no particles");
  if (p.species.size() != n || p.radius.size() != n || p.mass.size() != n || p.inertia.size() != n ||
      p.position.size() != n || p.velocity.size() != n || p.angular_velocity.size() != n ||
      p.orientation.size() != n || p.force.size() != n || p.torque.size() != n) {
    throw bad_input("simulation: particle arrays have different lengths (id has " + std::to_string(n) + ")");
  }
  for (std::size_t b = 0; b < n; ++b) {
    if (!(p.radius[b] > 0.0) || !(p.mass[b] > 0.0) || !(p.inertia[b] > 0.0)) {
      throw bad_input("simulation: particle id " + std::to_string(p.id[b]) +
                      " has a non-positive radius, mass or inertia");
    }
  }
  threads_ = options_.threads > 0 ? options_.threads : omp_get_max_threads();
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
}

void Simulation::refresh_derived() {
  update_caches();
  update_pair_constants();
}

void Simulation::update_pair_constants() {
  const ContactStore& s = sys_.contacts;
  const Particles& p = sys_.particles;
  pair_constants_.resize(s.size());
  for (std::size_t pr = 0; pr < s.size(); ++pr) {
    const auto i = static_cast<std::size_t>(s.first[pr]);
    const auto j = static_cast<std::size_t>(s.second[pr]);
    const double ri = p.radius[i];
    const double rj = p.radius[j];
    pair_constants_[pr] = {ri * rj / (ri + rj), p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]),
                           1.0 / std::min(ri, rj)};
  }
}

double Simulation::critical_time_step() const {
  double max_overlap = 0.0;
  for (const ContactHistory& h : sys_.contacts.history) max_overlap = std::max(max_overlap, h.overlap);
  return contact::dispatch_model(model_index_, [&]<class Model>(Model) {
    return Model::critical_time_step(Model::prepare(sys_.contact_params), sys_.contact_params, min_radius_, min_mass_,
                                     max_overlap);
  });
}

void Simulation::set_time_step(double dt, bool force) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw bad_input("simulation: time step must be positive and finite");
  const double critical = critical_time_step();
  if (dt > critical && !force) {
    std::ostringstream msg;
    msg << "simulation: time step " << dt << " s exceeds the stable limit " << critical << " s of model '"
        << sys_.model << "' (set key 'force_time_step' to true to override)";
    throw bad_input(msg.str());
  }
  dt_ = dt;
}

Mat3 Simulation::contact_stress() const { return contact_sum_ / sys_.cell.volume(); }
Mat3 Simulation::kinetic_stress() const { return kinetic_sum_ / sys_.cell.volume(); }

void Simulation::ensure_started() {
  if (started_) return;
  build_neighbours();
  const bool events = observer_ != nullptr;
  contact::dispatch_model(model_index_, [&]<class Model>(Model) {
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
    observer_->on_events(events_, options_.strong_force_ratio * mean_normal_force_);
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
  contact::dispatch_model(model_index_, [&]<class Model>(Model) {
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
    double t0 = omp_get_wtime();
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
    ++sys_.step;
    sys_.time += dt_;
    check_health(options_.check_interval > 0 && sys_.step % options_.check_interval == 0);
    if constexpr (Events) {
      if (!events_.empty()) observer_->on_events(events_, options_.strong_force_ratio * mean_normal_force_);
    }
  }
}

void Simulation::kick_drift(double dt) {
  Particles& p = sys_.particles;
  const std::size_t n = p.size();
  const double half = 0.5 * dt;
  const Mat3 l = sys_.cell.velocity_gradient();
  sys_.cell.advance(dt);
  const Mat3 deformation = sys_.cell.lattice() * build_inverse_lattice_;
  const double alpha = options_.local_damping;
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

#pragma omp parallel for schedule(static) num_threads(threads_) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    using namespace geom;
    detail::BodyChunk& acc = body_chunks_[c];
    acc.local_work = 0.0;
    acc.max_drift2 = 0.0;
    const std::size_t end = std::min(n, (c + 1) * detail::k_body_chunk);
    for (std::size_t b = c * detail::k_body_chunk; b < end; ++b) {
      Vec3 fb = f[b];
      Vec3 tb = t[b];
      if (alpha > 0.0) {
        acc.local_work += detail::local_damping(fb, v[b], alpha, half);
        acc.local_work += detail::local_damping(tb, w[b], alpha, half);
      }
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
  for (std::size_t c = 0; c < chunks; ++c) {
    work += body_chunks_[c].local_work;
    max_drift2_ = std::max(max_drift2_, body_chunks_[c].max_drift2);
  }
  step_local_damping_work_ = work;
}

bool Simulation::needs_rebuild() const {
  const Mat3 deformation = sys_.cell.lattice() * build_inverse_lattice_;
  const double strain = (deformation - Mat3::Identity()).norm();  // Frobenius >= spectral norm
  return 2.0 * std::sqrt(max_drift2_) + strain * (2.0 * max_radius_ + skin_) >= skin_;
}

template <class Model, bool Events>
void Simulation::compute_forces(double increment_dt) {
  const typename Model::Constants constants = Model::prepare(sys_.contact_params);
  ContactStore& s = sys_.contacts;
  const Particles& p = sys_.particles;
  const std::size_t np = s.size();
  const std::size_t chunks = std::max<std::size_t>(1, (np + detail::k_pair_chunk - 1) / detail::k_pair_chunk);
  pair_chunks_.resize(chunks);

  std::array<Vec3, 27> offsets;
  for (std::uint8_t k = 0; k < 27; ++k) offsets[k] = sys_.cell.image_offset(image_shift(k));
  const Mat3 l = sys_.cell.velocity_gradient();
  const double strong_threshold = options_.strong_force_ratio * mean_normal_force_;
  const std::int64_t event_step = sys_.step + (increment_dt > 0.0 ? 1 : 0);
  const double event_time = sys_.time + increment_dt;

  const std::int32_t* first = s.first.data();
  const std::int32_t* second = s.second.data();
  const std::uint8_t* image = s.image.data();
  ContactHistory* history = s.history.data();
  Vec3* force = s.force.data();
  Vec3* torque_first = s.torque_first.data();
  Vec3* torque_second = s.torque_second.data();
  double* normal_force = s.normal_force.data();
  std::uint8_t* flags = s.flags.data();
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.angular_velocity.data();
  const double* radius = p.radius.data();
  const std::int64_t* ids = p.id.data();

  const detail::PairConstants* pair_constants = pair_constants_.data();
  const bool affine = !l.isZero(0.0);
#if GRAINTRACE_HAVE_X2
  constexpr bool k_has_x2 = std::is_same_v<Model, contact::HertzMindlinModel>;
#else
  constexpr bool k_has_x2 = false;
#endif
  const bool use_x2 = k_has_x2 && options_.vector_kernel && sys_.contact_params.normal_damping_ratio == 0.0 &&
                      sys_.contact_params.tangential_damping_ratio == 0.0;

#pragma omp parallel for schedule(static) num_threads(threads_) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    using namespace geom;
    detail::PairChunk& acc = pair_chunks_[c];
    acc.reset();
    // The chunk's sums (l (x) f row-major, friction work, damping work, normal force,
    // k_n |l|^2) in two interleaved partial sums, over its even- and odd-numbered touching
    // pairs: the two lanes of the 2-lane path, added at the end in the same way on both paths.
    double cs[2][13] = {};

    // Everything after the model for one touching pair on the scalar path: torques, stores, the
    // chunk's sums, flags and events (the 2-lane path below repeats it lane by lane, in the
    // same order, so that both paths give the same bits).
    auto finish = [&](std::size_t pr, std::int32_t i, std::int32_t j, const Vec3& branch, double d2, const Vec3& n,
                      double overlap, const Vec3& f, double fn, double kn, double friction_work, double damping_work,
                      bool sliding) {
      const Vec3 n_cross_f = cross3(n, f);
      force[pr] = f;
      torque_first[pr] = scale3(-(radius[i] - 0.5 * overlap), n_cross_f);
      torque_second[pr] = scale3(-(radius[j] - 0.5 * overlap), n_cross_f);
      normal_force[pr] = fn;
      double* sum = cs[acc.touching & 1];
      for (int a = 0; a < 3; ++a) {
        sum[3 * a] += branch[a] * f.x();
        sum[3 * a + 1] += branch[a] * f.y();
        sum[3 * a + 2] += branch[a] * f.z();
      }
      sum[9] += friction_work;
      sum[10] += damping_work;
      sum[11] += fn;
      sum[12] += kn * d2;
      acc.touching += 1;
      const double ratio = overlap * pair_constants[pr].inverse_min_radius;
      if (!(ratio <= acc.max_ratio) && !std::isnan(acc.max_ratio)) {  // larger, or the first NaN
        acc.max_ratio = ratio;
        acc.max_pair = static_cast<std::int64_t>(pr);
      }
      std::uint8_t new_flags = k_touching | (sliding ? k_sliding : 0);
      if constexpr (Events) {
        const bool strong = fn > strong_threshold;
        if (strong) new_flags |= k_strong;
        if (!(flags[pr] & k_touching)) {
          acc.events.push_back({ContactEventKind::created, event_step, event_time, ids[i], ids[j], fn, n});
        } else if (strong != ((flags[pr] & k_strong) != 0)) {
          acc.events.push_back({strong ? ContactEventKind::became_strong : ContactEventKind::became_weak, event_step,
                                event_time, ids[i], ids[j], fn, n});
        }
      }
      flags[pr] = new_flags;
    };

    const std::size_t begin = c * detail::k_pair_chunk;
    const std::size_t end = std::min(np, (c + 1) * detail::k_pair_chunk);

    // A listed pair that is not touching: clear its force, flags and overlap (event: broken).
    auto separate = [&](std::size_t pr, std::int32_t i, std::int32_t j, auto&& emit) {
      if (flags[pr] != 0) {
        if constexpr (Events) {
          if (flags[pr] & k_touching) {
            emit(pr, ContactEvent{ContactEventKind::broken, event_step, event_time, ids[i], ids[j], normal_force[pr],
                                  history[pr].normal});
          }
        }
        force[pr].setZero();
        torque_first[pr].setZero();
        torque_second[pr].setZero();
        flags[pr] = 0;
        history[pr].overlap = 0.0;
      } else if (history[pr].overlap != 0.0) {
        history[pr].overlap = 0.0;
      }
    };

#if GRAINTRACE_HAVE_X2
    if (use_x2) {
      namespace x2 = contact::x2;
      // Pass 1: distance test; touching pairs go to a compact list with their branch vectors.
      acc.touching_pairs.resize(end - begin + 1);
      acc.branch_x.resize(end - begin + 1);
      acc.branch_y.resize(end - begin + 1);
      acc.branch_z.resize(end - begin + 1);
      acc.distance2.resize(end - begin + 1);
      if constexpr (Events) acc.tagged_events.clear();
      auto tag = [&](std::size_t pr, const ContactEvent& e) { acc.tagged_events.emplace_back(pr, e); };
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
        if (static_cast<int>(!touching) & (static_cast<int>(flags[pr] != 0) | static_cast<int>(history[pr].overlap != 0.0))) {
          separate(pr, i, j, tag);
        }
      }
      const std::size_t pass1_events = Events ? acc.tagged_events.size() : 0;
      x2::v2d sums[13];
      for (int m = 0; m < 13; ++m) sums[m] = x2::splat(0.0);
      // Pass 2: two touching pairs per step (an odd last one runs in both lanes).
      for (std::size_t k = 0; k < count; k += 2) {
        const int lanes = k + 1 < count ? 2 : 1;
        const std::size_t k1 = k + static_cast<std::size_t>(lanes - 1);
        const auto pr0 = static_cast<std::size_t>(acc.touching_pairs[k]);
        const auto pr1 = static_cast<std::size_t>(acc.touching_pairs[k1]);
        const std::int32_t i0 = first[pr0], i1 = first[pr1];
        const std::int32_t j0 = second[pr0], j1 = second[pr1];
        const ContactHistory& h0 = history[pr0];
        const ContactHistory& h1 = history[pr1];
        x2::PairInput in;
        in.branch = {x2::v2d{acc.branch_x[k], acc.branch_x[k1]}, x2::v2d{acc.branch_y[k], acc.branch_y[k1]},
                     x2::v2d{acc.branch_z[k], acc.branch_z[k1]}};
        const x2::v2d d2 = x2::v2d{acc.distance2[k], acc.distance2[k1]};
        in.distance = x2::sqrt2(d2);
        in.centre_velocity = x2::sub(x2::load(v[j0], v[j1]), x2::load(v[i0], v[i1]));
        if (affine) {
          const x2::V3& b = in.branch;
          in.centre_velocity = x2::add(in.centre_velocity, x2::V3{l(0, 0) * b.x + l(0, 1) * b.y + l(0, 2) * b.z,
                                                                  l(1, 0) * b.x + l(1, 1) * b.y + l(1, 2) * b.z,
                                                                  l(2, 0) * b.x + l(2, 1) * b.y + l(2, 2) * b.z});
        }
        in.omega_first = x2::load(w[i0], w[i1]);
        in.omega_second = x2::load(w[j0], w[j1]);
        in.radius_first = x2::v2d{radius[i0], radius[i1]};
        in.radius_second = x2::v2d{radius[j0], radius[j1]};
        in.effective_radius = x2::v2d{pair_constants[pr0].effective_radius, pair_constants[pr1].effective_radius};
        in.tangential_force = x2::load(h0.tangential_force, h1.tangential_force);
        in.previous_normal = x2::load(h0.normal, h1.normal);
        in.previous_overlap = x2::v2d{h0.overlap, h1.overlap};
        if constexpr (k_has_x2) {
          const x2::PairResult r = x2::hertz_mindlin(constants, in, increment_dt);
          const x2::V3 n_cross_f = x2::cross(r.normal, r.force);
          const x2::V3 tf = x2::scale(-(in.radius_first - 0.5 * r.overlap), n_cross_f);
          const x2::V3 ts = x2::scale(-(in.radius_second - 0.5 * r.overlap), n_cross_f);
          const x2::v2d stiffness_d2 = r.normal_stiffness * d2;
          {
            const x2::V3& b = in.branch;
            const x2::v2d terms[13] = {b.x * r.force.x, b.x * r.force.y, b.x * r.force.z, b.y * r.force.x,
                                       b.y * r.force.y, b.y * r.force.z, b.z * r.force.x, b.z * r.force.y,
                                       b.z * r.force.z, r.friction_work, x2::splat(0.0), r.normal_force,
                                       stiffness_d2};
            // Lane q adds to partial sum (touching index parity): lane 0 is even here because
            // the touching pairs are taken two by two from the chunk's first.
            if (lanes == 2) {
              for (int m = 0; m < 13; ++m) sums[m] += terms[m];
            } else {
              for (int m = 0; m < 13; ++m) sums[m][0] += terms[m][0];
            }
          }
          const x2::v2d ratio = r.overlap * x2::v2d{pair_constants[pr0].inverse_min_radius,
                                                    pair_constants[pr1].inverse_min_radius};
          for (int q = 0; q < lanes; ++q) {
            const std::size_t pr = q == 0 ? pr0 : pr1;
            ContactHistory& h = history[pr];
            x2::store(h.tangential_force, r.tangential_force, q);
            x2::store(h.normal, r.normal, q);
            h.overlap = r.overlap[q];
            x2::store(force[pr], r.force, q);
            x2::store(torque_first[pr], tf, q);
            x2::store(torque_second[pr], ts, q);
            const double fn = r.normal_force[q];
            normal_force[pr] = fn;
            acc.touching += 1;
            if (!(ratio[q] <= acc.max_ratio) && !std::isnan(acc.max_ratio)) {
              acc.max_ratio = ratio[q];
              acc.max_pair = static_cast<std::int64_t>(pr);
            }
            std::uint8_t new_flags = k_touching | (r.sliding[q] != 0 ? k_sliding : 0);
            if constexpr (Events) {
              const bool strong = fn > strong_threshold;
              if (strong) new_flags |= k_strong;
              if (!(flags[pr] & k_touching)) {
                tag(pr, {ContactEventKind::created, event_step, event_time, ids[first[pr]], ids[second[pr]], fn,
                         h.normal});
              } else if (strong != ((flags[pr] & k_strong) != 0)) {
                tag(pr, {strong ? ContactEventKind::became_strong : ContactEventKind::became_weak, event_step,
                         event_time, ids[first[pr]], ids[second[pr]], fn, h.normal});
              }
            }
            flags[pr] = new_flags;
          }
        }
      }
      for (int m = 0; m < 13; ++m) {
        cs[0][m] = sums[m][0];
        cs[1][m] = sums[m][1];
      }
      if constexpr (Events) {
        auto& te = acc.tagged_events;
        std::inplace_merge(te.begin(), te.begin() + static_cast<std::ptrdiff_t>(pass1_events), te.end(),
                           [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const auto& [pr, e] : te) acc.events.push_back(e);
      }
    } else
#endif
    {
      auto emit = [&](std::size_t, const ContactEvent& e) { acc.events.push_back(e); };
      for (std::size_t pr = begin; pr < end; ++pr) {
        const std::int32_t i = first[pr];
        const std::int32_t j = second[pr];
        const Vec3 branch = sub3(add3(x[j], offsets[image[pr]]), x[i]);
        const double ri = radius[i];
        const double rj = radius[j];
        const double contact_distance = ri + rj;
        const double d2 = norm2(branch);
        if (d2 >= contact_distance * contact_distance) {
          separate(pr, i, j, emit);
          continue;
        }
        Vec3 centre_velocity = sub3(v[j], v[i]);
        if (affine) centre_velocity = add3(centre_velocity, mul3(l, branch));
        ContactHistory& h = history[pr];
        const detail::PairConstants& pc = pair_constants[pr];
        const contact::ContactKinematics kin =
            contact::make_pair_kinematics(branch, std::sqrt(d2), centre_velocity, w[i], w[j], ri, rj,
                                          pc.effective_radius, pc.effective_mass, increment_dt);
        const ContactOutput out = Model::evaluate(constants, kin, h);
        finish(pr, i, j, branch, d2, kin.normal, kin.overlap, out.force, out.normal_force, out.normal_stiffness,
               out.friction_work, out.damping_work, out.sliding);
      }
    }
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) acc.contact_sum(a, b) = cs[0][3 * a + b] + cs[1][3 * a + b];
    }
    acc.friction_work = cs[0][9] + cs[1][9];
    acc.damping_work = cs[0][10] + cs[1][10];
    acc.normal_force_sum = cs[0][11] + cs[1][11];
    acc.stiffness_sum = cs[0][12] + cs[1][12];
  }

  contact_sum_.setZero();
  step_friction_work_ = 0.0;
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
  const std::int32_t* second_pairs = s.second_pairs.data();
  const Vec3* force = s.force.data();
  const Vec3* torque_first = s.torque_first.data();
  const Vec3* torque_second = s.torque_second.data();

#pragma omp parallel for schedule(static) num_threads(threads_) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    using namespace geom;
    detail::BodyChunk& acc = body_chunks_[c];
    double ks[6] = {0, 0, 0, 0, 0, 0};  // sum m v' (x) v': xx, xy, xz, yy, yz, zz
    double kinetic = 0.0;
    double local_work = 0.0;
    const std::size_t end = std::min(n, (c + 1) * detail::k_body_chunk);
    for (std::size_t b = c * detail::k_body_chunk; b < end; ++b) {
      double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
      for (std::int32_t k = first_begin[b]; k < first_begin[b + 1]; ++k) {
        fx -= force[k].x();
        fy -= force[k].y();
        fz -= force[k].z();
        tx += torque_first[k].x();
        ty += torque_first[k].y();
        tz += torque_first[k].z();
      }
      for (std::int32_t k = second_begin[b]; k < second_begin[b + 1]; ++k) {
        const std::int32_t pr = second_pairs[k];
        fx += force[pr].x();
        fy += force[pr].y();
        fz += force[pr].z();
        tx += torque_second[pr].x();
        ty += torque_second[pr].y();
        tz += torque_second[pr].z();
      }
      Vec3 fb(fx, fy, fz);
      Vec3 tb(tx, ty, tz);
      f[b] = fb;
      t[b] = tb;
      Vec3 vb = v[b];
      Vec3 wb = w[b];
      if (half_dt > 0.0) {
        if (alpha > 0.0) {
          local_work += detail::local_damping(fb, vb, alpha, half_dt);
          local_work += detail::local_damping(tb, wb, alpha, half_dt);
        }
        vb = axpy3(vb, half_dt * im[b], fb);
        wb = axpy3(wb, half_dt * ii[b], tb);
        v[b] = vb;
        w[b] = wb;
      }
      const double m = mass[b];
      const Vec3 mv = scale3(m, vb);
      ks[0] += mv.x() * vb.x();
      ks[1] += mv.x() * vb.y();
      ks[2] += mv.x() * vb.z();
      ks[3] += mv.y() * vb.y();
      ks[4] += mv.y() * vb.z();
      ks[5] += mv.z() * vb.z();
      kinetic += 0.5 * (m * norm2(vb) + inertia[b] * norm2(wb));
    }
    acc.kinetic_sum << ks[0], ks[1], ks[2], ks[1], ks[3], ks[4], ks[2], ks[4], ks[5];
    acc.kinetic_energy = kinetic;
    acc.local_work = local_work;
  }
  kinetic_sum_.setZero();
  kinetic_energy_ = 0.0;
  double work = 0.0;
  for (std::size_t c = 0; c < chunks; ++c) {
    kinetic_sum_ += body_chunks_[c].kinetic_sum;
    kinetic_energy_ += body_chunks_[c].kinetic_energy;
    work += body_chunks_[c].local_work;
  }
  step_local_damping_work_ += work;
}

void Simulation::check_health(bool full_scan) {
  const Particles& p = sys_.particles;
  const ContactStore& s = sys_.contacts;
  if (!(max_overlap_ratio_ <= options_.max_overlap_ratio)) {
    std::ostringstream msg;
    msg << "step " << sys_.step << ": ";
    if (max_overlap_pair_ >= 0) {
      const auto pr = static_cast<std::size_t>(max_overlap_pair_);
      msg << "particles id " << p.id[static_cast<std::size_t>(s.first[pr])] << " and id "
          << p.id[static_cast<std::size_t>(s.second[pr])] << " overlap by " << max_overlap_ratio_
          << " of the smaller radius, above key 'max_overlap_ratio' = " << options_.max_overlap_ratio
          << ": the material is too soft for the load (key 'shear_modulus'), or the time step or loading rate is "
             "too large";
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
