#pragma once
// crossray raster: the scene description drawn through OpenGL 4.5 core on OSMesa. The image
// is the direct-lighting image (the ray tracer with maxDepth 0): per-pixel shading with the
// shared shading source (shading/brdf.hpp), shadow maps instead of shadow rays
// (docs/pipelines.md); with maxDepth > 0, one bounce in planar mirrors (planar_mirrors.hpp)
// and the environment in the others.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "frame/frame.hpp"
#include "scene/scene.hpp"
#include "scene/scene_textures.hpp"

namespace crossray {

// The raster path draws at most this many triangles (2^24: llvmpipe takes seconds a million
// per thread); a scene beyond it is an input error naming the object that crossed it.
inline constexpr std::size_t kMaxRasterTriangles = std::size_t(1) << 24;

struct RasterOptions {
  int threads = 0;                       // LP_NUM_THREADS; 0 = llvmpipe's default
  std::optional<int> tessellationLevel;  // overrides every object's level when set
  int shadowMapSize = 2048;              // side of each shadow map (cube faces too)
  // Multisampling: 1 draws exactly at pixel centres; more redraws the beauty with the
  // driver's sample pattern (the AOVs stay the pixel-centre values).
  int samples = 1;
  // When rasterScene loads the textures: a texture that cannot be used is an error
  // (InputError) instead of a warning and the visible fallback (texture/texture_library.hpp).
  bool strictTextures = false;
};

struct RasterResult {
  Frame frame;                // the full image
  int samples = 1;            // MSAA samples actually used (the driver may round up)
  std::size_t triangles = 0;  // drawn per pass
  double renderSeconds = 0.0;
  std::string renderer;  // GL_RENDERER
  // The recursion the image shows: 1 when mirrors reflect (the environment, or the scene in
  // planar mirrors) with the scene's max depth above 0, else 0.
  int maxDepth = 0;
  // Per light: its shadow map's texel width across the light (world units for directional
  // lights, per unit distance for point and spot lights; 0 without shadows: shadow_maps.hpp).
  std::vector<double> shadowTexelWidth;
  // When rasterScene loads the textures: those replaced by the fallback, NaN texels.
  std::vector<std::string> warnings;
};

// The level an object is tessellated at: the override, else the object's, else the scene's.
int tessellationLevelFor(const SceneDesc& scene, const ObjectDesc& object,
                         const std::optional<int>& override);

// Draws with `textures`, loaded from `scene` by the caller (several renders of one scene
// share one set). Throws InputError for a size above the driver's limit, more lights than the
// shader holds, a bad level, shadow-map size or sample count; RenderError for GL errors and shader
// failures.
RasterResult rasterScene(const SceneDesc& scene, const SceneTextures& textures,
                         const RasterOptions& options);
// The same for a single render: loads the scene's textures first (options.strictTextures),
// with their warnings in the result.
RasterResult rasterScene(const SceneDesc& scene, const RasterOptions& options);

// For tests: evaluates `body` (GLSL statements after the shared BRDF, setting
// `vec4 result` from `int caseIndex` and the float uniform array `params[paramsPerCase]`)
// for `cases` cases into an RGBA32F framebuffer, one pixel each. Returns 4 floats per case.
std::vector<float> evaluateGlslProbe(const std::string& body, int paramsPerCase,
                                     const std::vector<float>& params, int cases);

}  // namespace crossray
