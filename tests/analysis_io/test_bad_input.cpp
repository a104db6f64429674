// Bad inputs to the three programs: a one-line error naming the file and dataset (or key),
// exit code 2, and the previous output left as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "graintrace/core/sha256.hpp"
#include "run_program.hpp"
#include "triax_fixture.hpp"

using graintrace::fixture::run_program;
using graintrace::fixture::scratch;

namespace {

void expect_refused(const std::string& args, const std::vector<std::string>& needles) {
  const auto output = scratch("existing.h5");
  std::ofstream(output) << "previous output\n";
  const auto before = graintrace::sha256_file(output);
  const auto r = run_program(args + " -o existing.h5");
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "expected one line:\n" << r.err;
  for (const auto& needle : needles) EXPECT_NE(r.err.find(needle), std::string::npos) << needle << " not in: " << r.err;
  EXPECT_EQ(graintrace::sha256_file(output), before) << "output changed by a refused run";
}

}  // namespace

TEST(AnalysisBadInput, PackingGivenToJournal) {
  ASSERT_EQ(run_program("gt-pack --set count=20 -o packing.h5").exit_code, 0);
  for (const char* program : {"gt-journal", "gt-kinematics", "gt-graph"})
    expect_refused(std::string(program) + " -i packing.h5", {"packing.h5", "graintrace.packing", "graintrace.triax"});
}

TEST(AnalysisBadInput, MissingJournalKind) {
  graintrace::fixture::TriaxFixture f;
  f.initial = {{0, 1}};
  f.events = {{10, -0.001, 1, 0, 1}};
  f.omit = "/journal/kind";
  graintrace::fixture::write_triax(scratch("no_kind.h5"), f);
  expect_refused("gt-journal -i no_kind.h5", {"no_kind.h5", "/journal/kind", "missing"});
}

TEST(AnalysisBadInput, MissingSnapshotDataset) {
  graintrace::fixture::TriaxFixture f;
  graintrace::fixture::FixtureSnapshot s;
  s.name = "0a";
  s.id = {0};
  s.radius = {0.5};
  s.position = {Eigen::Vector3d(1, 1, 1)};
  f.snapshots = {s};
  f.omit = "/snapshots/0a/contact_point";
  graintrace::fixture::write_triax(scratch("no_point.h5"), f);
  expect_refused("gt-kinematics -i no_point.h5", {"no_point.h5", "/snapshots/0a/contact_point"});
}

TEST(AnalysisBadInput, UnknownParameter) {
  graintrace::fixture::TriaxFixture f;
  graintrace::fixture::write_triax(scratch("plain.h5"), f);
  expect_refused("gt-journal -i plain.h5 --set rate_intervall=0.01", {"rate_intervall"});
  expect_refused("gt-graph -i plain.h5 --set chain_hop_count=longest", {"chain_hop_count", "longest"});
  expect_refused("gt-kinematics -i plain.h5 --set rolling_convention=backwards", {"rolling_convention"});
}

TEST(AnalysisBadInput, InconsistentJournal) {
  graintrace::fixture::TriaxFixture f;
  f.events = {{10, -0.001, 1, 0, 1}};  // (0,1) parts but was never alive
  graintrace::fixture::write_triax(scratch("inconsistent.h5"), f);
  expect_refused("gt-journal -i inconsistent.h5", {"inconsistent.h5", "/journal", "not alive"});
}
