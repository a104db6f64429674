// gt-journal's work (paper, "Contact Longevity", Table 2, and "Persistence of Strong
// Contacts", Fig. 8): stream a triax file's contact journal into analysis::JournalAnalyzer
// and write the longevities, rates and strong persistence as a graintrace.journal file
// (data_schema/journal.yaml).
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>

#include "graintrace/analysis/journal.hpp"
#include "graintrace/core/app.hpp"

namespace graintrace::analysis_io {

/// Settings of the journal stage.
struct JournalStageOptions {
  analysis::JournalOptions analysis;  ///< the algorithm's settings
  std::size_t chunk_rows = 65536;     ///< journal rows read per block
};

/// Opens `triax_path` (checked as graintrace.triax) and analyses its journal: initial
/// contacts from /journal/initial at ε11 = 0 (the start of loading by the schema's strain
/// definition), events in blocks, and the end of loading at the final state's ε11 (or the
/// last event's, if that is further).
[[nodiscard]] analysis::JournalResult analyse_triax_journal(const std::filesystem::path& triax_path,
                                                            const JournalStageOptions& options);

/// Writes the result as a graintrace.journal file.
void write_journal_file(const std::filesystem::path& path, const analysis::JournalResult& result,
                        const JournalStageOptions& options, const Provenance& provenance, double wall_seconds);

}  // namespace graintrace::analysis_io
