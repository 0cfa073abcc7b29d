#include <gtest/gtest.h>

#include <cmath>

#include "geometry/shape_testing.hpp"
#include "geometry/shapes/rectangle.hpp"

namespace crossray {
namespace {

using shapetest::expectInputErrorNaming;
using shapetest::objectRay;

const Rectangle kRect(4.0, 2.0);  // [-2, 2] x [-1, 1]

TEST(Rectangle, HitFromAbove) {
  const Ray ray{Vec3(1, 0.5, 2), Vec3(0, 0, -1)};
  ShapeHit hit;
  ASSERT_TRUE(kRect.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 2.0);
  const SurfaceGeometry g = kRect.surface(ray, hit);
  EXPECT_EQ(g.point, Vec3(1, 0.5, 0));
  EXPECT_EQ(g.normal, Vec3(0, 0, 1));
  EXPECT_EQ(g.uv, Vec2(0.75, 0.75));  // (x / w + 1/2, y / h + 1/2)
  EXPECT_EQ(g.dpdu, Vec3(1, 0, 0));
}

TEST(Rectangle, HitFromBelowKeepsThePlusZNormal) {
  const Ray ray{Vec3(-2, -1, -3), Vec3(0, 0, 2)};  // the corner (-2, -1)
  ShapeHit hit;
  ASSERT_TRUE(kRect.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.5);
  const SurfaceGeometry g = kRect.surface(ray, hit);
  EXPECT_EQ(g.normal, Vec3(0, 0, 1));
  EXPECT_EQ(g.uv, Vec2(0.0, 0.0));
}

TEST(Rectangle, EdgesAreInsideAndJustBeyondIsNot) {
  ShapeHit hit;
  EXPECT_TRUE(kRect.intersect({Vec3(2, 0, 1), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  EXPECT_TRUE(kRect.intersect({Vec3(0, -1, 1), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  EXPECT_FALSE(kRect.intersect({Vec3(2 + 1e-12, 0, 1), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  EXPECT_FALSE(kRect.intersect({Vec3(0, -1 - 1e-12, 1), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
}

TEST(Rectangle, Misses) {
  ShapeHit hit;
  EXPECT_FALSE(kRect.intersect({Vec3(0, 1.5, 1), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  EXPECT_FALSE(kRect.intersect({Vec3(0, 0, 1), Vec3(0, 0, 1)}, 1e-9, kInfinity, hit));   // away
  EXPECT_FALSE(kRect.intersect({Vec3(0, 0, 1), Vec3(0, 0, -1)}, 1e-9, 0.9, hit));        // tMax
  EXPECT_FALSE(kRect.intersect({Vec3(-5, 0, 0), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));  // in plane
}

TEST(Rectangle, AsAGroundPlaneAFarGrazingRayHitsWhereExpected) {
  // 1 km square, eye 1.7 above it, looking down at 1/500: lands 850 ahead.
  const Rectangle ground(1000.0, 1000.0);
  ShapeHit hit;
  ASSERT_TRUE(ground.intersect({Vec3(0, -400, 1.7), Vec3(0, 1, -1.0 / 500)}, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, 850.0, 1e-12);  // -Sz / Vz: two roundings of numbers near 850
}

TEST(Rectangle, RayStartingOnTheSurfaceDoesNotHitItself) {
  const double tMin = 1e-9 * shapetest::diagonal(kRect);
  ShapeHit hit;
  EXPECT_FALSE(kRect.intersect({Vec3(0.5, 0, 0), Vec3(0, 0, 1)}, tMin, kInfinity, hit));
  for (const shapetest::RandomHit& h : shapetest::randomHits(kRect, 2000, 15)) {
    const Vec3 p = h.ray.at(h.hit.t);
    const Vec3 n = kRect.surface(h.ray, h.hit).normal;
    ShapeHit second;
    EXPECT_FALSE(kRect.intersect({p, h.ray.direction}, tMin, kInfinity, second));
    const Ray reflected{p, shapetest::reflect(h.ray.direction, n)};
    EXPECT_FALSE(kRect.intersect(reflected, tMin, kInfinity, second));
  }
}

TEST(Rectangle, TransformedInstanceGivesTheWorldSpaceT) {
  // Turned +90 degrees about x (+z -> -y, +y -> +z), scaled by (1, 2, 1) first and moved by
  // (0, -3, 0): the rectangle [-2, 2] x [-2, 2] (in x, z) in the plane y = -3, normal -y.
  // The world ray from (1, 5, 1.9) with direction (0, -4, 0) meets it after 8 units: t = 2.
  const Transform instance = Transform::translate(Vec3(0, -3, 0)) *
                             Transform::rotate(Vec3(1, 0, 0), 0.5 * kPi) *
                             Transform::scale(Vec3(1, 2, 1));
  const Ray world{Vec3(1, 5, 1.9), Vec3(0, -4, 0)};
  const Ray object = objectRay(instance, world);
  ShapeHit hit;
  ASSERT_TRUE(kRect.intersect(object, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, 2.0, 1e-14);  // cos(pi/2) = 6e-17 and the inverse: a few ulps
  const Vec3 n = glm::normalize(instance.normal(kRect.surface(object, hit).normal));
  EXPECT_NEAR(glm::length(n - Vec3(0, -1, 0)), 0.0, 1e-15);
  // z = 2.1 is beyond the scaled half height 2.
  EXPECT_FALSE(kRect.intersect(objectRay(instance, {Vec3(1, 5, 2.1), Vec3(0, -4, 0)}), 1e-9,
                               kInfinity, hit));
}

TEST(Rectangle, NormalIsTheGradientOfZAtRandomHits) {
  const auto hits = shapetest::randomHits(kRect, 2000, 8);
  ASSERT_GT(hits.size(), 300u);
  for (const shapetest::RandomHit& h : hits) {
    const SurfaceGeometry g = kRect.surface(h.ray, h.hit);
    EXPECT_EQ(g.normal, Vec3(0, 0, 1));  // grad z
    EXPECT_LE(glm::length(g.point - h.ray.at(h.hit.t)), 1e-14);
    shapetest::expectWellFormed(g);
  }
}

TEST(Rectangle, BoundsAndClosure) {
  EXPECT_EQ(kRect.bounds().lower, Vec3(-2, -1, 0));
  EXPECT_EQ(kRect.bounds().upper, Vec3(2, 1, 0));
  EXPECT_FALSE(kRect.isClosed());
  EXPECT_EQ(kRect.tessellate(8).triangleCount(), 2u);
}

TEST(Rectangle, RejectsBadSizes) {
  for (const double bad : shapetest::badLengths()) {
    expectInputErrorNaming([&] { Rectangle(bad, 1.0); }, "width");
    expectInputErrorNaming([&] { Rectangle(1.0, bad); }, "height");
  }
}

}  // namespace
}  // namespace crossray
