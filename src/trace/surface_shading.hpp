#pragma once
// What the ray tracer does with a material's maps at a surface point: sample each map with
// the footprint the ray differentials give (7.20, 7.21; texture/texture.hpp), and hand the
// texels to the shared Material_Apply and NormalMaps_Apply (shading/materials.glsl), so the
// raster path, which samples the same MIP chains through GL, applies them the same way.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "accel/scene_geometry.hpp"
#include "scene/scene.hpp"
#include "scene/scene_textures.hpp"
#include "scene/shading_inputs.hpp"
#include "shading/brdf.hpp"
#include "texture/texture.hpp"

namespace crossray {

// The change of a surface point's uv from one pixel to the next in x and in y (from the ray
// differentials); zero when unknown, which selects level 0.
struct UvFootprint {
  Vec2 dx{0.0};
  Vec2 dy{0.0};
};

// One map at uv: the binding's uv transform, lambda from the footprint (7.20), GL's
// LINEAR_MIPMAP_LINEAR (7.21). `offset` moves st by whole level-0 texels (bump mapping).
Vec4 sampleMap(const TextureBinding& binding, const MipChain& texture, Vec2 uv,
               const UvFootprint& footprint, Vec2 offset = Vec2(0.0));

// What of a material does not vary over its surface, prepared once per render: its factors,
// and without maps the material point itself (Material_Apply of all-1 texels, what
// shadePoint computes at every point of such a material), and how much of the surface record
// its shading reads (maps need uv and the tangent frame; the anisotropic model the tangent).
struct PreparedMaterial {
  brdf::MaterialFactors factors{};
  bool mapped = false;
  brdf::MaterialPoint unmapped{};
  SurfaceDetail detail = SurfaceDetail::Full;
};
PreparedMaterial prepareMaterial(const MaterialDesc& material, const MaterialTextures& textures);

// The material at a surface point with its maps applied, and the shading normal after the
// normal or height map (§7.8). N is the interpolated shading normal on the viewer's side.
// `prepared` is prepareMaterial of the material and its textures.
struct ShadedPoint {
  brdf::MaterialPoint material;
  Vec3 N{0.0, 0.0, 1.0};
};
ShadedPoint shadePoint(const MaterialDesc& material, const PreparedMaterial& prepared,
                       const MaterialTextures& textures, const SurfaceRecord& surface,
                       const Vec3& N, const UvFootprint& footprint);

// A point's alpha for alphaMode Mask and Blend: the material's `alpha` times the diffuse map's
// alpha at level 0, bilinear (the raster path reads the same texel with textureLod 0); 1 for
// opaque materials.
double pointAlpha(const MaterialDesc& material, const MaterialTextures& textures, Vec2 uv);

// Whether a ray meets a point of a material: masked, where its alpha reaches the cutoff; blended,
// for a shadow ray (`occlusion`) where its alpha reaches kBlendSolidAlpha (the shadow maps'
// rule), for others where it is not 0 (the integrator composites the rest). Opaque: always.
bool alphaAdmits(const MaterialDesc& material, const MaterialTextures& textures, Vec2 uv,
                 bool occlusion);

// The mesh hit filter the tracer's accelerator gets (SceneGeometry::meshHitFilter) when some
// material is alpha-masked, blended or single-sided: masked points (and blended ones as alphaAdmits
// says) and the back faces of single-sided materials (glTF doubleSided false; front =
// counter-clockwise, 7.23) are not hit by camera and secondary rays; a shadow ray is stopped only
// by faces the light sees from the front, as the raster path's shadow maps (back faces culled from
// the light) see them. Empty when no material needs it. The scene and textures must outlive the
// filter.
std::function<bool(const SceneGeometry&, const SceneHit&, const Ray&, bool)> makeMeshHitFilter(
    const SceneDesc& scene, const SceneTextures& textures);

// The environment radiance seen along `direction`, with the change of the direction from
// one pixel to the next (zero: level 0) choosing the cube face's level (7.20).
Color sampleEnvironment(const CubeMap& environment, const EnvironmentDesc& desc,
                        const Vec3& direction, const Vec3& ddx, const Vec3& ddy);

}  // namespace crossray
