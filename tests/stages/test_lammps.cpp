// gt-lammps end to end (issue 12 §1): the same loading as gt-triax run by LAMMPS over MPI.
// - Reference: gt-triax on the same state, same model (hertz_mindlin), same dt and skin, the
//   lateral servo's feedback switched off in both (relaxation_time 1e30 s: L22 = L33 = rate/2,
//   the constant-volume feed-forward, so the two servos' different laws do not enter), from a
//   state without tangential history (a LAMMPS data file cannot carry pair history).
//   * friction 0 (normal Hertz, the deforming periodic cell, the integrator, the box and
//     velocity conventions), on the 150-sphere packing jammed frictionless: p, q and Z at every
//     series row of the first 2000 steps agree to 1e-6 relative (q relative to p, as q starts
//     near 0); measured: 3.7e-9 (p), 1.7e-9 (q/p), Z equal.
//   * friction 0.6 (adds mindlin_rescale/force against our hertz_mindlin), on the 150-sphere
//     compacted state stepped once with friction 0: they do NOT agree to 1e-6; measured: p to
//     3.1e-6 or 3.6e-5 at step 100, over 2000 steps p to 1.2e-3 or 8.1e-3 (two builds whose
//     start states differed in rounding only: the trajectories part, so these numbers are a
//     draw). Tolerances here: p 3e-2, q 3e-2 p, Z 5e-2 over the first 2000 steps, and 1e-4 on
//     p at step 100. The causes, measured one by one in
//     docs/lammps.md: fix deform's first step (no box rate: contacts through the periodic
//     boundary miss L (image shift); no LAMMPS input avoids it), LAMMPS's slip velocity with the
//     radii r, and no turn of the stored force about the normal. With all of them switched to
//     LAMMPS's in our code the agreement is the frictionless one.
// - Two spheres under fix move, each step's LAMMPS kinematics replayed through hertz_mindlin:
//   equal to rounding where the two tangential laws coincide (increment, rescale, cap, parting),
//   and each difference shown and removed by switching to LAMMPS's slip kinematics.
// - The LAMMPS-made file validates, its journal balances (initial + created - broken = final),
//   and gt-journal, gt-kinematics, gt-graph and gt-report run on it.
// - Errors: no LAMMPS (exit 2, naming the key), jager (exit 2, naming 'model'), LAMMPS's own
//   ERROR line quoted with exit 4.
// The tests skip with a message when lmp or mpirun is absent (scripts/setup-extras.sh installs
// them; CI does).
#include <graintrace/contact/hertz_mindlin.hpp>
#include <graintrace/io/h5.hpp>
#include <graintrace/io/schema.hpp>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <tuple>

#include "stage_runner.hpp"

namespace fs = std::filesystem;
using namespace graintrace;
using namespace stage_tests;

namespace {

bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && ::access((fs::path(dir) / name).c_str(), X_OK) == 0) return true;
  return false;
}

#define SKIP_WITHOUT_LAMMPS()                                                                               \
  do {                                                                                                      \
    if (!on_path("lmp") || !on_path("mpirun"))                                                              \
      GTEST_SKIP() << "LAMMPS (lmp) or mpirun not on PATH: scripts/setup-extras.sh installs the Debian "    \
                      "packages lammps and openmpi-bin";                                                    \
  } while (0)

/// The 150-sphere compacted state stepped once in a fixed cell with friction 0: its stored
/// tangential forces are capped to 0, so it holds no tangential history (made once).
const std::string& frictionless() {
  static const std::string name = [] {
    const auto cache = graintrace::test::process_scratch_dir();
    const std::string state = (cache / "c150_t0.h5").string();
    const Result r = run("gt-compact -i " + compacted() + " -o " + state +
                         " --threads 1 --set mode=fixed --set steps=1 --set friction=0 --set contact_override=true");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return state;
  }();
  return name;
}

/// The 150-sphere packing compacted frictionless (normal damping 0.03 of critical on every
/// contact, which lets it come to rest): jammed at mu 0, so a frictionless loading deforms it
/// without the collapse a frictional state suffers when its friction is taken away (made once).
const std::string& jammed_frictionless() {
  static const std::string name = [] {
    const std::string state = (graintrace::test::process_scratch_dir() / "f150.h5").string();
    const Result r = run("gt-compact -i " + compacted_packing() + " -o " + state +
                         " --threads 1 --set friction=0 --set normal_damping_ratio=0.03 --set damping_only_sticking=false");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return state;
  }();
  return name;
}

