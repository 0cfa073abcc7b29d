// The glTF BRDF (the glTF specification's Appendix B) in both pipelines, pixel by pixel against
// the Khronos glTF Sample Viewer's formula worked out here: L_out = f (N.L) E with the point
// light's E = colour x intensity / d^2 (tests/scene/data/gltf_brdf_plane.yaml: a plane lit from
// (0.3, 0.2, 1) with the inverse-square law, seen along -z).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "raster/raster_render.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/gltf_test_support.hpp"
#include "scene/scene_loader.hpp"
#include "scene/shading_inputs.hpp"
#include "trace/render.hpp"

namespace crossray {
namespace {

namespace fs = std::filesystem;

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

// The Sample Viewer's term for one punctual light (pbr.frag: intensity x N.L x (BRDF_lambertian +
// BRDF_specularGGX), mixed by metallic as the glTF specification's Appendix B), written out:
// E is getLighIntensity's colour x intensity x range attenuation x spot attenuation.
Vec3 sampleViewer(const Vec3& N, const Vec3& V, const Vec3& L, const Vec3& E, const Vec3& base,
                  double metallic, double roughness) {
  const Vec3 H = glm::normalize(L + V);
  const double NoL = std::clamp(glm::dot(N, L), 0.0, 1.0),
               NoV = std::clamp(glm::dot(N, V), 0.0, 1.0);
  const double NoH = std::clamp(glm::dot(N, H), 0.0, 1.0),
               VoH = std::clamp(glm::dot(V, H), 0.0, 1.0);
  const double alpha = roughness * roughness, a2 = alpha * alpha;
  const double denom = NoH * NoH * (a2 - 1.0) + 1.0;
  const double D = a2 / (kPi * denom * denom);
  const double Vis = 0.5 / (NoL * std::sqrt(NoV * NoV * (1.0 - a2) + a2) +
                            NoV * std::sqrt(NoL * NoL * (1.0 - a2) + a2));
  const double w = std::pow(1.0 - VoH, 5.0);
  const double Fd = 0.04 + 0.96 * w;
  Vec3 out;
  for (int c = 0; c < 3; ++c) {
    const double dielectric = (1.0 - Fd) * base[c] / kPi + Fd * D * Vis;
    const double metal = (base[c] + (1.0 - base[c]) * w) * D * Vis;
    out[c] = ((1.0 - metallic) * dielectric + metallic * metal) * E[c] * NoL;
  }
  return out;
}

// The plane's pixel (i, j), N = V = (0, 0, 1).
Vec3 expected(int i, int j, double metallic) {
  const Vec3 P(0.02 * (i - 50), 0.02 * (50 - j), 0.0);
  const Vec3 toLight = kLight - P;
  const double d2 = glm::dot(toLight, toLight);
  const Vec3 N(0.0, 0.0, 1.0);
  return sampleViewer(N, N, toLight / std::sqrt(d2), kC / d2, kBase, metallic, kRoughness);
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

// KHR_lights_punctual's units as the Sample Viewer reads them: a point or spot light's intensity
// (candela) and a directional light's (lux) scale its colour directly, radiance = BRDF x colour x
// intensity x N.L x attenuation (1/d^2; the spot's cone, 1 inside the inner angle). A file of
// three scenes, each the square z = 0, |x|, |y| <= 1 (base colour kFileBase, metallic 0.3,
// roughness 0.6) under one light, seen by an orthographic camera from +z: pixel (i, j) of the
// 64 x 64 film is the point (-1 + (2 i + 1) / 64, 1 - (2 j + 1) / 64, 0).
const Vec3 kFileBase(0.8, 0.5, 0.2);
constexpr double kFileMetallic = 0.3, kFileRoughness = 0.6;

std::string lightsFile() {
  gltf_test::Buffer b;
  b.add(std::vector<float>{-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0});
  b.add(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
  b.add(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3});
  const fs::path dir = gltf_test::freshDir("gltf-light-units");
  const fs::path path = dir / "lights.gltf";
  gltf_test::writeFile(path, R"({"asset": {"version": "2.0"},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {"KHR_lights_punctual": {"lights": [
    {"type": "point", "color": [1, 0.9, 0.7], "intensity": 4},
    {"type": "spot", "color": [0.9, 1, 0.8], "intensity": 6,
     "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.6}},
    {"type": "directional", "color": [1, 0.8, 0.6], "intensity": 2}]}},
  "buffers": [)" + b.embedded() + R"(],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 48, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 96, "byteLength": 12}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 4, "min": [-1, -1, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5126, "type": "VEC3", "count": 4},
    {"bufferView": 2, "componentType": 5123, "type": "SCALAR", "count": 6}],
  "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.5, 0.2, 1],
                 "metallicFactor": 0.3, "roughnessFactor": 0.6}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "material": 0}]}],
  "cameras": [{"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1, "zfar": 10}}],
  "nodes": [{"mesh": 0}, {"camera": 0, "translation": [0, 0, 5]},
            {"translation": [0.3, 0.2, 1.5], "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"translation": [0, 0.5, 2], "extensions": {"KHR_lights_punctual": {"light": 1}}},
            {"matrix": [1, 0, 0, 0, 0, 0.8, 0.6, 0, 0, -0.6, 0.8, 0, 0, 0, 0, 1],
             "extensions": {"KHR_lights_punctual": {"light": 2}}}],
  "scenes": [{"nodes": [0, 1, 2]}, {"nodes": [0, 1, 3]}, {"nodes": [0, 1, 4]}]})");
  return path.string();
}

