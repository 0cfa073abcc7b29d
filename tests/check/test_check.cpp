// crossray check's criteria as a specification: the silhouette mask, stage 1 on frames made
// to agree or to differ, stage 2's verdict on error sequences; and the whole check on shipped
// scenes, where it passes, and on frames broken on purpose (a camera off by one pixel, a
// light 1% weaker in one pipeline), where it must fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "check/check_scene.hpp"
#include "check/criteria.hpp"
#include "raster/shadow_filter.hpp"
#include "scene/scene_loader.hpp"
#include "trace/render.hpp"

namespace crossray {
namespace {

// A frame of one colour, every pixel of object `id`.
Frame uniformFrame(int width, int height, Vec3f colour, std::uint32_t id) {
  Frame f(width, height);
  for (std::size_t i = 0; i < f.rgba.size(); ++i) {
    f.rgba[i] = Vec4f(colour, 1.0f);
    f.objectId[i] = id;
  }
  return f;
}

TEST(Criteria, SilhouettesAreTheNeighbourhoodOfAnIdChangeInEitherFrame) {
  // A 5 x 3 frame of object 1 with object 2 at (0, 1) in the trace and at (4, 1) in the raster.
  Frame trace = uniformFrame(5, 3, Vec3f(0.5f), 1), raster = trace;
  trace.objectId[trace.index(0, 1)] = 2;
  raster.objectId[raster.index(4, 1)] = 2;
  const std::vector<bool> mask = silhouetteMask(trace, raster);
  const std::vector<bool> expected = {true, true, false, true, true,   // row 0
                                      true, true, false, true, true,   // row 1
                                      true, true, false, true, true};  // row 2
  EXPECT_EQ(mask, expected);
}

TEST(Criteria, StageOnePassesOnIdenticalFrames) {
  const Frame f = uniformFrame(8, 6, Vec3f(0.25f, 0.5f, 0.75f), 1);
  const Stage1Result s = compareStage1(f, f, false, {false, false});
  EXPECT_TRUE(s.pass);
  EXPECT_EQ(s.pixels, 48u);
  EXPECT_EQ(s.silhouettePixels, 0u);
  EXPECT_EQ(s.interiorPixels, 48u);
  EXPECT_EQ(s.withinPixels, 48u);
  EXPECT_EQ(s.meanAbs, 0.0);
  EXPECT_EQ(s.withinPercent, 100.0);
  EXPECT_DOUBLE_EQ(s.imageMean, (0.25 + 0.5 + 0.75) / 3.0);
}

TEST(Criteria, StageOneMeasuresTheErrorRelativeToTheImageMean) {
  // The raster's red channel 0.002 higher everywhere: mean abs 0.002 / 3 of a mean of 0.5,
  // and no pixel within 1e-3.
  const Frame trace = uniformFrame(8, 6, Vec3f(0.5f), 1);
  const Frame raster = uniformFrame(8, 6, Vec3f(0.502f, 0.5f, 0.5f), 1);
  const Stage1Result s = compareStage1(trace, raster, false, {false, false});
  EXPECT_FALSE(s.pass);
  EXPECT_FALSE(s.meanOk);
  EXPECT_FALSE(s.pixelsOk);
  EXPECT_NEAR(s.meanAbs, 0.002 / 3.0, 1e-7);
  EXPECT_NEAR(s.meanRelative, 0.002 / 3.0 / 0.5, 2e-7);
  EXPECT_EQ(s.withinPixels, 0u);
  EXPECT_NEAR(s.interiorMaxAbs, 0.002, 1e-7);
}

TEST(Criteria, StageOneLeavesSilhouettesOutOfTheCriteria) {
  // One pixel of another object in the raster, far off in colour: its 3 x 3 neighbourhood is
  // silhouette, and the 39 pixels outside it agree exactly.
  const Frame trace = uniformFrame(8, 6, Vec3f(0.5f), 1);
  Frame raster = trace;
  raster.rgba[raster.index(3, 2)] = Vec4f(1.0f, 0.0f, 0.0f, 1.0f);
  raster.objectId[raster.index(3, 2)] = 2;
  const Stage1Result s = compareStage1(trace, raster, false, {false, false, false});
  EXPECT_TRUE(s.pass);
  EXPECT_EQ(s.silhouettePixels, 9u);
  EXPECT_EQ(s.silhouetteOver, 1u);
  EXPECT_EQ(s.interiorPixels, 39u);
  EXPECT_EQ(s.meanAbs, 0.0);
  EXPECT_NEAR(s.meanAbsAll, 1.5 / (3.0 * 48.0), 1e-9);  // |0.5| + |0.5| + |0.5| at one pixel
}

TEST(Criteria, StageOneFailsOnANonFinitePixel) {
  const Frame trace = uniformFrame(4, 4, Vec3f(0.5f), 1);
  Frame raster = trace;
  raster.rgba[5].g = std::numeric_limits<float>::quiet_NaN();
  const Stage1Result s = compareStage1(trace, raster, false, {false, false});
  EXPECT_EQ(s.nonFinite, 1u);
  EXPECT_TRUE(s.meanOk);
  EXPECT_FALSE(s.pass);
}

TEST(Criteria, TexturedScenesAllowAQuarterOfTheLocalDetail) {
  // Columns alternating 0.4 and 0.6 in the trace (local detail 0.2 everywhere); the raster
  // 0.04 higher (0.2 of the detail): within the textured allowance of 0.25 x 0.2 = 0.05, far
  // outside the untextured criteria.
  Frame trace = uniformFrame(8, 6, Vec3f(0.0f), 1);
  Frame raster = trace;
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 8; ++x) {
      const float v = x % 2 ? 0.6f : 0.4f;
      trace.rgba[trace.index(x, y)] = Vec4f(Vec3f(v), 1.0f);
      raster.rgba[raster.index(x, y)] = Vec4f(Vec3f(v + 0.04f), 1.0f);
    }
  }
  const Stage1Result textured = compareStage1(trace, raster, true, {false, false});
  EXPECT_TRUE(textured.textured);
  EXPECT_TRUE(textured.pass);
  EXPECT_EQ(textured.meanAbs, 0.0);
  const Stage1Result plain = compareStage1(trace, raster, false, {false, false});
  EXPECT_FALSE(plain.pass);
  EXPECT_NEAR(plain.meanAbs, 0.04, 1e-6);
}

