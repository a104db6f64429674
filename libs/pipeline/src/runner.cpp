// Staleness, the scheduler and the summary (see runner.hpp).
#include "graintrace/io/atomic.hpp"
#include "graintrace/pipeline/runner.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <set>
#include <map>
#include <optional>

#include "graintrace/core/error.hpp"
#include "graintrace/core/sha256.hpp"
#include "graintrace/pipeline/files.hpp"
#include "graintrace/pipeline/lock_file.hpp"
#include "graintrace/pipeline/process.hpp"
#include "graintrace/pipeline/slurm.hpp"
#include "graintrace/pipeline/stage_state.hpp"

namespace graintrace::pipeline {

namespace {

std::string join(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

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
  int run_slurm();
  int status();

 private:
  enum class State { not_selected, waiting, ready, running, ran, up_to_date, failed };

  Sources sources(const PlannedStage& stage);
  std::vector<std::string> reasons(std::size_t k, const Sources& now, const std::vector<bool>& will_run);
  void start(std::size_t k);
  void finish(std::size_t k, int exit_code);
  void fail(std::size_t k, int exit_code, const std::string& why, const std::string& where = "");
  void summary();
  /// Saves the hash cache, prints the summary and gives the driver's exit code (both executors).
  int conclude();
  /// The slurm executor's stages grouped into submissions: the stale branches of one
  /// manifest stage go in one job array.
  struct Group {
    std::vector<std::size_t> members;  ///< planned stages, in plan order
    bool array = false;                ///< more than one member: a job array indexed by branch
    std::string id;                    ///< SLURM job id once submitted
  };
  [[nodiscard]] std::filesystem::path job_dir() const { return plan_.run_dir / ".gt-run-slurm"; }
  [[nodiscard]] std::filesystem::path jobs_path() const { return plan_.run_dir / "gt-run.jobs"; }
  void refuse_if_jobs_queued(const slurm::Commands& commands);
  std::string dependency(const Group& group, const std::vector<Group>& groups, const std::vector<std::size_t>& group_of);
  std::filesystem::path write_job_script(const Group& group);
  void finish_job(std::size_t k);

  const Plan& plan_;
  const RunOptions& options_;
  std::ostream& out_;
  std::ostream& err_;
  LockFile lock_;
  HashCache cache_;
  std::vector<bool> selected_;
  std::vector<State> state_;
  std::vector<std::size_t> depth_;            ///< per stage, its manifest stage's place in the plan (scheduling)
  std::vector<Sources> sources_;              ///< per stage, taken when it became ready
  std::vector<std::vector<std::string>> why_; ///< per stage, why it runs
  std::vector<int> exit_codes_;               ///< per stage, once finished
  std::vector<std::size_t> failed_;           ///< stages that failed, in order
  std::map<pid_t, std::size_t> running_;      ///< child pid -> stage
  int signal_ = 0;                            ///< SIGINT or SIGTERM once received
  std::vector<std::string> job_;              ///< slurm: per stage, its job ("12" or "12_3")
  slurm::JobsFile jobs_;                      ///< slurm: what was submitted, saved as gt-run.jobs
};

Sources Runner::sources(const PlannedStage& stage) { return stage_sources(stage, cache_); }

std::vector<std::string> Runner::reasons(std::size_t k, const Sources& now, const std::vector<bool>& will_run) {
  const PlannedStage& stage = plan_.stages[k];
  std::vector<bool> pending;
  for (const auto& input : stage.inputs) pending.push_back(input.producer && will_run[*input.producer]);
  std::vector<std::string> upstream;
  for (const auto u : stage.upstream)
    if (will_run[u]) upstream.push_back("upstream " + plan_.stages[u].name + " will run");
  return stale_reasons(stage, lock_.find(stage.name), now, cache_, options_.force, pending, upstream);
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

void Runner::fail(std::size_t k, int exit_code, const std::string& why, const std::string& where) {
  state_[k] = State::failed;
  exit_codes_[k] = exit_code;
  failed_.push_back(k);
  err_ << "gt-run: stage " << plan_.stages[k].name << " failed: " << why << "; "
       << (where.empty() ? "log: " + plan_.stages[k].log_file().string() : where) << std::endl;
}

void Runner::finish(std::size_t k, int exit_code) {
  const PlannedStage& stage = plan_.stages[k];
  if (signal_ != 0 && exit_code != 0) {
    state_[k] = State::waiting;  // interrupted: it runs again next time
    err_ << "gt-run: stage " << stage.name << " interrupted (exit code " << exit_code << ")" << std::endl;
    return;
  }
  if (exit_code != 0) return fail(k, exit_code, "exit code " + std::to_string(exit_code));
  std::string missing;
  auto record = completed_record(stage, sources_[k], cache_, missing);
  if (!record) return fail(k, static_cast<int>(ExitCode::failure), "exited 0 but did not write " + missing);
  lock_.set(stage.name, std::move(*record));
  lock_.save();
  cache_.save();
  state_[k] = State::ran;
  exit_codes_[k] = 0;
  out_ << "done " << stage.name << std::endl;
}

int Runner::run() {
  const std::size_t count = plan_.stages.size();
  state_.assign(count, State::waiting);
  depth_.assign(count, 0);
  for (std::size_t k = 1; k < count; ++k)
    depth_[k] = depth_[k - 1] + (plan_.stages[k].stage != plan_.stages[k - 1].stage ? 1 : 0);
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
      // Downstream stages first (the latest manifest stage, then plan order), so each branch
      // of a sweep or study is finished, and its results are there, before more branches start.
      while (failed_.empty() && running_.size() < static_cast<std::size_t>(options_.jobs)) {
        std::optional<std::size_t> next;
        for (std::size_t k = 0; k < count; ++k)
          if (state_[k] == State::ready && (!next || depth_[k] > depth_[*next])) next = k;
        if (!next) break;
        start(*next);
      }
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
  return conclude();
}

void Runner::refuse_if_jobs_queued(const slurm::Commands& commands) {
  const auto previous = slurm::JobsFile::load(jobs_path());
  std::vector<std::string> ids, queued;
  for (const auto& [name, entry] : previous.stages)
    if (!slurm::is_terminal(entry.state)) ids.push_back(entry.job);
  if (ids.empty()) return;
  std::string error;
  const auto states = slurm::query(commands, ids, error);
  if (!states) throw bad_input("--executor slurm: squeue failed: " + error);
  for (const auto& id : ids)
    if (const auto found = states->find(id); found != states->end() && !slurm::is_terminal(found->second.state))
      queued.push_back(id);
  if (!queued.empty())
    throw bad_input("run directory " + plan_.run_dir.string() + " has SLURM jobs of an earlier gt-run (pid " +
                    std::to_string(previous.driver_pid) + ") still queued or running: " + join(queued) +
                    "; wait for them (gt-run --status) or scancel them, then rerun");
}

std::string Runner::dependency(const Group& group, const std::vector<Group>& groups,
                               const std::vector<std::size_t>& group_of) {
  // Per upstream group: an array whose task i feeds this array's task i, for every task,
  // is one `aftercorr` (each branch waits for its own upstream branch only); otherwise
  // `afterok` on each upstream job or array task the members read.
  std::map<std::size_t, std::vector<std::pair<std::size_t, std::size_t>>> feeds;  // upstream group -> (member, upstream)
  for (const auto m : group.members)
    for (const auto u : plan_.stages[m].upstream)
      if (group_of[u] != std::string::npos && !job_[u].empty()) feeds[group_of[u]].emplace_back(m, u);
  std::vector<std::string> afterok, aftercorr;
  for (const auto& [g, pairs] : feeds) {
    const Group& upstream = groups[g];
    std::set<std::size_t> fed;
    bool corresponding = group.array && upstream.array;
    for (const auto& [m, u] : pairs) {
      corresponding = corresponding && plan_.stages[m].branch == plan_.stages[u].branch;
      fed.insert(m);
    }
    if (corresponding && fed.size() == group.members.size() && pairs.size() == group.members.size()) {
      aftercorr.push_back(upstream.id);
      continue;
    }
    std::set<std::string> refs;
    for (const auto& [m, u] : pairs) refs.insert(job_[u]);
    afterok.insert(afterok.end(), refs.begin(), refs.end());
  }
  std::vector<std::string> parts;
  if (!afterok.empty()) parts.push_back("afterok:" + join(afterok, ":"));
  if (!aftercorr.empty()) parts.push_back("aftercorr:" + join(aftercorr, ":"));
  return join(parts, ",");
}

std::filesystem::path Runner::write_job_script(const Group& group) {
  const PlannedStage& first = plan_.stages[group.members.front()];
  const auto self = std::filesystem::read_symlink("/proc/self/exe");
  const auto spec = [&](std::size_t m) {
    return job_dir() / (plan_.stages[m].folder.filename().string() + ".job.yaml");
  };
  std::string text = "#!/bin/sh\n# SLURM job of gt-run --executor slurm: pipeline " + plan_.pipeline + ", stage " +
                     (group.array ? first.stage + " (one array task per branch)" : first.name) +
                     ". gt-run --exec-job judges the stage again,\n# writes its params.yaml and execs the stage program "
                     "(docs/cluster.md).\n";
  if (group.array) {
    text += "case \"$SLURM_ARRAY_TASK_ID\" in\n";
    for (const auto m : group.members)
      text += "  " + std::to_string(plan_.stages[m].branch) + ") spec=" + command_line_text({spec(m).string()}) + " ;;  # " +
              plan_.stages[m].name + "\n";
    text += "  *) echo \"gt-run job: no branch for array task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\nesac\n";
    text += "exec " + command_line_text({self.string(), "--exec-job"}) + " \"$spec\"\n";
  } else {
    text += "exec " + command_line_text({self.string(), "--exec-job", spec(group.members.front()).string()}) + "\n";
  }
  for (const auto m : group.members)
    slurm::write_job_spec(spec(m), plan_.stages[m], plan_.run_dir, sources_[m].program_sha256, options_.force);
  const auto script = job_dir() / ((group.array ? first.stage : first.folder.filename().string()) + ".sh");
  io::write_text_atomically(script, text);
  return script;
}

void Runner::finish_job(std::size_t k) {
  const PlannedStage& stage = plan_.stages[k];
  const std::string where = "log: " + stage.log_file().string() + ", job output: " + jobs_.stages[stage.name].output;
  const auto marker = slurm::read_marker(slurm::marker_path(stage));
  if (!marker || marker->job != job_[k])
    return fail(k, static_cast<int>(ExitCode::failure), "job " + job_[k] + " completed but never started the stage", where);
  sources_[k] = sources(stage);  // its inputs exist now
  if (marker->fingerprint != sources_[k].fingerprint)
    return fail(k, static_cast<int>(ExitCode::failure),
                "job " + job_[k] + " ran with other program, params or inputs than there are now (changed while it ran?)",
                where);
  if (!marker->ran) {
    state_[k] = State::up_to_date;
    out_ << "up to date " << stage.name << " (job " << job_[k] << " found its inputs as when it last ran)" << std::endl;
    return;
  }
  std::string missing;
  auto record = completed_record(stage, sources_[k], cache_, missing);
  if (!record)
    return fail(k, static_cast<int>(ExitCode::failure), "job " + job_[k] + " exited 0 but did not write " + missing, where);
  record->job = job_[k];
  lock_.set(stage.name, std::move(*record));
  lock_.save();
  cache_.save();
  state_[k] = State::ran;
  exit_codes_[k] = 0;
  out_ << "done " << stage.name << " (job " << job_[k] << ")" << std::endl;
}

int Runner::run_slurm() {
  const auto commands = slurm::find_commands();
  refuse_if_jobs_queued(commands);
  const std::size_t count = plan_.stages.size();
  state_.assign(count, State::waiting);
  sources_.resize(count);
  why_.resize(count);
  exit_codes_.assign(count, 0);
  job_.assign(count, "");
  for (std::size_t k = 0; k < count; ++k)
    if (!selected_[k]) state_[k] = State::not_selected;
  remove_temporaries(plan_.run_dir);

  // Judge every stage now. A stage below one that will run is submitted too, depending on
  // that job, and judged again by its own job once its inputs exist (slurm::exec_job).
  std::vector<bool> will_run(count, false);
  for (std::size_t k = 0; k < count; ++k) {
    if (!selected_[k]) continue;
    const PlannedStage& stage = plan_.stages[k];
    sources_[k] = sources(stage);
    why_[k] = reasons(k, sources_[k], will_run);
    if (why_[k].empty()) {
      state_[k] = State::up_to_date;
      out_ << "up to date " << stage.name << std::endl;
      continue;
    }
    will_run[k] = true;
    state_[k] = State::ready;
    for (std::size_t i = 0; i < stage.inputs.size(); ++i) {
      const auto& producer = stage.inputs[i].producer;
      if (!sources_[k].inputs[i] && !(producer && will_run[*producer])) {
        fail(k, static_cast<int>(ExitCode::bad_input), "input " + stage.inputs[i].path.string() + " does not exist");
        break;
      }
    }
    if (sources_[k].program_sha256.empty() && state_[k] != State::failed)
      fail(k, static_cast<int>(ExitCode::bad_input), "program " + stage.program.string() + " is gone");
  }

  std::vector<Group> groups;
  std::vector<std::size_t> group_of(count, std::string::npos);
  std::map<std::string, std::size_t> group_of_stage;
  if (failed_.empty())
    for (std::size_t k = 0; k < count; ++k) {
      if (state_[k] != State::ready) continue;
      const auto [it, fresh] = group_of_stage.emplace(plan_.stages[k].stage, groups.size());
      if (fresh) groups.emplace_back();
      groups[it->second].members.push_back(k);
      group_of[k] = it->second;
    }

  SignalBlock signals;
  std::set<std::size_t> active;  // submitted, not finished
  if (!groups.empty()) {
    std::filesystem::create_directories(job_dir());
    jobs_.driver_pid = getpid();
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    jobs_.submitted = stamp;
  }
  const auto cwd = std::filesystem::current_path();
  for (auto& group : groups) {
    if (const int sig = signals.wait(0); sig == SIGINT || sig == SIGTERM) {
      signal_ = sig;
      break;
    }
    group.array = group.members.size() > 1;
    const PlannedStage& first = plan_.stages[group.members.front()];
    const auto script = write_job_script(group);
    const auto output = job_dir() / (group.array ? first.stage + ".%A_%a.out" : first.folder.filename().string() + ".%j.out");
    std::vector<std::string> args{"--job-name=" + plan_.pipeline + "." + (group.array ? first.stage : first.name),
                                  "--chdir=" + cwd.string(), "--output=" + output.string(), "--kill-on-invalid-dep=yes"};
    if (group.array) {
      std::vector<std::string> tasks;
      for (const auto m : group.members) tasks.push_back(std::to_string(plan_.stages[m].branch));
      args.push_back("--array=" + join(tasks, ","));
    }
    if (const auto after = dependency(group, groups, group_of); !after.empty()) args.push_back("--dependency=" + after);
    args.insert(args.end(), options_.sbatch_args.begin(), options_.sbatch_args.end());
    args.insert(args.end(), first.sbatch_options.begin(), first.sbatch_options.end());
    args.push_back(script.string());
    try {
      group.id = slurm::submit(commands, args);
    } catch (const Error& e) {
      for (const auto m : group.members)
        fail(m, static_cast<int>(ExitCode::bad_input), std::string("sbatch refused its job: ") + e.what(),
             "job script: " + script.string());
      break;
    }
    std::vector<std::string> argv{"sbatch"};
    argv.insert(argv.end(), args.begin(), args.end());
    for (const auto m : group.members) {
      const PlannedStage& stage = plan_.stages[m];
      job_[m] = group.array ? group.id + "_" + std::to_string(stage.branch) : group.id;
      std::string file = output.string();
      if (group.array) {
        file.replace(file.find("%A_%a"), 5, job_[m]);
      } else {
        file.replace(file.find("%j"), 2, group.id);
      }
      jobs_.stages[stage.name] = {job_[m], "SUBMITTED", "", 0, file};
      state_[m] = State::running;
      active.insert(m);
      out_ << "submitted " << stage.name << " as SLURM job " << job_[m] << " (" << join(why_[m], "; ") << ")\n";
    }
    out_ << "  " << command_line_text(argv) << std::endl;
    jobs_.save(jobs_path());
  }
  if (signal_ != 0 || !failed_.empty()) {
    // Interrupted or refused midway: nothing submitted may run.
    std::vector<std::string> ids;
    for (const auto& group : groups)
      if (!group.id.empty()) ids.push_back(group.id);
    if (!ids.empty()) {
      err_ << "gt-run: cancelling the " << active.size() << " submitted job(s): " << join(ids) << std::endl;
      if (const auto error = slurm::cancel(commands, ids, false); !error.empty()) err_ << "gt-run: scancel: " << error << std::endl;
    }
  }

  bool cancelled = signal_ != 0 || !failed_.empty();  // we cancelled what is queued
  int squeue_failures = 0;
  std::map<std::size_t, int> unseen;
  const auto active_ids = [&] {
    std::set<std::string> ids;
    for (const auto k : active) ids.insert(groups[group_of[k]].id);
    return std::vector<std::string>(ids.begin(), ids.end());
  };
  while (!active.empty()) {
    const int sig = signals.wait(options_.poll_ms);
    if (sig == SIGINT || sig == SIGTERM) {
      if (signal_ != 0) {
        err_ << "gt-run: second signal: not waiting for the cancelled jobs to end" << std::endl;
        break;
      }
      signal_ = sig;
      cancelled = true;
      const auto ids = active_ids();
      err_ << "gt-run: " << (sig == SIGINT ? "SIGINT" : "SIGTERM") << " received; cancelling " << active.size()
           << " SLURM job(s): " << join(ids) << std::endl;
      if (const auto error = slurm::cancel(commands, ids, false); !error.empty()) err_ << "gt-run: scancel: " << error << std::endl;
    }
    std::string error;
    const auto states = slurm::query(commands, active_ids(), error);
    if (!states) {
      if (squeue_failures++ % 12 == 0) err_ << "gt-run: squeue failed (" << error << "); asking again" << std::endl;
      continue;
    }
    squeue_failures = 0;
    bool changed = false;
    for (auto it = active.begin(); it != active.end();) {
      const std::size_t k = *it;
      const PlannedStage& stage = plan_.stages[k];
      auto& entry = jobs_.stages[stage.name];
      const auto found = states->find(job_[k]);
      if (found == states->end()) {
        if (++unseen[k] < 3) {
          ++it;
          continue;
        }
        it = active.erase(it);
        entry.state = "UNKNOWN";
        changed = true;
        fail(k, static_cast<int>(ExitCode::failure), "SLURM no longer knows job " + job_[k], "job output: " + entry.output);
      } else {
        const auto& [state, reason] = found->second;
        if (state != entry.state || reason != entry.reason) {
          if (state == "RUNNING" && entry.state != "RUNNING")
            out_ << "started " << stage.name << " (job " << job_[k] << ")" << std::endl;
          entry.state = state;
          entry.reason = reason == "None" ? "" : reason;
          changed = true;
        }
        if (!slurm::is_terminal(state)) {
          ++it;
          continue;
        }
        it = active.erase(it);
        if (state == "COMPLETED") {
          finish_job(k);
        } else if (state == "CANCELLED" && cancelled) {
          state_[k] = State::waiting;  // it runs next time
          entry.reason = "cancelled by gt-run";
          err_ << "gt-run: stage " << stage.name << ": job " << job_[k] << " cancelled" << std::endl;
        } else {
          int code = slurm::exit_code(commands, job_[k]).value_or(0);
          if (code == 0) code = static_cast<int>(ExitCode::failure);
          entry.exit_code = code;
          fail(k, code,
               "job " + job_[k] + " " + state + (entry.reason.empty() ? "" : " (" + entry.reason + ")") + ", exit code " +
                   std::to_string(code),
               "log: " + stage.log_file().string() + ", job output: " + entry.output);
        }
      }
      if (!failed_.empty() && !cancelled) {
        // As under the local executor, a failure starts nothing new: the queued jobs go,
        // the running ones finish (and are recorded when they succeed).
        cancelled = true;
        const auto ids = active_ids();
        if (!ids.empty()) {
          err_ << "gt-run: cancelling the jobs not yet started: " << join(ids) << std::endl;
          if (const auto failure = slurm::cancel(commands, ids, true); !failure.empty())
            err_ << "gt-run: scancel: " << failure << std::endl;
        }
      }
    }
    if (changed) jobs_.save(jobs_path());
  }
  if (!groups.empty()) jobs_.save(jobs_path());
  return conclude();
}

int Runner::status() {
  const std::size_t count = plan_.stages.size();
  const auto jobs = slurm::JobsFile::load(jobs_path());
  // Live states of the jobs not yet finished when last recorded, where squeue answers.
  std::map<std::string, slurm::JobState> live;
  std::string note;
  std::vector<std::string> ids;
  for (const auto& [name, entry] : jobs.stages)
    if (!slurm::is_terminal(entry.state)) ids.push_back(entry.job);
  if (!ids.empty()) {
    try {
      const auto commands = slurm::find_commands();
      std::string error;
      if (const auto states = slurm::query(commands, ids, error)) live = *states;
      else note = " (squeue failed: " + error + "; states as last recorded)";
    } catch (const Error& e) {
      note = std::string(" (") + e.what() + "; states as last recorded)";
    }
  }
  out_ << "status of " << plan_.pipeline << " in " << plan_.run_dir.string();
  if (!jobs.stages.empty())
    out_ << "; SLURM jobs submitted " << jobs.submitted << " by gt-run pid " << jobs.driver_pid << note;
  out_ << ":\n";
  std::vector<bool> will_run(count, false);
  for (std::size_t k = 0; k < count; ++k) {
    const PlannedStage& stage = plan_.stages[k];
    const auto why = reasons(k, sources(stage), will_run);
    will_run[k] = !why.empty();
    const StageRecord* record = lock_.find(stage.name);
    out_ << "  " << stage.name << ": ";
    if (why.empty())
      out_ << "up to date" << (record->job.empty() ? "" : " (made by SLURM job " + record->job + ")");
    else
      out_ << "will run: " << join(why, "; ");
    if (const auto found = jobs.stages.find(stage.name); found != jobs.stages.end()) {
      const auto& entry = found->second;
      const bool made_it = why.empty() && record->job == entry.job;
      std::string state = entry.state, reason = entry.reason;
      if (const auto now = live.find(entry.job); now != live.end()) {
        state = now->second.state;
        reason = now->second.reason == "None" ? "" : now->second.reason;
      }
      if (!made_it)
        out_ << "; job " << entry.job << " " << state << (reason.empty() ? "" : " (" + reason + ")")
             << (entry.exit_code != 0 ? ", exit code " + std::to_string(entry.exit_code) : "") << ", output "
             << entry.output;
    }
    out_ << "\n";
  }
  out_.flush();
  return 0;
}

int Runner::conclude() {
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
  if (options.executor != "local" && options.executor != "slurm")
    throw bad_input("--executor " + options.executor + ": expected local or slurm");
  if (options.dry_run || options.explain) {
    Runner runner(plan, options, out, err);
    return runner.describe();
  }
  if (options.executor == "slurm") [[maybe_unused]] const auto commands = slurm::find_commands();  // before writing anything
  std::filesystem::create_directories(plan.run_dir);
  const RunDirLock guard(plan.run_dir);
  Runner runner(plan, options, out, err);
  return options.executor == "slurm" ? runner.run_slurm() : runner.run();
}

int show_status(const Plan& plan, std::ostream& out) {
  const RunOptions options;
  Runner runner(plan, options, out, out);
  return runner.status();
}

}  // namespace graintrace::pipeline
