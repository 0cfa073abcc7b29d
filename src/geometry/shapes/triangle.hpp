#pragma once
#include "geometry/shape_spec.hpp"

namespace crossray {

// A single triangle p0 p1 p2, intersected by the book's method (§6.2.1) through
// intersectTriangle(), from either side. Its normal is (p1 - p0) x (p2 - p0) normalized (6.52,
// 7.23): counter-clockwise seen from the normal's side.
// uv = (w1, w2), the barycentric coordinates of p1 and p2 (Embree's u, v), which intersect()
// already writes into ShapeHit::uv; dpdu = (p1 - p0) normalized (the direction of dP/dw1).
// part = 0.
class Triangle final : public Shape {
 public:
  // Throws InputError if a vertex is not finite or the triangle has (numerically) no area:
  // |(p1 - p0) x (p2 - p0)| <= kMinimumAreaRatio * (longest edge)^2.
  Triangle(const Vec3& p0, const Vec3& p1, const Vec3& p2);

  // (6.60) divides by Q1^2 Q2^2 - (Q1.Q2)^2 = |N|^2 and its numerators cancel the same way, so
  // w1, w2 carry a relative error of about eps / sin^2(angle at p0); since sin(angle at p0) >=
  // |N| / (longest edge)^2, this bound keeps that error below about 1e-4.
  static constexpr double kMinimumAreaRatio = 1e-6;

  // `shape: triangle` in a scene file: its parameters and defaults, and test examples.
  static const ShapeSpec& spec();
  std::string_view typeName() const override { return spec().name; }
  bool intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const override;
  Bounds3 bounds() const override;
  bool isClosed() const override { return false; }
  // The triangle itself, vertex normals all the face normal, uvs (0,0), (1,0), (0,1).
  TriangleMesh tessellate(int level) const override;

  const Vec3& vertex(int i) const { return p_[i]; }
  const Vec3& normal() const { return normal_; }

 protected:
  SurfaceGeometry surfaceAt(const Ray& ray, const ShapeHit& hit,
                            SurfaceDetail detail) const override;

 private:
  Vec3 p_[3];
  Vec3 normal_;
};

}  // namespace crossray
