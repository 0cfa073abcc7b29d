#include "trace/whitted.hpp"

#include <algorithm>
#include <cmath>

#include "scene/shading_inputs.hpp"
#include "shading/brdf.hpp"

namespace crossray {

namespace {

// Where an auxiliary ray meets the surface the main ray hit: on the surface itself where it
// can (auxiliarySurface), else on the main hit's tangent plane, with uv from dP = dpds ds +
// dpdt dt solved in the least-squares sense.
// Left uninitialized: filled only for scenes with textures (the per-hit cost of the rest).
struct AuxiliaryPoint {
  Vec3 point;
  Vec3 normal;  // interpolated shading normal there, unflipped
  Vec2 uv;
};

AuxiliaryPoint auxiliaryPoint(const SceneGeometry& geometry, const SceneHit& hit,
                              const SurfaceRecord& s, const Ray& aux) {
  if (const auto r = auxiliarySurface(geometry, hit, aux, 0.5 * hit.t))
    return {r->point, r->shadingNormal, r->uv};
  const double denominator = glm::dot(aux.direction, s.geometricNormal);
  if (!(std::abs(denominator) > 1e-12 * glm::length(aux.direction)))
    return {s.point, s.shadingNormal, s.uv};
  const Vec3 p = aux.at(glm::dot(s.point - aux.origin, s.geometricNormal) / denominator);
  const Vec3 dp = p - s.point;
  const double a = glm::dot(s.dpds, s.dpds), b = glm::dot(s.dpds, s.dpdt),
               c = glm::dot(s.dpdt, s.dpdt);
  const double det = a * c - b * b;
  if (!(det > 1e-300)) return {p, s.shadingNormal, s.uv};
  const double e = glm::dot(dp, s.dpds), f = glm::dot(dp, s.dpdt);
  return {p, s.shadingNormal, s.uv + Vec2((c * e - b * f) / det, (a * f - b * e) / det)};
}

// An analytic shape's u (and the torus' v) wrap at the seam: the nearer way round is the
// change of uv (mesh uvs may legitimately run past 1 and do not wrap).
Vec2 uvChange(const Vec2& to, const Vec2& from, bool periodic) {
  Vec2 d = to - from;
  if (periodic) {
    for (int i = 0; i < 2; ++i) d[i] -= std::round(d[i]);
  }
  return d;
}

Vec3 facing(const Vec3& n, const Vec3& V) { return glm::dot(n, V) < 0.0 ? -n : n; }

}  // namespace

// Left uninitialized but for the surface record's and the point's defaults: shadingAt fills
// every field (a packet keeps eight, and most lanes hit).
struct WhittedIntegrator::Shading {
  SurfaceRecord surface;
  Vec3 V;         // unit, toward where the ray came from
  bool entering;  // by the sign of N.V on the geometric normal
  Vec3 Ng;        // geometric normal on the viewer's side
  Vec3 N;         // shading normal on the viewer's side after the normal or height map
  ShadedPoint point;
  // The auxiliary rays' points, normals (viewer's side) and view vectors, for the bounces,
  // in RayDifferentials' order.
  bool differentials;
  AuxiliaryPoint aux[RayDifferentials::kRays];
  Vec3 auxV[RayDifferentials::kRays];
};

WhittedIntegrator::WhittedIntegrator(const SceneDesc& scene, const Accelerator& accelerator,
                                     const SceneTextures& textures)
    : scene_(scene), accelerator_(accelerator), textures_(textures) {
  lights_.reserve(scene.lights.size());
  for (const LightDesc& light : scene.lights) lights_.push_back(shadingLight(light));
  materials_.reserve(scene.materials.size());
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    materials_.push_back(
        prepareMaterial(scene.materials[i], textures.material(static_cast<std::uint32_t>(i))));
  }
  filteredShadows_ =
      scene.settings.transmissiveShadows == TransmissiveShadows::Filtered &&
      std::any_of(scene.materials.begin(), scene.materials.end(),
                  [](const MaterialDesc& m) { return m.transmission != Color(0.0); });
  // Objects are numbered from 1 (SurfaceRecord::objectId).
  for (const std::uint32_t i : scene.camera.medium) {
    cameraMedia_ = cameraMedia_.enter(i + 1, scene.materials[scene.objects[i].material].ior).past;
  }
}

