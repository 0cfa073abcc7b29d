#pragma once
// Triangulation of a polygon by ear clipping (section 9.6), shared by the mesh file readers.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "math/types.hpp"

namespace crossray {

// Polygons with more corners than this are fan-triangulated without trying (ear clipping is
// cubic in the corner count at worst, and a mesh file is untrusted input).
inline constexpr std::size_t kMaxEarClippingCorners = 512;

struct PolygonTriangles {
  // Indices into the corners, n - 2 triangles, each in the polygon's own winding.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  // Why the polygon was fan-triangulated (0, k, k + 1) instead, or nullptr when it was ear
  // clipped: "is degenerate (zero area)", "is not simple (its edges cross)", ...
  const char* problem = nullptr;
};

// Ear clipping (section 9.6) of the polygon corners[0..n-1], n >= 3, in its best-fit plane: the
// corners are projected on the coordinate plane across the largest component of the Newell
// normal, and convex corners whose triangle holds no other corner are cut off one by one.
// The search starts at corner 1 and moves forward, so a convex polygon gives the fan
// (0, k, k + 1) exactly. Degenerate, non-simple or too large polygons get the fan and a problem.
PolygonTriangles triangulatePolygon(std::span<const Vec3> corners);

}  // namespace crossray
