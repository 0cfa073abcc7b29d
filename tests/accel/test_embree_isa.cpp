// Embree's ISA selection (accel/embree_isa.hpp): the setting that lets one machine run as
// another CPU would, validated before it reaches Embree.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "accel/accel_test_support.hpp"
#include "accel/embree_accelerator.hpp"
#include "accel/embree_isa.hpp"
#include "geometry/shapes/sphere.hpp"
#include "math/errors.hpp"

namespace crossray {
namespace {

std::string errorOf(const std::string& config) {
  try {
    checkedEmbreeIsaConfig(config, "CROSSRAY_EMBREE_CONFIG");
  } catch (const InputError& e) { return e.what(); }
  return "";
}

TEST(EmbreeIsa, EveryX86CpuRunsSse2) {
  const std::vector<std::string> isas = supportedEmbreeIsas();
  ASSERT_FALSE(isas.empty());
  EXPECT_EQ(isas.front(), "sse2");
  EXPECT_EQ(checkedEmbreeIsaConfig("isa=sse2", "x"), "isa=sse2");
  EXPECT_EQ(effectiveEmbreeIsa("isa=sse2"), "sse2");
  // Embree's own choice is the best this CPU runs; a cap picks the best at or below it.
  EXPECT_EQ(effectiveEmbreeIsa(""), isas.back());
  EXPECT_EQ(effectiveEmbreeIsa("max_isa=sse2"), "sse2");
  EXPECT_EQ(effectiveEmbreeIsa("max_isa=avx512"), isas.back());
}

TEST(EmbreeIsa, BadSettingsNameTheVariableAndTheValue) {
  EXPECT_EQ(errorOf(""), "");
  EXPECT_NE(errorOf("threads=1").find("CROSSRAY_EMBREE_CONFIG is 'threads=1': expected isa=NAME"),
            std::string::npos);
  EXPECT_NE(errorOf("isa=avx3")
                .find("unknown instruction set 'avx3' (one of sse2, sse4.2, avx, avx2, avx512)"),
            std::string::npos);
  EXPECT_NE(errorOf("isa").find("expected isa=NAME or max_isa=NAME"), std::string::npos);
  const std::vector<std::string> isas = supportedEmbreeIsas();
  if (std::find(isas.begin(), isas.end(), "avx512") == isas.end()) {
    EXPECT_NE(errorOf("isa=avx512").find("this CPU cannot run Embree's avx512 kernels"),
              std::string::npos);
  }
}

// Under every ISA this CPU runs, Embree's kernels find the triangle a ray aims at, at the
// distance double precision gives to within float rounding: the kernels may differ in the last
// bits (docs/references.md, "Machine dependence"), never in the triangle.
TEST(EmbreeIsa, EverySupportedIsaHitsTheSameTriangles) {
  const TriangleMesh mesh = Sphere(1.0).tessellate(8);
  SceneGeometry geometry;
  geometry.meshes = {std::make_shared<const TriangleMesh>(mesh)};
  geometry.meshInstances = {{0, Transform(), 1, 0}};
  for (const std::string& isa : supportedEmbreeIsas()) {
    EmbreeOptions options;
    options.isaConfig = checkedEmbreeIsaConfig("isa=" + isa, "test");
    const EmbreeAccelerator embree(geometry, options);
    for (std::uint32_t k = 0; k < mesh.triangles.size(); ++k) {
      const auto p = testing::worldTriangle(geometry, 0, k);
      const Vec3 centroid = (p[0] + p[1] + p[2]) / 3.0;
      const Vec3 normal = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
      const Ray ray{centroid + 3.0 * normal, -normal};
      SceneHit hit;
      ASSERT_TRUE(embree.intersect(ray, 0.0, kInfinity, hit)) << isa << " triangle " << k;
      EXPECT_EQ(hit.triangleIndex, k) << isa;
      EXPECT_NEAR(hit.t, 3.0, 1e-5) << isa;  // float rounding of vertices and ray (|P| ~ 4)
    }
  }
}

// Rays Embree cannot hold (a coordinate beyond +-1.844e18 in float) would reach its ray.valid()
// assertion (Debian builds Embree with assertions on); they hit nothing instead.
TEST(EmbreeIsa, RaysBeyondEmbreesRangeHitNothing) {
  SceneGeometry geometry;
  geometry.meshes = {std::make_shared<const TriangleMesh>(Sphere(1.0).tessellate(4))};
  geometry.meshInstances = {{0, Transform(), 1, 0}};
  const EmbreeAccelerator embree(geometry);
  SceneHit hit;
  EXPECT_FALSE(embree.intersect(Ray(Vec3(0, 0, 1e20), Vec3(0, 0, -1)), 0.0, kInfinity, hit));
  EXPECT_FALSE(embree.intersect(Ray(Vec3(0, 0, 5), Vec3(0, 0, -1e22)), 0.0, kInfinity, hit));
  EXPECT_FALSE(embree.occluded(Ray(Vec3(0, 0, 5), Vec3(0, 0, -1e22)), 0.0, kInfinity));
  EXPECT_TRUE(
      embree.intersect(Ray(Vec3(0, 0, 5), Vec3(0, 0, -1)), 0.0, kInfinity, hit));  // control
}

}  // namespace
}  // namespace crossray
