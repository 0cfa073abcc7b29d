// alphaMode blend in both pipelines against closed forms: over-compositing of emissive layers
// (tests/scene/data/blend_over.yaml), the shadow rule (alpha >= 0.5 casts,
// tests/scene/data/blend_shadow.yaml), the AOV rule, the YAML keys' errors, and crossray
// check's stage 1 on a blended scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "check/check_scene.hpp"
#include "math/errors.hpp"
#include "raster/raster_render.hpp"
#include "scene/scene_loader.hpp"
#include "trace/render.hpp"

namespace crossray {
namespace {

const std::string kData = std::string(CROSSRAY_SOURCE_DIR) + "/tests/scene/data/";
const Vec3 kFront(1.0, 0.5, 0.25), kBehind(0.2, 0.4, 0.8);

// The tracer evaluates in double and stores float: 1e-6 covers the float rounding (2^-24
// relative) of values below 1. The raster path shades and blends in float (RGBA32F blending):
// a handful of float roundings, 1e-5 with a wide margin; a wrong blend factor (a for 1 - a)
// is off by 0.1 or more in every channel here.
constexpr double kTraceTolerance = 1e-6, kRasterTolerance = 1e-5;

double worstError(const Frame& f, const Vec3& want) {
  double worst = 0.0;
  for (std::size_t p = 0; p < f.rgba.size(); ++p)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(f.rgba[p][c]) - want[c]));
  return worst;
}

SceneDesc overScene(double alpha) {
  SceneDesc scene = loadScene(kData + "blend_over.yaml");
  scene.materials[1].alpha = alpha;
  return scene;
}

// A second blended quad (emission `e`, alpha `alpha`) at z = 2, in front of the first.
void addNearVeil(SceneDesc& scene, const Vec3& e, double alpha) {
  MaterialDesc near = scene.materials[1];
  near.name = "near";
  near.emission = e;
  near.alpha = alpha;
  scene.materials.push_back(near);
  ObjectDesc veil = scene.objects[1];
  veil.name = "near_veil";
  veil.objectToWorld = Transform::translate(Vec3(0, 0, 1));
  veil.material = std::uint32_t(scene.materials.size() - 1);
  // Listed before the far quad: the raster path's back-to-front sort must reorder them.
  scene.objects.insert(scene.objects.begin() + 1, veil);
}

TEST(Blend, TheLoaderReadsTheAlphaKeys) {
  const SceneDesc scene = loadScene(kData + "blend_over.yaml");
  EXPECT_EQ(scene.materials[0].alphaMode, AlphaMode::Opaque);
  EXPECT_EQ(scene.materials[1].alphaMode, AlphaMode::Blend);
  EXPECT_EQ(scene.materials[1].alpha, 0.25);
}

TEST(Blend, TracedPixelsAreOverComposited) {
  const TraceResult r = traceScene(overScene(0.25), TraceOptions{});
  // 0.25 E_f + 0.75 E_b = (0.4, 0.425, 0.6625), worked by hand.
  EXPECT_LT(worstError(r.frame, Vec3(0.4, 0.425, 0.6625)), kTraceTolerance);
  // AOVs: alpha 0.25 < 0.5, so the plane's (object 1, 5 from the eye); coverage 0.25 + 0.75.
  const std::size_t centre = r.frame.index(8, 8);
  EXPECT_EQ(r.frame.objectId[centre], 1u);
  EXPECT_NEAR(r.frame.depth[centre], 5.0, 1e-6);
  EXPECT_EQ(r.frame.rgba[centre].w, 1.0f);

  // Alpha 0.75: the quad's AOVs (object 2, 4 from the eye).
  const TraceResult solid = traceScene(overScene(0.75), TraceOptions{});
  EXPECT_LT(worstError(solid.frame, 0.75 * kFront + 0.25 * kBehind), kTraceTolerance);
  EXPECT_EQ(solid.frame.objectId[centre], 2u);
  EXPECT_NEAR(solid.frame.depth[centre], 4.0, 1e-6);

  // Alpha 0 and 1: exactly what lies behind, exactly the quad.
  EXPECT_LT(worstError(traceScene(overScene(0.0), TraceOptions{}).frame, kBehind), kTraceTolerance);
  EXPECT_LT(worstError(traceScene(overScene(1.0), TraceOptions{}).frame, kFront), kTraceTolerance);
}

