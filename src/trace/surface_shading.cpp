#include "trace/surface_shading.hpp"

#include <algorithm>
#include <cmath>

namespace crossray {

namespace {

Vec3 rgb(const Vec4& v) { return Vec3(v.x, v.y, v.z); }

}  // namespace

Vec4 sampleMap(const TextureBinding& binding, const MipChain& texture, Vec2 uv,
               const UvFootprint& footprint, Vec2 offset) {
  const Vec2 st = brdf::TexCoord_Transform(uv, binding.offset, binding.rotation, binding.scale) +
                  offset * Vec2(1.0 / texture.width(0), 1.0 / texture.height(0));
  const Vec2 dstdx =
      brdf::TexCoord_TransformDerivative(footprint.dx, binding.rotation, binding.scale);
  const Vec2 dstdy =
      brdf::TexCoord_TransformDerivative(footprint.dy, binding.rotation, binding.scale);
  const double lambda = lodFromDerivatives(dstdx, dstdy, texture.width(0), texture.height(0));
  return texture.trilinear(st, lambda, binding.wrapS, binding.wrapT);
}

PreparedMaterial prepareMaterial(const MaterialDesc& m, const MaterialTextures& maps) {
  PreparedMaterial p;
  p.factors = shadingFactors(m);
  p.mapped = maps.diffuse || maps.gloss || maps.emission || maps.roughness || maps.occlusion ||
             maps.normal || maps.height;
  // The texels an absent map gives (shadePoint's texel: 1).
  brdf::MaterialTexels ones;
  ones.diffuse = ones.gloss = ones.emission = ones.roughness = Vec3(1.0);
  ones.occlusion = 1.0;
  p.unmapped = brdf::Material_Apply(p.factors, ones);
  p.detail = p.mapped || p.unmapped.model == brdf::kModelCookTorranceAnisotropic
                 ? SurfaceDetail::Full
                 : SurfaceDetail::Shading;
  return p;
}

ShadedPoint shadePoint(const MaterialDesc& m, const PreparedMaterial& prepared,
                       const MaterialTextures& maps, const SurfaceRecord& surface, const Vec3& N,
                       const UvFootprint& footprint) {
  // No maps: the same material everywhere and N unchanged (NormalMaps_Apply without maps).
  if (!prepared.mapped) return {prepared.unmapped, N};
  const auto texel = [&](const std::optional<TextureBinding>& binding,
                         const std::shared_ptr<const MipChain>& map) {
    return map ? sampleMap(*binding, *map, surface.uv, footprint) : Vec4(1.0);
  };
  brdf::MaterialTexels t;
  t.diffuse = rgb(texel(m.diffuseMap, maps.diffuse));
  t.gloss = rgb(texel(m.glossMap, maps.gloss));
  t.emission = rgb(texel(m.emissionMap, maps.emission));
  t.roughness = rgb(texel(m.roughnessMap, maps.roughness));
  t.occlusion = texel(m.occlusionMap, maps.occlusion).x;
  ShadedPoint p;
  p.material = brdf::Material_Apply(prepared.factors, t);
  // Tangent space (7.37-7.40): the frame of the interpolated normal on the viewer's side. A
  // height map is sampled only where it is used, without a normal map.
  brdf::NormalMaps normalMaps{};
  normalMaps.hasNormalMap = bool(maps.normal);
  normalMaps.normalScale = m.normalScale;
  normalMaps.hasHeightMap = bool(maps.height);
  normalMaps.bumpScale = m.bumpScale;
  if (maps.normal) {
    normalMaps.normalTexel = rgb(sampleMap(*m.normalMap, *maps.normal, surface.uv, footprint));
  } else if (maps.height) {
    const auto height = [&](double ds, double dt) {
      return sampleMap(*m.heightMap, *maps.height, surface.uv, footprint, Vec2(ds, dt)).x;
    };
    normalMaps.heights = Vec4(height(1, 0), height(-1, 0), height(0, 1), height(0, -1));
  }
  p.N = brdf::NormalMaps_Apply(normalMaps, surface.tangent, surface.tangentSign, N);
  return p;
}

double pointAlpha(const MaterialDesc& m, const MaterialTextures& maps, Vec2 uv) {
  if (m.alphaMode == AlphaMode::Opaque) return 1.0;
  double texelAlpha = 1.0;
  if (maps.diffuse) {
    const TextureBinding& b = *m.diffuseMap;
    texelAlpha = maps.diffuse
                     ->bilinear(0, brdf::TexCoord_Transform(uv, b.offset, b.rotation, b.scale),
                                b.wrapS, b.wrapT)
                     .w;
  }
  return m.alpha * texelAlpha;
}

bool alphaAdmits(const MaterialDesc& m, const MaterialTextures& maps, Vec2 uv, bool occlusion) {
  if (m.alphaMode == AlphaMode::Opaque) return true;
  const double a = pointAlpha(m, maps, uv);
  // AlphaMask_Admits(alpha, texel, cutoff) tests alpha x texel, the product `a` already is.
  if (m.alphaMode == AlphaMode::Mask) return brdf::AlphaMask_Admits(a, 1.0, m.alphaCutoff);
  // Blend: shadow rays stop where the alpha reaches 0.5, as the shadow maps' alpha test; other
  // rays skip only points of alpha 0, which add nothing over what lies behind them.
  return occlusion ? brdf::AlphaMask_Admits(a, 1.0, kBlendSolidAlpha) : a > 0.0;
}

std::function<bool(const SceneGeometry&, const SceneHit&, const Ray&, bool)> makeMeshHitFilter(
    const SceneDesc& scene, const SceneTextures& textures) {
  const bool needed = std::any_of(
      scene.materials.begin(), scene.materials.end(),
      [](const MaterialDesc& m) { return m.alphaMode != AlphaMode::Opaque || !m.doubleSided; });
  if (!needed) return {};
  return [&scene, &textures](const SceneGeometry& geometry, const SceneHit& hit,
                             const Ray& worldRay, bool occlusion) {
    const MeshInstance& instance = geometry.meshInstances[hit.instanceIndex];
    const MaterialDesc& m = scene.materials[instance.materialId];
    if (m.doubleSided && m.alphaMode == AlphaMode::Opaque) return true;
    const TriangleMesh& mesh = *geometry.meshes[instance.meshIndex];
    const auto& [i0, i1, i2] = mesh.triangles[hit.triangleIndex];
    if (!m.doubleSided) {
      // The front is where (P1 - P0) x (P2 - P0) points (6.52), in world space (§4.5).
      const Vec3 n = glm::cross(mesh.positions[i1] - mesh.positions[i0],
                                mesh.positions[i2] - mesh.positions[i0]);
      // Seen from the ray's origin a front face has n.D < 0; a shadow ray runs toward the
      // light, which sees the front when n.D > 0.
      const double facing = glm::dot(instance.objectToWorld.normal(n), worldRay.direction);
      if (occlusion ? facing < 0.0 : facing > 0.0) return false;
    }
    if (m.alphaMode == AlphaMode::Opaque) return true;
    const double w1 = hit.barycentric.x, w2 = hit.barycentric.y;
    const Vec2 uv = mesh.uvs.empty()
                        ? Vec2(w1, w2)
                        : (1.0 - w1 - w2) * mesh.uvs[i0] + w1 * mesh.uvs[i1] + w2 * mesh.uvs[i2];
    return alphaAdmits(m, textures.material(instance.materialId), uv, occlusion);
  };
}

Color sampleEnvironment(const CubeMap& environment, const EnvironmentDesc& desc,
                        const Vec3& direction, const Vec3& ddx, const Vec3& ddy) {
  const Transform& toEnvironment = desc.worldToEnvironment;
  const Vec3 d = toEnvironment.vector(direction);
  // lambda (7.20) from the change of the face coordinates on the face the direction selects,
  // as GL differentiates the coordinates of the face it samples.
  const CubeFaceCoords c = CubeMap::faceCoords(d);
  const Vec2 dstdx = CubeMap::faceCoordsOn(c.face, d + toEnvironment.vector(ddx)) - c.st;
  const Vec2 dstdy = CubeMap::faceCoordsOn(c.face, d + toEnvironment.vector(ddy)) - c.st;
  const double lambda = lodFromDerivatives(dstdx, dstdy, environment.size(), environment.size());
  return desc.intensity * rgb(environment.sample(d, lambda));
}

}  // namespace crossray
