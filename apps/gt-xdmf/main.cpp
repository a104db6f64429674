// gt-xdmf: an XDMF 3 file (plus a small sidecar HDF5) that lets ParaView open a triax file's
// snapshots as time steps: particles with radius, velocity, angular velocity and id, contacts
// as lines carrying their forces, the cell as an outline; the final state is the last time
// step. Also writes <stem>_paraview.py, a pvpython script that opens it (spheres sized by
// radius, contacts coloured by normal force). The triax file is referenced in place (relative
// path), never modified; see libs/report/include/graintrace/report/xdmf.hpp for moving folders.
#include <spdlog/spdlog.h>

#include "graintrace/core/app.hpp"
#include "graintrace/report/xdmf.hpp"

using namespace graintrace;

int main(int argc, char** argv) {
  AppSpec spec;
  spec.name = "gt-xdmf";
  // The optional records of a loading stage's output it reads (the snapshots; the final state always): gt-run asks gt-triax for them.
  spec.params.reads({"snapshots"});
  spec.summary = "ParaView sidecar for a triax file's snapshots (-i triax.h5 -o triax.xdmf; writes triax.xdmf.h5 and triax_paraview.py too)";
  spec.min_inputs = 1;
  spec.max_inputs = 1;
  spec.params.string("time_value", "time", "ParaView time of a snapshot: time (s) or strain (-eps11)");
  return run_app(argc, argv, spec, [](AppContext& context) {
    report::XdmfOptions options;
    options.time_value = context.params.string("time_value");
    const auto summary = report::write_xdmf(context.inputs.front(), context.output, options, context.provenance);
    spdlog::info("wrote {}, {} and {}: {} time steps{}, {} contacts ({} drawn to a periodic image){}",
                 context.output.string(), summary.sidecar.string(), summary.script.string(), summary.snapshots,
                 summary.final_state ? " (the last is the final state)" : "", summary.contacts, summary.image_nodes,
                 summary.member_spheres ? "; particles drawn as their member spheres" : "");
  });
}
