#pragma once
#include "geometry/shape_spec.hpp"

namespace crossray {

// x^2 + y^2 + z^2 = r^2 centred at the origin (6.65). An ellipsoid is a sphere under a
// non-uniform scale (6.70). uv: u = azimuth / 2pi from +x (atan2), v = polar angle / pi from +z.
class Sphere final : public Shape {
 public:
  explicit Sphere(double radius);  // throws InputError unless radius is finite and > 0

  // `shape: sphere` in a scene file: its parameters and defaults, and test examples.
  static const ShapeSpec& spec();
  std::string_view typeName() const override { return spec().name; }
  bool intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const override;
  Bounds3 bounds() const override;
  bool isClosed() const override { return true; }
  TriangleMesh tessellate(int level) const override;

  double radius() const { return radius_; }

 protected:
  SurfaceGeometry surfaceAt(const Ray& ray, const ShapeHit& hit,
                            SurfaceDetail detail) const override;

 private:
  double radius_;
};

}  // namespace crossray
