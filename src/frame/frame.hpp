#pragma once
// The frame both pipelines render into: the beauty image and the primary-hit AOV layers
// (depth, normal, albedo, object id; image/image.hpp names them), row 0 at the top, x to the
// right. A crop holds a window of the full image; `window` places it in the full frame.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "math/types.hpp"

namespace crossray {

struct PixelWindow {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half-open [x0, x1) x [y0, y1)
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

// One object's share of a pixel's samples: `id` as in Frame::objectId (0 for an empty rank) and
// `coverage` the fraction of the pixel's samples whose primary ray hit it (Cryptomatte's
// ranking, image/cryptomatte.hpp).
struct IdCoverage {
  std::uint32_t id = 0;
  float coverage = 0.0f;
};

// The ranks a frame's coverage holds per pixel: Cryptomatte's suggested default of six.
inline constexpr int kCoverageRanks = 6;

struct Frame {
  PixelWindow window;  // the pixels held, in full-image coordinates
  int fullWidth = 0, fullHeight = 0;
  std::vector<Vec4f> rgba;              // linear radiance, alpha-premultiplied; A = 1 on a hit
  std::vector<float> depth;             // distance from the eye (perspective) / image plane (ortho)
  std::vector<Vec3f> normal;            // world shading normal, toward the viewer
  std::vector<Vec3f> albedo;            // material diffuse colour
  std::vector<std::uint32_t> objectId;  // 1 + object index, 0 = background
  // Empty unless the renderer was asked for it (the tracer only): kCoverageRanks per pixel, the
  // objects its samples hit, most covered first (ties: the lower id first), unused ranks 0.
  std::vector<IdCoverage> coverage;

  Frame() = default;
  // Every pixel a miss: black, transparent, infinitely far, background id.
  Frame(int fullWidth, int fullHeight, PixelWindow window);
  Frame(int width, int height) : Frame(width, height, PixelWindow{0, 0, width, height}) {}

  int width() const { return window.width(); }
  int height() const { return window.height(); }
  std::size_t index(int px, int py) const {  // full-image coordinates
    return std::size_t(py - window.y0) * std::size_t(window.width()) + std::size_t(px - window.x0);
  }
};

}  // namespace crossray
