#include "graintrace/stages/stage_params.hpp"

#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>

#include <limits>
#include <map>

#include <spdlog/spdlog.h>

namespace graintrace::stages {

// Ranges are physical bounds, checked wherever parameters are resolved (run, --check, driver);
// the contact-law ones come from the registry rows.
void declare_engine_params(ParamTable& table) {
  table.string("model", "hertz_mindlin", "contact model: " + contact::model_names()).inherited();
  for (const contact::LawParam& p : contact::law_parameters()) {
    const std::string name(p.name);
    const std::string unit(p.unit);
    const Range range{p.min, p.max, p.min_open, p.max_open};
    switch (p.kind) {
      case contact::LawParamKind::real:
        table.real(name, p.default_value, unit, std::string(p.description), range);
        break;
      case contact::LawParamKind::integer:
        table.integer(name, static_cast<std::int64_t>(p.default_value), unit, std::string(p.description), range);
        break;
      case contact::LawParamKind::boolean: table.boolean(name, p.default_value != 0.0, std::string(p.description)); break;
    }
    table.inherited();
  }
  table.boolean("contact_override", false, "accept a contact law that differs from the input's")
      .real("local_damping", 0.0, "1", "Cundall local damping coefficient (0: off)", Range{0, 1, false, true})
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

void declare_triaxial_loading_params(ParamTable& table) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  table.real("target_pressure", 100.0e3, "Pa", "mean stress held (paper: 100 kPa)", Range::positive(1e9))
      .real("inertial_number", 2.7e-4, "1",
            "target I = gamma_dot sqrt(m/(p d)) with d = D50, gamma_dot taken as 1.5 |eps_dot_11| (paper: < 3e-4; "
            "aimed 10 % below it because dilatancy widens |L11 - L33| beyond 1.5 |L11| and p flickers: a run aimed "
            "at 3e-4 peaked at 3.09e-4)",
            Range::positive(1))
      .real("axial_strain_rate", 0.0, "s-1", "|L11| given directly (0: from inertial_number)", Range::non_negative(1e3))
      .real("final_strain", 0.46, "1",
            "stop at this -eps11, counted from the input state: a continuation loads this much further "
            "(paper: about 0.46)",
            Range::open(0, 1))
      .real("relaxation_time", 2.0e-6, "s", "servo: time over which the p error is removed", Range::positive())
      .real("max_lateral_rate", 100.0, "s-1", "servo: bound on the feedback part of L22 = L33", Range::positive())
      .real("bound_inertial_number", 3.0e-4, "1", "quasi-static check: max I (paper: < 3e-4)", Range::positive())
      .real("bound_kinetic_over_elastic", 0.03, "1", "quasi-static check: max kinetic / elastic energy (paper: < 3 %)",
            Range::positive())
      .real("bound_kinetic_over_friction_work", 0.003, "1",
            "quasi-static check: max kinetic energy / frictional work per strain_window (paper: < 0.3 % per 1 %)",
            Range::positive())
      .real("bound_unbalanced_force_ratio", 0.02, "1",
            "quasi-static check: mean unbalanced force / mean contact force (paper: < 2 %)", Range::positive())
      .real("strain_window", 0.01, "1", "quasi-static check: the axial strain window of the friction-work bound",
            Range::positive(1))
      .integer("series_interval", 1000, "", "steps between diagnostics rows", Range::closed(1, inf))
      .real_list("snapshot_strains",
                 {0.0, 2.5e-5, 5.0e-5, 7.5e-5, 0.01, 0.02, 0.04, 0.06, 0.061, 0.07, 0.1, 0.2, 0.3, 0.4}, "1",
                 "-eps11 at which snapshot pairs are taken (paper: small strains after the first increment and below "
                 "0.01 %, Fig. 7 at 0.0025 %; large from 1 % to 40 %; 0 and 6 % for chi; 6 % + 0.1 % and + 1 % for "
                 "Fig. 10)",
                 Range::non_negative(1))
      .real("snapshot_increment", 1.0e-5, "1", "-eps11 between the two snapshots of a pair", Range::positive(1))
      .integer("max_steps", 100000000, "", "refuse (exit 2) a loading estimated to need more steps than this",
               Range::closed(1, inf));
}

void apply_contact_law(const Params& params, const std::optional<contact::ContactLaw>& input_law,
                       const std::string& input, dem::System& system) {
  const bool override_law = params.boolean("contact_override");
  const std::string model = params.has("model") ? params.string("model") : input_law ? input_law->model : "hertz_mindlin";
  (void)contact::find_model(model);  // bad_input naming the known models
  if (input_law && model != input_law->model && !override_law) {
    throw bad_input("key 'model': '" + model + "' differs from the contact model '" + input_law->model + "' of " +
                    input + " (set contact_override: true to change it)");
  }
  // The given values, then the input's for the rest of the model's parameters.
  std::map<std::string, double, std::less<>> values;
  for (const contact::LawParam& p : contact::law_parameters()) {
    const std::string name(p.name);
    if (!params.has(name)) continue;
    double value = 0.0;
    switch (p.kind) {
      case contact::LawParamKind::real: value = params.real(name); break;
      case contact::LawParamKind::integer: value = static_cast<double>(params.integer(name)); break;
      case contact::LawParamKind::boolean: value = params.boolean(name) ? 1.0 : 0.0; break;
    }
    if (input_law && input_law->has(name) && input_law->value(name) != value && !override_law) {
      throw bad_input("key '" + name + "': " + format_real(value) + " differs from " + format_real(input_law->value(name)) +
                      " in the contact law of " + input + " (set contact_override: true to change it)");
    }
    values[name] = value;
  }
  if (input_law) {
    for (const contact::LawParam& p : contact::model_law_parameters(contact::find_model(model))) {
      if (values.count(p.name) == 0 && input_law->has(p.name)) values[std::string(p.name)] = input_law->value(p.name);
    }
  }
  system.set_law(contact::make_law(model, values, params.source()));
}

void seed_contacts(dem::System& system, const std::vector<dem::ContactRecord>& records,
                   const std::optional<contact::ContactLaw>& input_law) {
  if (records.empty()) return;
  if (!input_law || input_law->model == system.law.model) {
    dem::restore_contacts(system, records);
    return;
  }
  spdlog::warn("contact model changed from {} to {}: the {} contacts of the input start with no tangential history",
               input_law->model, system.law.model, records.size());
  const std::size_t width = contact::k_models[contact::find_model(system.law.model)].history_width;
  std::vector<dem::ContactRecord> fresh = records;
  for (dem::ContactRecord& r : fresh) {
    r.history.assign(width, 0.0);
    r.overlap = 0.0;  // the model sees a first touch
  }
  dem::restore_contacts(system, fresh);
}

dem::SimulationOptions simulation_options(const Params& params, int threads, bool adapt_threads) {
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
  o.adapt_threads = adapt_threads;
  return o;
}

}  // namespace graintrace::stages
