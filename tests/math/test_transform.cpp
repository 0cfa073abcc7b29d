#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "math/errors.hpp"
#include "math/transform.hpp"

namespace crossray {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Products and sums of a handful of O(1) terms, each rounded: a few ulps. Trigonometric
// values from the library are within an ulp; 16 eps covers a 3x3 product of them.
constexpr double kTight = 16 * kEps;

void expectNear(const Vec3& a, const Vec3& b, double tolerance, const char* what = "") {
  EXPECT_NEAR(a.x, b.x, tolerance) << what;
  EXPECT_NEAR(a.y, b.y, tolerance) << what;
  EXPECT_NEAR(a.z, b.z, tolerance) << what;
}

void expectNear(const Mat4& a, const Mat4& b, double tolerance, const char* what = "") {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(a[c][r], b[c][r], tolerance) << what << " (" << r << "," << c << ")";
  }
}

// A matrix from rows as printed in the book (GLM stores columns).
Mat3 rows(const Vec3& r0, const Vec3& r1, const Vec3& r2) {
  return glm::transpose(Mat3(r0, r1, r2));
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  Vec3 vector(double range = 1.0) {
    return {uniform(-range, range), uniform(-range, range), uniform(-range, range)};
  }
  Vec3 unit() {
    const double z = uniform(-1, 1), phi = uniform(0, 2 * kPi), s = std::sqrt(1 - z * z);
    return {s * std::cos(phi), s * std::sin(phi), z};
  }

 private:
  std::mt19937_64 rng_;
};

TEST(Transform, TranslationMovesPointsNotDirections) {
  const Transform t = Transform::translate(Vec3(1, -2, 3));
  EXPECT_EQ(t.point(Vec3(1, 1, 1)), Vec3(2, -1, 4));
  EXPECT_EQ(t.vector(Vec3(1, 1, 1)), Vec3(1, 1, 1));  // w = 0 (§4.4.2)
  EXPECT_EQ(t.normal(Vec3(0, 0, 1)), Vec3(0, 0, 1));
  EXPECT_EQ(t.inversePoint(Vec3(2, -1, 4)), Vec3(1, 1, 1));
  EXPECT_FALSE(t.flipsHandedness());
  EXPECT_FALSE(t.isIdentity());
  EXPECT_TRUE(Transform().isIdentity());
}

TEST(Transform, NonUniformScale) {
  const Transform s = Transform::scale(Vec3(2, 4, 0.5));  // (4.10)
  EXPECT_EQ(s.point(Vec3(1, 1, 1)), Vec3(2, 4, 0.5));
  EXPECT_EQ(s.inversePoint(Vec3(2, 4, 0.5)), Vec3(1, 1, 1));  // powers of two: exact
  EXPECT_EQ(s.inverse(),
            Mat4(Vec4(0.5, 0, 0, 0), Vec4(0, 0.25, 0, 0), Vec4(0, 0, 2, 0), Vec4(0, 0, 0, 1)));
}

// (4.15) and (4.16), positive angles counter-clockwise looking down the axis.
TEST(Transform, RotationsAboutTheAxesMatchTheBook) {
  expectNear(Transform::rotate(Vec3(0, 0, 1), kPi / 2).point(Vec3(1, 0, 0)), Vec3(0, 1, 0), kTight);
  expectNear(Transform::rotate(Vec3(1, 0, 0), kPi / 2).point(Vec3(0, 1, 0)), Vec3(0, 0, 1), kTight);
  expectNear(Transform::rotate(Vec3(0, 1, 0), kPi / 2).point(Vec3(0, 0, 1)), Vec3(1, 0, 0), kTight);
  Random random(41);
  for (int i = 0; i < 100; ++i) {
    const double a = random.uniform(-2 * kPi, 2 * kPi), c = std::cos(a), s = std::sin(a);
    const Mat3 rz = rows(Vec3(c, -s, 0), Vec3(s, c, 0), Vec3(0, 0, 1));  // (4.15)
    const Mat3 rx = rows(Vec3(1, 0, 0), Vec3(0, c, -s), Vec3(0, s, c));  // (4.16)
    const Mat3 ry = rows(Vec3(c, 0, s), Vec3(0, 1, 0), Vec3(-s, 0, c));  // (4.16)
    expectNear(Transform::rotate(Vec3(0, 0, 1), a).matrix(), Mat4(rz), kTight, "Rz");
    expectNear(Transform::rotate(Vec3(1, 0, 0), a).matrix(), Mat4(rx), kTight, "Rx");
    expectNear(Transform::rotate(Vec3(0, 1, 0), a).matrix(), Mat4(ry), kTight, "Ry");
    // The axis need not be unit length.
    expectNear(Transform::rotate(Vec3(0, 0, 7), a).matrix(), Mat4(rz), kTight, "Rz, long axis");
  }
}

