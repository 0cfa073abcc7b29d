#include <gtest/gtest.h>

#include <cmath>

#include "geometry/shape_testing.hpp"
#include "geometry/shapes/disk.hpp"

namespace crossray {
namespace {

using shapetest::expectInputErrorNaming;
using shapetest::objectRay;

const Disk kDisk(2.0);

TEST(Disk, HitFromAbove) {
  const Ray ray{Vec3(1, 0.5, 3), Vec3(0, 0, -1)};
  ShapeHit hit;
  ASSERT_TRUE(kDisk.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 3.0);  // (6.53): -Sz / Vz
  const SurfaceGeometry g = kDisk.surface(ray, hit);
  EXPECT_EQ(g.point, Vec3(1, 0.5, 0));
  EXPECT_EQ(g.normal, Vec3(0, 0, 1));
  // (azimuth / 2pi, distance / r); 1e-16: atan2 and sqrt are correctly rounded or nearly.
  EXPECT_NEAR(g.uv.x, std::atan2(0.5, 1.0) / (2 * kPi), 1e-16);
  EXPECT_NEAR(g.uv.y, std::sqrt(1.25) / 2.0, 1e-16);
  shapetest::expectWellFormed(g);
}

TEST(Disk, HitFromBelowKeepsThePlusZNormal) {
  const Ray ray{Vec3(1, 0, -2), Vec3(0, 0, 4)};
  ShapeHit hit;
  ASSERT_TRUE(kDisk.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 0.5);
  EXPECT_EQ(kDisk.surface(ray, hit).normal, Vec3(0, 0, 1));
}

TEST(Disk, Misses) {
  ShapeHit hit;
  EXPECT_FALSE(kDisk.intersect({Vec3(2.5, 0, 3), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  EXPECT_FALSE(kDisk.intersect({Vec3(1, 0, 3), Vec3(0, 0, 1)}, 1e-9, kInfinity, hit));  // away
  EXPECT_FALSE(kDisk.intersect({Vec3(1, 0, 3), Vec3(0, 0, -1)}, 1e-9, 2.9, hit));       // tMax
  // In the plane itself: L . V = 0, no hit (6.53).
  EXPECT_FALSE(kDisk.intersect({Vec3(-5, 0, 0), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
}

TEST(Disk, RimIsInsideAndJustBeyondIsNot) {
  ShapeHit hit;
  ASSERT_TRUE(kDisk.intersect({Vec3(2, 0, 1), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.0);
  EXPECT_FALSE(kDisk.intersect({Vec3(2 + 1e-12, 0, 1), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  // Obliquely onto the rim point (0, -2, 0).
  ASSERT_TRUE(kDisk.intersect({Vec3(0, -4, 1), Vec3(0, 2, -1)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.0);
}

TEST(Disk, CentreHitHasAFiniteFrame) {
  const Ray ray{Vec3(0, 0, 1), Vec3(0, 0, -1)};
  ShapeHit hit;
  ASSERT_TRUE(kDisk.intersect(ray, 1e-9, kInfinity, hit));
  const SurfaceGeometry g = kDisk.surface(ray, hit);
  EXPECT_EQ(g.uv, Vec2(0.0, 0.0));
  EXPECT_EQ(g.dpdu, Vec3(0, 1, 0));
}

TEST(Disk, RayStartingOnTheSurfaceDoesNotHitItself) {
  const double tMin = 1e-9 * shapetest::diagonal(kDisk);
  ShapeHit hit;
  EXPECT_FALSE(kDisk.intersect({Vec3(0.5, 0, 0), Vec3(0, 0, 1)}, tMin, kInfinity, hit));
  EXPECT_FALSE(kDisk.intersect({Vec3(0.5, 0, 0), Vec3(1, 0, -1)}, tMin, kInfinity, hit));
  for (const shapetest::RandomHit& h : shapetest::randomHits(kDisk, 2000, 14)) {
    const Vec3 p = h.ray.at(h.hit.t);
    const Vec3 n = kDisk.surface(h.ray, h.hit).normal;
    ShapeHit second;
    EXPECT_FALSE(kDisk.intersect({p, h.ray.direction}, tMin, kInfinity, second));  // refracted
    const Ray reflected{p, shapetest::reflect(h.ray.direction, n)};
    EXPECT_FALSE(kDisk.intersect(reflected, tMin, kInfinity, second));
  }
}

TEST(Disk, TransformedInstanceGivesTheWorldSpaceT) {
  // Radius 1 scaled by 3, turned -90 degrees about x (+z -> +y), moved up 5: the disk of
  // radius 3 in the plane y = 5, normal +y. The world ray from (1, 9, 2) with direction
  // (0, -2, 0) meets it after 4 units, at distance sqrt(5) < 3 from the centre: t = 2.
  const Disk unit(1.0);
  const Transform instance = Transform::translate(Vec3(0, 5, 0)) *
                             Transform::rotate(Vec3(1, 0, 0), -0.5 * kPi) *
                             Transform::scale(Vec3(3.0));
  const Ray world{Vec3(1, 9, 2), Vec3(0, -2, 0)};
  const Ray object = objectRay(instance, world);
  ShapeHit hit;
  ASSERT_TRUE(unit.intersect(object, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, 2.0, 1e-14);  // cos(pi/2) = 6e-17 and the inverse: a few ulps
  const Vec3 n = glm::normalize(instance.normal(unit.surface(object, hit).normal));
  EXPECT_NEAR(glm::length(n - Vec3(0, 1, 0)), 0.0, 1e-15);
}

TEST(Disk, NormalIsTheGradientOfZAtRandomHits) {
  const auto hits = shapetest::randomHits(kDisk, 2000, 7);
  ASSERT_GT(hits.size(), 300u);
  for (const shapetest::RandomHit& h : hits) {
    const Vec3 p = h.ray.at(h.hit.t);
    const SurfaceGeometry g = kDisk.surface(h.ray, h.hit);
    EXPECT_EQ(g.normal, Vec3(0, 0, 1));  // grad z
    EXPECT_LE(p.x * p.x + p.y * p.y, 4.0);
    EXPECT_EQ(g.point.z, 0.0);
    EXPECT_LE(glm::length(g.point - p), 1e-14);
    shapetest::expectWellFormed(g);
  }
}

TEST(Disk, BoundsAndClosure) {
  EXPECT_EQ(kDisk.bounds().lower, Vec3(-2, -2, 0));
  EXPECT_EQ(kDisk.bounds().upper, Vec3(2, 2, 0));
  EXPECT_FALSE(kDisk.isClosed());
}

TEST(Disk, RejectsBadRadius) {
  for (const double bad : shapetest::badLengths()) {
    expectInputErrorNaming([&] { Disk{bad}; }, "radius");
  }
}

}  // namespace
}  // namespace crossray
