#pragma once
// Tangent directions of triangle meshes, shared by both pipelines so that anisotropic
// shading (7.72) sees the same tangent frame in each.
#include <vector>

#include "geometry/mesh.hpp"

namespace crossray {

// The unit direction of increasing s on a triangle (7.36) where the triangle has
// non-degenerate uvs, else its unit first edge; zero for a degenerate triangle.
Vec3 triangleTangent(const TriangleMesh& mesh, std::size_t triangle);

// The partial derivatives of a triangle's points with respect to its texture coordinates:
// T and B of (7.36), not normalized. Without uvs (or with degenerate ones) the triangle's
// own parametrization by (w1, w2), the uv the surface record then reports: its two edges.
struct TriangleUvDerivatives {
  Vec3 dpds{0.0};
  Vec3 dpdt{0.0};
};
TriangleUvDerivatives triangleUvDerivatives(const TriangleMesh& mesh, std::size_t triangle);

// The handedness of a tangent frame (7.40): -1 when the t direction is opposite to N x T
// (mirrored uvs), else +1. The rule of Listing 7.1 (w = dot(cross(n, t), tan2) < 0 ? -1 : 1).
double tangentSign(const Vec3& N, const Vec3& tangent, const Vec3& dpdt);

// Per-vertex tangents: the sum of triangleTangent over the triangles sharing each vertex
// (the accumulation of Listing 7.1, section 7.8.3), not normalized. Shading makes them orthogonal
// to the normal and unit (TangentFrameX in shading/materials.glsl).
std::vector<Vec3> vertexTangents(const TriangleMesh& mesh);

// Per-vertex handedness by Listing 7.1: tangentSign of the vertex normal, its tangent and
// the sum of the t directions (7.36) of the triangles sharing the vertex. Needs normals.
std::vector<double> vertexTangentSigns(const TriangleMesh& mesh, const std::vector<Vec3>& tangents);

// Fills mesh.tangents from vertexTangents, and mesh.tangentSigns from vertexTangentSigns,
// when the mesh has vertex normals (a smooth mesh) and no tangents (signs) yet. Faceted
// meshes keep per-triangle tangents and signs.
void addVertexTangents(TriangleMesh& mesh);

}  // namespace crossray