// An orthographic camera looking straight down on a floor (100 x 100 pixels over 2 x 2 world
// units: 50 pixels a unit along each image axis, so |J| = 50 sqrt(2)), every pixel a floor
// point at depth 1 with normal +y.
SceneDesc topDownScene(const std::string& light) {
  return loadSceneFromString(R"(
camera:
  projection: orthographic
  ortho_width: 2
  eye: [0, 1, 0]
  look_at: [0, 0, 0]
  up: [0, 0, -1]
film: {width: 100, height: 100}
lights:
)" + light + R"(
objects:
  - {shape: rectangle, width: 2, height: 2, transform: [rotate: {axis: [1, 0, 0], angle: -90}]}
)",
                             "top_down.yaml");
}

Frame floorFrame() {
  Frame f = uniformFrame(100, 100, Vec3f(0.5f), 1);
  for (std::size_t i = 0; i < f.rgba.size(); ++i) {
    f.depth[i] = 1.0f;
    f.normal[i] = Vec3f(0.0f, 1.0f, 0.0f);
  }
  return f;
}

TEST(Criteria, ShadowEdgeRadiusIsThePenumbraProjectedToPixels) {
  const Frame f = floorFrame();
  // Directional light straight down, texels 0.1 wide: rho = h tau |J| / N.L with h = 2 texels
  // (kShadowPenumbraTexels: 3 texels of ramp, half a texel of rasterization): 2 x 0.1 x 50
  // sqrt(2) = 14.1, so 15 pixels.
  EXPECT_EQ(kShadowPenumbraTexels, 2.0);
  const SceneDesc down = topDownScene("  - {type: directional, direction: [0, -1, 0]}\n");
  std::vector<int> radius = shadowEdgeRadius(down, f, {0.1});
  EXPECT_EQ(radius[f.index(50, 50)], 15);
  EXPECT_EQ(radius[f.index(0, 99)], 15);
  // From the map's size: a 2048-texel map over a box of side 2 has texels 2 / 2048 wide,
  // rho = 0.14: the pixel's neighbours (1); a 64-texel map, 4.4: 5 pixels.
  EXPECT_EQ(shadowEdgeRadius(down, f, {2.0 / 2048.0})[f.index(50, 50)], 1);
  EXPECT_EQ(shadowEdgeRadius(down, f, {2.0 / 64.0})[f.index(50, 50)], 5);
  // At 60 degrees from the normal (N.L = 1/2) the penumbra is twice as long on the floor: 29.
  const SceneDesc slanted =
      topDownScene("  - {type: directional, direction: [0, -0.5, -0.8660254037844386]}\n");
  EXPECT_EQ(shadowEdgeRadius(slanted, f, {0.1})[f.index(50, 50)], 29);
  // A light from below reaches nothing: only the pixel's neighbours.
  const SceneDesc below = topDownScene("  - {type: directional, direction: [0, 1, 0]}\n");
  EXPECT_EQ(shadowEdgeRadius(below, f, {0.1})[f.index(50, 50)], 1);
  // A point light 4 above the floor point under it: tau = 0.01 x 4, rho = 5.66, so 6.
  const SceneDesc point = topDownScene("  - {type: point, position: [0, 4, 0]}\n");
  EXPECT_EQ(shadowEdgeRadius(point, f, {0.01})[f.index(50, 50)], 6);
  // The background has no radius.
  Frame empty = f;
  empty.objectId[empty.index(3, 3)] = 0;
  EXPECT_EQ(shadowEdgeRadius(down, empty, {0.1})[empty.index(3, 3)], 0);
}

TEST(Criteria, ShadowEdgeAllowanceIsWhatTheEdgeTakesAwayWithinTheRadius) {
  // Unshadowed 0.5 everywhere; shadowed 0.1 left of column 4 (the edge takes 0.4 away).
  const Frame unshadowed = uniformFrame(10, 3, Vec3f(0.5f), 1);
  Frame shadowed = unshadowed;
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) shadowed.rgba[shadowed.index(x, y)] = Vec4f(Vec3f(0.1f), 1.0f);
  }
  const std::vector<int> radius(30, 2);
  const std::vector<Vec3> a = shadowEdgeAllowance(shadowed, unshadowed, radius);
  for (int x = 0; x < 10; ++x) {
    // Columns 2 to 5 see both sides of the edge within 2 pixels.
    const double expected = x >= 2 && x <= 5 ? 0.5 - 0.1 : 0.0;
    EXPECT_NEAR(a[std::size_t(10 + x)].g, expected, 1e-6) << x;
  }
  // A raster that filters the edge: column 3 half lit, column 4 a quarter shadowed. Allowed
  // with the allowance, a failure without it.
  Frame raster = shadowed;
  for (int y = 0; y < 3; ++y) {
    raster.rgba[raster.index(3, y)] = Vec4f(Vec3f(0.3f), 1.0f);
    raster.rgba[raster.index(4, y)] = Vec4f(Vec3f(0.4f), 1.0f);
  }
  const Stage1Result with = compareStage1(shadowed, raster, false, {false, false}, a);
  EXPECT_TRUE(with.shadows);
  EXPECT_TRUE(with.pass);
  EXPECT_EQ(with.meanAbs, 0.0);
  EXPECT_EQ(with.shadowEdgePixels, 12u);
  EXPECT_FALSE(compareStage1(shadowed, raster, false, {false, false}).pass);
}

