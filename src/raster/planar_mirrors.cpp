#include "raster/planar_mirrors.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/gtc/matrix_access.hpp>

#include "geometry/bounds.hpp"
#include "geometry/mesh.hpp"
#include "geometry/shape.hpp"

namespace crossray {

namespace {

// Coplanarity and parallel normals within this fraction of the object's size (the rounding
// of its transform, well below anything a pixel shows).
constexpr double kFlatTolerance = 1e-9;

double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

}  // namespace

std::optional<Vec4> flatSurfacePlane(const ObjectDesc& object) {
  // One rule for analytic shapes and meshes: the shape's coarsest tessellation carries its
  // analytic normals, so a curved shape fails the normal test even where its facets are flat.
  const TriangleMesh own = object.shape ? object.shape->tessellate(1) : TriangleMesh{};
  const TriangleMesh& mesh = object.shape ? own : *object.mesh;
  if (mesh.triangles.empty()) return std::nullopt;
  const Mat4& m = object.objectToWorld.matrix();
  std::vector<Vec3> points;
  points.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions) points.push_back(Vec3(m * Vec4(p, 1.0)));
  // The plane of the largest triangle.
  Vec3 normal(0.0);
  Vec3 origin(0.0);
  for (const auto& t : mesh.triangles) {
    const Vec3 n = glm::cross(points[t[1]] - points[t[0]], points[t[2]] - points[t[0]]);
    if (glm::dot(n, n) > glm::dot(normal, normal)) {
      normal = n;
      origin = points[t[0]];
    }
  }
  if (!(glm::dot(normal, normal) > 0.0)) return std::nullopt;
  const Vec3 N = glm::normalize(normal);
  Bounds3 bounds;
  for (const Vec3& p : points) bounds.extend(p);
  const double size = glm::length(bounds.upper - bounds.lower);
  for (const Vec3& p : points) {
    if (std::abs(glm::dot(N, p - origin)) > kFlatTolerance * size) return std::nullopt;
  }
  const Mat3 normalMatrix = glm::transpose(Mat3(object.objectToWorld.inverse()));  // (4.5)
  for (const Vec3& n : mesh.normals) {
    const Vec3 world = normalMatrix * n;
    const double length = glm::length(world);
    if (!(length > 0.0) || glm::length(glm::cross(world / length, N)) > kFlatTolerance) {
      return std::nullopt;
    }
  }
  return Vec4(N, -glm::dot(N, origin));
}

std::optional<Vec4> planarMirrorPlane(const SceneDesc& scene, const ObjectDesc& object) {
  const MaterialDesc& material = scene.materials[object.material];
  if (material.mirror == Color(0.0) || material.normalMap || material.heightMap)
    return std::nullopt;
  return flatSurfacePlane(object);
}

bool mirrorsAllPlanar(const SceneDesc& scene) {
  if (std::any_of(scene.materials.begin(), scene.materials.end(),
                  [](const MaterialDesc& m) { return m.transmission != Color(0.0); })) {
    return false;
  }
  bool any = false;
  for (const ObjectDesc& object : scene.objects) {
    if (scene.materials[object.material].mirror == Color(0.0)) continue;
    if (!planarMirrorPlane(scene, object)) return false;
    any = true;
  }
  return any;
}

Mat4 reflectionMatrix(const Vec4& plane) {
  const Vec3 N(plane);
  Mat4 r(1.0);  // columns: the images of the axes, then of the origin
  for (int c = 0; c < 3; ++c) {
    for (int row = 0; row < 3; ++row) r[c][row] -= 2.0 * N[row] * N[c];
  }
  for (int row = 0; row < 3; ++row) r[3][row] = -2.0 * plane.w * N[row];
  return r;
}

std::optional<Mat4> obliqueProjection(const Mat4& projection, const Vec4& clipPlane) {
  const Mat4 inverse = glm::inverse(projection);
  const Vec4 clipSpacePlane = glm::transpose(inverse) * clipPlane;  // planes by (M^-1)^T
  const Vec4 Q = inverse * Vec4(sign(clipSpacePlane.x), sign(clipSpacePlane.y), 1.0, 1.0);
  const Vec4 row4 = glm::row(projection, 3);
  const double CQ = glm::dot(clipPlane, Q);
  if (!(CQ > 0.0)) return std::nullopt;
  const double u = 2.0 * glm::dot(row4, Q) / CQ;  // (5.66)
  Mat4 oblique = projection;
  return glm::row(oblique, 2, u * clipPlane - row4);  // (5.67)
}

std::optional<MirrorView> mirrorView(const Camera& camera, const Vec4& plane) {
  const bool orthographic = camera.desc().projection == Projection::Orthographic;
  // The side of the plane the camera sees: its eye's, or for parallel projection the side
  // the camera's back vector points into.
  const double side = orthographic ? glm::dot(Vec3(plane), camera.back())
                                   : glm::dot(plane, Vec4(camera.desc().eye, 1.0));
  if (side == 0.0) return std::nullopt;  // the mirror is seen edge-on
  const Mat4 reflection = reflectionMatrix(plane);
  const Mat4 view = camera.viewMatrix() * reflection;
  // The reflection moves the camera's side of the mirror to the far side: the kept
  // half-space of the reflected points is the plane's far side, with the eye clipped (C_w < 0).
  const Vec4 keep = (side > 0.0 ? -1.0 : 1.0) * plane;
  const Vec4 clipPlane = glm::transpose(glm::inverse(camera.viewMatrix())) * keep;
  const Mat4 projection = camera.projectionMatrix();
  MirrorView v;
  v.inverseViewProjection = glm::inverse(projection * view);
  v.eye = Vec3(reflection * Vec4(camera.desc().eye, 1.0));
  v.back = Vec3(reflection * Vec4(camera.back(), 0.0));
  const std::optional<Mat4> oblique = obliqueProjection(projection, clipPlane);
  v.objectsInView = bool(oblique);
  v.viewProjection = (oblique ? *oblique : projection) * view;
  return v;
}

}  // namespace crossray