// Both loadings: the friction is set (contact_override), axial rate 20 s-1, the servo's feedback
// off, series every 100 steps, two snapshot pairs; final_strain 5e-4 is 2109 steps here.
std::string common(double friction) {
  return " --threads 1 --set friction=" + std::to_string(friction) +
         " --set contact_override=true --set axial_strain_rate=20 --set relaxation_time=1e30 --set final_strain=0.0005 "
         "--set series_interval=100 --set 'snapshot_strains=[0.0, 0.0001]' --set snapshot_increment=0.00002";
}
const std::string k_triax_only = " --set servo_integral_time=0 --set servo_filter_time=0 --set track_count=0";

struct Series {
  std::vector<std::int64_t> step, contacts;
  std::vector<double> p, q, z;
};
Series read_series(const fs::path& path) {
  const io::File file = io::open_checked(path.string(), {"graintrace.triax"});
  const io::Group root = file.root();
  return {root.read<std::int64_t>("series/step"), root.read<std::int64_t>("series/contact_count"),
          root.read<double>("series/pressure"), root.read<double>("series/deviator_stress"),
          root.read<double>("series/coordination")};
}

/// The LAMMPS-made file with friction 0.6 on 2 MPI ranks (made once; several tests read it).
const fs::path& lammps_file() {
  static const fs::path path = [] {
    const fs::path out = graintrace::test::process_scratch_dir() / "lammps150.h5";
    const Result r = run("gt-lammps -i " + frictionless() + " -o " + out.string() + common(0.6) + " --set ranks=2");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }();
  return path;
}

struct Worst {
  double p = 0, q = 0, z = 0;
  std::size_t rows = 0;
};
/// Largest relative differences of b against a over the rows of the first `steps` steps.
Worst compare(const Series& a, const Series& b, std::int64_t steps = 2000) {
  Worst w;
  for (std::size_t k = 0; k < a.step.size() && k < b.step.size(); ++k) {
    EXPECT_EQ(a.step[k], b.step[k]) << "row " << k;
    if (a.step[k] - a.step.front() > steps) break;
    w.p = std::max(w.p, std::abs(b.p[k] - a.p[k]) / a.p[k]);
    w.q = std::max(w.q, std::abs(b.q[k] - a.q[k]) / a.p[k]);
    w.z = std::max(w.z, std::abs(b.z[k] - a.z[k]) / a.z[k]);
    ++w.rows;
  }
  return w;
}

// ---- two spheres under prescribed motion: LAMMPS's pair granular against hertz_mindlin ----------
// LAMMPS moves sphere 2 (radius 0.8 mm) against sphere 1 (1 mm, held) with fix move and dumps
// positions, velocities, spins and forces at every step; the replay feeds the dumped kinematics
// of each step through our make_kinematics and HertzMindlinModel::evaluate (step 0: LAMMPS's
// setup, no increment, as our first evaluation) and compares the force on sphere 2.

struct TwoSphereFrame {
  std::int64_t step = 0;
  std::array<std::array<double, 15>, 2> atom{};  ///< x, v, omega, f, torque of atoms 1 and 2
};

