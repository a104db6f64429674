// Parameter resolution (strict keys and types, canonical output) and SHA-256 known answers.
#include <gtest/gtest.h>
#include <graintrace_test/scratch.hpp>

#include <filesystem>
#include <fstream>
#include <functional>

#include "graintrace/core/error.hpp"
#include "graintrace/core/params.hpp"
#include "graintrace/core/sha256.hpp"

using namespace graintrace;

namespace {
ParamTable table() {
  ParamTable t;
  t.integer("count", 10, "", "n").real("friction", 0.6, "1", "mu").boolean("on", false, "flag").string("name", "x", "s")
      .real_list("strains", {0.01, 0.02}, "1", "list");
  return t;
}
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::bad_input);
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(Sha256, KnownAnswerFips180) {
  // FIPS 180-2 appendix B.1 test vector.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Params, DefaultsAndOverrides) {
  const auto p = Params::resolve(table(), YAML::Load("count: 5\nstrains: [0.1]"), "p.yaml", {"friction=0.3"});
  EXPECT_EQ(p.integer("count"), 5);
  EXPECT_DOUBLE_EQ(p.real("friction"), 0.3);
  EXPECT_FALSE(p.boolean("on"));
  EXPECT_EQ(p.real_list("strains"), std::vector<double>{0.1});
}

TEST(Params, UnknownKeyNamesFileLineColumn) {
  const auto m = message_of([] { (void)Params::resolve(table(), YAML::Load("count: 5\nfrction: 0.3\n"), "p.yaml"); });
  EXPECT_NE(m.find("p.yaml:2:1"), std::string::npos) << m;
  EXPECT_NE(m.find("frction"), std::string::npos) << m;
}

TEST(Params, WrongTypesAreRejected) {
  EXPECT_NE(message_of([] { (void)Params::resolve(table(), YAML::Load("count: 2.5"), "p.yaml"); }).find("expected an integer"),
            std::string::npos);
  EXPECT_NE(message_of([] { (void)Params::resolve(table(), YAML::Load("friction: abc"), "p.yaml"); }).find("key 'friction'"),
            std::string::npos);
  EXPECT_NE(message_of([] { (void)Params::resolve(table(), YAML::Load("on: 3"), "p.yaml"); }).find("true or false"),
            std::string::npos);
  EXPECT_NE(message_of([] { (void)Params::resolve(table(), YAML::Load("strains: 0.1"), "p.yaml"); }).find("a list"),
            std::string::npos);
}

TEST(Params, NonFiniteNumbersAreRejected) {
  for (const char* text : {"friction: .nan", "friction: nan", "friction: .inf"})
    EXPECT_NE(message_of([&] { (void)Params::resolve(table(), YAML::Load(text), "p.yaml"); }).find("friction"),
              std::string::npos)
        << text;
}

TEST(Params, MalformedAndBinaryFiles) {
  const auto& dir = graintrace::test::scratch_dir();
  const auto bad = (dir / "bad.yaml").string();
  { std::ofstream(bad) << "count: [1, 2\n"; }
  EXPECT_NE(message_of([&] { (void)Params::resolve_file(table(), bad); }).find("bad.yaml:"), std::string::npos);
  const auto binary = (dir / "binary.yaml").string();
  { std::ofstream(binary, std::ios::binary) << std::string("\0\1\2count", 8); }
  EXPECT_NE(message_of([&] { (void)Params::resolve_file(table(), binary); }).find("binary"), std::string::npos);
  EXPECT_NE(message_of([&] { (void)Params::resolve_file(table(), (dir / "missing.yaml").string()); }).find("missing.yaml"),
            std::string::npos);
}

TEST(Params, CanonicalYamlRoundTripsExactly) {
  const auto p = Params::resolve(table(), YAML::Load("friction: 0.1\nname: 'a: b'"), "p.yaml");
  const std::string text = p.canonical_yaml();
  EXPECT_EQ(text, "count: 10\nfriction: 0.1\nname: \"a: b\"\non: false\nstrains: [0.01, 0.02]\n");
  const auto again = Params::resolve(table(), YAML::Load(text), "again");
  EXPECT_EQ(again.canonical_yaml(), text);
  EXPECT_EQ(format_real(0.1 + 0.2), "0.30000000000000004");
}

TEST(Params, DescribeRoundTrip) {
  const auto rebuilt = ParamTable::from_describe_yaml(table().describe_yaml(), "described");
  ASSERT_EQ(rebuilt.specs().size(), table().specs().size());
  EXPECT_EQ(Params::resolve(rebuilt, YAML::Node(), "d").canonical_yaml(),
            Params::resolve(table(), YAML::Node(), "d").canonical_yaml());
}

// A program's optional records (a string list over fixed choices) and the records of its inputs
// it reads travel through --describe-params to the driver; a value outside the choices is refused.
TEST(Params, RecordsChoicesAndReadsSurviveTheDescription) {
  ParamTable t = table();
  t.string_list("records", {"journal", "tracks"}, "optional records").choices({"journal", "tracks", "snapshots"}).records();
  t.reads({"snapshots"});
  const auto rebuilt = ParamTable::from_describe_yaml(t.describe_yaml(), "described");
  const ParamSpec* records = rebuilt.records_param();
  ASSERT_NE(records, nullptr);
  EXPECT_EQ(records->name, "records");
  EXPECT_EQ(records->choices, (std::vector<std::string>{"journal", "tracks", "snapshots"}));
  ASSERT_TRUE(rebuilt.reads().has_value());
  EXPECT_EQ(*rebuilt.reads(), std::vector<std::string>{"snapshots"});
  EXPECT_FALSE(ParamTable::from_describe_yaml(table().describe_yaml(), "d").reads().has_value());
  EXPECT_EQ(message_of([&] { (void)Params::resolve(rebuilt, YAML::Load("records: [journal, jornal]"), "p.yaml"); }),
            "p.yaml:1:10: key 'records': 'jornal' is not one of journal, tracks, snapshots");
  EXPECT_EQ(Params::resolve(rebuilt, YAML::Load("records: []"), "p.yaml").string_list("records").size(), 0u);
  // A program built before `reads` existed printed the bare list: still read, declaring no reads.
  const auto old = ParamTable::from_describe_yaml("- {name: count, type: integer, default: '10'}\n", "old");
  ASSERT_EQ(old.specs().size(), 1u);
  EXPECT_FALSE(old.reads().has_value());
}