// (4.22) applied to a point equals the Rodrigues form (4.20).
TEST(Transform, AxisAngleMatrixEqualsRodrigues) {
  Random random(42);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 a = random.unit(), p = random.vector(10);
    const double theta = random.uniform(-kPi, kPi), c = std::cos(theta), s = std::sin(theta);
    const Vec3 rodrigues = p * c + glm::cross(a, p) * s + a * glm::dot(a, p) * (1 - c);
    // Both sum O(|p|) terms with a few roundings each.
    expectNear(Transform::rotate(a, theta).point(p), rodrigues, 8 * kTight * 10);
    const Mat3 r(Transform::rotate(a, theta).matrix());
    expectNear(Mat4(glm::transpose(r) * r), Mat4(1.0), 4 * kTight, "orthogonal");  // Def. 4.1
    EXPECT_NEAR(glm::determinant(r), 1.0, 4 * kTight);
  }
}

// (4.60) from (4.53) equals the axis-angle matrix (4.22); (4.49) agrees with both.
TEST(Quaternion, MatrixEqualsAxisAngleMatrix) {
  Random random(43);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 a = random.unit(), p = random.vector(10);
    const double theta = random.uniform(-2 * kPi, 2 * kPi);
    const Quaternion q = Quaternion::fromAxisAngle(a * random.uniform(0.1, 10), theta);
    EXPECT_NEAR(q.norm2(), 1.0, 4 * kEps);
    expectNear(Transform::rotate(q).matrix(), Transform::rotate(a, theta).matrix(), 4 * kTight);
    expectNear(q.rotate(p), Transform::rotate(a, theta).point(p), 8 * kTight * 10);
    expectNear(Mat4(q.toMatrix()), Transform::rotate(a, theta).matrix(), 4 * kTight);
  }
}

// (4.54): q and -q (any non-zero multiple) are the same rotation.
TEST(Quaternion, QAndMinusQAreTheSameRotation) {
  Random random(44);
  for (int i = 0; i < 100; ++i) {
    const Quaternion q = Quaternion::fromAxisAngle(random.unit(), random.uniform(-kPi, kPi));
    const Quaternion minus{-q.w, -q.x, -q.y, -q.z};
    const Quaternion twice{2 * q.w, 2 * q.x, 2 * q.y, 2 * q.z};
    const Vec3 p = random.vector(10);
    expectNear(minus.rotate(p), q.rotate(p), 8 * kTight * 10);
    expectNear(Transform::rotate(minus).matrix(), Transform::rotate(q).matrix(), kTight);
    expectNear(Transform::rotate(twice).matrix(), Transform::rotate(q).matrix(), kTight);
  }
}

// (4.55): q1 q2 rotates by q2 first; as matrices, rotate(q1 q2) = rotate(q1) * rotate(q2).
TEST(Quaternion, ProductAppliesTheRightFactorFirst) {
  const Quaternion aboutZ = Quaternion::fromAxisAngle(Vec3(0, 0, 1), kPi / 2);
  const Quaternion aboutX = Quaternion::fromAxisAngle(Vec3(1, 0, 0), kPi / 2);
  // y -> (about x) z -> (about z) z; the other order: y -> (about z) -x -> (about x) -x.
  expectNear((aboutZ * aboutX).rotate(Vec3(0, 1, 0)), Vec3(0, 0, 1), kTight);
  expectNear((aboutX * aboutZ).rotate(Vec3(0, 1, 0)), Vec3(-1, 0, 0), kTight);
  Random random(45);
  for (int i = 0; i < 200; ++i) {
    const Quaternion q1 = Quaternion::fromAxisAngle(random.unit(), random.uniform(-kPi, kPi));
    const Quaternion q2 = Quaternion::fromAxisAngle(random.unit(), random.uniform(-kPi, kPi));
    const Vec3 p = random.vector(10);
    expectNear((q1 * q2).rotate(p), q1.rotate(q2.rotate(p)), 16 * kTight * 10);
    expectNear(Transform::rotate(q1 * q2).matrix(),
               (Transform::rotate(q1) * Transform::rotate(q2)).matrix(), 4 * kTight);
    // Conjugate undoes (unit q: q^-1 = conjugate, 4.37).
    expectNear(q1.conjugate().rotate(q1.rotate(p)), p, 16 * kTight * 10);
  }
}

