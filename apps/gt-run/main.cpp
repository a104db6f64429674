// gt-run: the Make-style pipeline driver. Reads a manifest (docs/manifest.md), validates it
// and every stage's params against its program before anything runs, then runs the stale
// stages, printing each command line. With --emit-makefile it writes the same plan as a GNU
// Makefile instead (docs/make.md); with --executor slurm each stale stage is a SLURM batch
// job (docs/cluster.md), and --status shows the stages and their jobs. Exit codes: 0 success, 2 bad manifest or options (or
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
  auto* manifest_option = cli.add_option("manifest", manifest_path, "pipeline manifest (YAML)");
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
  cli.add_option("--executor", options.executor, "where stages run: local (child processes) or slurm (batch jobs, docs/cluster.md)")
      ->check(CLI::IsMember({"local", "slurm"}));
  cli.add_option("--sbatch-arg", options.sbatch_args,
                 "with --executor slurm: an extra sbatch argument for every job, e.g. --sbatch-arg=--partition=short (repeatable)")
      ->allow_extra_args(false);
  double poll_seconds = 5.0;
  cli.add_option("--poll-interval", poll_seconds, "with --executor slurm: seconds between squeue polls (default 5)")
      ->check(CLI::Range(0.1, 3600.0));
  bool status = false;
  cli.add_flag("--status", status,
               "for every stage: up to date or why it would run, and its SLURM job and state; run nothing");
  std::string exec_job;
  cli.add_option("--exec-job", exec_job, "internal: the job side of --executor slurm (a job spec file)")->group("");
  bool emit_makefile = false;
  std::string makefile_path;
  auto* emit = cli.add_flag("--emit-makefile", emit_makefile,
                            "write a GNU Makefile for the plan (docs/make.md) and the stages' parameter files; run nothing");
  cli.add_option("-o,--output", makefile_path, "with --emit-makefile: the Makefile to write (default: stdout)")
      ->needs(emit);
  for (const char* name : {"--dry-run", "--explain", "--only", "--until", "--force", "--jobs", "--status", "--executor"})
    emit->excludes(cli.get_option(name));
  for (const char* name : {"--dry-run", "--explain", "--only", "--until", "--force", "--jobs", "--executor"})
    cli.get_option("--status")->excludes(cli.get_option(name));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);
    return rc == 0 ? 0 : static_cast<int>(ExitCode::bad_input);
  }
  if (!exec_job.empty()) return pipeline::slurm::exec_job(exec_job);
  if (manifest_option->count() == 0) {
    std::cerr << "manifest is required\nRun with --help for more information.\n";
    return static_cast<int>(ExitCode::bad_input);
  }
  if (options.executor == "slurm" && cli.get_option("--jobs")->count() > 0) {
    std::cerr << "gt-run: -j has no effect with --executor slurm (SLURM decides how many jobs run at once)\n";
    return static_cast<int>(ExitCode::bad_input);
  }
  if (options.executor != "slurm")
    for (const char* name : {"--sbatch-arg", "--poll-interval"})
      if (cli.get_option(name)->count() > 0) {
        std::cerr << "gt-run: " << name << " needs --executor slurm\n";
        return static_cast<int>(ExitCode::bad_input);
      }
  options.poll_ms = static_cast<int>(poll_seconds * 1000.0);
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
    if (status) return pipeline::show_status(plan, std::cout);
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
