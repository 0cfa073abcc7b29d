#pragma once
// Tiles over TBB. Each pixel's samples are computed and summed in a fixed order by one
// thread, so the result does not depend on the thread count or the tile layout.
#include <atomic>
#include <cstdint>
#include <functional>

#include "frame/frame.hpp"
#include "trace/sample_result.hpp"

namespace crossray {

struct TileSettings {
  int samplesPerPixel = 1;
  std::uint64_t seed = 0;
  int threads = 0;        // 0 = all hardware threads
  int tileSize = 32;      // pixels per tile side
  bool progress = false;  // a progress bar on stderr
};

struct TileStats {
  std::uint64_t nonFiniteSamples = 0;      // dropped samples (NaN or Inf radiance)
  std::uint64_t pixelsWithoutSamples = 0;  // every sample was non-finite: written black
  RayCounts rays;                          // summed over the tiles' counters
};

// Computes one sample at raster position (x, y) of pixel (px, py), sample index s, counting
// its rays into the tile's own counters (no shared state on the hot path).
using SampleFunction =
    std::function<SampleResult(int px, int py, int s, double x, double y, RayCounts& rays)>;

TileStats renderTiles(Frame& frame, const TileSettings& settings, const SampleFunction& sample);

}  // namespace crossray
