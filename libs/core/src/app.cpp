#include "graintrace/core/app.hpp"

#include <omp.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <iostream>

#include "graintrace/core/error.hpp"
#include "graintrace/core/log.hpp"
#include "graintrace/core/sha256.hpp"
#include "graintrace/core/version.hpp"

namespace graintrace {

namespace {


std::string host_name() {
  char buffer[256] = {};
  gethostname(buffer, sizeof buffer - 1);
  return buffer;
}

void print_error(const std::string& program, const std::string& message) {
  if (spdlog::default_logger_raw() != nullptr && spdlog::default_logger()->name() == program)
    spdlog::error("{}", message);
  else
    std::cerr << program << " error: " << message << "\n";
}

// Inputs must be regular files; an output must not be an input (same path, a symbolic or a
// hard link: same inode) nor an existing non-regular file (a device, a folder).
void check_paths(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& output) {
  namespace fs = std::filesystem;
  for (const auto& input : inputs) {
    std::error_code ec;
    const auto status = fs::status(input, ec);
    if (status.type() == fs::file_type::not_found) throw bad_input(input.string() + ": input file does not exist");
    if (status.type() == fs::file_type::directory) throw bad_input(input.string() + ": input is a folder, expected a file");
    if (status.type() != fs::file_type::regular)
      throw bad_input(input.string() + ": input is not a regular file (a device, pipe or socket)");
  }
  if (output.empty()) return;
  std::error_code ec;
  const auto status = fs::status(output, ec);
  if (status.type() == fs::file_type::not_found) return;
  if (status.type() != fs::file_type::regular)
    throw bad_input(output.string() + ": output exists and is not a regular file (" +
                    (status.type() == fs::file_type::directory ? "a folder" : "a device, pipe or socket") +
                    "); refusing to replace it");
  for (const auto& input : inputs)
    if (fs::equivalent(input, output, ec))
      throw bad_input(output.string() + ": output is the input " + input.string() +
                      " (same file); refusing to overwrite an input");
}

// OpenMP (libgomp) reads OMP_WAIT_POLICY and GOMP_SPINCOUNT when it is loaded, before main.
// Its default spins at every barrier for about 300 000 rounds, and a spinning thread that
// shares its core with another busy process makes each of the engine's barriers wait for the
// scheduler: with one other busy process on this 2-core machine, 2 threads ran the paper scene
// 7x slower than 1, where passive waiting ran as fast as 1 thread (bench/results/
// 2026-12-16-openmp-waiting.md). Fully passive waiting (spin count 0) costs a futex wake-up of
// tens of microseconds at each of a step's parallel regions; 2000 rounds (a few tens of
// microseconds) bridge the gaps between the regions of one step, which made the paper scene
// 5 % faster on two idle threads and changed nothing under load, where the thread governor
// runs one thread and the other sleeps (2026-12-25-two-thread-losses.md). So a program started
// without OMP_WAIT_POLICY sets it to passive, and GOMP_SPINCOUNT to 2000 unless the user set
// it, and replaces itself once (exec: same pid, same arguments); values the user set are kept.
// If the exec fails the program goes on as started.
void prefer_passive_openmp_waiting(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  if (setenv("OMP_WAIT_POLICY", "passive", 1) != 0) return;
  if (setenv("GOMP_SPINCOUNT", "2000", 0) != 0) return;
  execv("/proc/self/exe", argv);
}

}  // namespace

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm parts{};
  gmtime_r(&now, &parts);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &parts);
  return buffer;
}

double process_cpu_seconds() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