TEST(Criteria, StageTwoLevelComparesOnlyCurvedObjectsOffSilhouettes) {
  // Left half object 1 (curved), right half object 2 (flat); the raster 0.01 brighter.
  Frame trace = uniformFrame(8, 4, Vec3f(0.5f), 1);
  for (int y = 0; y < 4; ++y) {
    for (int x = 4; x < 8; ++x) trace.objectId[trace.index(x, y)] = 2;
  }
  Frame raster = trace;
  for (Vec4f& c : raster.rgba) c = Vec4f(0.51f, 0.51f, 0.51f, 1.0f);
  std::uint64_t nonFinite = 0;
  const Stage2Level row = compareStage2Level(trace, raster, {false, true, false}, nonFinite);
  EXPECT_EQ(row.pixels, 12u);  // columns 0-2 of object 1; column 3 is next to object 2
  EXPECT_NEAR(row.meanAbs, 0.01, 1e-6);
  EXPECT_NEAR(row.maxAbs, 0.01, 1e-6);
  EXPECT_EQ(nonFinite, 0u);
}

std::vector<Stage2Level> seriesOf(const std::vector<double>& errors, std::uint64_t pixels) {
  std::vector<Stage2Level> levels;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    Stage2Level row;
    row.level = 4 << i;
    row.pixels = pixels;
    row.meanAbs = errors[i];
    levels.push_back(row);
  }
  return levels;
}

bool everyStepPasses(const std::vector<Stage2Level>& levels) {
  return std::all_of(levels.begin(), levels.end(), [](const Stage2Level& row) { return row.pass; });
}

Stage2Object objectOf(std::uint32_t id, const std::vector<double>& errors,
                      std::uint64_t pixels = 100) {
  Stage2Object o;
  o.id = id;
  o.name = "object " + std::to_string(id);
  o.levels = seriesOf(errors, pixels);
  return o;
}

// One object whose series is also the pooled one.
Stage2Result stage2Of(const std::vector<double>& errors, double floor) {
  Stage2Result s;
  s.floor = floor;
  s.levels = seriesOf(errors, 100);
  s.objects = {objectOf(1, errors)};
  judgeStage2(s);
  return s;
}

TEST(Criteria, StageTwoPassesASecondOrderFall) {
  const Stage2Result s = stage2Of({0.16, 0.04, 0.01}, 1e-4);
  EXPECT_TRUE(s.pass);
  EXPECT_EQ(s.levels[0].ratio, 0.0);
  EXPECT_FALSE(s.levels[0].judged);
  EXPECT_DOUBLE_EQ(s.levels[1].ratio, 4.0);
  EXPECT_DOUBLE_EQ(s.levels[2].ratio, 4.0);
  EXPECT_TRUE(s.levels[2].judged);
  EXPECT_TRUE(s.judgedAnObject);
  EXPECT_EQ(s.objects[0].judgedSteps, 2);
  EXPECT_TRUE(s.objects[0].pass);
}

TEST(Criteria, StageTwoFailsAFirstOrderFallAtTheFinestStep) {
  // Halving per step: every step falls more than 1.5x, but the asymptotic rate is 2 < 3.
  const Stage2Result s = stage2Of({0.08, 0.04, 0.02}, 1e-4);
  EXPECT_FALSE(s.pass);
  EXPECT_TRUE(s.levels[1].pass);
  EXPECT_FALSE(s.levels[2].pass);
}

TEST(Criteria, StageTwoFailsAStepThatDoesNotFall) {
  const Stage2Result s = stage2Of({0.16, 0.15, 0.0375}, 1e-4);
  EXPECT_FALSE(s.levels[1].pass);
  EXPECT_TRUE(s.levels[2].pass);
  EXPECT_FALSE(s.pass);
}

TEST(Criteria, StageTwoDoesNotJudgeStepsFromTheFloor) {
  // The last step starts at the floor (0.01 <= 0.02): not judged, so the finest judged step
  // is the second, at 4x.
  const Stage2Result s = stage2Of({0.16, 0.04, 0.01, 0.01}, 0.02);
  EXPECT_TRUE(s.pass);
  EXPECT_FALSE(s.levels[3].judged);
  EXPECT_DOUBLE_EQ(s.levels[3].ratio, 1.0);
  EXPECT_TRUE(s.levels[2].judged);
  EXPECT_EQ(s.objects[0].judgedSteps, 2);
}

TEST(Criteria, StageTwoFailsOnNonFinitePixels) {
  Stage2Result s = stage2Of({0.16, 0.04, 0.01}, 1e-4);
  ASSERT_TRUE(s.pass);
  s.nonFinite = 1;
  judgeStage2(s);
  EXPECT_FALSE(s.pass);
}

// Once at the floor from the first step, a series passes vacuously: the object must show two
// judged steps.
TEST(Criteria, StageTwoFailsAnObjectWithFewerThanTwoJudgedSteps) {
  Stage2Result s = stage2Of({0.16, 0.04, 0.01}, 1e-4);
  s.objects.push_back(objectOf(2, {2e-4, 5e-5, 5e-5}));  // only its first step is judged
  judgeStage2(s);
  EXPECT_TRUE(s.objects[0].pass);
  EXPECT_TRUE(s.objects[1].judgeable);
  EXPECT_EQ(s.objects[1].judgedSteps, 1);
  EXPECT_TRUE(s.objects[1].levels[1].pass);  // its one judged step falls 4x ...
  EXPECT_FALSE(s.objects[1].pass);           // ... but one is not enough
  EXPECT_EQ(s.objects[1].verdict, Stage2Verdict::Failure);
  // Levels 4, 8, 16: 5e-5 at level 8 is under the floor 1e-4, so the step 8 -> 16 is not judged.
  EXPECT_EQ(s.objects[1].reason,
            "too few judged steps: 1 of 2, its error is at the floor from level 8 (finer steps "
            "start at the floor)");
  EXPECT_EQ(s.objects[0].verdict, Stage2Verdict::Pass);
  EXPECT_EQ(s.objects[0].reason, "");
  EXPECT_EQ(s.verdict, Stage2Verdict::Failure);
  EXPECT_FALSE(s.pass);
  EXPECT_EQ(s.judgedObjects, 2);
  EXPECT_EQ(s.notJudgedObjects, 0);
}