/// Runs LAMMPS (serial lmp) on a two-sphere scene with `motion` (fix move lines and runs) and
/// friction mu; returns the dumped frames.
std::vector<TwoSphereFrame> two_sphere_run(const std::string& name, const std::string& motion, double mu) {
  const fs::path dir = work_dir() / ("two_" + name);
  fs::create_directories(dir);
  {
    std::ofstream in(dir / "in.two");
    in << "units si\natom_style sphere\ndimension 3\nboundary f f f\ncomm_modify vel yes\natom_modify map array\n"
          "region box block -0.01 0.01 -0.01 0.01 -0.01 0.01\ncreate_box 1 box\n"
          "create_atoms 1 single 0 0 0\ncreate_atoms 1 single 1.798e-3 0 0\n"
          "set atom 1 diameter 2.0e-3 density 2650\nset atom 2 diameter 1.6e-3 density 2650\n"
          "pair_style granular\n"
          "pair_coeff * * hertz/material 6.67e10 0.0 0.15 tangential mindlin_rescale/force NULL 0.0 "
       << mu
       << " damping viscoelastic\n"
          "neighbor 1e-4 bin\nneigh_modify delay 0 every 1 check yes\ntimestep 1.0e-8\n"
          "group one id 1\ngroup two id 2\nfix hold one move linear 0 0 0\n"
          "dump d all custom 1 two.dump id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz\n"
          "dump_modify d sort id format float %.17g\n"
       << motion;
  }
  const std::string command = "cd " + dir.string() + " && lmp -in in.two -log log.two -screen none -nocite > lmp.out 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::vector<TwoSphereFrame> frames;
  std::ifstream dump(dir / "two.dump");
  std::string line;
  while (std::getline(dump, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      frames.emplace_back();
      std::getline(dump, line);
      frames.back().step = std::stoll(line);
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      for (int k = 0; k < 2; ++k) {
        std::getline(dump, line);
        std::istringstream row(line);
        int id = 0;
        row >> id;
        for (double& value : frames.back().atom[static_cast<std::size_t>(id - 1)]) row >> value;
      }
    }
  }
  return frames;
}

struct Replay {
  double worst = 0;         ///< max |f - f_LAMMPS| / |f_LAMMPS| on sphere 2 over the frames
  double cap_ratio = 0;     ///< max |f_t| / (mu f_n) reached (1: sliding)
  double tangential = 0;    ///< max |f_t|, N
  std::size_t frames = 0;
};

/// Replays LAMMPS's kinematics through hertz_mindlin. lammps_kinematics: the slip velocity with
/// the centre-to-surface radii r (LAMMPS) instead of r - delta/2, and no turn of the stored force
/// about the normal by the mean spin (LAMMPS has none).
Replay replay(const std::vector<TwoSphereFrame>& frames, double mu, bool lammps_kinematics) {
  using contact::HertzMindlinModel;
  const double r1 = 1.0e-3, r2 = 0.8e-3, g = 6.67e10 / (2.0 * 1.15), dt = 1.0e-8;
  const HertzMindlinModel::Constants c{contact::effective_young_modulus(g, 0.15),
                                       contact::effective_shear_modulus(g, 0.15), mu, g, 0.15};
  HertzMindlinModel::History<double> history{{0.0, 0.0, 0.0}};
  geom::Vec3 previous_normal(1, 0, 0);
  double previous_overlap = 0;
  Replay out;
  for (const TwoSphereFrame& f : frames) {
    auto vec = [&](int atom, int at) {
      const auto& a = f.atom[static_cast<std::size_t>(atom)];
      return geom::Vec3(a[static_cast<std::size_t>(at)], a[static_cast<std::size_t>(at + 1)],
                        a[static_cast<std::size_t>(at + 2)]);
    };
    const geom::Vec3 branch = vec(1, 0) - vec(0, 0), dv = vec(1, 3) - vec(0, 3), w1 = vec(0, 6), w2 = vec(1, 6);
    contact::PairKinematics<double> k =
        contact::make_kinematics(branch, dv, w1, w2, r1, r2, 1.0, 1.0, f.step == 0 ? 0.0 : dt, previous_normal,
                                 previous_overlap);
    if (k.overlap <= 0.0) {  // apart: the kernel clears the pair's overlap (the next touch is a first touch)
      EXPECT_EQ(vec(1, 9).norm(), 0.0) << "step " << f.step;
      previous_overlap = 0.0;
      continue;
    }
    if (lammps_kinematics) {
      const geom::Vec3 n = contact::to_vec3(k.normal);
      k.relative_velocity = contact::to_v3(dv - (r1 * w1 + r2 * w2).cross(n));
      k.twirl_angle = 0.0;
    }
    const contact::ModelOutput<double> o = HertzMindlinModel::evaluate(c, k, history);
    previous_normal = contact::to_vec3(k.normal);
    previous_overlap = k.overlap;
    const geom::Vec3 ours = contact::to_vec3(o.force), theirs = vec(1, 9);
    out.worst = std::max(out.worst, (ours - theirs).norm() / theirs.norm());
    const double ft = contact::to_vec3(o.tangential_force).norm();
    out.tangential = std::max(out.tangential, ft);
    out.cap_ratio = std::max(out.cap_ratio, ft / (mu * o.normal_force));
    ++out.frames;
  }
  return out;
}

