// Bilinear and trilinear filtering, GL's wrap rules, the MIP chain and the LOD (7.17-7.21).
// Texel values and weights below are small dyadic rationals, so the filters' results are exact
// in double: those checks use EXPECT_EQ / EXPECT_DOUBLE_EQ. Values that pass through a float
// texel store use EXPECT_FLOAT_EQ (4 float ulps).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "math/errors.hpp"
#include "texture/texture.hpp"
#include "texture_test_support.hpp"

namespace crossray {
namespace {

using test::constant;
using test::makeTexture;
constexpr TextureWrap kRepeat = TextureWrap::Repeat;
constexpr TextureWrap kClamp = TextureWrap::ClampToEdge;
constexpr TextureWrap kMirror = TextureWrap::MirroredRepeat;

// 2x2: texel (i, j) has red 1, 2, 4, 8 for (0,0), (1,0), (0,1), (1,1).
MipChain twoByTwo() {
  return makeTexture(
      2, 2, [](int i, int j) { return double(1 << (i + 2 * j)); }, constant(0.0));
}

// 4x4: red = column i, green = row j.
MipChain columnsAndRows() {
  return makeTexture(
      4, 4, [](int i, int) { return double(i); }, [](int, int j) { return double(j); });
}

TEST(Bilinear, TexelCentresReturnTheTexel) {
  const MipChain t = twoByTwo();
  // Centre of texel (i, j) = ((i + 1/2) / 2, (j + 1/2) / 2) (7.17): alpha = beta = 0.
  EXPECT_EQ(t.bilinear(0, Vec2(0.25, 0.25), kClamp, kClamp).r, 1.0);
  EXPECT_EQ(t.bilinear(0, Vec2(0.75, 0.25), kClamp, kClamp).r, 2.0);
  EXPECT_EQ(t.bilinear(0, Vec2(0.25, 0.75), kClamp, kClamp).r, 4.0);
  EXPECT_EQ(t.bilinear(0, Vec2(0.75, 0.75), kClamp, kClamp).r, 8.0);
  EXPECT_EQ(t.bilinear(0, Vec2(0.75, 0.75), kClamp, kClamp).a, 1.0);
}

TEST(Bilinear, MidpointsAverageTheirNeighbours) {
  const MipChain t = twoByTwo();
  EXPECT_EQ(t.bilinear(0, Vec2(0.5, 0.5), kClamp, kClamp).r, (1.0 + 2.0 + 4.0 + 8.0) / 4.0);
  EXPECT_EQ(t.bilinear(0, Vec2(0.5, 0.25), kClamp, kClamp).r, (1.0 + 2.0) / 2.0);
  EXPECT_EQ(t.bilinear(0, Vec2(0.25, 0.5), kClamp, kClamp).r, (1.0 + 4.0) / 2.0);
  // A quarter of the way from centre (0,0) to centre (1,1): weights (7.18) 9/16, 3/16, 3/16, 1/16.
  EXPECT_EQ(t.bilinear(0, Vec2(0.375, 0.375), kClamp, kClamp).r,
            (9.0 * 1.0 + 3.0 * 2.0 + 3.0 * 4.0 + 1.0 * 8.0) / 16.0);
}

TEST(Bilinear, RowZeroIsTAtZero) {
  // Row order (docs/textures.md): row j = 0 is sampled at small t.
  const MipChain t = columnsAndRows();
  EXPECT_EQ(t.bilinear(0, Vec2(0.125, 0.125), kClamp, kClamp).g, 0.0);
  EXPECT_EQ(t.bilinear(0, Vec2(0.125, 0.875), kClamp, kClamp).g, 3.0);
}

TEST(Bilinear, RepeatWrapsEachIndex) {
  const MipChain t = columnsAndRows();
  // s = -0.25: u = 4 s - 1/2 = -1.5, i = -2, alpha = 1/2; columns -2, -1 -> 2, 3.
  EXPECT_EQ(t.bilinear(0, Vec2(-0.25, 0.125), kRepeat, kRepeat).r, 2.5);
  // s = 1.25: u = 4.5, columns 4, 5 -> 0, 1.
  EXPECT_EQ(t.bilinear(0, Vec2(1.25, 0.125), kRepeat, kRepeat).r, 0.5);
  // s = 0: u = -1/2, columns -1, 0 -> 3, 0: the edge blends with the opposite edge.
  EXPECT_EQ(t.bilinear(0, Vec2(0.0, 0.125), kRepeat, kRepeat).r, 1.5);
  // Whole periods do not change anything.
  EXPECT_EQ(t.bilinear(0, Vec2(0.375 + 7.0, 0.625 - 3.0), kRepeat, kRepeat),
            t.bilinear(0, Vec2(0.375, 0.625), kRepeat, kRepeat));
}

TEST(Bilinear, ClampToEdgeRepeatsTheEdgeTexel) {
  const MipChain t = columnsAndRows();
  EXPECT_EQ(t.bilinear(0, Vec2(-0.25, 0.125), kClamp, kClamp).r, 0.0);
  EXPECT_EQ(t.bilinear(0, Vec2(1.25, 0.125), kClamp, kClamp).r, 3.0);
  EXPECT_EQ(t.bilinear(0, Vec2(0.0, 0.125), kClamp, kClamp).r, 0.0);
  EXPECT_EQ(t.bilinear(0, Vec2(1.0, 1.0), kClamp, kClamp).g, 3.0);
}

TEST(Bilinear, MirroredRepeatFollowsTheGlFormula) {
  const MipChain t = columnsAndRows();
  // GL 4.5 Table 8.20: (size - 1) - mirror((i mod 2 size) - size).
  // s = -0.25: columns -2, -1 -> 3 - mirror(6 - 4) = 1 and 3 - mirror(7 - 4) = 0.
  EXPECT_EQ(t.bilinear(0, Vec2(-0.25, 0.125), kMirror, kMirror).r, 0.5);
  // s = 1.25: columns 4, 5 -> 3 - mirror(0) = 3 and 3 - mirror(1) = 2.
  EXPECT_EQ(t.bilinear(0, Vec2(1.25, 0.125), kMirror, kMirror).r, 2.5);
  // s = 0: columns -1, 0 -> 0, 0: the image is mirrored about its edge.
  EXPECT_EQ(t.bilinear(0, Vec2(0.0, 0.125), kMirror, kMirror).r, 0.0);
  // s = 1.5 mirrors s = 0.5.
  EXPECT_EQ(t.bilinear(0, Vec2(1.5, 0.125), kMirror, kMirror).r, 1.5);
}

TEST(Bilinear, WrapModesApplyPerAxis) {
  const MipChain t = columnsAndRows();
  const Vec4 c = t.bilinear(0, Vec2(-0.25, -0.25), kRepeat, kClamp);
  EXPECT_EQ(c.r, 2.5);
  EXPECT_EQ(c.g, 0.0);
}

TEST(Bilinear, NonFiniteAndHugeCoordinatesStayDefined) {
  const MipChain t = columnsAndRows();
  // NaN samples as s = 0 (documented), never an out-of-range index.
  EXPECT_EQ(t.bilinear(0, Vec2(std::nan(""), 0.125), kClamp, kClamp).r, 0.0);
  EXPECT_EQ(t.bilinear(0, Vec2(kInfinity, 0.125), kClamp, kClamp).r, 0.0);
  EXPECT_EQ(t.bilinear(0, Vec2(1e300, 0.125), kClamp, kClamp).r, 3.0);
  const Vec4 huge = t.bilinear(0, Vec2(1e12 + 0.375, 0.125), kRepeat, kRepeat);
  EXPECT_GE(huge.r, 0.0);
  EXPECT_LE(huge.r, 3.0);
}

TEST(Texel, IntegerWrapRules) {
  const MipChain t = makeTexture(
      4, 1, [](int i, int) { return double(i); }, constant(0.0));
  // i = -8 .. 11; mirrored repeat has period 2w = 8: -1 -> 0 (mirrored about the edge), -4 -> 3.
  const int repeat[] = {0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3};
  const int clamp[] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3, 3, 3, 3};
  const int mirror[] = {0, 1, 2, 3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1, 2, 3};
  for (int k = 0; k < 20; ++k) {
    const int i = k - 8;
    EXPECT_EQ(t.texel(0, i, 0, kRepeat, kRepeat).r, repeat[k]) << "i = " << i;
    EXPECT_EQ(t.texel(0, i, 0, kClamp, kClamp).r, clamp[k]) << "i = " << i;
    EXPECT_EQ(t.texel(0, i, 0, kMirror, kMirror).r, mirror[k]) << "i = " << i;
  }
}

TEST(MipChain, FourByFourBoxAverages) {
  // red = i + 4 j
  const MipChain t = makeTexture(
      4, 4, [](int i, int j) { return double(i + 4 * j); }, constant(0.5));
  ASSERT_EQ(t.levelCount(), 3);
  EXPECT_EQ(t.width(1), 2);
  EXPECT_EQ(t.height(1), 2);
  EXPECT_EQ(t.texel(1, 0, 0, kClamp, kClamp).r, (0 + 1 + 4 + 5) / 4.0);
  EXPECT_EQ(t.texel(1, 1, 0, kClamp, kClamp).r, (2 + 3 + 6 + 7) / 4.0);
  EXPECT_EQ(t.texel(1, 0, 1, kClamp, kClamp).r, (8 + 9 + 12 + 13) / 4.0);
  EXPECT_EQ(t.texel(1, 1, 1, kClamp, kClamp).r, (10 + 11 + 14 + 15) / 4.0);
  EXPECT_EQ(t.texel(2, 0, 0, kClamp, kClamp).r, 7.5);  // the mean of 0 .. 15
  EXPECT_EQ(t.texel(2, 0, 0, kClamp, kClamp).g, 0.5);
  EXPECT_EQ(t.texels(2).size(), 4u);
}

TEST(MipChain, OddSizesUseThreeTapWeights) {
  // 5 x 3, red = column i: level 1 is 2 x 1. Along x, child 0 weighs columns 0, 1, 2 by
  // (2, 2, 1)/5 and child 1 columns 2, 3, 4 by (1, 2, 2)/5; along y all three rows by 1/3.
  const MipChain t = makeTexture(
      5, 3, [](int i, int) { return double(i); }, [](int, int j) { return double(j); });
  ASSERT_EQ(t.levelCount(), 3);
  EXPECT_EQ(t.width(1), 2);
  EXPECT_EQ(t.height(1), 1);
  EXPECT_FLOAT_EQ(static_cast<float>(t.texel(1, 0, 0, kClamp, kClamp).r), 0.8f);  // (0*2+1*2+2*1)/5
  EXPECT_FLOAT_EQ(static_cast<float>(t.texel(1, 1, 0, kClamp, kClamp).r), 3.2f);  // (2*1+3*2+4*2)/5
  EXPECT_FLOAT_EQ(static_cast<float>(t.texel(1, 0, 0, kClamp, kClamp).g), 1.0f);  // (0+1+2)/3
  // No texel is dropped: the last level is the image's mean.
  EXPECT_FLOAT_EQ(static_cast<float>(t.texel(2, 0, 0, kClamp, kClamp).r), 2.0f);
}

TEST(MipChain, WeightsSumToOne) {
  // A constant image stays constant at every level of odd and even sizes.
  for (const auto& [w, h] : {std::pair{5, 3}, std::pair{7, 7}, std::pair{9, 2}, std::pair{1, 11}}) {
    const MipChain t = makeTexture(w, h, constant(0.7), constant(0.3));
    for (int level = 0; level < t.levelCount(); ++level) {
      for (int j = 0; j < t.height(level); ++j) {
        for (int i = 0; i < t.width(level); ++i) {
          EXPECT_FLOAT_EQ(static_cast<float>(t.texel(level, i, j, kClamp, kClamp).r), 0.7f)
              << w << "x" << h << " level " << level;
        }
      }
    }
  }
}

TEST(MipChain, LastLevelIsTheMean) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (const auto& [w, h] : {std::pair{16, 8}, std::pair{5, 3}, std::pair{13, 6}}) {
    std::vector<float> rgba(static_cast<std::size_t>(w * h * 4));
    double sum = 0.0;
    for (std::size_t k = 0; k < rgba.size(); ++k) {
      rgba[k] = static_cast<float>(uniform(rng));
      if (k % 4 == 0) sum += rgba[k];
    }
    const MipChain t = MipChain::build(w, h, rgba);
    const double last = t.texel(t.levelCount() - 1, 0, 0, kClamp, kClamp).r;
    // Each level rounds to float once: a few float ulps of a value below 1.
    EXPECT_NEAR(last, sum / (w * h), 1e-6) << w << "x" << h;
  }
}