SceneDesc lightsScene(int scene) {
  GltfOptions options;
  options.scene = scene;
  SceneDesc s = loadGltfScene(lightsFile(), options);
  resizeFilm(s, 64, 64);
  s.film.samplesPerPixel = 1;
  return s;
}

// The Sample Viewer's radiance at pixel (i, j) of scene `scene` (0 point, 1 spot, 2 sun).
Vec3 sampleViewerPixel(int scene, int i, int j) {
  const Vec3 P(-1.0 + (2 * i + 1) / 64.0, 1.0 - (2 * j + 1) / 64.0, 0.0), N(0.0, 0.0, 1.0);
  if (scene == 2) {  // the node's -z, (0, 0.6, -0.8), is where the light travels
    return sampleViewer(N, N, Vec3(0.0, -0.6, 0.8), Vec3(1.0, 0.8, 0.6) * 2.0, kFileBase,
                        kFileMetallic, kFileRoughness);
  }
  const Vec3 position = scene == 0 ? Vec3(0.3, 0.2, 1.5) : Vec3(0.0, 0.5, 2.0);
  const Vec3 toLight = position - P;
  const double d2 = glm::dot(toLight, toLight);
  const Vec3 L = toLight / std::sqrt(d2);
  const Vec3 colour = scene == 0 ? Vec3(1.0, 0.9, 0.7) * 4.0 : Vec3(0.9, 1.0, 0.8) * 6.0;
  if (scene == 1) {
    // getSpotAttenuation is 1 inside the inner cone, where the pixels tested here lie (its
    // falloff between the cones is the Sample Viewer's own: docs/gltf.md, "Lights").
    EXPECT_GT(glm::dot(Vec3(0.0, 0.0, -1.0), -L), std::cos(0.3))
        << "pixel (" << i << ", " << j << ") is inside the inner cone";
  }
  return sampleViewer(N, N, L, colour / d2, kFileBase, kFileMetallic, kFileRoughness);
}

TEST(GltfLightUnits, APixelIsTheSampleViewersRadianceForEachLightType) {
  // Pixel (40, 20): P = (0.265625, 0.359375, 0). The directional light by hand: L = (0, -0.6,
  // 0.8), H = normalize(0, -0.6, 1.8), N.H = 0.948683, V.H = 0.948683, alpha = 0.36:
  // D = 0.1296 / (pi (0.9 (0.1296 - 1) + 1)^2) = 0.9186..., the Schlick weight 2.7e-7; the red
  // channel is ((0.7 (0.96 x 0.8 / pi + 0.04 D V) + 0.3 (0.8 D V)) x 2 x 0.8.
  {
    const double NoH = 1.8 / std::sqrt(0.36 + 3.24), a2 = 0.36 * 0.36;
    const double D = a2 / (kPi * std::pow(NoH * NoH * (a2 - 1.0) + 1.0, 2.0));
    const double V = 0.5 / (0.8 * 1.0 + 1.0 * std::sqrt(0.64 * (1.0 - a2) + a2));
    const double w = std::pow(1.0 - NoH, 5.0), F = 0.04 + 0.96 * w;
    const double red =
        (0.7 * ((1.0 - F) * 0.8 / kPi + F * D * V) + 0.3 * (0.8 + 0.2 * w) * D * V) * 2.0 * 0.8;
    EXPECT_NEAR(sampleViewerPixel(2, 40, 20).x, red, 1e-12);
  }
  for (int scene = 0; scene < 3; ++scene) {
    const SceneDesc s = lightsScene(scene);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.ambient, Color(0.0));
    EXPECT_EQ(shadingModel(s.materials.at(0)), brdf::kModelGltfMetallicRoughness);
    const TraceResult trace = traceScene(s, TraceOptions{});
    const RasterResult raster = rasterScene(s, RasterOptions{});
    for (const auto& [i, j] : {std::pair{40, 20}, std::pair{32, 32}, std::pair{24, 28}}) {
      const Vec3 want = sampleViewerPixel(scene, i, j);
      for (int c = 0; c < 3; ++c) {
        // Float pixels of a double evaluation (values below 2): within 1e-6 traced; the raster
        // path's float shading within 1e-5, as for the plane above.
        EXPECT_NEAR(at(trace.frame, i, j)[c], want[c], 1e-6)
            << "scene " << scene << " pixel (" << i << ", " << j << ") channel " << c;
        EXPECT_NEAR(at(raster.frame, i, j)[c], want[c], 1e-5)
            << "scene " << scene << " pixel (" << i << ", " << j << ") channel " << c;
      }
    }
  }
}

}  // namespace
}  // namespace crossray
