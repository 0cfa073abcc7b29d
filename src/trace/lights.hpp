#pragma once
// The light arriving at a surface point from one light source (§7.2).
#include "scene/scene.hpp"

namespace crossray {

struct LightSample {
  Vec3 L{0.0};               // unit, from the surface point toward the light
  double distance = kInfinity;  // to the light; infinite for a directional light
  Color color{0.0};          // C_i: the attenuated light colour at the point (7.3)-(7.5)
};

LightSample sampleLight(const LightDesc& light, const Vec3& point);


}  // namespace crossray
