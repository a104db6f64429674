// Parameters the simulation programs share (the contact law, integrator, blow-up guards),
// declared once so gt-compact and gt-triax spell, default and document them alike. The
// contact-law parameters come from the registry rows (contact::law_parameters) and are
// inherited: not given, they take the value of the input's contact law (a state file records
// it), else the row's default; given and different from the input's, the stage refuses unless
// contact_override is true.
#pragma once
#include <graintrace/core/params.hpp>
#include <graintrace/dem/simulation.hpp>
#include <graintrace/dem/system.hpp>

#include <optional>
#include <string>

namespace graintrace::stages {

/// Declares model and every contact-law parameter (inherited), contact_override, the
/// integrator parameters, and the fixed-mode `steps` and `checkpoint_minutes` that both
/// simulation stages take.
void declare_engine_params(ParamTable& table);
/// Declares what a triaxial loading at constant p takes wherever it runs (gt-triax, and
/// gt-lammps for LAMMPS): target_pressure, inertial_number or axial_strain_rate, final_strain,
/// the lateral servo's relaxation_time and max_lateral_rate, the paper's four quasi-static
/// bounds and their strain_window, series_interval, snapshot_strains, snapshot_increment and
/// max_steps. Each engine adds its own keys.
void declare_triaxial_loading_params(ParamTable& table);
/// The contact law from the parameters and the input's law (`input_law`, from the file named
/// `input`), set on `system` (System::set_law). Throws bad_input ("key '...'") for an
/// impossible value or a change of the input's law without contact_override.
void apply_contact_law(const Params& params, const std::optional<contact::ContactLaw>& input_law,
                       const std::string& input, dem::System& system);
/// Seed the system's contacts from the scene's records. When the law's model differs from the
/// one the file was made with (contact_override), the records' history cannot be carried over:
/// the contacts start as first touches of the new model (logged).
void seed_contacts(dem::System& system, const std::vector<dem::ContactRecord>& records,
                   const std::optional<contact::ContactLaw>& input_law);
/// Kernel options from the parameters; `threads` and `adapt_threads` (not --fixed-threads) from the
/// command line.
[[nodiscard]] dem::SimulationOptions simulation_options(const Params& params, int threads, bool adapt_threads = true);

}  // namespace graintrace::stages
