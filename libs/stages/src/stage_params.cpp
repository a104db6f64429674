#include "graintrace/stages/stage_params.hpp"

#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>

namespace graintrace::stages {

// Ranges are physical bounds, checked wherever parameters are resolved (run, --check, driver).
void declare_engine_params(ParamTable& table, double friction_default) {
  table.string("model", "hertz_mindlin", "contact model: " + contact::model_names())
      .real("shear_modulus", 29.0e9, "Pa", "grain shear modulus G (paper: 29 GPa)", Range::positive(1e12))
      .real("poisson_ratio", 0.15, "1", "grain Poisson ratio (paper: 0.15)", Range::open(-1, 0.5))
      .real("friction", friction_default, "1", "inter-particle friction coefficient mu (paper: 0.6)", Range::non_negative())
      .real("normal_damping_ratio", 0.0, "1", "viscous normal damping, fraction of critical (0: off)", Range::non_negative())
      .real("tangential_damping_ratio", 0.0, "1", "viscous tangential damping, fraction of critical (0: off)",
             Range::non_negative())
      .real("local_damping", 0.0, "1", "Cundall local damping coefficient (0: off)", Range{0, 1, false, true})
      .real("linear_normal_stiffness", 1.0e5, "N m-1", "k_n of the linear model", Range::positive())
      .real("linear_tangential_stiffness", 8.0e4, "N m-1", "k_t of the linear model", Range::positive())
      .real("time_step", 0.0, "s", "time step (0: safety_factor x the critical step)", Range{0, 1, false, true})
      .real("safety_factor", 0.3, "1", "time step / critical step when time_step is 0", Range::positive(1))
      .boolean("force_time_step", false, "accept a time_step above the stable limit")
      .real("skin", 0.2, "1", "Verlet skin as a fraction of the mean radius", Range::positive())
      .real("max_overlap_ratio", 0.05, "1", "blow-up guard: overlap / smaller radius", Range::positive(1))
      .real("strong_force_ratio", 1.0, "1", "a contact is strong above this x the mean normal force", Range::positive())
      .integer("steps", 1000, "", "fixed mode: steps to run", Range::non_negative())
      .real("checkpoint_minutes", 10.0, "min", "wall time between checkpoints (OUTPUT.checkpoint; 0: none)",
              Range::non_negative());
}

void apply_contact_params(const Params& params, dem::System& system, const std::string& friction_key) {
  system.model = params.string("model");
  (void)contact::find_model(system.model);  // bad_input naming the known models
  auto positive = [&](const char* key) {
    const double v = params.real(key);
    if (!(v > 0)) throw bad_input(std::string("key '") + key + "': must be positive, found " + format_real(v));
    return v;
  };
  auto non_negative = [&](const std::string& key) {
    const double v = params.real(key);
    if (!(v >= 0)) throw bad_input("key '" + key + "': must not be negative, found " + format_real(v));
    return v;
  };
  contact::ContactParams& c = system.contact_params;
  c.material.shear_modulus = positive("shear_modulus");
  c.material.poisson_ratio = params.real("poisson_ratio");
  if (!(c.material.poisson_ratio > -1 && c.material.poisson_ratio < 0.5))
    throw bad_input("key 'poisson_ratio': must lie in (-1, 0.5), found " + format_real(c.material.poisson_ratio));
  c.friction = non_negative(friction_key);
  c.normal_damping_ratio = non_negative("normal_damping_ratio");
  c.tangential_damping_ratio = non_negative("tangential_damping_ratio");
  c.linear_normal_stiffness = positive("linear_normal_stiffness");
  c.linear_tangential_stiffness = positive("linear_tangential_stiffness");
}

dem::SimulationOptions simulation_options(const Params& params, int threads) {
  dem::SimulationOptions o;
  o.time_step = params.real("time_step");
  if (!(o.time_step >= 0)) throw bad_input("key 'time_step': must not be negative");
  o.safety_factor = params.real("safety_factor");
  if (!(o.safety_factor > 0 && o.safety_factor <= 1))
    throw bad_input("key 'safety_factor': must lie in (0, 1], found " + format_real(o.safety_factor));
  o.force_time_step = params.boolean("force_time_step");
  o.skin = params.real("skin");
  if (!(o.skin > 0)) throw bad_input("key 'skin': must be positive");
  o.local_damping = params.real("local_damping");
  if (!(o.local_damping >= 0 && o.local_damping < 1)) throw bad_input("key 'local_damping': must lie in [0, 1)");
  o.max_overlap_ratio = params.real("max_overlap_ratio");
  if (!(o.max_overlap_ratio > 0)) throw bad_input("key 'max_overlap_ratio': must be positive");
  o.strong_force_ratio = params.real("strong_force_ratio");
  o.threads = threads;
  return o;
}

}  // namespace graintrace::stages
