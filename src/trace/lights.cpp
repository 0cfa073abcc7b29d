#include "trace/lights.hpp"

#include "shading/brdf.hpp"

namespace crossray {

LightSample sampleLight(const LightDesc& light, const Vec3& point) {
  LightSample s;
  if (light.type == LightType::Directional) {
    s.L = -glm::normalize(light.direction);  // no attenuation, infinite range (F54)
    s.color = light.color;
    return s;
  }
  const Vec3 toLight = light.position - point;
  s.distance = glm::length(toLight);
  s.L = toLight / s.distance;
  double factor = brdf::Attenuation_Distance(s.distance, light.constantAttenuation,
                                             light.linearAttenuation, light.quadraticAttenuation);
  if (light.type == LightType::Spot) {
    factor *= brdf::Attenuation_Spot(glm::normalize(light.direction), s.L, light.spotExponent);
  }
  s.color = factor * light.color;
  return s;
}

}  // namespace crossray
