// A single contact driven by prescribed motion, for the contact-model tests: keeps the model's
// history record and the previous normal and overlap as the kernel does, and steps the model
// with the kinematics of a pair (scalar path).
#pragma once
#include <graintrace/contact/registry.hpp>
#include <graintrace/geom/shape.hpp>

#include <cmath>

namespace graintrace::contact::testing {

inline constexpr double k_radius = 0.0825e-3;  // m, D50 / 2 of the paper

/// The paper's law for `model` with `given` parameter values.
[[nodiscard]] inline ContactLaw law(std::string_view model, std::map<std::string, double, std::less<>> given = {}) {
  return make_law(model, given, "test");
}

template <class Model>
struct Driver {
  typename Model::Constants c;
  typename Model::template History<double> history{};
  Vec3 previous_normal = Vec3::Zero();
  double previous_overlap = 0.0;
  double r1 = k_radius;
  double r2 = k_radius;

  explicit Driver(const ContactLaw& law) : c(Model::prepare(law)) {}

  /// One step with branch l (m), relative centre velocity (m/s), spins (rad/s) and dt (s).
  ModelOutput<double> step(const Vec3& branch, const Vec3& centre_velocity, const Vec3& spin1, const Vec3& spin2,
                           double dt) {
    const double m1 = geom::sphere_mass(r1);
    const double m2 = geom::sphere_mass(r2);
    const PairKinematics<double> k = make_kinematics(branch, centre_velocity, spin1, spin2, r1, r2, m1, m2, dt,
                                                     previous_normal, previous_overlap);
    const ModelOutput<double> out = Model::evaluate(c, k, history);
    previous_normal = to_vec3(k.normal);
    previous_overlap = k.overlap;
    return out;
  }
  /// A pair along +z at overlap delta whose second body moves by du (m) along `direction` (unit, in x-y).
  ModelOutput<double> move(double delta, double du, const Vec3& direction = Vec3(1, 0, 0)) {
    const Vec3 branch(0.0, 0.0, r1 + r2 - delta);
    const double dt = 1e-9;
    return step(branch, (du / dt) * direction, Vec3::Zero(), Vec3::Zero(), dt);
  }
  [[nodiscard]] double effective_radius() const { return r1 * r2 / (r1 + r2); }
};

}  // namespace graintrace::contact::testing