// An object at the floor from the first level has no judged step at all.
TEST(Criteria, StageTwoFailsAnObjectAtTheFloorFromTheFirstLevel) {
  Stage2Result s = stage2Of({0.16, 0.04, 0.01}, 1e-4);
  s.objects.push_back(objectOf(2, {5e-5, 5e-5, 5e-5}));
  judgeStage2(s);
  EXPECT_EQ(s.objects[1].judgedSteps, 0);
  EXPECT_EQ(s.objects[1].verdict, Stage2Verdict::Failure);
  EXPECT_EQ(s.objects[1].reason,
            "too few judged steps: 0 of 2, its error is at the floor from level 4 (finer steps "
            "start at the floor)");
  EXPECT_EQ(s.verdict, Stage2Verdict::Failure);
}

// The pooled error can fall at the second-order rate while one object's falls at first order
// (a wrong normal on a small object): each object is judged on its own pixels.
TEST(Criteria, StageTwoJudgesEachObjectOnItsOwn) {
  Stage2Result s;
  s.floor = 1e-4;
  s.levels = seriesOf({0.16, 0.04, 0.01}, 1000);
  s.objects = {objectOf(1, {0.16, 0.04, 0.01}, 900), objectOf(2, {0.08, 0.04, 0.02}, 100)};
  judgeStage2(s);
  EXPECT_TRUE(s.levels[2].pass);  // pooled: 4x per step
  EXPECT_TRUE(s.objects[0].pass);
  EXPECT_FALSE(s.objects[1].pass);
  EXPECT_FALSE(s.objects[1].levels[2].pass);  // 2 < 3 at the finest judged step
  EXPECT_FALSE(s.pass);
}

// An object with fewer than kStage2MinObjectPixels pixels at some level is listed as not judged,
// which is not a pass (neither a failure: a larger image can judge it); a scene where no object
// is large enough is not judged either instead of passing with nothing judged.
TEST(Criteria, StageTwoNeedsAnObjectLargeEnoughToJudge) {
  Stage2Result s = stage2Of({0.16, 0.04, 0.01}, 1e-4);
  Stage2Object small = objectOf(2, {0.08, 0.08, 0.08}, 100);
  small.levels[1].pixels = kStage2MinObjectPixels - 1;  // level 8
  s.objects.push_back(small);
  judgeStage2(s);
  EXPECT_FALSE(s.objects[1].judgeable);
  EXPECT_EQ(s.objects[1].fewestPixels, kStage2MinObjectPixels - 1);
  EXPECT_EQ(s.objects[1].verdict, Stage2Verdict::NotJudged);
  EXPECT_EQ(s.objects[1].reason,
            "63 compared pixels at level 8, fewer than 64 (a larger image "
            "helps)");
  EXPECT_TRUE(s.objects[1].pass);  // not failed ...
  EXPECT_EQ(s.verdict, Stage2Verdict::NotJudged);
  EXPECT_FALSE(s.pass);  // ... but not passed: its rate (1 per step) went unseen
  EXPECT_EQ(s.judgedObjects, 1);
  EXPECT_EQ(s.notJudgedObjects, 1);

  s.objects.erase(s.objects.begin());
  judgeStage2(s);
  EXPECT_FALSE(s.judgedAnObject);
  EXPECT_TRUE(s.levels[2].pass);  // the pooled series alone would pass
  EXPECT_EQ(s.verdict, Stage2Verdict::NotJudged);
  EXPECT_FALSE(s.pass);
  EXPECT_EQ(s.judgedObjects, 0);

  // A failing object makes the verdict a failure whatever else was not judged.
  s.objects.push_back(objectOf(3, {0.08, 0.04, 0.02}));
  judgeStage2(s);
  EXPECT_EQ(s.objects[1].verdict, Stage2Verdict::Failure);
  EXPECT_EQ(s.objects[1].reason, "too slow");
  EXPECT_EQ(s.verdict, Stage2Verdict::Failure);
}

TEST(Criteria, StageTwoVerdictNames) {
  EXPECT_STREQ(stage2VerdictName(Stage2Verdict::Pass), "pass");
  EXPECT_STREQ(stage2VerdictName(Stage2Verdict::Failure), "failure");
  EXPECT_STREQ(stage2VerdictName(Stage2Verdict::NotJudged), "not judged");
}

// The shipped scene at a small size: stage 1's statistics are per pixel, so the size does not
// change what they mean (160 x 120 gives the same verdicts).
SceneDesc shippedScene(const std::string& name) {
  SceneDesc scene = loadScene(std::string(CROSSRAY_SOURCE_DIR) + "/scenes/" + name);
  resizeFilm(scene, 96, 72);
  return scene;
}

struct Stage1Frames {
  CheckResult result;
  Frame trace, raster;
};

Stage1Frames stage1(const SceneDesc& scene, bool shadows = true) {
  CheckOptions options;
  options.stage2 = false;
  options.shadows = shadows;
  Stage1Frames out;
  options.onFrames = [&](const CheckFrames& f) {
    out.trace = f.trace;
    out.raster = f.raster;
  };
  out.result = checkScene(scene, options);
  return out;
}

TEST(CheckScene, StageOnePassesOnShippedScenes) {
  for (const char* name : {"three_spheres.yaml", "spot_lights.yaml"}) {
    const Stage1Frames s = stage1(shippedScene(name));
    const Stage1Result& r = s.result.stage1;
    EXPECT_TRUE(s.result.pass) << name;
    // Measured: below 1e-6 of the mean (the float rounding of the raster path); the
    // criterion is 1e-4.
    EXPECT_LT(r.meanRelative, 1e-4) << name;
    EXPECT_GE(r.withinPercent, 99.5) << name;
    EXPECT_EQ(r.pixels, 96u * 72u) << name;
    EXPECT_GT(r.interiorPixels, 0.9 * 96 * 72 * 0.5) << name;
    EXPECT_GT(r.triangles, 0u) << name;
    EXPECT_EQ(s.trace.width(), 96) << name;
    EXPECT_TRUE(s.result.stage2.levels.empty()) << name;  // stage 1 only
  }
}