const std::string k_slide_first = "fix m two move linear 0 0.05 0.0\nrun 100\nunfix m\n";

}  // namespace

// On the jammed frictionless state, loaded undamped. (From the frictional state with its
// friction taken away the packing collapses from 100 kPa to ~1 kPa in these steps, and the
// collapse amplifies rounding: the same comparison there read 2.6e-7 or 2.1e-6 at step 2000
// depending on the last bits of the compacted state, measured with two builds.)
TEST(Lammps, FrictionlessAgreesWithTriaxToOneInAMillionOverTheFirst2000Steps) {
  SKIP_WITHOUT_LAMMPS();
  const std::string undamped = common(0.0) + " --set normal_damping_ratio=0";
  const Result triax = run("gt-triax -i " + jammed_frictionless() + " -o triax.h5" + undamped + k_triax_only);
  ASSERT_EQ(triax.exit_code, 0) << triax.err;
  const Result lammps = run("gt-lammps -i " + jammed_frictionless() + " -o lammps.h5" + undamped + " --set ranks=1");
  ASSERT_EQ(lammps.exit_code, 0) << lammps.err;
  const Series a = read_series(work_dir() / "triax.h5");
  const Series b = read_series(work_dir() / "lammps.h5");
  ASSERT_EQ(a.step.size(), b.step.size());
  const Worst w = compare(a, b);
  EXPECT_EQ(w.rows, 21u);  // steps 0, 100, ..., 2000
  EXPECT_LT(w.p, 1e-6);
  EXPECT_LT(w.q, 1e-6);
  EXPECT_LT(w.z, 1e-6);
  // The loading moved the packing: the comparison is not of two copies of the input. (The
  // deviator, not p: both servos hold p at its target, so how far p strays by step 2000 is a
  // fluctuation, 6 Pa or 100 Pa depending on the last bits of the state.)
  EXPECT_GT(std::abs(a.q[20] - a.q[0]), 1e-3 * a.p[0]);
  EXPECT_LT(std::abs(a.p[20] - a.p[0]), 1e-2 * a.p[0]);  // and the servo held p
  std::cout << "friction 0, first 2000 steps: max |dp|/p " << w.p << ", |dq|/p " << w.q << ", |dZ|/Z " << w.z
            << "; q moved by " << std::abs(a.q[20] - a.q[0]) / a.p[0] << " p\n";
}