TEST(Blend, TracedLayersCompositeInDepthOrderWithoutUsingMaxDepth) {
  SceneDesc scene = overScene(0.25);
  const Vec3 near(0.0, 1.0, 0.5);
  addNearVeil(scene, near, 0.5);
  // max_depth is 0 (blend_over.yaml): the continuation is not a bounce.
  ASSERT_EQ(scene.settings.maxDepth, 0);
  const TraceResult r = traceScene(scene, TraceOptions{});
  const Vec3 want = 0.5 * near + 0.5 * (0.25 * kFront + 0.75 * kBehind);
  EXPECT_LT(worstError(r.frame, want), kTraceTolerance);
  // The near quad (alpha 0.5 >= 0.5, object 2) gives the AOVs; coverage 1.
  EXPECT_EQ(r.frame.objectId[r.frame.index(8, 8)], 2u);
  EXPECT_NEAR(r.frame.depth[r.frame.index(8, 8)], 3.0, 1e-6);
}

TEST(Blend, CoverageOverTheBackgroundIsTheAlpha) {
  SceneDesc scene = overScene(0.25);
  scene.objects.erase(scene.objects.begin());  // no plane: the quad over the background
  scene.settings.background = Color(0.0);
  const TraceResult r = traceScene(scene, TraceOptions{});
  const std::size_t centre = r.frame.index(8, 8);
  EXPECT_EQ(r.frame.rgba[centre].w, 0.25f);
  EXPECT_EQ(r.frame.objectId[centre], 0u);  // alpha below 0.5: no object in the AOVs
  EXPECT_LT(worstError(r.frame, 0.25 * kFront), kTraceTolerance);
}

// One process per pipeline (as tests/raster/test_occlusion_strength_render.cpp): the raster
// tests below only raster.
TEST(BlendRaster, RasterPixelsAreOverComposited) {
  const RasterResult r = rasterScene(overScene(0.25), RasterOptions{});
  EXPECT_LT(worstError(r.frame, Vec3(0.4, 0.425, 0.6625)), kRasterTolerance);
  const std::size_t centre = r.frame.index(8, 8);
  EXPECT_EQ(r.frame.objectId[centre], 1u);
  EXPECT_NEAR(r.frame.depth[centre], 5.0, 1e-5);
  EXPECT_NEAR(r.frame.rgba[centre].w, 1.0, 1e-7);
  const RasterResult solid = rasterScene(overScene(0.75), RasterOptions{});
  EXPECT_LT(worstError(solid.frame, 0.75 * kFront + 0.25 * kBehind), kRasterTolerance);
  EXPECT_EQ(solid.frame.objectId[centre], 2u);
  EXPECT_NEAR(solid.frame.depth[centre], 4.0, 1e-5);
}

TEST(BlendRaster, RasterLayersAreSortedBackToFront) {
  SceneDesc scene = overScene(0.25);
  const Vec3 near(0.0, 1.0, 0.5);
  addNearVeil(scene, near, 0.5);
  const RasterResult r = rasterScene(scene, RasterOptions{});
  EXPECT_LT(worstError(r.frame, 0.5 * near + 0.5 * (0.25 * kFront + 0.75 * kBehind)),
            kRasterTolerance);
  EXPECT_EQ(r.frame.objectId[r.frame.index(8, 8)], 2u);
  EXPECT_NEAR(r.frame.depth[r.frame.index(8, 8)], 3.0, 1e-5);

  // Coverage over the background: the quad's alpha (GL's separate alpha blend ONE,
  // ONE_MINUS_SRC_ALPHA is over's).
  SceneDesc bare = overScene(0.25);
  bare.objects.erase(bare.objects.begin());
  bare.settings.background = Color(0.0);
  const RasterResult b = rasterScene(bare, RasterOptions{});
  EXPECT_NEAR(b.frame.rgba[b.frame.index(8, 8)].w, 0.25, 1e-7);
  EXPECT_EQ(b.frame.objectId[b.frame.index(8, 8)], 0u);
}

// With filtered transmissive shadows the transmission maps are drawn first, blending alpha
// with GL_MIN: the blended pass after them must still composite coverage by over (0.25 over
// the background, not min(0.25, 0) = 0), and the colour as without them. The glass box, lit
// by a light that changes nothing here (diffuse and specular 0), lies outside the view.
TEST(BlendRaster, CoverageAfterTheTransmissionMapsIsStillOver) {
  SceneDesc scene = loadSceneFromString(R"(
camera: {projection: orthographic, eye: [0, 0, 5], look_at: [0, 0, 0], up: [0, 1, 0],
         ortho_width: 2}
film: {width: 16, height: 16, spp: 1}
render: {max_depth: 0, transmissive_shadows: filtered, background: [0, 0, 0]}
ambient: 0
lights: [{type: directional, direction: [0, 0, -1]}]
materials:
  front: {diffuse: 0, specular: 0, emission: [1.0, 0.5, 0.25], alpha_mode: blend, alpha: 0.25}
  glass: {diffuse: 0, specular: 0, transmission: [0.9, 0.6, 0.3], ior: 1.5}
objects:
  - name: veil
    shape: mesh
    positions: [-1.5, -1.5, 1,  1.5, -1.5, 1,  1.5, 1.5, 1,  -1.5, 1.5, 1]
    indices: [0, 1, 2,  0, 2, 3]
    material: front
  - {shape: box, size: [1, 1, 1], material: glass, transform: [{translate: [10, 0, 0]}]}
)",
                                        "blend_after_transmission.yaml");
  const RasterResult r = rasterScene(scene, RasterOptions{});
  EXPECT_NEAR(r.frame.rgba[r.frame.index(8, 8)].w, 0.25, 1e-7);
  EXPECT_LT(worstError(r.frame, 0.25 * kFront), kRasterTolerance);
}