// A scene whose mirrors are all flat is compared at max depth 1: the raster path draws one
// bounce in planar mirrors (oblique near-plane clipping, section 5.6), and stage 1 passes on
// images whose mirrors show the reflected scene.
TEST(CheckScene, StageOneComparesOneBounceInPlanarMirrors) {
  const SceneDesc scene = shippedScene("mirror_corridor.yaml");
  const Stage1Frames s = stage1(scene);
  EXPECT_TRUE(s.result.pass);
  EXPECT_LT(s.result.stage1.meanRelative, 1e-4);
  SceneDesc direct = scene;
  direct.settings.maxDepth = 0;
  TraceOptions options;
  const TraceResult t = traceScene(direct, options);
  // What the mirrors reflect adds 0.85 of the reflected shading (measured: 1320 of the 6912
  // pixels brighter by over 0.01 in red than the direct-lighting image).
  int reflecting = 0;
  for (std::size_t p = 0; p < s.trace.rgba.size(); ++p) {
    if (s.trace.rgba[p].x - t.frame.rgba[p].x > 0.01f) ++reflecting;
  }
  EXPECT_GT(reflecting, 1000);
}

// check compares shadows by default: a sphere's shadow on a floor, filtered in the raster
// path, passes stage 1 with the shadow-edge allowance, whose radius comes from the map's size.
TEST(CheckScene, ComparesShadowsByDefaultWithinTheFilteredPenumbra) {
  EXPECT_TRUE(CheckOptions{}.shadows);
  const SceneDesc scene = loadSceneFromString(R"(
camera: {eye: [0, 6, 6], look_at: [0, 0, 0], up: [0, 1, 0], horizontal_fov: 50}
film: {width: 96, height: 72}
ambient: 0.1
lights:
  - {type: directional, direction: [0, -1, 0]}
  - {type: point, position: [2, 5, 1], color: 0.5}
materials:
  matte: {diffuse: 0.5, specular: 0}
objects:
  - {shape: rectangle, width: 10, height: 10, material: matte,
     transform: [rotate: {axis: [1, 0, 0], angle: -90}]}
  - {shape: sphere, radius: 1, material: matte, transform: [translate: [0, 2, 0]]}
)",
                                              "shadowed.yaml");
  CheckOptions options;
  options.stage2 = false;
  Frame trace, raster;
  options.onFrames = [&](const CheckFrames& f) {
    trace = f.trace;
    raster = f.raster;
  };
  const CheckResult fine = checkScene(scene, options);
  EXPECT_TRUE(fine.pass);
  EXPECT_TRUE(fine.stage1.shadows);
  EXPECT_GT(fine.stage1.shadowEdgePixels, 20u);
  // The pipelines do differ at the shadow edges: without the allowance stage 1 fails.
  EXPECT_FALSE(compareStage1(trace, raster, false, curvedObjects(scene)).pass);
  // A coarser map widens the penumbra, and the band allowed with it (the largest radius is
  // the image's side in both: the sphere's terminator, where N.L reaches 0).
  options.raster.shadowMapSize = 128;
  const CheckResult coarse = checkScene(scene, options);
  EXPECT_TRUE(coarse.pass);
  EXPECT_GT(coarse.stage1.shadowEdgePixels, fine.stage1.shadowEdgePixels + 200);
  options.shadows = false;
  const CheckResult off = checkScene(scene, options);
  EXPECT_FALSE(off.stage1.shadows);
  EXPECT_EQ(off.stage1.shadowEdgePixels, 0u);
}

// The shipped scene with its Blinn-Phong highlights made Phong's (7.7): both pipelines shade
// the new model from the one source, so stage 1 passes as tightly, on an image that differs.
TEST(CheckScene, StageOnePassesWithPhongMaterials) {
  const SceneDesc blinn = shippedScene("three_spheres.yaml");
  SceneDesc phong = blinn;
  int switched = 0;
  for (MaterialDesc& m : phong.materials) {
    if (m.model == BrdfModel::BlinnPhong && m.specular != Color(0.0)) {
      m.model = BrdfModel::Phong;
      ++switched;
    }
  }
  ASSERT_EQ(switched, 3);  // clay, mirror, glass
  const Stage1Frames s = stage1(phong);
  EXPECT_TRUE(s.result.pass);
  EXPECT_LT(s.result.stage1.meanRelative, 1e-4);  // measured 1.6e-7
  EXPECT_GE(s.result.stage1.withinPercent, 99.5);
  // The highlights changed: the two models' traced images differ on the spheres (measured: 338
  // of the 6912 pixels by more than 1e-3).
  const Stage1Frames b = stage1(blinn);
  int differing = 0;
  for (std::size_t i = 0; i < s.trace.rgba.size(); ++i) {
    differing += std::abs(s.trace.rgba[i].r - b.trace.rgba[i].r) > 1e-3f;
  }
  EXPECT_GT(differing, 100);
}

// A sphere seen along its axis: the rays of the pixel centres on the image's diagonal lie in
// the plane of a meridian's edges (x = y). The tracer must hit the triangles on either side
// as GL fills them; a triangle test that is not watertight let 8 of those rays through to
// the far side (max abs 0.66 at (37, 26)).
TEST(CheckScene, StageOnePassesWherePixelCentresLieOnTriangleEdges) {
  const SceneDesc scene = loadSceneFromString(R"(
camera: {eye: [0, 0, 5], look_at: [0, 0, 0], up: [0, 1, 0], horizontal_fov: 30}
film: {width: 64, height: 64, spp: 1}
lights:
  - {type: directional, direction: [-0.5, -0.3, -1]}
materials:
  shiny: {model: blinn_phong, diffuse: 0.3, specular: 0.6, shininess: 20}
objects:
  - {shape: sphere, material: shiny}
)",
                                              "axis_sphere.yaml");
  // Without shadows: the sphere's own outline in the shadow map filters its terminator, which
  // the traced image has no shadow edge for (measured: 3 pixels up to 1.9e-3 there).
  const Stage1Frames s = stage1(scene, false);
  const Stage1Result& r = s.result.stage1;
  EXPECT_TRUE(s.result.pass);
  EXPECT_EQ(r.withinPixels, r.interiorPixels);  // measured: max abs 2.6e-6
  EXPECT_LT(r.interiorMaxAbs, 1e-3);
  EXPECT_LT(r.meanRelative, 1e-4);
  // Every pixel of the sphere shows the same side in both (the far side is 0.9 to 1.9 deeper).
  for (std::size_t i = 0; i < s.trace.depth.size(); ++i) {
    if (s.trace.objectId[i] == 1 && s.raster.objectId[i] == 1) {
      EXPECT_NEAR(s.trace.depth[i], s.raster.depth[i], 1e-3f) << "pixel " << i;
    }
  }
}

