#include <gtest/gtest.h>

#include <cmath>

#include "geometry/shapes/sphere.hpp"
#include "math/errors.hpp"

namespace crossray {
namespace {

TEST(Sphere, HitFromOutsideGivesNearRoot) {
  Sphere sphere(2.0);
  ShapeHit hit;
  ASSERT_TRUE(sphere.intersect({Vec3(0, 0, 10), Vec3(0, 0, -1)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 8.0);
  const SurfaceGeometry g = sphere.surface({Vec3(0, 0, 10), Vec3(0, 0, -1)}, hit);
  EXPECT_DOUBLE_EQ(g.normal.z, 1.0);
}

TEST(Sphere, RayFromInsideGivesFarRoot) {
  Sphere sphere(2.0);
  ShapeHit hit;
  ASSERT_TRUE(sphere.intersect({Vec3(0.5, 0, 0), Vec3(1, 0, 0)}, 1e-9, kInfinity, hit));
  EXPECT_DOUBLE_EQ(hit.t, 1.5);
}

TEST(Sphere, RejectsNonPositiveRadius) {
  EXPECT_THROW(Sphere(0.0), InputError);
  EXPECT_THROW(Sphere(-1.0), InputError);
  EXPECT_THROW(Sphere(std::nan("")), InputError);
}

}  // namespace
}  // namespace crossray
