#pragma once
#include "geometry/shape_spec.hpp"

namespace crossray {

// The disk x^2 + y^2 <= r^2 in the plane z = 0, centred at the origin. Its geometric normal is
// always +z, but rays hit it from both sides (a flat shape has no inside).
// uv: (azimuth / 2pi from +x, distance from the centre / r); dpdu: the unit tangent of
// increasing azimuth ((0,1,0) at the centre). part = 0.
class Disk final : public Shape {
 public:
  explicit Disk(double radius);  // throws InputError unless radius is finite and > 0

  // `shape: disk` in a scene file: its parameters and defaults, and test examples.
  static const ShapeSpec& spec();
  std::string_view typeName() const override { return spec().name; }
  bool intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const override;
  Bounds3 bounds() const override;
  bool isClosed() const override { return false; }
  // 4n segments around, n rings.
  TriangleMesh tessellate(int level) const override;

  double radius() const { return radius_; }

 protected:
  SurfaceGeometry surfaceAt(const Ray& ray, const ShapeHit& hit,
                            SurfaceDetail detail) const override;

 private:
  double radius_;
};

}  // namespace crossray
