#pragma once
// Shared tessellation of parametric surfaces. Vertices are generated from integer grid
// indices so that seam and pole vertices are bit-identical wherever the surface closes up:
// the evaluator receives (i, j) and must compute positions from i mod nu where the surface
// wraps. Triangles whose three positions are not distinct (at poles or apexes) are dropped.
#include <functional>

#include "geometry/mesh.hpp"

namespace crossray {

struct SurfaceSample {
  Vec3 position;
  Vec3 normal;  // unit
  Vec2 uv;
};

// A (nu x nv) grid of quads, vertices (nu+1) x (nv+1). Quads are split into two triangles
// wound counter-clockwise when the u direction x v direction points along the normal.
// Appends to `mesh`.
void appendParametricGrid(TriangleMesh& mesh, int nu, int nv,
                          const std::function<SurfaceSample(int i, int j)>& eval);

// Triangles are counter-clockwise seen from where `normal` points: flips the winding of
// every triangle appended from `firstTriangle` on whose geometric normal disagrees.
void orientTriangles(TriangleMesh& mesh, std::size_t firstTriangle);

}  // namespace crossray