void WhittedIntegrator::shadingAt(const Ray& ray, const SceneHit& hit,
                                  const RayDifferentials& differentials, Shading& s) const {
  const PreparedMaterial& prepared = materials_[hitMaterialId(accelerator_.geometry(), hit)];
  // Footprints need the whole record (auxiliaryPoint); otherwise what the material reads.
  s.surface = completeSurfaceRecord(accelerator_.geometry(), ray, hit,
                                    differentials.valid ? SurfaceDetail::Full : prepared.detail);
  s.V = -glm::normalize(ray.direction);
  s.entering = glm::dot(s.surface.geometricNormal, s.V) >= 0.0;
  s.Ng = s.entering ? s.surface.geometricNormal : -s.surface.geometricNormal;
  const Vec3 N = facing(s.surface.shadingNormal, s.V);  // two-sided surfaces
  s.differentials = false;
  UvFootprint footprint;
  if (differentials.valid) {
    s.differentials = true;
    const bool periodic = hit.kind == HitKind::Shape;
    for (int k = 0; k < RayDifferentials::kRays; ++k) {
      const Ray& r = differentials.ray(k);
      s.aux[k] = auxiliaryPoint(accelerator_.geometry(), hit, s.surface, r);
      s.auxV[k] = -glm::normalize(r.direction);
      // The auxiliary normal on the side the main normal was turned to.
      s.aux[k].normal =
          glm::dot(s.surface.shadingNormal, N) < 0.0 ? -s.aux[k].normal : s.aux[k].normal;
    }
    footprint.dx = uvChange(s.aux[1].uv, s.aux[0].uv, periodic);
    footprint.dy = uvChange(s.aux[3].uv, s.aux[2].uv, periodic);
  }
  const MaterialDesc& material = scene_.materials[s.surface.materialId];
  s.point = shadePoint(material, prepared, textures_.material(s.surface.materialId), s.surface, N,
                       footprint);
  s.N = s.point.N;
}

