// Staleness, the scheduler and the summary (see runner.hpp).
#include "graintrace/io/atomic.hpp"
#include "graintrace/pipeline/runner.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <algorithm>
#include <map>
#include <optional>

#include "graintrace/core/error.hpp"
#include "graintrace/core/sha256.hpp"
#include "graintrace/pipeline/files.hpp"
#include "graintrace/pipeline/lock_file.hpp"
#include "graintrace/pipeline/process.hpp"

namespace graintrace::pipeline {

namespace {

std::string join(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

/// What a stage would be made from if it ran now.
struct Sources {
  std::string program_sha256;                       ///< "" when the program is gone
  std::string params_sha256;                        ///< hash of the canonical params text
  std::vector<std::optional<std::string>> inputs;   ///< content hashes; nullopt for a missing file
  std::string fingerprint;                          ///< "" while an input is missing
};

/// Blocks SIGINT, SIGTERM and SIGCHLD while alive, so the scheduler takes them with
/// sigtimedwait at one place instead of in handlers.
class SignalBlock {
 public:
  SignalBlock() {
    sigemptyset(&set_);
    for (const int sig : {SIGINT, SIGTERM, SIGCHLD}) sigaddset(&set_, sig);
    sigprocmask(SIG_BLOCK, &set_, &previous_);
  }
  ~SignalBlock() {
    const timespec now{0, 0};
    while (sigtimedwait(&set_, nullptr, &now) > 0) {
    }
    sigprocmask(SIG_SETMASK, &previous_, nullptr);
  }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;
  /// Waits up to `timeout_ms` for one of the signals; returns it, or 0.
  [[nodiscard]] int wait(long timeout_ms) const {
    const timespec timeout{timeout_ms / 1000, (timeout_ms % 1000) * 1'000'000};
    const int sig = sigtimedwait(&set_, nullptr, &timeout);
    return sig > 0 ? sig : 0;
  }

 private:
  sigset_t set_{};
  sigset_t previous_{};
};

class Runner {
 public:
  Runner(const Plan& plan, const RunOptions& options, std::ostream& out, std::ostream& err)
      : plan_(plan), options_(options), out_(out), err_(err), lock_(LockFile::load(plan.run_dir / "gt-run.lock")),
        cache_(plan.run_dir / ".gt-run-hashes"), selected_(select_stages(plan, options)) {}

  int describe();
  int run();

 private:
  enum class State { not_selected, waiting, ready, running, ran, up_to_date, failed };

  Sources sources(const PlannedStage& stage);
  std::vector<std::string> reasons(std::size_t k, const Sources& now, const std::vector<bool>& will_run);
  void start(std::size_t k);
  void finish(std::size_t k, int exit_code);
  void fail(std::size_t k, int exit_code, const std::string& why);
  void summary();

  const Plan& plan_;
  const RunOptions& options_;
  std::ostream& out_;
  std::ostream& err_;
  LockFile lock_;
  HashCache cache_;
  std::vector<bool> selected_;
  std::vector<State> state_;
  std::vector<Sources> sources_;              ///< per stage, taken when it became ready
  std::vector<std::vector<std::string>> why_; ///< per stage, why it runs
  std::vector<int> exit_codes_;               ///< per stage, once finished
  std::vector<std::size_t> failed_;           ///< stages that failed, in order
  std::map<pid_t, std::size_t> running_;      ///< child pid -> stage
  int signal_ = 0;                            ///< SIGINT or SIGTERM once received
};

Sources Runner::sources(const PlannedStage& stage) {
  Sources now;
  now.program_sha256 = cache_.hash(stage.program).value_or("");
  now.params_sha256 = sha256_hex(stage.params_yaml);
  bool complete = !now.program_sha256.empty();
  for (const auto& input : stage.inputs) {
    now.inputs.push_back(cache_.hash(input.path));
    complete = complete && now.inputs.back().has_value();
  }
  if (complete) {
    // The fingerprint: program identity, canonical params, input contents in -i order.
    Sha256 hash;
    hash.update("graintrace stage fingerprint v1\nprogram " + now.program_sha256 + "\nparams\n" + stage.params_yaml +
                "inputs\n");
    for (const auto& input : now.inputs) hash.update(*input + "\n");
    now.fingerprint = hash.hex();
  }
  return now;
}

std::vector<std::string> Runner::reasons(std::size_t k, const Sources& now, const std::vector<bool>& will_run) {
  const PlannedStage& stage = plan_.stages[k];
  std::vector<std::string> why;
  if (options_.force) why.emplace_back("forced");
  const StageRecord* record = lock_.find(stage.name);
  if (record == nullptr) {
    why.emplace_back("never run");
  } else {
    if (record->program_sha256 != now.program_sha256) why.emplace_back("program changed");
    if (record->params_sha256 != now.params_sha256) why.emplace_back("params changed");
    for (std::size_t i = 0; i < stage.inputs.size(); ++i) {
      const PlannedInput& input = stage.inputs[i];
      if (input.producer && will_run[*input.producer]) continue;  // judged again once it has run
      if (!now.inputs[i])
        why.push_back("input " + input.label + " missing");
      else if (i >= record->inputs.size() || record->inputs[i].sha256 != *now.inputs[i])
        why.push_back("input " + input.label + " changed");
    }
    if (record->inputs.size() > stage.inputs.size()) why.emplace_back("inputs removed");
    for (std::size_t o = 0; o < stage.outputs.size(); ++o) {
      const auto name = stage.outputs[o].filename().string();
      const auto hash = cache_.hash(stage.outputs[o]);
      if (!hash)
        why.push_back("output " + name + " missing");
      else if (o >= record->outputs.size() || record->outputs[o].sha256 != *hash)
        why.push_back("output " + name + " changed");
    }
    for (const auto& side : record->side_outputs) {
      const auto hash = cache_.hash(side.path);
      const auto name = std::filesystem::path(side.path).lexically_relative(stage.folder).string();
      if (!hash) why.push_back("output " + name + " missing");
      else if (*hash != side.sha256) why.push_back("output " + name + " changed");
    }
  }
  for (const auto u : stage.upstream)
    if (will_run[u]) why.push_back("upstream " + plan_.stages[u].name + " will run");
  if (why.empty() && record->fingerprint != now.fingerprint) why.emplace_back("fingerprint changed");
  return why;
}

int Runner::describe() {
  const std::size_t count = plan_.stages.size();
  std::vector<bool> will_run(count, false);
  for (std::size_t k = 0; k < count; ++k) {
    const PlannedStage& stage = plan_.stages[k];
    if (!selected_[k]) {
      if (options_.explain) out_ << stage.name << ": not selected\n";
      continue;
    }
    const Sources now = sources(stage);
    const auto why = reasons(k, now, will_run);
    will_run[k] = !why.empty();
    if (options_.explain) out_ << stage.name << ": " << (why.empty() ? "up to date" : "will run: " + join(why, "; ")) << "\n";
    if (options_.dry_run && will_run[k]) {
      // Inputs an upstream stage will rewrite are not known yet, nor is the fingerprint.
      const bool known = !now.fingerprint.empty() &&
                         std::none_of(stage.upstream.begin(), stage.upstream.end(), [&](auto u) { return will_run[u]; });
      out_ << "would run " << stage.name << ":\n  " << command_line_text(stage.argv(known ? now.fingerprint : "<fingerprint>"))
           << "\n";
    }
  }
  const auto total = static_cast<std::size_t>(std::count(will_run.begin(), will_run.end(), true));
  out_ << total << " of " << std::count(selected_.begin(), selected_.end(), true) << " selected stage(s) would run\n";
  return 0;
}

void Runner::start(std::size_t k) {
  const PlannedStage& stage = plan_.stages[k];
  const Sources& now = sources_[k];
  for (std::size_t i = 0; i < stage.inputs.size(); ++i)
    if (!now.inputs[i]) return fail(k, static_cast<int>(ExitCode::bad_input), "input " + stage.inputs[i].path.string() + " does not exist");
  if (now.program_sha256.empty()) return fail(k, static_cast<int>(ExitCode::bad_input), "program " + stage.program.string() + " is gone");
  std::filesystem::create_directories(stage.folder);
  if (const auto removed = remove_temporaries(stage.folder); removed > 0)
    spdlog::info("{}: removed {} leftover temporary file(s) in {}", stage.name, removed, stage.folder.string());
  io::write_text_atomically(stage.params_file(), stage.params_yaml);
  const auto argv = stage.argv(now.fingerprint);
  out_ << "run " << stage.name << " (" << join(why_[k], "; ") << ")\n  " << command_line_text(argv) << std::endl;
  running_[spawn_process(argv)] = k;
  state_[k] = State::running;
}

void Runner::fail(std::size_t k, int exit_code, const std::string& why) {
  state_[k] = State::failed;
  exit_codes_[k] = exit_code;
  failed_.push_back(k);
  err_ << "gt-run: stage " << plan_.stages[k].name << " failed: " << why << "; log: " << plan_.stages[k].log_file().string()
       << std::endl;
}

void Runner::finish(std::size_t k, int exit_code) {
  const PlannedStage& stage = plan_.stages[k];
  if (signal_ != 0 && exit_code != 0) {
    state_[k] = State::waiting;  // interrupted: it runs again next time
    err_ << "gt-run: stage " << stage.name << " interrupted (exit code " << exit_code << ")" << std::endl;
    return;
  }
  if (exit_code != 0) return fail(k, exit_code, "exit code " + std::to_string(exit_code));
  const Sources& now = sources_[k];
  StageRecord record{now.fingerprint, stage.program.string(), now.program_sha256, now.params_sha256, {}, {}, {}};
  for (std::size_t i = 0; i < stage.inputs.size(); ++i) record.inputs.push_back({stage.inputs[i].path.string(), *now.inputs[i]});
  for (const auto& output : stage.outputs) {
    const auto hash = cache_.hash(output);
    if (!hash) return fail(k, static_cast<int>(ExitCode::failure), "exited 0 but did not write " + output.string());
    record.outputs.push_back({output.string(), *hash});
  }
  // Side files: whatever else the stage left in its own folder, but the driver's own files.
  std::error_code ec;
  std::vector<std::filesystem::path> side;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(stage.folder, ec)) {
    const auto& path = entry.path();
    if (!entry.is_regular_file(ec) || path.filename().string().front() == '.') continue;
    if (path == stage.params_file() || path == stage.log_file()) continue;
    if (std::find(stage.outputs.begin(), stage.outputs.end(), path) != stage.outputs.end()) continue;
    side.push_back(path);
  }
  std::sort(side.begin(), side.end());
  for (const auto& path : side)
    if (const auto hash = cache_.hash(path)) record.side_outputs.push_back({path.string(), *hash});
  lock_.set(stage.name, std::move(record));
  lock_.save();
  cache_.save();
  state_[k] = State::ran;
  exit_codes_[k] = 0;
  out_ << "done " << stage.name << std::endl;
}

int Runner::run() {
  const std::size_t count = plan_.stages.size();
  state_.assign(count, State::waiting);
  sources_.resize(count);
  why_.resize(count);
  exit_codes_.assign(count, 0);
  for (std::size_t k = 0; k < count; ++k)
    if (!selected_[k]) state_[k] = State::not_selected;
  remove_temporaries(plan_.run_dir);
  const std::vector<bool> nothing_will_run(count, false);
  const auto settled = [&](std::size_t u) {
    return state_[u] == State::not_selected || state_[u] == State::ran || state_[u] == State::up_to_date;
  };

  SignalBlock signals;
  for (;;) {
    if (signal_ == 0 && failed_.empty()) {
      // Producers come first, so one pass settles whole chains of up-to-date stages.
      for (std::size_t k = 0; k < count; ++k) {
        if (state_[k] != State::waiting) continue;
        const auto& upstream = plan_.stages[k].upstream;
        if (!std::all_of(upstream.begin(), upstream.end(), settled)) continue;
        sources_[k] = sources(plan_.stages[k]);
        why_[k] = reasons(k, sources_[k], nothing_will_run);
        if (why_[k].empty()) {
          state_[k] = State::up_to_date;
          out_ << "up to date " << plan_.stages[k].name << std::endl;
        } else {
          state_[k] = State::ready;
        }
      }
      for (std::size_t k = 0; k < count && failed_.empty(); ++k)
        if (state_[k] == State::ready && running_.size() < static_cast<std::size_t>(options_.jobs)) start(k);
    }
    if (running_.empty()) break;
    if (const int sig = signals.wait(100); (sig == SIGINT || sig == SIGTERM) && signal_ == 0) {
      signal_ = sig;
      err_ << "gt-run: " << (sig == SIGINT ? "SIGINT" : "SIGTERM") << " received; stopping " << running_.size()
           << " running stage(s)" << std::endl;
      for (const auto& [pid, k] : running_) kill(pid, sig);
    }
    for (auto it = running_.begin(); it != running_.end();) {
      int status = 0;
      if (waitpid(it->first, &status, WNOHANG) == it->first) {
        const std::size_t k = it->second;
        it = running_.erase(it);
        finish(k, exit_code_of(status));
      } else {
        ++it;
      }
    }
  }
  cache_.save();
  summary();
  if (signal_ != 0) {
    err_ << "gt-run: interrupted; the lock file records every stage that completed, rerun to finish" << std::endl;
    return 128 + signal_;
  }
  if (!failed_.empty()) {
    const int code = exit_codes_[failed_.front()];
    return code == 2 || code == 3 || code == 4 ? code : 1;
  }
  return 0;
}

void Runner::summary() {
  std::vector<std::string> ran, up_to_date, failed, not_run;
  for (std::size_t k = 0; k < plan_.stages.size(); ++k) {
    const auto& name = plan_.stages[k].name;
    switch (state_[k]) {
      case State::ran: ran.push_back(name); break;
      case State::up_to_date: up_to_date.push_back(name); break;
      case State::failed:
        failed.push_back(name + " (exit " + std::to_string(exit_codes_[k]) + ", log " + plan_.stages[k].log_file().string() + ")");
        break;
      case State::not_selected: break;
      default: not_run.push_back(name); break;
    }
  }
  out_ << "summary of " << plan_.pipeline << " in " << plan_.run_dir.string() << ":\n";
  const auto line = [&](const char* what, const std::vector<std::string>& names) {
    if (!names.empty()) out_ << "  " << what << " (" << names.size() << "): " << join(names) << "\n";
  };
  line("ran", ran);
  line("up to date", up_to_date);
  line("failed", failed);
  line("not run", not_run);
  out_ << "outputs:\n";
  for (std::size_t k = 0; k < plan_.stages.size(); ++k)
    if (state_[k] == State::ran || state_[k] == State::up_to_date) {
      std::vector<std::string> files;
      for (const auto& output : plan_.stages[k].outputs) files.push_back(output.string());
      out_ << "  " << plan_.stages[k].name << ": " << join(files) << "\n";
    }
  out_.flush();
}

}  // namespace

std::vector<bool> select_stages(const Plan& plan, const RunOptions& options) {
  const std::size_t count = plan.stages.size();
  if (options.only.empty() && options.until.empty()) return std::vector<bool>(count, true);
  std::vector<bool> selected(count, false);
  const auto matching = [&](const std::string& option, const std::string& name) {
    std::vector<std::size_t> found;
    for (std::size_t k = 0; k < count; ++k)
      if (plan.stages[k].name == name || plan.stages[k].stage == name) found.push_back(k);
    if (found.empty()) {
      std::vector<std::string> names;
      for (const auto& stage : plan.stages) names.push_back(stage.name);
      throw bad_input(option + " " + name + ": no such stage (stages: " + join(names) + ")");
    }
    return found;
  };
  for (const auto& name : options.only)
    for (const auto k : matching("--only", name)) selected[k] = true;
  std::vector<bool> wanted(count, false);
  for (const auto& name : options.until)
    for (const auto k : matching("--until", name)) wanted[k] = true;
  // Consumers come after producers: walking backwards spreads "wanted" to every ancestor.
  for (std::size_t k = count; k-- > 0;)
    if (wanted[k]) {
      selected[k] = true;
      for (const auto u : plan.stages[k].upstream) wanted[u] = true;
    }
  return selected;
}

int run_plan(const Plan& plan, const RunOptions& options, std::ostream& out, std::ostream& err) {
  if (options.dry_run || options.explain) {
    Runner runner(plan, options, out, err);
    return runner.describe();
  }
  std::filesystem::create_directories(plan.run_dir);
  const RunDirLock guard(plan.run_dir);
  Runner runner(plan, options, out, err);
  return runner.run();
}

}  // namespace graintrace::pipeline
