// glTF's occlusionTexture.strength in both pipelines against the closed form:
// tests/scene/data/occlusion_strength.yaml puts a constant occlusion map R on a lit Lambert plane
// at strength 0.5, so only the ambient term scales, by 1 + 0.5 (R - 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "raster/raster_render.hpp"
#include "scene/scene_loader.hpp"
#include "trace/render.hpp"

namespace crossray {
namespace {

const std::string kScene =
    std::string(CROSSRAY_SOURCE_DIR) + "/tests/scene/data/occlusion_strength.yaml";
const Vec3 kD(0.8, 0.6, 0.4), kC(0.5, 0.25, 0.125);
constexpr double kA = 0.4;
constexpr double kR = 32768.0 / 65535.0;  // flat_height.png's 16-bit texel

// D (A occlusion + C N.L) (7.28) with N.L = 1 and glTF's occlusion 1 + s (R - 1).
Vec3 expected(double strength) { return kD * (Vec3(kA * (1.0 + strength * (kR - 1.0))) + kC); }

double worstError(const Frame& f, const Vec3& want) {
  double worst = 0.0;
  for (int j = 0; j < f.height(); ++j)
    for (int i = 0; i < f.width(); ++i)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(double(f.rgba[f.index(i, j)][c]) - want[c]));
  return worst;
}

TEST(OcclusionStrengthRender, TheClosedFormWorkedByHand) {
  // R = 0.5000076: strength 0.5 gives 0.7500038 of the ambient term, strength 1 gives R.
  EXPECT_NEAR(expected(0.5).x, 0.8 * (0.4 * 0.7500038 + 0.5), 1e-7);
  EXPECT_NEAR(expected(1.0).x, 0.8 * (0.4 * 0.5000076 + 0.5), 1e-7);
}

TEST(OcclusionStrengthRender, TracedPixelsScaleTheAmbientTerm) {
  const SceneDesc scene = loadScene(kScene);
  ASSERT_EQ(scene.materials.back().occlusionStrength, 0.5);
  // A constant map filters to its texel; float pixels of a double evaluation.
  EXPECT_LT(worstError(traceScene(scene, TraceOptions{}).frame, expected(0.5)), 1e-6);

  // Strength 1 is the map itself (the default), strength 0 no occlusion at all.
  SceneDesc full = scene;
  full.materials.back().occlusionStrength = 1.0;
  EXPECT_LT(worstError(traceScene(full, TraceOptions{}).frame, expected(1.0)), 1e-6);
  SceneDesc none = scene;
  none.materials.back().occlusionStrength = 0.0;
  EXPECT_LT(worstError(traceScene(none, TraceOptions{}).frame, kD * (Vec3(kA) + kC)), 1e-6);
}

// One process per pipeline (CTest runs each test alone): LeakSanitizer's exit-time scan
// crashed once in CI with the tracer's threads started after llvmpipe's.
TEST(OcclusionStrengthRender, RasterPixelsScaleTheAmbientTerm) {
  const SceneDesc scene = loadScene(kScene);
  // The raster path evaluates the same shared formula in float.
  EXPECT_LT(worstError(rasterScene(scene, RasterOptions{}).frame, expected(0.5)), 1e-5);
}

}  // namespace
}  // namespace crossray