// A camera off by one pixel in one pipeline moves every edge and gradient: stage 1 fails.
TEST(CheckScene, StageOneCatchesACameraShiftedByOnePixel) {
  Stage1Frames s = stage1(shippedScene("three_spheres.yaml"));
  Frame& f = s.raster;
  // Every raster layer one pixel right (the leftmost column repeats), as a camera whose
  // principal point is off by one pixel.
  for (int y = 0; y < f.height(); ++y) {
    for (int x = f.width() - 1; x > 0; --x) {
      f.rgba[f.index(x, y)] = f.rgba[f.index(x - 1, y)];
      f.objectId[f.index(x, y)] = f.objectId[f.index(x - 1, y)];
    }
  }
  const SceneDesc scene = shippedScene("three_spheres.yaml");
  const Stage1Result r = compareStage1(s.trace, f, false, curvedObjects(scene));
  EXPECT_FALSE(r.pass);
  // Measured 52% of the pixels within 1e-3 and a mean error of 1.3% of the image mean.
  EXPECT_LT(r.withinPercent, 90.0);
  EXPECT_GT(r.meanRelative, 1e-3);
}

// The tracer's point light 1% weaker (kc x 1.01, 7.3): a shading error of about 0.5% of the
// image's mean (the directional fill and the ambient term are untouched), far above 1e-4.
TEST(CheckScene, StageOneCatchesAWrongLightAttenuation) {
  const SceneDesc scene = shippedScene("three_spheres.yaml");
  SceneDesc weaker = scene;
  for (LightDesc& light : weaker.lights) light.attenuation.x *= 1.01;
  const Stage1Frames good = stage1(scene), broken = stage1(weaker);
  const Stage1Result r = compareStage1(broken.trace, good.raster, false, curvedObjects(scene));
  EXPECT_FALSE(r.pass);
  EXPECT_GT(r.meanRelative, 1e-3);
  EXPECT_LT(r.meanRelative, 1e-2);  // a 1% light error cannot exceed 1% of the image
}

// Inscribed polygons with exact vertex normals are a second-order approximation: the shading
// error on the spheres falls about 4x per doubling of the level (measured 3.9 to 4.1).
TEST(CheckScene, StageTwoErrorFallsAtTheSecondOrderRate) {
  CheckOptions options;
  options.stage1 = false;
  options.levels = {4, 8, 16, 32};
  int calls = 0;
  options.onFrames = [&](const CheckFrames& f) {
    EXPECT_EQ(f.stage, 2);
    EXPECT_EQ(f.level, options.levels[std::size_t(calls++)]);
  };
  const CheckResult c = checkScene(shippedScene("three_spheres.yaml"), options);
  EXPECT_EQ(calls, 4);
  const Stage2Result& r = c.stage2;
  EXPECT_TRUE(c.pass);
  EXPECT_FALSE(r.skipped);
  ASSERT_EQ(r.levels.size(), 4u);
  EXPECT_EQ(r.levels[3].level, 32);
  std::size_t previousTriangles = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Stage2Level& row = r.levels[i];
    EXPECT_GT(double(row.triangles), 3.5 * double(previousTriangles));  // 4x per doubling
    previousTriangles = row.triangles;
    if (i == 0) continue;
    // 4 for a second-order error; the band leaves room for the changing set of compared
    // pixels and the specular highlight's nonlinearity, and excludes first order (2).
    EXPECT_GT(row.ratio, 3.0) << i;
    EXPECT_LT(row.ratio, 5.5) << i;
    EXPECT_TRUE(row.judged) << i;
    EXPECT_DOUBLE_EQ(row.meanAbs * row.ratio, r.levels[i - 1].meanAbs) << i;
  }
  // Each of the three spheres is judged on its own pixels, every step of the four.
  ASSERT_EQ(r.objects.size(), 3u);
  std::uint64_t objectPixels = 0;
  EXPECT_EQ(r.verdict, Stage2Verdict::Pass);
  EXPECT_EQ(r.judgedObjects, 3);
  EXPECT_EQ(r.notJudgedObjects, 0);
  for (const Stage2Object& o : r.objects) {
    EXPECT_TRUE(o.judgeable) << o.name;
    EXPECT_EQ(o.judgedSteps, 3) << o.name;
    EXPECT_TRUE(o.pass) << o.name;
    EXPECT_EQ(o.verdict, Stage2Verdict::Pass) << o.name;
    objectPixels += o.levels[3].pixels;
  }
  EXPECT_EQ(objectPixels, r.levels[3].pixels);  // the objects' pixels are the pooled ones
}

// Stage 2 measures the shapes whose tessellated surface changes with the level: a disk refines
// only its outline (on silhouettes), a box, rectangle or triangle not at all, a mesh has none.
TEST(CheckScene, OnlyCurvedSurfacesAreStageTwosObjects) {
  const SceneDesc scene = shippedScene("shapes_gallery.yaml");
  const std::vector<bool> curved = curvedObjects(scene);
  ASSERT_EQ(curved.size(), scene.objects.size() + 1);
  EXPECT_FALSE(curved[0]);  // the background
  std::vector<std::string> names;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (curved[i + 1]) names.push_back(scene.objects[i].name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"sphere", "ellipsoid", "cylinder", "open cylinder",
                                             "cone", "torus", "standing torus"}));
}

