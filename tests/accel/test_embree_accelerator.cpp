#include <gtest/gtest.h>

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "accel/accel_test_support.hpp"
#include "accel/brute_force_accelerator.hpp"
#include "accel/embree_accelerator.hpp"
#include "geometry/shapes/sphere.hpp"
#include "math/errors.hpp"

namespace crossray {
namespace {

using namespace crossray::testing;

std::shared_ptr<const TriangleMesh> share(TriangleMesh mesh) {
  return std::make_shared<const TriangleMesh>(std::move(mesh));
}

// Collects warnings instead of printing them.
struct WarningLog {
  std::vector<std::string> messages;
  EmbreeOptions options() {
    EmbreeOptions o;
    o.warn = [this](const std::string& m) { messages.push_back(m); };
    return o;
  }
};

TEST(EmbreeAccelerator, EmptySceneHitsNothing) {
  const EmbreeAccelerator embree(SceneGeometry{});
  SceneHit hit;
  EXPECT_FALSE(embree.intersect({Vec3(0.0), Vec3(0, 0, 1)}, 0.0, kInfinity, hit));
  EXPECT_FALSE(embree.occluded({Vec3(0.0), Vec3(0, 0, 1)}, 0.0, kInfinity));
}

TEST(EmbreeAccelerator, SphereHitHasTheExactDoublePrecisionT) {
  // Ellipsoid: radius 2 scaled by 3 along z, centred at z = 5. From z = -10 with V = (0,0,2)
  // the surface z = -1 is reached at t = 9 / 2 = 4.5; the callback works in double, so the
  // float ray Embree carries must not show in t.
  SceneGeometry geometry;
  geometry.shapes.push_back({std::make_shared<Sphere>(2.0),
                             Transform::translate({0, 0, 5}) * Transform::scale({1, 1, 3}), 42, 3});
  const EmbreeAccelerator embree(geometry);
  SceneHit hit;
  const Ray ray{Vec3(1e-9, 0, -10), Vec3(0, 0, 2)};  // 1e-9 is lost when stored in float
  ASSERT_TRUE(embree.intersect(ray, 0.0, kInfinity, hit));
  SceneHit reference;
  ASSERT_TRUE(BruteForceAccelerator(geometry).intersect(ray, 0.0, kInfinity, reference));
  EXPECT_EQ(hit.t, reference.t);
  EXPECT_NEAR(hit.t, 4.5, 1e-15);
  EXPECT_EQ(hit.kind, HitKind::Shape);
  EXPECT_EQ(hit.instanceIndex, 0u);
  // tMin past the near side: the far side z = 11 at t = 10.5.
  ASSERT_TRUE(embree.intersect(ray, 5.0, kInfinity, hit));
  EXPECT_NEAR(hit.t, 10.5, 1e-14);
  EXPECT_FALSE(embree.intersect(ray, 0.0, 4.5 - 1e-12, hit));
  EXPECT_FALSE(embree.occluded(ray, 0.0, 4.5 - 1e-12));
  EXPECT_TRUE(embree.occluded(ray, 0.0, 4.5 + 1e-12));
}

TEST(EmbreeAccelerator, MeshInstanceMatchesTheMeshTransformedByHand) {
  std::mt19937_64 rng(7);
  const TriangleMesh mesh = Sphere(1.0).tessellate(8);
  const Transform placement = randomPlacement(rng, 1.0);
  TriangleMesh transformed = mesh;
  for (Vec3& p : transformed.positions) p = placement.point(p);

  SceneGeometry instanced;  // placed twice so it must go through an Embree instance
  instanced.meshes = {share(mesh)};
  instanced.meshInstances = {{0, placement, 1, 0},
                             {0, Transform::translate({50, 0, 0}) * placement, 2, 0}};
  SceneGeometry byHand;  // identity: straight into the top-level scene
  byHand.meshes = {share(transformed)};
  byHand.meshInstances = {{0, Transform(), 1, 0}};
  const EmbreeAccelerator a(instanced);
  const EmbreeAccelerator b(byHand);
  EXPECT_EQ(a.stats().instancedMeshes, 1u);
  EXPECT_EQ(b.stats().instancedMeshes, 0u);
  const double magnitude = sceneMagnitude(byHand);

  // Rays from outside at each triangle's centroid, from the side its normal faces: on a convex
  // mesh that triangle is the first hit, far from any edge, so both must report it.
  for (std::uint32_t k = 0; k < transformed.triangles.size(); ++k) {
    const auto p = worldTriangle(byHand, 0, k);
    const Vec3 centroid = (p[0] + p[1] + p[2]) / 3.0;
    const Vec3 normal = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
    const Vec3 origin = centroid + 4.0 * normal + 0.5 * unitVector(rng);
    const Ray ray{origin, (centroid - origin) * 0.7};
    SceneHit ha, hb;
    ASSERT_TRUE(a.intersect(ray, 0.0, kInfinity, ha)) << "triangle " << k;
    ASSERT_TRUE(b.intersect(ray, 0.0, kInfinity, hb)) << "triangle " << k;
    EXPECT_EQ(ha.instanceIndex, 0u);
    EXPECT_EQ(ha.triangleIndex, k);
    EXPECT_EQ(hb.triangleIndex, k);
    // Exact answer: the centroid is reached at t = 1 / 0.7.
    const double tolerance = floatTTolerance(ray, ha.t, magnitude, cosineToNormal(p, ray));
    EXPECT_NEAR(ha.t, hb.t, 2.0 * tolerance) << "triangle " << k;
    EXPECT_NEAR(ha.t, 1.0 / 0.7, tolerance) << "triangle " << k;
    // Barycentrics of the centroid are (1/3, 1/3) in either placement.
    EXPECT_NEAR(ha.barycentric.x, 1.0 / 3.0, 1e-4);
    EXPECT_NEAR(ha.barycentric.y, 1.0 / 3.0, 1e-4);
    EXPECT_NEAR(hb.barycentric.x, 1.0 / 3.0, 1e-4);
    EXPECT_NEAR(hb.barycentric.y, 1.0 / 3.0, 1e-4);
  }
}

// Two good triangles (indices 1 and 3) around two that Embree would silently ignore.
TriangleMesh meshWithBadVertices() {
  TriangleMesh mesh;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  mesh.positions = {{0, 0, 0},    {1, 0, 0}, {0, 1, 0},   // 0-2: good
                    {nan, 0, 0},                          // 3: NaN
                    {2e18, 0, 0},                         // 4: beyond 1.844e18
                    {3, 0, 0},    {4, 0, 0}, {3, 1, 0}};  // 5-7: good
  mesh.triangles = {{3, 1, 2}, {0, 1, 2}, {0, 4, 2}, {5, 6, 7}};
  return mesh;
}

// A ray through an edge two triangles share hits one of them: the triangle test must be
// watertight. Rays from a point on the axis of a tessellated sphere lie in the planes of its
// meridian edges; in the plane x = y (the meridian at 45 degrees, whose vertices have x == y
// in float) Embree's default test rejected a ray on both sides of such an edge, e.g.
// (0.171875, 0.171875, -e) from z = 5, and it hit the far side of the sphere instead.
TEST(EmbreeAccelerator, RaysThroughASharedEdgeDoNotSlipBetweenItsTriangles) {
  SceneGeometry geometry;
  geometry.meshes = {share(Sphere(1.0).tessellate(16))};
  geometry.meshInstances = {{0, Transform(), 1, 0}};
  const EmbreeAccelerator embree(geometry);
  const double e = 1.0 / std::tan(kPi / 12.0);  // a 30-degree field of view (5.27)
  // The 34 pixel centres of a 64-pixel image's diagonal inside the silhouette (radius 24.4
  // pixels; the outermost is 1.0 pixel inside it, the facets sag by 0.03).
  for (int k = -17; k < 17; ++k) {
    const double d = (k + 0.5) / 32.0;
    const Ray ray{Vec3(0, 0, 5), Vec3(d, d, -e)};
    // The near side: before the point of the ray closest to the centre.
    const double middle =
        -glm::dot(ray.origin, ray.direction) / glm::dot(ray.direction, ray.direction);
    SceneHit hit;
    ASSERT_TRUE(embree.intersect(ray, 0.0, kInfinity, hit)) << "d = " << d;
    EXPECT_LT(hit.t, middle) << "d = " << d;
  }
}

TEST(EmbreeAccelerator, CountsAndReportsUnrepresentableTriangles) {
  for (const int placements : {1, 2}) {  // straight into the top-level scene, and instanced
    SCOPED_TRACE(placements);
    SceneGeometry geometry;
    geometry.meshes = {share(meshWithBadVertices())};
    geometry.meshNames = {"broken.obj"};
    for (int i = 0; i < placements; ++i) {
      geometry.meshInstances.push_back({0, Transform::translate({0, 0, -10.0 * i}), 5, 0});
    }
    WarningLog log;
    const EmbreeAccelerator embree(geometry, log.options());
    EXPECT_EQ(embree.stats().droppedTriangles, 2u);
    EXPECT_EQ(embree.stats().meshTriangles, 2u);
    ASSERT_EQ(log.messages.size(), 1u);
    EXPECT_NE(log.messages[0].find("mesh 0 'broken.obj'"), std::string::npos) << log.messages[0];
    EXPECT_NE(log.messages[0].find("dropped 2 of 4"), std::string::npos) << log.messages[0];
    EXPECT_NE(log.messages[0].find("first: triangle 0"), std::string::npos) << log.messages[0];

    // The kept triangles still map back to their own indices.
    SceneHit hit;
    ASSERT_TRUE(embree.intersect({Vec3(0.2, 0.2, 1), Vec3(0, 0, -1)}, 0.0, kInfinity, hit));
    EXPECT_EQ(hit.triangleIndex, 1u);
    ASSERT_TRUE(embree.intersect({Vec3(3.2, 0.2, 1), Vec3(0, 0, -1)}, 0.0, kInfinity, hit));
    EXPECT_EQ(hit.triangleIndex, 3u);
    EXPECT_NEAR(hit.t, 1.0, 1e-6);
    EXPECT_NEAR(hit.barycentric.x, 0.2, 1e-6);
    EXPECT_NEAR(hit.barycentric.y, 0.2, 1e-6);
  }
}

TEST(EmbreeAccelerator, DropsAndReportsInstancesBeyondTheCoordinateLimit) {
  SceneGeometry geometry;
  geometry.shapes.push_back({std::make_shared<Sphere>(1e19), Transform(), 9, 0});
  geometry.shapes.push_back({std::make_shared<Sphere>(1.0), Transform(), 10, 0});
  TriangleMesh triangle;
  triangle.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  triangle.triangles = {{0, 1, 2}};
  geometry.meshes = {share(triangle)};
  geometry.meshNames = {"far"};
  geometry.meshInstances = {{0, Transform::translate({0, 0, 3e18}), 11, 0},
                            {0, Transform::translate({0, 0, -5}), 12, 0}};
  WarningLog log;
  const EmbreeAccelerator embree(geometry, log.options());
  EXPECT_EQ(embree.stats().shapeInstances, 1u);
  EXPECT_EQ(embree.stats().droppedShapeInstances, 1u);
  EXPECT_EQ(embree.stats().meshInstances, 2u);
  EXPECT_EQ(embree.stats().droppedMeshInstances, 1u);
  ASSERT_EQ(log.messages.size(), 2u);
  EXPECT_NE(log.messages[0].find("sphere, object id 9"), std::string::npos) << log.messages[0];
  EXPECT_NE(log.messages[1].find("object id 11) of mesh 0 'far'"), std::string::npos)
      << log.messages[1];
  // What was kept still works: the unit sphere at t ~ 9 and, past it, the triangle at z = -5.
  SceneHit hit;
  ASSERT_TRUE(embree.intersect({Vec3(0.1, 0.1, 10), Vec3(0, 0, -1)}, 0.0, kInfinity, hit));
  EXPECT_EQ(hit.kind, HitKind::Shape);
  EXPECT_EQ(hit.instanceIndex, 1u);
  ASSERT_TRUE(embree.intersect({Vec3(0.1, 0.1, 10), Vec3(0, 0, -1)}, 12.0, kInfinity, hit));
  EXPECT_EQ(hit.kind, HitKind::Mesh);
  EXPECT_EQ(hit.instanceIndex, 1u);
  EXPECT_NEAR(hit.t, 15.0, 1e-5);
}

TEST(EmbreeAccelerator, EmbreeErrorsBecomeRenderErrors) {
  // A memory bound of 1 KiB makes Embree fail the build from inside (the error callback).
  SceneGeometry geometry;
  geometry.meshes = {share(Sphere(1.0).tessellate(16))};
  geometry.meshInstances = {{0, Transform(), 0, 0}};
  EmbreeOptions options;
  options.memoryLimitBytes = 1024;
  try {
    const EmbreeAccelerator embree(geometry, options);
    FAIL() << "expected a RenderError";
  } catch (const RenderError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("RTC_ERROR_OUT_OF_MEMORY"), std::string::npos) << message;
    EXPECT_NE(message.find("memory monitor"), std::string::npos) << message;
  }
  // A device Embree refuses to create.
  EmbreeOptions badConfig;
  badConfig.deviceConfig = "threads=many";
  EXPECT_THROW(EmbreeAccelerator(SceneGeometry{}, badConfig), RenderError);
  // A generous bound changes nothing.
  options.memoryLimitBytes = std::size_t{1} << 32;
  const EmbreeAccelerator embree(geometry, options);
  SceneHit hit;
  EXPECT_TRUE(embree.intersect({Vec3(0, 0, 5), Vec3(0, 0, -1)}, 0.0, kInfinity, hit));
}

TEST(EmbreeAccelerator, RejectsInvalidSceneDescriptions) {
  SceneGeometry nullShape;
  nullShape.shapes.push_back({nullptr, Transform(), 3, 0});
  EXPECT_THROW(EmbreeAccelerator{nullShape}, InputError);

  SceneGeometry missingMesh;
  missingMesh.meshInstances.push_back({2, Transform(), 0, 0});
  EXPECT_THROW(EmbreeAccelerator{missingMesh}, InputError);

  TriangleMesh badIndex;
  badIndex.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  badIndex.triangles = {{0, 1, 3}};
  SceneGeometry outOfRange;
  outOfRange.meshes = {share(badIndex)};
  outOfRange.meshInstances = {{0, Transform(), 0, 0}};
  try {
    EmbreeAccelerator embree(outOfRange);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("triangle 0 uses vertex 3"), std::string::npos)
        << error.what();
  }
}

