// gt-kinematics: contact motions over the snapshot pairs of a triax file, normalised by the
// mean-field tangential motion (paper, Table 1 and Fig. 7) -> kinematics.h5.
#include <spdlog/spdlog.h>

#include <chrono>

#include "graintrace/analysis_io/kinematics_stage.hpp"
#include "graintrace/core/app.hpp"
#include "graintrace/core/error.hpp"

using namespace graintrace;

int main(int argc, char** argv) {
  const analysis::MotionStatisticsOptions d;
  AppSpec spec;
  spec.name = "gt-kinematics";
  // The optional records of a loading stage's output it reads (the snapshot pairs and the contact tracks): gt-run asks gt-triax for them.
  spec.params.reads({"snapshots", "tracks"});
  spec.summary = "Contact motions over snapshot pairs: Table 1 statistics and Fig. 7 (-i triax.h5 -o kinematics.h5)";
  spec.min_inputs = 1;
  spec.max_inputs = 1;
  spec.params.real("latitude_min", d.latitude_min_deg, "deg", "temperate zone, lower latitude (paper: 20)", Range::closed(0, 90))
      .real("latitude_max", d.latitude_max_deg, "deg", "temperate zone, upper latitude (paper: 70)", Range::closed(0, 90))
      .boolean("temperate_filter", d.temperate_filter, "keep only contacts in the temperate zone")
      .real("small_strain_limit", 1e-4, "1",
            "-eps11 at a pair's midpoint below which it is a small-strain pair (paper: 0.01 %)", Range::positive(1))
      .real("transient_strain", 1e-5, "1",
            "-eps11 at a pair's midpoint below which it lies in the start-up transient (the first increment from rest) "
            "and is not pooled into Table 1",
            Range::non_negative(1))
      .real("histogram_min", d.histogram_min, "1", "xi1 histogram, lower edge (normalised by |du_ideal,t|)")
      .real("histogram_max", d.histogram_max, "1", "xi1 histogram, upper edge")
      .integer("histogram_bins", static_cast<std::int64_t>(d.histogram_bins), "", "xi1 histogram bins", Range::closed(1, 1e6))
      .integer("max_scatter_points", 5000, "", "(xi1, xi2) points of du_centers,t kept per pair (Fig. 7a)", Range::non_negative())
      .string("rolling_convention", "geometric", "sign of Eq. 6's rotation term: geometric (libs/analysis default) or as_printed")
      .string_list("pairs", {}, "pair keys <k> to analyse (snapshots <k>a, <k>b); empty: all");
  return run_app(argc, argv, spec, [](AppContext& context) {
    const auto start = std::chrono::steady_clock::now();
    const Params& p = context.params;
    analysis_io::KinematicsStageOptions options;
    auto& s = options.statistics;
    s.latitude_min_deg = p.real("latitude_min");
    s.latitude_max_deg = p.real("latitude_max");
    s.temperate_filter = p.boolean("temperate_filter");
    s.histogram_min = p.real("histogram_min");
    s.histogram_max = p.real("histogram_max");
    if (!(s.latitude_min_deg >= 0 && s.latitude_max_deg <= 90 && s.latitude_min_deg <= s.latitude_max_deg))
      throw bad_input("key 'latitude_min': need 0 <= latitude_min <= latitude_max <= 90");
    if (!(s.histogram_max > s.histogram_min)) throw bad_input("key 'histogram_max': must exceed histogram_min");
    if (p.integer("histogram_bins") < 1) throw bad_input("key 'histogram_bins': must be at least 1");
    if (p.integer("max_scatter_points") < 0) throw bad_input("key 'max_scatter_points': must not be negative");
    s.histogram_bins = static_cast<std::size_t>(p.integer("histogram_bins"));
    s.max_scatter_points = static_cast<std::size_t>(p.integer("max_scatter_points"));
    options.small_strain_limit = p.real("small_strain_limit");
    options.transient_strain = p.real("transient_strain");
    const std::string& rolling = p.string("rolling_convention");
    if (rolling == "geometric") options.rolling = analysis::RollingConvention::geometric;
    else if (rolling == "as_printed") options.rolling = analysis::RollingConvention::as_printed;
    else throw bad_input("key 'rolling_convention': expected geometric or as_printed, found '" + rolling + "'");
    options.pairs = p.string_list("pairs");
    const auto result = analysis_io::analyse_triax_kinematics(context.inputs.front(), options);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    analysis_io::write_kinematics_file(context.output, result, options, context.provenance, wall);
    spdlog::info("wrote {} ({} pairs: {} small-strain, {} large-strain; {:.2f} s)", context.output.string(),
                 result.pairs.size(), result.small_pairs, result.large_pairs, wall);
  });
}
