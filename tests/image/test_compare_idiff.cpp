// compareImagesIdiff (OpenImageIO 2.4 idiff's rules) on tiny images with closed-form results:
// values are multiples of 1/4, exact in float, so the sums are exact and EXPECT_DOUBLE_EQ
// (4 ulp) covers only the final sqrt / log10 rounding.
#include "image/compare.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace crossray {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// One channel per entry of `channels` (named R, G, ...), each width x height in row order.
Image make(int width, int height, std::vector<std::vector<float>> channels, int x0 = 0,
           int y0 = 0) {
  Image image = Image::withoutChannels(width, height);
  image.setFrame(x0, y0, 8, 8);
  const char* names[] = {"R", "G", "B"};
  for (std::size_t c = 0; c < channels.size(); ++c) {
    image.addChannel(names[c]).values = std::move(channels[c]);
  }
  return image;
}

TEST(CompareIdiff, UnionWindowAndChannelsByPosition) {
  // A: 2x1 at (0, 0) with R, G; B: 2x1 at (1, 0) with R only. The union is 3x1, 2 channels.
  const Image a = make(2, 1, {{0.25f, 0.5f}, {1, 1}});
  const Image b = make(2, 1, {{0.5f, 0.75f}}, 1, 0);
  CompareOptions o;
  o.fail = 0.8;  // only the G differences of 1 fail
  o.warn = 0.3;
  const IdiffResult r = compareImagesIdiff(a, b, o);
  EXPECT_EQ(r.width, 3);
  EXPECT_EQ(r.height, 1);
  EXPECT_EQ(r.channels, 2);
  EXPECT_EQ(r.pixels, 2u);  // A's: the percentages' base
  // |d| per (x, channel): R 0.25, 0, 0.75; G 1, 1, 0 (B has no G, A ends at x = 1).
  EXPECT_DOUBLE_EQ(r.meanError, 3.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.rmsError, std::sqrt((0.0625 + 0.5625 + 1 + 1) / 6.0));
  EXPECT_DOUBLE_EQ(r.psnr, 20.0 * std::log10(1.0 / r.rmsError));
  EXPECT_EQ(r.maxError, 1.0);  // the first of the ties: (0, 0) channel G
  EXPECT_EQ(r.maxX, 0);
  EXPECT_EQ(r.maxChannel, 1);
  EXPECT_EQ(r.failPixels, 2u);  // x = 0, 1 (G)
  EXPECT_EQ(r.warnPixels, 3u);  // and x = 2 (R 0.75)
  EXPECT_EQ(r.status, CompareStatus::Failure);
  o.allowFailures = 2;  // within: a pass, although 3 pixels warn
  EXPECT_EQ(compareImagesIdiff(a, b, o).status, CompareStatus::Pass);
  o.allowFailures = 1;
  o.failPercent = 100;  // 2 failures are 100% of A's 2 pixels: not over
  EXPECT_EQ(compareImagesIdiff(a, b, o).status, CompareStatus::Warning);
}

TEST(CompareIdiff, RelativeErrorOverTheMeanOfTheMagnitudes) {
  const Image a = make(1, 1, {{1}});
  const Image b = make(1, 1, {{-0.5f}});  // d = 1.5, mean(|a|, |b|) = 0.75: relative 2
  CompareOptions o;
  o.failRelative = 2.0;
  EXPECT_EQ(compareImagesIdiff(a, b, o).failPixels, 0u);
  o.failRelative = 1.99;
  EXPECT_EQ(compareImagesIdiff(a, b, o).failPixels, 1u);
}

TEST(CompareIdiff, NonFiniteValues) {
  const Image ones = make(3, 1, {{1, 1, 1}});
  // The first mismatched NaN / Inf only sets the max error to inf; a later infinity counts,
  // a later NaN does not (its relative error is taken as 0) but makes the max error NaN.
  IdiffResult r = compareImagesIdiff(ones, make(3, 1, {{kNaN, kInf, kNaN}}), {});
  EXPECT_EQ(r.failPixels, 1u);  // x = 1
  EXPECT_TRUE(std::isnan(r.maxError));
  EXPECT_EQ(r.maxX, 2);
  EXPECT_EQ(r.status, CompareStatus::Failure);
  r = compareImagesIdiff(ones, make(3, 1, {{1, kNaN, 1}}), {});
  EXPECT_EQ(r.failPixels, 0u);
  EXPECT_EQ(r.maxError, double(kInf));
  EXPECT_EQ(r.maxX, 1);
  EXPECT_EQ(r.meanError, 0.0);
  EXPECT_EQ(r.status, CompareStatus::Pass);
  // NaN matches NaN, +inf matches -inf.
  r = compareImagesIdiff(make(2, 1, {{kNaN, kInf}}), make(2, 1, {{kNaN, -kInf}}), {});
  EXPECT_EQ(r.maxError, 0.0);
  EXPECT_EQ(r.status, CompareStatus::Pass);
}

TEST(CompareIdiff, DifferenceImage) {
  const Image a = make(1, 1, {{0.25f}, {1}});
  const Image b = make(2, 1, {{0.75f, 0.5f}}, 0, 0);
  const Image signedDiff = idiffDifferenceImage(a, b, false, 2.0f);
  ASSERT_EQ(signedDiff.channels().size(), 2u);
  EXPECT_EQ(signedDiff.channels()[0].name, "R");
  EXPECT_EQ(signedDiff.channels()[1].name, "G");  // from A, which has more channels
  EXPECT_EQ(signedDiff.channels()[0].values, (std::vector<float>{-1, -1}));
  EXPECT_EQ(signedDiff.channels()[1].values, (std::vector<float>{2, 0}));
  // G is only in A: -abs gives 0 there (ImageBufAlgo::absdiff), A - B copies A's (sub).
  const Image absDiff = idiffDifferenceImage(a, b, true, 1.0f);
  EXPECT_EQ(absDiff.channels()[0].values, (std::vector<float>{0.5f, 0.5f}));
  EXPECT_EQ(absDiff.channels()[1].values, (std::vector<float>{0, 0}));
  // The same when B has the extra channel: copied, not negated.
  EXPECT_EQ(idiffDifferenceImage(b, a, false, 1.0f).channels()[1].values,
            (std::vector<float>{1, 0}));
}

}  // namespace
}  // namespace crossray