TEST(MipChain, LevelCountAndSizesFollowGl) {
  const std::pair<int, int> sizes[] = {{1, 1}, {256, 256}, {5, 3}, {1, 7}, {1024, 1}, {640, 480}};
  for (const auto& [w, h] : sizes) {
    const MipChain t = makeTexture(w, h, constant(0.0), constant(0.0));
    const int expected = static_cast<int>(std::floor(std::log2(std::max(w, h)))) + 1;
    EXPECT_EQ(t.levelCount(), expected) << w << "x" << h;
    for (int k = 0; k < t.levelCount(); ++k) {
      EXPECT_EQ(t.width(k), std::max(1, w >> k));
      EXPECT_EQ(t.height(k), std::max(1, h >> k));
      EXPECT_EQ(t.texels(k).size(), static_cast<std::size_t>(t.width(k) * t.height(k) * 4));
    }
  }
}

TEST(MipChain, RejectsBadSizes) {
  EXPECT_THROW(MipChain::build(0, 4, {}), InputError);
  EXPECT_THROW(MipChain::build(4, -1, {}), InputError);
  EXPECT_THROW(MipChain::build(2, 2, std::vector<float>(15)), InputError);
}

TEST(Lod, FromDerivatives) {
  // (7.20) on a 256 x 256 texture: one texel per pixel is lambda 0, four is lambda 2.
  EXPECT_EQ(lodFromDerivatives(Vec2(1.0 / 256, 0.0), Vec2(0.0, 1.0 / 256), 256, 256), 0.0);
  EXPECT_EQ(lodFromDerivatives(Vec2(4.0 / 256, 0.0), Vec2(0.0, 4.0 / 256), 256, 256), 2.0);
  // Anisotropic footprint: the larger of rho_x, rho_y.
  EXPECT_EQ(lodFromDerivatives(Vec2(4.0 / 256, 0.0), Vec2(0.0, 1.0 / 256), 256, 256), 2.0);
  EXPECT_EQ(lodFromDerivatives(Vec2(0.0, 1.0 / 256), Vec2(0.0, 8.0 / 256), 256, 256), 3.0);
  // rho_x = |(3, 4)| = 5 texels.
  EXPECT_DOUBLE_EQ(lodFromDerivatives(Vec2(3.0 / 256, 4.0 / 256), Vec2(0.0), 256, 256),
                   std::log2(5.0));
  // Non-square: u = w s, v = h t.
  EXPECT_EQ(lodFromDerivatives(Vec2(1.0 / 512, 0.0), Vec2(0.0, 2.0 / 128), 512, 128), 1.0);
  // No footprint: -infinity, magnification.
  EXPECT_EQ(lodFromDerivatives(Vec2(0.0), Vec2(0.0), 256, 256), -kInfinity);
}

