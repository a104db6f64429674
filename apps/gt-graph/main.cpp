// gt-graph: conformity of motions with the mean field by graph distance (Eq. 10, Fig. 9) and
// force-chain persistence (Fig. 10) from the snapshots of a triax file -> graph.h5.
#include <spdlog/spdlog.h>

#include <chrono>

#include "graintrace/analysis_io/graph_stage.hpp"
#include "graintrace/core/app.hpp"
#include "graintrace/core/error.hpp"

using namespace graintrace;

int main(int argc, char** argv) {
  const analysis_io::GraphStageOptions d;
  AppSpec spec;
  spec.name = "gt-graph";
  // The optional records of a loading stage's output it reads (the snapshot pairs): gt-run asks gt-triax for them.
  spec.params.reads({"snapshots"});
  spec.summary = "Chi by graph distance and force-chain persistence from triax snapshots (-i triax.h5 -o graph.h5)";
  spec.min_inputs = 1;
  spec.max_inputs = 1;
  spec.params
      .string_list("chi_snapshots", {}, "snapshot pairs for chi, as keys <k> or names <k>a (overrides chi_strains)")
      .real_list("chi_strains", d.chi_strains, "1", "-eps11 of the chi pairs: the pair whose a is nearest each (paper: the start of loading and 0.06; the start "
                 "is the first pair after the start-up transient from rest, gt-triax's 2.5e-5)")
      .integer("max_distance", d.max_distance, "", "chi at hop distances 1..max_distance (paper: 8)", Range::closed(1, 1000))
      .integer("rattler_min_contacts", static_cast<std::int64_t>(d.rattler_min_contacts), "",
               "particles with fewer contacts (iterated) are rattlers, left out of the graph",
               Range::non_negative())
      .boolean("force_chains", d.force_chains, "compute the force-chain persistence (Fig. 10)")
      .string("chain_reference", "", "reference snapshot of the force chains; empty: the 'a' snapshot nearest chain_reference_strain")
      .real("chain_reference_strain", d.chain_reference_strain, "1", "-eps11 of the chain reference (paper: 0.06)", Range::closed(0, 1))
      .string_list("chain_snapshots", {}, "later snapshots compared with the reference; empty: all after it")
      .integer("chain_hop_distance", d.chains.hop_distance, "", "hop distance A_PQ of chain candidates (paper: 6)", Range::closed(1, 1000))
      .real("chain_top_fraction", d.chains.top_fraction, "1", "share of candidates kept as dominant chains (paper: 0.1)", Range{0, 1, true, false})
      .string("chain_hop_count", "hop_distance",
              "numerator of the chain intensity: hop_distance (the paper's A_PQ / F_PQ) or weighted_path");
  return run_app(argc, argv, spec, [](AppContext& context) {
    const auto start = std::chrono::steady_clock::now();
    const Params& p = context.params;
    analysis_io::GraphStageOptions options;
    options.chi_snapshots = p.string_list("chi_snapshots");
    options.chi_strains = p.real_list("chi_strains");
    options.max_distance = static_cast<int>(p.integer("max_distance"));
    if (p.integer("rattler_min_contacts") < 0) throw bad_input("key 'rattler_min_contacts': must not be negative");
    options.rattler_min_contacts = static_cast<std::size_t>(p.integer("rattler_min_contacts"));
    options.force_chains = p.boolean("force_chains");
    options.chain_reference = p.string("chain_reference");
    options.chain_reference_strain = p.real("chain_reference_strain");
    options.chain_snapshots = p.string_list("chain_snapshots");
    options.chains.hop_distance = static_cast<int>(p.integer("chain_hop_distance"));
    options.chains.top_fraction = p.real("chain_top_fraction");
    const std::string& hop_count = p.string("chain_hop_count");
    if (hop_count == "hop_distance") options.chains.hop_count = analysis::ChainHopCount::hop_distance;
    else if (hop_count == "weighted_path") options.chains.hop_count = analysis::ChainHopCount::weighted_path;
    else throw bad_input("key 'chain_hop_count': expected hop_distance or weighted_path, found '" + hop_count + "'");
    const auto result = analysis_io::analyse_triax_graph(context.inputs.front(), options);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    analysis_io::write_graph_file(context.output, result, options, context.provenance, wall);
    spdlog::info("wrote {} ({} chi pairs, {} chain comparisons; {:.2f} s)", context.output.string(), result.chi.size(),
                 result.comparisons.size(), wall);
  });
}
