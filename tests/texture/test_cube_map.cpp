// Cube maps (§7.5.3, Table 7.1), the tie rule, and the equirectangular conversion.
#include <gtest/gtest.h>

#include <cmath>

#include "math/errors.hpp"
#include "texture/texture.hpp"
#include "texture_test_support.hpp"

namespace crossray {
namespace {

using test::constant;
using test::makeTexture;

void expectFace(Vec3 dir, int face, double s, double t) {
  const CubeFaceCoords c = CubeMap::faceCoords(dir);
  EXPECT_EQ(c.face, face) << dir.x << " " << dir.y << " " << dir.z;
  // Inputs and results are dyadic: Table 7.1 is exact here.
  EXPECT_EQ(c.st.x, s) << dir.x << " " << dir.y << " " << dir.z;
  EXPECT_EQ(c.st.y, t) << dir.x << " " << dir.y << " " << dir.z;
}

TEST(CubeMap, AxisDirectionsHitFaceCentres) {
  expectFace(Vec3(1, 0, 0), 0, 0.5, 0.5);
  expectFace(Vec3(-1, 0, 0), 1, 0.5, 0.5);
  expectFace(Vec3(0, 1, 0), 2, 0.5, 0.5);
  expectFace(Vec3(0, -1, 0), 3, 0.5, 0.5);
  expectFace(Vec3(0, 0, 1), 4, 0.5, 0.5);
  expectFace(Vec3(0, 0, -1), 5, 0.5, 0.5);
  expectFace(Vec3(0, 0, -7.5), 5, 0.5, 0.5);  // length does not matter
}

TEST(CubeMap, PositiveXEdgeMidpoints) {
  // +x: s' = 1/2 - p / 2s, t' = 1/2 - t / 2s. The edge midpoints tie with y or z and go to x.
  expectFace(Vec3(1, 0, 1), 0, 0.0, 0.5);
  expectFace(Vec3(1, 0, -1), 0, 1.0, 0.5);
  expectFace(Vec3(1, 1, 0), 0, 0.5, 0.0);
  expectFace(Vec3(1, -1, 0), 0, 0.5, 1.0);
  expectFace(Vec3(2, 0.5, -1), 0, 0.75, 0.375);
}

TEST(CubeMap, NegativeZEdgeMidpoints) {
  // -z: s' = 1/2 + s / 2p, t' = 1/2 + t / 2p with p < 0. The exact edge midpoints tie with x
  // or y (which win), so these sit at half the face's half-width, and one just inside the edge.
  expectFace(Vec3(0.5, 0, -1), 5, 0.25, 0.5);
  expectFace(Vec3(-0.5, 0, -1), 5, 0.75, 0.5);
  expectFace(Vec3(0, 0.5, -1), 5, 0.5, 0.25);
  expectFace(Vec3(0, -0.5, -1), 5, 0.5, 0.75);
  const CubeFaceCoords nearEdge = CubeMap::faceCoords(Vec3(0.999, 0, -1));
  EXPECT_EQ(nearEdge.face, 5);
  EXPECT_NEAR(nearEdge.st.x, 0.0005, 1e-15);  // rounding of 0.999 / 2
  // Every other face once, off-axis.
  expectFace(Vec3(-2, 0.5, 1), 1, 0.75, 0.375);  // -x: s' = 1/2 - p/2s, t' = 1/2 + t/2s
  expectFace(Vec3(0.5, 2, 1), 2, 0.625, 0.75);   // +y: s' = 1/2 + s/2t, t' = 1/2 + p/2t
  expectFace(Vec3(0.5, -2, 1), 3, 0.625, 0.25);  // -y: s' = 1/2 - s/2t, t' = 1/2 + p/2t
  expectFace(Vec3(0.5, 1, 2), 4, 0.625, 0.25);   // +z: s' = 1/2 + s/2p, t' = 1/2 - t/2p
}

TEST(CubeMap, TiesPreferXThenYThenZ) {
  EXPECT_EQ(CubeMap::faceCoords(Vec3(1, 1, 0)).face, 0);
  EXPECT_EQ(CubeMap::faceCoords(Vec3(1, 1, 1)).face, 0);
  EXPECT_EQ(CubeMap::faceCoords(Vec3(-1, 1, 0)).face, 1);
  EXPECT_EQ(CubeMap::faceCoords(Vec3(-1, -1, -1)).face, 1);
  EXPECT_EQ(CubeMap::faceCoords(Vec3(0, 1, 1)).face, 2);
  EXPECT_EQ(CubeMap::faceCoords(Vec3(0, -1, -1)).face, 3);
  EXPECT_EQ(CubeMap::faceCoords(Vec3(0, 1, -1)).face, 2);
}

TEST(CubeMap, DegenerateDirectionsGiveTheDocumentedResult) {
  for (const Vec3 d : {Vec3(0.0), Vec3(-0.0), Vec3(std::nan(""), 1, 0), Vec3(kInfinity, 1, 0)}) {
    const CubeFaceCoords c = CubeMap::faceCoords(d);
    EXPECT_EQ(c.face, 0);
    EXPECT_EQ(c.st, Vec2(0.5));
  }
}

// Six 4 x 4 faces whose texel (i, j) of face f has red 100 f + 4 j + i.
CubeMap numberedCube(int n) {
  std::array<MipChain, 6> faces;
  for (int f = 0; f < 6; ++f) {
    faces[static_cast<std::size_t>(f)] = makeTexture(
        n, n, [&](int i, int j) { return 100.0 * f + n * j + i; }, constant(0.0));
  }
  return CubeMap(std::move(faces));
}

TEST(CubeMap, DirectionInvertsTable71) {
  constexpr int n = 4;
  for (int f = 0; f < 6; ++f) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const Vec2 centre((i + 0.5) / n, (j + 0.5) / n);
        const CubeFaceCoords c = CubeMap::faceCoords(CubeMap::direction(f, centre));
        EXPECT_EQ(c.face, f);
        EXPECT_EQ(c.st, centre);  // exact: the inverse divides by +-1
      }
    }
  }
  EXPECT_THROW(CubeMap::direction(6, Vec2(0.5)), InputError);
}

