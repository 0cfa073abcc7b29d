#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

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

// Bit for bit the branching definition through std::nextafter, on the edges (zeros, the
// smallest denormals, the float range's ends, infinities) and on a million random doubles
// of every magnitude and sign within the float range (the callers' contract).
TEST(FloatSteps, RoundingEqualsNextafterOnTheWrongSide) {
  const auto down = [](double x) {
    const float f = static_cast<float>(x);
    return static_cast<double>(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity())
                                      : f;
  };
  const auto up = [](double x) {
    const float f = static_cast<float>(x);
    return static_cast<double>(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity())
                                      : f;
  };
  const double tiny = std::numeric_limits<float>::denorm_min();
  const double largest = std::numeric_limits<float>::max();
  std::vector<double> xs = {0.0,
                            -0.0,
                            tiny,
                            -tiny,
                            tiny / 4.0,
                            -tiny / 4.0,
                            1e-300,
                            -1e-300,
                            largest,
                            -largest,
                            largest * (1.0 + 0x1p-26),
                            -largest * (1.0 + 0x1p-26),
                            std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(),
                            1.0 / 3.0,
                            -1.0 / 3.0};
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  std::uniform_int_distribution<int> exponent(-160, 126);  // within the float range
  for (int i = 0; i < 1000000; ++i) {
    const double x = std::ldexp(mantissa(rng), exponent(rng));
    xs.push_back(i % 2 ? x : -x);
  }
  for (const double x : xs) {
    ASSERT_EQ(bitsOf(roundedDown(x)), bitsOf(down(x))) << x;
    ASSERT_EQ(bitsOf(roundedUp(x)), bitsOf(up(x))) << x;
  }
}

// The two comparisons roundsToAtLeast replaces, |x| < limit and |float(x)| < limit, on every
// double within 4096 steps of the threshold and of the limit, for limits whose float below is
// even (a tie at the midpoint rounds down) and odd (it rounds up), and on NaN and infinity.
TEST(FloatSteps, RoundsToAtLeastDecidesLikeTheFloatRounding) {
  const auto reference = [](double x, float limit) {
    return std::abs(x) < static_cast<double>(limit) && std::abs(static_cast<float>(x)) < limit;
  };
  const float limits[] = {1.844e18f, nextFloatUp(1.844e18f), 1.0f, nextFloatUp(1.0f), 1.5e-30f};
  for (const float limit : limits) {
    const double bound = roundsToAtLeast(limit);
    EXPECT_TRUE(reference(std::nextafter(bound, 0.0), limit)) << limit;
    EXPECT_FALSE(reference(bound, limit)) << limit;
    for (const double centre : {bound, static_cast<double>(limit)}) {
      double x = centre;
      for (int step = 0; step < 4096; ++step) x = std::nextafter(x, 0.0);
      for (int step = 0; step < 8192; ++step, x = std::nextafter(x, 2.0 * centre)) {
        ASSERT_EQ(std::abs(x) < bound, reference(x, limit)) << x << " " << limit;
        ASSERT_EQ(std::abs(-x) < bound, reference(-x, limit)) << -x << " " << limit;
      }
    }
    EXPECT_FALSE(std::abs(std::numeric_limits<double>::quiet_NaN()) < bound);
    EXPECT_FALSE(std::numeric_limits<double>::infinity() < bound);
  }
  // 1.0f's float below has an odd mantissa (0x3F7FFFFF): the midpoint 1 - 2^-25 rounds up to 1.
  EXPECT_EQ(roundsToAtLeast(1.0f), 1.0 - 0x1p-25);
  // Above 1.0f the float below, 1, is even: the midpoint 1 + 2^-24 rounds down to it.
  EXPECT_EQ(roundsToAtLeast(nextFloatUp(1.0f)), 1.0 + 0x1p-24 + 0x1p-52);
}

}  // namespace
}  // namespace crossray
