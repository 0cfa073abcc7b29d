#pragma once
// Tiles over TBB. Each pixel's samples are computed and summed in a fixed order by one
// thread, so the result does not depend on the thread count or the tile layout.
#include <atomic>
#include <cstdint>
#include <functional>

#include "frame/frame.hpp"
#include "trace/sample_result.hpp"

namespace crossray {

// How renderTiles shows its progress on stderr: not at all, as a bar redrawn in place (for a
// terminal; none when stderr is not one), or as one line per percent done with the elapsed time
// and an estimate of the time left (for logs).
enum class ProgressStyle { None, Bar, Plain };

struct TileSettings {
  int samplesPerPixel = 1;
  std::uint64_t seed = 0;
  int threads = 0;    // 0 = all hardware threads
  int tileSize = 32;  // pixels per tile side
  ProgressStyle progress = ProgressStyle::None;
  // Whether the frame gets each pixel's ranked object coverage (Frame::coverage): for each
  // object its primary rays hit, the number of samples that hit it over samplesPerPixel.
  bool idCoverage = false;
};

struct TileStats {
  std::uint64_t nonFiniteSamples = 0;      // dropped samples (NaN or Inf radiance)
  std::uint64_t pixelsWithoutSamples = 0;  // every sample was non-finite: written black
  RayCounts rays;                          // summed over the tiles' counters
};

// Tiles are walked in blocks of kBlockWidth x kBlockHeight pixels (fewer at a tile's edge),
// each sample index over the whole block at once, so that the block's camera rays can be
// traced together (a packet). Each pixel still sums its own samples in sample order.
inline constexpr int kBlockWidth = 4, kBlockHeight = 2, kBlockSize = kBlockWidth * kBlockHeight;

// Sample s of `count` pixels: pixel (px[i], py[i]) at raster position (x[i], y[i]).
struct SampleBlock {
  int count = 0;
  int s = 0;
  int px[kBlockSize] = {}, py[kBlockSize] = {};
  double x[kBlockSize] = {}, y[kBlockSize] = {};
};

// Computes the samples of a block (writes all of results[i] for pixel i < count: the array is
// the previous sample's), counting their rays into
// the tile's own counters (no shared state on the hot path).
using BlockFunction = std::function<void(const SampleBlock& block,
                                         SampleResult (&results)[kBlockSize], RayCounts& rays)>;

TileStats renderTiles(Frame& frame, const TileSettings& settings, const BlockFunction& sample);

}  // namespace crossray
