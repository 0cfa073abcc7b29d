// Planar mirrors in the raster path (section 5.6): the oblique projection puts the mirror
// plane at NDC z = -1, and a mirror pixel is the mirror colour times the closed-form shading
// of the floor point its reflected ray reaches, in both pipelines (the tracer at max depth 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "raster/planar_mirrors.hpp"
#include "raster/raster_render.hpp"
#include "scene/camera.hpp"
#include "scene/scene_loader.hpp"
#include "trace/render.hpp"

namespace crossray {
namespace {

// A mirror in the plane z = -2 (x in [-3, 3], y in [0, 4]) facing the camera; a Blinn-Phong
// floor y = 0 (x in [-3, 3], z in [-4, 4], partly behind the mirror); a point light without
// attenuation; shadows off. Behind the mirror an emissive red panel whose reflection, were it
// not clipped by the oblique near plane, would cover mirror pixels that see the floor.
const char* const kScene = R"(
camera: {eye: [0, 1, 4], look_at: [0, 0.5, -2], horizontal_fov: 60}
film: {width: 96, height: 72, spp: 1}
render: {max_depth: 1, shadows: false}
ambient: 0.1
lights:
  - {type: point, position: [0.5, 3, 0], color: 1, attenuation: [1, 0, 0]}
materials:
  mirror: {diffuse: 0, specular: 0, mirror: 0.8}
  floor: {diffuse: [0.5, 0.4, 0.3], specular: 0.3, shininess: 20}
  red: {diffuse: 0, specular: 0, emission: [1, 0, 0]}
objects:
  - {name: mirror, shape: rectangle, width: 6, height: 4, material: mirror,
     transform: [{translate: [0, 2, -2]}]}
  - {name: floor, shape: rectangle, width: 6, height: 8, material: floor,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: hidden, shape: rectangle, width: 2, height: 0.6, material: red,
     transform: [{translate: [0, 0.5, -2.5]}]}
)";

const Vec3 kEye(0, 1, 4), kLight(0.5, 3, 0), kD(0.5, 0.4, 0.3);
constexpr double kMirror = 0.8, kS = 0.3, kM = 20.0, kA = 0.1;

SceneDesc scene() { return loadSceneFromString(kScene, "planar_mirror.yaml"); }

// The pixel's expected value, when the mirror's reflected ray there reaches the floor well
// inside both rectangles (else false): 0.8 times (7.28) at the floor point,
// D A + C (D N.L + S (N.H)^m), N = +y, V towards the mirror point (the reflected eye's side).
bool expected(const Camera& camera, int i, int j, Vec3& value) {
  const Ray ray = camera.generateRay(i + 0.5, j + 0.5);
  const Vec3 d = ray.direction;
  const double t = (-2.0 - kEye.z) / d.z;
  const Vec3 M = kEye + t * d;  // on the mirror
  if (std::abs(M.x) > 2.9 || M.y < 0.1 || M.y > 3.9) return false;
  const Vec3 r(d.x, d.y, -d.z);  // reflected in z = -2 (6.90)
  if (r.y >= 0.0) return false;
  const Vec3 P = M + (-M.y / r.y) * r;  // on the floor
  if (std::abs(P.x) > 2.9 || P.z < -1.9 || P.z > 3.9) return false;
  const Vec3 N(0, 1, 0);
  const Vec3 L = glm::normalize(kLight - P);
  const Vec3 V = -glm::normalize(r);
  const Vec3 H = glm::normalize(L + V);
  value = kMirror * (kD * kA + kD * glm::dot(N, L) + Vec3(kS * std::pow(glm::dot(N, H), kM)));
  return true;
}

Vec3 at(const Frame& f, int i, int j) {
  const Vec4f p = f.rgba[f.index(i, j)];
  return Vec3(p.x, p.y, p.z);
}

TEST(PlanarMirrors, FlatMirrorsAreFoundAndCurvedOnesAreNot) {
  const SceneDesc s = scene();
  const std::optional<Vec4> plane = planarMirrorPlane(s, s.objects[0]);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(plane->z, 1.0, 1e-15);
  EXPECT_NEAR(plane->w, 2.0, 1e-15);                 // z + 2 = 0
  EXPECT_FALSE(planarMirrorPlane(s, s.objects[1]));  // flat, but no mirror colour
  EXPECT_TRUE(flatSurfacePlane(s.objects[1]));
  EXPECT_TRUE(mirrorsAllPlanar(s));
  const SceneDesc ball = loadSceneFromString(
      "materials: {m: {mirror: 0.5}}\n"
      "objects: [{shape: sphere, material: m}, {shape: disk, material: m}]\n",
      "ball.yaml");
  EXPECT_FALSE(planarMirrorPlane(ball, ball.objects[0]));
  EXPECT_TRUE(planarMirrorPlane(ball, ball.objects[1]));
  EXPECT_FALSE(mirrorsAllPlanar(ball));
}

TEST(PlanarMirrors, ReflectionMatrixMirrorsPointsInThePlane) {
  const Mat4 r = reflectionMatrix(Vec4(0, 0, 1, 2));  // z = -2
  const Vec3 p(Vec3(r * Vec4(1, 2, 3, 1)));
  EXPECT_EQ(p, Vec3(1, 2, -7));
  EXPECT_LT(glm::determinant(r), 0.0);
}

TEST(PlanarMirrors, ObliqueNearPlaneIsTheMirrorPlane) {
  const SceneDesc s = scene();
  const Camera camera(s.camera, s.film.width, s.film.height);
  const std::optional<MirrorView> view = mirrorView(camera, Vec4(0, 0, 1, 2));
  ASSERT_TRUE(view);
  EXPECT_TRUE(view->objectsInView);
  EXPECT_NEAR(view->eye.z, -8.0, 1e-12);  // the eye reflected in z = -2
  const auto ndcZ = [&](const Vec3& p) {
    const Vec4 c = view->viewProjection * Vec4(p, 1.0);
    return c.z / c.w;
  };
  // Points of the mirror plane (the reflection leaves them in place) at NDC z = -1 (5.67).
  for (const Vec3& p : {Vec3(0, 1, -2), Vec3(-2.5, 0.2, -2), Vec3(2, 3.5, -2)}) {
    EXPECT_NEAR(ndcZ(p), -1.0, 1e-12) << p.x << " " << p.y;
  }
  // Points in front of the mirror are kept (z > -1), those behind it clipped (z < -1).
  EXPECT_GT(ndcZ(Vec3(0, 0.5, 0)), -1.0);
  EXPECT_LT(ndcZ(Vec3(0, 0.5, -2.5)), -1.0);
}

TEST(PlanarMirrors, MirrorPixelsAreTheMirrorTimesTheReflectedShading) {
  const SceneDesc s = scene();
  const Camera camera(s.camera, s.film.width, s.film.height);
  const RasterResult raster = rasterScene(s, RasterOptions{});
  EXPECT_EQ(raster.maxDepth, 1);
  const TraceResult trace = traceScene(s, TraceOptions{});
  int checked = 0, underPanel = 0;
  double worstRaster = 0.0, worstTrace = 0.0;
  for (int j = 0; j < s.film.height; ++j) {
    for (int i = 0; i < s.film.width; ++i) {
      Vec3 want;
      if (!expected(camera, i, j, want)) continue;
      ++checked;
      // The pixels the hidden panel's reflection would cover: seen through y in [0.2, 0.8]
      // at z = -1.5, i.e. the mirror between y = 0.127 and 0.782 below |x| < 1.09.
      const Ray ray = camera.generateRay(i + 0.5, j + 0.5);
      const Vec3 q = kEye + ((-1.5 - kEye.z) / ray.direction.z) * ray.direction;
      if (std::abs(q.x) < 1.0 && q.y > 0.2 && q.y < 0.8) ++underPanel;
      for (int c = 0; c < 3; ++c) {
        worstRaster = std::max(worstRaster, std::abs(at(raster.frame, i, j)[c] - want[c]));
        worstTrace = std::max(worstTrace, std::abs(at(trace.frame, i, j)[c] - want[c]));
      }
    }
  }
  // Measured: 270 pixels, 150 of them under the panel; the raster within 8.8e-8 (float
  // shading), the tracer within 2.3e-8 (double shading, float pixels).
  EXPECT_GE(checked, 250);
  EXPECT_GE(underPanel, 100);
  EXPECT_LT(worstRaster, 1e-6);
  EXPECT_LT(worstTrace, 1e-7);
}

TEST(PlanarMirrors, MaxDepthZeroDrawsNoReflection) {
  SceneDesc s = scene();
  s.settings.maxDepth = 0;
  const Camera camera(s.camera, s.film.width, s.film.height);
  const RasterResult raster = rasterScene(s, RasterOptions{});
  EXPECT_EQ(raster.maxDepth, 0);
  Vec3 want;
  for (int j = 0; j < s.film.height; ++j) {
    for (int i = 0; i < s.film.width; ++i) {
      if (!expected(camera, i, j, want)) continue;
      EXPECT_EQ(at(raster.frame, i, j), Vec3(0.0));
    }
  }
}

}  // namespace
}  // namespace crossray
