// gt-run: the Make-style pipeline driver. Reads a manifest (docs/manifest.md), validates it
// and every stage's params against its program before anything runs, then runs the stale
// stages, printing each command line. With --emit-makefile it writes the same plan as a GNU
// Makefile instead (docs/make.md). Exit codes: 0 success, 2 bad manifest or options (or
// a stage's 2), 3/4 a stage's numerical or I/O failure, 1 another stage failure, 130/143
// interrupted by SIGINT/SIGTERM.
#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>

#include "graintrace/core/error.hpp"
#include "graintrace/core/log.hpp"
#include "graintrace/core/version.hpp"
#include "graintrace/io/atomic.hpp"
#include "graintrace/pipeline/pipeline.hpp"

int main(int argc, char** argv) {
  using namespace graintrace;
  CLI::App cli("Run a graintrace pipeline manifest, Make-style: only stale stages run.", "gt-run");
  std::string manifest_path, run_dir, log_level = "info";
  pipeline::RunOptions options;
  cli.set_version_flag("--version", std::string("gt-run ") + version());
  cli.add_option("manifest", manifest_path, "pipeline manifest (YAML)")->required();
  cli.add_option("--run-dir", run_dir, "run folder (default: the manifest's run_dir)");
  cli.add_flag("--dry-run", options.dry_run, "list the stages that would run, with command lines; run nothing");
  cli.add_flag("--explain", options.explain, "say for every stage why it would run or that it is up to date; run nothing");
  cli.add_option("--only", options.only, "run just this stage (repeatable; a stage name covers all its branches)")
      ->allow_extra_args(false);
  cli.add_option("--until", options.until, "run this stage and everything upstream of it (repeatable)")
      ->allow_extra_args(false);
  cli.add_flag("--force", options.force, "rerun the selected stages even when up to date");
  cli.add_option("-j,--jobs", options.jobs, "run up to N independent stages at once")->check(CLI::PositiveNumber);
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error or off");
  bool emit_makefile = false;
  std::string makefile_path;
  auto* emit = cli.add_flag("--emit-makefile", emit_makefile,
                            "write a GNU Makefile for the plan (docs/make.md) and the stages' parameter files; run nothing");
  cli.add_option("-o,--output", makefile_path, "with --emit-makefile: the Makefile to write (default: stdout)")
      ->needs(emit);
  for (const char* name : {"--dry-run", "--explain", "--only", "--until", "--force", "--jobs"})
    emit->excludes(cli.get_option(name));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);
    return rc == 0 ? 0 : static_cast<int>(ExitCode::bad_input);
  }
  try {
    setup_logging("gt-run", log_level, "");
    const auto manifest = pipeline::load_manifest(manifest_path);
    const auto plan = pipeline::make_plan(manifest, run_dir.empty() ? manifest.run_dir : std::filesystem::path(run_dir),
                                          pipeline::executable_dir());
    if (emit_makefile) {
      std::vector<std::string> command{"gt-run", manifest_path};
      if (!run_dir.empty()) command.insert(command.end(), {"--run-dir", run_dir});
      command.emplace_back("--emit-makefile");
      if (!makefile_path.empty()) command.insert(command.end(), {"-o", makefile_path});
      std::ostringstream text;
      pipeline::write_makefile(plan, manifest_path, pipeline::command_line_text(command), text);
      const auto written = pipeline::write_params_files(plan);
      if (makefile_path.empty()) {
        std::cout << text.str() << std::flush;
      } else {
        io::write_text_atomically(makefile_path, text.str());
        std::cerr << "gt-run: wrote " << makefile_path << " (" << plan.stages.size() << " stage rule(s), " << written
                  << " parameter file(s) written)\n";
      }
      return 0;
    }
    return pipeline::run_plan(plan, options, std::cout, std::cerr);
  } catch (const Error& e) {
    std::cout.flush();
    std::cerr << e.what() << "\n";
    if (e.code() == ExitCode::bad_input) std::cerr << "gt-run: nothing was run\n";
    return static_cast<int>(e.code());
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "gt-run: " << e.what() << "\n";
    return static_cast<int>(ExitCode::io);
  } catch (const std::exception& e) {
    std::cerr << "gt-run: internal error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::failure);
  }
}
