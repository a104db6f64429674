// The plan as a GNU Makefile (docs/make.md): `gt-run MANIFEST --emit-makefile`. One rule per
// planned stage (sweep branches included) whose targets are the stage's outputs (a grouped
// `&:` rule when there are several), whose prerequisites are its inputs, its resolved
// parameter file and its program, and whose recipe is the argv the driver runs (without
// --fingerprint, which only the driver's lock file knows). Parameter files are content
// addressed: write_params_files rewrites a stage's params.yaml only when its text changed, so
// re-emitting after a manifest edit reruns exactly the stages whose parameters changed and
// their consumers; the Makefile also holds a rule that recreates a missing one.
#pragma once
#include <ostream>
#include <string>

#include "graintrace/pipeline/plan.hpp"

namespace graintrace::pipeline {

/// `path` as a word of a make rule line (targets, prerequisites): spaces escaped, `$`
/// doubled, `#` escaped, `=` spelled $(gt_eq). Throws bad_input naming `what` for characters
/// a make rule cannot hold (`:` `;` `%` `*` `?` `[` `]` `\`, newline, tab).
[[nodiscard]] std::string make_rule_word(const std::string& path, const std::string& what);

/// `argv` as one make recipe line: shell-quoted (command_line_text), `$` doubled.
[[nodiscard]] std::string make_recipe_line(const std::vector<std::string>& argv);

/// Writes the Makefile of `plan` to `out`; `manifest` and `command` go into its header.
/// Throws bad_input (one line naming the stage and path) for paths make cannot hold.
void write_makefile(const Plan& plan, const std::string& manifest, const std::string& command, std::ostream& out);

/// Writes each stage's params.yaml (creating its folder) where the file is missing or its
/// text differs; returns how many were written.
std::size_t write_params_files(const Plan& plan);

}  // namespace graintrace::pipeline