// A product applies its right factor first (P' = M P), and its inverse is G^-1 F^-1 (Thm 3.11).
TEST(Transform, CompositionAndInverse) {
  const Transform t = Transform::translate(Vec3(1, 0, 0));
  const Transform r = Transform::rotate(Vec3(0, 0, 1), kPi / 2);
  expectNear((t * r).point(Vec3(1, 0, 0)), Vec3(1, 1, 0), kTight);  // rotate, then translate
  expectNear((r * t).point(Vec3(1, 0, 0)), Vec3(0, 2, 0), kTight);  // translate, then rotate
  Random random(46);
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    Mat4 m(1.0);
    for (int c = 0; c < 3; ++c) m[c] = Vec4(random.vector(2), 0.0);
    m[3] = Vec4(random.vector(10), 1.0);
    Transform a;
    try {
      a = Transform(m);
    } catch (const InputError&) {
      continue;  // a random matrix that happens to be near-singular
    }
    const Mat3 linear(m);
    // The inverse's error grows with the condition number (3.62); 1e3 eps per unit of it.
    const double cond = glm::length(linear[0]) * glm::length(linear[1]) * glm::length(linear[2]) /
                        std::abs(glm::determinant(linear));
    if (cond > 1e4) continue;
    ++checked;
    expectNear(a.inverse() * a.matrix(), Mat4(1.0), 1e3 * kEps * cond * 10, "inverse * matrix");
    expectNear(a.matrix() * a.inverse(), Mat4(1.0), 1e3 * kEps * cond * 10, "matrix * inverse");
    const Transform b = Transform::rotate(random.unit(), 1.0) * Transform::scale(Vec3(1, 2, 3));
    expectNear((a * b).inverse(), b.inverse() * a.inverse(), 1e-12 * cond * 10);
    expectNear(a.inverted().matrix(), a.inverse(), 0.0);
    const Vec3 p = random.vector(10);
    expectNear(a.inversePoint(a.point(p)), p, 1e3 * kEps * cond * 100);
  }
  EXPECT_GT(checked, 150);
}

// (4.30-4.31): normals by the inverse transpose stay perpendicular to the transformed tangents; by
// M itself they do not under a non-uniform scale. Exercise 4.4:
// (M S) x (M T) = det(M) (M^-1)^T (S x T).
TEST(Transform, NormalsUseTheInverseTranspose) {
  const Transform squash = Transform::scale(Vec3(1, 4, 1));
  const Vec3 n = glm::normalize(Vec3(1, 1, 0)), tangent = glm::normalize(Vec3(1, -1, 0));
  EXPECT_NEAR(glm::dot(squash.vector(n), squash.vector(tangent)), -7.5, kTight * 8);  // wrong
  EXPECT_NEAR(glm::dot(squash.normal(n), squash.vector(tangent)), 0.0, kTight);
  Random random(47);
  for (int i = 0; i < 500; ++i) {
    const Transform m = Transform::translate(random.vector(5)) *
                        Transform::rotate(random.unit(), random.uniform(-kPi, kPi)) *
                        Transform::scale(Vec3(random.uniform(0.1, 10), random.uniform(0.1, 10),
                                              random.uniform(-10, -0.1)));
    const Vec3 s = random.unit(), t = random.unit();
    const Vec3 normal = glm::cross(s, t);
    const Vec3 ns = m.normal(normal), ms = m.vector(s), mt = m.vector(t);
    // Relative to the magnitudes multiplied: a few ulps of |n'| |M s|.
    const double scale = glm::length(ns) * (glm::length(ms) + glm::length(mt));
    EXPECT_NEAR(glm::dot(ns, ms), 0.0, 64 * kEps * scale);
    EXPECT_NEAR(glm::dot(ns, mt), 0.0, 64 * kEps * scale);
    const double det = glm::determinant(Mat3(m.matrix()));
    expectNear(glm::cross(ms, mt), det * ns, 64 * kEps * glm::length(det * ns) + 1e-300);
  }
}

