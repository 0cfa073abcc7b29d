#pragma once
// crossray trace from a scene description to a frame: builds the Embree scene, the
// camera and the Whitted integrator, and renders the tiles.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "accel/scene_geometry.hpp"
#include "frame/frame.hpp"
#include "scene/scene.hpp"
#include "scene/scene_textures.hpp"
#include "trace/tile_renderer.hpp"
#include "trace/whitted.hpp"

namespace crossray {

struct TraceOptions {
  int threads = 0;  // 0 = all hardware threads
  int tileSize = 32;
  ProgressStyle progress = ProgressStyle::None;
  std::optional<PixelWindow> crop;  // full-image pixel window; the whole image when unset
  // When traceScene loads the textures: a texture that cannot be used is an error
  // (InputError) instead of a warning and the visible fallback (texture/texture_library.hpp).
  bool strictTextures = false;
  // Embree's kernels: "" for Embree's own choice, or a checked "isa=NAME" / "max_isa=NAME"
  // (accel/embree_isa.hpp). The CLI passes the environment's CROSSRAY_EMBREE_CONFIG.
  std::string embreeIsaConfig;
  // Each pixel's ranked object coverage in the frame (TileSettings::idCoverage): Cryptomatte.
  bool idCoverage = false;
};

struct TraceResult {
  Frame frame;
  RayCounts rays;
  std::uint64_t nonFiniteSamples = 0;
  std::uint64_t pixelsWithoutSamples = 0;
  double buildSeconds = 0.0;
  double renderSeconds = 0.0;
  std::size_t droppedPrimitives = 0;  // NaN/huge geometry Embree would have ignored
  // When traceScene loads the textures: those replaced by the fallback, NaN texels.
  std::vector<std::string> warnings;
  std::string embreeIsa;  // the instruction set of Embree's kernels (accel/embree_isa.hpp)
};

// Object ids are 1 + the index in SceneDesc::objects (0 is the background).
SceneGeometry buildSceneGeometry(const SceneDesc& scene);

// Whether anything in the scene is textured (a material's map, or the environment).
bool sceneSamplesTextures(const SceneDesc& scene);

// Traces with `textures`, loaded from `scene` by the caller (several renders of one scene
// share one set). Throws InputError for a crop outside the image, RenderError if the
// accelerator fails.
TraceResult traceScene(const SceneDesc& scene, const SceneTextures& textures,
                       const TraceOptions& options);
// The same for a single render: loads the scene's textures first (options.strictTextures),
// with their warnings in the result.
TraceResult traceScene(const SceneDesc& scene, const TraceOptions& options);

}  // namespace crossray
