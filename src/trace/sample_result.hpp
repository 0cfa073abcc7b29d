#pragma once
// What the integrator returns per sample and the rays it traced; the tile renderer averages
// the samples into a Frame (frame/frame.hpp).
#include <cstdint>

#include "math/types.hpp"

namespace crossray {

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
  double alpha = 0.0;          // 1 where the primary ray hit something
  double depth = kInfinity;    // distance from the eye (or the ortho image plane) to the hit
  Vec3 normal{0.0};            // world shading normal at the primary hit
  Vec3 albedo{0.0};            // diffuse colour at the primary hit
  std::uint32_t objectId = 0;  // 0 = background; objects are numbered from 1
};

}  // namespace crossray
