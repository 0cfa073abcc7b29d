#include "accel/brute_force_accelerator.hpp"

#include <utility>

namespace crossray {
namespace {

// Ray-triangle intersection of the book's F42 (6.52-6.60) in double precision, with the same
// signature as intersectTriangle in geometry/triangle.hpp, which this oracle should call
// instead once that header exists. Writes t and the barycentrics (w1, w2) on a hit.
bool intersectTriangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Ray& ray,
                       double tMin, double tMax, double& t, double& w1, double& w2) {
  const Vec3 q1 = p1 - p0;  // (6.56)
  const Vec3 q2 = p2 - p0;
  const Vec3 normal = glm::cross(q1, q2);  // (6.52)
  const double normalDotV = glm::dot(normal, ray.direction);
  if (normalDotV == 0.0) return false;  // L.V = 0: parallel to the plane
  // (6.53) with L = <N, -N.P0>: t = -(L.S)/(L.V) = N.(P0 - S) / N.V
  const double tPlane = glm::dot(normal, p0 - ray.origin) / normalDotV;
  if (!(tPlane > tMin) || !(tPlane < tMax)) return false;
  const Vec3 r = ray.at(tPlane) - p0;
  const double q1q1 = glm::dot(q1, q1);
  const double q2q2 = glm::dot(q2, q2);
  const double q1q2 = glm::dot(q1, q2);
  const double determinant = q1q1 * q2q2 - q1q2 * q1q2;
  if (!(determinant > 0.0)) return false;  // degenerate triangle
  const double rq1 = glm::dot(r, q1);
  const double rq2 = glm::dot(r, q2);
  const double b1 = (q2q2 * rq1 - q1q2 * rq2) / determinant;  // (6.60)
  const double b2 = (q1q1 * rq2 - q1q2 * rq1) / determinant;
  // Written so that NaN fails: inside iff w1 >= 0, w2 >= 0, w1 + w2 <= 1.
  if (!(b1 >= 0.0) || !(b2 >= 0.0) || !(b1 + b2 <= 1.0)) return false;
  t = tPlane;
  w1 = b1;
  w2 = b2;
  return true;
}

}  // namespace

BruteForceAccelerator::BruteForceAccelerator(SceneGeometry geometry)
    : geometry_(std::move(geometry)) {
  validateSceneGeometry(geometry_);
}

bool BruteForceAccelerator::intersect(const Ray& worldRay, double tMin, double tMax,
                                      SceneHit& hit) const {
  double nearest = tMax;  // shrinks as hits are found: only nearer hits are accepted
  bool found = false;
  for (std::size_t i = 0; i < geometry_.shapes.size(); ++i) {
    const ShapeInstance& instance = geometry_.shapes[i];
    ShapeHit shapeHit;
    if (instance.shape->intersect(toObjectSpace(instance.objectToWorld, worldRay), tMin, nearest,
                                  shapeHit)) {
      nearest = shapeHit.t;
      found = true;
      hit = SceneHit{};
      hit.t = shapeHit.t;
      hit.kind = HitKind::Shape;
      hit.instanceIndex = static_cast<std::uint32_t>(i);
      hit.shapeHit = shapeHit;
    }
  }
  for (std::size_t i = 0; i < geometry_.meshInstances.size(); ++i) {
    const MeshInstance& instance = geometry_.meshInstances[i];
    const TriangleMesh& mesh = *geometry_.meshes[instance.meshIndex];
    const Ray objectRay = toObjectSpace(instance.objectToWorld, worldRay);
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
      const auto& [i0, i1, i2] = mesh.triangles[k];
      double t = 0.0, w1 = 0.0, w2 = 0.0;
      if (intersectTriangle(mesh.positions[i0], mesh.positions[i1], mesh.positions[i2], objectRay,
                            tMin, nearest, t, w1, w2)) {
        nearest = t;
        found = true;
        hit = SceneHit{};
        hit.t = t;
        hit.kind = HitKind::Mesh;
        hit.instanceIndex = static_cast<std::uint32_t>(i);
        hit.triangleIndex = static_cast<std::uint32_t>(k);
        hit.barycentric = Vec2(w1, w2);
      }
    }
  }
  return found;
}

bool BruteForceAccelerator::occluded(const Ray& worldRay, double tMin, double tMax) const {
  for (const ShapeInstance& instance : geometry_.shapes) {
    if (instance.shape->occluded(toObjectSpace(instance.objectToWorld, worldRay), tMin, tMax)) {
      return true;
    }
  }
  for (const MeshInstance& instance : geometry_.meshInstances) {
    const TriangleMesh& mesh = *geometry_.meshes[instance.meshIndex];
    const Ray objectRay = toObjectSpace(instance.objectToWorld, worldRay);
    for (const auto& [i0, i1, i2] : mesh.triangles) {
      double t = 0.0, w1 = 0.0, w2 = 0.0;
      if (intersectTriangle(mesh.positions[i0], mesh.positions[i1], mesh.positions[i2], objectRay,
                            tMin, tMax, t, w1, w2)) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace crossray
