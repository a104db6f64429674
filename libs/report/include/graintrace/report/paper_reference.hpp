// The reference study's own numbers (paper/contact-transience.tex), typed in once, here and
// nowhere else. gt-report prints each one labelled "paper" beside the value it computes from
// the files; every other number in a report comes from the input files.
//
// Each row says where it was read: table or figure (or the section whose text states it), the
// row and column there, and the line of the .tex. Table values are transcribed as printed
// (Table 2 prints "680." and "548" without a trailing dot; both are read as numbers). Figure
// numbers follow the project's schemas (journal.yaml: Fig. 8, kinematics.yaml: Fig. 7, ...);
// the \label of each figure is given too, because counting the \begin{figure}s of the .tex
// puts fig:scatter and fig:Strong one lower (6 and 7).
#pragma once
#include <array>
#include <string_view>

namespace graintrace::report::paper {

/// One number the paper reports.
struct Value {
  std::string_view id;       ///< stable key used by the report, e.g. "table2.spheres.initial.mean"
  double value;              ///< as printed (a bound is the bound itself)
  std::string_view unit;     ///< "1" dimensionless, "deg", "m", "Pa"
  std::string_view relation; ///< "=" reported value, "<" upper bound, "~" approximate
  std::string_view source;   ///< table / figure / section text
  std::string_view row;      ///< row or quantity there
  std::string_view column;   ///< column (particle shape, ...)
  int tex_line;              ///< line in paper/contact-transience.tex
};

// clang-format off
inline constexpr std::array k_values = {
  // ---- DEM Methods: the scene ----------------------------------------------------------------
  Value{"scene.particles", 6400, "1", "=", "DEM Methods (text)", "particles per assembly", "both", 167},
  Value{"scene.d_min", 0.075e-3, "m", "=", "DEM Methods (text)", "smallest particle size", "both", 165},
  Value{"scene.d_max", 0.28e-3, "m", "=", "DEM Methods (text)", "largest particle size", "both", 165},
  Value{"scene.d50", 0.165e-3, "m", "=", "DEM Methods (text)", "median size D50", "both", 166},
  Value{"scene.void_ratio.spheres", 0.576, "1", "=", "DEM Methods (text)", "void ratio after compaction", "spheres", 169},
  Value{"scene.void_ratio.clusters", 0.706, "1", "=", "DEM Methods (text)", "void ratio after compaction", "sphere-clusters", 169},
  Value{"scene.friction_coefficient", 0.60, "1", "=", "DEM Methods (text)", "inter-particle friction mu", "both", 181},
  Value{"scene.shear_modulus", 29e9, "Pa", "=", "DEM Methods (text)", "particle shear modulus G", "both", 182},
  Value{"scene.poisson_ratio", 0.15, "1", "=", "DEM Methods (text)", "Poisson ratio nu", "both", 182},
  Value{"scene.confining_pressure", 100e3, "Pa", "=", "DEM Methods (text)", "isotropic confining stress", "both", 186},
  Value{"scene.contacts", 8500, "1", "~", "Grain Motions (text)", "contacts in the assembly", "spheres", 503},
  // ---- DEM Methods: quasi-static bounds ------------------------------------------------------
  Value{"dem.inertial_number", 3e-4, "1", "<", "DEM Methods (text)", "inertial number I = gamma_dot sqrt(m/(p d))", "both", 217},
  Value{"dem.kinetic_over_elastic", 0.03, "1", "<", "DEM Methods (text)", "kinetic / elastic energy, throughout", "both", 219},
  Value{"dem.kinetic_over_friction_work_1pct", 0.003, "1", "<", "DEM Methods (text)", "kinetic energy / frictional work per 1 % strain", "both", 221},
  Value{"dem.unbalanced_force_ratio", 0.02, "1", "<", "DEM Methods (text)", "average force imbalance / average contact force", "both", 223},
  // ---- Fig. 3 (fig:stress) ------------------------------------------------------------------
  // "sphere-clusters are considerably stronger ... than the sphere assemblies (peak angles ...
  // of 22.7 and 36.4 respectively)": read as spheres 22.7, clusters 36.4 (clusters stronger).
  Value{"fig3.peak_friction_angle.spheres", 22.7, "deg", "=", "DEM Methods text on Fig. 3 (fig:stress)", "peak friction angle phi", "spheres", 230},
  Value{"fig3.peak_friction_angle.clusters", 36.4, "deg", "=", "DEM Methods text on Fig. 3 (fig:stress)", "peak friction angle phi", "sphere-clusters", 230},
  // ---- Table 1 (table:std1): std of tangential motions / |du_ideal,t| ------------------------
  Value{"table1.small.limit", 1e-4, "1", "=", "Table 1 (table:std1)", "small strains: -eps11 < 0.01 %", "both", 702},
  Value{"table1.small.centers_t.spheres", 7.4, "1", "=", "Table 1 (table:std1)", "small strains, std(du_centers,t)", "spheres", 703},
  Value{"table1.small.centers_t.clusters", 5.4, "1", "=", "Table 1 (table:std1)", "small strains, std(du_centers,t)", "sphere-clusters", 703},
  Value{"table1.small.rigid_t.spheres", 5.9, "1", "=", "Table 1 (table:std1)", "small strains, std(du_rigid,t)", "spheres", 704},
  Value{"table1.small.rigid_t.clusters", 5.4, "1", "=", "Table 1 (table:std1)", "small strains, std(du_rigid,t)", "sphere-clusters", 704},
  Value{"table1.small.roll.spheres", 14.4, "1", "=", "Table 1 (table:std1)", "small strains, std(du_roll)", "spheres", 705},
  Value{"table1.small.roll.clusters", 1.9, "1", "=", "Table 1 (table:std1)", "small strains, std(du_roll)", "sphere-clusters", 705},
  Value{"table1.small.migration_p.spheres", 14.7, "1", "=", "Table 1 (table:std1)", "small strains, std(t_p ds_p)", "spheres", 706},
  Value{"table1.small.migration_p.clusters", 2.4, "1", "=", "Table 1 (table:std1)", "small strains, std(t_p ds_p)", "sphere-clusters", 706},
  Value{"table1.large.centers_t.spheres", 15.4, "1", "=", "Table 1 (table:std1)", "large strains, std(du_centers,t)", "spheres", 709},
  Value{"table1.large.centers_t.clusters", 7.5, "1", "=", "Table 1 (table:std1)", "large strains, std(du_centers,t)", "sphere-clusters", 709},
  Value{"table1.large.rigid_t.spheres", 9.7, "1", "=", "Table 1 (table:std1)", "large strains, std(du_rigid,t)", "spheres", 710},
  Value{"table1.large.rigid_t.clusters", 7.9, "1", "=", "Table 1 (table:std1)", "large strains, std(du_rigid,t)", "sphere-clusters", 710},
  Value{"table1.large.roll.spheres", 39.4, "1", "=", "Table 1 (table:std1)", "large strains, std(du_roll)", "spheres", 711},
  Value{"table1.large.roll.clusters", 5.1, "1", "=", "Table 1 (table:std1)", "large strains, std(du_roll)", "sphere-clusters", 711},
  Value{"table1.large.migration_p.spheres", 40.3, "1", "=", "Table 1 (table:std1)", "large strains, std(t_p ds_p)", "spheres", 712},
  Value{"table1.large.migration_p.clusters", 6.9, "1", "=", "Table 1 (table:std1)", "large strains, std(t_p ds_p)", "sphere-clusters", 712},
  // ---- Fig. 7 (fig:scatter) -----------------------------------------------------------------
  Value{"fig7a.strain", 2.5e-5, "1", "=", "Fig. 7a (fig:scatter)", "-eps11 of the scatter plot", "spheres", 610},
  // ---- Table 2 (table:longevities): elapsed strain d eps11; rates per unit strain -----------
  Value{"table2.spheres.initial.mean", 0.019, "1", "=", "Table 2 (table:longevities)", "initial contacts, mean longevity", "spheres", 793},
  Value{"table2.neighbours.initial.mean", 0.021, "1", "=", "Table 2 (table:longevities)", "initial contacts, mean longevity", "sphere-clusters, neighbors", 793},
  Value{"table2.contacts.initial.mean", 0.012, "1", "=", "Table 2 (table:longevities)", "initial contacts, mean longevity", "sphere-clusters, contacts", 793},
  Value{"table2.spheres.initial.median", 0.0068, "1", "=", "Table 2 (table:longevities)", "initial contacts, median longevity", "spheres", 794},
  Value{"table2.neighbours.initial.median", 0.0041, "1", "=", "Table 2 (table:longevities)", "initial contacts, median longevity", "sphere-clusters, neighbors", 794},
  Value{"table2.contacts.initial.median", 0.0031, "1", "=", "Table 2 (table:longevities)", "initial contacts, median longevity", "sphere-clusters, contacts", 794},
  Value{"table2.spheres.subsequent.mean", 0.0016, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, mean longevity", "spheres", 797},
  Value{"table2.neighbours.subsequent.mean", 0.021, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, mean longevity", "sphere-clusters, neighbors", 797},
  Value{"table2.contacts.subsequent.mean", 0.0020, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, mean longevity", "sphere-clusters, contacts", 797},
  Value{"table2.spheres.subsequent.median", 0.00018, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, median longevity", "spheres", 798},
  Value{"table2.neighbours.subsequent.median", 0.0024, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, median longevity", "sphere-clusters, neighbors", 798},
  Value{"table2.contacts.subsequent.median", 0.00022, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, median longevity", "sphere-clusters, contacts", 798},
  Value{"table2.spheres.creation_rate", 680, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, creation rate", "spheres", 799},
  Value{"table2.neighbours.creation_rate", 433, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, creation rate", "sphere-clusters, neighbors", 799},
  Value{"table2.contacts.creation_rate", 545, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, creation rate", "sphere-clusters, contacts", 799},
  Value{"table2.spheres.separation_rate", 680, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, separation rate", "spheres", 800},
  Value{"table2.neighbours.separation_rate", 433, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, separation rate", "sphere-clusters, neighbors", 800},
  Value{"table2.contacts.separation_rate", 548, "1", "=", "Table 2 (table:longevities)", "subsequent contacts, separation rate", "sphere-clusters, contacts", 800},
  // ---- Fig. 8 (fig:Strong): persistently strong fraction, reference -eps11 = 0.01 -----------
  Value{"fig8.reference_strain", 0.01, "1", "=", "Fig. 8 (fig:Strong)", "reference strain -eps11", "both", 898},
  Value{"fig8.fraction_at_0.01.spheres", 0.42, "1", "=", "Persistence of Strong Contacts (text on Fig. 8)", "fraction still strong after d eps11 = 0.01", "spheres", 903},
  Value{"fig8.fraction_at_0.1.spheres", 0.075, "1", "=", "Persistence of Strong Contacts (text on Fig. 8)", "fraction still strong after d eps11 = 0.10", "spheres", 907},
  // ---- Fig. 9 (eq:conformance): std(chi) by hop distance, start of loading ------------------
  Value{"fig9.std_chi_d1.spheres", 1.56, "1", "=", "Conformity of movements (text on Fig. 9)", "std(chi) at distance 1, eps11 = 0", "spheres", 1023},
  Value{"fig9.std_chi_d8.spheres", 0.37, "1", "=", "Conformity of movements (text on Fig. 9)", "std(chi) at distance 8, eps11 = 0", "spheres", 1023},
  Value{"fig9.std_chi_d1.clusters", 0.46, "1", "=", "Conformity of movements (text on Fig. 9)", "std(chi) at distance 1, eps11 = 0", "sphere-clusters", 1035},
  Value{"fig9.std_chi_d5plus.clusters", 0.16, "1", "<", "Conformity of movements (text on Fig. 9)", "std(chi) at distances >= 5, eps11 = 0", "sphere-clusters", 1042},
  Value{"fig9.later_strain", 0.06, "1", "=", "Conformity of movements (text on Fig. 9)", "second strain -eps11 of Fig. 9", "both", 994},
  // ---- Fig. 10 (eq:ChainsPersist): Spearman rho of dominant chains, reference -eps11 = 6 % --
  Value{"fig10.reference_strain", 0.06, "1", "=", "Fig. 10 (eq:ChainsPersist)", "reference strain -eps11", "both", 1131},
  Value{"fig10.rho_at_0.001", 0.6, "1", "<", "Persistence of force chains (text on Fig. 10)", "rho after d eps11 = 0.1 % (\"0.6 (or less)\")", "both", 1150},
  Value{"fig10.rho_at_0.01", 0.0, "1", "~", "Persistence of force chains (text on Fig. 10)", "rho after d eps11 >= 1 % (\"nearly reduced to zero\")", "both", 1146},
};
// clang-format on

/// The row `id`; throws std::out_of_range naming it when absent (a typo in the report code).
[[nodiscard]] const Value& value(std::string_view id);

}  // namespace graintrace::report::paper
