// An ellipsoid is a Sphere under a non-uniform scale (6.70): its t must be the book's
// ellipsoid quadratic (6.70-6.71), computed here independently, and its world normal, the
// sphere's by the inverse transpose (§4.5), must point along the gradient <x, m^2 y, n^2 z>.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "geometry/shape_testing.hpp"
#include "geometry/shapes/sphere.hpp"

namespace crossray {
namespace {

using shapetest::objectRay;

// Sphere radius 1.5 scaled by (2, 1, 0.5): semi-axes 3, 1.5, 0.75. In the book's form
// x^2 + m^2 y^2 + n^2 z^2 = R^2: R = 3 (the x semi-axis), m = 3 / 1.5 = 2, n = 3 / 0.75 = 4.
const Sphere kSphere(1.5);
const Transform kScale = Transform::scale(Vec3(2.0, 1.0, 0.5));
constexpr double kR = 3.0, kM = 2.0, kN = 4.0;

struct Quadratic {
  double a, b, c;
  double discriminant() const { return b * b - 4 * a * c; }
};

Quadratic ellipsoid(const Ray& ray) {  // (6.71)
  const Vec3& S = ray.origin;
  const Vec3& V = ray.direction;
  return {V.x * V.x + kM * kM * V.y * V.y + kN * kN * V.z * V.z,
          2 * (S.x * V.x + kM * kM * S.y * V.y + kN * kN * S.z * V.z),
          S.x * S.x + kM * kM * S.y * S.y + kN * kN * S.z * S.z - kR * kR};
}

// First-order rounding error of (6.69) at this ray: D = b^2 - 4ac is off by a few eps of its
// terms, which the root divides by 4 a sqrt(D); near-tangent rays make that large.
double rootTolerance(const Quadratic& q, double t) {
  const double eps = std::numeric_limits<double>::epsilon();
  const double dError = 8 * eps * (q.b * q.b + 4 * std::abs(q.a * q.c));
  return 1e-13 * std::max(1.0, std::abs(t)) + dError / (4 * q.a * std::sqrt(q.discriminant()));
}

TEST(Ellipsoid, AxisRaysStopAtTheSemiAxes) {
  const struct {
    Vec3 origin, direction;
    double t;
    Vec3 normal;
  } cases[] = {
      {Vec3(10, 0, 0), Vec3(-1, 0, 0), 7.0, Vec3(1, 0, 0)},    // x semi-axis 3
      {Vec3(0, -10, 0), Vec3(0, 2, 0), 4.25, Vec3(0, -1, 0)},  // y semi-axis 1.5, |V| = 2
      {Vec3(0, 0, 10), Vec3(0, 0, -1), 9.25, Vec3(0, 0, 1)},   // z semi-axis 0.75
  };
  for (const auto& c : cases) {
    const Ray world{c.origin, c.direction};
    const Ray object = objectRay(kScale, world);
    ShapeHit hit;
    ASSERT_TRUE(kSphere.intersect(object, 1e-9, kInfinity, hit));
    EXPECT_DOUBLE_EQ(hit.t, c.t);  // powers of two scales: every step is exact or nearly
    EXPECT_EQ(glm::normalize(kScale.normal(kSphere.surface(object, hit).normal)), c.normal);
  }
}

TEST(Ellipsoid, ScaledSphereSolvesTheBookEllipsoidQuadratic) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int n = 0; n < 5000; ++n) {
    // From a box around the ellipsoid toward a point of the box around it (grown 20%).
    const Vec3 origin(8 * u(rng), 8 * u(rng), 8 * u(rng));
    const Vec3 target(3.6 * u(rng), 1.8 * u(rng), 0.9 * u(rng));
    const Ray world{origin, 0.7 * (target - origin)};
    const Quadratic q = ellipsoid(world);
    ShapeHit hit;
    const bool found = kSphere.intersect(objectRay(kScale, world), 1e-9, kInfinity, hit);
    if (q.discriminant() < 0) {  // §6.1.1: the discriminant alone decides
      EXPECT_FALSE(found);
      ++misses;
      continue;
    }
    const double sqrtD = std::sqrt(q.discriminant());
    double expected = (-q.b - sqrtD) / (2 * q.a);                 // (6.69)
    if (expected <= 1e-9) expected = (-q.b + sqrtD) / (2 * q.a);  // origin inside
    if (expected <= 1e-9) {
      EXPECT_FALSE(found);
      continue;
    }
    ASSERT_TRUE(found) << "D = " << q.discriminant();
    ++hits;
    EXPECT_NEAR(hit.t, expected, rootTolerance(q, expected));
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 500);
}

TEST(Ellipsoid, RayFromInsideGivesTheFarRoot) {
  const Ray world{Vec3(0.5, 0.2, 0.1), Vec3(0.3, -1, 0.4)};
  const Quadratic q = ellipsoid(world);
  ShapeHit hit;
  ASSERT_TRUE(kSphere.intersect(objectRay(kScale, world), 1e-9, kInfinity, hit));
  const double expected = (-q.b + std::sqrt(q.discriminant())) / (2 * q.a);
  EXPECT_NEAR(hit.t, expected, rootTolerance(q, expected));
}

TEST(Ellipsoid, WorldNormalIsAlongTheGradient) {
  // (6.70): grad (x^2 + m^2 y^2 + n^2 z^2) is along <x, m^2 y, n^2 z> (6.88 pattern).
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0;
  for (int n = 0; n < 3000; ++n) {
    const Vec3 origin(8 * u(rng), 8 * u(rng), 8 * u(rng));
    const Vec3 target(3 * u(rng), 1.5 * u(rng), 0.75 * u(rng));
    const Ray world{origin, target - origin};
    const Ray object = objectRay(kScale, world);
    ShapeHit hit;
    if (!kSphere.intersect(object, 1e-9, kInfinity, hit)) continue;
    ++hits;
    const Vec3 p = world.at(hit.t);
    const Vec3 expected = glm::normalize(Vec3(p.x, kM * kM * p.y, kN * kN * p.z));
    const Vec3 normal = glm::normalize(kScale.normal(kSphere.surface(object, hit).normal));
    // 1e-12: p is within rounding of the surface; the gradient direction moves by that over
    // the smallest curvature radius (0.75^2 / 3 = 0.19), ~1e-15.
    EXPECT_NEAR(glm::length(normal - expected), 0.0, 1e-12);
  }
  EXPECT_GT(hits, 500);
}

}  // namespace
}  // namespace crossray
