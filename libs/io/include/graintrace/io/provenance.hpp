// Provenance groups in every output: /provenance (what defines the result) and
// /provenance/run (what varies between runs: command line, host, times). See data_schema/common.yaml.
#pragma once
#include "graintrace/core/app.hpp"
#include "graintrace/io/h5.hpp"

namespace graintrace::io {

/// Writes /provenance, /provenance/inputs/<k> and /provenance/run: `wall_seconds` and
/// `cpu_seconds` the stage took (a resumed stage passes its totals over every run, see
/// stages::Checkpointer; the default CPU time is this process's).
void write_provenance(const Group& root, const Provenance& provenance, double wall_seconds,
                      double cpu_seconds = process_cpu_seconds());
/// Reads them back (run fields included).
[[nodiscard]] Provenance read_provenance(const Group& root);

}  // namespace graintrace::io