TEST(CubeMap, TexelCentreDirectionsReturnThatTexel) {
  constexpr int n = 4;
  const CubeMap cube = numberedCube(n);
  for (int f = 0; f < 6; ++f) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        // A unit direction through the centre: faceCoords then divides by a rounded major
        // component, so s', t' may be off by an ulp: alpha of 1e-16 times a neighbour
        // difference of at most 4 * 3 + 3 = 15.
        const Vec3 dir = glm::normalize(CubeMap::direction(f, Vec2((i + 0.5) / n, (j + 0.5) / n)));
        EXPECT_NEAR(cube.sample(dir, 0.0).r, 100.0 * f + n * j + i, 1e-12)
            << f << " " << i << " " << j;
      }
    }
  }
}

TEST(CubeMap, SampleClampsAtFaceEdgesAndUsesLevels) {
  const CubeMap cube = numberedCube(4);
  // Direction to the +x face's corner texel side: ClampToEdge keeps the face's own texels.
  EXPECT_EQ(cube.sample(Vec3(1, 1, 1), 0.0).r, 0.0);     // s' = 0, t' = 0: texel (0, 0)
  EXPECT_EQ(cube.sample(Vec3(1, -1, -1), 0.0).r, 15.0);  // s' = 1, t' = 1: texel (3, 3)
  // lambda = 2: the 1 x 1 level of the -z face, the mean of 500 .. 515.
  EXPECT_FLOAT_EQ(static_cast<float>(cube.sample(Vec3(0.2, 0.1, -1), 2.0).r), 507.5f);
}

TEST(CubeMap, RejectsFacesOfWrongShape) {
  std::array<MipChain, 6> faces;
  for (MipChain& f : faces) f = makeTexture(4, 4, constant(0.0), constant(0.0));
  faces[3] = makeTexture(4, 2, constant(0.0), constant(0.0));
  EXPECT_THROW(CubeMap{faces}, InputError);
  faces[3] = makeTexture(8, 8, constant(0.0), constant(0.0));
  try {
    (void)CubeMap(faces);
    FAIL() << "mismatched face sizes accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("-y face is 8 x 8"), std::string::npos) << e.what();
  }
}

TEST(Equirect, CoordinatesOfTheAxes) {
  // u = 1/2 + atan2(x, -z) / 2 pi, v = acos(y) / pi.
  EXPECT_EQ(CubeMap::equirectCoords(Vec3(0, 0, -1)), Vec2(0.5, 0.5));
  EXPECT_EQ(CubeMap::equirectCoords(Vec3(1, 0, 0)), Vec2(0.75, 0.5));
  EXPECT_EQ(CubeMap::equirectCoords(Vec3(-1, 0, 0)), Vec2(0.25, 0.5));
  EXPECT_EQ(CubeMap::equirectCoords(Vec3(0, 0, 1)).x, 1.0);  // atan2(+0, -1) = pi: the seam
  EXPECT_EQ(CubeMap::equirectCoords(Vec3(0, 1, 0)), Vec2(0.5, 0.0));   // top row, centre column
  EXPECT_EQ(CubeMap::equirectCoords(Vec3(0, -1, 0)), Vec2(0.5, 1.0));  // bottom row
  EXPECT_EQ(CubeMap::equirectCoords(Vec3(-0.0, 3, -0.0)), Vec2(0.5, 0.0));
  EXPECT_EQ(CubeMap::equirectCoords(Vec3(0.0)), Vec2(0.5));
  // 45 degrees up from -z: v = 1/4.
  EXPECT_DOUBLE_EQ(CubeMap::equirectCoords(Vec3(0, 1, -1)).y, 0.25);
}

