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

// Stage 2: the exact shapes against the rasterizer's tessellation at each level.
void runStage2(const SceneDesc& scene, const SceneTextures& textures,
               const std::vector<bool>& curved, const CheckOptions& options, CheckResult& result) {
  Stage2Result& stage2 = result.stage2;
  stage2.skipped = std::find(curved.begin(), curved.end(), true) == curved.end();
  if (stage2.skipped) return;
  const TraceResult t = traceScene(scene, textures, options.trace);
  stage2.imageMean = meanValue(t.frame);
  // Below the pipelines' own disagreement on one tessellation (stage 1's mean difference on
  // the same pixels, times kStage2Stage1Margin: a textured scene's residual does not fall
  // with the level) the rate is not judged.
  stage2.floor =
      std::max(kStage2Floor * stage2.imageMean,
               options.stage1 ? kStage2Stage1Margin * result.stage1.meanDifferenceCurved : 0.0);
  for (std::uint32_t id = 1; id < curved.size(); ++id) {
    if (!curved[id]) continue;
    Stage2Object object;
    object.id = id;
    object.name = scene.objects[id - 1].name;
    stage2.objects.push_back(std::move(object));
  }
  for (int level : options.levels) {
    RasterOptions ro = options.raster;
    ro.tessellationLevel = level;
    const RasterResult r = rasterScene(scene, textures, ro);
    std::vector<Stage2Level> byObject;
    Stage2Level row = compareStage2Level(t.frame, r.frame, curved, stage2.nonFinite, &byObject);
    row.level = level;
    row.triangles = r.triangles;
    stage2.levels.push_back(row);
    for (Stage2Object& object : stage2.objects) {
      Stage2Level own = byObject[object.id];
      own.level = level;
      object.levels.push_back(own);
    }
    if (options.onFrames) options.onFrames({2, level, t.frame, r.frame});
  }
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

}  // namespace

CheckResult checkScene(const SceneDesc& original, const CheckOptions& options) {
  // Comparison mode: the direct-lighting image at pixel centres (docs/pipelines.md), and one
  // bounce when every mirror is planar (and nothing refracts): the raster path draws that.
  SceneDesc scene = original;
  scene.settings.maxDepth = mirrorsAllPlanar(original) ? 1 : 0;
  scene.settings.shadows = options.shadows;
  // Shadows through glass are tracer-only transport, as the secondary rays are.
  scene.settings.transmissiveShadows = TransmissiveShadows::Opaque;
  scene.film.samplesPerPixel = 1;  // the tracer's; the raster path's is options.raster.samples
  TextureLibrary library;
  const SceneTextures textures(scene, library);
  const std::vector<bool> curved = curvedObjects(scene);
  CheckResult result;
  if (options.stage1) runStage1(scene, textures, curved, options, result);
  // Stage 2 judges how the shading error falls with the level; a shadow edge's error does not
  // fall so (the filtered penumbra keeps its width, the occluder's outline moves by whole
  // pixels), so stage 2 compares without shadows, which stage 1 has compared.
  if (options.stage2) {
    SceneDesc unshadowed = scene;
    unshadowed.settings.shadows = false;
    runStage2(unshadowed, textures, curved, options, result);
  }
  result.pass = (!options.stage1 || result.stage1.pass) && (!options.stage2 || result.stage2.pass);
  return result;
}

}  // namespace crossray