// A sphere that only emits (no diffuse, no specular colour: E alone, (7.22)) has the same
// colour at every level, so it would have no judged step by construction: it is not one of
// stage 2's objects, as a disk is not.
TEST(CheckScene, AnEmitterIsNotAStageTwoObject) {
  const SceneDesc scene = shippedScene("ortho_ellipsoids.yaml");
  const std::vector<bool> curved = curvedObjects(scene);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (curved[i + 1]) names.push_back(scene.objects[i].name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"flat ellipsoid"}));  // not "lamp"
  SceneDesc lit = scene;
  for (ObjectDesc& o : lit.objects) {
    if (o.name == "lamp") lit.materials[o.material].diffuse = Color(0.5);
  }
  EXPECT_TRUE(curvedObjects(lit)[2 + 1]);  // lit, the lamp sphere is one (object 3)
}

// At 40 x 30 two of the three spheres cover fewer than 64 compared pixels at level 4 (measured:
// 61 and 56; the mirror ball 86): stage 2 is not judged, which is not a pass, and says why.
TEST(CheckScene, StageTwoIsNotJudgedWhereObjectsCoverTooFewPixels) {
  SceneDesc scene = shippedScene("three_spheres.yaml");
  resizeFilm(scene, 40, 30);
  CheckOptions options;
  options.stage1 = false;
  options.levels = {4, 8, 16};
  const CheckResult c = checkScene(scene, options);
  EXPECT_FALSE(c.pass);
  const Stage2Result& r = c.stage2;
  EXPECT_EQ(r.verdict, Stage2Verdict::NotJudged);
  EXPECT_TRUE(everyStepPasses(r.levels));  // the pooled series alone would pass
  EXPECT_EQ(r.judgedObjects, 1);
  EXPECT_EQ(r.notJudgedObjects, 2);
  ASSERT_EQ(r.objects.size(), 3u);
  EXPECT_EQ(r.objects[0].name, "clay ball");
  EXPECT_EQ(r.objects[0].verdict, Stage2Verdict::NotJudged);
  EXPECT_EQ(r.objects[0].reason,
            "61 compared pixels at level 4, fewer than 64 (a larger image helps)");
  EXPECT_EQ(r.objects[1].name, "mirror ball");
  EXPECT_EQ(r.objects[1].verdict, Stage2Verdict::Pass);
  EXPECT_EQ(r.objects[1].judgedSteps, 2);
  EXPECT_EQ(r.objects[2].name, "glass ball");
  EXPECT_EQ(r.objects[2].reason,
            "56 compared pixels at level 4, fewer than 64 (a larger image helps)");
}

// Comparison mode keeps the scene's transmissive shadows: both pipelines draw filtered ones
// (the raster path with transmission maps), and stage 1 passes on the shipped scene with its
// glass sphere's shadow filtered, with the existing criteria. The traced frame is the
// filtered one: its glass shadow on the floor is lighter than the opaque one.
TEST(CheckScene, ComparesFilteredTransmissiveShadows) {
  SceneDesc filtered = shippedScene("three_spheres.yaml");  // its glass sphere: 0.9
  filtered.settings.transmissiveShadows = TransmissiveShadows::Filtered;
  SceneDesc opaque = filtered;
  opaque.settings.transmissiveShadows = TransmissiveShadows::Opaque;
  const auto checked = [](const SceneDesc& scene, Frame& trace) {
    CheckOptions options;
    options.stage2 = false;
    options.shadows = true;
    options.onFrames = [&](const CheckFrames& f) { trace = f.trace; };
    return checkScene(scene, options);
  };
  Frame a, b;
  const CheckResult r = checked(filtered, a);
  checked(opaque, b);
  EXPECT_TRUE(r.pass);
  EXPECT_LT(r.stage1.meanRelative, 1e-4);
  ASSERT_EQ(a.rgba.size(), 96u * 72u);
  int lighter = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) {
    EXPECT_GE(a.rgba[i].g, b.rgba[i].g) << i;
    lighter += a.rgba[i].g > b.rgba[i].g;
  }
  EXPECT_GT(lighter, 50);
}

TEST(CheckScene, StageTwoIsSkippedWithoutCurvedShapes) {
  SceneDesc scene = shippedScene("three_spheres.yaml");
  for (ObjectDesc& o : scene.objects) {
    if (o.shape &&
        o.shape->tessellate(2).triangleCount() != o.shape->tessellate(4).triangleCount()) {
      o.shape = nullptr;
    }
  }
  scene.objects.erase(std::remove_if(scene.objects.begin(), scene.objects.end(),
                                     [](const ObjectDesc& o) { return !o.shape && !o.mesh; }),
                      scene.objects.end());
  CheckOptions options;
  options.stage1 = false;
  const CheckResult c = checkScene(scene, options);
  EXPECT_TRUE(c.stage2.skipped);
  EXPECT_TRUE(c.stage2.levels.empty());
  EXPECT_TRUE(c.pass);
}