// det < 0 mirrors (§4.1.2): the reflection (4.8) and a negative uniform scale flip handedness,
// rotations and a double mirror do not.
TEST(Transform, FlipsHandednessForMirrors) {
  EXPECT_TRUE(Transform::scale(Vec3(1, 1, -1)).flipsHandedness());
  EXPECT_TRUE(Transform::scale(Vec3(-1, -1, -1)).flipsHandedness());
  EXPECT_FALSE(Transform::scale(Vec3(-1, -1, 1)).flipsHandedness());
  EXPECT_FALSE(Transform::rotate(Vec3(1, 2, 3), 2.0).flipsHandedness());
  EXPECT_FALSE(
      (Transform::scale(Vec3(1, 1, -1)) * Transform::scale(Vec3(-1, 1, 1))).flipsHandedness());
  EXPECT_TRUE(
      (Transform::rotate(Vec3(0, 1, 0), 1.0) * Transform::scale(Vec3(-2, 1, 1))).flipsHandedness());
}

void expectInputError(const Mat4& m, const std::string& fragment) {
  try {
    Transform t(m);
    ADD_FAILURE() << "no InputError for a matrix expected to be rejected (" << fragment << ")";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Transform, RejectsSingularNonFiniteAndNonAffineMatrices) {
  Mat4 zero(0.0);
  zero[3][3] = 1.0;  // affine, but no linear part
  expectInputError(zero, "singular");
  Mat4 rank2(1.0);
  rank2[2] = rank2[0];  // two equal columns
  expectInputError(rank2, "singular");
  Mat4 nearlyFlat(1.0);
  nearlyFlat[2] = Vec4(1, 1e-14, 1e-14, 0);  // the third column nearly in the xy-plane
  expectInputError(nearlyFlat, "singular");
  Mat4 withNan(1.0);
  withNan[1][2] = std::nan("");
  expectInputError(withNan, "non-finite");
  Mat4 withInf(1.0);
  withInf[3][0] = std::numeric_limits<double>::infinity();
  expectInputError(withInf, "non-finite");
  Mat4 projective(1.0);
  projective[2][3] = 0.5;  // bottom row (0 0 0.5 1)
  expectInputError(projective, "affine");
  Mat4 homogeneousScale(1.0);
  homogeneousScale[3][3] = 2.0;
  expectInputError(homogeneousScale, "affine");
  EXPECT_THROW(Transform::scale(Vec3(1, 0, 1)), InputError);
  EXPECT_THROW(Transform::scale(Vec3(1, std::nan(""), 1)), InputError);
  EXPECT_THROW(Transform::translate(Vec3(0, std::numeric_limits<double>::infinity(), 0)),
               InputError);
  EXPECT_THROW(Transform::rotate(Vec3(0, 0, 0), 1.0), InputError);
  EXPECT_THROW(Transform::rotate(Vec3(0, 0, 1), std::nan("")), InputError);
  EXPECT_THROW(Transform::rotate(Quaternion{0, 0, 0, 0}), InputError);
  EXPECT_THROW(Transform::rotate(Quaternion{std::nan(""), 0, 0, 1}), InputError);
  EXPECT_THROW(Quaternion::fromAxisAngle(Vec3(0, 0, 0), 1.0), InputError);
  // The singularity test is relative to the matrix's own scale: tiny and anisotropic but
  // well-conditioned transforms are accepted.
  EXPECT_NO_THROW(Transform::scale(Vec3(1e-6, 1e-6, 1e-6)));
  EXPECT_NO_THROW(Transform::scale(Vec3(1e-8, 1, 1e8)));
  try {
    Transform::rotate(Vec3(0, 0, 0), 1.0);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(0, 0, 0)"), std::string::npos) << e.what();
  }
  try {
    Transform t(rank2);
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("0.000000"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace crossray