void WhittedIntegrator::tracePrimaryPacket(const Ray (&rays)[kPacketSize],
                                           const RayDifferentials (&differentials)[kPacketSize],
                                           int count, double tMin, double tMax,
                                           SampleResult (&results)[kPacketSize],
                                           RayCounts& counts) const {
  RayPacket packet;
  for (int i = 0; i < count; ++i) {
    packet.active[i] = true;
    packet.rays[i] = rays[i];
    packet.tMin[i] = tMin;
    packet.tMax[i] = tMax;
  }
  SceneHit hits[kPacketSize];
  bool found[kPacketSize];
  accelerator_.intersectPacket(packet, hits, found);
  for (int i = 0; i < count; ++i) {
    if (found[i]) prefetchSurfaceRecord(accelerator_.geometry(), hits[i]);
  }
  Shading shading[kPacketSize];
  bool lit[kPacketSize] = {};  // the lanes that hit: shaded, with direct light
  Color color[kPacketSize], sum[kPacketSize];
  for (int i = 0; i < count; ++i) {
    results[i] = SampleResult{};
    ++counts.primary;
    if (!found[i]) {
      results[i].radiance = escaped(rays[i], differentials[i]);
      continue;
    }
    lit[i] = true;
    shadingAt(rays[i], hits[i], differentials[i], shading[i]);
    fillPrimaryAovs(rays[i], hits[i], shading[i], results[i]);
    color[i] = brdf::ShadingEquation_Unlit(shading[i].point.material, scene_.ambient);
    sum[i] = Color(0.0);
  }
  // directLight's loop, light by light across the lanes.
  for (const brdf::Light& light : lights_) {
    brdf::LightSample ls[kPacketSize];
    bool adds[kPacketSize] = {};
    RayPacket shadow;
    bool anyShadowRay = false;
    for (int i = 0; i < count; ++i) {
      if (!lit[i]) continue;
      ls[i] = brdf::Light_At(light, shading[i].surface.point);  // (7.3)-(7.5)
      if (brdf::Light_Skipped(shading[i].N, ls[i])) continue;
      adds[i] = true;
      if (!scene_.settings.shadows) continue;
      ++counts.shadow;
      shadowRay(shading[i], ls[i], shadow.rays[i], shadow.tMax[i]);
      shadow.active[i] = anyShadowRay = true;
    }
    bool blocked[kPacketSize] = {};
    if (anyShadowRay) accelerator_.occludedPacket(shadow, blocked);
    for (int i = 0; i < count; ++i) {
      if (adds[i] &&
          (!blocked[i] || passesTransmissive(shadow.rays[i], shadow.tMax[i], ls[i], counts)))
        sum[i] = addLight(sum[i], shading[i], ls[i]);
    }
  }
  for (int i = 0; i < count; ++i) {
    if (!lit[i]) continue;
    color[i] += sum[i];
    const double a = blendAlpha(shading[i], 0);
    addBounces(shading[i], cameraMedia_, scene_.settings.maxDepth, Color(a), color[i], counts);
    if (a != 1.0) {
      // A blended surface: over-composited on what lies behind it, as radiance() does.
      SampleResult behind;
      const Color behindLight =
          through(rays[i], hits[i], shading[i], cameraMedia_, differentials[i],
                  scene_.settings.maxDepth, Color(1.0), counts, tMax, 0, &behind);
      color[i] = a * color[i] + (1.0 - a) * behindLight;
      compositeAovs(a, behind, results[i]);
    }
    results[i].radiance = color[i];
  }
}

void WhittedIntegrator::fillPrimaryAovs(const Ray& ray, const SceneHit& hit, const Shading& s,
                                        SampleResult& result) const {
  result.alpha = 1.0;
  result.depth = hit.t * glm::length(ray.direction);
  result.normal = s.N;
  result.albedo = s.point.material.diffuse;  // D T (7.10)
  result.objectId = s.surface.objectId;
}

// The environment along the ray, its level from the auxiliary directions: GL's coarse
// derivatives of the lookup direction (the background pass and mirrors look it up per pixel).
Color WhittedIntegrator::escaped(const Ray& ray, const RayDifferentials& differentials) const {
  const CubeMap* environment = textures_.environment();
  if (!environment) return scene_.settings.background;
  Vec3 ddx(0.0), ddy(0.0);
  if (differentials.valid) {
    ddx = glm::normalize(differentials.x1.direction) - glm::normalize(differentials.x0.direction);
    ddy = glm::normalize(differentials.y1.direction) - glm::normalize(differentials.y0.direction);
  }
  return sampleEnvironment(*environment, *scene_.environment, glm::normalize(ray.direction), ddx,
                           ddy);
}

Color WhittedIntegrator::radiance(const Ray& ray, const MediumStack& media,
                                  const RayDifferentials& differentials, int depth,
                                  const Color& weight, RayCounts& counts, double tMax,
                                  int crossings, SampleResult* aovs) const {
  SceneHit hit;
  if (!accelerator_.intersect(ray, 0.0, tMax, hit)) { return escaped(ray, differentials); }
  Shading s;
  shadingAt(ray, hit, differentials, s);
  const double a = blendAlpha(s, crossings);
  if (aovs) fillPrimaryAovs(ray, hit, s, *aovs);
  if (a == 1.0) return shade(s, media, depth, weight, counts);
  // Over-compositing: a x the surface's shading (its bounces weighted by a) + (1 - a) x what
  // lies behind it.
  Color color(0.0);
  if (a > 0.0) color = a * shade(s, media, depth, weight * a, counts);
  SampleResult behind;
  color += (1.0 - a) * through(ray, hit, s, media, differentials, depth, weight, counts, tMax,
                               crossings, aovs ? &behind : nullptr);
  if (aovs) compositeAovs(a, behind, *aovs);
  return color;
}

