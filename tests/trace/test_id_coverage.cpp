// Each pixel's ranked object coverage (TileSettings::idCoverage, Frame::coverage): the counts of
// the samples that hit each object over the samples per pixel, ranked, and the same for any
// thread count, tile size and crop, leaving every other layer as it is.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <vector>

#include "trace/sampling.hpp"
#include "trace/tile_renderer.hpp"

namespace crossray {
namespace {

using IdAt = std::function<std::uint32_t(int px, int py, int s, double x, double y)>;

// renderTiles with a sample function that hits object idAt(...) (0: nothing).
Frame render(int width, int height, PixelWindow window, int spp, int threads, int tile,
             bool idCoverage, const IdAt& idAt) {
  Frame frame(width, height, window);
  TileSettings settings;
  settings.samplesPerPixel = spp;
  settings.seed = 11;
  settings.threads = threads;
  settings.tileSize = tile;
  settings.idCoverage = idCoverage;
  renderTiles(frame, settings,
              [&](const SampleBlock& block, SampleResult(&results)[kBlockSize], RayCounts&) {
                for (int i = 0; i < block.count; ++i) {
                  SampleResult& r = results[i];
                  r.objectId = idAt(block.px[i], block.py[i], block.s, block.x[i], block.y[i]);
                  r.alpha = r.objectId != 0 ? 1.0 : 0.0;
                  r.radiance = Vec3(block.x[i], block.y[i], double(r.objectId));
                  r.depth = block.x[i] + block.y[i];
                }
              });
  return frame;
}

const IdCoverage& rank(const Frame& frame, int px, int py, int k) {
  return frame.coverage[frame.index(px, py) * std::size_t(kCoverageRanks) + std::size_t(k)];
}

TEST(IdCoverage, AnEdgeOnTheStrataGivesCoverageKOverSpp) {
  // 16 samples per pixel are a 4 x 4 grid of strata, each sample jittered inside its own
  // (StrataGrid): an object edge at x = px + 1/4 has exactly the first column, 4 samples, on
  // its left, one at px + 3/4 three columns. So object 1 (left of 1/4) covers 4/16, object 2
  // (from 1/4 to 3/4) 8/16, and the quarter right of 3/4 is a miss: exactly, whatever the
  // jitter.
  const Frame frame = render(3, 2, {0, 0, 3, 2}, 16, 1, 32, true,
                             [](int px, int, int, double x, double) -> std::uint32_t {
                               const double u = x - px;
                               return u < 0.25 ? 1 : u < 0.75 ? 2 : 0;
                             });
  for (int py = 0; py < 2; ++py) {
    for (int px = 0; px < 3; ++px) {
      EXPECT_EQ(rank(frame, px, py, 0).id, 2u);
      EXPECT_EQ(rank(frame, px, py, 0).coverage, 8.0f / 16.0f);
      EXPECT_EQ(rank(frame, px, py, 1).id, 1u);
      EXPECT_EQ(rank(frame, px, py, 1).coverage, 4.0f / 16.0f);
      for (int k = 2; k < kCoverageRanks; ++k) {
        EXPECT_EQ(rank(frame, px, py, k).id, 0u);  // the miss is not ranked
        EXPECT_EQ(rank(frame, px, py, k).coverage, 0.0f);
      }
    }
  }
}

TEST(IdCoverage, TiesRankTheLowerIdFirstAndOnlySixRanksAreKept) {
  // 9 samples, one per object 9 - s: nine objects of coverage 1/9 each, first hit in
  // decreasing id order; the ranks are ids 1 to 6.
  const Frame frame = render(1, 1, {0, 0, 1, 1}, 9, 1, 32, true,
                             [](int, int, int s, double, double) { return std::uint32_t(9 - s); });
  for (int k = 0; k < kCoverageRanks; ++k) {
    EXPECT_EQ(rank(frame, 0, 0, k).id, std::uint32_t(k + 1));
    EXPECT_EQ(rank(frame, 0, 0, k).coverage, float(1.0 / 9.0));
  }
}

TEST(IdCoverage, OneSampleCoversItsObjectWhole) {
  const Frame frame = render(2, 1, {0, 0, 2, 1}, 1, 1, 32, true,
                             [](int px, int, int, double, double) { return std::uint32_t(px); });
  EXPECT_EQ(rank(frame, 0, 0, 0).id, 0u);  // pixel 0 missed
  EXPECT_EQ(rank(frame, 0, 0, 0).coverage, 0.0f);
  EXPECT_EQ(rank(frame, 1, 0, 0).id, 1u);
  EXPECT_EQ(rank(frame, 1, 0, 0).coverage, 1.0f);
}

// Ids from the position and the hash stream, several objects per pixel.
std::uint32_t scatteredId(int px, int py, int s, double x, double y) {
  const double u = hashUniform(3, std::uint32_t(px), std::uint32_t(py), std::uint32_t(s), 9);
  return std::uint32_t(x * 0.7 + y * 1.3 + 3.0 * u) % 9u;
}

bool sameBytes(const void* a, const void* b, std::size_t bytes) {
  return std::memcmp(a, b, bytes) == 0;
}

bool sameCoverage(const Frame& a, const Frame& b) {
  return a.coverage.size() == b.coverage.size() &&
         sameBytes(a.coverage.data(), b.coverage.data(), a.coverage.size() * sizeof(IdCoverage));
}

TEST(IdCoverage, TheSameForAnyThreadCountTileSizeAndCrop) {
  const PixelWindow full{0, 0, 37, 23};
  const Frame reference = render(37, 23, full, 16, 1, 32, true, scatteredId);
  EXPECT_TRUE(sameCoverage(reference, render(37, 23, full, 16, 2, 32, true, scatteredId)));
  EXPECT_TRUE(sameCoverage(reference, render(37, 23, full, 16, 2, 5, true, scatteredId)));
  EXPECT_TRUE(sameCoverage(reference, render(37, 23, full, 16, 2, 1, true, scatteredId)));
  const PixelWindow crop{9, 4, 30, 17};
  const Frame cropped = render(37, 23, crop, 16, 2, 3, true, scatteredId);
  for (int py = crop.y0; py < crop.y1; ++py) {
    for (int px = crop.x0; px < crop.x1; ++px) {
      for (int k = 0; k < kCoverageRanks; ++k) {
        ASSERT_EQ(rank(cropped, px, py, k).id, rank(reference, px, py, k).id);
        ASSERT_EQ(rank(cropped, px, py, k).coverage, rank(reference, px, py, k).coverage);
      }
    }
  }
}

TEST(IdCoverage, RecordingItLeavesEveryOtherLayerBitIdentical) {
  const PixelWindow full{0, 0, 19, 11};
  const Frame with = render(19, 11, full, 4, 2, 7, true, scatteredId);
  const Frame without = render(19, 11, full, 4, 2, 7, false, scatteredId);
  EXPECT_TRUE(without.coverage.empty());
  ASSERT_EQ(with.coverage.size(), with.rgba.size() * std::size_t(kCoverageRanks));
  const std::size_t n = with.rgba.size();
  EXPECT_TRUE(sameBytes(with.rgba.data(), without.rgba.data(), n * sizeof(Vec4f)));
  EXPECT_TRUE(sameBytes(with.depth.data(), without.depth.data(), n * sizeof(float)));
  EXPECT_TRUE(sameBytes(with.normal.data(), without.normal.data(), n * sizeof(Vec3f)));
  EXPECT_TRUE(sameBytes(with.albedo.data(), without.albedo.data(), n * sizeof(Vec3f)));
  EXPECT_EQ(with.objectId, without.objectId);
  // The coverage of a pixel's hits adds up to its alpha (every sample finite and opaque).
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int k = 0; k < kCoverageRanks; ++k) {
      sum += with.coverage[i * std::size_t(kCoverageRanks) + std::size_t(k)].coverage;
    }
    // At most 4 ids at 4 samples: all ranked; quarters add exactly in double.
    EXPECT_EQ(float(sum), with.rgba[i].a) << i;
  }
}

}  // namespace
}  // namespace crossray
