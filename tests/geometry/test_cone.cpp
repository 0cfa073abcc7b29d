#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry/shape_testing.hpp"
#include "geometry/shapes/cone.hpp"

namespace crossray {
namespace {

using shapetest::expectInputErrorNaming;
using shapetest::objectRay;

// r = 1, h = 2, so k = r / h = 0.5 and the implicit function is
// f = x^2 + y^2 - (1 - z/2)^2. The rays below make Ex. 6.7's coefficients exact binary numbers.
const Cone kCone(1.0, 2.0);
const Cone kOpenCone(1.0, 2.0, false);
const double kNormalScale = 1.0 / std::sqrt(1.25);  // 1 / sqrt(1 + k^2)

TEST(Cone, HitsTheLateralSurfaceFromOutside) {
  // At z = 1 the radius is 0.5: x = -0.5, 4.5 units on.
  const Ray ray{Vec3(-5, 0, 1), Vec3(1, 0, 0)};
  ShapeHit hit;
  ASSERT_TRUE(kCone.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 4.5);
  EXPECT_EQ(hit.part, Cone::kLateral);
  const SurfaceGeometry g = kCone.surface(ray, hit);
  // grad f = 2 <x, y, k (r - k z)> = <-1, 0, 0.5> at (-0.5, 0, 1).
  EXPECT_NEAR(glm::length(g.normal - kNormalScale * Vec3(-1, 0, 0.5)), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(g.uv.x, 0.5);  // azimuth pi
  EXPECT_DOUBLE_EQ(g.uv.y, 0.5);  // z / h
  shapetest::expectWellFormed(g);
}

TEST(Cone, FarRootWhenNearRootIsOnTheUpperNappe) {
  // x = 0.1 meets |1 - z/2| = 0.1 at z = 2.2 (above the apex: the double cone's other half)
  // and z = 1.8: t^2 - 6 t + 8.96 = 0, t = 3 -+ 0.2. 1e-14: 0.1 is inexact.
  const Ray ray{Vec3(0.1, 0, 5), Vec3(0, 0, -1)};
  ShapeHit hit;
  ASSERT_TRUE(kCone.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, 3.2, 1e-14);
  EXPECT_EQ(hit.part, Cone::kLateral);
  // Horizontally through the upper nappe only (z = 3): both roots fail z <= h.
  EXPECT_FALSE(kCone.intersect({Vec3(-5, 0, 3), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
}

TEST(Cone, RayParallelToAGeneratorHasOneRoot) {
  // V = (1, 0, -2) has Vx^2 - k^2 Vz^2 = 0: Ex. 6.7's is linear, -t + 1.75 = 0.
  ShapeHit hit;
  ASSERT_TRUE(kCone.intersect({Vec3(-2, 0, 5), Vec3(1, 0, -2)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.75);
  EXPECT_EQ(hit.part, Cone::kLateral);
}

TEST(Cone, ApexHitHasPlusZNormalAndNoNaN) {
  // Down the axis: Ex. 6.7's becomes -0.25 t^2 + 1.5 t - 2.25 = 0, the double root t = 3 at the
  // apex, where grad f = 0.
  const Ray ray{Vec3(0, 0, 5), Vec3(0, 0, -1)};
  ShapeHit hit;
  ASSERT_TRUE(kCone.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 3.0);
  const SurfaceGeometry g = kCone.surface(ray, hit);
  EXPECT_EQ(g.normal, Vec3(0, 0, 1));
  EXPECT_EQ(g.point, Vec3(0, 0, 2));
  EXPECT_EQ(g.dpdu, Vec3(0, 1, 0));
  shapetest::expectWellFormed(g);
}

TEST(Cone, Misses) {
  ShapeHit hit;
  EXPECT_FALSE(kCone.intersect({Vec3(-5, 1.5, 0.5), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_FALSE(kCone.intersect({Vec3(-5, 0, -1), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));  // below
  EXPECT_FALSE(kCone.intersect({Vec3(-5, 0, 1), Vec3(-1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_FALSE(kCone.intersect({Vec3(-5, 0, 1), Vec3(1, 0, 0)}, 1e-9, 4.4, hit));  // tMax
  EXPECT_FALSE(kCone.intersect({Vec3(0, 0, 1), Vec3(0, 0, 0)}, 1e-9, kInfinity, hit));
}

TEST(Cone, TangentRayTouchesOnceAndAGrazingOneMisses) {
  // At z = 1 the radius is 0.5: y = 0.5 touches at x = 0, Ex. 6.7's = (t - 5)^2 exactly.
  ShapeHit hit;
  ASSERT_TRUE(kCone.intersect({Vec3(-5, 0.5, 1), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 5.0);
  EXPECT_FALSE(kCone.intersect({Vec3(-5, 0.5 + 1e-12, 1), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
}

TEST(Cone, BaseCapIsTheDiskAtZeroAndAnOpenConeHasNone) {
  const Ray up{Vec3(0.5, 0, -3), Vec3(0, 0, 1)};
  ShapeHit hit;
  ASSERT_TRUE(kCone.intersect(up, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 3.0);
  EXPECT_EQ(hit.part, Cone::kBaseCap);
  SurfaceGeometry g = kCone.surface(up, hit);
  EXPECT_EQ(g.point, Vec3(0.5, 0, 0));
  EXPECT_EQ(g.normal, Vec3(0, 0, -1));
  EXPECT_EQ(g.uv, Vec2(0.0, 0.5));
  // Without the cap the ray goes on inside and leaves where the radius is 0.5, at z = 1.
  ASSERT_TRUE(kOpenCone.intersect(up, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 4.0);
  EXPECT_EQ(hit.part, Cone::kLateral);
  g = kOpenCone.surface(up, hit);
  EXPECT_NEAR(glm::length(g.normal - kNormalScale * Vec3(1, 0, 0.5)), 0.0, 1e-15);
  // The base rim: horizontal at z = 0 meets the lateral surface at radius 1 (z range inclusive).
  ASSERT_TRUE(kCone.intersect({Vec3(-5, 0, 0), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 4.0);
  // Beside the base, straight up: a miss (x^2 + y^2 <= r^2 fails on the cap).
  EXPECT_FALSE(kCone.intersect({Vec3(1 + 1e-12, 0, -3), Vec3(0, 0, 1)}, 1e-9, kInfinity, hit));
}

TEST(Cone, RayFromInsideHitsTheLateralSurfaceOrTheCap) {
  ShapeHit hit;
  ASSERT_TRUE(kCone.intersect({Vec3(0, 0, 0.5), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 0.75);  // radius at z = 0.5
  ASSERT_TRUE(kCone.intersect({Vec3(0, 0, 0.5), Vec3(0, 0, -2)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 0.25);
  EXPECT_EQ(hit.part, Cone::kBaseCap);
}

TEST(Cone, RayStartingOnTheSurfaceDoesNotHitItself) {
  const double tMin = 1e-9 * shapetest::diagonal(kCone);
  ShapeHit hit;
  const Vec3 p(0.5, 0, 1);  // on the lateral surface
  const Vec3 n = kNormalScale * Vec3(1, 0, 0.5);
  EXPECT_FALSE(kCone.intersect({p, n}, tMin, kInfinity, hit));
  // Inward along -(1, 0, 0.5): (0.5 - s, 0, 1 - s/2) reaches the far side of the cone,
  // x = -(1 - z/2) = -(0.5 + s/4), at s = 4/3 (z = 1/3, before the base plane at s = 2).
  ASSERT_TRUE(kCone.intersect({p, -Vec3(1, 0, 0.5)}, tMin, kInfinity, hit));
  EXPECT_NEAR(hit.t, 4.0 / 3.0, 1e-15);
  EXPECT_EQ(hit.part, Cone::kLateral);
  EXPECT_FALSE(kCone.intersect({Vec3(0.5, 0, 0), Vec3(0, 0, -1)}, tMin, kInfinity, hit));
  for (const shapetest::RandomHit& h : shapetest::randomHits(kCone, 2000, 13)) {
    const Vec3 q = h.ray.at(h.hit.t);
    const Vec3 normal = kCone.surface(h.ray, h.hit).normal;
    ShapeHit second;
    EXPECT_FALSE(
        kCone.intersect({q, shapetest::reflect(h.ray.direction, normal)}, tMin, kInfinity, second));
    // Inward: some other point of the cone, not the start again (1e-6: random hits are not
    // that close to the rim, where the next hit could legitimately be near).
    ASSERT_TRUE(kCone.intersect({q, -normal}, tMin, kInfinity, second));
    EXPECT_GT(second.t, 1e-6);
  }
}

TEST(Cone, TransformedInstanceGivesTheWorldSpaceT) {
  // Scaled by 3, turned +90 degrees about y (axis +z -> +x), moved to (1, 0, -2): base radius
  // 3 at x = 1, apex at x = 7, so at x = 4 the radius is 1.5. The world ray (4, 10, -2) with
  // direction (0, -2, 0) reaches y = 1.5 after 8.5 units: t = 4.25.
  const Transform instance = Transform::translate(Vec3(1, 0, -2)) *
                             Transform::rotate(Vec3(0, 1, 0), 0.5 * kPi) *
                             Transform::scale(Vec3(3.0));
  const Ray world{Vec3(4, 10, -2), Vec3(0, -2, 0)};
  const Ray object = objectRay(instance, world);
  ShapeHit hit;
  ASSERT_TRUE(kCone.intersect(object, 1e-9, kInfinity, hit));
  EXPECT_NEAR(hit.t, 4.25, 1e-14);  // cos(pi/2) = 6e-17 and the inverse: a few ulps
  // World normal: the generator's <cos, sin, k> turned: <k, 1, 0> / sqrt(1 + k^2) at world +y.
  const Vec3 n = glm::normalize(instance.normal(kCone.surface(object, hit).normal));
  EXPECT_NEAR(glm::length(n - kNormalScale * Vec3(0.5, 1, 0)), 0.0, 1e-14);
}

TEST(Cone, NormalIsTheNormalizedGradientAtRandomHits) {
  // grad(x^2 + y^2 - (r/h)^2 (h - z)^2) = <2x, 2y, 2 (r/h)^2 (h - z)> (Ex. 6.7, §6.3); cap -z.
  const double k = 0.5;
  const auto hits = shapetest::randomHits(kCone, 3000, 6);
  int perPart[2] = {0, 0};
  for (const shapetest::RandomHit& h : hits) {
    const Vec3 p = h.ray.at(h.hit.t);
    Vec3 gradient(0.0, 0.0, -1.0);
    if (h.hit.part == Cone::kLateral) gradient = Vec3(2 * p.x, 2 * p.y, 2 * k * k * (2.0 - p.z));
    const SurfaceGeometry g = kCone.surface(h.ray, h.hit);
    // 1e-10: the test's gradient at the unprojected p loses accuracy as 1/rho near the apex
    // (its z part is r - k z, a difference); the shape's normal does not.
    EXPECT_NEAR(glm::length(g.normal - glm::normalize(gradient)), 0.0, 1e-10);
    // Re-projection moves p by its distance from the surface. Ex. 6.7's c is a difference of
    // terms of order |S|^2, so f(p) is off by about eps |S|^2 and p by that over |grad f|,
    // which shrinks toward the apex (2 rho sqrt(1 + k^2)). 8 eps |S|^2 / |grad f| bounds it.
    const double eps = std::numeric_limits<double>::epsilon();
    const double origin2 = glm::dot(h.ray.origin, h.ray.origin);
    const double slack =
        h.hit.part == Cone::kLateral ? 8 * eps * origin2 / glm::length(gradient) : 1e-14;
    EXPECT_LE(glm::length(g.point - p), slack);
    if (h.hit.part == Cone::kLateral) {  // re-projected onto f = 0
      const double f = g.point.x * g.point.x + g.point.y * g.point.y -
                       k * k * (2.0 - g.point.z) * (2.0 - g.point.z);
      EXPECT_NEAR(f, 0.0, 1e-15);
    }
    shapetest::expectWellFormed(g);
    ++perPart[h.hit.part];
  }
  EXPECT_GT(perPart[0], 300);
  EXPECT_GT(perPart[1], 100);
}

TEST(Cone, BoundsAndClosure) {
  EXPECT_EQ(kCone.bounds().lower, Vec3(-1, -1, 0));
  EXPECT_EQ(kCone.bounds().upper, Vec3(1, 1, 2));
  EXPECT_TRUE(kCone.isClosed());
  EXPECT_FALSE(kOpenCone.isClosed());
}

TEST(Cone, RejectsBadParameters) {
  for (const double bad : shapetest::badLengths()) {
    expectInputErrorNaming([&] { Cone(bad, 1.0); }, "radius");
    expectInputErrorNaming([&] { Cone(1.0, bad, false); }, "height");
  }
}

}  // namespace
}  // namespace crossray
