// gt-xdmf: an XDMF 3 file (plus a small sidecar HDF5) that lets ParaView open a triax file's
// snapshots as time steps: particles with radius, velocity, angular velocity and id, contacts
// as lines carrying their forces. The triax file is referenced in place, never modified.
#include <spdlog/spdlog.h>

#include "graintrace/core/app.hpp"
#include "graintrace/report/xdmf.hpp"

using namespace graintrace;

int main(int argc, char** argv) {
  AppSpec spec;
  spec.name = "gt-xdmf";
  spec.summary = "ParaView sidecar for a triax file's snapshots (-i triax.h5 -o triax.xdmf; writes triax.xdmf.h5 too)";
  spec.min_inputs = 1;
  spec.max_inputs = 1;
  spec.params.string("time_value", "time", "ParaView time of a snapshot: time (s) or strain (-eps11)");
  return run_app(argc, argv, spec, [](AppContext& context) {
    report::XdmfOptions options;
    options.time_value = context.params.string("time_value");
    const auto summary = report::write_xdmf(context.inputs.front(), context.output, options, context.provenance);
    spdlog::info("wrote {} and {}: {} snapshots, {} contacts ({} drawn to a periodic image)", context.output.string(),
                 summary.sidecar.string(), summary.snapshots, summary.contacts, summary.image_nodes);
  });
}
