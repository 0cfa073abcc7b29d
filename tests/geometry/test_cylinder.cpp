#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/shape_testing.hpp"
#include "geometry/shapes/cylinder.hpp"

namespace crossray {
namespace {

using shapetest::expectInputErrorNaming;
using shapetest::objectRay;

// r = 1, h = 2. Hand-computed t below are exact binary numbers unless a tolerance says why.
const Cylinder kCapped(1.0, 2.0);
const Cylinder kTube(1.0, 2.0, false);

TEST(Cylinder, HitsTheLateralSurfaceFromOutside) {
  const Ray ray{Vec3(-5, 0.6, 1), Vec3(1, 0, 0)};
  ShapeHit hit;
  ASSERT_TRUE(kCapped.intersect(ray, 1e-9, kInfinity, hit));
  // x^2 = 1 - 0.36 gives x = -0.8, 4.2 units from the origin. 1e-15: 0.6^2 is inexact.
  EXPECT_NEAR(hit.t, 4.2, 1e-15);
  EXPECT_EQ(hit.part, Cylinder::kLateral);
  const SurfaceGeometry g = kCapped.surface(ray, hit);
  EXPECT_NEAR(g.normal.x, -0.8, 1e-15);  // <x, y, 0> / r (§6.2.4)
  EXPECT_NEAR(g.normal.y, 0.6, 1e-15);
  EXPECT_EQ(g.normal.z, 0.0);
  EXPECT_NEAR(g.uv.x, std::atan2(0.6, -0.8) / (2 * kPi), 1e-15);
  EXPECT_DOUBLE_EQ(g.uv.y, 0.5);  // z / h
  shapetest::expectWellFormed(g);
}

TEST(Cylinder, FarRootWhenNearRootOutsideHeight) {
  // The line enters the infinite cylinder at x = -1, z = 2.5 (above h = 2) and leaves at
  // x = 1, z = 0.5: the far root is the hit on the tube (not in §6.2.4).
  const Ray ray{Vec3(-2, 0, 3.5), Vec3(1, 0, -1)};
  ShapeHit hit;
  ASSERT_TRUE(kTube.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 3.0);
  EXPECT_EQ(hit.part, Cylinder::kLateral);
  EXPECT_EQ(kTube.surface(ray, hit).normal, Vec3(1, 0, 0));  // away from the axis, seen inside
  // With caps the top disk is in the way first: z = 2 at t = 1.5, x = -0.5.
  ASSERT_TRUE(kCapped.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.5);
  EXPECT_EQ(hit.part, Cylinder::kTopCap);
}

TEST(Cylinder, RayFromInsideTakesTheFarRoot) {
  ShapeHit hit;
  ASSERT_TRUE(kCapped.intersect({Vec3(0, 0, 1), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.0);
  EXPECT_EQ(hit.part, Cylinder::kLateral);
  ASSERT_TRUE(kCapped.intersect({Vec3(0, 0, 1), Vec3(0, 0, 1)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.0);
  EXPECT_EQ(hit.part, Cylinder::kTopCap);
  const Ray down{Vec3(0.5, 0, 1.5), Vec3(0, 0, -3)};
  ASSERT_TRUE(kCapped.intersect(down, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 0.5);
  EXPECT_EQ(hit.part, Cylinder::kBottomCap);
  EXPECT_EQ(kCapped.surface(down, hit).normal, Vec3(0, 0, -1));
}

TEST(Cylinder, Misses) {
  ShapeHit hit;
  EXPECT_FALSE(kCapped.intersect({Vec3(-5, 1.5, 1), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_FALSE(kCapped.intersect({Vec3(-5, 0, 3), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_FALSE(kCapped.intersect({Vec3(-5, 0, 1), Vec3(-1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_FALSE(kCapped.intersect({Vec3(-5, 0, 1), Vec3(1, 0, 0)}, 1e-9, 3.9, hit));  // tMax
  EXPECT_FALSE(kCapped.intersect({Vec3(2, 0, -1), Vec3(0, 0, 1)}, 1e-9, kInfinity, hit));
  EXPECT_FALSE(kCapped.intersect({Vec3(0, 0, 1), Vec3(0, 0, 0)}, 1e-9, kInfinity, hit));
  // Along the axis, through the open tube.
  EXPECT_FALSE(kTube.intersect({Vec3(0.5, 0, 5), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
}

TEST(Cylinder, TangentRayTouchesOnceAndAGrazingOneMisses) {
  ShapeHit hit;
  // y = r: discriminant 0, the double root x = 0 (§6.1.1).
  ASSERT_TRUE(kCapped.intersect({Vec3(-5, 1, 1), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 5.0);
  EXPECT_FALSE(kCapped.intersect({Vec3(-5, 1 + 1e-12, 1), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  // The same from a distant origin: the discriminant is formed without cancellation, so a
  // ray 1e-9 inside the surface 1e6 away still hits and one 1e-9 outside still misses.
  const Vec3 far(-1e6, 0, 1);
  EXPECT_TRUE(kCapped.intersect({far + Vec3(0, 1 - 1e-9, 0), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  // Hit at x = -sqrt(1 - (1 - 1e-9)^2). 1e-8: c = |S|^2 - r^2 ~ 1e12 carries an ulp of 1.2e-4,
  // which is 1.2e-10 in t = c / q.
  EXPECT_NEAR(hit.t, 1e6 - std::sqrt(2e-9 - 1e-18), 1e-8);
  EXPECT_FALSE(
      kCapped.intersect({far + Vec3(0, 1 + 1e-9, 0), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
}

TEST(Cylinder, CapsAreDisksAtZeroAndHeight) {
  ShapeHit hit;
  const Ray top{Vec3(0.5, 0, 5), Vec3(0, 0, -1)};
  ASSERT_TRUE(kCapped.intersect(top, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 3.0);
  EXPECT_EQ(hit.part, Cylinder::kTopCap);
  SurfaceGeometry g = kCapped.surface(top, hit);
  EXPECT_EQ(g.point, Vec3(0.5, 0, 2));
  EXPECT_EQ(g.normal, Vec3(0, 0, 1));
  EXPECT_EQ(g.uv, Vec2(0.0, 0.5));  // (azimuth / 2pi, distance from the axis / r)
  EXPECT_EQ(g.dpdu, Vec3(0, 1, 0));

  const Ray bottom{Vec3(0, 0.5, -3), Vec3(0, 0, 2)};
  ASSERT_TRUE(kCapped.intersect(bottom, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.5);
  EXPECT_EQ(hit.part, Cylinder::kBottomCap);
  g = kCapped.surface(bottom, hit);
  EXPECT_EQ(g.normal, Vec3(0, 0, -1));
  EXPECT_DOUBLE_EQ(g.uv.x, 0.25);
  EXPECT_DOUBLE_EQ(g.uv.y, 0.5);
  shapetest::expectWellFormed(g);
}

TEST(Cylinder, CapRimBelongsToTheCap) {
  ShapeHit hit;
  ASSERT_TRUE(kCapped.intersect({Vec3(1, 0, 5), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 3.0);
  EXPECT_EQ(hit.part, Cylinder::kTopCap);
  EXPECT_FALSE(kCapped.intersect({Vec3(1 + 1e-12, 0, 5), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  // The lateral rim line z = h: the lateral surface still counts there (0 <= z <= h).
  ASSERT_TRUE(kTube.intersect({Vec3(-5, 0, 2), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 4.0);
}

TEST(Cylinder, RayStartingOnTheSurfaceDoesNotHitItself) {
  const double tMin = 1e-9 * shapetest::diagonal(kCapped);
  ShapeHit hit;
  EXPECT_FALSE(kCapped.intersect({Vec3(1, 0, 1), Vec3(1, 0, 0)}, tMin, kInfinity, hit));
  ASSERT_TRUE(kCapped.intersect({Vec3(1, 0, 1), Vec3(-1, 0, 0)}, tMin, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 2.0);
  EXPECT_FALSE(kCapped.intersect({Vec3(0.5, 0, 2), Vec3(0, 0, 1)}, tMin, kInfinity, hit));
  ASSERT_TRUE(kCapped.intersect({Vec3(0.5, 0, 2), Vec3(0, 0, -1)}, tMin, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 2.0);
  EXPECT_EQ(hit.part, Cylinder::kBottomCap);
  for (const shapetest::RandomHit& h : shapetest::randomHits(kCapped, 2000, 12)) {
    const Vec3 p = h.ray.at(h.hit.t);
    const Vec3 n = kCapped.surface(h.ray, h.hit).normal;
    ShapeHit second;
    EXPECT_FALSE(
        kCapped.intersect({p, shapetest::reflect(h.ray.direction, n)}, tMin, kInfinity, second));
    ASSERT_TRUE(kCapped.intersect({p, -n}, tMin, kInfinity, second));
    // Across the diameter (2 r) or from cap to cap (h = 2): 2 either way. 1e-12: p is off
    // the surface by rounding only, and a lateral chord's length is first order in that.
    EXPECT_NEAR(second.t, 2.0, 1e-12);
  }
}

TEST(Cylinder, TransformedInstanceGivesTheWorldSpaceT) {
  // Scaled by 2, turned +90 degrees about x (axis +z -> -y), moved to (1, 2, 3): radius 2,
  // axis from (1, 2, 3) down to (1, -2, 3), top cap in the plane y = -2.
  const Transform instance = Transform::translate(Vec3(1, 2, 3)) *
                             Transform::rotate(Vec3(1, 0, 0), 0.5 * kPi) *
                             Transform::scale(Vec3(2.0));
  // 1e-14 below: cos(pi/2) = 6e-17 and the inverse carry a few ulps of the coordinates.
  {
    const Ray world{Vec3(11, 0, 3), Vec3(-3, 0, 0)};  // reaches x = 3 after 8 units
    const Ray object = objectRay(instance, world);
    ShapeHit hit;
    ASSERT_TRUE(kCapped.intersect(object, 1e-9, kInfinity, hit));
    EXPECT_NEAR(hit.t, 8.0 / 3.0, 1e-14);
    EXPECT_EQ(hit.part, Cylinder::kLateral);
    const Vec3 n = glm::normalize(instance.normal(kCapped.surface(object, hit).normal));
    EXPECT_NEAR(glm::length(n - Vec3(1, 0, 0)), 0.0, 1e-14);
  }
  {
    const Ray world{Vec3(1.5, -10, 3.5), Vec3(0, 2, 0)};  // reaches y = -2 after 8 units
    const Ray object = objectRay(instance, world);
    ShapeHit hit;
    ASSERT_TRUE(kCapped.intersect(object, 1e-9, kInfinity, hit));
    EXPECT_NEAR(hit.t, 4.0, 1e-14);
    EXPECT_EQ(hit.part, Cylinder::kTopCap);
    const Vec3 n = glm::normalize(instance.normal(kCapped.surface(object, hit).normal));
    EXPECT_NEAR(glm::length(n - Vec3(0, -1, 0)), 0.0, 1e-14);
  }
}

TEST(Cylinder, EllipticalCylinderIsANonUniformScale) {
  // The book's x^2 + m^2 y^2 = r^2 (6.72) with r = 2 and y radius s = 1, m = r / s = 2, is the
  // circular cylinder of radius 2 under scale(1, s / r, 1). Its t must solve (6.74) and its
  // world normal (inverse transpose, §4.5) must be along <x, m^2 y, 0> (§6.2.4).
  const Cylinder circular(2.0, 3.0, false);
  const double m = 2.0;
  const Transform instance = Transform::scale(Vec3(1.0, 1.0 / m, 1.0));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0;
  for (int n = 0; n < 2000; ++n) {
    // From around the cylinder toward a point of the (box around the) elliptical solid.
    const Vec3 origin(6 * u(rng), 6 * u(rng), 1.5 + 3 * u(rng));
    const Vec3 target(2.2 * u(rng), 1.1 * u(rng), 1.5 + 1.5 * u(rng));
    const Ray world{origin, target - origin};
    const Vec3& S = world.origin;
    const Vec3& V = world.direction;
    const double a = V.x * V.x + m * m * V.y * V.y;  // (6.74)
    const double b = 2 * (S.x * V.x + m * m * S.y * V.y);
    const double c = S.x * S.x + m * m * S.y * S.y - 4.0;
    const double D = b * b - 4 * a * c;
    const Ray object = objectRay(instance, world);
    ShapeHit hit;
    const bool found = circular.intersect(object, 1e-9, kInfinity, hit);
    if (D < 0) {
      EXPECT_FALSE(found);
      continue;
    }
    // The first root ahead with 0 <= z <= 3, not only the near one.
    double expected = kInfinity;
    for (const double t : {(-b - std::sqrt(D)) / (2 * a), (-b + std::sqrt(D)) / (2 * a)}) {
      const double z = S.z + t * V.z;
      if (t > 1e-9 && z >= 0 && z <= 3) {
        expected = t;
        break;
      }
    }
    if (expected == kInfinity) continue;  // a z-range boundary case either way is fine
    ASSERT_TRUE(found);
    ++hits;
    // Relative 1e-9: the textbook roots cancel for near-tangent rays; the shape's do not.
    EXPECT_NEAR(hit.t, expected, 1e-9 * std::max(1.0, expected));
    const Vec3 p = world.at(hit.t);
    const Vec3 gradient = glm::normalize(Vec3(p.x, m * m * p.y, 0.0));
    const Vec3 n2 = glm::normalize(instance.normal(circular.surface(object, hit).normal));
    EXPECT_NEAR(glm::length(n2 - gradient), 0.0, 1e-9);
  }
  EXPECT_GT(hits, 1000);
}

TEST(Cylinder, NormalIsTheNormalizedGradientAtRandomHits) {
  // Lateral: grad(x^2 + y^2 - r^2) = <2x, 2y, 0> (§6.2.4, §6.3); caps: grad(z - h) = +z,
  // grad(-z) = -z.
  const auto hits = shapetest::randomHits(kCapped, 3000, 4);
  int perPart[3] = {0, 0, 0};
  for (const shapetest::RandomHit& h : hits) {
    const Vec3 p = h.ray.at(h.hit.t);
    Vec3 gradient(0.0, 0.0, h.hit.part == Cylinder::kTopCap ? 1.0 : -1.0);
    if (h.hit.part == Cylinder::kLateral) gradient = Vec3(2 * p.x, 2 * p.y, 0.0);
    const SurfaceGeometry g = kCapped.surface(h.ray, h.hit);
    // 1e-12: p is within rounding of the surface, so <x, y> / rho is the exact normal to ulps.
    EXPECT_NEAR(glm::length(g.normal - glm::normalize(gradient)), 0.0, 1e-12);
    EXPECT_LE(glm::length(g.point - p), 1e-14);
    if (h.hit.part == Cylinder::kLateral) {  // re-projected onto x^2 + y^2 = r^2
      EXPECT_NEAR(g.point.x * g.point.x + g.point.y * g.point.y, 1.0, 1e-15);
    }
    shapetest::expectWellFormed(g);
    ++perPart[h.hit.part];
  }
  EXPECT_GT(perPart[0], 300);
  EXPECT_GT(perPart[1], 100);
  EXPECT_GT(perPart[2], 100);
}

TEST(Cylinder, BoundsAndClosure) {
  EXPECT_EQ(kCapped.bounds().lower, Vec3(-1, -1, 0));
  EXPECT_EQ(kCapped.bounds().upper, Vec3(1, 1, 2));
  EXPECT_TRUE(kCapped.isClosed());
  EXPECT_FALSE(kTube.isClosed());
}

TEST(Cylinder, RejectsBadParameters) {
  for (const double bad : shapetest::badLengths()) {
    expectInputErrorNaming([&] { Cylinder(bad, 1.0); }, "radius");
    expectInputErrorNaming([&] { Cylinder(1.0, bad, false); }, "height");
  }
}

}  // namespace
}  // namespace crossray
