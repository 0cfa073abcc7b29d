#pragma once
// What the tile renderer fills: the beauty image and the primary-hit AOVs, row 0 at the top.
// A crop renders a window of the full image; `originX/originY` place it in the full frame.
#include <cstdint>
#include <vector>

#include "math/types.hpp"

namespace crossray {

struct PixelWindow {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // half-open [x0, x1) x [y0, y1)
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

// Rays traced, by kind.
struct RayCounts {
  std::uint64_t primary = 0, shadow = 0, reflection = 0, refraction = 0;
  RayCounts& operator+=(const RayCounts& o) {
    primary += o.primary;
    shadow += o.shadow;
    reflection += o.reflection;
    refraction += o.refraction;
    return *this;
  }
  std::uint64_t total() const { return primary + shadow + reflection + refraction; }
};

// Per-sample output of the integrator for the primary ray.
struct SampleResult {
  Vec3 radiance{0.0};
  double alpha = 0.0;       // 1 where the primary ray hit something
  double depth = kInfinity;  // distance from the eye (or the ortho image plane) to the hit
  Vec3 normal{0.0};         // world shading normal at the primary hit
  Vec3 albedo{0.0};         // diffuse colour at the primary hit
  std::uint32_t objectId = 0;  // 0 = background; objects are numbered from 1
};

struct FrameBuffer {
  PixelWindow window;  // the pixels held, in full-image coordinates
  int fullWidth = 0, fullHeight = 0;
  std::vector<Vec4f> rgba;
  std::vector<float> depth;
  std::vector<Vec3f> normal;
  std::vector<Vec3f> albedo;
  std::vector<std::uint32_t> objectId;

  FrameBuffer(int width, int height, PixelWindow w);
  std::size_t index(int px, int py) const {  // full-image coordinates
    return std::size_t(py - window.y0) * std::size_t(window.width()) + std::size_t(px - window.x0);
  }
};

}  // namespace crossray