// Contact damping mapped one for one (gt-lammps: damping tsuji with the restitution whose
// Tsuji alpha is 2 sqrt(1.5) x normal_damping_ratio, limit_damping): frictionless, the normal
// part always on (damping_only_sticking false), in a cell held still (axial rate 1e-6 s-1, so
// fix deform's missing first-step box rate, which would give boundary pairs a wrong approach
// speed, does not enter). The frictionless state collapses from 100 kPa (no friction holds
// it), so the damping works on real velocities. Measured on a 500-sphere state: 1e-8 to 1000
// steps, then rounding amplified by the collapse (5e-7 in p, 2e-6 in q at 2000); here held to
// 1e-7 over the first 1000 steps. The damping must matter: undamped, p at step 1000 differs.
TEST(Lammps, ContactDampingAgreesWithTriaxInAStillCell) {
  SKIP_WITHOUT_LAMMPS();
  const auto still = [](bool damped) {
    return std::string(" --threads 1 --set friction=0 --set contact_override=true --set axial_strain_rate=1e-6 "
                       "--set relaxation_time=1e30 --set final_strain=3e-11 --set series_interval=100 "
                       "--set 'snapshot_strains=[0.0]' --set snapshot_increment=1e-12 --set damping_only_sticking=false") +
           (damped ? " --set normal_damping_ratio=0.05" : "");
  };
  const Result triax = run("gt-triax -i " + frictionless() + " -o damped_triax.h5" + still(true) + k_triax_only);
  ASSERT_EQ(triax.exit_code, 0) << triax.err;
  const Result lammps = run("gt-lammps -i " + frictionless() + " -o damped_lammps.h5" + still(true) + " --set ranks=1");
  ASSERT_EQ(lammps.exit_code, 0) << lammps.err;
  {  // the provenance states the mapping and what differs
    const io::File file = io::open_checked((work_dir() / "damped_lammps.h5").string(), {"graintrace.triax"});
    const auto differences = file.root().read_strings("lammps/differences");
    EXPECT_TRUE(std::any_of(differences.begin(), differences.end(), [](const std::string& d) {
      return d.find("damping tsuji with restitution") != std::string::npos;
    }));
  }
  const Result undamped = run("gt-triax -i " + frictionless() + " -o undamped_triax.h5" + still(false) + k_triax_only);
  ASSERT_EQ(undamped.exit_code, 0) << undamped.err;
  const Series a = read_series(work_dir() / "damped_triax.h5");
  const Series b = read_series(work_dir() / "damped_lammps.h5");
  const Series c = read_series(work_dir() / "undamped_triax.h5");
  const Worst w = compare(a, b, 1000);
  EXPECT_GE(w.rows, 11u);  // steps 0, 100, ..., 1000
  EXPECT_LT(w.p, 1e-7);
  EXPECT_LT(w.q, 1e-7);
  EXPECT_LT(w.z, 1e-7);
  ASSERT_GT(c.p.size(), 10u);
  EXPECT_GT(std::abs(c.p[10] - a.p[10]), 1e-3 * a.p[10]) << "the damping changed nothing";
  std::cout << "damped, friction 0, still cell, first 1000 steps: max |dp|/p " << w.p << ", |dq|/p " << w.q
            << ", |dZ|/Z " << w.z << "\n";
  // What LAMMPS cannot do is refused, naming the key.
  const Result body = run("gt-lammps -i " + frictionless() + " -o never.h5" + still(false) +
                          " --set body_damping_ratio=0.05");
  EXPECT_EQ(body.exit_code, 2) << body.err;
  EXPECT_NE(body.err.find("key 'body_damping_ratio'"), std::string::npos) << body.err;
  const Result tangential = run("gt-lammps -i " + frictionless() + " -o never.h5" + still(false) +
                                " --set tangential_damping_ratio=0.05");
  EXPECT_EQ(tangential.exit_code, 2) << tangential.err;
  EXPECT_NE(tangential.err.find("key 'tangential_damping_ratio'"), std::string::npos) << tangential.err;
  EXPECT_FALSE(fs::exists(work_dir() / "never.h5"));
}

TEST(Lammps, WithFrictionAgreesWithTriaxOnlyToTheMeasuredTolerance) {
  SKIP_WITHOUT_LAMMPS();
  const Result triax = run("gt-triax -i " + frictionless() + " -o triax.h5" + common(0.6) + k_triax_only);
  ASSERT_EQ(triax.exit_code, 0) << triax.err;
  ASSERT_TRUE(fs::exists(lammps_file()));
  const Series a = read_series(work_dir() / "triax.h5");
  const Series b = read_series(lammps_file());
  ASSERT_EQ(a.step.size(), b.step.size());
  const Worst w = compare(a, b);
  EXPECT_EQ(w.rows, 21u);
  // The trajectories part (docs/lammps.md), and how far they have parted by a given step
  // depends on the last bits of the start: two builds whose compactions differed in rounding
  // only measured 3.1e-6 and 3.6e-5 at step 100, and (p, q, Z) maxima of (1.2e-3, 3.9e-3,
  // 1.8e-2) and (8.1e-3, 1.06e-2, 1.45e-2) over 2000 steps. Held to about 3x the larger.
  EXPECT_LT(std::abs(b.p[1] - a.p[1]) / a.p[1], 1e-4);  // step 100
  EXPECT_LT(w.p, 3e-2);
  EXPECT_LT(w.q, 3e-2);
  EXPECT_LT(w.z, 5e-2);
  EXPECT_GT(std::abs(a.q[20]), 0.3 * a.p[20]);  // friction carried a deviator
  std::cout << "friction 0.6, first 2000 steps: max |dp|/p " << w.p << ", |dq|/p " << w.q << ", |dZ|/Z " << w.z << "\n";
}

