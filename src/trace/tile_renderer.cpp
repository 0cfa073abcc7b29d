#include "trace/tile_renderer.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "trace/sampling.hpp"

namespace crossray {

namespace {

bool isFinite(const SampleResult& r) {
  return std::isfinite(r.radiance.x) && std::isfinite(r.radiance.y) && std::isfinite(r.radiance.z);
}

class ProgressBar {
 public:
  ProgressBar(ProgressStyle style, std::size_t total)
      : style_(style == ProgressStyle::Bar && !isatty(2) ? ProgressStyle::None : style),
        total_(total) {}
  void advance() {
    if (style_ == ProgressStyle::None) return;
    // Counted under the lock: the lines and the bar show the counts in order.
    std::lock_guard<std::mutex> lock(mutex_);
    const std::size_t done = ++done_;
    const int percent = int(100 * done / total_);
    if (percent == shown_ && done != total_) return;
    shown_ = percent;
    // The time left if the remaining tiles take as long as the finished ones did on average.
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double left = elapsed * double(total_ - done) / double(done);
    if (style_ == ProgressStyle::Plain) {
      std::fprintf(stderr, "crossray trace: %3d%% (%zu of %zu tiles), %.1f s elapsed, ETA %.1f s\n",
                   percent, done, total_, elapsed, left);
      std::fflush(stderr);
      return;
    }
    // Padded to a fixed width, so a shorter line overwrites all of the one before.
    const int width = 40, filled = width * percent / 100;
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%  %7.1f s elapsed, ETA %7.1f s", filled,
                 "########################################", width - filled, "", percent, elapsed,
                 left);
    if (done == total_) std::fprintf(stderr, "\r%*s\r", width + 48, "");
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  ProgressStyle style_;
  std::size_t total_;
  Clock::time_point start_ = Clock::now();
  std::size_t done_ = 0;  // guarded by mutex_
  std::mutex mutex_;
  int shown_ = -1;
};

// How many of a pixel's samples hit each object, in the order the objects were first hit.
struct IdCount {
  std::uint32_t id;
  int samples;
};

// The pixel's ranks of Frame::coverage from its counts: most samples first, ties by the lower
// id (the counts' order is the samples', so the ranking does not depend on it), each coverage
// its count over all `spp` samples (a box filter: equal weights, as the beauty's).
void writeCoverage(std::vector<IdCount>& counts, int spp, IdCoverage* ranks) {
  std::sort(counts.begin(), counts.end(), [](const IdCount& a, const IdCount& b) {
    return a.samples != b.samples ? a.samples > b.samples : a.id < b.id;
  });
  const std::size_t n = std::min<std::size_t>(counts.size(), kCoverageRanks);
  for (std::size_t k = 0; k < n; ++k) {
    ranks[k] = {counts[k].id, float(double(counts[k].samples) / double(spp))};
  }
}

// Counts every sample's object, finite or not: which object a primary ray hit does not
// depend on the radiance it returned. Misses (id 0) are not ranked.
void countId(std::vector<IdCount>& idCounts, const SampleResult& r) {
  if (r.objectId == 0) return;
  for (IdCount& c : idCounts) {
    if (c.id == r.objectId) {
      ++c.samples;
      return;
    }
  }
  idCounts.push_back({r.objectId, 1});
}

// One pixel's samples, summed in sample order. No vector of its own (the coverage counts are
// the tile's, kept only when the frame records coverage): eight of these are made per block.
struct PixelSums {
  Vec3 sum{0.0}, normalSum{0.0}, albedoSum{0.0};
  double alphaSum = 0.0;
  int kept = 0;
  float depth = std::numeric_limits<float>::infinity();
  std::uint32_t id = 0;

  // Whether the sample was kept (finite).
  bool add(const SampleResult& r, int s) {
    if (s == 0) {  // depth and id are not averaged: they come from the first sample
      depth = float(r.depth);
      id = r.objectId;
    }
    if (!isFinite(r)) return false;  // dropped: the pixel is as it would be without this sample
    ++kept;
    sum += r.radiance;
    alphaSum += r.alpha;
    normalSum += r.normal;
    albedoSum += r.albedo;
    return true;
  }

