// Random placement: no overlaps, the requested fraction, reproducible bits, honest refusal.
#include <gtest/gtest.h>

#include "graintrace/core/error.hpp"
#include "graintrace/packing/random_packing.hpp"

using namespace graintrace;

TEST(RandomPacking, PaperSceneHasNoOverlapsAndTheRequestedFraction) {
  packing::RandomPackingSpec spec;  // 6400 spheres, paper's sizes
  const auto p = packing::make_random_packing(spec);
  ASSERT_EQ(p.size(), 6400u);
  const auto overlaps = packing::find_overlaps(p);
  EXPECT_EQ(overlaps.overlapping_pairs, 0u) << overlaps.max_relative_overlap;
  EXPECT_NEAR(packing::sphere_solid_fraction(p), spec.solid_fraction, 1e-12);
  for (double r : p.radius) {
    EXPECT_GE(2 * r, 0.075e-3);
    EXPECT_LE(2 * r, 0.28e-3);
  }
}

TEST(RandomPacking, OverlapFinderSeesAPlantedOverlap) {
  packing::RandomPackingSpec spec;
  spec.count = 200;
  auto p = packing::make_random_packing(spec);
  // Move sphere 1 onto sphere 0, shifted by half of sphere 0's radius (across the boundary too).
  for (int a = 0; a < 3; ++a) p.position[3 + a] = p.position[a];
  p.position[3] += 0.5 * p.radius[0];
  const auto overlaps = packing::find_overlaps(p);
  EXPECT_GE(overlaps.overlapping_pairs, 1u);
  EXPECT_GT(overlaps.max_relative_overlap, 0.5);
}

TEST(RandomPacking, SameSeedSameBitsOtherSeedOtherPacking) {
  packing::RandomPackingSpec spec;
  spec.count = 500;
  const auto a = packing::make_random_packing(spec);
  const auto b = packing::make_random_packing(spec);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.radius, b.radius);
  spec.seed = 2;
  const auto c = packing::make_random_packing(spec);
  EXPECT_NE(a.position, c.position);
}

TEST(RandomPacking, UnreachableFractionIsRefusedWithReason) {
  packing::RandomPackingSpec spec;
  spec.count = 300;
  spec.solid_fraction = 0.64;
  try {
    (void)packing::make_random_packing(spec);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::bad_input);
    EXPECT_NE(std::string(e.what()).find("solid_fraction"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("random"), std::string::npos);
  }
  // Below the cap but above what random sequential addition of equal spheres reaches (0.38).
  spec.sizes = packing::SizeDistribution(1e-4, 1e-4, 1e-4);
  spec.solid_fraction = 0.45;
  spec.max_attempts = 20000;
  EXPECT_THROW((void)packing::make_random_packing(spec), Error);
}