TEST(Lammps, FileValidatesJournalBalancesAndDownstreamStagesRun) {
  SKIP_WITHOUT_LAMMPS();
  ASSERT_TRUE(fs::exists(lammps_file()));
  {
    const io::File file = io::open_checked(lammps_file().string(), {"graintrace.triax"});
    const io::Group root = file.root();
    const auto kind = root.read<std::uint8_t>("journal/kind");
    const auto created = std::count(kind.begin(), kind.end(), 0);
    const auto broken = std::count(kind.begin(), kind.end(), 1);
    const auto initial = static_cast<long>(root.dataset_shape("journal/initial/normal_force")[0]);
    const auto final_contacts = static_cast<long>(root.dataset_shape("contacts/particle_id")[0]);
    EXPECT_EQ(initial + created - broken, final_contacts);
    EXPECT_GT(created + broken, 0);
    EXPECT_EQ(std::count(kind.begin(), kind.end(), 2), 0);  // pair/tracker records no crossings
    EXPECT_EQ(root.open_group("snapshots").children().size(), 4u);
    EXPECT_TRUE(root.has("lammps"));
  }
  const std::string in = " -i " + lammps_file().string();
  const Result journal = run("gt-journal" + in + " -o journal.h5 --set strong_reference_strain=0.0001");
  EXPECT_EQ(journal.exit_code, 0) << journal.err;
  const Result kinematics = run("gt-kinematics" + in + " -o kinematics.h5");
  EXPECT_EQ(kinematics.exit_code, 0) << kinematics.err;
  const Result graph = run("gt-graph" + in + " -o graph.h5 --set 'chi_strains=[0.0, 0.0001]' --set chain_reference_strain=0.0001");
  EXPECT_EQ(graph.exit_code, 0) << graph.err;
  if (journal.exit_code == 0 && kinematics.exit_code == 0 && graph.exit_code == 0) {
    const Result report = run("gt-report -i " + frictionless() + in + " -i journal.h5 -i kinematics.h5 -i graph.h5 -o report/index.html");
    EXPECT_EQ(report.exit_code, 0) << report.err;
    std::ifstream html(work_dir() / "report" / "index.html");
    std::stringstream text;
    text << html.rdbuf();
    EXPECT_NE(text.str().find("Loading run by LAMMPS"), std::string::npos);  // the report says what made the file
  }
}