TEST(EmbreeAccelerator, ConcurrentQueriesMatchSerialOnes) {
  std::mt19937_64 rng(11);
  SceneGeometry geometry;
  for (std::uint32_t i = 0; i < 4; ++i) {
    geometry.shapes.push_back({std::make_shared<Sphere>(1.0), randomPlacement(rng), i, 0});
  }
  geometry.meshes = {share(Sphere(1.0).tessellate(6))};
  geometry.meshInstances = {{0, randomPlacement(rng), 10, 0}, {0, randomPlacement(rng), 11, 0}};
  const EmbreeAccelerator embree(geometry);
  const std::vector<Bounds3> targets = instanceBounds(geometry);
  std::vector<QueryRay> rays(20000);
  for (QueryRay& q : rays) q = randomQueryRay(rng, targets);

  std::vector<SceneHit> serial(rays.size()), parallel(rays.size());
  std::vector<char> serialHit(rays.size()), parallelHit(rays.size()), parallelOccluded(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    serialHit[i] = embree.intersect(rays[i].ray, rays[i].tMin, rays[i].tMax, serial[i]);
  }
  tbb::parallel_for(std::size_t{0}, rays.size(), [&](std::size_t i) {
    parallelHit[i] = embree.intersect(rays[i].ray, rays[i].tMin, rays[i].tMax, parallel[i]);
    parallelOccluded[i] = embree.occluded(rays[i].ray, rays[i].tMin, rays[i].tMax);
  });
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ASSERT_EQ(serialHit[i], parallelHit[i]) << i;
    ASSERT_EQ(parallelOccluded[i], parallelHit[i]) << i;
    if (serialHit[i]) {
      ASSERT_EQ(serial[i].t, parallel[i].t) << i;  // deterministic: bit-identical
      ASSERT_EQ(serial[i].kind, parallel[i].kind) << i;
      ASSERT_EQ(serial[i].instanceIndex, parallel[i].instanceIndex) << i;
    }
  }
}

}  // namespace
}  // namespace crossray
