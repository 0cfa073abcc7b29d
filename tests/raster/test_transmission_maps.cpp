// Filtered transmissive shadows in the raster path (raster/shadow_maps.hpp, transmission maps)
// against closed forms, and the ray tracer's on the same scenes.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "raster/raster_render.hpp"
#include "scene/scene_loader.hpp"
#include "trace/render.hpp"

namespace crossray {
namespace {

// A Lambert floor (z = 0, D, ambient A) lit straight down by `light` (C, no attenuation)
// through a glass box [-1, 1] x [-1, 1] x [1, 1.2] (transmission T, index n, shading nothing
// itself: diffuse and specular 0). The orthographic camera, between the floor and the box,
// looks straight down at the floor: pixel (i, j) of the 61 x 61 image sees the floor point
// (i - 30, 30 - j) x 6 / 61.
const Color kD(0.8, 0.5, 0.2), kC(1.0, 0.9, 0.7), kT(0.9, 0.6, 0.3);
constexpr double kA = 0.1, kIor = 1.5;

std::string glassScene(const std::string& mode, const std::string& light,
                       const std::string& extraObjects = "") {
  return R"(
camera: {projection: orthographic, eye: [0, 0, 0.5], look_at: [0, 0, 0], up: [0, 1, 0],
         ortho_width: 6}
film: {width: 61, height: 61, spp: 1}
ambient: 0.1
render: {transmissive_shadows: )" +
         mode + R"(}
lights:
)" + light +
         R"(
materials:
  floor: {diffuse: [0.8, 0.5, 0.2], specular: 0}
  glass: {diffuse: 0, specular: 0, transmission: [0.9, 0.6, 0.3], ior: 1.5}
  pale: {diffuse: 0, specular: 0, transmission: [0.5, 0.7, 0.9], ior: 1.5}
objects:
  - {shape: rectangle, width: 10, height: 10, material: floor}
  - {shape: box, size: [2, 2, 0.2], material: glass, transform: [{translate: [-1, -1, 1]}]}
)" + extraObjects;
}

const std::string kDirectional =
    "  - {type: directional, direction: [0, 0, -1], color: [1, 0.9, 0.7]}";
const std::string kPoint = "  - {type: point, position: [0, 0, 5], color: [1, 0.9, 0.7]}";

std::size_t pixel(int i, int j) { return std::size_t(j) * 61 + std::size_t(i); }

Color at(const Frame& frame, int i, int j) { return Color(frame.rgba[pixel(i, j)]); }

// F at normal incidence, (7.68) at cos = 1: ((n - 1) / (n + 1))^2, the same both ways across
// the interface ((1/n - 1) / (1/n + 1) = -(n - 1) / (n + 1)).
double normalFresnel(double n) { return ((n - 1.0) / (n + 1.0)) * ((n - 1.0) / (n + 1.0)); }

// The floor lit through surfaces that pass `through` of the light: D A + C D (N.L = 1) x it.
Color litThrough(const Color& through) { return kD * kA + kC * kD * through; }

// The raster path's float shading and map against double closed forms: a few float roundings
// of values below 1 (2^-24 each), with a wide margin; a missing crossing or Fresnel factor is
// off by 4 percent or more.
constexpr double kTolerance = 2e-6;

void expectColorNear(const Color& actual, const Color& expected, double tolerance = kTolerance) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(actual[c], expected[c], tolerance) << "channel " << c;
}

// Under the box the light crosses its top (glass into air, as the shadow ray leaves it) and
// its bottom (air into glass), each passing T (1 - F0); a floor point far outside the shadow
// is lit as without shadows. Both pipelines.
void checkGlassBox(const std::string& light) {
  const SceneDesc scene = loadSceneFromString(glassScene("filtered", light), "glass_box.yaml");
  SceneDesc unshadowed = scene;
  unshadowed.settings.shadows = false;
  const RasterResult raster = rasterScene(scene, RasterOptions{});
  const RasterResult off = rasterScene(unshadowed, RasterOptions{});
  EXPECT_TRUE(raster.warnings.empty());
  const Color crossing = kT * (1.0 - normalFresnel(kIor));
  ASSERT_EQ(raster.frame.objectId[pixel(30, 30)], 1u);
  expectColorNear(at(off.frame, 30, 30), litThrough(Color(1.0)));
  expectColorNear(at(raster.frame, 30, 30), litThrough(crossing * crossing));
  if (light == kDirectional) {  // parallel light: every floor point under the box alike
    expectColorNear(at(raster.frame, 36, 33), litThrough(crossing * crossing));  // (0.59, -0.30)
  }
  // x = +-2.46, 1.46 from the shadow's edge (the filter reaches 2 texels of 0.007): the
  // transmission maps multiply by exactly 1 there.
  for (const int i : {5, 55}) { EXPECT_EQ(at(raster.frame, i, 30), at(off.frame, i, 30)) << i; }
  const TraceResult trace = traceScene(scene, TraceOptions{});
  expectColorNear(at(trace.frame, 30, 30), litThrough(crossing * crossing));
}

