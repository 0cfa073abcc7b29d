#pragma once
// Deterministic sampling. Every random number is a hash of (seed, pixel, sample index,
// dimension), never the state of a generator shared between pixels, so an image is
// bit-identical for any thread count, tile size or crop.
#include <cstdint>

#include "math/types.hpp"

namespace crossray {

// splitmix64's finalizer: a bijective 64-bit mix with full avalanche.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// A uniform number in [0, 1) with 53 random bits.
inline double hashUniform(std::uint64_t seed, std::uint32_t px, std::uint32_t py,
                          std::uint32_t sample, std::uint32_t dimension) {
  const std::uint64_t pixel = (std::uint64_t(px) << 32) | py;
  const std::uint64_t index = (std::uint64_t(sample) << 16) | dimension;
  const std::uint64_t h = mix64(seed ^ mix64(pixel ^ mix64(index)));
  return double(h >> 11) * 0x1.0p-53;
}

// Stratification of n samples over the pixel square: rows x columns strata of equal area,
// rows the largest divisor of n not above sqrt(n) (4 -> 2x2, 8 -> 2x4, 7 -> 1x7).
struct StrataGrid {
  int rows = 1, columns = 1;
  explicit StrataGrid(int samples) {
    for (int r = 1; r * r <= samples; ++r) {
      if (samples % r == 0) rows = r;
    }
    columns = samples / rows;
  }
};

// Position of sample `s` inside pixel (px, py), in raster coordinates. One sample per
// pixel is exactly the pixel centre (px + 0.5, py + 0.5): the comparison mode the raster
// path matches. More samples are jittered inside their strata (box filter: equal weights).
inline Vec2 samplePosition(const StrataGrid& grid, int samples, std::uint64_t seed, int px, int py,
                           int s) {
  if (samples == 1) return {px + 0.5, py + 0.5};
  const int column = s % grid.columns;
  const int row = s / grid.columns;
  const auto upx = static_cast<std::uint32_t>(px), upy = static_cast<std::uint32_t>(py);
  const auto us = static_cast<std::uint32_t>(s);
  const double jx = hashUniform(seed, upx, upy, us, 0);
  const double jy = hashUniform(seed, upx, upy, us, 1);
  return {px + (column + jx) / grid.columns, py + (row + jy) / grid.rows};
}

}  // namespace crossray
