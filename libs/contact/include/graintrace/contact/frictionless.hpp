// The frictionless form of a model (mu = 0): its normal law alone, with no tangential history.
// A contact without friction can hold no tangential force, so every model of the table gives
// f_t = 0 at mu = 0 whatever its tangential law: the incremental models cap their trial force
// at mu f_n = 0, jager slips every spring fully. Frictionless<Model> skips that work and the
// history record altogether (the kernel reads and writes none; dem::Simulation zeroes the
// records when a scene turns frictionless, which is the state the full path reaches after one
// step). The kernel picks it when the law's friction is 0 (SimulationOptions::lean); the force,
// torque, stiffnesses, works and motion are bit-identical to the full model's at mu = 0
// (tests/dem/test_lean.cpp). A frictionless contact counts as sliding whenever it moves
// tangentially, which is where the full models report sliding too.
#pragma once
#include <graintrace/contact/kinematics.hpp>
#include <graintrace/contact/law.hpp>

#include <array>

namespace graintrace::contact {

template <class Model>
struct Frictionless {
  using Constants = typename Model::Constants;
  static constexpr std::array<HistoryField, 0> history_fields = {};
  /// No history: the kernel gives evaluate a record it never reads.
  template <class T>
  struct History {};
  static constexpr int max_lanes = 8;  ///< every model's normal law runs in any pack width

  [[nodiscard]] static Constants prepare(const ContactLaw& law) { return Model::prepare(law); }

  template <class T>
  [[nodiscard]] static ModelOutput<T> evaluate(const Constants& c, const PairKinematics<T>& k, History<T>& /*history*/) {
    using namespace simd;
    const NormalLaw<T> law = Model::normal(c, k);
    const T vn = dot(k.relative_velocity, k.normal);
    const V3<T> vt = axpy(k.relative_velocity, -vn, k.normal);
    ModelOutput<T> out;
    out.tangential_force = zero3<T>();
    out.force = axpy(out.tangential_force, law.force, k.normal);
    out.normal_force = law.force;
    out.normal_stiffness = law.stiffness;
    out.tangential_stiffness = law.tangential_stiffness;
    out.friction_work = splat<T>(0.0);
    out.rescale_work = splat<T>(0.0);
    out.sliding = norm2(vt) > 0.0;
    return out;
  }
};

}  // namespace graintrace::contact
