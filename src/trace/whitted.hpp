#pragma once
// Whitted transport (book §6.4 with the shading of Ch. 7): direct light from every light
// source with shadow rays, a mirror ray (6.90) and a refracted ray (6.96) split by the exact
// Fresnel factor (7.68), recursing to the configured depth. Rays that escape see the
// environment (Table 7.1) or the background colour.
//
// Texture footprints come from ray differentials kept as auxiliary rays (Igehy's ray
// differentials in finite-difference form), reflected and refracted at their own points of the
// surface the main ray hit (with that surface's normals there, so a curved mirror spreads them
// as it spreads the image). They are the rays GL's fine derivatives difference in the pixel's
// 2 x 2 quad: the two pixels of the quad's row the pixel is in (x0, x1) and the two of its
// column (y0, y1), so uv(x1) - uv(x0) and uv(y1) - uv(y0) are the dFdx and dFdy the
// rasterizer's texture lookups see (docs/textures.md).
#include <cstdint>
#include <vector>

#include "accel/accelerator.hpp"
#include "scene/scene.hpp"
#include "trace/media.hpp"
#include "trace/sample_result.hpp"
#include "trace/surface_shading.hpp"

namespace crossray {

// The auxiliary rays of a ray differential: for a primary ray through the pixels of its quad
// in its row (x0 then x1, one pixel apart in +x) and in its column (y0 then y1), then carried
// through each specular bounce. Not valid: no footprint (level 0).
struct RayDifferentials {
  Ray x0{Vec3(0.0), Vec3(0.0)};
  Ray x1{Vec3(0.0), Vec3(0.0)};
  Ray y0{Vec3(0.0), Vec3(0.0)};
  Ray y1{Vec3(0.0), Vec3(0.0)};
  bool valid = false;
  static constexpr int kRays = 4;
  const Ray& ray(int k) const { return k == 0 ? x0 : k == 1 ? x1 : k == 2 ? y0 : y1; }
  Ray& ray(int k) { return k == 0 ? x0 : k == 1 ? x1 : k == 2 ? y0 : y1; }
};

class WhittedIntegrator {
 public:
  // The scene, accelerator and textures must outlive the integrator. Object ids in the AOV
  // are SurfaceRecord::objectId.
  WhittedIntegrator(const SceneDesc& scene, const Accelerator& accelerator,
                    const SceneTextures& textures);

  // Radiance and primary-hit AOVs for the first `count` (<= kPacketSize) camera rays of a
  // block of the tile renderer's pixels at one sample index, each clipped to [tMin, tMax] as
  // the rasterizer's near and far planes clip. The depth AOV is the distance from the eye.
  // The camera rays go to the accelerator as one packet query, and so do the shadow rays from
  // their hits toward each light (Accelerator::intersectPacket, occludedPacket); the
  // secondary rays, and the shadow rays at their hits, go one by one. A packet query answers
  // every lane as the single-ray query would (up to rays through a triangle's edge,
  // accel/accelerator.hpp), and each lane sums its lights in the lights' order.
  void tracePrimaryPacket(const Ray (&rays)[kPacketSize],
                          const RayDifferentials (&differentials)[kPacketSize], int count,
                          double tMin, double tMax, SampleResult (&results)[kPacketSize],
                          RayCounts& counts) const;