TEST(Lammps, RefusesMissingLammpsAndJagerWithExit2) {
  const Result missing = run("gt-lammps -i " + compacted() + " -o never.h5 --set lammps=/nonexistent/lmp");
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_NE(missing.err.find("key 'lammps'"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("apt-get install lammps"), std::string::npos) << missing.err;
  SKIP_WITHOUT_LAMMPS();
  const Result jager = run("gt-lammps -i " + compacted() + " -o never.h5 --set model=jager --set contact_override=true");
  EXPECT_EQ(jager.exit_code, 2) << jager.err;
  EXPECT_NE(jager.err.find("key 'model'"), std::string::npos) << jager.err;
  EXPECT_NE(jager.err.find("Jaeger"), std::string::npos) << jager.err;
  EXPECT_FALSE(fs::exists(work_dir() / "never.h5"));
}

TEST(Lammps, QuotesLammpsOwnErrorLineWithExit4) {
  SKIP_WITHOUT_LAMMPS();
  // The real LAMMPS, given a command-line option it does not know: its own ERROR line.
  const fs::path wrapper = work_dir() / "lmp-bad-option";
  {
    std::ofstream w(wrapper);
    w << "#!/bin/sh\nexec lmp -no-such-option \"$@\"\n";
  }
  ::chmod(wrapper.c_str(), 0755);
  const Result r = run("gt-lammps -i " + frictionless() + " -o never.h5" + common(0.6) + " --set lammps=" + wrapper.string());
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("ERROR: Invalid command-line argument"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(work_dir() / "never.h5"));
}

// Where the two tangential laws coincide, LAMMPS's mindlin_rescale/force and hertz_mindlin give
// the same force to rounding: the increment -k_t v_t dt with k_t = 8 G* a, the rescale by
// a/a_old on unloading only (none at a first touch), the Coulomb cap mu f_n, the history
// dropped when the spheres part (measured 2e-16 to 1.3e-15 relative). Where they differ, the replay names the difference: with LAMMPS's slip
// kinematics (radii r, no turn about the normal) the forces agree to rounding again, and the
// remaining difference of the out-of-plane turn (projection and magnitude restored in LAMMPS,
// an exact rotation in ours) is second order (measured 1.5e-12). docs/lammps.md lists them.
TEST(Lammps, TwoSphereReplayNamesEveryTangentialDifference) {
  SKIP_WITHOUT_LAMMPS();
  // Tangential slide with a slight normal opening (unloading: the rescale), loading while
  // sliding, and sliding at the Coulomb cap while unloading.
  for (const auto& [name, motion, mu] :
       std::vector<std::tuple<std::string, std::string, double>>{
           {"slide", "fix m two move linear 0 0.05 0.02\nrun 400\n", 0.6},
           {"approach", "fix m two move linear -0.002 0.05 0.01\nrun 400\n", 0.1},
           {"cap", "fix m two move linear 0.001 0.3 0.0\nrun 400\n", 0.1},
           // slide, part (apart from step 300), touch again at step 500 with a new history
           {"part", k_slide_first + "fix m two move linear 1.0 0.05 0.0\nrun 300\nunfix m\n"
                    "fix m two move linear -1.0 0.05 0.0\nrun 400\n", 0.6}}) {
    SCOPED_TRACE(name);
    const auto frames = two_sphere_run(name, motion, mu);
    ASSERT_EQ(frames.size(), name == "part" ? 801u : 401u);
    const Replay r = replay(frames, mu, false);
    EXPECT_LT(r.worst, 1e-13);
    EXPECT_GT(r.tangential, 0.1);  // N: the tangential law was exercised
    if (name == "cap") {
      EXPECT_NEAR(r.cap_ratio, 1.0, 1e-12);  // it slid
    }
    std::cout << name << ": max |df|/|f| " << r.worst << "\n";
  }
  // Sphere 2 spinning about z at its centre (rolling without moving): LAMMPS's slip velocity
  // uses the radii r, ours the lever r - delta/2 that the torques of both codes use: they differ
  // by delta / (2 r) (measured 1.7e-4); with LAMMPS's kinematics they agree to rounding.
  {
    const auto frames = two_sphere_run("roll", "fix m two move rotate 1.798e-3 0 0 0 0 1 0.1\nrun 400\n", 0.6);
    const Replay ours = replay(frames, 0.6, false), theirs = replay(frames, 0.6, true);
    EXPECT_GT(ours.worst, 1e-5);
    EXPECT_LT(theirs.worst, 1e-13);
    std::cout << "roll: ours " << ours.worst << ", with LAMMPS's slip kinematics " << theirs.worst << "\n";
  }
  // Slide, then sphere 2 spinning about the contact normal (x): ours turns the stored force with
  // the pair's mean spin about n, LAMMPS keeps it fixed (measured 3.2e-6 over 300 steps).
  {
    const auto frames =
        two_sphere_run("twirl", k_slide_first + "fix m two move rotate 1.798e-3 5e-8 0 1 0 0 0.1\nrun 300\n", 0.6);
    const Replay ours = replay(frames, 0.6, false), theirs = replay(frames, 0.6, true);
    EXPECT_GT(ours.worst, 1e-6);
    EXPECT_LT(theirs.worst, 1e-13);
    std::cout << "twirl: ours " << ours.worst << ", with LAMMPS's slip kinematics " << theirs.worst << "\n";
  }
  // Slide, then sphere 2 orbiting sphere 1 about y: the normal turns out of the x-y plane and
  // sphere 2 spins with it. Left: the projection against our rotation, second order.
  {
    const auto frames = two_sphere_run("orbit", k_slide_first + "fix m two move rotate 0 0 0 0 1 0 0.1\nrun 300\n", 0.6);
    const Replay ours = replay(frames, 0.6, false), theirs = replay(frames, 0.6, true);
    EXPECT_GT(ours.worst, 1e-5);
    EXPECT_LT(theirs.worst, 1e-10);
    std::cout << "orbit: ours " << ours.worst << ", with LAMMPS's slip kinematics " << theirs.worst << "\n";
  }
}
