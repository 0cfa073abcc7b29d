#include "check/check_scene.hpp"

#include <algorithm>

#include "raster/planar_mirrors.hpp"
#include "scene/scene_textures.hpp"
#include "texture/texture_library.hpp"
#include "trace/tessellated_scene.hpp"

namespace crossray {

namespace {

// Stage 1: the tracer traces the very tessellation the rasterizer draws.
void runStage1(const SceneDesc& scene, const SceneTextures& textures,
               const std::vector<bool>& curved, const CheckOptions& options, CheckResult& result) {
  const std::optional<int>& override = options.tessellation;
  result.stage1Level = override.value_or(scene.settings.tessellationLevel);
  const SceneDesc meshes =
      tessellateAnalyticShapes(scene, [&](const SceneDesc& s, const ObjectDesc& o) {
        return tessellationLevelFor(s, o, override);
      });
  const TraceResult t = traceScene(meshes, textures, options.trace);
  RasterOptions ro = options.raster;
  ro.tessellationLevel = override;
  const RasterResult r = rasterScene(scene, textures, ro);
  // With shadows, the allowance at shadow edges (check/criteria.hpp): the same tessellation
  // traced without shadows tells what each edge takes away.
  std::vector<Vec3> shadowAllowance;
  int maxShadowRadius = 0;
  if (scene.settings.shadows) {
    SceneDesc unshadowedMeshes = meshes;
    unshadowedMeshes.settings.shadows = false;
    const TraceResult unshadowed = traceScene(unshadowedMeshes, textures, options.trace);
    const std::vector<int> radius = shadowEdgeRadius(scene, t.frame, r.shadowTexelWidth);
    maxShadowRadius = radius.empty() ? 0 : *std::max_element(radius.begin(), radius.end());
    shadowAllowance = shadowEdgeAllowance(t.frame, unshadowed.frame, radius);
  }
  result.stage1 =
      compareStage1(t.frame, r.frame, sceneSamplesTextures(scene), curved, shadowAllowance);
  result.stage1.triangles = r.triangles;
  result.stage1.maxShadowRadius = maxShadowRadius;
  if (options.onFrames) options.onFrames({1, result.stage1Level, t.frame, r.frame});
}

// The scene with its film k times the size along x and y: k x k samples per pixel on a regular
// grid once box-filtered (boxDownsample). The camera keeps its field of view.
SceneDesc supersampled(const SceneDesc& scene, int k) {
  SceneDesc fine = scene;
  fine.film.width *= k;
  fine.film.height *= k;
  return fine;
}

Frame filtered(Frame frame, int k) { return k == 1 ? frame : boxDownsample(frame, k); }

// The scenes of one stage 2 series: `trace` through the tracer, `raster` (the same scene, but
// for a deliberate difference in a test) through the rasterizer, each with its textures.
struct SeriesScenes {
  const SceneDesc& trace;
  const SceneTextures& traceTextures;
  const SceneDesc& raster;
  const SceneTextures& rasterTextures;
};

// One series of stage 2 on the objects `curved`: the exact shapes against the rasterizer's
// tessellation at each level, both at stage2.supersampling samples per pixel. The floor is
// kStage2Stage1Margin times `difference` (the untextured series: stage 1's mean difference on
// its pixels); the textured series measures the difference itself and judges steps over
// kStage2TexturedMargin times it. Either floor is at least kStage2Floor of the image mean.
void runSeries(const SeriesScenes& scenes, const std::vector<bool>& curved,
               const CheckOptions& options, bool textured, double difference,
               Stage2Result& stage2) {
  const SceneDesc& scene = scenes.trace;
  const SceneTextures& textures = scenes.traceTextures;
  stage2.skipped = std::find(curved.begin(), curved.end(), true) == curved.end();
  if (stage2.skipped) return;
  const int k = stage2.supersampling;
  const SceneDesc fine = supersampled(scene, k);
  const Frame trace = filtered(traceScene(fine, textures, options.trace).frame, k);
  stage2.imageMean = meanValue(trace);
  // The textured series measures the pipelines' difference itself: the tracer on the finest
  // tessellation against the rasterizer's finest frame, at the same samples.
  std::optional<Frame> tessellated;
  if (textured) {
    const SceneDesc meshes =
        tessellateAnalyticShapes(fine, [&](const SceneDesc& s, const ObjectDesc& o) {
          return tessellationLevelFor(s, o, options.levels.back());
        });
    tessellated = filtered(traceScene(meshes, textures, options.trace).frame, k);
  }
  for (std::uint32_t id = 1; id < curved.size(); ++id) {
    if (!curved[id]) continue;
    Stage2Object object;
    object.id = id;
    object.name = scene.objects[id - 1].name;
    stage2.objects.push_back(std::move(object));
  }
  const SceneDesc fineRaster = supersampled(scenes.raster, k);
  for (int level : options.levels) {
    RasterOptions ro = options.raster;
    ro.tessellationLevel = level;
    const RasterResult r = rasterScene(fineRaster, scenes.rasterTextures, ro);
    const Frame raster = filtered(r.frame, k);
    std::vector<Stage2Level> byObject;
    Stage2Level row = compareStage2Level(trace, raster, curved, stage2.nonFinite, &byObject);
    row.level = level;
    row.triangles = r.triangles;
    stage2.levels.push_back(row);
    for (Stage2Object& object : stage2.objects) {
      Stage2Level own = byObject[object.id];
      own.level = level;
      object.levels.push_back(own);
    }
    if (tessellated && level == options.levels.back()) {
      std::uint64_t nonFinite = 0;  // counted by the series' own comparison
      difference = compareStage2Level(*tessellated, raster, curved, nonFinite).meanAbs;
    }
    if (options.onFrames) options.onFrames({2, level, trace, raster, textured});
  }
  stage2.filterDifference = difference;
  stage2.floor = std::max(kStage2Floor * stage2.imageMean,
                          (textured ? kStage2TexturedMargin : kStage2Stage1Margin) * difference);
  // Objects out of view (no pixel at any level) say nothing: they are not listed.
  stage2.objects.erase(std::remove_if(stage2.objects.begin(), stage2.objects.end(),
                                      [](const Stage2Object& o) {
                                        return std::all_of(
                                            o.levels.begin(), o.levels.end(),
                                            [](const Stage2Level& row) { return row.pixels == 0; });
                                      }),
                       stage2.objects.end());
  judgeStage2(stage2);
}

// Stage 2: the untextured curved objects at one sample per pixel, below the pipelines' own
// disagreement on one tessellation (stage 1's mean difference on the same pixels); the
// textured ones supersampled (kStage2Supersampling), below the same disagreement measured at
// those samples.
void runStage2(const SceneDesc& scene, const SceneTextures& textures,
               const std::vector<bool>& curved, const CheckOptions& options, CheckResult& result) {
  const SeriesScenes scenes{scene, textures, scene, textures};
  runSeries(scenes, curved, options, false,
            options.stage1 ? result.stage1.meanDifferenceCurved : 0.0, result.stage2);
  result.stage2Textured.supersampling = kStage2Supersampling;
  runSeries(scenes, curvedObjects(scene, true), options, true, 0.0, result.stage2Textured);
}

// Comparison mode: the direct-lighting image at pixel centres (docs/pipelines.md), and one
// bounce when every mirror is planar (and nothing refracts): the raster path draws that.
// The scene's transmissive shadows stay: both pipelines draw filtered ones (the raster path
// with transmission maps).
SceneDesc comparisonScene(const SceneDesc& original, const CheckOptions& options) {
  SceneDesc scene = original;
  scene.settings.maxDepth = mirrorsAllPlanar(original) ? 1 : 0;
  scene.settings.shadows = options.shadows;
  scene.film.samplesPerPixel = 1;  // the tracer's; the raster path's is options.raster.samples
  return scene;
}

// Stage 2 judges how the shading error falls with the level; a shadow edge's error does not
// fall so (the filtered penumbra keeps its width, the occluder's outline moves by whole
// pixels), so stage 2 compares without shadows, which stage 1 has compared.
SceneDesc withoutShadows(SceneDesc scene) {
  scene.settings.shadows = false;
  return scene;
}

}  // namespace

CheckResult checkScene(const SceneDesc& original, const CheckOptions& options) {
  const SceneDesc scene = comparisonScene(original, options);
  TextureLibrary library;
  const SceneTextures textures(scene, library);
  const std::vector<bool> curved = curvedObjects(scene);
  CheckResult result;
  if (options.stage1) runStage1(scene, textures, curved, options, result);
  if (options.stage2) runStage2(withoutShadows(scene), textures, curved, options, result);
  result.pass = (!options.stage1 || result.stage1.pass) &&
                (!options.stage2 || (result.stage2.pass && result.stage2Textured.pass));
  return result;
}

Stage2Result checkTexturedSeries(const SceneDesc& traced, const SceneDesc& rastered,
                                 const CheckOptions& options) {
  const SceneDesc trace = withoutShadows(comparisonScene(traced, options));
  const SceneDesc raster = withoutShadows(comparisonScene(rastered, options));
  TextureLibrary library;
  const SceneTextures traceTextures(trace, library), rasterTextures(raster, library);
  Stage2Result stage2;
  stage2.supersampling = kStage2Supersampling;
  runSeries({trace, traceTextures, raster, rasterTextures}, curvedObjects(trace, true), options,
            true, 0.0, stage2);
  return stage2;
}

}  // namespace crossray
