#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <vector>

#include "trace/sampling.hpp"
#include "trace/tile_renderer.hpp"

namespace crossray {
namespace {

// A sample function whose value depends on the position and on the hash stream, so any
// dependence of the result on scheduling would show up.
SampleResult syntheticSample(int px, int py, int s, double x, double y, RayCounts&) {
  SampleResult r;
  const double u = hashUniform(7, std::uint32_t(px), std::uint32_t(py), std::uint32_t(s), 5);
  r.radiance = Vec3(std::sin(x * 0.37) * u, std::cos(y * 0.21), x * y * 1e-4 + u);
  r.alpha = 1.0;
  r.depth = x + y;
  r.objectId = std::uint32_t(px + py);
  return r;
}

// Computes one sample at raster position (x, y) of pixel (px, py), sample index s.
using SampleFunction =
    std::function<SampleResult(int px, int py, int s, double x, double y, RayCounts& rays)>;

// renderTiles with each block's samples asked one by one.
TileStats renderSamples(Frame& frame, const TileSettings& settings, const SampleFunction& sample) {
  return renderTiles(
      frame, settings,
      [&](const SampleBlock& block, SampleResult(&results)[kBlockSize], RayCounts& rays) {
        for (int i = 0; i < block.count; ++i)
          results[i] = sample(block.px[i], block.py[i], block.s, block.x[i], block.y[i], rays);
      });
}

Frame render(int threads, int tile, PixelWindow window, int spp = 4) {
  Frame frame(97, 61, window);
  TileSettings settings;
  settings.samplesPerPixel = spp;
  settings.seed = 42;
  settings.threads = threads;
  settings.tileSize = tile;
  renderSamples(frame, settings, syntheticSample);
  return frame;
}

bool bitIdentical(const std::vector<Vec4f>& a, const std::vector<Vec4f>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec4f)) == 0;
}

TEST(TileRenderer, BitIdenticalForAnyThreadCountAndTileSize) {
  const PixelWindow full{0, 0, 97, 61};
  const Frame reference = render(1, 32, full);
  EXPECT_TRUE(bitIdentical(reference.rgba, render(2, 32, full).rgba));
  EXPECT_TRUE(bitIdentical(reference.rgba, render(2, 7, full).rgba));
  EXPECT_TRUE(bitIdentical(reference.rgba, render(1, 1000, full).rgba));
}

TEST(TileRenderer, CropEqualsTheSameRegionOfTheFullRender) {
  const Frame full = render(2, 16, {0, 0, 97, 61});
  const PixelWindow crop{13, 5, 71, 40};
  const Frame part = render(2, 9, crop);
  for (int y = crop.y0; y < crop.y1; ++y) {
    for (int x = crop.x0; x < crop.x1; ++x) {
      ASSERT_EQ(
          std::memcmp(&full.rgba[full.index(x, y)], &part.rgba[part.index(x, y)], sizeof(Vec4f)), 0)
          << "pixel " << x << "," << y;
      ASSERT_EQ(full.objectId[full.index(x, y)], part.objectId[part.index(x, y)]);
    }
  }
}

TEST(TileRenderer, OneSampleIsExactlyThePixelCentre) {
  Frame frame(4, 3, {0, 0, 4, 3});
  TileSettings settings;
  renderSamples(frame, settings, [](int px, int py, int, double x, double y, RayCounts&) {
    SampleResult r;
    r.radiance = Vec3(x - px, y - py, 0.0);
    return r;
  });
  for (const Vec4f& p : frame.rgba) {
    EXPECT_EQ(p.x, 0.5f);
    EXPECT_EQ(p.y, 0.5f);
  }
}

