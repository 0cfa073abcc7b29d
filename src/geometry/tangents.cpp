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

TriangleUvDerivatives triangleUvDerivatives(const TriangleMesh& mesh, std::size_t triangle) {
  const auto& [i0, i1, i2] = mesh.triangles[triangle];
  const Vec3 e1 = mesh.positions[i1] - mesh.positions[i0];  // Q1 of (7.32)
  const Vec3 e2 = mesh.positions[i2] - mesh.positions[i0];  // Q2
  if (!mesh.uvs.empty()) {
    const Vec2 d1 = mesh.uvs[i1] - mesh.uvs[i0], d2 = mesh.uvs[i2] - mesh.uvs[i0];  // (7.33)
    const double det = d1.x * d2.y - d2.x * d1.y;                                   // s1 t2 - s2 t1
    if (det != 0.0 && std::isfinite(det)) {
      // (7.36): [T; B] = 1/det [t2 -t1; -s2 s1] [Q1; Q2]
      return {(d2.y * e1 - d1.y * e2) / det, (d1.x * e2 - d2.x * e1) / det};
    }
  }
  return {e1, e2};
}

double tangentSign(const Vec3& N, const Vec3& tangent, const Vec3& dpdt) {
  return glm::dot(glm::cross(N, tangent), dpdt) < 0.0 ? -1.0 : 1.0;
}

std::vector<Vec3> vertexTangents(const TriangleMesh& mesh) {
  std::vector<Vec3> tangents(mesh.positions.size(), Vec3(0.0));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3 tangent = triangleTangent(mesh, t);
    for (std::uint32_t i : mesh.triangles[t]) tangents[i] += tangent;
  }
  return tangents;
}

std::vector<double> vertexTangentSigns(const TriangleMesh& mesh,
                                       const std::vector<Vec3>& tangents) {
  std::vector<Vec3> bitangents(mesh.positions.size(), Vec3(0.0));  // tan2 of Listing 7.1
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3 dpdt = triangleUvDerivatives(mesh, t).dpdt;
    const double length = glm::length(dpdt);
    if (!(length > 0.0) || !std::isfinite(length)) continue;
    for (std::uint32_t i : mesh.triangles[t]) bitangents[i] += dpdt / length;
  }
  std::vector<double> signs(mesh.positions.size(), 1.0);
  for (std::size_t i = 0; i < signs.size() && i < mesh.normals.size() && i < tangents.size(); ++i) {
    signs[i] = tangentSign(mesh.normals[i], tangents[i], bitangents[i]);
  }
  return signs;
}

void addVertexTangents(TriangleMesh& mesh) {
  if (mesh.normals.empty()) return;
  if (mesh.tangents.empty()) mesh.tangents = vertexTangents(mesh);
  if (mesh.tangentSigns.empty()) mesh.tangentSigns = vertexTangentSigns(mesh, mesh.tangents);
}

}  // namespace crossray
