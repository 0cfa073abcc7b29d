#pragma once
// crossray check on one scene: renders it through both pipelines in comparison mode (max
// depth 0, or 1 when every mirror is planar; 1 sample at pixel centres, the same shadow
// setting; docs/pipelines.md) and judges
// the frames by the criteria of check/criteria.hpp. The scene's textures are loaded once and
// shared by every render.
#include <functional>
#include <optional>
#include <vector>

#include "check/criteria.hpp"
#include "frame/frame.hpp"
#include "raster/raster_render.hpp"
#include "scene/scene.hpp"
#include "trace/render.hpp"

namespace crossray {

// One compared pair: stage 1 (level: the scene's, or the override), or one level of stage 2.
struct CheckFrames {
  int stage = 1;
  int level = 0;
  const Frame& trace;
  const Frame& raster;
  bool textured = false;  // stage 2's textured series (supersampled, box-filtered)
};

struct CheckOptions {
  bool stage1 = true, stage2 = true;
  std::optional<int> tessellation;  // stage 1: every analytic shape's level; else the scene's
  std::vector<int> levels{4, 8, 16, 32, 64};  // stage 2: at least two, increasing
  bool shadows = true;                        // stage 1: both pipelines' shadow setting
  TraceOptions trace;
  RasterOptions raster;  // tessellationLevel is set per render; samples 1: pixel centres
  // Called with every compared pair (to keep the images), after its comparison.
  std::function<void(const CheckFrames&)> onFrames;
};

struct CheckResult {
  int stage1Level = 0;          // the level of stage 1 (per-object levels may differ)
  Stage1Result stage1;          // when options.stage1
  Stage2Result stage2;          // when options.stage2: the untextured curved objects
  Stage2Result stage2Textured;  // when options.stage2: the textured ones (supersampled)
  bool pass = false;            // every stage run passed
};

// Throws InputError for a scene these pipelines cannot render (too many lights for the
// raster path, a bad level) and whatever onFrames throws.
CheckResult checkScene(const SceneDesc& scene, const CheckOptions& options);

// Stage 2's textured series alone (checkScene's stage2Textured), with `traced` through the ray
// tracer and `rastered` through the rasterizer: checkScene passes one scene as both; a test
// passes two that differ on purpose (the same objects and materials, a map moved in one) to
// show that the series fails.
Stage2Result checkTexturedSeries(const SceneDesc& traced, const SceneDesc& rastered,
                                 const CheckOptions& options);

}  // namespace crossray
