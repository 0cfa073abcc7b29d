#include "trace/lights.hpp"

#include "shading/brdf.hpp"

namespace crossray {

LightSample sampleLight(const LightDesc& light, const Vec3& point) {
  const Vec3 attenuation(light.constantAttenuation, light.linearAttenuation,
                         light.quadraticAttenuation);
  const brdf::LightSample s =
      brdf::Light_At(lightTypeIndex(light.type), light.position, glm::normalize(light.direction),
                     attenuation, light.spotExponent, point);  // (7.3)-(7.5), shared with GLSL
  return {s.L, s.distance < 0.0 ? kInfinity : s.distance, s.factor * light.color};
}

}  // namespace crossray
