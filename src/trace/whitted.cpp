#include "trace/whitted.hpp"

#include <algorithm>
#include <cmath>

#include "shading/brdf.hpp"
#include "trace/lights.hpp"

namespace crossray {

WhittedIntegrator::WhittedIntegrator(const SceneDesc& scene, const Accelerator& accelerator)
    : scene_(scene), accelerator_(accelerator) {}

SampleResult WhittedIntegrator::tracePrimary(const Ray& ray, double tMin, double tMax,
                                             RayCounts& counts) const {
  SampleResult result;
  ++counts.primary;
  SceneHit hit;
  if (!accelerator_.intersect(ray, tMin, tMax, hit)) {
    result.radiance = scene_.settings.background;
    return result;
  }
  const SurfaceRecord surface = completeSurfaceRecord(accelerator_.geometry(), ray, hit);
  const MaterialDesc& material = scene_.materials[surface.materialId];
  result.alpha = 1.0;
  result.depth = hit.t * glm::length(ray.direction);
  const Vec3 V = -glm::normalize(ray.direction);
  result.normal = glm::dot(surface.shadingNormal, V) < 0.0 ? -surface.shadingNormal
                                                            : surface.shadingNormal;
  result.albedo = material.diffuse;
  result.objectId = surface.objectId;
  result.radiance = shadeHit(V, surface, scene_.settings.maxDepth, counts);
  return result;
}

Color WhittedIntegrator::radiance(const Ray& ray, int depth, RayCounts& counts) const {
  SceneHit hit;
  if (!accelerator_.intersect(ray, 0.0, kInfinity, hit)) return scene_.settings.background;
  return shadeHit(-glm::normalize(ray.direction),
                  completeSurfaceRecord(accelerator_.geometry(), ray, hit), depth, counts);
}

Ray WhittedIntegrator::spawnRay(const SurfaceRecord& surface, const Vec3& side,
                                const Vec3& direction) const {
  // The offset scales with the hit's magnitude: the rounding of P grows with |P| (P22).
  // Mesh hits come from Embree's float arithmetic, so their offset is at least a few float
  // ulps (2^-17 relative: 16 ulps of float's 2^-24 relative precision).
  const Vec3& p = surface.point;
  const double magnitude = std::max({1.0, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  const double epsilon = surface.floatPrecision ? std::max(scene_.settings.rayEpsilon, 0x1.0p-17)
                                                : scene_.settings.rayEpsilon;
  return {p + (epsilon * magnitude) * side, direction};
}

Color WhittedIntegrator::directLight(const SurfaceRecord& surface, const Vec3& N, const Vec3& V,
                                     const MaterialDesc& material, RayCounts& counts) const {
  const bool normalized = scene_.settings.lambert == LambertNormalization::Normalized;
  // The geometric normal on the viewer's side: shadow rays leave from that side.
  const Vec3 Ng = glm::dot(surface.geometricNormal, V) < 0.0 ? -surface.geometricNormal
                                                             : surface.geometricNormal;
  Color sum(0.0);
  for (const LightDesc& light : scene_.lights) {
    const LightSample s = sampleLight(light, surface.point);
    if (glm::dot(N, s.L) <= 0.0 || s.color == Color(0.0)) continue;  // (N.L > 0) of (7.28)
    if (scene_.settings.shadows) {
      ++counts.shadow;
      const Ray shadow = spawnRay(surface, Ng, s.L);
      if (accelerator_.occluded(shadow, 0.0, s.distance)) continue;
    }
    // The material's term from the shared source (7.28, 7.81); the tangent frame only
    // matters to the anisotropic distribution (7.72).
    const int model = materialModelIndex(material);
    const Vec3 T = model == 2 ? brdf::TangentFrameX(surface.tangent, N, 1e-9) : surface.tangent;
    const Color reflected = brdf::Material_PerLight(
        model, N, T, s.L, V, material.diffuse, material.specular, material.shininess,
        material.roughnessX, material.roughnessY, material.diffuseFraction, normalized);
    sum += s.color * reflected;
  }
  return sum;
}

Color WhittedIntegrator::shadeHit(const Vec3& V, const SurfaceRecord& surface, int depth,
                                  RayCounts& counts) const {
  const MaterialDesc& material = scene_.materials[surface.materialId];
  // Which side the ray arrived from, by the sign of N.V on the geometric normal: for closed
  // shapes a negative sign means the ray is inside, leaving the medium.
  const bool entering = glm::dot(surface.geometricNormal, V) >= 0.0;
  const Vec3 Ng = entering ? surface.geometricNormal : -surface.geometricNormal;
  // Shading normal on the viewer's side (two-sided surfaces, C8).
  Vec3 N = surface.shadingNormal;
  if (glm::dot(N, V) < 0.0) N = -N;

  // (7.28): E M + D T A + sum of the lights. Emission and textures' maps are 1 until the
  // texture issue brings them.
  Color color = material.emission + material.diffuse * scene_.ambient;
  color += directLight(surface, N, V, material, counts);

  if (depth <= 0) return color;

  if (material.mirror != Color(0.0)) {
    ++counts.reflection;
    const Ray reflected = spawnRay(surface, Ng, brdf::Reflect_Mirror(N, V));  // (6.90), L = -D
    color += material.mirror * radiance(reflected, depth - 1, counts);
  }

  if (material.transmission != Color(0.0)) {
    // Entering: from air (1.0) into the material; exiting: swap the indices and use the
    // normal on the ray's side (E16).
    const double etaL = entering ? 1.0 : material.ior;
    const double etaT = entering ? material.ior : 1.0;
    const brdf::Refraction refraction = brdf::Refract_Snell(N, V, etaL, etaT);  // (6.96)
    ++counts.reflection;
    const Ray reflected = spawnRay(surface, Ng, brdf::Reflect_Mirror(N, V));
    const Color reflectedLight = radiance(reflected, depth - 1, counts);
    if (refraction.totalInternalReflection) {
      color += material.transmission * reflectedLight;
    } else {
      // Fresnel split (7.68) at the angle of incidence, relative index etaT / etaL (C9).
      const double F = brdf::F_Dielectric(glm::dot(N, V), etaT / etaL);
      ++counts.refraction;
      const Ray refracted = spawnRay(surface, -Ng, refraction.direction);
      const Color refractedLight = radiance(refracted, depth - 1, counts);
      color += material.transmission * (F * reflectedLight + (1.0 - F) * refractedLight);
    }
  }
  return color;
}

}  // namespace crossray
