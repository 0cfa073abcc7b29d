#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "math/float_steps.hpp"

namespace crossray {
namespace {

std::uint32_t bitsOf(float f) { return std::bit_cast<std::uint32_t>(f); }

// Bit for bit what std::nextafter gives, on the edge cases and on ten million random floats.
TEST(FloatSteps, NeighboursEqualNextafter) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float edges[] = {0.0f,
                         -0.0f,
                         std::numeric_limits<float>::denorm_min(),
                         -std::numeric_limits<float>::denorm_min(),
                         std::numeric_limits<float>::min(),
                         -std::numeric_limits<float>::min(),
                         std::numeric_limits<float>::max(),
                         -std::numeric_limits<float>::max(),
                         kInf,
                         -kInf,
                         1.0f,
                         -1.0f};
  for (float f : edges) {
    EXPECT_EQ(bitsOf(nextFloatDown(f)), bitsOf(std::nextafter(f, -kInf))) << f;
    EXPECT_EQ(bitsOf(nextFloatUp(f)), bitsOf(std::nextafter(f, kInf))) << f;
  }
  std::mt19937 random(12);
  int compared = 0;
  for (int i = 0; i < 10'000'000; ++i) {
    const float f = std::bit_cast<float>(static_cast<std::uint32_t>(random()));
    if (std::isnan(f)) continue;
    ASSERT_EQ(bitsOf(nextFloatDown(f)), bitsOf(std::nextafter(f, -kInf))) << f;
    ASSERT_EQ(bitsOf(nextFloatUp(f)), bitsOf(std::nextafter(f, kInf))) << f;
    ++compared;
  }
  EXPECT_GT(compared, 9'900'000);
}

TEST(FloatSteps, RoundingBracketsTheDouble) {
  const double third = 1.0 / 3.0;
  EXPECT_LT(static_cast<double>(roundedDown(third)), third);
  EXPECT_GT(static_cast<double>(roundedUp(third)), third);
  EXPECT_EQ(bitsOf(roundedUp(third)), bitsOf(nextFloatUp(roundedDown(third))));
  EXPECT_EQ(roundedDown(0.5), 0.5f);  // exact in float: unchanged on both sides
  EXPECT_EQ(roundedUp(0.5), 0.5f);
  EXPECT_EQ(roundedDown(-third), -roundedUp(third));
  EXPECT_EQ(roundedUp(std::numeric_limits<double>::infinity()),
            std::numeric_limits<float>::infinity());
}

}  // namespace
}  // namespace crossray
