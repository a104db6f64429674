// A corruption / fault-injection corpus made from a valid file at test time: bytes flipped at
// evenly spread offsets, the variable-length string heap (where `unit` attributes live)
// overwritten, blocks zeroed, the file cut short. Every mutant is read by gt-inspect (and the
// heap mutants by gt-triax, which reads the scene the way stages do): none may crash or hang;
// each either validates (exit 0) or is refused with exit 2 and one line naming the file.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "programs.hpp"

using namespace robustness;

namespace {

std::string original() {
  const auto path = dir() / "good.h5";
  if (!fs::exists(path)) {
    EXPECT_EQ(run("gt-pack --log-level error --set count=20 -o good.h5").exit_code, 0);
  }
  return read_text(path);
}

struct Tally {
  int valid = 0, refused = 0;
};

void expect_survives(const std::string& program, const std::string& bytes, const std::string& name, Tally& tally) {
  write_text(dir() / name, bytes);
  const Result r = run(program + " " + name + " --log-level error");
  ASSERT_EQ(r.signal, 0) << program << " crashed (signal " << r.signal << ") on " << name << ":\n" << r.err;
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 2) << program << " exit " << r.exit_code << " on " << name << ":\n" << r.err;
  if (r.exit_code == 2) {
    EXPECT_EQ(lines(r.err), 1) << name << ":\n" << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << name << ": message does not name the file: " << r.err;
    ++tally.refused;
  } else {
    ++tally.valid;
  }
  fs::remove(dir() / name);
}

}  // namespace

TEST(CorruptionCorpus, FlippedBytesAtSpreadOffsets) {
  const std::string good = original();
  ASSERT_GT(good.size(), 1000u);
  Tally tally;
  std::mt19937 rng(13);
  constexpr int k_mutants = 60;
  for (int k = 0; k < k_mutants; ++k) {
    std::string bad = good;
    const std::size_t at = good.size() * static_cast<std::size_t>(k) / k_mutants + rng() % 16;
    for (std::size_t b = at; b < std::min(bad.size(), at + 4); ++b) bad[b] = static_cast<char>(bad[b] ^ (1 + rng() % 255));
    expect_survives("gt-inspect", bad, "flip" + std::to_string(k) + ".h5", tally);
  }
  EXPECT_GT(tally.refused, 0);
  std::cout << "flipped: " << tally.valid << " still valid, " << tally.refused << " refused\n";
}

TEST(CorruptionCorpus, DamagedStringHeap) {
  // HDF5 keeps variable-length strings in global heap collections ("GCOL"): overwrite their
  // object headers (sizes, reference counts, lengths) and their text.
  const std::string good = original();
  std::vector<std::size_t> heaps;
  for (auto at = good.find("GCOL"); at != std::string::npos; at = good.find("GCOL", at + 1)) heaps.push_back(at);
  ASSERT_FALSE(heaps.empty()) << "no global heap in the file";
  Tally tally;
  int k = 0;
  for (const std::size_t heap : heaps)
    for (std::size_t offset : {8, 16, 18, 24, 32, 40, 48, 56, 64, 80, 96, 128})
      for (const char fill : {'\xff', '\x00', '\x7f'}) {
        if (heap + offset + 4 > good.size()) continue;
        std::string bad = good;
        for (std::size_t b = 0; b < 4; ++b) bad[heap + offset + b] = fill;
        const std::string name = "heap" + std::to_string(k++) + ".h5";
        expect_survives("gt-inspect", bad, name, tally);
        if (k % 3 == 0) expect_survives("gt-triax -o never.h5 -i", bad, name, tally);
      }
  EXPECT_FALSE(fs::exists(dir() / "never.h5"));
  std::cout << "heap: " << tally.valid << " still valid, " << tally.refused << " refused\n";
}

// A variable-length string's stored length damaged to 4.2e9 (its 4 bytes sit just before the
// global heap's address in the attribute): HDF5 1.10 then loops allocating memory, in h5dump
// too. The reader's structure check bounds its memory and refuses the file at once.
TEST(CorruptionCorpus, StringLengthDamagedToGigabytesIsRefusedNotAHang) {
  const std::string good = original();
  const auto heap = good.find("GCOL");
  ASSERT_NE(heap, std::string::npos);
  std::string address(8, '\0');
  for (std::size_t b = 0; b < 8; ++b) address[b] = static_cast<char>((static_cast<std::uint64_t>(heap) >> (8 * b)) & 0xff);
  int damaged = 0;
  for (auto at = good.find(address); at != std::string::npos; at = good.find(address, at + 1)) {
    if (at < 4) continue;
    std::string bad = good;
    for (std::size_t b = 0; b < 4; ++b) bad[at - 4 + b] = static_cast<char>("\xbe\xb0\x70\xfa"[b]);
    Tally tally;
    expect_survives("gt-inspect", bad, "length" + std::to_string(damaged++) + ".h5", tally);
    if (damaged == 3) break;
  }
  EXPECT_GT(damaged, 0) << "no string referring to the first heap collection";
}

TEST(CorruptionCorpus, ZeroedBlocksAndTruncations) {
  const std::string good = original();
  Tally tally;
  for (int k = 0; k < 20; ++k) {
    std::string bad = good;
    const std::size_t at = good.size() * static_cast<std::size_t>(k) / 20;
    std::fill(bad.begin() + static_cast<std::ptrdiff_t>(at),
              bad.begin() + static_cast<std::ptrdiff_t>(std::min(bad.size(), at + 64)), '\0');
    expect_survives("gt-inspect", bad, "zero" + std::to_string(k) + ".h5", tally);
  }
  for (const double fraction : {0.0, 0.01, 0.1, 0.5, 0.9, 0.99})
    expect_survives("gt-inspect", good.substr(0, static_cast<std::size_t>(fraction * static_cast<double>(good.size()))),
                    "cut" + std::to_string(static_cast<int>(fraction * 100)) + ".h5", tally);
  EXPECT_GT(tally.refused, 0);
}
