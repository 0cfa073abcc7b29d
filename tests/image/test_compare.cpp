// compareImages against closed-form metrics on tiny images whose values (multiples of 1/4)
// are exact in float, so sums and squares are exact in double: EXPECT_DOUBLE_EQ (4 ulp)
// covers only the final sqrt / log10 rounding.
#include "image/compare.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

#include "math/errors.hpp"

namespace crossray {
namespace {

// 2x2 images with channels R and G; values listed in row order (x fastest, top row first).
Image twoByTwo(std::vector<float> r, std::vector<float> g) {
  Image image = Image::withoutChannels(2, 2);
  image.addChannel("R").values = std::move(r);
  image.addChannel("G").values = std::move(g);
  return image;
}

TEST(Compare, ClosedFormMetrics) {
  const Image a = twoByTwo({0, 0, 0, 0}, {1, 1, 1, 1});
  const Image b = twoByTwo({0.25f, 0, 0.25f, 0.5f}, {1, 0.25f, 1, 1});
  CompareOptions o;
  o.fail = 0.3;  // only the 0.5 and 0.75 differences fail
  o.warn = 0.2;
  o.failPercent = 100.0;  // two of four pixels fail: not enough to fail ...
  o.warnPercent = 0.0;    // ... but any warning pixel warns
  const CompareResult r = compareImages(a, b, o);
  ASSERT_EQ(r.perChannel.size(), 2u);
  const ErrorStats& red = r.perChannel[0];
  EXPECT_EQ(red.channel, "R");
  EXPECT_EQ(red.values, 4u);
  EXPECT_DOUBLE_EQ(red.meanAbs, 0.25);                // (0.25 + 0 + 0.25 + 0.5) / 4
  EXPECT_DOUBLE_EQ(red.rms, std::sqrt(0.375 / 4.0));  // (1/16 + 1/16 + 1/4) / 4
  EXPECT_DOUBLE_EQ(red.psnr, 10.0 * std::log10(4.0 / 0.375));
  EXPECT_DOUBLE_EQ(red.maxAbs, 0.5);
  EXPECT_EQ(red.maxX, 1);
  EXPECT_EQ(red.maxY, 1);
  const ErrorStats& green = r.perChannel[1];
  EXPECT_DOUBLE_EQ(green.meanAbs, 0.75 / 4.0);
  EXPECT_DOUBLE_EQ(green.maxAbs, 0.75);
  EXPECT_EQ(green.maxX, 1);
  EXPECT_EQ(green.maxY, 0);
  EXPECT_EQ(r.overall.values, 8u);
  EXPECT_DOUBLE_EQ(r.overall.meanAbs, 1.75 / 8.0);
  EXPECT_DOUBLE_EQ(r.overall.rms, std::sqrt((0.375 + 0.5625) / 8.0));
  EXPECT_DOUBLE_EQ(r.overall.maxAbs, 0.75);
  EXPECT_EQ(r.overall.maxChannel, "G");
  EXPECT_EQ(r.overall.maxX, 1);
  EXPECT_EQ(r.overall.maxY, 0);
  EXPECT_EQ(r.pixels, 4u);
  EXPECT_EQ(r.failPixels, 2u);  // (1, 0) through G, (1, 1) through R
  EXPECT_EQ(r.warnPixels, 4u);  // every pixel has a 0.25 or more
  EXPECT_DOUBLE_EQ(r.failPercent, 50.0);
  EXPECT_EQ(r.status, CompareStatus::Warning);

  o.failPercent = 49.0;
  EXPECT_EQ(compareImages(a, b, o).status, CompareStatus::Failure);
  o.allowFailures = 2;  // two failing pixels are allowed
  EXPECT_EQ(compareImages(a, b, o).status, CompareStatus::Warning);
  o.hardFail = 0.7;  // but not one over the hard limit
  EXPECT_EQ(compareImages(a, b, o).status, CompareStatus::Failure);
}

TEST(Compare, IdenticalImagesPassWithInfinitePsnr) {
  const Image a = twoByTwo({0.5f, 2, 3, 4}, {0, 0, 0, 0});
  const CompareResult r = compareImages(a, a, {});
  EXPECT_EQ(r.status, CompareStatus::Pass);
  EXPECT_EQ(r.overall.maxAbs, 0.0);
  EXPECT_TRUE(std::isinf(r.overall.psnr));
  EXPECT_EQ(r.failPixels, 0u);
}

TEST(Compare, NanAndInfAreFailuresWithTheirLocation) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const Image a = twoByTwo({0, 0, 0, 0}, {0, nan, 0, nan});
  const Image b = twoByTwo({0, 0, inf, 0}, {0, 0, 0, 0});
  CompareOptions o;
  o.fail = o.warn = o.hardFail = 1e30;  // thresholds cannot excuse a NaN
  o.failPercent = 100.0;
  const CompareResult r = compareImages(a, b, o);
  EXPECT_EQ(r.status, CompareStatus::Failure);
  EXPECT_EQ(r.nonFiniteA.count, 2u);
  EXPECT_EQ(r.nonFiniteA.x, 1);
  EXPECT_EQ(r.nonFiniteA.y, 0);
  EXPECT_EQ(r.nonFiniteA.channel, "G");
  EXPECT_EQ(r.nonFiniteB.count, 1u);
  EXPECT_EQ(r.nonFiniteB.x, 0);
  EXPECT_EQ(r.nonFiniteB.y, 1);
  EXPECT_EQ(r.nonFiniteB.channel, "R");
  EXPECT_EQ(r.overall.values, 5u);  // the three non-finite pairs stay out of the statistics
  EXPECT_EQ(r.overall.maxAbs, 0.0);
}

TEST(Compare, RelativeThresholdScalesWithTheLargerValue) {
  Image a = Image::withoutChannels(1, 1), b = Image::withoutChannels(1, 1);
  a.addChannel("Y", 100.0f);
  b.addChannel("Y", 100.5f);
  CompareOptions o;
  o.fail = o.warn = 0.1;
  EXPECT_EQ(compareImages(a, b, o).status, CompareStatus::Failure);  // absolute only
  o.failRelative = o.warnRelative = 0.01;                            // 0.5 <= 0.01 * 100.5
  EXPECT_EQ(compareImages(a, b, o).status, CompareStatus::Pass);
  o.failRelative = 0.004;  // 0.5 > 0.4020: both tests exceeded
  EXPECT_EQ(compareImages(a, b, o).status, CompareStatus::Failure);
  o.fail = 1.0;  // the absolute test must be exceeded too
  EXPECT_EQ(compareImages(a, b, o).status, CompareStatus::Pass);
}

TEST(Compare, SizeOriginAndChannelMismatches) {
  Image a(2, 2), b(3, 2);
  EXPECT_EQ(compareImages(a, b, {}).status, CompareStatus::Mismatch);
  Image c(2, 2);
  c.setFrame(1, 0, 4, 4);
  const CompareResult shifted = compareImages(a, c, {});
  EXPECT_EQ(shifted.status, CompareStatus::Mismatch);
  EXPECT_NE(shifted.mismatch.find("at (1, 0)"), std::string::npos) << shifted.mismatch;
  Image d(2, 2);
  d.addAov(Aov::Normal);
  const CompareResult missing = compareImages(d, a, {});  // A has N.*, B does not
  EXPECT_EQ(missing.status, CompareStatus::Mismatch);
  EXPECT_NE(missing.mismatch.find("'N.X'"), std::string::npos) << missing.mismatch;
  // Extra channels in B are only noted.
  const CompareResult extra = compareImages(a, d, {});
  EXPECT_EQ(extra.status, CompareStatus::Pass);
  EXPECT_EQ(extra.notes.size(), 3u);
  CompareOptions o;
  o.channels = {"N", "R"};  // a layer name selects its channels
  const CompareResult layer = compareImages(d, d, o);
  EXPECT_EQ(layer.channels, (std::vector<std::string>{"N.X", "N.Y", "N.Z", "R"}));
  o.channels = {"Q"};
  EXPECT_EQ(compareImages(d, d, o).status, CompareStatus::Mismatch);
}

TEST(Compare, DifferenceAndHeatMapImages) {
  const Image a = twoByTwo({0, 0, 0, 0}, {1, 1, 1, 1});
  const Image b = twoByTwo({0.25f, 0, 0.25f, 0.5f}, {1, 0.25f, 1, 1});
  const Image d = differenceImage(a, b, {"R", "G"});
  EXPECT_EQ(d.findChannel("R")->values, (std::vector<float>{0.25f, 0, 0.25f, 0.5f}));
  EXPECT_EQ(d.findChannel("G")->values, (std::vector<float>{0, 0.75f, 0, 0}));
  EXPECT_THROW(differenceImage(a, b, {"B"}), InputError);
  const Image map = heatMapImage(a, b, {"R", "G"}, 0.75);
  EXPECT_GE(map.width(), 2);
  EXPECT_GT(map.height(), 2);  // the legend lies below the image
  // 0.25 / 0.75 of the 5-segment ramp is 2/3 of the way from blue to cyan (float
  // interpolation: 1e-6); the scale's maximum is red.
  const Vec4f third = map.beauty(0, 1);
  EXPECT_EQ(third.r, 0.0f);
  EXPECT_NEAR(third.g, 2.0f / 3.0f, 1e-6);
  EXPECT_EQ(third.b, 1.0f);
  EXPECT_EQ(map.beauty(1, 0), Vec4f(1, 0, 0, 1));
}

TEST(Compare, LogHeatMapShowsSmallDifferences) {
  const Image a = twoByTwo({0, 0, 0, 0}, {0, 0, 0, 0});
  const Image b = twoByTwo({0, 1e-7f, 1e-3f, 1}, {0, 0, 0, 0});
  const Image map = heatMapImage(a, b, {"R", "G"}, 1.0, HeatMapScale::Log);
  // None, and a difference under the bottom of the 6 decades (1e-6): black.
  EXPECT_EQ(map.beauty(0, 0), Vec4f(0, 0, 0, 1));
  EXPECT_EQ(map.beauty(1, 0), Vec4f(0, 0, 0, 1));
  // 1e-3 is 3 of the 6 decades: half way along the ramp, between cyan and green (the float
  // 1e-3 and the interpolation stay within 1e-6 of it), where a linear map shows 1e-3 black.
  const Vec4f half = map.beauty(0, 1);
  EXPECT_EQ(half.r, 0.0f);
  EXPECT_EQ(half.g, 1.0f);
  EXPECT_NEAR(half.b, 0.5f, 1e-6);
  EXPECT_EQ(map.beauty(1, 1), Vec4f(1, 0, 0, 1));
  EXPECT_LT(heatMapImage(a, b, {"R"}, 1.0).beauty(0, 1).b, 0.01f);
}

TEST(Compare, JsonEscapesStringsAndRoundTripsNumbers) {
  const Image a = twoByTwo({0, 0, 0, 0}, {1, 1, 1, 1});
  const Image b = twoByTwo({0.1f, 0, 0, 0}, {1, 1, 1, 1});
  CompareOptions options;
  options.channels = {"R"};
  const CompareResult r = compareImages(a, b, options);
  const std::string path = "a\"b\\c\n\x01";
  const std::string text = compareJson(r, path, "b.exr");
  EXPECT_NE(text.find("\"a\\\"b\\\\c\\n\\u0001\""), std::string::npos) << text;
  const auto json = nlohmann::json::parse(text);
  EXPECT_EQ(json["imageA"], path);
  // Every double reads back exactly; PSNR of identical channels (+inf) is null.
  EXPECT_EQ(json["overall"]["meanAbsError"].get<double>(), r.overall.meanAbs);
  EXPECT_EQ(json["overall"]["rmsError"].get<double>(), r.overall.rms);
  EXPECT_EQ(json["overall"]["psnr"].get<double>(), r.overall.psnr);
  EXPECT_EQ(json["failPercent"].get<double>(), r.failPercent);
  options.channels = {"G"};
  EXPECT_TRUE(
      nlohmann::json::parse(compareJson(compareImages(a, b, options), "a", "b"))["overall"]["psnr"]
          .is_null());
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(formatNumber(0.125), "0.125");
}

}  // namespace
}  // namespace crossray

namespace crossray {
namespace {

TEST(CompareImages, TheSameInfinityInBothImagesIsAgreement) {
  Image a = Image::withoutChannels(2, 1);
  a.addChannel("Z", std::numeric_limits<float>::infinity());
  Image b = a;
  CompareOptions options;
  EXPECT_EQ(compareImages(a, b, options).status, CompareStatus::Pass);
  EXPECT_EQ(differenceImage(a, b, {"Z"}).channels()[0].values[0], 0.0f);
  b.findChannel("Z")->values[1] = -std::numeric_limits<float>::infinity();  // opposite sign
  EXPECT_EQ(compareImages(a, b, options).status, CompareStatus::Failure);
  b.findChannel("Z")->values[1] = 5.0f;  // infinity in one image only
  EXPECT_EQ(compareImages(a, b, options).status, CompareStatus::Failure);
}

}  // namespace
}  // namespace crossray
