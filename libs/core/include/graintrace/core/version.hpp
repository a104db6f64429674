// The build's version: `git describe --always --dirty --tags` taken at build time.
#pragma once
namespace graintrace {
/// Version string of this build, e.g. "v0.1-3-gabc123-dirty"; "unknown" outside git.
[[nodiscard]] const char* version();
}  // namespace graintrace