TEST(TransmissionMaps, DirectionalLightThroughAGlassBoxIsTransmissionTimesFresnelSquared) {
  checkGlassBox(kDirectional);
}

TEST(TransmissionMaps, PointLightThroughAGlassBoxIsTransmissionTimesFresnelSquared) {
  checkGlassBox(kPoint);
}

// Two boxes, the second 1 above the first with another transmission T2: the floor under both
// is behind four interfaces, (T (1 - F0))^2 (T2 (1 - F0))^2: the blend multiplies them all.
TEST(TransmissionMaps, StackedGlassMultipliesEveryCrossing) {
  const std::string pale =
      "  - {shape: box, size: [2, 2, 0.2], material: pale, transform: [{translate: [-1, -1, "
      "2]}]}\n";
  for (const std::string& light : {kDirectional, kPoint}) {
    SCOPED_TRACE(light);
    const SceneDesc scene =
        loadSceneFromString(glassScene("filtered", light, pale), "stacked_glass.yaml");
    const double transmittance = 1.0 - normalFresnel(kIor);
    const Color first = kT * transmittance, second = Color(0.5, 0.7, 0.9) * transmittance;
    const Color through = first * first * second * second;
    expectColorNear(at(rasterScene(scene, RasterOptions{}).frame, 30, 30), litThrough(through));
    expectColorNear(at(traceScene(scene, TraceOptions{}).frame, 30, 30), litThrough(through));
  }
}

// An opaque receiver inside the glass: a matte square at z = 1.1, between the box's faces,
// the camera above it inside the box too. It is an opaque caster, so the depth test keeps the
// box's bottom face (behind it) out of its texels: the light crosses the top face only,
// T (1 - F0), as the tracer's shadow ray does; the floor beneath is in the square's shadow.
TEST(TransmissionMaps, OpaqueReceiverInsideTheGlassCrossesOnlyTheFacesAboveIt) {
  const std::string square =
      "  - {shape: rectangle, width: 1, height: 1, material: floor, transform: [{translate: "
      "[0, 0, 1.1]}]}\n";
  for (const std::string& light : {kDirectional, kPoint}) {
    SCOPED_TRACE(light);
    SceneDesc scene = loadSceneFromString(glassScene("filtered", light, square), "inside.yaml");
    scene.camera.eye = Vec3(0, 0, 1.15);
    scene.camera.lookAt = Vec3(0, 0, 1);
    const Color crossing = kT * (1.0 - normalFresnel(kIor));
    const RasterResult raster = rasterScene(scene, RasterOptions{});
    ASSERT_EQ(raster.frame.objectId[pixel(30, 30)], 3u);
    expectColorNear(at(raster.frame, 30, 30), litThrough(crossing));
    expectColorNear(at(traceScene(scene, TraceOptions{}).frame, 30, 30), litThrough(crossing));
  }
}

// render.transmissive_shadows: opaque (the default) stops the light at the glass: ambient
// only under the box, no warning; filtered in a scene without a transmissive object draws no
// transmission maps, so the image is the opaque one bit for bit.
TEST(TransmissionMaps, OpaqueModeAndSceneWithoutGlassAreUnchanged) {
  for (const std::string& light : {kDirectional, kPoint}) {
    SCOPED_TRACE(light);
    const RasterResult opaque = rasterScene(
        loadSceneFromString(glassScene("opaque", light), "opaque.yaml"), RasterOptions{});
    EXPECT_TRUE(opaque.warnings.empty());
    expectColorNear(at(opaque.frame, 30, 30), kD * kA);
    SceneDesc filtered = loadSceneFromString(glassScene("filtered", light), "clear.yaml");
    SceneDesc plain = loadSceneFromString(glassScene("opaque", light), "clear.yaml");
    for (SceneDesc* s : {&filtered, &plain}) s->materials[1].transmission = Color(0.0);
    const Frame a = rasterScene(filtered, RasterOptions{}).frame;
    const Frame b = rasterScene(plain, RasterOptions{}).frame;
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(Vec4f)), 0);
  }
}

}  // namespace
}  // namespace crossray
