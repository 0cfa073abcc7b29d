#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "geometry/bounds.hpp"
#include "math/types.hpp"

namespace crossray {

// An indexed triangle mesh in its own object space. Triangles are counter-clockwise seen
// from the side the normal points to (7.23). normals, uvs and tangents are per vertex and
// either empty or the same size as positions. tangents: the direction of increasing u, not
// necessarily unit or orthogonal to the normal (geometry/tangents.hpp).
struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<Vec2> uvs;
  std::vector<Vec3> tangents;
  std::vector<double> tangentSigns;  // handedness w = +-1 per vertex (7.40), or empty
  std::vector<std::array<std::uint32_t, 3>> triangles;

  std::size_t triangleCount() const { return triangles.size(); }
  Bounds3 bounds() const {
    Bounds3 b;
    for (const Vec3& p : positions) b.extend(p);
    return b;
  }
};

}  // namespace crossray
