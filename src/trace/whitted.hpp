#pragma once
// Whitted transport (book §6.4 with the shading of Ch. 7): direct light from every light
// source with shadow rays, a mirror ray (F51) and a refracted ray (F52) split by the exact
// Fresnel factor (7.68), recursing to the configured depth.
#include <cstdint>

#include "accel/accelerator.hpp"
#include "scene/scene.hpp"
#include "trace/framebuffer.hpp"

namespace crossray {

class WhittedIntegrator {
 public:
  // The scene and accelerator must outlive the integrator. Object ids in the AOV are
  // SurfaceRecord::objectId.
  WhittedIntegrator(const SceneDesc& scene, const Accelerator& accelerator);

  // Radiance and primary-hit AOVs along a camera ray, clipped to [tMin, tMax] as the
  // rasterizer's near and far planes clip. The depth AOV is the distance from the eye.
  SampleResult tracePrimary(const Ray& ray, double tMin, double tMax, RayCounts& counts) const;

 private:
  Color radiance(const Ray& ray, int depth, RayCounts& counts) const;
  // V: unit, from the hit toward where the ray came from.
  Color shadeHit(const Vec3& V, const SurfaceRecord& surface, int depth, RayCounts& counts) const;
  Color directLight(const SurfaceRecord& surface, const Vec3& N, const Vec3& V,
                    const MaterialDesc& material, RayCounts& counts) const;
  // A ray leaving the surface to the side of `side` (+N or -N), origin offset off the surface.
  Ray spawnRay(const SurfaceRecord& surface, const Vec3& side, const Vec3& direction) const;

  const SceneDesc& scene_;
  const Accelerator& accelerator_;
};

}  // namespace crossray