TEST(Equirect, PlusYIsTheTopRow) {
  // 8 x 4: row 0 red 1, every other row red 0.
  const MipChain image = makeTexture(
      8, 4, [](int, int j) { return j == 0 ? 1.0 : 0.0; }, constant(0.0));
  // Odd face size: the +y face's centre texel looks exactly along +y, v = 0, which
  // ClampToEdge reads from row 0 alone.
  const CubeMap cube = CubeMap::fromEquirect(image, 3);
  EXPECT_EQ(cube.face(2).texel(0, 1, 1, TextureWrap::ClampToEdge, TextureWrap::ClampToEdge).r, 1.0);
  EXPECT_EQ(cube.face(3).texel(0, 1, 1, TextureWrap::ClampToEdge, TextureWrap::ClampToEdge).r, 0.0);
}

TEST(Equirect, MinusZIsTheImageCentre) {
  // red = column, green = row of an 8 x 4 image.
  const MipChain image = makeTexture(
      8, 4, [](int i, int) { return double(i); }, [](int, int j) { return double(j); });
  const CubeMap cube = CubeMap::fromEquirect(image, 3);
  // The -z face's centre texel looks along -z: (u, v) = (1/2, 1/2), between columns 3 and 4
  // and rows 1 and 2.
  const Vec4 c = cube.face(5).texel(0, 1, 1, TextureWrap::ClampToEdge, TextureWrap::ClampToEdge);
  EXPECT_EQ(c.r, 3.5);
  EXPECT_EQ(c.g, 1.5);
  // +x looks at u = 3/4: u * 8 - 1/2 = 5.5.
  EXPECT_EQ(cube.face(0).texel(0, 1, 1, TextureWrap::ClampToEdge, TextureWrap::ClampToEdge).r, 5.5);
}

TEST(Equirect, ConstantImageGivesConstantCube) {
  const MipChain image = makeTexture(16, 8, constant(0.25), constant(0.75));
  const CubeMap cube = CubeMap::fromEquirect(image);
  EXPECT_EQ(cube.size(), 4);  // width / 4
  for (int f = 0; f < 6; ++f) {
    for (int level = 0; level < cube.face(f).levelCount(); ++level) {
      const std::vector<float>& t = cube.face(f).texels(level);
      for (std::size_t k = 0; k < t.size(); k += 4) {
        // The bilinear weights sum to 1 up to double rounding, far below a float ulp.
        EXPECT_FLOAT_EQ(t[k], 0.25f);
        EXPECT_FLOAT_EQ(t[k + 1], 0.75f);
        EXPECT_FLOAT_EQ(t[k + 3], 1.0f);
      }
    }
  }
  EXPECT_THROW(CubeMap::fromEquirect(image, 0), InputError);
  EXPECT_EQ(CubeMap::fromEquirect(makeTexture(3, 2, constant(0.0), constant(0.0))).size(), 1);
}

TEST(Equirect, CubeLookupReproducesTheImage) {
  // A smooth image (red = sin of longitude, green = v): sampling the converted cube in a
  // direction gives about what the image holds there. Tolerance: bilinear error of the two
  // resamplings on a 256 x 128 image with 64-texel faces, a few 1e-3 of the unit range.
  const int w = 256;
  const int h = 128;
  const MipChain image = makeTexture(
      w, h, [&](int i, int) { return std::sin(2 * kPi * (i + 0.5) / w); },
      [&](int, int j) { return (j + 0.5) / h; });
  const CubeMap cube = CubeMap::fromEquirect(image);
  for (const Vec3 d :
       {Vec3(0.3, 0.2, -1), Vec3(1, -0.4, 0.2), Vec3(-0.5, 0.5, 0.7), Vec3(0.1, -1, 0.3)}) {
    const Vec2 uv = CubeMap::equirectCoords(d);
    const Vec4 expected = image.bilinear(0, uv, TextureWrap::Repeat, TextureWrap::ClampToEdge);
    const Vec4 got = cube.sample(d, 0.0);
    EXPECT_NEAR(got.r, expected.r, 5e-3) << d.x << " " << d.y << " " << d.z;
    EXPECT_NEAR(got.g, expected.g, 5e-3) << d.x << " " << d.y << " " << d.z;
  }
}

}  // namespace
}  // namespace crossray
