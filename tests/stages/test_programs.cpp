// The simulation programs end to end: a two-sphere impact in a fixed cell (closed form: an
// elastic Hertz impact reverses the velocities), a tiny compaction and triaxial run whose
// output validates and whose journal balances, and bad input refused with exit code 2.
#include <graintrace/io/h5.hpp>
#include <graintrace/io/schema.hpp>
#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "stage_runner.hpp"
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using namespace graintrace;

using namespace stage_tests;

TEST(Programs, FixedCellHertzImpactReversesVelocities) {
  // Two equal spheres (r = 0.1 mm) approach head on at 0.05 m/s each in a large fixed cell.
  // An undamped Hertz impact is elastic (Johnson 1985, §11.4): after separation each velocity
  // is reversed. Tolerance 1e-3 relative (time integration).
  std::ofstream(work_dir() / "pair.csv") << "x,y,z,radius,vx\n0.90e-3,1e-3,1e-3,1e-4,0.05\n1.105e-3,1e-3,1e-3,1e-4,-0.05\n";
  ASSERT_EQ(run("gt-pack -i pair.csv --set 'cell=[2.0e-3, 2.0e-3, 2.0e-3]' -o pair.h5").exit_code, 0);
  const Result r = run("gt-compact -i pair.h5 -o after.h5 --set mode=fixed --set steps=40000 --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::File file = io::open_checked((work_dir() / "after.h5").string(), {"graintrace.state"});
  const auto v = file.root().read<double>("particles/all/velocity");
  EXPECT_NEAR(v[0], -0.05, 5e-5);
  EXPECT_NEAR(v[3], 0.05, 5e-5);
  EXPECT_NEAR(v[1], 0.0, 1e-9);
  EXPECT_EQ(file.root().dataset_shape("contacts/particle_id")[0], 0u) << "the spheres should have separated";
}

TEST(Programs, CompactionReachesTargetPressure) {
  const std::string state = compacted();
  const io::File file = io::open_checked((work_dir() / state).string(), {"graintrace.state"});
  EXPECT_GT(file.root().dataset_shape("contacts/particle_id")[0], 100u);
  EXPECT_EQ(file.root().open_group("simulation").string_attribute("stage"), "compact");
}

TEST(Programs, TriaxialRunWritesAValidBalancedJournal) {
  const std::string state = compacted();
  const Result r = run("gt-triax -i " + state + " -o t150.h5 --threads 1 --set final_strain=0.002 "
                       "--set 'snapshot_strains=[0.0, 0.001]'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::File file = io::open_checked((work_dir() / "t150.h5").string(), {"graintrace.triax"});
  const io::Group root = file.root();
  // Every creation and extinction is journaled: initial + created - broken = final contacts.
  const auto kind = root.read<std::uint8_t>("journal/kind");
  const auto created = std::count(kind.begin(), kind.end(), 0);
  const auto broken = std::count(kind.begin(), kind.end(), 1);
  const auto initial = static_cast<long>(root.dataset_shape("journal/initial/normal_force")[0]);
  const auto final_contacts = static_cast<long>(root.dataset_shape("contacts/particle_id")[0]);
  EXPECT_EQ(initial + created - broken, final_contacts);
  // Reached the strain, with four snapshots (two pairs) and p held near the target.
  const auto strain = root.read<double>("series/strain");
  EXPECT_LE(strain[strain.size() - 3], -0.002);
  EXPECT_EQ(root.open_group("snapshots").children().size(), 4u);
  const auto p = root.read<double>("series/pressure");
  double sum = 0;
  for (double x : p) sum += x;
  EXPECT_NEAR(sum / static_cast<double>(p.size()) / 1e5, 1.0, 0.1);
  // /quasi_static: recomputed here from /series for two of the four measures (max I, mean
  // unbalanced ratio: exact), and the verdict is the conjunction of the four comparisons.
  const io::Group qs = root.open_group("quasi_static");
  const auto inertial = root.read<double>("series/inertial_number");
  const auto unbalanced = root.read<double>("series/unbalanced_force_ratio");
  EXPECT_EQ(qs.real_attribute("max_inertial_number"), *std::max_element(inertial.begin(), inertial.end()));
  double mean_unbalanced = 0;
  for (double u : unbalanced) mean_unbalanced += u;
  mean_unbalanced /= static_cast<double>(unbalanced.size());
  EXPECT_NEAR(qs.real_attribute("mean_unbalanced_force_ratio"), mean_unbalanced, 1e-12);
  const bool all_within = qs.real_attribute("max_inertial_number") < qs.real_attribute("bound_inertial_number") &&
                          qs.real_attribute("max_kinetic_over_elastic") < qs.real_attribute("bound_kinetic_over_elastic") &&
                          qs.real_attribute("max_kinetic_over_friction_work") <
                              qs.real_attribute("bound_kinetic_over_friction_work") &&
                          qs.real_attribute("mean_unbalanced_force_ratio") <
                              qs.real_attribute("bound_unbalanced_force_ratio");
  EXPECT_EQ(qs.integer_attribute("passed"), all_within ? 1 : 0);
  EXPECT_EQ(qs.real_attribute("bound_inertial_number"), 3e-4);
  EXPECT_GT(qs.real_attribute("pressure_error_rms"), 0.0);
  EXPECT_GE(qs.real_attribute("pressure_error_max"), qs.real_attribute("pressure_error_rms"));
  EXPECT_EQ(qs.real_attribute("servo_work"), root.read<double>("series/servo_work").back());
}

namespace {
// Crossings recorded in `file` that lie on the wrong side of their own stored threshold
// /journal/mean_normal_force: kind 2 needs normal_force > threshold, kind 3 normal_force <=
// threshold (the strong test of the kernel, fn > threshold). A kind-3 record written for a
// strong contact that parts (followed at the same step by its kind 1) is no crossing and is
// skipped. Returns (wrong, crossings checked).
std::pair<long, long> crossings_on_wrong_side(const io::Group& root) {
  const auto step = root.read<std::int64_t>("journal/step");
  const auto kind = root.read<std::uint8_t>("journal/kind");
  const auto id = root.read<std::int64_t>("journal/particle_id");
  const auto force = root.read<double>("journal/normal_force");
  const auto threshold = root.read<double>("journal/mean_normal_force");
  long wrong = 0, checked = 0;
  for (std::size_t k = 0; k < kind.size(); ++k) {
    if (kind[k] != 2 && kind[k] != 3) continue;
    const bool parting = kind[k] == 3 && k + 1 < kind.size() && kind[k + 1] == 1 && step[k + 1] == step[k] &&
                         id[2 * k + 2] == id[2 * k] && id[2 * k + 3] == id[2 * k + 1];
    if (parting) continue;
    ++checked;
    if (kind[k] == 2 ? !(force[k] > threshold[k]) : !(force[k] <= threshold[k])) ++wrong;
  }
  return {wrong, checked};
}
}  // namespace

TEST(Programs, JournalCrossingsLieOnTheRightSideOfTheirStoredThreshold) {
  // Issue 8 §5 (independent re-analysis): 2786 of 31460 crossings lay on the wrong side of
  // their own /journal/mean_normal_force, which held the mean updated after the step instead
  // of the threshold the crossing was judged against. Exact: no crossing may be wrong, with
  // crossings checked every step and every 7 steps.
  const std::string state = compacted();
  for (const char* interval : {"1", "7"}) {
    const std::string out = std::string("tj") + interval + ".h5";
    const Result r = run("gt-triax -i " + state + " -o " + out + " --threads 1 --set final_strain=0.002 " +
                         "--set strong_check_interval=" + interval);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const io::File file = io::open_checked((work_dir() / out).string(), {"graintrace.triax"});
    const auto [wrong, checked] = crossings_on_wrong_side(file.root());
    EXPECT_GT(checked, 10) << "strong_check_interval " << interval << ": too few crossings to test";
    EXPECT_EQ(wrong, 0) << "strong_check_interval " << interval << ": " << wrong << " of " << checked
                        << " crossings on the wrong side of their stored threshold";
    // The journal is consistent (gt-journal refuses a contact made strong twice, which
    // strong_check_interval = 1 used to write for contacts strong at the start).
    const Result journal = run("gt-journal -i " + out + " -o j_" + out);
    EXPECT_EQ(journal.exit_code, 0) << "strong_check_interval " << interval << ": " << journal.err;
  }
}

TEST(Programs, TriaxRefusesAPackingAndBadParameters) {
  ASSERT_EQ(run("gt-pack --set count=20 -o loose.h5").exit_code, 0);
  const Result packing = run("gt-triax -i loose.h5 -o never.h5");
  EXPECT_EQ(packing.exit_code, 2);
  EXPECT_NE(packing.err.find("loose.h5"), std::string::npos) << packing.err;
  EXPECT_FALSE(fs::exists(work_dir() / "never.h5"));
  const Result strain = run("gt-triax -i " + compacted() + " -o never.h5 --set final_strain=-0.1");
  EXPECT_EQ(strain.exit_code, 2);
  EXPECT_NE(strain.err.find("final_strain"), std::string::npos) << strain.err;
  const Result model = run("gt-compact -i loose.h5 -o never.h5 --set model=jelly");
  EXPECT_EQ(model.exit_code, 2);
  EXPECT_NE(model.err.find("jelly"), std::string::npos) << model.err;
  EXPECT_FALSE(fs::exists(work_dir() / "never.h5"));
}

namespace {
// Runs `program` with `args` uninterrupted into a.h5, then into b.h5 checkpointing every
// ~0.1 s, killed with SIGKILL once a checkpoint exists, then again with the same command.
// Every dataset and attribute must be equal (h5diff's exact comparison), /provenance aside.
// SIGKILL once a checkpoint exists (checkpoints every 0.12 s); or SIGTERM 0.3 s into the run
// with no periodic checkpoint due (every 60 min): the stage writes one and exits 143.
/// Whether process `pid` has a handler for `sig` (the SigCgt mask of /proc/PID/status).
bool catches(pid_t pid, int sig) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1U;
  return false;
}

void expect_resume_bit_for_bit(const std::string& program, const std::vector<std::string>& args, int sig = SIGKILL) {
  const std::string minutes = sig == SIGKILL ? "checkpoint_minutes=0.002" : "checkpoint_minutes=60";
  std::string joined;
  for (const auto& a : args) joined += " '" + a + "'";
  ASSERT_EQ(run(program + joined + " -o a.h5 --set checkpoint_minutes=0").exit_code, 0);
  const auto checkpoint = work_dir() / "b.h5.checkpoint";
  fs::remove(checkpoint);
  fs::remove(work_dir() / "b.h5");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    fs::current_path(work_dir());
    const std::string path = std::string(GT_BIN_DIR) + "/" + program;
    std::vector<std::string> argv_text = {path};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    for (const std::string& extra : {std::string("--set"), minutes, std::string("--log-level"), std::string("off"),
                                     std::string("-o"), std::string("b.h5")})
      argv_text.push_back(extra);
    std::vector<char*> argv;
    for (auto& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(path.c_str(), argv.data());
    _exit(127);
  }
  if (sig == SIGKILL) {
    for (int k = 0; k < 3000 && !fs::exists(checkpoint); ++k) usleep(5000);
  } else {
    // Signal only once the stage catches it (its handler is installed after the input is
    // read; on a loaded machine that can take longer than any fixed wait), then let it run.
    for (int k = 0; k < 3000 && !catches(child, sig); ++k) usleep(5000);
    usleep(100000);
  }
  kill(child, sig);
  int status = 0;
  waitpid(child, &status, 0);
  if (sig == SIGKILL) {
    ASSERT_TRUE(WIFSIGNALED(status)) << program << " finished before it could be killed";
  } else {
    ASSERT_TRUE(WIFEXITED(status)) << program << " was killed by SIGTERM instead of stopping with a checkpoint";
    ASSERT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << program << " finished before the signal, or failed";
  }
  ASSERT_TRUE(fs::exists(checkpoint));
  EXPECT_FALSE(fs::exists(work_dir() / "b.h5")) << "a killed run must not leave a finished-looking output";
  // The stage's cost so far travels in the checkpoint, and the output's is the total.
  double prior_wall = 0, prior_cpu = 0;
  {
    const io::File file = io::File::open_read(checkpoint);
    const io::Group cost = file.root().open_group("provenance/run");
    prior_wall = cost.real_attribute("wall_seconds");
    prior_cpu = cost.real_attribute("cpu_seconds");
  }
  EXPECT_GT(prior_wall, 0.0) << "the checkpoint does not carry the stage's wall time so far";
  EXPECT_GT(prior_cpu, 0.0) << "the checkpoint does not carry the stage's CPU time so far";
  const Result resumed = run(program + joined + " -o b.h5 --set " + minutes);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  {
    const io::File file = io::File::open_read(work_dir() / "b.h5");
    const io::Group cost = file.root().open_group("provenance/run");
    EXPECT_GE(cost.real_attribute("wall_seconds"), prior_wall) << "the resumed run's cost leaves out the first run's";
    EXPECT_GE(cost.real_attribute("cpu_seconds"), prior_cpu);
  }
  EXPECT_FALSE(fs::exists(checkpoint)) << "the checkpoint is removed once the output is complete";
  const std::string diff = "h5diff --exclude-path /provenance " + (work_dir() / "a.h5").string() + " " +
                           (work_dir() / "b.h5").string() + " > /dev/null";
  EXPECT_EQ(std::system(diff.c_str()), 0) << program << ": resumed output differs from the uninterrupted one";
}
}  // namespace

TEST(Programs, KilledTriaxResumesFromItsCheckpointBitForBit) {
  expect_resume_bit_for_bit("gt-triax", {"-i", compacted(), "--threads", "1", "--set", "final_strain=0.01", "--set",
                                         "snapshot_strains=[0.0, 0.005]"});
}

// Ctrl-C, gt-run's stop, scancel and SLURM's time limit send SIGINT or SIGTERM: the stage
// writes a checkpoint where it is and exits 143 (SIGTERM), and the rerun ends bit for bit.
TEST(Programs, TerminatedTriaxCheckpointsWhereItIsAndResumesBitForBit) {
  expect_resume_bit_for_bit("gt-triax", {"-i", compacted(), "--threads", "1", "--set", "final_strain=0.02", "--set",
                                         "snapshot_strains=[0.0, 0.005]"},
                            SIGTERM);
}

TEST(Programs, TerminatedCompactionCheckpointsWhereItIsAndResumesBitForBit) {
  ASSERT_EQ(run("gt-pack --set count=150 --set solid_fraction=0.45 -o p150t.h5").exit_code, 0);
  expect_resume_bit_for_bit("gt-compact", {"-i", "p150t.h5", "--threads", "1"}, SIGTERM);
}

TEST(Programs, KilledJagerTriaxResumesFromItsCheckpointBitForBit) {
  ASSERT_EQ(run("gt-pack --set count=150 --set solid_fraction=0.45 -o p150j.h5").exit_code, 0);
  const Result compact = run("gt-compact -i p150j.h5 -o c150j.h5 --threads 1 --set model=jager");
  ASSERT_EQ(compact.exit_code, 0) << compact.err;
  const io::File file = io::open_checked((work_dir() / "c150j.h5").string(), {"graintrace.state"});
  EXPECT_EQ(file.root().open_group("contact_law").string_attribute("model"), "jager");
  // gt-triax inherits jager from the state (no model given) and resumes bit for bit.
  expect_resume_bit_for_bit("gt-triax", {"-i", "c150j.h5", "--threads", "1", "--set", "final_strain=0.004", "--set",
                                         "snapshot_strains=[0.0]"});
  const io::File out = io::open_checked((work_dir() / "b.h5").string(), {"graintrace.triax"});
  EXPECT_EQ(out.root().open_group("contact_law").string_attribute("model"), "jager");
}

// The contact law travels with the state: a later stage inherits it, refuses a different
// value naming both, and takes it with contact_override (a model change resets the history).
TEST(Programs, TriaxInheritsTheContactLawAndRefusesASilentChange) {
  ASSERT_EQ(run("gt-pack --set count=150 --set solid_fraction=0.45 -o p150f.h5").exit_code, 0);
  ASSERT_EQ(run("gt-compact -i p150f.h5 -o c150f.h5 --threads 1 --set friction=0.3").exit_code, 0);
  const std::string args = " -i c150f.h5 --threads 1 --set final_strain=0.0005 --set 'snapshot_strains=[0.0]'";
  ASSERT_EQ(run("gt-triax" + args + " -o t_inherit.h5").exit_code, 0);
  {
    const io::File file = io::open_checked((work_dir() / "t_inherit.h5").string(), {"graintrace.triax"});
    const auto names = file.root().read_strings("contact_law/parameter");
    const auto values = file.root().read<double>("contact_law/value");
    const auto at = std::find(names.begin(), names.end(), "friction");
    ASSERT_NE(at, names.end());
    EXPECT_EQ(values[static_cast<std::size_t>(at - names.begin())], 0.3);
  }
  const Result refused = run("gt-triax" + args + " --set friction=0.6 -o t_refused.h5");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("key 'friction': 0.6 differs from 0.3"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("contact_override"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(work_dir() / "t_refused.h5"));
  const Result model = run("gt-triax" + args + " --set model=jager -o t_model.h5");
  EXPECT_EQ(model.exit_code, 2);
  EXPECT_NE(model.err.find("key 'model': 'jager' differs from the contact model 'hertz_mindlin'"), std::string::npos)
      << model.err;
  EXPECT_EQ(run("gt-triax" + args + " --set friction=0.6 --set contact_override=true -o t_override.h5").exit_code, 0);
  const Result switched = run("gt-triax" + args + " --set model=jager --set contact_override=true -o t_switch.h5");
  EXPECT_EQ(switched.exit_code, 0) << switched.err;
  const Result unknown = run("gt-triax" + args + " --set linear_normal_stiffness=1e5 -o t_unknown.h5");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("not a parameter of contact model 'hertz_mindlin'"), std::string::npos) << unknown.err;
}

TEST(Programs, KilledCompactionResumesFromItsCheckpointBitForBit) {
  ASSERT_EQ(run("gt-pack --set count=150 --set solid_fraction=0.45 -o p150r.h5").exit_code, 0);
  expect_resume_bit_for_bit("gt-compact", {"-i", "p150r.h5", "--threads", "1"});
}

// Issue 8 §3: target_void_ratio. The friction search must end at the target within its
// tolerance, under the law's friction (restored), with the friction it used recorded, and refuse
// a target it cannot reach with exit 3 naming the key. Independent check: the void ratio is
// recomputed here from the cell and the radii, (det H - V_s) / V_s.
namespace {
double void_ratio_of(const std::string& state) {
  const io::File file = io::open_checked((work_dir() / state).string(), {"graintrace.state"});
  const auto lattice = file.root().read<double>("particles/all/box/edges");
  const auto radius = file.root().read<double>("particles/all/radius");
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> h(lattice.data());
  double solid = 0;
  for (double r : radius) solid += 4.0 / 3.0 * M_PI * r * r * r;
  return (std::abs(h.determinant()) - solid) / solid;
}
double law_value(const io::Group& root, const std::string& name) {
  const auto names = root.read_strings("contact_law/parameter");
  const auto values = root.read<double>("contact_law/value");
  const auto at = std::find(names.begin(), names.end(), name);
  return at == names.end() ? std::nan("") : values[static_cast<std::size_t>(at - names.begin())];
}
}  // namespace

TEST(Programs, CompactionReachesATargetVoidRatioByLoweringFriction) {
  const double settled = void_ratio_of(compacted());  // the same packing at mu 0.6 throughout
  const double target = settled - 0.012;
  const Result r = run("gt-compact -i " + compacted_packing() + " -o c_target.h5 --threads 1 --set target_void_ratio=" +
                       std::to_string(target));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double e = void_ratio_of("c_target.h5");
  EXPECT_NEAR(e, target, 0.003) << "tolerance: key void_ratio_tolerance's default";
  const io::File file = io::open_checked((work_dir() / "c_target.h5").string(), {"graintrace.state"});
  const io::Group compaction = file.root().open_group("compaction");
  EXPECT_LT(compaction.real_attribute("compaction_friction"), 0.6);
  EXPECT_NEAR(compaction.real_attribute("void_ratio"), e, 1e-12);
  EXPECT_EQ(law_value(file.root(), "friction"), 0.6) << "the law's friction is restored before the state is written";

  const Result looser = run("gt-compact -i " + compacted_packing() + " -o c_loose.h5 --threads 1 --set target_void_ratio=" +
                            std::to_string(settled + 0.05));
  EXPECT_EQ(looser.exit_code, 3) << looser.err;
  EXPECT_NE(looser.err.find("key 'target_void_ratio'"), std::string::npos) << looser.err;
  EXPECT_FALSE(fs::exists(work_dir() / "c_loose.h5"));
  const Result floor = run("gt-compact -i " + compacted_packing() + " -o c_floor.h5 --threads 1 --set target_void_ratio=" +
                           std::to_string(settled - 0.1) + " --set min_compaction_friction=0.4");
  EXPECT_EQ(floor.exit_code, 3) << floor.err;
  EXPECT_NE(floor.err.find("out of reach"), std::string::npos) << floor.err;
  EXPECT_FALSE(fs::exists(work_dir() / "c_floor.h5"));
}

// Issue 9 (gt-compact in minutes): a friction stage ends once the void ratio it is heading for
// lies above the target's tolerance (stage_forecast), instead of waiting for every tolerance;
// the last stage, under the law's friction, still waits for all of them. Same target, same
// tolerance, fewer steps: the step counter of the two states (/simulation step) says how many.
TEST(Programs, CompactionStagesEndOnTheirForecastAndStillReachTheTarget) {
  const double target = void_ratio_of(compacted()) - 0.012;
  const std::string args = "gt-compact -i " + compacted_packing() + " --threads 1 --set target_void_ratio=" +
                           std::to_string(target);
  ASSERT_EQ(run(args + " -o c_forecast.h5").exit_code, 0);
  ASSERT_EQ(run(args + " -o c_full.h5 --set stage_forecast=false").exit_code, 0);
  auto steps_of = [](const std::string& state) {
    const io::File file = io::open_checked((work_dir() / state).string(), {"graintrace.state"});
    return file.root().open_group("simulation").integer_attribute("step");
  };
  EXPECT_LT(steps_of("c_forecast.h5"), steps_of("c_full.h5"));
  for (const std::string state : {"c_forecast.h5", "c_full.h5"}) {
    EXPECT_NEAR(void_ratio_of(state), target, 0.003) << state << ": key void_ratio_tolerance's default";
    const io::File file = io::open_checked((work_dir() / state).string(), {"graintrace.state"});
    EXPECT_EQ(law_value(file.root(), "friction"), 0.6) << state;
  }
}

// The forecast's window of recent void ratios travels in the checkpoint: a killed search
// resumes to the same bits.
TEST(Programs, KilledFrictionSearchResumesFromItsCheckpointBitForBit) {
  const double target = void_ratio_of(compacted()) - 0.012;
  expect_resume_bit_for_bit("gt-compact", {"-i", compacted_packing(), "--threads", "1", "--set",
                                           "target_void_ratio=" + std::to_string(target)});
}

// Issue 13, classes 4-6 on a real compacted state: every refusal comes before the first step,
// names the key that causes it, and writes nothing.
TEST(Programs, TriaxRefusesHopelessLoadingsUpFrontNamingTheKey) {
  const std::string state = compacted();
  struct Case {
    std::string set;
    std::vector<std::string> needles;
  };
  const Case cases[] = {
      // 5. A step count beyond max_steps is refused with the estimate.
      {"--set shear_modulus=1e12 --set contact_override=true --set max_steps=1000", {"needs about", "max_steps"}},
      // 6. Rates that would crush the cell in a step name the rate's key, not the cell size.
      {"--set inertial_number=1 --set time_step=1e-5 --set force_time_step=true", {"inertial_number", "per step"}},
      {"--set axial_strain_rate=1000 --set time_step=1e-5 --set force_time_step=true", {"axial_strain_rate", "per step"}},
      // 6. A material too soft for the pressure names shear_modulus and max_overlap_ratio.
      {"--set shear_modulus=1e6 --set contact_override=true", {"shear_modulus", "too soft", "max_overlap_ratio"}},
      // 2026-12-16 extremes: 60 % strain on a small cell failed in the neighbour search part-way;
      // this cell (the default final_strain 0.46) is refused with the strain it does allow.
      {"", {"key 'final_strain' = 0.46", "neighbour cutoff", "allows -eps11 up to"}},
  };
  for (const auto& c : cases) {
    const Result r = run("gt-triax -i " + state + " -o never.h5 " + c.set);
    EXPECT_EQ(r.exit_code, 2) << c.set << "\n" << r.err;
    for (const auto& n : c.needles) EXPECT_NE(r.err.find(n), std::string::npos) << c.set << ": '" << n << "' not in " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(fs::exists(work_dir() / "never.h5"));
}

TEST(Programs, DamagedCheckpointIsNamedAndNoResumeStartsOver) {
  const std::string args = "gt-triax -i " + compacted() + " --threads 1 --set final_strain=0.0005 -o d.h5";
  // A checkpoint that is not HDF5 at all, then one whose kernel state was altered.
  std::ofstream(work_dir() / "d.h5.checkpoint") << "garbage";
  const Result garbage = run(args);
  EXPECT_EQ(garbage.exit_code, 2) << garbage.err;
  for (const char* n : {"d.h5.checkpoint", "damaged checkpoint", "--no-resume"})
    EXPECT_NE(garbage.err.find(n), std::string::npos) << n << " not in " << garbage.err;
  EXPECT_FALSE(fs::exists(work_dir() / "d.h5"));
  const Result fresh = run(args + " --no-resume");
  EXPECT_EQ(fresh.exit_code, 0) << fresh.err;
  EXPECT_TRUE(fs::exists(work_dir() / "d.h5"));
}

// A small scene of the paper's second assembly through every stage: 200 octahedral 7-sphere
// clusters packed loose (no member overlaps), compacted by the servo to 100 kPa and sheared a
// short way. The state carries the shape table and member contacts (/contacts/sub_sphere);
// the journal of member contacts balances (initial + created - broken = final); contact tracks
// (Figs. 5-6, sphere contacts as in the paper) are refused with the key named. Then gt-journal
// (both Table 2 populations: a neighbour pair is created only with one of its contacts, so its
// creations are at most the contacts'), gt-kinematics (Table 1 from member contacts), gt-graph
// (one edge per particle pair), gt-report (the sphere-cluster columns of the paper beside
// ours) and gt-xdmf (one vertex per member sphere).
TEST(Programs, ClusterSceneRunsThroughEveryStage) {
  ASSERT_EQ(run("gt-pack --set shape=cluster7 --set count=200 --set solid_fraction=0.3 --set seed=3 -o k200.h5")
                .exit_code,
            0);
  Result r = run("gt-compact -i k200.h5 -o kc200.h5 --threads 1 --set pressure_tolerance=0.05 "
                 "--set unbalanced_tolerance=0.05 --set kinetic_tolerance=0.01 --set check_interval=500");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  {
    const io::File file = io::open_checked((work_dir() / "kc200.h5").string(), {"graintrace.state"});
    const io::Group root = file.root();
    const auto names = root.read_strings("shapes/name");
    ASSERT_EQ(names.size(), 2u);
    EXPECT_EQ(names[1], "cluster7");
    const auto species = root.read<std::int32_t>("particles/all/species");
    EXPECT_TRUE(std::all_of(species.begin(), species.end(), [](std::int32_t s) { return s == 1; }));
    const auto subs = root.read<std::int32_t>("contacts/sub_sphere");
    ASSERT_GT(subs.size(), 400u);
    EXPECT_TRUE(std::any_of(subs.begin(), subs.end(), [](std::int32_t s) { return s > 0; }));
    EXPECT_TRUE(std::all_of(subs.begin(), subs.end(), [](std::int32_t s) { return s >= 0 && s < 7; }));
  }
  r = run("gt-triax -i kc200.h5 -o kt200.h5 --threads 1 --set final_strain=0.0005 --set track_count=0 "
          "--set snapshot_strains=[0.0,0.0001,0.0003] --set strong_check_interval=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::File file = io::open_checked((work_dir() / "kt200.h5").string(), {"graintrace.triax"});
  const io::Group root = file.root();
  const auto kind = root.read<std::uint8_t>("journal/kind");
  const auto created = std::count(kind.begin(), kind.end(), 0);
  const auto broken = std::count(kind.begin(), kind.end(), 1);
  const auto initial = static_cast<long>(root.dataset_shape("journal/initial/normal_force")[0]);
  const auto final_contacts = static_cast<long>(root.dataset_shape("contacts/particle_id")[0]);
  EXPECT_GT(created, 0);
  EXPECT_EQ(initial + created - broken, final_contacts);
  const auto strain = root.read<double>("series/strain");  // rows (eps11, eps22, eps33)
  EXPECT_LE(strain[strain.size() - 3], -0.0005);
  {
    // Strong state of clusters is the particle pair's, by its total normal force (the paper):
    // replaying the journal's pair crossings (sub-spheres -1) from /journal/initial/strong
    // must give, at the end (checked every step), the pairs whose total over the final
    // /contacts exceeds the mean pair total (strong_force_ratio 1).
    using Pair = std::pair<std::int64_t, std::int64_t>;
    std::set<Pair> strong;
    const auto initial_id = root.read<std::int64_t>("journal/initial/particle_id");
    const auto initial_strong = root.read<std::uint8_t>("journal/initial/strong");
    for (std::size_t k = 0; k < initial_strong.size(); ++k)
      if (initial_strong[k]) strong.insert({initial_id[2 * k], initial_id[2 * k + 1]});
    const auto id = root.read<std::int64_t>("journal/particle_id");
    const auto sub = root.read<std::int32_t>("journal/sub_sphere");
    std::size_t crossings = 0;
    for (std::size_t k = 0; k < kind.size(); ++k) {
      if (kind[k] < 2) continue;
      ++crossings;
      EXPECT_EQ(sub[2 * k], -1);
      EXPECT_EQ(sub[2 * k + 1], -1);
      const Pair pair{id[2 * k], id[2 * k + 1]};
      if (kind[k] == 2) {
        EXPECT_TRUE(strong.insert(pair).second) << "pair strong twice";
      } else {
        EXPECT_EQ(strong.erase(pair), 1u) << "pair weak while not strong";
      }
    }
    EXPECT_GT(crossings, 0u);
    std::map<Pair, double> total;
    const auto final_id = root.read<std::int64_t>("contacts/particle_id");
    const auto final_force = root.read<double>("contacts/normal_force");
    for (std::size_t k = 0; k < final_force.size(); ++k) total[{final_id[2 * k], final_id[2 * k + 1]}] += final_force[k];
    double mean = 0;
    for (const auto& [pair, f] : total) mean += f / static_cast<double>(total.size());
    std::set<Pair> expected;
    for (const auto& [pair, f] : total)
      if (f > mean) expected.insert(pair);
    EXPECT_GT(expected.size(), 10u);
    EXPECT_EQ(strong, expected);
  }
  // The cluster loading (member contacts, pair journal) is the same on 2 threads, and resumes
  // bit for bit after kill -9.
  r = run("gt-triax -i kc200.h5 -o kt200x2.h5 --threads 2 --set final_strain=0.0005 --set track_count=0 "
          "--set snapshot_strains=[0.0,0.0001,0.0003] --set strong_check_interval=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::system(("h5diff --exclude-path /provenance " + (work_dir() / "kt200.h5").string() + " " +
                         (work_dir() / "kt200x2.h5").string() + " > /dev/null")
                            .c_str()),
            0)
      << "1 and 2 threads differ";
  expect_resume_bit_for_bit("gt-triax", {"-i", "kc200.h5", "--threads", "1", "--set", "final_strain=0.001", "--set",
                                         "track_count=0", "--set", "strong_check_interval=10"});
  {
    // Every weak crossing of the resumed run carries a real threshold, including those of pairs
    // strong from the start whose last contact parted after the resume.
    const io::File resumed = io::open_checked((work_dir() / "b.h5").string(), {"graintrace.triax"});
    const auto kinds = resumed.root().read<std::uint8_t>("journal/kind");
    const auto threshold = resumed.root().read<double>("journal/mean_normal_force");
    std::size_t weak = 0;
    for (std::size_t k = 0; k < kinds.size(); ++k)
      if (kinds[k] == 3) {
        ++weak;
        EXPECT_GT(threshold[k], 0.0) << "row " << k;
      }
    EXPECT_GT(weak, 0u);
  }
  // Tracks follow sphere contacts only: refused, naming the key.
  r = run("gt-triax -i kc200.h5 -o kx200.h5 --threads 1 --set final_strain=0.0005");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("track_count"), std::string::npos) << r.err;

  r = run("gt-journal -i kt200.h5 -o kj200.h5 --set strong_reference_strain=0.0001");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  {
    const io::File j = io::open_checked((work_dir() / "kj200.h5").string(), {"graintrace.journal"});
    const auto contacts_created = j.root().read<std::int64_t>("contacts/rates/created");
    const auto neighbours_created = j.root().read<std::int64_t>("neighbours/rates/created");
    ASSERT_EQ(contacts_created.size(), neighbours_created.size());
    std::int64_t c = 0, n = 0;
    for (std::size_t k = 0; k < contacts_created.size(); ++k) {
      EXPECT_LE(neighbours_created[k], contacts_created[k]) << "interval " << k;
      c += contacts_created[k];
      n += neighbours_created[k];
    }
    EXPECT_GT(n, 0);
    EXPECT_LT(n, c);  // clusters touch at several members: some contacts join pairs already neighbours
    // The neighbours balance: start + created - separated = end = the distinct particle pairs of
    // the final /contacts (counted here from the triax file).
    const io::Group pairs = j.root().open_group("neighbours");
    const auto separated = j.root().read<std::int64_t>("neighbours/rates/separated");
    std::int64_t s = 0;
    for (auto v : separated) s += v;
    const auto final_pairs = root.read<std::int64_t>("contacts/particle_id");
    std::set<std::pair<std::int64_t, std::int64_t>> distinct;
    for (std::size_t k = 0; 2 * k < final_pairs.size(); ++k) distinct.insert({final_pairs[2 * k], final_pairs[2 * k + 1]});
    EXPECT_EQ(pairs.integer_attribute("count_end"), static_cast<std::int64_t>(distinct.size()));
    EXPECT_EQ(pairs.integer_attribute("count_start") + n - s, pairs.integer_attribute("count_end"));
    EXPECT_EQ(j.root().open_group("summary").integer_attribute("strong_by_pair"), 1);
  }
  r = run("gt-kinematics -i kt200.h5 -o kk200.h5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  {
    const io::File k = io::open_checked((work_dir() / "kk200.h5").string(), {"graintrace.kinematics"});
    const auto accepted = k.root().read<std::int64_t>("pairs/accepted");
    ASSERT_FALSE(accepted.empty());
    EXPECT_GT(accepted.back(), 50);
  }
  r = run("gt-graph -i kt200.h5 -o kg200.h5 --set chi_strains=[0.0001,0.0003] --set chain_reference_strain=0.0001");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run("gt-report -i kc200.h5 -i kt200.h5 -i kj200.h5 -i kk200.h5 -i kg200.h5 -o kr200/index.html");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  {
    std::ifstream in(work_dir() / "kr200" / "measures.yaml");
    const std::string measures((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* key : {"shape: clusters", "key: table2.neighbours.", "paper: table1.small.centers_t.clusters",
                            "paper: table2.contacts.", "paper: fig9.std_chi_d1.clusters"})
      EXPECT_NE(measures.find(key), std::string::npos) << key << " not in measures.yaml";
  }
  r = run("gt-xdmf -i kt200.h5 -o kx200/triax.xdmf");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  {
    const io::File x = io::File::open_read(work_dir() / "kx200" / "triax.xdmf.h5");
    const auto radius = x.root().read<double>("final/member_radius");
    EXPECT_EQ(radius.size(), 7u * 200u);
    const auto id = x.root().read<std::int64_t>("final/member_particle_id");
    EXPECT_EQ(std::count(id.begin(), id.end(), id.front()), 7);
  }
}

// gt-triax's key `records` (issue 11 §3): a run that records less keeps the bits of what it
// records. Against the full run (every record): the final state and /series are identical, a
// journal without strong_crossings holds exactly the full journal's creations and extinctions
// (same steps, pairs and counts), /tracks and the snapshots are absent when not asked for, and
// /records says what is there. The stages that read a missing record refuse the file with exit
// 2 naming /records; crossings without the journal are refused up front.
TEST(Programs, TriaxRecordsOnlyWhatItIsAskedForWithTheFullRunsBits) {
  const std::string state = compacted();
  const std::string common = " --threads 1 --set final_strain=0.002 --set 'snapshot_strains=[0.0, 0.001]' "
                             "--set 'track_window=[0.0, 0.001]' --set track_count=5 --set strong_check_interval=1";
  const Result full = run("gt-triax -i " + state + " -o full.h5" + common);
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const Result lean = run("gt-triax -i " + state + " -o lean.h5" + common + " --set 'records=[journal]'");
  ASSERT_EQ(lean.exit_code, 0) << lean.err;
  const Result none = run("gt-triax -i " + state + " -o none.h5" + common + " --set 'records=[]'");
  ASSERT_EQ(none.exit_code, 0) << none.err;
  const io::File f = io::open_checked((work_dir() / "full.h5").string(), {"graintrace.triax"});
  const io::File l = io::open_checked((work_dir() / "lean.h5").string(), {"graintrace.triax"});
  const io::File n = io::open_checked((work_dir() / "none.h5").string(), {"graintrace.triax"});
  EXPECT_EQ(f.root().string_attribute("records"), "journal strong_crossings tracks snapshots");
  EXPECT_EQ(l.root().string_attribute("records"), "journal");
  EXPECT_EQ(n.root().string_attribute("records"), "");
  for (const char* path : {"particles/all/position", "particles/all/velocity", "particles/all/angular_velocity",
                           "series/stress", "series/void_ratio", "series/friction_work"}) {
    SCOPED_TRACE(path);
    const auto reference = f.root().read<double>(path);
    EXPECT_EQ(l.root().read<double>(path), reference);
    EXPECT_EQ(n.root().read<double>(path), reference);
  }
  // The full journal's creations and extinctions are the lean journal, row for row.
  const auto kind = f.root().read<std::uint8_t>("journal/kind");
  const auto step = f.root().read<std::int64_t>("journal/step");
  const auto id = f.root().read<std::int64_t>("journal/particle_id");
  const auto count = f.root().read<std::int32_t>("journal/contact_count");
  std::vector<std::int64_t> kept_step, kept_id;
  std::vector<std::int32_t> kept_count;
  std::vector<std::uint8_t> kept_kind;
  long crossings = 0;
  for (std::size_t k = 0; k < kind.size(); ++k) {
    if (kind[k] > 1) {
      ++crossings;
      continue;
    }
    kept_kind.push_back(kind[k]);
    kept_step.push_back(step[k]);
    kept_id.insert(kept_id.end(), {id[2 * k], id[2 * k + 1]});
    kept_count.insert(kept_count.end(), {count[2 * k], count[2 * k + 1]});
  }
  EXPECT_GT(crossings, 10);
  EXPECT_GT(kept_kind.size(), 10u);
  EXPECT_EQ(l.root().read<std::uint8_t>("journal/kind"), kept_kind);
  EXPECT_EQ(l.root().read<std::int64_t>("journal/step"), kept_step);
  EXPECT_EQ(l.root().read<std::int64_t>("journal/particle_id"), kept_id);
  EXPECT_EQ(l.root().read<std::int32_t>("journal/contact_count"), kept_count);
  EXPECT_EQ(l.root().open_group("journal").integer_attribute("strong_check_interval"), 0);
  EXPECT_TRUE(f.root().has("tracks"));
  EXPECT_FALSE(l.root().has("tracks"));
  EXPECT_EQ(f.root().open_group("snapshots").children().size(), 4u);
  EXPECT_EQ(l.root().open_group("snapshots").children().size(), 0u);
  EXPECT_FALSE(n.root().has("journal"));

  const Result no_journal = run("gt-journal -i none.h5 -o j.h5");
  EXPECT_EQ(no_journal.exit_code, 2) << no_journal.err;
  EXPECT_NE(no_journal.err.find("none.h5: attribute /records = '': the loading stage recorded no journal, which "
                                "gt-journal reads"),
            std::string::npos)
      << no_journal.err;
  const Result no_snapshots = run("gt-kinematics -i lean.h5 -o k.h5");
  EXPECT_EQ(no_snapshots.exit_code, 2) << no_snapshots.err;
  EXPECT_NE(no_snapshots.err.find("lean.h5: attribute /records = 'journal': the loading stage recorded no snapshots"),
            std::string::npos)
      << no_snapshots.err;
  EXPECT_FALSE(fs::exists(work_dir() / "j.h5"));
  EXPECT_FALSE(fs::exists(work_dir() / "k.h5"));
  EXPECT_EQ(run("gt-journal -i lean.h5 -o j.h5").exit_code, 0) << "a journal without crossings is still a journal";
  const Result crossings_alone = run("gt-triax -i " + state + " -o x.h5" + common + " --set 'records=[strong_crossings]'");
  EXPECT_EQ(crossings_alone.exit_code, 2);
  EXPECT_NE(crossings_alone.err.find("key 'records': strong_crossings are rows of the journal"), std::string::npos)
      << crossings_alone.err;
  const Result misspelt = run("gt-triax -i " + state + " -o x.h5" + common + " --set 'records=[jornal]'");
  EXPECT_EQ(misspelt.exit_code, 2);
  EXPECT_NE(misspelt.err.find("key 'records': 'jornal' is not one of journal, strong_crossings, tracks, snapshots"),
            std::string::npos)
      << misspelt.err;
}