MipChain randomTexture(int w, int h, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto random = [&](int, int) { return uniform(rng); };
  return makeTexture(w, h, random, random);
}

TEST(Trilinear, BlendsAdjacentLevels) {
  const MipChain t = randomTexture(256, 256, 7);
  const Vec2 st(0.3141, 0.7182);
  const Vec4 l1 = t.bilinear(1, st, kRepeat, kRepeat);
  const Vec4 l2 = t.bilinear(2, st, kRepeat, kRepeat);
  const Vec4 l3 = t.bilinear(3, st, kRepeat, kRepeat);
  // (7.21): lambda = 1.5 is the average of levels 1 and 2; 2.25 weighs level 2 by 3/4.
  const Vec4 mid = t.trilinear(st, 1.5, kRepeat, kRepeat);
  const Vec4 quarter = t.trilinear(st, 2.25, kRepeat, kRepeat);
  for (int c = 0; c < 4; ++c) {
    EXPECT_DOUBLE_EQ(mid[c], 0.5 * l1[c] + 0.5 * l2[c]);
    EXPECT_DOUBLE_EQ(quarter[c], 0.75 * l2[c] + 0.25 * l3[c]);
  }
  EXPECT_EQ(t.trilinear(st, 2.0, kRepeat, kRepeat), l2);
}

