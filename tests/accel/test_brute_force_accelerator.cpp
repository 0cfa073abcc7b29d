// The oracle itself, against answers worked out by hand.
#include <gtest/gtest.h>

#include <memory>

#include "accel/brute_force_accelerator.hpp"
#include "geometry/shapes/sphere.hpp"
#include "math/errors.hpp"

namespace crossray {
namespace {

std::shared_ptr<const TriangleMesh> unitRightTriangle() {
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh->triangles = {{0, 1, 2}};
  return mesh;
}

TEST(BruteForceAccelerator, EllipsoidInstanceGivesTheWorldT) {
  // Radius 2 scaled by 3 along z and moved to z = 5: the surface spans z in [-1, 11]. A ray
  // from z = -10 with V = (0, 0, 2) (not unit, 6.51) reaches z = -1 at t = 4.5, z = 11 at 10.5.
  SceneGeometry geometry;
  geometry.shapes.push_back({std::make_shared<Sphere>(2.0),
                             Transform::translate({0, 0, 5}) * Transform::scale({1, 1, 3}), 4, 1});
  const BruteForceAccelerator oracle(geometry);
  const Ray ray{Vec3(0, 0, -10), Vec3(0, 0, 2)};
  SceneHit hit;
  ASSERT_TRUE(oracle.intersect(ray, 0.0, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 4.5);
  EXPECT_EQ(hit.kind, HitKind::Shape);
  ASSERT_TRUE(oracle.intersect(ray, 5.0, kInfinity, hit));  // tMin excludes the near hit
  EXPECT_DOUBLE_EQ(hit.t, 10.5);
  EXPECT_FALSE(oracle.intersect(ray, 0.0, 4.4, hit));
  EXPECT_FALSE(oracle.occluded(ray, 0.0, 4.4));
  EXPECT_TRUE(oracle.occluded(ray, 0.0, 4.6));
}

TEST(BruteForceAccelerator, TriangleHitReportsTheBooksBarycentrics) {
  // (6.60) for P0 = 0, P1 = x, P2 = y: w1 = x, w2 = y of the hit point. The instance is moved
  // to z = -3 and stretched by 2 along x, so the object-space hit is (0.2, 0.3).
  SceneGeometry geometry;
  geometry.meshes = {unitRightTriangle()};
  geometry.meshInstances = {
      {0, Transform::translate({0, 0, -3}) * Transform::scale({2, 1, 1}), 8, 2}};
  const BruteForceAccelerator oracle(geometry);
  SceneHit hit;
  ASSERT_TRUE(oracle.intersect({Vec3(0.4, 0.3, 0), Vec3(0, 0, -0.5)}, 0.0, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 6.0);
  EXPECT_EQ(hit.kind, HitKind::Mesh);
  EXPECT_EQ(hit.triangleIndex, 0u);
  EXPECT_DOUBLE_EQ(hit.barycentric.x, 0.2);
  EXPECT_DOUBLE_EQ(hit.barycentric.y, 0.3);
  // Both sides are hit (no culling), and points outside are missed.
  ASSERT_TRUE(oracle.intersect({Vec3(0.4, 0.3, -6), Vec3(0, 0, 1)}, 0.0, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 3.0);
  EXPECT_FALSE(oracle.intersect({Vec3(1.8, 0.3, 0), Vec3(0, 0, -1)}, 0.0, kInfinity, hit));
  EXPECT_FALSE(oracle.intersect({Vec3(0.4, 0.3, 0), Vec3(1, 0, 0)}, 0.0, kInfinity, hit));
}

TEST(BruteForceAccelerator, NearestHitWinsWhateverTheOrder) {
  // Spheres of radius 1 at z = -4 and z = -8, and a triangle at z = -2: from the origin
  // along -z the triangle (t = 2) comes first, then the near sphere (t = 3).
  SceneGeometry geometry;
  geometry.shapes.push_back(
      {std::make_shared<Sphere>(1.0), Transform::translate({0, 0, -8}), 1, 0});
  geometry.shapes.push_back(
      {std::make_shared<Sphere>(1.0), Transform::translate({0, 0, -4}), 2, 0});
  geometry.meshes = {unitRightTriangle()};
  geometry.meshInstances = {{0, Transform::translate({-0.25, -0.25, -2}), 3, 0},
                            {0, Transform::translate({-0.25, -0.25, -12}), 4, 0}};
  const BruteForceAccelerator oracle(geometry);
  const Ray ray{Vec3(0.0), Vec3(0, 0, -1)};
  SceneHit hit;
  ASSERT_TRUE(oracle.intersect(ray, 0.0, kInfinity, hit));
  EXPECT_EQ(hit.kind, HitKind::Mesh);
  EXPECT_EQ(hit.instanceIndex, 0u);
  EXPECT_DOUBLE_EQ(hit.t, 2.0);
  ASSERT_TRUE(oracle.intersect(ray, 2.5, kInfinity, hit));
  EXPECT_EQ(hit.kind, HitKind::Shape);
  EXPECT_EQ(hit.instanceIndex, 1u);
  EXPECT_DOUBLE_EQ(hit.t, 3.0);
  ASSERT_TRUE(oracle.intersect(ray, 9.5, kInfinity, hit));
  EXPECT_EQ(hit.kind, HitKind::Mesh);
  EXPECT_EQ(hit.instanceIndex, 1u);
  EXPECT_DOUBLE_EQ(hit.t, 12.0);
}

TEST(BruteForceAccelerator, DegenerateAndNonFiniteTrianglesAreNeverHit) {
  auto mesh = std::make_shared<TriangleMesh>();
  const double nan = std::nan("");
  mesh->positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {nan, 0, 0}, {0, 1, 0}};
  mesh->triangles = {{0, 1, 2}, {3, 1, 4}};  // collinear; NaN vertex
  SceneGeometry geometry;
  geometry.meshes = {mesh};
  geometry.meshInstances = {{0, Transform(), 0, 0}};
  const BruteForceAccelerator oracle(geometry);
  SceneHit hit;
  EXPECT_FALSE(oracle.intersect({Vec3(0.5, 0.0, 1), Vec3(0, 0, -1)}, 0.0, kInfinity, hit));
  EXPECT_FALSE(oracle.intersect({Vec3(0.5, 0.2, 1), Vec3(0, 0, -1)}, 0.0, kInfinity, hit));
  EXPECT_FALSE(oracle.occluded({Vec3(0.5, 0.2, 1), Vec3(0, 0, -1)}, 0.0, kInfinity));
}

TEST(BruteForceAccelerator, RejectsInvalidSceneDescriptions) {
  SceneGeometry wrongNormals;
  auto mesh = std::make_shared<TriangleMesh>(*unitRightTriangle());
  mesh->normals = {{0, 0, 1}};
  wrongNormals.meshes = {mesh};
  EXPECT_THROW(BruteForceAccelerator{wrongNormals}, InputError);

  SceneGeometry wrongNames;
  wrongNames.meshes = {unitRightTriangle()};
  wrongNames.meshNames = {"a", "b"};
  EXPECT_THROW(BruteForceAccelerator{wrongNames}, InputError);
}

}  // namespace
}  // namespace crossray
