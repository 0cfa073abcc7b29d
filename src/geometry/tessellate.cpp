#include "geometry/tessellate.hpp"

#include <cstdint>

namespace crossray {

void appendParametricGrid(TriangleMesh& mesh, int nu, int nv,
                          const std::function<SurfaceSample(int i, int j)>& eval) {
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) {
      const SurfaceSample s = eval(i, j);
      mesh.positions.push_back(s.position);
      mesh.normals.push_back(s.normal);
      mesh.uvs.push_back(s.uv);
    }
  }
  const auto index = [&](int i, int j) {
    return base + static_cast<std::uint32_t>(j * (nu + 1) + i);
  };
  const auto addIfProper = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const Vec3& pa = mesh.positions[a];
    const Vec3& pb = mesh.positions[b];
    const Vec3& pc = mesh.positions[c];
    if (pa == pb || pb == pc || pa == pc) return;  // collapsed at a pole or apex
    mesh.triangles.push_back({a, b, c});
  };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      addIfProper(index(i, j), index(i + 1, j), index(i + 1, j + 1));
      addIfProper(index(i, j), index(i + 1, j + 1), index(i, j + 1));
    }
  }
}

void orientTriangles(TriangleMesh& mesh, std::size_t firstTriangle) {
  for (std::size_t k = firstTriangle; k < mesh.triangles.size(); ++k) {
    auto& tri = mesh.triangles[k];
    const Vec3& p0 = mesh.positions[tri[0]];
    const Vec3 geometric = glm::cross(mesh.positions[tri[1]] - p0, mesh.positions[tri[2]] - p0);
    const Vec3 shading = mesh.normals[tri[0]] + mesh.normals[tri[1]] + mesh.normals[tri[2]];
    if (glm::dot(geometric, shading) < 0.0) std::swap(tri[1], tri[2]);
  }
}

}  // namespace crossray
