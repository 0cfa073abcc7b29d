#pragma once
#include "geometry/shape_spec.hpp"

namespace crossray {

// The rectangle [-w/2, w/2] x [-h/2, h/2] in the plane z = 0, centred at the origin, normal +z
// (a ground plane or an area light). Rays hit it from both sides.
// uv = (x / w + 1/2, y / h + 1/2); dpdu = +x. part = 0.
class Rectangle final : public Shape {
 public:
  Rectangle(double width, double height);  // throws InputError unless both are finite and > 0

  // `shape: rectangle` in a scene file: its parameters and defaults, and test examples.
  static const ShapeSpec& spec();
  std::string_view typeName() const override { return spec().name; }
  bool intersect(const Ray& ray, double tMin, double tMax, ShapeHit& hit) const override;
  Bounds3 bounds() const override;
  bool isClosed() const override { return false; }
  // Two triangles.
  TriangleMesh tessellate(int level) const override;

  double width() const { return width_; }
  double height() const { return height_; }

 protected:
  SurfaceGeometry surfaceAt(const Ray& ray, const ShapeHit& hit,
                            SurfaceDetail detail) const override;

 private:
  double width_;
  double height_;
};

}  // namespace crossray
