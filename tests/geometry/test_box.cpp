#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "geometry/shape_testing.hpp"
#include "geometry/shapes/box.hpp"

namespace crossray {
namespace {

using shapetest::expectInputErrorNaming;
using shapetest::objectRay;

// Box sizes with no two equal, so a swapped axis shows. All hand-computed t below are exact
// in binary (small integers and halves), hence DOUBLE_EQ.
const Box kBox(2.0, 3.0, 4.0);

TEST(Box, HitFromOutsideEntersThroughTheFacingPlane) {
  const Ray ray{Vec3(-1, 1, 1), Vec3(1, 0, 0)};
  ShapeHit hit;
  ASSERT_TRUE(kBox.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.0);  // (6.63): (0 - Sx) / Vx
  EXPECT_EQ(hit.part, 0);        // x = 0
  const SurfaceGeometry g = kBox.surface(ray, hit);
  EXPECT_EQ(g.point, Vec3(0, 1, 1));
  EXPECT_EQ(g.normal, Vec3(-1, 0, 0));
  EXPECT_DOUBLE_EQ(g.uv.x, 1.0 / 3.0);  // x faces: (y / ry, z / rz)
  EXPECT_DOUBLE_EQ(g.uv.y, 0.25);
  EXPECT_EQ(g.dpdu, Vec3(0, 1, 0));
}

TEST(Box, EachFaceFromOutsideAlongItsNormal) {
  const Vec3 size(2, 3, 4);
  for (int face = 0; face < 6; ++face) {
    const int a = face / 2;
    const bool upper = face % 2 == 1;
    Vec3 normal(0.0);
    normal[a] = upper ? 1.0 : -1.0;
    // From 5 units outside the face's centre, straight at it.
    const Vec3 faceCentre = 0.5 * size + 0.5 * size[a] * normal;
    const Ray ray{faceCentre + 5.0 * normal, -normal};
    ShapeHit hit;
    ASSERT_TRUE(kBox.intersect(ray, 1e-9, kInfinity, hit)) << "face " << face;
    EXPECT_DOUBLE_EQ(hit.t, 5.0) << "face " << face;
    EXPECT_EQ(hit.part, face);
    const SurfaceGeometry g = kBox.surface(ray, hit);
    EXPECT_EQ(g.normal, normal) << "face " << face;
    EXPECT_DOUBLE_EQ(g.uv.x, 0.5) << "face " << face;
    EXPECT_DOUBLE_EQ(g.uv.y, 0.5) << "face " << face;
    Vec3 tangent(0.0);
    tangent[(a + 1) % 3] = 1.0;
    EXPECT_EQ(g.dpdu, tangent) << "face " << face;
  }
}

TEST(Box, FirstPassingPlaneIsTheHitNotTheNearestPlane) {
  // Both x = 0 and y = 0 face the ray; the plane y = 0 is nearer (t = 0.5) but its point
  // (-0.5, 0, 1) is off the face, so the hit is x = 0 at t = 1, point (0, 1, 1).
  const Ray ray{Vec3(-1, -1, 1), Vec3(1, 2, 0)};
  ShapeHit hit;
  ASSERT_TRUE(kBox.intersect(ray, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.0);
  EXPECT_EQ(hit.part, 0);
}

TEST(Box, DirectionLengthScalesT) {
  ShapeHit hit;
  ASSERT_TRUE(kBox.intersect({Vec3(1, 1, 10), Vec3(0, 0, -4)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.5);  // 6 units at 4 per unit t
  EXPECT_EQ(hit.part, 5);
}

TEST(Box, Misses) {
  ShapeHit hit;
  EXPECT_FALSE(kBox.intersect({Vec3(-1, 3.5, 1), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));  // beside
  EXPECT_FALSE(kBox.intersect({Vec3(-1, 1, 1), Vec3(-1, 0, 0)}, 1e-9, kInfinity, hit));   // away
  EXPECT_FALSE(kBox.intersect({Vec3(-1, 1, 1), Vec3(1, 0, 0)}, 1e-9, 0.5, hit));  // beyond tMax
  EXPECT_FALSE(kBox.intersect({Vec3(1, 1, 1), Vec3(0, 0, 0)}, 1e-9, kInfinity, hit));  // V = 0
}

TEST(Box, ZeroDirectionComponentSkipsThatPairOfPlanes) {
  ShapeHit hit;
  // Vx = 0 with the origin's x outside the slab: no plane can be hit.
  EXPECT_FALSE(kBox.intersect({Vec3(-1, -1, 1), Vec3(0, 1, 1)}, 1e-9, kInfinity, hit));
  // Vx = Vy = 0 inside both slabs: only the z planes, here z = 0 at t = 2.
  ASSERT_TRUE(kBox.intersect({Vec3(1, 1, -2), Vec3(0, 0, 1)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 2.0);
  EXPECT_EQ(hit.part, 4);
}

TEST(Box, EdgesAndCornersBelongToTheBox) {
  ShapeHit hit;
  // Through the edge x = 0, y = 0 (6.64 is inclusive).
  ASSERT_TRUE(kBox.intersect({Vec3(-1, 0, 2), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.0);
  // Into the corner at the origin.
  ASSERT_TRUE(kBox.intersect({Vec3(-1, -1, -1), Vec3(1, 1, 1)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.0);
  // 1e-12 beside the edge: a miss.
  EXPECT_FALSE(kBox.intersect({Vec3(-1, -1e-12, 2), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
}

TEST(Box, RayInTheTopFacePlaneGrazesIt) {
  // In the plane z = rz: the z planes are skipped, the entry is the edge of the face x = 0.
  ShapeHit hit;
  ASSERT_TRUE(kBox.intersect({Vec3(-1, 1, 4), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.0);
  EXPECT_EQ(hit.part, 0);
  EXPECT_FALSE(kBox.intersect({Vec3(-1, 1, 4 + 1e-12), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
}

TEST(Box, RayFromInsideHitsTheExitPlane) {
  ShapeHit hit;
  ASSERT_TRUE(kBox.intersect({Vec3(1, 1, 1), Vec3(0, 0, 1)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 3.0);
  EXPECT_EQ(hit.part, 5);
  const Ray back{Vec3(1.5, 1, 1), Vec3(-1, 0, 0)};
  ASSERT_TRUE(kBox.intersect(back, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.5);
  EXPECT_EQ(hit.part, 0);
  EXPECT_EQ(kBox.surface(back, hit).normal, Vec3(-1, 0, 0));  // outward, even seen from inside
  // Diagonal from the centre: the exit is x = rx at t = 1 (y = 2.5, z = 2.5 are inside).
  ASSERT_TRUE(kBox.intersect({Vec3(1, 1.5, 2), Vec3(1, 1, 0.5)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.0);
  EXPECT_EQ(hit.part, 1);
}

TEST(Box, InsideOriginFindsTheExitWhenItsBackwardEntryIsAnEdge) {
  // Lines through an edge: about 1 in 300 of these has both entering-plane points fail (6.64)
  // by one rounding, so no entry is found although the origin is inside. The exit must still
  // be found; the expected t is the slab method's min over the exit planes.
  const Vec3 size(2, 3, 4);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 3000; ++n) {
    const Vec3 S(0.1 + 1.8 * u(rng), 0.1 + 2.8 * u(rng), 0.1 + 3.8 * u(rng));
    const Vec3 edgePoint(0.0, 0.0, 4.0 * u(rng));  // on the edge x = 0, y = 0
    const Ray ray{S, (0.3 + u(rng)) * (S - edgePoint)};
    double exit = kInfinity;
    for (int a = 0; a < 3; ++a) {
      if (ray.direction[a] > 0) exit = std::min(exit, (size[a] - S[a]) / ray.direction[a]);
      if (ray.direction[a] < 0) exit = std::min(exit, -S[a] / ray.direction[a]);
    }
    ShapeHit hit;
    ASSERT_TRUE(kBox.intersect(ray, 1e-9, kInfinity, hit)) << n;
    EXPECT_DOUBLE_EQ(hit.t, exit) << n;
  }
}

TEST(Box, RayStartingOnTheSurfaceDoesNotHitItself) {
  const double tMin = 1e-9 * shapetest::diagonal(kBox);
  ShapeHit hit;
  // Leaving through the face it starts on: nothing else to hit.
  EXPECT_FALSE(kBox.intersect({Vec3(2, 1, 1), Vec3(1, 0, 0)}, tMin, kInfinity, hit));
  // Entering (a refracted ray): the opposite face.
  ASSERT_TRUE(kBox.intersect({Vec3(2, 1, 1), Vec3(-1, 0, 0)}, tMin, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 2.0);
  EXPECT_EQ(hit.part, 0);
  // Secondary rays from unprojected hit points (off the face by rounding, either side).
  for (const shapetest::RandomHit& h : shapetest::randomHits(kBox, 2000, 11)) {
    const Vec3 p = h.ray.at(h.hit.t);
    const Vec3 n = kBox.surface(h.ray, h.hit).normal;
    ShapeHit second;
    const Ray reflected{p, shapetest::reflect(h.ray.direction, n)};
    EXPECT_FALSE(kBox.intersect(reflected, tMin, kInfinity, second));
    ASSERT_TRUE(kBox.intersect({p, -n}, tMin, kInfinity, second));
    // Straight through to the opposite face: exactly the box's size along that axis, up to
    // the rounding of p (a few ulp of 4).
    EXPECT_NEAR(second.t, Vec3(2, 3, 4)[h.hit.part / 2], 1e-14);
    EXPECT_EQ(second.part, h.hit.part ^ 1);
  }
}

TEST(Box, TransformedInstanceGivesTheWorldSpaceT) {
  // Unit box scaled by 2, turned 90 degrees about z ((x, y) -> (-y, x)) and moved by +10 x:
  // in the world it is [8, 10] x [0, 2] x [0, 2]. A world ray from (20, 1, 1) with the
  // non-unit direction (-4, 0, 0) reaches x = 10 after 10 units, t = 2.5.
  const Box unit(1.0, 1.0, 1.0);
  const Transform instance = Transform::translate(Vec3(10, 0, 0)) *
                             Transform::rotate(Vec3(0, 0, 1), 0.5 * kPi) *
                             Transform::scale(Vec3(2.0));
  const Ray world{Vec3(20, 1, 1), Vec3(-4, 0, 0)};
  const Ray object = objectRay(instance, world);
  ShapeHit hit;
  ASSERT_TRUE(unit.intersect(object, 1e-9, kInfinity, hit));
  // 1e-14: cos(pi/2) is 6e-17, not 0, so the inverse transform perturbs the ray by ulps.
  EXPECT_NEAR(hit.t, 2.5, 1e-14);
  EXPECT_EQ(hit.part, 2);  // object y = 0, whose normal -y turns into world +x
  const Vec3 n = glm::normalize(instance.normal(unit.surface(object, hit).normal));
  EXPECT_NEAR(n.x, 1.0, 1e-15);
  EXPECT_NEAR(glm::length(instance.point(unit.surface(object, hit).point) - world.at(2.5)), 0.0,
              1e-14);
}

TEST(Box, NormalIsTheNormalizedGradientAtRandomHits) {
  // Implicit box (§6.3 pattern): f = max_a |2 p_a - r_a| / r_a - 1; on a face of axis a its
  // gradient is sgn(2 p_a - r_a) (2 / r_a) e_a. The face is the term that attains the max.
  const Vec3 r(2, 3, 4);
  const auto hits = shapetest::randomHits(kBox, 2000, 3);
  ASSERT_GT(hits.size(), 500u);
  for (const shapetest::RandomHit& h : hits) {
    const Vec3 p = h.ray.at(h.hit.t);
    const Vec3 term = glm::abs(2.0 * p - r) / r;
    const int a = (term.x >= term.y && term.x >= term.z) ? 0 : (term.y >= term.z ? 1 : 2);
    Vec3 gradient(0.0);
    gradient[a] = (2.0 * p[a] - r[a] > 0 ? 2.0 : -2.0) / r[a];
    const SurfaceGeometry g = kBox.surface(h.ray, h.hit);
    EXPECT_EQ(g.normal, glm::normalize(gradient));  // axis-aligned: exact
    shapetest::expectWellFormed(g);
    EXPECT_LE(glm::length(g.point - p), 1e-14);  // re-projection moves it by rounding only
  }
}

TEST(Box, BoundsAndClosure) {
  EXPECT_EQ(kBox.bounds().lower, Vec3(0.0));
  EXPECT_EQ(kBox.bounds().upper, Vec3(2, 3, 4));
  EXPECT_TRUE(kBox.isClosed());
  EXPECT_EQ(kBox.tessellate(1).triangleCount(), 12u);
  EXPECT_EQ(kBox.tessellate(16).triangleCount(), 12u);  // flat: the level does not matter
}

TEST(Box, RejectsBadSizes) {
  for (const double bad : shapetest::badLengths()) {
    expectInputErrorNaming([&] { Box(bad, 1, 1); }, "rx");
    expectInputErrorNaming([&] { Box(1, bad, 1); }, "ry");
    expectInputErrorNaming([&] { Box(1, 1, bad); }, "rz");
  }
}

}  // namespace
}  // namespace crossray
