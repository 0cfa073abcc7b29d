#include "math/transform.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "math/errors.hpp"

namespace crossray {

namespace {

std::string describe(const Vec3& v) {
  std::ostringstream out;
  out << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return out.str();
}

// Axis and angle of a rotation: finite, and the axis not zero (it is normalized).
double validAxisLength(const Vec3& axis, double radians) {
  const double len = glm::length(axis);
  if (!(len > 0.0) || !std::isfinite(len)) {
    throw InputError("rotation axis must be a finite non-zero vector, got " + describe(axis));
  }
  if (!std::isfinite(radians)) {
    std::ostringstream out;
    out << "rotation angle must be finite, got " << radians;
    throw InputError(out.str());
  }
  return len;
}

}  // namespace

Quaternion Quaternion::fromAxisAngle(const Vec3& axis, double radians) {
  const double len = validAxisLength(axis, radians);
  const Vec3 a = axis / len;
  const double s = std::sin(0.5 * radians);
  return {std::cos(0.5 * radians), a.x * s, a.y * s, a.z * s};
}

Quaternion Quaternion::operator*(const Quaternion& q) const {
  return {w * q.w - x * q.x - y * q.y - z * q.z, w * q.x + x * q.w + y * q.z - z * q.y,
          w * q.y - x * q.z + y * q.w + z * q.x, w * q.z + x * q.y - y * q.x + z * q.w};
}

Vec3 Quaternion::rotate(const Vec3& p) const {
  // (4.49): (s^2 - v^2) P + 2 s (v x P) + 2 (v . P) v
  const Vec3 v(x, y, z);
  return (w * w - glm::dot(v, v)) * p + 2.0 * w * glm::cross(v, p) + 2.0 * glm::dot(v, p) * v;
}

Mat3 Quaternion::toMatrix() const {
  // (4.60), written row by row; GLM is column-major so build the transpose's columns.
  Mat3 r;
  r[0] = Vec3(1 - 2 * y * y - 2 * z * z, 2 * x * y + 2 * w * z, 2 * x * z - 2 * w * y);
  r[1] = Vec3(2 * x * y - 2 * w * z, 1 - 2 * x * x - 2 * z * z, 2 * y * z + 2 * w * x);
  r[2] = Vec3(2 * x * z + 2 * w * y, 2 * y * z - 2 * w * x, 1 - 2 * x * x - 2 * y * y);
  return r;
}

namespace {

std::string describe(const Mat4& m) {
  std::ostringstream out;
  out << "[";
  for (int r = 0; r < 4; ++r) {
    out << (r ? "; " : "");
    for (int c = 0; c < 4; ++c) out << (c ? " " : "") << m[c][r];
  }
  out << "]";
  return out.str();
}

}  // namespace

Transform::Transform(const Mat4& m) : m_(m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) {
        throw InputError("transform has a non-finite entry: " + describe(m));
      }
    }
  }
  if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0) {
    throw InputError("transform is not affine (bottom row must be 0 0 0 1): " + describe(m));
  }
  const Mat3 linear(m);
  // Singularity relative to the matrix's own scale: det / (product of column lengths)
  // is the |sine| of the volume the columns span, independent of uniform scaling.
  const double scale = glm::length(linear[0]) * glm::length(linear[1]) * glm::length(linear[2]);
  const double det = glm::determinant(linear);
  if (!(scale > 0.0) || !(std::abs(det) > 1e-12 * scale)) {
    std::ostringstream out;  // %g-style: std::to_string would print 1e-20 as 0.000000
    out << "transform is singular (determinant " << det << "): " << describe(m);
    throw InputError(out.str());
  }
  // (4.27): inverse of [M T; 0 1] is [M^-1  -M^-1 T; 0 1].
  const Mat3 linv = glm::inverse(linear);
  inv_ = Mat4(linv);
  inv_[3] = Vec4(-(linv * Vec3(m[3])), 1.0);
}

Transform Transform::translate(const Vec3& t) {
  Mat4 m(1.0);
  m[3] = Vec4(t, 1.0);
  return Transform(m);
}

Transform Transform::scale(const Vec3& s) {
  Mat4 m(1.0);
  m[0][0] = s.x;
  m[1][1] = s.y;
  m[2][2] = s.z;
  return Transform(m);
}

Transform Transform::rotate(const Vec3& axis, double radians) {
  const double len = validAxisLength(axis, radians);
  const Vec3 a = axis / len;
  const double c = std::cos(radians), s = std::sin(radians), k = 1.0 - c;
  // (4.22), columns of the row-major matrix printed in the book.
  Mat4 m(1.0);
  m[0] = Vec4(c + k * a.x * a.x, k * a.x * a.y + s * a.z, k * a.x * a.z - s * a.y, 0.0);
  m[1] = Vec4(k * a.x * a.y - s * a.z, c + k * a.y * a.y, k * a.y * a.z + s * a.x, 0.0);
  m[2] = Vec4(k * a.x * a.z + s * a.y, k * a.y * a.z - s * a.x, c + k * a.z * a.z, 0.0);
  return Transform(m);
}

Transform Transform::rotate(const Quaternion& q) {
  const double n2 = q.norm2();
  if (!(n2 > 0.0) || !std::isfinite(n2)) {
    std::ostringstream out;
    out << "quaternion must be finite and non-zero, got (" << q.w << ", " << q.x << ", " << q.y
        << ", " << q.z << ")";
    throw InputError(out.str());
  }
  const double n = std::sqrt(n2);
  const Quaternion u{q.w / n, q.x / n, q.y / n, q.z / n};
  return Transform(Mat4(u.toMatrix()));
}

Transform Transform::operator*(const Transform& rhs) const {
  // (FG)^-1 = G^-1 F^-1 (Thm 3.11)
  return Transform(m_ * rhs.m_, rhs.inv_ * inv_);
}

Transform Transform::inverted() const { return Transform(inv_, m_); }

bool Transform::isIdentity() const { return m_ == Mat4(1.0); }

bool Transform::flipsHandedness() const { return glm::determinant(Mat3(m_)) < 0.0; }

}  // namespace crossray
