// Random placement: no overlaps, the requested fraction, reproducible bits, honest refusal.
#include <gtest/gtest.h>

#include "graintrace/core/error.hpp"
#include "graintrace/packing/random_packing.hpp"

#include <cmath>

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

// Octahedral clusters (Kuhn's 0.8 / 0.6 at 0.64): every member sphere clear of every member of
// every other particle at creation (the member-level overlap finder, independent of the
// placement code), the requested solid fraction by union volume (4.616634 r^3 each, to 1e-12),
// random orientations, reproducible bits.
TEST(RandomPacking, ClusterPackingHasNoMemberOverlaps) {
  packing::RandomPackingSpec spec;
  spec.count = 400;
  spec.shape = "cluster7";
  spec.solid_fraction = 0.3;
  const auto p = packing::make_random_packing(spec);
  ASSERT_EQ(p.size(), 400u);
  ASSERT_EQ(p.shapes.name.size(), 2u);
  EXPECT_EQ(p.shapes.name[1], "cluster7");
  EXPECT_EQ(p.shapes.sphere_offset[2] - p.shapes.sphere_offset[1], 7);
  const auto overlaps = packing::find_overlaps(p);
  EXPECT_EQ(overlaps.overlapping_pairs, 0u) << overlaps.max_relative_overlap;
  EXPECT_NEAR(packing::solid_fraction(p), spec.solid_fraction, 1e-12);
  double volume = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_EQ(p.species[k], 1);
    EXPECT_NEAR(p.mass[k], spec.density * 4.616634138545 * std::pow(p.radius[k], 3), 1e-9 * p.mass[k]);
    volume += 4.616634138545 * std::pow(p.radius[k], 3);
    const double norm = std::hypot(std::hypot(p.orientation[4 * k], p.orientation[4 * k + 1]),
                                   std::hypot(p.orientation[4 * k + 2], p.orientation[4 * k + 3]));
    EXPECT_NEAR(norm, 1.0, 1e-12);
  }
  EXPECT_NE(p.orientation[0], p.orientation[4]);  // orientations are random
  const auto again = packing::make_random_packing(spec);
  EXPECT_EQ(again.position, p.position);
  EXPECT_EQ(again.orientation, p.orientation);
}

TEST(RandomPacking, OverlapFinderSeesAPlantedMemberOverlapBetweenClusters) {
  packing::RandomPackingSpec spec;
  spec.count = 100;
  spec.shape = "cluster7";
  spec.solid_fraction = 0.2;
  auto p = packing::make_random_packing(spec);
  // Put particle 1 so that its central sphere reaches into the +x satellite of particle 0 (both
  // given the identity orientation): centres 0.64 r0 + 0.6 r0 + 0.8 r1 - 0.1 r0 apart along x.
  for (int a = 0; a < 4; ++a) p.orientation[a] = p.orientation[4 + a] = a == 0 ? 1.0 : 0.0;
  for (int a = 0; a < 3; ++a) p.position[3 + a] = p.position[a];
  p.position[3] += 1.14 * p.radius[0] + 0.8 * p.radius[1];
  const auto overlaps = packing::find_overlaps(p);
  EXPECT_GE(overlaps.overlapping_pairs, 1u);
  EXPECT_GT(overlaps.max_relative_overlap, 0.05);
  // A particle never overlaps itself, though its members overlap each other.
  spec.count = 1;
  EXPECT_EQ(packing::find_overlaps(packing::make_random_packing(spec)).overlapping_pairs, 0u);
}

TEST(RandomPacking, UnknownShapeIsRefusedNamingTheKey) {
  packing::RandomPackingSpec spec;
  spec.count = 10;
  spec.shape = "cube";
  try {
    (void)packing::make_random_packing(spec);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::bad_input);
    EXPECT_NE(std::string(e.what()).find("shape"), std::string::npos);
  }
}
