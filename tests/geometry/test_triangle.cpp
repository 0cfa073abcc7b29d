#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/shape_testing.hpp"
#include "geometry/shapes/triangle.hpp"
#include "geometry/triangle.hpp"

namespace crossray {
namespace {

using shapetest::expectInputErrorNaming;
using shapetest::objectRay;

// Legs 4 along x and 2 along y: N = (P1 - P0) x (P2 - P0) = (0, 0, 8) (6.52).
const Triangle kRight(Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 2, 0));

TEST(Triangle, HitGivesTheBookBarycentrics) {
  const Ray ray{Vec3(1, 0.5, 3), Vec3(0, 0, -1)};
  ShapeHit hit;
  ASSERT_TRUE(kRight.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 3.0);  // (6.53)
  // (6.60): Q1^2 = 16, Q2^2 = 4, Q1.Q2 = 0, R.Q1 = 4, R.Q2 = 1: w1 = 16/64, w2 = 16/64.
  EXPECT_EQ(hit.uv, Vec2(0.25, 0.25));  // Embree's (u, v) = (w1, w2)
  const SurfaceGeometry g = kRight.surface(ray, hit);
  EXPECT_EQ(g.point, Vec3(1, 0.5, 0));
  EXPECT_EQ(g.normal, Vec3(0, 0, 1));
  EXPECT_EQ(g.uv, Vec2(0.25, 0.25));
  EXPECT_EQ(g.dpdu, Vec3(1, 0, 0));
}

TEST(Triangle, ObliqueTriangleRecoversTheBarycentricsItWasBuiltFrom) {
  // A skewed triangle (Q1.Q2 != 0) and a point built as P0 + w1 Q1 + w2 Q2, approached from
  // 5 N away along -N: t = 5 and (w1, w2) come back. 1e-14: a few roundings of O(1) values.
  const Vec3 p0(1, -2, 0.5), p1(3, 1, 2), p2(-1, 2, 1);
  const Vec3 n = glm::cross(p1 - p0, p2 - p0);
  const double w1 = 0.2, w2 = 0.3;
  const Vec3 p = p0 + w1 * (p1 - p0) + w2 * (p2 - p0);
  double t = 0, b1 = 0, b2 = 0;
  ASSERT_TRUE(intersectTriangle(p0, p1, p2, {p + 5.0 * n, -n}, 1e-9, kInfinity, t, b1, b2));
  EXPECT_NEAR(t, 5.0, 1e-14);
  EXPECT_NEAR(b1, w1, 1e-14);
  EXPECT_NEAR(b2, w2, 1e-14);
  // The same from the back side (a flat shape is hit from both sides).
  ASSERT_TRUE(intersectTriangle(p0, p1, p2, {p - 2.0 * n, 0.5 * n}, 1e-9, kInfinity, t, b1, b2));
  EXPECT_NEAR(t, 4.0, 1e-14);
  EXPECT_NEAR(b1, w1, 1e-14);
  EXPECT_NEAR(b2, w2, 1e-14);
}

TEST(Triangle, BackSideHitKeepsTheWindingNormal) {
  const Ray ray{Vec3(1, 0.5, -2), Vec3(0, 0, 1)};
  ShapeHit hit;
  ASSERT_TRUE(kRight.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 2.0);
  EXPECT_EQ(kRight.surface(ray, hit).normal, Vec3(0, 0, 1));
}

TEST(Triangle, EdgesAndVerticesAreInside) {
  ShapeHit hit;
  const auto down = [](double x, double y) { return Ray{Vec3(x, y, 1), Vec3(0, 0, -1)}; };
  ASSERT_TRUE(kRight.intersect(down(2, 0), 1e-9, kInfinity, hit));  // w2 = 0
  EXPECT_EQ(hit.uv, Vec2(0.5, 0.0));
  ASSERT_TRUE(kRight.intersect(down(0, 1), 1e-9, kInfinity, hit));  // w1 = 0
  EXPECT_EQ(hit.uv, Vec2(0.0, 0.5));
  ASSERT_TRUE(kRight.intersect(down(2, 1), 1e-9, kInfinity, hit));  // w0 = 0
  EXPECT_EQ(hit.uv, Vec2(0.5, 0.5));
  ASSERT_TRUE(kRight.intersect(down(4, 0), 1e-9, kInfinity, hit));  // the vertex P1
  EXPECT_EQ(hit.uv, Vec2(1.0, 0.0));
  ASSERT_TRUE(kRight.intersect(down(0, 0), 1e-9, kInfinity, hit));  // P0
  EXPECT_EQ(hit.uv, Vec2(0.0, 0.0));
  // 1e-12 outside each edge.
  EXPECT_FALSE(kRight.intersect(down(2, -1e-12), 1e-9, kInfinity, hit));
  EXPECT_FALSE(kRight.intersect(down(-1e-12, 1), 1e-9, kInfinity, hit));
  EXPECT_FALSE(kRight.intersect(down(2, 1 + 1e-12), 1e-9, kInfinity, hit));
}

TEST(Triangle, Misses) {
  ShapeHit hit;
  EXPECT_FALSE(kRight.intersect({Vec3(3, 1.5, 1), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  // In the triangle's plane: L . V = 0 (6.53).
  EXPECT_FALSE(kRight.intersect({Vec3(-1, 0.5, 0), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_FALSE(kRight.intersect({Vec3(1, 0.5, 1), Vec3(0, 0, -1)}, 1e-9, 0.5, hit));  // tMax
}

TEST(Triangle, PlaneBehindTheOriginIsNoHit) {
  // The book's (6.53) gives t = -3 here; with no t > tMin test (it has none) this would "hit".
  ShapeHit hit;
  EXPECT_FALSE(kRight.intersect({Vec3(1, 0.5, -3), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
}

TEST(Triangle, MissLeavesTheOutputsUntouched) {
  double t = 42, w1 = 43, w2 = 44;
  EXPECT_FALSE(intersectTriangle(Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 2, 0),
                                 {Vec3(3, 1.5, 1), Vec3(0, 0, -1)}, 1e-9, kInfinity, t, w1, w2));
  EXPECT_EQ(t, 42);
  EXPECT_EQ(w1, 43);
  EXPECT_EQ(w2, 44);
}

TEST(Triangle, ZeroAreaTriangleNeverHits) {
  // The free function is also the mesh oracle, which may meet degenerate triangles: L . V = 0
  // for collinear vertices, and no NaN may pass the inside test.
  double t = 0, w1 = 0, w2 = 0;
  const Ray ray{Vec3(1, 1, 1), Vec3(-0.3, -0.2, -1)};
  EXPECT_FALSE(intersectTriangle(Vec3(0.0), Vec3(1.0), Vec3(2.0), ray, 0.0, kInfinity, t, w1, w2));
  EXPECT_FALSE(intersectTriangle(Vec3(0.0), Vec3(0.0), Vec3(0.0), ray, 0.0, kInfinity, t, w1, w2));
}

TEST(Triangle, RayStartingOnTheSurfaceDoesNotHitItself) {
  const double tMin = 1e-9 * shapetest::diagonal(kRight);
  ShapeHit hit;
  EXPECT_FALSE(kRight.intersect({Vec3(1, 0.5, 0), Vec3(0, 0, 1)}, tMin, kInfinity, hit));
  EXPECT_FALSE(kRight.intersect({Vec3(1, 0.5, 0), Vec3(0.2, 0, -1)}, tMin, kInfinity, hit));
  const Triangle tilted(Vec3(1, -2, 0.5), Vec3(3, 1, 2), Vec3(-1, 2, 1));
  for (const shapetest::RandomHit& h : shapetest::randomHits(tilted, 2000, 16)) {
    const Vec3 p = h.ray.at(h.hit.t);  // off the plane by rounding
    ShapeHit second;
    EXPECT_FALSE(tilted.intersect({p, h.ray.direction}, tMin, kInfinity, second));
    EXPECT_FALSE(tilted.intersect({p, shapetest::reflect(h.ray.direction, tilted.normal())}, tMin,
                                  kInfinity, second));
  }
}

TEST(Triangle, TransformedInstanceGivesTheWorldSpaceT) {
  // The triangle is the one primitive the book intersects in world space (§6.2), so the two
  // must agree: object-space instance vs the world-space vertices M P_i.
  const Transform instance = Transform::translate(Vec3(-1, 4, 2)) *
                             Transform::rotate(Vec3(1, 2, 3), 0.7) *
                             Transform::scale(Vec3(2.0, 0.5, 3.0));
  const Vec3 p0(1, -2, 0.5), p1(3, 1, 2), p2(-1, 2, 1);
  const Triangle object(p0, p1, p2);
  const Vec3 q0 = instance.point(p0), q1 = instance.point(p1), q2 = instance.point(p2);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int hits = 0;
  for (int n = 0; n < 500; ++n) {
    // Through a random point of the world triangle from a random place 20 units around.
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3 target = q0 + a * (q1 - q0) + b * (q2 - q0);
    const Vec3 origin(20 * u(rng) - 10, 20 * u(rng) - 10, 20 * u(rng) - 10);
    const Ray world{origin, target - origin};
    double t = 0, w1 = 0, w2 = 0;
    ShapeHit hit;
    const bool inWorld = intersectTriangle(q0, q1, q2, world, 1e-9, kInfinity, t, w1, w2);
    const bool inObject = object.intersect(objectRay(instance, world), 1e-9, kInfinity, hit);
    ASSERT_EQ(inWorld, inObject);
    if (!inWorld) continue;
    ++hits;
    // Barycentrics are affine invariants and t is not renormalized (6.51): same numbers up to
    // the rounding of transforming the ray (1e-12 for O(10) coordinates).
    EXPECT_NEAR(hit.t, t, 1e-12);
    EXPECT_NEAR(hit.uv.x, w1, 1e-12);
    EXPECT_NEAR(hit.uv.y, w2, 1e-12);
    EXPECT_NEAR(t, 1.0, 1e-12);  // the ray was aimed at the world point with t = 1
  }
  EXPECT_EQ(hits, 500);  // every ray was aimed at an interior point
}

TEST(Triangle, NormalIsTheGradientOfThePlaneAtRandomHits) {
  // f = N . (P - P0) with N from (6.52): grad f = N.
  const Vec3 p0(1, -2, 0.5), p1(3, 1, 2), p2(-1, 2, 1);
  const Triangle tilted(p0, p1, p2);
  const Vec3 n = glm::normalize(glm::cross(p1 - p0, p2 - p0));
  const auto hits = shapetest::randomHits(tilted, 3000, 10);
  ASSERT_GT(hits.size(), 300u);
  for (const shapetest::RandomHit& h : hits) {
    const SurfaceGeometry g = tilted.surface(h.ray, h.hit);
    EXPECT_NEAR(glm::length(g.normal - n), 0.0, 1e-15);
    // (6.61) reproduces the ray's point: 1e-13 for coordinates of size 10 (randomHits origins).
    EXPECT_NEAR(glm::length(g.point - h.ray.at(h.hit.t)), 0.0, 1e-13);
    EXPECT_NEAR(glm::dot(g.point - p0, n), 0.0, 1e-14);
    shapetest::expectWellFormed(g);
  }
}

TEST(Triangle, TessellationIsTheTriangleWoundLikeItsNormal) {
  const TriangleMesh mesh = kRight.tessellate(4);
  ASSERT_EQ(mesh.triangleCount(), 1u);
  const auto& tri = mesh.triangles[0];
  const Vec3 geometric = glm::cross(mesh.positions[tri[1]] - mesh.positions[tri[0]],
                                    mesh.positions[tri[2]] - mesh.positions[tri[0]]);
  EXPECT_GT(glm::dot(geometric, kRight.normal()), 0.0);
}

TEST(Triangle, RejectsNonFiniteVertices) {
  const double bad[] = {std::nan(""), kInfinity, -kInfinity};
  for (const double b : bad) {
    expectInputErrorNaming([&] { Triangle(Vec3(b, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)); }, "p0");
    expectInputErrorNaming([&] { Triangle(Vec3(0, 0, 0), Vec3(1, b, 0), Vec3(0, 1, 0)); }, "p1");
    expectInputErrorNaming([&] { Triangle(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, b)); }, "p2");
  }
}

TEST(Triangle, RejectsZeroAreaRelativeToItsEdges) {
  EXPECT_THROW(Triangle(Vec3(0.0), Vec3(1.0), Vec3(2.0)), InputError);          // collinear
  EXPECT_THROW(Triangle(Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(0.0)), InputError);  // coincident
  EXPECT_THROW(Triangle(Vec3(5.0), Vec3(5.0), Vec3(5.0)), InputError);
  // A needle 1 long and 1e-7 wide (|N| / longest^2 = 1e-7 < 1e-6): rejected; at any scale,
  // because the test is relative to the edges.
  for (const double scale : {1e-6, 1.0, 1e6}) {
    EXPECT_THROW(Triangle(Vec3(0.0), scale * Vec3(1, 0, 0), scale * Vec3(0.5, 1e-7, 0)), InputError)
        << scale;
    // 1e-5 wide passes, and so does a tiny but well-shaped triangle.
    EXPECT_NO_THROW(Triangle(Vec3(0.0), scale * Vec3(1, 0, 0), scale * Vec3(0.5, 1e-5, 0)));
    EXPECT_NO_THROW(Triangle(Vec3(0.0), scale * Vec3(1e-9, 0, 0), scale * Vec3(0, 1e-9, 0)));
  }
}

}  // namespace
}  // namespace crossray
