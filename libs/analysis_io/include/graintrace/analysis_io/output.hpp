// Writing an analysis output: an atomic temporary, the kind stamp and /h5md (io::stamp), the
// caller's datasets, /provenance, then the rename. A failure leaves the previous output alone.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "graintrace/core/app.hpp"
#include "graintrace/io/h5.hpp"

namespace graintrace::analysis_io {

/// Writes `path` as a file of schema `kind` whose content `body` writes under the root.
void write_output_file(const std::filesystem::path& path, const std::string& kind, const Provenance& provenance,
                       double wall_seconds, const std::function<void(const io::Group& root)>& body);

/// Writes a 1-D float64 dataset.
void write_reals(const io::Group& group, const std::string& name, const std::vector<double>& values,
                 const std::string& unit);
/// Writes a 1-D int64 dataset.
void write_integers(const io::Group& group, const std::string& name, const std::vector<std::int64_t>& values,
                    const std::string& unit);

}  // namespace graintrace::analysis_io
