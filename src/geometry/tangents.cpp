#include "geometry/tangents.hpp"

#include <cmath>

namespace crossray {

Vec3 triangleTangent(const TriangleMesh& mesh, std::size_t triangle) {
  const auto& [i0, i1, i2] = mesh.triangles[triangle];
  const Vec3 e1 = mesh.positions[i1] - mesh.positions[i0];
  const Vec3 e2 = mesh.positions[i2] - mesh.positions[i0];
  Vec3 tangent = e1;
  if (!mesh.uvs.empty()) {
    const Vec2 d1 = mesh.uvs[i1] - mesh.uvs[i0], d2 = mesh.uvs[i2] - mesh.uvs[i0];
    const double det = d1.x * d2.y - d2.x * d1.y;  // s1 t2 - s2 t1 of (7.36)
    if (det != 0.0) tangent = (d2.y * e1 - d1.y * e2) / det;
  }
  const double length = glm::length(tangent);
  return length > 0.0 && std::isfinite(length) ? tangent / length : Vec3(0.0);
}

std::vector<Vec3> vertexTangents(const TriangleMesh& mesh) {
  std::vector<Vec3> tangents(mesh.positions.size(), Vec3(0.0));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3 tangent = triangleTangent(mesh, t);
    for (std::uint32_t i : mesh.triangles[t]) tangents[i] += tangent;
  }
  return tangents;
}

void addVertexTangents(TriangleMesh& mesh) {
  if (mesh.normals.empty() || !mesh.tangents.empty()) return;
  mesh.tangents = vertexTangents(mesh);
}

}  // namespace crossray