  // Whether the pixel had a sample to average (otherwise its colour layers stay as they are).
  bool write(Frame& frame, int px, int py) const {
    const std::size_t i = frame.index(px, py);
    frame.depth[i] = depth;
    frame.objectId[i] = id;
    if (kept == 0) return false;
    const double inv = 1.0 / kept;
    frame.rgba[i] = Vec4f(Vec3f(sum * inv), float(alphaSum * inv));
    frame.normal[i] = Vec3f(normalSum * inv);
    frame.albedo[i] = Vec3f(albedoSum * inv);
    return true;
  }
};

}  // namespace

TileStats renderTiles(Frame& frame, const TileSettings& settings, const BlockFunction& sample) {
  const PixelWindow w = frame.window;
  const int tile = std::max(1, settings.tileSize);
  const int tilesX = (w.width() + tile - 1) / tile;
  const int tilesY = (w.height() + tile - 1) / tile;
  const std::size_t tileCount = std::size_t(tilesX) * std::size_t(tilesY);
  const int spp = std::max(1, settings.samplesPerPixel);
  const StrataGrid grid(spp);
  if (settings.idCoverage) {
    frame.coverage.assign(frame.rgba.size() * std::size_t(kCoverageRanks), IdCoverage{});
  }
  ProgressBar progress(settings.progress, std::max<std::size_t>(tileCount, 1));
  std::atomic<std::uint64_t> nonFinite{0}, empty{0};
  std::mutex raysMutex;
  RayCounts rays;

  const auto renderTile = [&](std::size_t t) {
    const int tx = int(t % std::size_t(tilesX)), ty = int(t / std::size_t(tilesX));
    const int x0 = w.x0 + tx * tile, y0 = w.y0 + ty * tile;
    const int x1 = std::min(x0 + tile, w.x1), y1 = std::min(y0 + tile, w.y1);
    std::uint64_t tileNonFinite = 0, tileEmpty = 0;
    RayCounts tileRays;
    // Made once per tile, not per block: each block sets the entries it uses (count pixels),
    // and `sample` writes every result it returns.
    SampleBlock block;
    SampleResult results[kBlockSize];
    // The coverage counts of a block's pixels, emptied after each block (keeping their storage).
    std::vector<IdCount> idCounts[kBlockSize];
    for (int by = y0; by < y1; by += kBlockHeight) {
      for (int bx = x0; bx < x1; bx += kBlockWidth) {
        block.count = 0;
        for (int k = 0; k < kBlockSize; ++k) {
          const int px = bx + k % kBlockWidth, py = by + k / kBlockWidth;
          if (px >= x1 || py >= y1) continue;
          block.px[block.count] = px;
          block.py[block.count] = py;
          ++block.count;
        }
        PixelSums sums[kBlockSize];
        for (int s = 0; s < spp; ++s) {
          block.s = s;
          for (int i = 0; i < block.count; ++i) {
            const Vec2 p = samplePosition(grid, spp, settings.seed, block.px[i], block.py[i], s);
            block.x[i] = p.x;
            block.y[i] = p.y;
          }
          sample(block, results, tileRays);
          for (int i = 0; i < block.count; ++i) {
            if (!sums[i].add(results[i], s)) ++tileNonFinite;
            if (settings.idCoverage) countId(idCounts[i], results[i]);
          }
        }
        for (int i = 0; i < block.count; ++i) {
          if (!sums[i].write(frame, block.px[i], block.py[i])) ++tileEmpty;
          if (settings.idCoverage) {
            const std::size_t p = frame.index(block.px[i], block.py[i]);
            writeCoverage(idCounts[i], spp, &frame.coverage[p * std::size_t(kCoverageRanks)]);
            idCounts[i].clear();
          }
        }
      }
    }
    if (tileNonFinite) nonFinite += tileNonFinite;
    if (tileEmpty) empty += tileEmpty;
    {
      std::lock_guard<std::mutex> lock(raysMutex);
      rays += tileRays;
    }
    progress.advance();
  };

  const int threads =
      settings.threads > 0 ? settings.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tileCount, 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t t = r.begin(); t != r.end(); ++t) renderTile(t);
                      });
  });
  return {nonFinite.load(), empty.load(), rays};
}

}  // namespace crossray
