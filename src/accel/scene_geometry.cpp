#include "accel/scene_geometry.hpp"

#include <cmath>
#include <string>

#include "geometry/tangents.hpp"
#include "math/errors.hpp"

namespace crossray {

std::string SceneGeometry::describeMesh(std::size_t meshIndex) const {
  std::string text = "mesh " + std::to_string(meshIndex);
  if (meshIndex < meshNames.size() && !meshNames[meshIndex].empty()) {
    text += " '" + meshNames[meshIndex] + "'";
  }
  return text;
}

void validateSceneGeometry(const SceneGeometry& geometry) {
  for (std::size_t i = 0; i < geometry.shapes.size(); ++i) {
    if (!geometry.shapes[i].shape) {
      throw InputError("shape instance " + std::to_string(i) + " (object id " +
                       std::to_string(geometry.shapes[i].objectId) + ") has no shape");
    }
  }
  if (!geometry.meshNames.empty() && geometry.meshNames.size() != geometry.meshes.size()) {
    throw InputError("scene has " + std::to_string(geometry.meshNames.size()) + " mesh names for " +
                     std::to_string(geometry.meshes.size()) + " meshes");
  }
  for (std::size_t m = 0; m < geometry.meshes.size(); ++m) {
    const TriangleMesh* mesh = geometry.meshes[m].get();
    if (!mesh) throw InputError(geometry.describeMesh(m) + " is null");
    const std::size_t vertices = mesh->positions.size();
    if (!mesh->normals.empty() && mesh->normals.size() != vertices) {
      throw InputError(geometry.describeMesh(m) + " has " + std::to_string(mesh->normals.size()) +
                       " normals for " + std::to_string(vertices) + " vertices");
    }
    if (!mesh->uvs.empty() && mesh->uvs.size() != vertices) {
      throw InputError(geometry.describeMesh(m) + " has " + std::to_string(mesh->uvs.size()) +
                       " uvs for " + std::to_string(vertices) + " vertices");
    }
    if (!mesh->tangents.empty() && mesh->tangents.size() != vertices) {
      throw InputError(geometry.describeMesh(m) + " has " + std::to_string(mesh->tangents.size()) +
                       " tangents for " + std::to_string(vertices) + " vertices");
    }
    if (!mesh->tangentSigns.empty() && mesh->tangentSigns.size() != vertices) {
      throw InputError(geometry.describeMesh(m) + " has " +
                       std::to_string(mesh->tangentSigns.size()) + " tangent signs for " +
                       std::to_string(vertices) + " vertices");
    }
    for (std::size_t k = 0; k < mesh->triangles.size(); ++k) {
      for (std::uint32_t index : mesh->triangles[k]) {
        if (index >= vertices) {
          throw InputError(geometry.describeMesh(m) + ": triangle " + std::to_string(k) +
                           " uses vertex " + std::to_string(index) + " but the mesh has " +
                           std::to_string(vertices) + " vertices");
        }
      }
    }
  }
  for (std::size_t i = 0; i < geometry.meshInstances.size(); ++i) {
    const MeshInstance& instance = geometry.meshInstances[i];
    if (instance.meshIndex >= geometry.meshes.size()) {
      throw InputError("mesh instance " + std::to_string(i) + " (object id " +
                       std::to_string(instance.objectId) + ") uses mesh " +
                       std::to_string(instance.meshIndex) + " but the scene has " +
                       std::to_string(geometry.meshes.size()) + " meshes");
    }
  }
}

namespace {

Vec3 normalizedOr(const Vec3& v, const Vec3& fallback) {
  const double length = glm::length(v);
  return (length > 0.0 && std::isfinite(length)) ? v / length : fallback;
}

SurfaceRecord shapeSurface(const SceneGeometry& geometry, const Ray& worldRay, const SceneHit& hit,
                           SurfaceDetail detail) {
  const ShapeInstance& instance = geometry.shapes[hit.instanceIndex];
  const Transform& toWorld = instance.objectToWorld;
  const SurfaceGeometry local =
      instance.shape->surface(toObjectSpace(toWorld, worldRay), hit.shapeHit, detail);
  SurfaceRecord record;
  record.point = toWorld.point(local.point);
  record.geometricNormal = normalizedOr(toWorld.normal(local.normal), local.normal);  // §4.5
  record.shadingNormal = record.geometricNormal;
  if (detail == SurfaceDetail::Full) {
    record.uv = local.uv;
    record.tangent = toWorld.vector(local.dpdu);
    record.dpds = toWorld.vector(local.dpds);
    record.dpdt = toWorld.vector(local.dpdt);
    // In world space: a mirroring transform flips the frame's handedness (7.40).
    record.tangentSign = tangentSign(record.geometricNormal, record.tangent, record.dpdt);
  }
  record.objectId = instance.objectId;
  record.materialId = instance.materialId;
  return record;
}

SurfaceRecord meshSurface(const SceneGeometry& geometry, const SceneHit& hit,
                          SurfaceDetail detail) {
  const MeshInstance& instance = geometry.meshInstances[hit.instanceIndex];
  const TriangleMesh& mesh = *geometry.meshes[instance.meshIndex];
  const Transform& toWorld = instance.objectToWorld;
  const auto& [i0, i1, i2] = mesh.triangles[hit.triangleIndex];
  const double w1 = hit.barycentric.x;
  const double w2 = hit.barycentric.y;
  const double w0 = 1.0 - w1 - w2;

  const Vec3& p0 = mesh.positions[i0];
  const Vec3& p1 = mesh.positions[i1];
  const Vec3& p2 = mesh.positions[i2];
  // A mesh placed once without a transform (the common case) skips the matrix products.
  const bool identity = toWorld.isIdentity();
  SurfaceRecord record;
  const Vec3 objectPoint = w0 * p0 + w1 * p1 + w2 * p2;  // (6.61) on the triangle itself
  record.point = identity ? objectPoint : toWorld.point(objectPoint);
  const Vec3 objectNormal = glm::cross(p1 - p0, p2 - p0);  // (6.52)
  record.geometricNormal =
      normalizedOr(identity ? objectNormal : toWorld.normal(objectNormal), Vec3(0.0, 0.0, 1.0));
  record.shadingNormal = record.geometricNormal;
  if (!mesh.normals.empty()) {
    const Vec3 interpolated =
        w0 * mesh.normals[i0] + w1 * mesh.normals[i1] + w2 * mesh.normals[i2];  // (6.61)
    record.shadingNormal = normalizedOr(identity ? interpolated : toWorld.normal(interpolated),
                                        record.geometricNormal);
  }
  record.floatPrecision = true;
  record.objectId = instance.objectId;
  record.materialId = instance.materialId;
  if (detail == SurfaceDetail::Shading) return record;
  record.uv =
      mesh.uvs.empty() ? Vec2(w1, w2) : w0 * mesh.uvs[i0] + w1 * mesh.uvs[i1] + w2 * mesh.uvs[i2];
  // Interpolated vertex tangents where the mesh has them (smooth meshes), else the
  // triangle's own s direction (7.36): the same rule as the raster path.
  const Vec3 objectTangent =
      mesh.tangents.empty()
          ? triangleTangent(mesh, hit.triangleIndex)
          : w0 * mesh.tangents[i0] + w1 * mesh.tangents[i1] + w2 * mesh.tangents[i2];
  record.tangent = identity ? objectTangent : toWorld.vector(objectTangent);
  const TriangleUvDerivatives d = triangleUvDerivatives(mesh, hit.triangleIndex);
  record.dpds = identity ? d.dpds : toWorld.vector(d.dpds);
  record.dpdt = identity ? d.dpdt : toWorld.vector(d.dpdt);
  // The vertex signs interpolated as the raster path interpolates its varying (the sign of
  // the sum decides), else the triangle's own; a mirroring transform flips it.
  const double objectSign =
      mesh.tangentSigns.empty()
          ? tangentSign(objectNormal, objectTangent, d.dpdt)
          : (w0 * mesh.tangentSigns[i0] + w1 * mesh.tangentSigns[i1] + w2 * mesh.tangentSigns[i2] <
                     0.0
                 ? -1.0
                 : 1.0);
  record.tangentSign = toWorld.flipsHandedness() ? -objectSign : objectSign;
  return record;
}

}  // namespace

std::optional<SurfaceRecord> auxiliarySurface(const SceneGeometry& geometry, const SceneHit& hit,
                                              const Ray& auxiliaryRay, double tMin) {
  SceneHit aux = hit;
  if (hit.kind == HitKind::Shape) {
    const ShapeInstance& instance = geometry.shapes[hit.instanceIndex];
    const Ray objectRay = toObjectSpace(instance.objectToWorld, auxiliaryRay);
    if (!instance.shape->intersect(objectRay, tMin, kInfinity, aux.shapeHit)) return std::nullopt;
    aux.t = aux.shapeHit.t;
    return shapeSurface(geometry, auxiliaryRay, aux, SurfaceDetail::Full);
  }
  const MeshInstance& instance = geometry.meshInstances[hit.instanceIndex];
  const TriangleMesh& mesh = *geometry.meshes[instance.meshIndex];
  const auto& [i0, i1, i2] = mesh.triangles[hit.triangleIndex];
  const Ray r = toObjectSpace(instance.objectToWorld, auxiliaryRay);
  const Vec3 e1 = mesh.positions[i1] - mesh.positions[i0];
  const Vec3 e2 = mesh.positions[i2] - mesh.positions[i0];
  const Vec3 n = glm::cross(e1, e2);
  const double denominator = glm::dot(r.direction, n);
  if (!(std::abs(denominator) > 1e-12 * glm::length(r.direction) * glm::length(n)))
    return std::nullopt;
  const double t = glm::dot(mesh.positions[i0] - r.origin, n) / denominator;
  // Barycentrics of the plane point, unclamped (6.60): the attributes extrapolate linearly.
  const Vec3 q = r.at(t) - mesh.positions[i0];
  const double d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
  const double det = d11 * d22 - d12 * d12;
  if (!(det > 0.0)) return std::nullopt;
  aux.t = t;
  aux.barycentric = Vec2((d22 * glm::dot(q, e1) - d12 * glm::dot(q, e2)) / det,
                         (d11 * glm::dot(q, e2) - d12 * glm::dot(q, e1)) / det);
  return meshSurface(geometry, aux, SurfaceDetail::Full);
}

std::uint32_t hitMaterialId(const SceneGeometry& geometry, const SceneHit& hit) {
  return hit.kind == HitKind::Shape ? geometry.shapes[hit.instanceIndex].materialId
                                    : geometry.meshInstances[hit.instanceIndex].materialId;
}

void prefetchSurfaceRecord(const SceneGeometry& geometry, const SceneHit& hit) {
  if (hit.kind != HitKind::Mesh) return;
  const TriangleMesh& mesh = *geometry.meshes[geometry.meshInstances[hit.instanceIndex].meshIndex];
  const auto prefetch = [](const auto& attribute, std::uint32_t vertex) {
    if (vertex < attribute.size()) __builtin_prefetch(&attribute[vertex]);
  };
  for (const std::uint32_t vertex : mesh.triangles[hit.triangleIndex]) {
    prefetch(mesh.positions, vertex);
    prefetch(mesh.normals, vertex);
    prefetch(mesh.uvs, vertex);
    prefetch(mesh.tangents, vertex);
    prefetch(mesh.tangentSigns, vertex);
  }
}

SurfaceRecord completeSurfaceRecord(const SceneGeometry& geometry, const Ray& worldRay,
                                    const SceneHit& hit, SurfaceDetail detail) {
  return hit.kind == HitKind::Shape ? shapeSurface(geometry, worldRay, hit, detail)
                                    : meshSurface(geometry, hit, detail);
}

}  // namespace crossray