double WhittedIntegrator::blendAlpha(const Shading& s, int crossings) const {
  // A ray that has crossed this many blended surfaces stops at the next (bounded work).
  constexpr int kMaxBlendCrossings = 64;
  const MaterialDesc& m = scene_.materials[s.surface.materialId];
  if (m.alphaMode != AlphaMode::Blend || crossings >= kMaxBlendCrossings) return 1.0;
  return std::clamp(pointAlpha(m, textures_.material(s.surface.materialId), s.surface.uv), 0.0,
                    1.0);
}

Color WhittedIntegrator::through(const Ray& ray, const SceneHit& hit, const Shading& s,
                                 const MediumStack& media, const RayDifferentials& differentials,
                                 int depth, const Color& weight, RayCounts& counts, double tMax,
                                 int crossings, SampleResult* aovs) const {
  const double a = blendAlpha(s, crossings);
  const Color behindWeight = weight * (1.0 - a);
  if (!traced(behindWeight)) return Color(0.0);
  // Counted with the refracted rays: both carry light through a surface.
  ++counts.refraction;
  // The auxiliary rays go on from their own points on the surface, unbent.
  RayDifferentials d;
  if (s.differentials) {
    d.valid = true;
    for (int k = 0; k < RayDifferentials::kRays; ++k) {
      d.ray(k) = {s.aux[k].point, differentials.ray(k).direction};
    }
  }
  // The ray's parameter runs on from the hit (same direction), so the rest of it is tMax - t.
  const Ray on = spawnRay(s.surface, -s.Ng, ray.direction);
  const Color behind =
      radiance(on, media, d, depth, behindWeight, counts, tMax - hit.t, crossings + 1, aovs);
  // The depth behind from the ray's origin: plus where the continued ray starts, along the
  // direction (which counts the origin's offset off the surface back in).
  if (aovs) aovs->depth += glm::dot(on.origin - ray.origin, glm::normalize(ray.direction));
  return behind;
}

void WhittedIntegrator::compositeAovs(double a, const SampleResult& behind, SampleResult& result) {
  if (a < kBlendSolidAlpha) {
    result.depth = behind.depth;
    result.normal = behind.normal;
    result.albedo = behind.albedo;
    result.objectId = behind.objectId;
  }
  result.alpha = a + (1.0 - a) * behind.alpha;
}

bool WhittedIntegrator::traced(const Color& weight) const {
  return std::max({weight.r, weight.g, weight.b}) >= scene_.settings.rayWeightCutoff;
}

