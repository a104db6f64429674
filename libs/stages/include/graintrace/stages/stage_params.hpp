// Parameters the simulation programs share (contact model and material, integrator, blow-up
// guards), declared once so gt-compact and gt-triax spell, default and document them alike.
#pragma once
#include <graintrace/core/params.hpp>
#include <graintrace/dem/simulation.hpp>
#include <graintrace/dem/system.hpp>

namespace graintrace::stages {

/// Declares model, shear_modulus, poisson_ratio, friction (with `friction_default`),
/// damping and integrator parameters, and the fixed-mode `steps` and `checkpoint_minutes`
/// that both simulation stages take.
void declare_engine_params(ParamTable& table, double friction_default);
/// Applies the model and material parameters to a System; throws bad_input ("key '...'") for
/// impossible values.
void apply_contact_params(const Params& params, dem::System& system, const std::string& friction_key = "friction");
/// Kernel options from the parameters; `threads` from the command line.
[[nodiscard]] dem::SimulationOptions simulation_options(const Params& params, int threads);

}  // namespace graintrace::stages