int run_app(int argc, char** argv, const AppSpec& spec, const std::function<void(AppContext&)>& body) {
  prefer_passive_openmp_waiting(argv);
  CLI::App cli(spec.summary, spec.name);
  std::vector<std::string> inputs;
  std::string output, params_file, log_level = "info", log_file, fingerprint;
  std::vector<std::string> overrides;
  int threads = 0;
  bool describe = false, check = false, no_resume = false, fixed_threads = false;
  cli.set_version_flag("--version", std::string(spec.name) + " " + version());
  if (spec.max_inputs > 0) cli.add_option("-i,--input,inputs", inputs, "input file(s), with -i or positional");
  if (spec.needs_output) cli.add_option("-o,--output", output, "output file (written atomically)");
  cli.add_option("--params", params_file, "YAML file of parameters");
  cli.add_option("--set", overrides, "override one parameter: key=value (repeatable)");
  cli.add_option("--threads", threads, "OpenMP threads (0: OMP_NUM_THREADS or all cores)")->check(CLI::NonNegativeNumber);
  cli.add_flag("--fixed-threads", fixed_threads,
               "run every step on all the threads (default: on all or on one, whichever is faster now; same results)");
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error or off");
  cli.add_option("--log-file", log_file, "also log to this file");
  cli.add_option("--fingerprint", fingerprint, "driver fingerprint to record in the output");
  cli.add_flag("--describe-params", describe, "print the declared parameters as YAML and exit");
  cli.add_flag("--check", check, "validate parameters and inputs, then exit");
  cli.add_flag("--no-resume", no_resume, "start afresh: ignore (and later replace) a checkpoint of an earlier run");
  if (spec.extra_options) spec.extra_options(cli);
  std::string params_help = "\nParameters (--params FILE or --set key=value):\n";
  for (const auto& p : spec.params.specs())
    params_help += "  " + p.name + " (" + std::string(param_type_name(p.type)) + (p.unit.empty() ? "" : ", " + p.unit) +
                   (p.inherited ? ", default: the input's, else " : ", default ") + format_param(p.default_value) + "): " +
                   p.description + "\n";
  cli.footer(params_help);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);
    return rc == 0 ? 0 : static_cast<int>(ExitCode::bad_input);
  }
  if (describe) {
    std::cout << spec.params.describe_yaml() << "\n";
    return 0;
  }
  const std::string parameter_source = params_file.empty() ? std::string("parameters") : params_file;
  try {
    setup_logging(spec.name, log_level, log_file);
    AppContext context;
    context.params = Params::resolve_file(spec.params, params_file, overrides);
    if (inputs.size() < spec.min_inputs || inputs.size() > spec.max_inputs)
      throw bad_input("expected " + std::to_string(spec.min_inputs) +
                      (spec.max_inputs != spec.min_inputs ? " to " + std::to_string(spec.max_inputs) : "") +
                      " input file(s) with -i, got " + std::to_string(inputs.size()));
    if (spec.needs_output && output.empty()) throw bad_input("an output file is required (-o FILE)");
    for (const auto& input : inputs) context.inputs.emplace_back(input);
    context.output = output;
    context.resume = !no_resume;
    check_paths(context.inputs, context.output);
    if (check) return 0;
    if (threads > 0) omp_set_num_threads(threads);
    context.threads = omp_get_max_threads();
    context.adapt_threads = !fixed_threads;
    auto environment = [](const char* name) {
      const char* value = std::getenv(name);
      return std::string(value != nullptr ? value : "(unset)");
    };
    spdlog::debug("OpenMP: {} thread(s), OMP_WAIT_POLICY={}, GOMP_SPINCOUNT={}", context.threads,
                  environment("OMP_WAIT_POLICY"), environment("GOMP_SPINCOUNT"));
    Provenance& prov = context.provenance;
    prov.program = spec.name;
    prov.version = version();
    prov.parameters = context.params.canonical_yaml();
    prov.fingerprint = fingerprint;
    for (const auto& input : context.inputs) prov.inputs.emplace_back(input.string(), sha256_file(input));
    for (int k = 0; k < argc; ++k) prov.run_command_line += (k ? " " : "") + std::string(argv[k]);
    prov.run_host = host_name();
    prov.run_started_utc = utc_now();
    body(context);
    return 0;
  } catch (const Error& e) {
    // Libraries report parameter problems as "key 'name': ..."; add where the parameters came from.
    const std::string message = e.what();
    print_error(spec.name, message.rfind("key '", 0) == 0 ? parameter_source + ": " + message : message);
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    print_error(spec.name, std::string("internal error: ") + e.what());
    return static_cast<int>(ExitCode::failure);
  }
}

}  // namespace graintrace
