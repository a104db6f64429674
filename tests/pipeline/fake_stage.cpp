// gt-fake-stage: a stand-in stage program for the driver's tests. It writes to -o a text
// file holding its `value` and the content of each -i input, atomically (temporary in the
// same folder, then rename), after sleeping `sleep_ms` with the temporary half written so a
// test can kill it midway. `fail` makes it exit 3; `marker_dir` receives
// <stage folder>.start / .end files holding the pid and a monotonic time in ns, so a test
// can show two stages overlapped; `await_starts` N makes it wait, after its sleep, until
// marker_dir holds N .start markers or `await_ms` has passed (so an overlap test does not
// hang on how fast a loaded machine starts processes); `side_file` names a second file it
// writes beside its output (as gt-xdmf writes triax.xdmf.h5 beside triax.xdmf).
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "graintrace/core/app.hpp"
#include "graintrace/io/atomic.hpp"
#include "graintrace/core/error.hpp"

namespace {

long long monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void write_marker(const std::string& dir, const std::filesystem::path& output, const char* suffix) {
  if (dir.empty()) return;
  std::ofstream(std::filesystem::path(dir) / (output.parent_path().filename().string() + suffix))
      << getpid() << " " << monotonic_ns() << "\n";
}

std::size_t start_markers(const std::string& dir) {
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    count += entry.path().extension() == ".start" ? 1 : 0;
  return count;
}

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

int main(int argc, char** argv) {
  graintrace::AppSpec spec;
  spec.name = "gt-fake-stage";
  spec.summary = "Test stand-in for a pipeline stage.";
  spec.max_inputs = 8;
  spec.params.real("value", 0.0, "", "number written into the output")
      .integer("sleep_ms", 0, "ms", "time spent with the output half written", graintrace::Range::non_negative())
      .boolean("fail", false, "exit with code 3 instead of writing the output")
      .string("marker_dir", "", "folder for start/end marker files (\"\": none)")
      .string("side_file", "", "name of a side file written beside the output (\"\": none)")
      .integer("await_starts", 0, "", "after the sleep, wait until marker_dir holds this many .start markers",
               graintrace::Range::non_negative())
      .integer("await_ms", 0, "ms", "longest wait for await_starts", graintrace::Range::non_negative());
  return graintrace::run_app(argc, argv, spec, [](graintrace::AppContext& context) {
    const auto& params = context.params;
    std::string content = "value: " + std::to_string(params.real("value")) + "\n";
    for (const auto& input : context.inputs) content += "input:\n" + read_all(input);
    graintrace::io::AtomicOutput output(context.output);  // as every real stage writes
    const auto& temp = output.temp_path();
    std::ofstream out(temp, std::ios::binary);
    out << content.substr(0, content.size() / 2) << std::flush;
    // "Started" means half written: a test that kills the stage now finds its temporary.
    write_marker(params.string("marker_dir"), context.output, ".start");
    std::this_thread::sleep_for(std::chrono::milliseconds(params.integer("sleep_ms")));
    const auto wanted = static_cast<std::size_t>(params.integer("await_starts"));
    if (wanted > 0 && !params.string("marker_dir").empty()) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(params.integer("await_ms"));
      while (start_markers(params.string("marker_dir")) < wanted && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (params.boolean("fail")) throw graintrace::numerical_failure("asked to fail (fail: true)");
    out << content.substr(content.size() / 2);
    out.close();
    if (!out) throw graintrace::io_failure(temp.string() + ": write failed");
    output.commit();
    if (!params.string("side_file").empty()) {
      graintrace::io::AtomicOutput side(context.output.parent_path() / params.string("side_file"));
      std::ofstream(side.temp_path(), std::ios::binary) << "side of " << content;
      side.commit();
    }
    write_marker(params.string("marker_dir"), context.output, ".end");
  });
}
