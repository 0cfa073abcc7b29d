#pragma once
// Whitted transport (book §6.4 with the shading of Ch. 7): direct light from every light
// source with shadow rays, a mirror ray (F51) and a refracted ray (F52) split by the exact
// Fresnel factor (7.68), recursing to the configured depth. Rays that escape see the
// environment (F65) or the background colour.
//
// Texture footprints come from ray differentials kept as two auxiliary rays (Igehy's ray
// differentials in finite-difference form): the rays through the next pixel centres in x and
// in y, reflected and refracted at their own points of the surface the main ray hit (with that
// surface's normals there, so a curved mirror spreads them as it spreads the image). Where the
// main ray hit, the auxiliary rays' uv minus the main uv is the per-pixel change of uv GL's
// derivatives measure (docs/textures.md).
#include <cstdint>

#include "accel/accelerator.hpp"
#include "scene/scene.hpp"
#include "trace/framebuffer.hpp"
#include "trace/surface_shading.hpp"

namespace crossray {

// The auxiliary rays of a ray differential: through (x + 1, y) and (x, y + 1) for a primary
// ray, then carried through each specular bounce. Not valid: no footprint (level 0).
struct RayDifferentials {
  Ray x{Vec3(0.0), Vec3(0.0)};
  Ray y{Vec3(0.0), Vec3(0.0)};
  bool valid = false;
};

class WhittedIntegrator {
 public:
  // The scene, accelerator and textures must outlive the integrator. Object ids in the AOV
  // are SurfaceRecord::objectId.
  WhittedIntegrator(const SceneDesc& scene, const Accelerator& accelerator, const SceneTextures& textures);

  // Radiance and primary-hit AOVs along a camera ray, clipped to [tMin, tMax] as the
  // rasterizer's near and far planes clip. The depth AOV is the distance from the eye.
  SampleResult tracePrimary(const Ray& ray, const RayDifferentials& differentials, double tMin, double tMax,
                            RayCounts& counts) const;

 private:
  struct Shading;  // the hit with its footprint, maps applied
  Shading shadingAt(const Ray& ray, const SceneHit& hit, const RayDifferentials& differentials) const;
  Color radiance(const Ray& ray, const RayDifferentials& differentials, int depth, RayCounts& counts) const;
  Color escaped(const Ray& ray, const RayDifferentials& differentials) const;
  Color shade(const Shading& s, int depth, RayCounts& counts) const;
  Color directLight(const Shading& s, RayCounts& counts) const;
  // A ray leaving the surface to the side of `side` (+N or -N), origin offset off the surface.
  Ray spawnRay(const SurfaceRecord& surface, const Vec3& side, const Vec3& direction) const;

  const SceneDesc& scene_;
  const Accelerator& accelerator_;
  const SceneTextures& textures_;
};

}  // namespace crossray