// The centre pixel of blend_shadow.yaml: lit D C (N.L) = 0.8 cos 45 degrees, or shadowed 0.
double shadowCentre(const Frame& f) { return f.rgba[f.index(16, 16)].x; }

SceneDesc shadowScene(double alpha) {
  SceneDesc scene = loadScene(kData + "blend_shadow.yaml");
  scene.materials[1].alpha = alpha;
  return scene;
}

TEST(Blend, TracedShadowsStopAtAlphaOneHalf) {
  const double lit = 0.8 / std::sqrt(2.0);
  EXPECT_NEAR(shadowCentre(traceScene(shadowScene(0.4), TraceOptions{}).frame), lit, 1e-6);
  EXPECT_EQ(shadowCentre(traceScene(shadowScene(0.6), TraceOptions{}).frame), 0.0);
  EXPECT_EQ(shadowCentre(traceScene(shadowScene(0.5), TraceOptions{}).frame), 0.0);
}

TEST(BlendRaster, ShadowMapsStopAtAlphaOneHalf) {
  const double lit = 0.8 / std::sqrt(2.0);
  // The pixel is 0.5 (8 pixels, hundreds of shadow-map texels) inside the shadow's edges: the
  // filtered shadow is all or nothing there.
  EXPECT_NEAR(shadowCentre(rasterScene(shadowScene(0.4), RasterOptions{}).frame), lit, 1e-5);
  EXPECT_EQ(shadowCentre(rasterScene(shadowScene(0.6), RasterOptions{}).frame), 0.0);
}

TEST(BlendCheck, StageOnePassesOnABlendedScene) {
  // The shadow scene with the pane at alpha 0.4 (seen over the lit floor, casting no shadow)
  // and at 0.6 (its shadow on the floor).
  for (const double alpha : {0.4, 0.6}) {
    CheckOptions options;
    options.stage2 = false;
    const CheckResult r = checkScene(shadowScene(alpha), options);
    EXPECT_TRUE(r.pass) << alpha;
    EXPECT_LT(r.stage1.meanRelative, 1e-4) << alpha;
  }
}

// The YAML keys' errors name the file, line and column.
std::string loadError(const std::string& material, const std::string& shape = "mesh") {
  const std::string text =
      "camera: {eye: [0, 0, 5], look_at: [0, 0, 0]}\n"
      "materials:\n"
      "  m: " +
      material +
      "\n"
      "objects:\n"
      "  - {shape: " +
      shape +
      (shape == "mesh" ? ", positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], indices: [0, 1, 2]" : "") +
      ", material: m}\n";
  try {
    loadSceneFromString(text, "blend.yaml");
  } catch (const InputError& e) { return e.what(); }
  return "";
}

TEST(Blend, BadAlphaKeysAreRejectedWithTheirPlace) {
  EXPECT_EQ(loadError("{alpha_mode: blend, alpha: 0.3}"), "");
  const std::string mode = loadError("{alpha_mode: see_through}");
  EXPECT_NE(mode.find("blend.yaml:3:"), std::string::npos) << mode;
  EXPECT_NE(mode.find("see_through"), std::string::npos) << mode;
  const std::string range = loadError("{alpha_mode: blend, alpha: 1.5}");
  EXPECT_NE(range.find("blend.yaml:3:"), std::string::npos) << range;
  EXPECT_NE(range.find("1.5"), std::string::npos) << range;
  const std::string opaque = loadError("{alpha: 0.5}");
  EXPECT_NE(opaque.find("blend.yaml:3:"), std::string::npos) << opaque;
  EXPECT_NE(opaque.find("applies only to alpha_mode mask or blend"), std::string::npos) << opaque;
  const std::string cutoff = loadError("{alpha_mode: blend, alpha_cutoff: 0.3}");
  EXPECT_NE(cutoff.find("applies only to alpha_mode mask"), std::string::npos) << cutoff;
  const std::string shape = loadError("{alpha_mode: blend, alpha: 0.5}", "sphere");
  EXPECT_NE(shape.find("blend.yaml:5:"), std::string::npos) << shape;
  EXPECT_NE(shape.find("applies only to mesh geometry"), std::string::npos) << shape;
}

}  // namespace
}  // namespace crossray
