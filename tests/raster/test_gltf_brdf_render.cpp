// The glTF BRDF (the glTF specification's Appendix B) in both pipelines, pixel by pixel against
// the Khronos glTF Sample Viewer's formula worked out here: L_out = f (N.L) E with the point
// light's E = colour x intensity / d^2 (tests/scene/data/gltf_brdf_plane.yaml: a plane lit from
// (0.3, 0.2, 1) with the inverse-square law, seen along -z).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "raster/raster_render.hpp"
#include "scene/scene_loader.hpp"
#include "scene/shading_inputs.hpp"
#include "trace/render.hpp"

namespace crossray {
namespace {

const std::string kScene =
    std::string(CROSSRAY_SOURCE_DIR) + "/tests/scene/data/gltf_brdf_plane.yaml";
const Vec3 kBase(0.8, 0.5, 0.2), kC(1.0, 0.9, 0.7), kLight(0.3, 0.2, 1.0);
constexpr double kRoughness = 0.5;

SceneDesc gltfScene(double metallic) {
  SceneDesc scene = loadScene(kScene);
  MaterialDesc& m = scene.materials.at(0);
  m.model = BrdfModel::MetallicRoughness;
  m.metallicRoughnessBrdf = MetallicRoughnessBrdf::Gltf;
  m.diffuse = kBase;
  m.metallic = metallic;
  m.roughness = kRoughness;
  return scene;
}

// The Sample Viewer's punctual-light loop for one pixel, written out: N = V = (0, 0, 1).
Vec3 expected(int i, int j, double metallic) {
  const Vec3 P(0.02 * (i - 50), 0.02 * (50 - j), 0.0);
  const Vec3 toLight = kLight - P;
  const double d2 = glm::dot(toLight, toLight);
  const Vec3 L = toLight / std::sqrt(d2), N(0.0, 0.0, 1.0), V = N;
  const Vec3 H = glm::normalize(L + V);
  const double NoL = L.z, NoV = 1.0, NoH = H.z, VoH = glm::dot(V, H);
  const double alpha = kRoughness * kRoughness, a2 = alpha * alpha;
  const double denom = NoH * NoH * (a2 - 1.0) + 1.0;
  const double D = a2 / (kPi * denom * denom);
  const double Vis = 0.5 / (NoL * std::sqrt(NoV * NoV * (1.0 - a2) + a2) +
                            NoV * std::sqrt(NoL * NoL * (1.0 - a2) + a2));
  const double w = std::pow(1.0 - VoH, 5.0);
  const double Fd = 0.04 + 0.96 * w;
  Vec3 out;
  for (int c = 0; c < 3; ++c) {
    const double dielectric = (1.0 - Fd) * kBase[c] / kPi + Fd * D * Vis;
    const double metal = (kBase[c] + (1.0 - kBase[c]) * w) * D * Vis;
    const double f = (1.0 - metallic) * dielectric + metallic * metal;
    out[c] = f * kC[c] / d2 * NoL;  // E = colour x intensity x cos / d^2
  }
  return out;
}

Vec3 at(const Frame& f, int i, int j) {
  const Vec4f p = f.rgba[f.index(i, j)];
  return Vec3(p.x, p.y, p.z);
}

double worstAgainstClosedForm(const Frame& frame, double metallic) {
  double worst = 0.0;
  for (int j = 0; j < 101; ++j)
    for (int i = 0; i < 101; ++i)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(at(frame, i, j)[c] - expected(i, j, metallic)[c]));
  return worst;
}

TEST(GltfBrdfRender, TheClosedFormWorkedByHand) {
  // Pixel (65, 40) lies under the light: P = (0.3, 0.2, 0), L = V = H = N, d = 1, so
  // D = 1 / (pi alpha^2) = 16 / pi, V = 0.5 / (1 + 1) = 1/4, weight 0, F = 0.04:
  // dielectric 0.96 c / pi + 0.04 (4 / pi), metal c (4 / pi).
  const Vec3 d = expected(65, 40, 0.0), m = expected(65, 40, 1.0);
  EXPECT_NEAR(d.x, 0.96 * 0.8 / kPi + 0.04 * 4.0 / kPi, 1e-12);
  EXPECT_NEAR(m.y, 0.5 * 4.0 / kPi * 0.9, 1e-12);
}

TEST(GltfBrdfRender, TheGltfChoiceSelectsTheModel) {
  SceneDesc scene = gltfScene(0.0);
  EXPECT_EQ(shadingFactors(scene.materials[0]).model, brdf::kModelGltfMetallicRoughness);
  scene.materials[0].metallicRoughnessBrdf = MetallicRoughnessBrdf::Book;
  EXPECT_EQ(shadingFactors(scene.materials[0]).model, brdf::kModelMetallicRoughness);
}

TEST(GltfBrdfRender, TracedPixelsAreTheSampleViewersFormula) {
  for (double metallic : {0.0, 1.0}) {
    const TraceResult r = traceScene(gltfScene(metallic), TraceOptions{});
    // Float pixels of a double evaluation: values below 2, so float rounding (6e-8 relative)
    // and the pixel centre's keep every channel within 1e-6.
    EXPECT_LT(worstAgainstClosedForm(r.frame, metallic), 1e-6) << "metallic " << metallic;
    const Vec3 centre = at(r.frame, 65, 40), want = expected(65, 40, metallic);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(centre[c], want[c], 1e-6);
  }
}

TEST(GltfBrdfRender, RasterPixelsAreTheSampleViewersFormula) {
  for (double metallic : {0.0, 1.0}) {
    const SceneDesc scene = gltfScene(metallic);
    const RasterResult raster = rasterScene(scene, RasterOptions{});
    const TraceResult trace = traceScene(scene, TraceOptions{});
    // The plane is two exact triangles; the raster path evaluates the same shared formula in
    // float: within stage 1's per-channel 1e-3 (docs/comparison.md) by far, and within 1e-5
    // (measured 3e-6, the highlight's slope times float rounding of the fragment position).
    const double closed = worstAgainstClosedForm(raster.frame, metallic);
    double vsTrace = 0.0;
    for (int j = 0; j < 101; ++j)
      for (int i = 0; i < 101; ++i)
        for (int c = 0; c < 3; ++c)
          vsTrace =
              std::max(vsTrace, std::abs(at(raster.frame, i, j)[c] - at(trace.frame, i, j)[c]));
    EXPECT_LT(closed, 1e-5) << "metallic " << metallic;
    EXPECT_LT(vsTrace, 1e-5) << "metallic " << metallic;
    std::printf("metallic %g: raster vs closed form %.3g, vs trace %.3g\n", metallic, closed,
                vsTrace);
  }
}

}  // namespace
}  // namespace crossray