TEST(Trilinear, MagnificationAndClamping) {
  const MipChain t = randomTexture(16, 8, 11);
  const Vec2 st(0.4, 0.55);
  const Vec4 base = t.bilinear(0, st, kClamp, kClamp);
  // lambda <= 0 (and -infinity, NaN) is GL magnification: level 0 bilinear.
  EXPECT_EQ(t.trilinear(st, 0.0, kClamp, kClamp), base);
  EXPECT_EQ(t.trilinear(st, -3.0, kClamp, kClamp), base);
  EXPECT_EQ(t.trilinear(st, -kInfinity, kClamp, kClamp), base);
  EXPECT_EQ(t.trilinear(st, std::nan(""), kClamp, kClamp), base);
  // Small positive lambda already blends in level 1.
  const Vec4 small = t.trilinear(st, 0.25, kClamp, kClamp);
  const Vec4 level1 = t.bilinear(1, st, kClamp, kClamp);
  EXPECT_DOUBLE_EQ(small.r, 0.75 * base.r + 0.25 * level1.r);
  // Beyond the last level (16 x 8: levels 0 .. 4) lambda clamps to it (GL's rule).
  const Vec4 last = t.bilinear(4, st, kClamp, kClamp);
  EXPECT_EQ(t.trilinear(st, 4.0, kClamp, kClamp), last);
  EXPECT_EQ(t.trilinear(st, 4.5, kClamp, kClamp), last);
  EXPECT_EQ(t.trilinear(st, kInfinity, kClamp, kClamp), last);
  EXPECT_EQ(t.width(4), 1);
}

}  // namespace
}  // namespace crossray