// Inline: it is on every shadow and secondary ray's path.
inline Vec3 WhittedIntegrator::spawnOrigin(const SurfaceRecord& surface, const Vec3& side) const {
  // The offset scales with the hit's magnitude: the rounding of P grows with |P|.
  // Mesh hits come from Embree's float arithmetic, so their offset is at least a few float
  // ulps (2^-17 relative: 16 ulps of float's 2^-24 relative precision).
  const Vec3& p = surface.point;
  const double magnitude = std::max({1.0, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  const double epsilon = surface.floatPrecision ? std::max(scene_.settings.rayEpsilon, 0x1.0p-17)
                                                : scene_.settings.rayEpsilon;
  return p + (epsilon * magnitude) * side;
}

inline Ray WhittedIntegrator::spawnRay(const SurfaceRecord& surface, const Vec3& side,
                                       const Vec3& direction) const {
  return {spawnOrigin(surface, side), direction};
}

inline void WhittedIntegrator::shadowRay(const Shading& s, const brdf::LightSample& ls, Ray& ray,
                                         double& tMax) const {
  tMax = ls.distance < 0.0 ? kInfinity : ls.distance;
  // Shadow rays leave from the viewer's side of the geometric normal. Written field by field
  // into the caller's ray (a packet's lane): no temporary ray to copy.
  ray.origin = spawnOrigin(s.surface, s.Ng);
  ray.direction = ls.L;
}

bool WhittedIntegrator::passesTransmissive(const Ray& shadow, double tMax, brdf::LightSample& ls,
                                           RayCounts& counts) const {
  if (!filteredShadows_) return false;
  // POV-Ray's filtered shadows: the ray goes on straight through each transmissive surface,
  // from the nearest on, times the transmission and the Fresnel transmittance 1 - F there.
  // Both interfaces of a solid count; leaving past the critical angle, F = 1 (7.68).
  // A ray that crosses kMaxShadowCrossings surfaces is taken as blocked.
  constexpr int kMaxShadowCrossings = 64;
  Ray ray = shadow;
  Color through(1.0);
  SceneHit hit;
  for (int crossing = 0; crossing < kMaxShadowCrossings; ++crossing) {
    if (!accelerator_.nearestOccluder(ray, 0.0, tMax, hit)) {
      ls.color *= through;
      return true;
    }
    const MaterialDesc& material = scene_.materials[hitMaterialId(accelerator_.geometry(), hit)];
    if (material.transmission == Color(0.0)) return false;
    Shading s;
    shadingAt(ray, hit, RayDifferentials{}, s);
    // The indices and the Fresnel factor as the refracted ray's (addBounces): air outside.
    const double etaL = s.entering ? 1.0 : material.ior;
    const double etaT = s.entering ? material.ior : 1.0;
    const double F = brdf::F_Dielectric(glm::dot(s.N, s.V), etaT / etaL);  // (7.68), (7.61)
    through *= material.transmission * (1.0 - F);
    if (through == Color(0.0)) return false;
    // The rest of the segment from the far side (the direction is unit: t is distance).
    tMax -= hit.t;
    ray = spawnRay(s.surface, -s.Ng, ray.direction);
    ++counts.shadow;
  }
  return false;
}

Color WhittedIntegrator::addLight(const Color& sum, const Shading& s,
                                  const brdf::LightSample& ls) const {
  const bool normalized = scene_.settings.lambert == LambertNormalization::Normalized;
  brdf::SurfaceFrame frame;
  frame.N = s.N;
  frame.V = s.V;
  frame.tangent = s.surface.tangent;
  return brdf::ShadingEquation_AddLight(sum, s.point.material, frame, ls, normalized);
}

// The sum over the lights of (7.28), from the shared source; the shadow rays are the tracer's.
Color WhittedIntegrator::directLight(const Shading& s, RayCounts& counts) const {
  Color sum(0.0);
  for (const brdf::Light& light : lights_) {
    // (7.3)-(7.5)
    brdf::LightSample ls = brdf::Light_At(light, s.surface.point);
    if (brdf::Light_Skipped(s.N, ls)) continue;
    if (scene_.settings.shadows) {
      ++counts.shadow;
      double tMax = 0.0;
      Ray shadow;
      shadowRay(s, ls, shadow, tMax);
      // Filtered, the walk along the ray is the whole test (its first query is occluded's).
      if (filteredShadows_ ? !passesTransmissive(shadow, tMax, ls, counts)
                           : accelerator_.occluded(shadow, 0.0, tMax))
        continue;
    }
    sum = addLight(sum, s, ls);
  }
  return sum;
}

Color WhittedIntegrator::shade(const Shading& s, const MediumStack& media, int depth,
                               const Color& weight, RayCounts& counts) const {
  // (7.28): E M + D T A (times the occlusion map) + the sum over the lights.
  Color color = brdf::ShadingEquation_Unlit(s.point.material, scene_.ambient);
  color += directLight(s, counts);
  addBounces(s, media, depth, weight, color, counts);
  return color;
}

void WhittedIntegrator::addBounces(const Shading& s, const MediumStack& media, int depth,
                                   const Color& weight, Color& color, RayCounts& counts) const {
  if (depth <= 0) return;
  const MaterialDesc& material = scene_.materials[s.surface.materialId];
  const Vec3& N = s.N;
  // The auxiliary rays bounce at their own points with their own normals (map-free).
  const auto reflectedDifferentials = [&]() {
    RayDifferentials d;
    if (!s.differentials) return d;
    d.valid = true;
    for (int k = 0; k < RayDifferentials::kRays; ++k) {
      d.ray(k) = {s.aux[k].point, brdf::Reflect_Mirror(s.aux[k].normal, s.auxV[k])};
    }
    return d;
  };

  if (material.mirror != Color(0.0) && traced(weight * material.mirror)) {
    ++counts.reflection;
    const Ray reflected =
        spawnRay(s.surface, s.Ng, brdf::Reflect_Mirror(N, s.V));  // (6.90), L = -D
    color += material.mirror * radiance(reflected, media, reflectedDifferentials(), depth - 1,
                                        weight * material.mirror, counts);
  }

  if (material.transmission != Color(0.0)) {
    // The indices on either side from the media the ray is in: entering, from the innermost
    // medium into the material; leaving, from the innermost into the medium outside the
    // object. The normal is the one on the ray's side ((6.96) needs N.L >= 0).
    const MediumStack::Crossing crossing = s.entering
                                               ? media.enter(s.surface.objectId, material.ior)
                                               : media.leave(s.surface.objectId, material.ior);
    const double etaL = crossing.etaL;
    const double etaT = crossing.etaT;
    const brdf::Refraction refraction = brdf::Refract_Snell(N, s.V, etaL, etaT);  // (6.96)
    // Fresnel split (7.68) at the angle of incidence, relative index etaT / etaL (7.61); all of
    // it reflected under total internal reflection.
    const double F = refraction.totalInternalReflection
                         ? 1.0
                         : brdf::F_Dielectric(glm::dot(N, s.V), etaT / etaL);
    const Color reflectedWeight = weight * material.transmission * F;
    Color reflectedLight(0.0);
    if (traced(reflectedWeight)) {
      ++counts.reflection;
      const Ray reflected = spawnRay(s.surface, s.Ng, brdf::Reflect_Mirror(N, s.V));
      // Reflected (and totally reflected) rays stay in the media they came from.
      reflectedLight =
          radiance(reflected, media, reflectedDifferentials(), depth - 1, reflectedWeight, counts);
    }
    const Color refractedWeight = weight * material.transmission * (1.0 - F);
    if (refraction.totalInternalReflection) {
      color += material.transmission * reflectedLight;
    } else if (!traced(refractedWeight)) {
      color += material.transmission * (F * reflectedLight);
    } else {
      ++counts.refraction;
      RayDifferentials refractedDifferentials;
      if (s.differentials) {
        // An auxiliary ray totally reflected: no footprint past this surface.
        refractedDifferentials.valid = true;
        for (int k = 0; k < RayDifferentials::kRays; ++k) {
          const brdf::Refraction r = brdf::Refract_Snell(s.aux[k].normal, s.auxV[k], etaL, etaT);
          refractedDifferentials.valid = refractedDifferentials.valid && !r.totalInternalReflection;
          refractedDifferentials.ray(k) = {s.aux[k].point, r.direction};
        }
      }
      const Ray refracted = spawnRay(s.surface, -s.Ng, refraction.direction);
      const Color refractedLight = radiance(refracted, crossing.past, refractedDifferentials,
                                            depth - 1, refractedWeight, counts);
      color += material.transmission * (F * reflectedLight + (1.0 - F) * refractedLight);
    }
  }
}

}  // namespace crossray
