#include <gtest/gtest.h>

#include "geometry/tangents.hpp"

namespace crossray {
namespace {

// A unit square in the xy-plane as two triangles, with uvs rotated a quarter turn: s runs
// along +y, so the tangent (7.36) is +y, not the first edge (+x).
TriangleMesh rotatedUvSquare() {
  TriangleMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  m.uvs = {Vec2(0, 1), Vec2(0, 0), Vec2(1, 0), Vec2(1, 1)};
  m.normals.assign(4, Vec3(0, 0, 1));
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(Tangents, TriangleTangentIsTheDirectionOfIncreasingS) {
  const TriangleMesh m = rotatedUvSquare();
  for (std::size_t t = 0; t < 2; ++t) {
    const Vec3 tangent = triangleTangent(m, t);
    EXPECT_NEAR(tangent.x, 0.0, 1e-15);
    EXPECT_NEAR(tangent.y, 1.0, 1e-15);
    EXPECT_NEAR(tangent.z, 0.0, 1e-15);
  }
}

TEST(Tangents, WithoutUvsTheFirstEdge) {
  TriangleMesh m = rotatedUvSquare();
  m.uvs.clear();
  EXPECT_EQ(triangleTangent(m, 0), Vec3(1, 0, 0));
}

TEST(Tangents, VertexTangentsSumTheAdjacentTriangles) {
  const TriangleMesh m = rotatedUvSquare();
  const std::vector<Vec3> t = vertexTangents(m);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t[0].y, 2.0, 1e-15);  // shared by both triangles
  EXPECT_NEAR(t[1].y, 1.0, 1e-15);
  EXPECT_NEAR(t[2].y, 2.0, 1e-15);
  EXPECT_NEAR(t[3].y, 1.0, 1e-15);
}

TEST(Tangents, OnlySmoothMeshesGetVertexTangents) {
  TriangleMesh smooth = rotatedUvSquare();
  addVertexTangents(smooth);
  EXPECT_EQ(smooth.tangents.size(), 4u);
  TriangleMesh faceted = rotatedUvSquare();
  faceted.normals.clear();
  addVertexTangents(faceted);
  EXPECT_TRUE(faceted.tangents.empty());
}

// The rotated square: s along +y, t along -x. (7.36) gives T and B exactly, with the lengths
// of the uv parametrization (1 unit of position per unit of uv here).
TEST(Tangents, UvDerivativesAreTAndBOf736) {
  const TriangleMesh m = rotatedUvSquare();
  for (std::size_t t = 0; t < 2; ++t) {
    const TriangleUvDerivatives d = triangleUvDerivatives(m, t);
    EXPECT_NEAR(glm::length(d.dpds - Vec3(0, 1, 0)), 0.0, 1e-15);
    EXPECT_NEAR(glm::length(d.dpdt - Vec3(-1, 0, 0)), 0.0, 1e-15);
  }
}

// N x T = z x y = -x = B: a right-handed frame (+1). Mirroring s (s -> 1 - s) reverses T, so
// N x T = +x is opposite to B: the sign is -1 (7.40), and B = sign (N x T) is still the t
// direction.
TEST(Tangents, HandednessFollowsMirroredUvs) {
  TriangleMesh m = rotatedUvSquare();
  addVertexTangents(m);
  ASSERT_EQ(m.tangentSigns.size(), 4u);
  for (double w : m.tangentSigns) EXPECT_EQ(w, 1.0);
  TriangleMesh mirrored = rotatedUvSquare();
  for (Vec2& uv : mirrored.uvs) uv.x = 1.0 - uv.x;
  addVertexTangents(mirrored);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(mirrored.tangentSigns[i], -1.0);
    const Vec3 B = mirrored.tangentSigns[i] *
                   glm::cross(mirrored.normals[i], glm::normalize(mirrored.tangents[i]));
    EXPECT_NEAR(glm::length(B - Vec3(-1, 0, 0)), 0.0, 1e-15);
  }
  // A file's signs (glTF TANGENT.w) are kept.
  TriangleMesh given = rotatedUvSquare();
  given.tangents.assign(4, Vec3(0, 1, 0));
  given.tangentSigns.assign(4, -1.0);
  addVertexTangents(given);
  EXPECT_EQ(given.tangentSigns, std::vector<double>(4, -1.0));
}

}  // namespace
}  // namespace crossray