TEST(TileRenderer, StratifiedSamplesStayInTheirStrata) {
  const StrataGrid grid(8);
  EXPECT_EQ(grid.rows, 2);
  EXPECT_EQ(grid.columns, 4);
  for (int s = 0; s < 8; ++s) {
    const Vec2 p = samplePosition(grid, 8, 3, 10, 20, s);
    EXPECT_GE(p.x, 10 + (s % 4) / 4.0);
    EXPECT_LT(p.x, 10 + (s % 4 + 1) / 4.0);
    EXPECT_GE(p.y, 20 + (s / 4) / 2.0);
    EXPECT_LT(p.y, 20 + (s / 4 + 1) / 2.0);
  }
}

TEST(TileRenderer, NonFiniteSamplesAreDroppedAndCounted) {
  Frame frame(2, 1, {0, 0, 2, 1});
  TileSettings settings;
  settings.samplesPerPixel = 4;
  const TileStats stats =
      renderSamples(frame, settings, [](int px, int, int s, double, double, RayCounts&) {
        SampleResult r;
        r.radiance = Vec3(1.0 + s);
        if (px == 0 && s == 1) r.radiance.y = std::nan("");
        if (px == 1 && s == 3) r.radiance.z = INFINITY;
        return r;
      });
  EXPECT_EQ(stats.nonFiniteSamples, 2u);
  // Pixel 0 keeps samples 0, 2, 3 (values 1, 3, 4): mean 8/3. Pixel 1 keeps 1, 2, 3.
  EXPECT_FLOAT_EQ(frame.rgba[0].x, 8.0f / 3.0f);
  EXPECT_FLOAT_EQ(frame.rgba[1].x, 2.0f);
}

// A 97 x 61 image in tiles of 7: blocks are 4 x 2 pixels of one tile, cut at the tile's edges,
// every pixel in exactly one block, and each block sees the sample indices in order.
TEST(TileRenderer, BlocksAreFourByTwoPixelsOfOneTileInSampleOrder) {
  Frame frame(97, 61, {0, 0, 97, 61});
  TileSettings settings;
  settings.samplesPerPixel = 3;
  settings.tileSize = 7;
  settings.threads = 2;
  std::vector<std::atomic<int>> visits(97 * 61);
  std::atomic<bool> ok{true};
  renderTiles(frame, settings,
              [&](const SampleBlock& block, SampleResult(&results)[kBlockSize], RayCounts&) {
                const int bx = block.px[0], by = block.py[0];
                // Blocks start on the 4 x 2 grid of their tile (tiles start at multiples of 7).
                if ((bx % 7) % 4 != 0 || (by % 7) % 2 != 0) ok = false;
                for (int i = 0; i < block.count; ++i) {
                  const int dx = block.px[i] - bx, dy = block.py[i] - by;
                  if (dx < 0 || dx >= kBlockWidth || dy < 0 || dy >= kBlockHeight ||
                      block.px[i] / 7 != bx / 7 || block.py[i] / 7 != by / 7)
                    ok = false;
                  if (block.s == 0) ++visits[std::size_t(block.py[i] * 97 + block.px[i])];
                  results[i].radiance = Vec3(block.s);
                }
              });
  EXPECT_TRUE(ok);
  for (const auto& v : visits) EXPECT_EQ(v.load(), 1);
  // Samples 0, 1, 2 averaged.
  EXPECT_EQ(frame.rgba[0].x, 1.0f);
}

TEST(TileRenderer, ABlockFunctionGivesTheSameImageAsItsSamples) {
  const PixelWindow full{0, 0, 97, 61};
  Frame frame(97, 61, full);
  TileSettings settings;
  settings.samplesPerPixel = 4;
  settings.seed = 42;
  settings.threads = 2;
  settings.tileSize = 9;
  renderTiles(frame, settings,
              [](const SampleBlock& block, SampleResult(&results)[kBlockSize], RayCounts& rays) {
                for (int i = 0; i < block.count; ++i) {
                  results[i] = syntheticSample(block.px[i], block.py[i], block.s, block.x[i],
                                               block.y[i], rays);
                }
              });
  EXPECT_TRUE(bitIdentical(render(1, 32, full).rgba, frame.rgba));
}

}  // namespace
}  // namespace crossray
