#pragma once
// Object-to-world transforms (book Ch. 4). Column vectors, P' = M P; a product A*B
// applies B first. The inverse is kept alongside so rays go to object space without a solve.
#include "math/types.hpp"

namespace crossray {

// Unit quaternion q = w + xi + yj + zk, scalar first as in the book (eq. 4.32).
struct Quaternion {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;

  static Quaternion fromAxisAngle(const Vec3& axis, double radians);  // (4.53)
  Quaternion operator*(const Quaternion& q) const;                    // (4.34)
  Quaternion conjugate() const { return {w, -x, -y, -z}; }
  double norm2() const { return w * w + x * x + y * y + z * z; }
  Vec3 rotate(const Vec3& p) const;  // q P q^-1 (4.45) via the expanded form (4.49)
  Mat3 toMatrix() const;             // (4.60), q must be unit length
};

class Transform {
 public:
  Transform() = default;  // identity
  // Throws InputError if m is not finite, not affine, or singular (|det| tiny relative to scale).
  explicit Transform(const Mat4& m);

  static Transform translate(const Vec3& t);
  static Transform scale(const Vec3& s);                      // (4.10)
  static Transform rotate(const Vec3& axis, double radians);  // (4.22)
  static Transform rotate(const Quaternion& q);               // (4.60)

  Transform operator*(const Transform& rhs) const;  // rhs applied first

  const Mat4& matrix() const { return m_; }
  const Mat4& inverse() const { return inv_; }
  Transform inverted() const;

  Vec3 point(const Vec3& p) const { return Vec3(m_ * Vec4(p, 1.0)); }
  Vec3 vector(const Vec3& v) const { return Mat3(m_) * v; }
  // Normals transform by the inverse transpose (4.30-4.31, §4.5); result not normalized.
  Vec3 normal(const Vec3& n) const { return glm::transpose(Mat3(inv_)) * n; }

  Vec3 inversePoint(const Vec3& p) const { return Vec3(inv_ * Vec4(p, 1.0)); }
  Vec3 inverseVector(const Vec3& v) const { return Mat3(inv_) * v; }

  bool isIdentity() const;
  // det(M) < 0: the transform mirrors, so triangle winding flips (§4.1.2, §5.6).
  bool flipsHandedness() const;

 private:
  // Two matrices and nothing else. A cached flag (a bool after them, to skip isIdentity's
  // comparison) gave the class tail padding, and at -O2 the placed mesh instances of
  // tests/accel/test_accelerator_agreement.cpp then held all-zero matrices: correct at -O1, with
  // -fno-tree-sra or -fno-inline, nothing under valgrind. GCC 12.2's scalar replacement of
  // aggregates miscompiling the copy, or undefined behaviour not found yet: do not add members.
  Transform(const Mat4& m, const Mat4& inv) : m_(m), inv_(inv) {}
  Mat4 m_{1.0};
  Mat4 inv_{1.0};
};

}  // namespace crossray
