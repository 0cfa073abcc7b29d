#pragma once
// Tangent directions of triangle meshes, shared by both pipelines so that anisotropic
// shading (7.72) sees the same tangent frame in each.
#include <vector>

#include "geometry/mesh.hpp"

namespace crossray {

// The unit direction of increasing s on a triangle (7.36) where the triangle has
// non-degenerate uvs, else its unit first edge; zero for a degenerate triangle.
Vec3 triangleTangent(const TriangleMesh& mesh, std::size_t triangle);

// Per-vertex tangents: the sum of triangleTangent over the triangles sharing each vertex
// (the accumulation of Listing 7.1, F68), not normalized. Shading makes them orthogonal to
// the normal and unit (TangentFrameX in shading/brdf.glsl).
std::vector<Vec3> vertexTangents(const TriangleMesh& mesh);

// Fills mesh.tangents from vertexTangents when the mesh has vertex normals (a smooth mesh)
// and no tangents yet. Faceted meshes keep per-triangle tangents.
void addVertexTangents(TriangleMesh& mesh);

}  // namespace crossray