// A 2 x 2 frame box-filtered to one pixel: the mean RGBA, and an id only where the samples agree.
TEST(Criteria, BoxDownsampleAveragesEachPixelsSamples) {
  Frame fine = uniformFrame(4, 2, Vec3f(0.0f), 2);
  fine.rgba[fine.index(0, 0)] = Vec4f(1.0f, 0.0f, 0.0f, 1.0f);
  fine.rgba[fine.index(1, 1)] = Vec4f(0.0f, 0.5f, 0.0f, 0.0f);
  fine.objectId[fine.index(3, 1)] = 5;
  const Frame coarse = boxDownsample(fine, 2);
  ASSERT_EQ(coarse.width(), 2);
  ASSERT_EQ(coarse.height(), 1);
  EXPECT_EQ(coarse.rgba[0], Vec4f(0.25f, 0.125f, 0.0f, 0.75f));
  EXPECT_EQ(coarse.objectId[0], 2u);
  EXPECT_EQ(coarse.rgba[1], Vec4f(0.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(coarse.objectId[1], kMixedObjectId);  // ids 2 and 5: a silhouette
}

// checker_plane.yaml's ball is a textured curved object, its floor a rectangle: the textured
// series has the ball alone, the untextured one nothing.
TEST(CheckScene, TexturedCurvedObjectsAreTheTexturedSeriesObjects) {
  const SceneDesc scene = shippedScene("checker_plane.yaml");
  EXPECT_EQ(curvedObjects(scene, true), (std::vector<bool>{false, false, true}));
  EXPECT_EQ(curvedObjects(scene), (std::vector<bool>{false, false, false}));
}

CheckOptions texturedSeriesOptions() {
  CheckOptions options;
  options.stage1 = false;
  options.levels = {4, 8, 16, 32};
  return options;
}

// Supersampled (4 x 4 samples per pixel in both pipelines), the checkered ball's error falls at
// the second order, as an untextured sphere's (measured at 96 x 72: 3.9, 3.8, 3.4), over the
// floor of the pipelines' own difference at those samples.
TEST(CheckScene, TexturedSeriesFallsAtTheSecondOrderRate) {
  const SceneDesc scene = shippedScene("checker_plane.yaml");
  const CheckResult c = checkScene(scene, texturedSeriesOptions());
  EXPECT_TRUE(c.stage2.skipped);
  const Stage2Result& r = c.stage2Textured;
  EXPECT_FALSE(r.skipped);
  EXPECT_EQ(r.supersampling, 4);
  EXPECT_EQ(r.verdict, Stage2Verdict::Pass);
  EXPECT_TRUE(c.pass);
  EXPECT_GT(r.filterDifference, 0.0);
  EXPECT_DOUBLE_EQ(
      r.floor, std::max(kStage2Floor * r.imageMean, kStage2TexturedMargin * r.filterDifference));
  ASSERT_EQ(r.objects.size(), 1u);
  const Stage2Object& ball = r.objects[0];
  EXPECT_EQ(ball.name, "ball");
  EXPECT_GE(ball.judgedSteps, kStage2MinJudgedSteps);
  for (std::size_t i = 1; i < ball.levels.size(); ++i) {
    if (!ball.levels[i].judged) continue;
    EXPECT_GT(ball.levels[i].ratio, 3.0) << i;
    EXPECT_LT(ball.levels[i].ratio, 5.5) << i;
  }
}

// The rasterizer maps the ball's checker with t flipped (t' = 1 - t: the 8 x 8 board's squares
// change colour): the error is a large part of the checker's contrast at every level and does
// not fall. The pipelines' own difference on the finest tessellation is as large, so its floor
// leaves no step to judge, and the ball fails for too few judged steps.
TEST(CheckScene, TexturedSeriesFailsATextureFlippedInOnePipeline) {
  const SceneDesc scene = shippedScene("checker_plane.yaml");
  SceneDesc flipped = scene;
  for (const ObjectDesc& o : flipped.objects) {
    if (o.name != "ball") continue;
    TextureBinding& map = *flipped.materials[o.material].diffuseMap;
    map.scale.y = -map.scale.y;
    map.offset.y = 1.0;
  }
  const CheckOptions options = texturedSeriesOptions();
  const Stage2Result same = checkTexturedSeries(scene, scene, options);
  EXPECT_EQ(same.verdict, Stage2Verdict::Pass);
  const Stage2Result r = checkTexturedSeries(scene, flipped, options);
  EXPECT_EQ(r.verdict, Stage2Verdict::Failure);
  EXPECT_FALSE(r.pass);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_EQ(r.objects[0].verdict, Stage2Verdict::Failure);
  EXPECT_EQ(r.objects[0].judgedSteps, 0);
  EXPECT_EQ(r.objects[0].reason.rfind("too few judged steps: 0 of 2", 0), 0u)
      << r.objects[0].reason;
  EXPECT_GT(r.levels.back().meanAbs, 0.05);  // a large part of the checker's contrast
  EXPECT_GT(r.filterDifference, 0.05);
  for (std::size_t i = 1; i < r.levels.size(); ++i) EXPECT_LT(r.levels[i].ratio, 1.5) << i;
}

// The infinite plane: a ground seen by a level camera at height 1.5 whose far plane is 20
// away. Through row y of 72 the ray meets the ground at depth 1.5 e / (a |y_ndc|)
// (e = sqrt 3, a = 0.75, y_ndc = 1 - (2 y + 1) / 72): beyond 20 for the rows 36 to 41 under
// the horizon, nearer from row 42 on. Both pipelines end the ground there: the raster's quad
// by GL's far-plane clipping, the tracer's primary rays at the far plane (docs/ray-tracer.md).
TEST(CheckScene, StageOnePassesOnAnInfiniteGroundBothEndAtTheFarPlane) {
  const SceneDesc scene = loadSceneFromString(R"(
camera: {eye: [0, 1.5, 0], look_at: [0, 1.5, -1], horizontal_fov: 60, far: 20}
film: {width: 96, height: 72}
ambient: 0.1
lights:
  - {type: point, position: [2, 4, -3]}
materials:
  ground: {diffuse: [0.7, 0.6, 0.5]}
  ball: {diffuse: [0.3, 0.5, 0.8], specular: 0.3, shininess: 40}
objects:
  - {name: ground, shape: plane, material: ground,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: ball, shape: sphere, radius: 0.5, material: ball, transform: [{translate: [0.5, 0.5, -4]}]}
)",
                                              "ground.yaml");
  const Stage1Frames s = stage1(scene);
  EXPECT_TRUE(s.result.pass);
  EXPECT_LT(s.result.stage1.meanRelative, 1e-4);
  EXPECT_GE(s.result.stage1.withinPercent, 99.5);
  TraceOptions options;
  options.threads = 1;
  const Frame traced = traceScene(scene, options).frame;
  for (int y = 30; y < 72; ++y) {
    const std::size_t i = traced.index(5, y);  // a column beside the ball
    const std::uint32_t ground = y >= 42 ? 1u : 0u;
    EXPECT_EQ(traced.objectId[i], ground) << "row " << y;
    EXPECT_EQ(s.raster.objectId[i], ground) << "row " << y;
  }
}

}  // namespace
}  // namespace crossray
