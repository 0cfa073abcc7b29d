#pragma once
// A scene's lights and materials as the shared shading source takes them (shading/brdf.hpp):
// the one place that maps LightType and BrdfModel to its kLight* and kModel* constants, for
// the ray tracer and for the raster path's uniforms.
#include <cmath>

#include "scene/scene.hpp"
#include "shading/brdf.hpp"

namespace crossray {

inline brdf::Light shadingLight(const LightDesc& light) {
  brdf::Light l;
  l.type = light.type == LightType::Directional
               ? brdf::kLightDirectional
               : (light.type == LightType::Point ? brdf::kLightPoint : brdf::kLightSpot);
  l.position = light.position;
  l.direction = light.direction;
  l.color = light.color;
  l.attenuation = light.attenuation;
  l.spotExponent = light.spotExponent;
  l.spotFalloff = light.spotFalloff == SpotFalloff::Cone ? brdf::kSpotCone : brdf::kSpotExponent;
  l.cosInner = std::cos(light.innerConeAngle);
  l.cosOuter = std::cos(light.outerConeAngle);
  return l;
}

// Cook-Torrance is isotropic (7.71) when its two slopes are equal, else anisotropic (7.72).
inline int shadingModel(const MaterialDesc& m) {
  if (m.model == BrdfModel::BlinnPhong) return brdf::kModelBlinnPhong;
  if (m.model == BrdfModel::Phong) return brdf::kModelPhong;
  if (m.model == BrdfModel::MetallicRoughness) {
    return m.metallicRoughnessBrdf == MetallicRoughnessBrdf::Gltf
               ? brdf::kModelGltfMetallicRoughness
               : brdf::kModelMetallicRoughness;
  }
  if (m.roughnessX == m.roughnessY) return brdf::kModelCookTorrance;
  return brdf::kModelCookTorranceAnisotropic;
}

inline brdf::MaterialFactors shadingFactors(const MaterialDesc& m) {
  brdf::MaterialFactors f;
  f.model = shadingModel(m);
  f.emission = m.emission;
  f.diffuse = m.diffuse;
  f.specular = m.specular;
  f.shininess = m.shininess;
  f.mx = m.roughnessX;
  f.my = m.roughnessY;
  f.k = m.diffuseFraction;
  f.metallic = m.metallic;
  f.roughness = m.roughness;
  f.occlusionStrength = m.occlusionStrength;
  return f;
}

}  // namespace crossray