 private:
  struct Shading;  // the hit with its footprint, maps applied
  // Fills every field of `s` for the hit (in place: a packet keeps eight).
  void shadingAt(const Ray& ray, const SceneHit& hit, const RayDifferentials& differentials,
                 Shading& s) const;
  // `weight` is what the radiance is multiplied by on its way to the pixel (the product of the
  // mirror, transmission and Fresnel factors above it): a branch whose weight falls below
  // render.ray_weight_cutoff is not traced (docs/ray-tracer.md, "Bounded work"). `media` are
  // the transmissive objects the ray is inside (camera rays: the camera's medium).
  // `tMax` bounds the ray (a camera ray continued past a blended surface keeps the far plane);
  // `crossings` counts the blended surfaces it has gone through. With `aovs`, the hit's AOVs
  // and coverage (the primary-hit rule, fillPrimaryAovs, through blended surfaces) go there.
  Color radiance(const Ray& ray, const MediumStack& media, const RayDifferentials& differentials,
                 int depth, const Color& weight, RayCounts& counts, double tMax = kInfinity,
                 int crossings = 0, SampleResult* aovs = nullptr) const;
  // alphaMode Blend: the alpha of the shaded point (1 for other materials, and past
  // kMaxBlendCrossings blended surfaces, where the ray stops as at an opaque one).
  double blendAlpha(const Shading& s, int crossings) const;
  // The radiance straight through the blended surface of `s` (hit at `hit`): the ray from just
  // past it, same direction, not a bounce (same depth), weight times 1 - a. With `aovs`,
  // what lies behind it for the AOVs, its depth counted from the ray's origin.
  Color through(const Ray& ray, const SceneHit& hit, const Shading& s, const MediumStack& media,
                const RayDifferentials& differentials, int depth, const Color& weight,
                RayCounts& counts, double tMax, int crossings, SampleResult* aovs) const;
  // Over-compositing of the AOVs (docs/ray-tracer.md, "Blended surfaces"): coverage a + (1 - a)
  // x behind's; the other AOVs the surface's where a >= kBlendSolidAlpha, else behind's.
  static void compositeAovs(double a, const SampleResult& behind, SampleResult& result);
  Color escaped(const Ray& ray, const RayDifferentials& differentials) const;
  Color shade(const Shading& s, const MediumStack& media, int depth, const Color& weight,
              RayCounts& counts) const;
  // The primary-hit AOVs of a shaded hit (the radiance is the caller's).
  void fillPrimaryAovs(const Ray& ray, const SceneHit& hit, const Shading& s,
                       SampleResult& result) const;
  // Adds the mirror and refracted rays' light (depth > 0) to `color`, term by term.
  void addBounces(const Shading& s, const MediumStack& media, int depth, const Color& weight,
                  Color& color, RayCounts& counts) const;
  // Whether a branch of this weight is worth tracing.
  bool traced(const Color& weight) const;
  Color directLight(const Shading& s, RayCounts& counts) const;
  // The shadow ray toward a light sample (from the viewer's side of the geometric normal) and
  // its end, and the light's term of (7.28) added to `sum`.
  void shadowRay(const Shading& s, const brdf::LightSample& ls, Ray& ray, double& tMax) const;
  // With filteredShadows_: the light's colour in `ls` times what passes the transmissive
  // surfaces along the shadow ray, and true, unless an opaque surface (or total internal
  // reflection) stops it all. Without: false (the caller asks it only about shadow rays
  // occluded reports blocked). Each segment past a surface counts as one more shadow ray.
  bool passesTransmissive(const Ray& shadow, double tMax, brdf::LightSample& ls,
                          RayCounts& counts) const;
  Color addLight(const Color& sum, const Shading& s, const brdf::LightSample& ls) const;
  // A ray leaving the surface to the side of `side` (+N or -N), origin offset off the surface.
  Ray spawnRay(const SurfaceRecord& surface, const Vec3& side, const Vec3& direction) const;
  Vec3 spawnOrigin(const SurfaceRecord& surface, const Vec3& side) const;  // spawnRay's origin

  const SceneDesc& scene_;
  const Accelerator& accelerator_;
  const SceneTextures& textures_;
  // Built once: the lights as the shading source takes them, and each material prepared.
  std::vector<brdf::Light> lights_;
  std::vector<PreparedMaterial> materials_;
  // render.transmissive_shadows: filtered in a scene with a transmissive material.
  bool filteredShadows_ = false;
  MediumStack cameraMedia_;  // the objects of camera.medium, entered in order
};

}  // namespace crossray
